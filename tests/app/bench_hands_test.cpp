#include "bench_hands.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

namespace curtain::app {
namespace {

// The distinct values of `at` are the middles of equal cells that tile [lo, hi]: the
// first is half a cell from lo, the last half a cell from hi, each a cell from the next.
void expect_centred_in_equal_cells(std::vector<float> at, float lo, float hi, int count) {
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end(), [](float a, float b) { return std::abs(a - b) < 1e-3f; }), at.end());
  const float cell = (hi - lo) / static_cast<float>(at.size());
  for (std::size_t i = 0; i < at.size(); ++i) {
    EXPECT_NEAR(at[i], lo + cell * (static_cast<float>(i) + 0.5f), 1e-3f) << count << " hands, cell " << i;
  }
}

// `curtain bench --pointers N` times the sim with N hands over the cloth: their circles'
// centres sit on a grid of cells spread over the cloth at rest, each in the middle of its
// cell, so the grid's margins are equal on both sides and no hand starts off the cloth.
TEST(BenchHands, TheirCirclesAreCentredInCellsSpreadEvenlyOverTheClothAtRest) {
  sim::SimDef def;
  def.cloth.columns = 80;
  def.cloth.rows = 56;
  def.cloth.spacing = 5.0f;
  for (const int count : {1, 2, 4, 5, 16, 64}) {
    sim::Simulation simulation(def, static_cast<std::size_t>(count));
    const sim::Cloth& cloth = simulation.cloth();
    const float left = cloth.rest_x[cloth.slot(0, 0)];
    const float right = cloth.rest_x[cloth.slot(0, cloth.columns() - 1)];
    const float top = cloth.rest_y[cloth.slot(0, 0)];
    const float bottom = cloth.rest_y[cloth.slot(cloth.rows() - 1, 0)];
    const BenchHands hands(cloth, count);
    std::vector<float> xs, ys;
    std::set<std::pair<float, float>> centers;
    for (int i = 0; i < count; ++i) {
      const BenchHands::Point c = hands.center(i);
      xs.push_back(c.x);
      ys.push_back(c.y);
      centers.insert({c.x, c.y});
    }
    EXPECT_EQ(centers.size(), static_cast<std::size_t>(count)) << "two hands share a centre";
    expect_centred_in_equal_cells(xs, left, right, count);
    expect_centred_in_equal_cells(ys, top, bottom, count);
  }
}

}  // namespace
}  // namespace curtain::app
