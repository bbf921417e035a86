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

// Every substep moves every hand: one sample each, stamped at the boundary (so applied
// there), on its 30 px circle, a 64th of a turn after the one before, back where it
// started after 64 substeps and not before, hand i 5 substeps ahead of hand 0.
TEST(BenchHands, EachHandGoesRoundItsCircleOnceEvery64SubstepsEachAtItsOwnPhase) {
  sim::SimDef def;
  def.cloth.columns = 40;
  def.cloth.rows = 30;
  def.cloth.spacing = 10.0f;
  constexpr int kHands = 3, kTurn = 64;
  constexpr float kRadius = 30.0f;
  constexpr double kPi = 3.14159265358979;
  sim::Simulation simulation(def, kHands);
  sim::InlineExecutor executor;
  const BenchHands hands(simulation.cloth(), kHands);
  // Each hand's offset from its centre, per substep, over two turns.
  std::vector<std::vector<BenchHands::Point>> offsets(kHands);
  for (int substep = 0; substep < 2 * kTurn; ++substep) {
    hands.push(simulation, substep);
    simulation.substep(executor);
    ASSERT_EQ(simulation.counters().samples_applied, static_cast<std::uint64_t>(kHands * (substep + 1)))
        << "every hand's sample is applied at the boundary it is stamped at";
    for (int i = 0; i < kHands; ++i) {
      const sim::PointerTrack& track = simulation.pointers().tracks()[static_cast<std::size_t>(i)];
      ASSERT_TRUE(track.active);
      EXPECT_EQ(track.action, sim::PointerAction::influence);
      offsets[static_cast<std::size_t>(i)].push_back(
          {track.target_x - hands.center(i).x, track.target_y - hands.center(i).y});
    }
  }
  const auto apart = [](BenchHands::Point a, BenchHands::Point b) { return std::hypot(a.x - b.x, a.y - b.y); };
  const float chord = static_cast<float>(2.0 * kRadius * std::sin(kPi / kTurn));
  for (int i = 0; i < kHands; ++i) {
    const std::vector<BenchHands::Point>& o = offsets[static_cast<std::size_t>(i)];
    for (int s = 0; s < 2 * kTurn; ++s) {
      EXPECT_NEAR(std::hypot(o[s].x, o[s].y), kRadius, 1e-3f) << "hand " << i << ", substep " << s;
      if (s > 0) {
        EXPECT_NEAR(apart(o[s], o[s - 1]), chord, 1e-3f) << "hand " << i << ", substep " << s;
      }
      if (s >= kTurn) {
        EXPECT_NEAR(apart(o[s], o[s - kTurn]), 0.0f, 1e-3f) << "hand " << i << ", substep " << s;
      }
      if (s > 0 && s < kTurn) {
        EXPECT_GT(apart(o[s], o[0]), chord * 0.5f) << "back after " << s << " substeps";
      }
      if (s + 5 * i < 2 * kTurn) {
        EXPECT_NEAR(apart(o[s], offsets[0][static_cast<std::size_t>(s + 5 * i)]), 0.0f, 1e-3f)
            << "hand " << i << " is " << 5 * i << " substeps ahead of hand 0";
      }
    }
  }
}

}  // namespace
}  // namespace curtain::app
