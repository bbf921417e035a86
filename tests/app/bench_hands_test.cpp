#include "bench_hands.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace curtain::app {
namespace {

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
    float min_x = right, max_x = left, min_y = bottom, max_y = top;
    for (int i = 0; i < count; ++i) {
      const BenchHands::Point c = hands.center(i);
      EXPECT_GT(c.x, left) << count << " hands, hand " << i;
      EXPECT_LT(c.x, right) << count << " hands, hand " << i;
      EXPECT_GT(c.y, top) << count << " hands, hand " << i;
      EXPECT_LT(c.y, bottom) << count << " hands, hand " << i;
      min_x = std::min(min_x, c.x);
      max_x = std::max(max_x, c.x);
      min_y = std::min(min_y, c.y);
      max_y = std::max(max_y, c.y);
    }
    EXPECT_NEAR(min_x - left, right - max_x, 1e-3f) << count << " hands";
    EXPECT_NEAR(min_y - top, bottom - max_y, 1e-3f) << count << " hands";
  }
}

}  // namespace
}  // namespace curtain::app
