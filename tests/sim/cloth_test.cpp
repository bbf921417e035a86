// A new cloth's layout: which particles each pin mode pins (with pin_every and the last
// column), where each particle rests, and the state it starts in.
#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "curtain/sim/cloth.hpp"
#include "curtain/sim/sim_def.hpp"

namespace curtain::sim {
namespace {

using Cells = std::set<std::pair<int, int>>;

// 8 columns by 4 rows, every third column pinned and the last: columns 0, 3, 6 and 7.
Cells pinned_cells(PinMode pin) {
  ClothDef def;
  def.columns = 8;
  def.rows = 4;
  def.pin = pin;
  def.pin_every = 3;
  const Cloth c(def, WorldDef{}, 0.0f);
  Cells out;
  for (int r = 0; r < c.rows(); ++r) {
    for (int col = 0; col < c.columns(); ++col) {
      if (c.inv_mass[c.slot(r, col)] == 0.0f) out.insert({r, col});
    }
  }
  EXPECT_EQ(c.pinned_count(), out.size());
  for (int r = 0; r < c.rows(); ++r) {
    EXPECT_EQ(c.row_has_pin(r), out.lower_bound({r, 0}) != out.lower_bound({r + 1, 0})) << "row " << r;
  }
  return out;
}

TEST(ClothLayout, EachPinModePinsExactlyItsEdgesColumns) {
  const Cells top{{0, 0}, {0, 3}, {0, 6}, {0, 7}};
  const Cells bottom{{3, 0}, {3, 3}, {3, 6}, {3, 7}};
  Cells both = top;
  both.insert(bottom.begin(), bottom.end());
  EXPECT_EQ(pinned_cells(PinMode::top), top);
  EXPECT_EQ(pinned_cells(PinMode::bottom), bottom);
  EXPECT_EQ(pinned_cells(PinMode::top_bottom), both);
  EXPECT_EQ(pinned_cells(PinMode::corners), (Cells{{0, 0}, {0, 7}, {3, 0}, {3, 7}})) << "pin_every does not apply";
  EXPECT_EQ(pinned_cells(PinMode::none), Cells{});
}

// Centred in the world with its top at cloth.top, each particle at rest; the free ones
// one half gravity gain below their previous position, so they start at zero velocity.
TEST(ClothLayout, ParticlesRestOnTheGridCentredInTheWorldAtZeroVelocity) {
  ClothDef def;
  def.columns = 5;
  def.rows = 3;
  def.spacing = 10.0f;
  def.top = 30.0f;
  WorldDef world;
  world.width = 200.0f;
  const Cloth c(def, world, 0.5f);
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 5; ++col) {
      const std::size_t i = c.slot(r, col);
      EXPECT_EQ(c.rest_x[i], 80.0f + 10.0f * static_cast<float>(col)) << r << ", " << col;
      EXPECT_EQ(c.rest_y[i], 30.0f + 10.0f * static_cast<float>(r)) << r << ", " << col;
      EXPECT_EQ(c.x[i], c.rest_x[i]);
      EXPECT_EQ(c.y[i], c.rest_y[i]);
      EXPECT_EQ(c.prev_x[i], c.rest_x[i]);
      EXPECT_EQ(c.prev_y[i], r == 0 ? c.rest_y[i] : c.rest_y[i] + 0.25f) << r << ", " << col;
    }
  }
  EXPECT_EQ(c.link_count(), 4u * 3u + 5u * 2u);
  EXPECT_EQ(c.links_alive(), c.link_count());
}

}  // namespace
}  // namespace curtain::sim
