// cloth.pin = "floor" and "top+floor": the bottom row is pinned ON the world's floor line
// (world.height - world.margin), the rows are derived from cloth.top, the floor and
// cloth.spacing, and "fixed on the floor" stays literally true under gravity and hands.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "curtain/sim/cloth.hpp"
#include "tests/sim/scene.hpp"

namespace curtain::sim::testing {
namespace {

std::uint32_t bits(float v) { return std::bit_cast<std::uint32_t>(v); }

struct Layout {
  const char* name;
  float top, spacing, height, margin;
  int pin_every;
};

// The default world, a taller one with no margin, and odd values that divide nothing.
const Layout kLayouts[] = {
    {"default", 25.0f, 5.0f, 480.0f, 1.0f, 1},
    {"tall_no_margin", 0.0f, 8.0f, 1080.0f, 0.0f, 1},
    {"odd_values", 40.25f, 7.3f, 613.7f, 3.5f, 4},
};

SimDef floor_scene(PinMode mode, const Layout& l) {
  SimDef def = default_scene();
  def.cloth.pin = mode;
  def.cloth.top = l.top;
  def.cloth.spacing = l.spacing;
  def.cloth.pin_every = l.pin_every;
  def.world.height = l.height;
  def.world.margin = l.margin;
  return def;
}

// The bottom row's pinned particles sit on the floor line bit for bit, at their rest
// position, and stay still; in top+floor the top row's too, at cloth.top.
void expect_edges_fixed(const Cloth& c, const SimDef& def, const char* what) {
  const float floor_y = def.world.height - def.world.margin;  // the step's bottom wall, spelled out
  for (int col = 0; col < c.columns(); ++col) {
    if (!edge_column_pinned(col, c.columns(), def.cloth.pin_every)) continue;
    const std::size_t b = c.slot(c.rows() - 1, col);
    ASSERT_EQ(c.inv_mass[b], 0.0f) << what << " column " << col;
    ASSERT_EQ(bits(c.y[b]), bits(floor_y)) << what << " column " << col << ": y " << c.y[b];
    ASSERT_EQ(bits(c.rest_y[b]), bits(floor_y)) << what;
    ASSERT_EQ(bits(c.prev_y[b]), bits(floor_y)) << what;
    ASSERT_EQ(bits(c.x[b]), bits(c.rest_x[b])) << what;
    if (def.cloth.pin == PinMode::top_floor) {
      const std::size_t t = c.slot(0, col);
      ASSERT_EQ(c.inv_mass[t], 0.0f) << what;
      ASSERT_EQ(bits(c.y[t]), bits(def.cloth.top)) << what;
      ASSERT_EQ(bits(c.x[t]), bits(c.rest_x[t])) << what;
    }
  }
}

TEST(FloorPin, BottomRowIsBuiltExactlyOnTheFloorLineWithTheRowsThatFit) {
  for (PinMode mode : {PinMode::floor, PinMode::top_floor}) {
    for (const Layout& l : kLayouts) {
      SCOPED_TRACE(l.name);
      const SimDef def = floor_scene(mode, l);
      const Cloth c(def.cloth, def.world, 0.0f);
      const double height = static_cast<double>(floor_line(def.world)) - l.top;
      const int fit = static_cast<int>(std::floor(height / l.spacing)) + 1;
      EXPECT_EQ(c.rows(), fit);
      EXPECT_EQ(c.rows(), cloth_rows(def.cloth, def.world));
      EXPECT_EQ(bits(floor_line(def.world)), bits(l.height - l.margin));
      expect_edges_fixed(c, def, "at build");
      EXPECT_EQ(bits(c.rest_y[c.slot(0, 0)]), bits(l.top)) << "the top row stays at cloth.top";
      // Rows spread evenly: every gap at least the spacing (never compressed) and less
      // than spacing·(1 + 1/(rows - 1)) (at most one spacing of slack taken up in all).
      const double most = l.spacing * (1.0 + 1.0 / (c.rows() - 1)) + 1e-3;
      for (int r = 0; r + 1 < c.rows(); ++r) {
        const double gap = static_cast<double>(c.rest_y[c.slot(r + 1, 0)]) - c.rest_y[c.slot(r, 0)];
        ASSERT_GE(gap, l.spacing * (1.0 - 1e-5)) << "row " << r;
        ASSERT_LT(gap, most) << "row " << r;
      }
    }
  }
}

TEST(FloorPin, TopPlusFloorPinsBothEdgesAndFloorOnlyTheBottom) {
  SimDef def = default_scene();
  def.cloth.pin = PinMode::top_floor;
  const Cloth both(def.cloth, def.world, 0.0f);
  EXPECT_EQ(both.rows(), 91);  // 25 .. 479 at 5 px: 90 intervals fit (454 / 5 = 90.8)
  EXPECT_EQ(both.pinned_count(), 2u * static_cast<std::size_t>(def.cloth.columns));
  for (int col = 0; col < both.columns(); ++col) {
    EXPECT_EQ(both.inv_mass[both.slot(0, col)], 0.0f);
    EXPECT_EQ(both.inv_mass[both.slot(both.rows() - 1, col)], 0.0f);
    EXPECT_EQ(both.inv_mass[both.slot(1, col)], 1.0f);
  }
  def.cloth.pin = PinMode::floor;
  const Cloth bottom(def.cloth, def.world, 0.0f);
  EXPECT_EQ(bottom.pinned_count(), static_cast<std::size_t>(def.cloth.columns));
  EXPECT_EQ(bottom.inv_mass[bottom.slot(0, 0)], 1.0f);
  EXPECT_FALSE(bottom.row_has_pin(0));
  EXPECT_TRUE(bottom.row_has_pin(bottom.rows() - 1));
}

TEST(FloorPin, ClothRowsIsNotUsedInTheFloorModes) {
  SimDef def = default_scene();
  def.cloth.pin = PinMode::top_floor;
  def.cloth.rows = 3;
  const Cloth a(def.cloth, def.world, 0.0f);
  def.cloth.rows = 4096;
  const Cloth b(def.cloth, def.world, 0.0f);
  EXPECT_EQ(a.rows(), 91);
  EXPECT_EQ(b.rows(), 91);
  // The other modes keep cloth.rows and the original's top + r·spacing, bit for bit.
  for (PinMode mode : {PinMode::top, PinMode::bottom, PinMode::top_bottom, PinMode::corners, PinMode::none}) {
    SimDef old = default_scene();
    old.cloth.pin = mode;
    const Cloth c(old.cloth, old.world, 0.0f);
    EXPECT_EQ(c.rows(), old.cloth.rows);
    for (int r = 0; r < c.rows(); ++r) {
      ASSERT_EQ(bits(c.rest_y[c.slot(r, 7)]), bits(old.cloth.top + static_cast<float>(r) * old.cloth.spacing));
    }
  }
}

// Many substeps with strong gravity and pointers pushing along the floor and through the
// middle (pushing the bottom row down into the floor, and up), then tearing across it:
// the pinned bottom row never leaves the floor line.
TEST(FloorPin, BottomRowStaysOnTheFloorUnderGravityAndPushingPointers) {
  for (PinMode mode : {PinMode::floor, PinMode::top_floor}) {
    for (const Layout& l : kLayouts) {
      SCOPED_TRACE(std::string(l.name) + (mode == PinMode::floor ? " floor" : " top+floor"));
      SimDef def = floor_scene(mode, l);
      def.step.gravity = 2000.0f;
      Simulation sim(def, 4);
      InlineExecutor exec;
      const float floor_y = floor_line(def.world);
      const float mid = (l.top + floor_y) / 2.0f;
      for (const auto& s : sweep(0, 0, 1500 * kMs, floor_y - 2.0f, 100.0f, 540.0f)) sim.push(s);
      for (const auto& s : sweep(1, 0, 1500 * kMs, mid, 540.0f, 100.0f)) sim.push(s);
      // A push straight down onto the floor row, and one dragging up out of it.
      for (std::int64_t t = 0; t <= 1000 * kMs; t += 33 * kMs) {
        PointerSample down;
        down.source = 2;
        down.time_ns = 1500 * kMs + t;
        down.x = 320.0f;
        down.y = floor_y - 40.0f + static_cast<float>(t / kMs) * 0.05f;
        sim.push(down);
        PointerSample up = down;
        up.source = 3;
        up.x = 200.0f;
        up.y = floor_y - static_cast<float>(t / kMs) * 0.1f;
        sim.push(up);
      }
      for (const auto& s : sweep(1, 2600 * kMs, 400 * kMs, floor_y - 1.0f, 540.0f, 100.0f, PointerAction::tear)) {
        sim.push(s);
      }
      for (int i = 0; i < 1000; ++i) {
        sim.substep(exec);
        if (i % 100 == 99) expect_edges_fixed(sim.cloth(), def, "while running");
      }
      const ClothMetrics m = measure(sim.cloth());
      EXPECT_TRUE(m.finite);
      EXPECT_GT(m.mean_displacement, 1.0) << "the pointers and gravity must have moved the cloth";
      expect_edges_fixed(sim.cloth(), def, "after 1000 substeps");
    }
  }
}

// Hung from the rail and fixed on the floor, the slightly taut cloth settles without
// tearing and without leaving the plane between its two pinned rows.
TEST(FloorPin, TopPlusFloorSettlesWithoutTearing) {
  SimDef def = default_scene();
  def.cloth.pin = PinMode::top_floor;
  Simulation sim(def, 1);
  InlineExecutor exec;
  const double start_strain = measure(sim.cloth()).max_strain;
  EXPECT_LT(start_strain, 1.0 / 90.0 + 1e-6) << "at most one spacing of slack over 90 intervals";
  for (int i = 0; i < 2000; ++i) sim.substep(exec);
  const ClothMetrics m = measure(sim.cloth());
  EXPECT_TRUE(m.finite);
  EXPECT_EQ(m.links_alive, m.links_total);
  EXPECT_GE(m.bbox[1], def.cloth.top);
  EXPECT_LE(m.bbox[3], floor_line(def.world));
  expect_edges_fixed(sim.cloth(), def, "settled");
}

// The layout depends on the floor line, so in a floor mode a new world height or margin
// rebuilds the cloth onto the new floor; in the other modes it still does not.
TEST(FloorPin, ANewFloorLineRebuildsTheClothOnlyInTheFloorModes) {
  SimDef def = default_scene();
  def.cloth.pin = PinMode::top_floor;
  Simulation sim(def, 1);
  SimDef taller = def;
  taller.world.height = 600.0f;
  EXPECT_TRUE(rebuilds_cloth(def, taller));
  EXPECT_TRUE(sim.set_def(taller));
  EXPECT_EQ(sim.cloth().rows(), 115);  // 25 .. 599 at 5 px: 114.8
  expect_edges_fixed(sim.cloth(), taller, "after the rebuild");
  SimDef margin = taller;
  margin.world.margin = 4.0f;
  EXPECT_TRUE(rebuilds_cloth(taller, margin));

  SimDef top = default_scene();
  SimDef top_taller = top;
  top_taller.world.height = 600.0f;
  EXPECT_FALSE(rebuilds_cloth(top, top_taller));
}

}  // namespace
}  // namespace curtain::sim::testing
