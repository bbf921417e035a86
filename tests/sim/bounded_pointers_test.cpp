// The bounded pointer stage (StepScratch: only the cells whose box meets a pointer's
// reach are tested) against the reference that tests every particle for every pointer
// (no scratch): the same bits, substep after substep, for many influencing and tearing
// pointers, on both relaxation paths, with split work, with bounds off, and at the edge
// of the radius where float rounding decides.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "curtain/sim/cloth.hpp"
#include "curtain/sim/metrics.hpp"
#include "curtain/sim/step.hpp"
#include "scene.hpp"

namespace curtain::sim {
namespace {

using testing::SplitExecutor;

SimDef grid(int columns, int rows) {
  SimDef def;
  def.cloth.columns = columns;
  def.cloth.rows = rows;
  def.world.width = 5.0f * static_cast<float>(columns) * 1.6f + 2.0f;
  def.world.height = 5.0f * static_cast<float>(rows) * 1.8f + 25.0f;
  def.step.sleep = false;
  return def;
}

// `count` pointers on fixed circles spread over the cloth; every `tear_every`-th tears
// (0: none). Pointer i at substep n; some move fast enough to stretch links.
std::vector<PointerSegment> segments_at(const Cloth& c, int count, int tear_every, int n) {
  std::vector<PointerSegment> out;
  const float w = 5.0f * static_cast<float>(c.columns());
  const float h = 5.0f * static_cast<float>(c.rows());
  auto where = [&](int i, int t, float& x, float& y) {
    const float cx = c.rest_x[0] + w * (0.15f + 0.7f * static_cast<float>((i * 7) % count) / static_cast<float>(count));
    const float cy = c.rest_y[0] + h * (0.2f + 0.6f * static_cast<float>((i * 3) % count) / static_cast<float>(count));
    const float a = 0.09f * static_cast<float>(t * (1 + i % 3)) + static_cast<float>(i);
    x = cx + (20.0f + 4.0f * static_cast<float>(i % 5)) * std::cos(a);
    y = cy + 25.0f * std::sin(a);
  };
  for (int i = 0; i < count; ++i) {
    PointerSegment s{};
    where(i, n, s.from_x, s.from_y);
    where(i, n + 1, s.to_x, s.to_y);
    s.disp_x = s.to_x - s.from_x;
    s.disp_y = s.to_y - s.from_y;
    s.action = tear_every > 0 && i % tear_every == tear_every - 1 ? PointerAction::tear : PointerAction::influence;
    s.source = static_cast<std::uint32_t>(i);
    out.push_back(s);
  }
  return out;
}

struct Run {
  std::uint64_t hash;
  std::uint64_t torn;
  std::uint64_t sum_x_bits, sum_y_bits;
};

// Steps two copies of the cloth, one bounded and one full scan, and fails at the first
// substep where they differ (state or tear output, bit for bit).
void expect_same(const SimDef& def, Executor& bounded_exec, int pointers, int tear_every, int substeps,
                 const char* what) {
  const StepConstants k = StepConstants::from(def);
  Cloth bounded(def.cloth, def.world, k.gravity_h2);
  Cloth full = bounded;
  StepScratch scratch;
  scratch.fit(bounded);
  InlineExecutor one;
  std::uint64_t torn = 0;
  for (int n = 0; n < substeps; ++n) {
    const std::vector<PointerSegment> segs = segments_at(full, pointers, tear_every, n);
    const StepOutput a = step(bounded, StepContext{k, segs, bounded_exec, nullptr, &scratch});
    const StepOutput b = step(full, StepContext{k, segs, one});
    ASSERT_EQ(state_hash(bounded), state_hash(full)) << what << ", substep " << n;
    ASSERT_EQ(a.links_torn, b.links_torn) << what << ", substep " << n;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.torn_sum_x), std::bit_cast<std::uint64_t>(b.torn_sum_x)) << what;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.torn_sum_y), std::bit_cast<std::uint64_t>(b.torn_sum_y)) << what;
    ASSERT_EQ(a.moving_particles, b.moving_particles) << what;
    torn += a.links_torn;
  }
  if (tear_every > 0) {
    EXPECT_GT(torn, 0u) << what << ": the scene must tear to test the tear stage";
  }
  EXPECT_TRUE(scratch.boxes_valid || !def.world.bounds) << what;
}

TEST(BoundedPointers, SixteenPointersGiveTheFullScansBitsOnBothRelaxPaths) {
  InlineExecutor one;
  SplitExecutor two(2), three(3);
  // 81×57 relaxes set by set, 200×180 by wavefront bands.
  for (const auto& [c, r] : {std::pair{81, 57}, std::pair{200, 180}}) {
    const SimDef def = grid(c, r);
    expect_same(def, one, 16, 0, 60, "influence, one task");
    expect_same(def, two, 16, 0, 60, "influence, two tasks");
    expect_same(def, three, 16, 4, 60, "influence and tearing, three tasks");
  }
}

TEST(BoundedPointers, TearingPointersGiveTheFullScansBitsAndTallies) {
  SimDef def = grid(81, 57);
  def.tear.distance = 12.0f;  // tears by stretching too, in the same substeps
  InlineExecutor one;
  SplitExecutor two(2), seven(7);
  expect_same(def, one, 8, 1, 80, "every pointer tears");
  expect_same(def, two, 8, 2, 80, "half tear, two tasks");
  expect_same(def, seven, 8, 2, 80, "half tear, seven tasks");
}

TEST(BoundedPointers, WithoutBoundsThePointerStageMeasuresTheBoxes) {
  // No walls: the cloth falls out of the box, the bounds stage keeps no boxes and the
  // pointer stage must measure them (a stale box would miss the falling rows).
  SimDef def = grid(81, 57);
  def.world.bounds = false;
  def.cloth.pin = PinMode::corners;
  def.step.gravity = 3000.0f;
  SplitExecutor two(2);
  expect_same(def, two, 12, 3, 80, "bounds off");
}

TEST(BoundedPointers, CrumpledClothAndWideRadiiGiveTheFullScansBits) {
  // A big radius reaches many rows; pins at the corners let the rows sag and cross.
  SimDef def = grid(120, 90);
  def.cloth.pin = PinMode::corners;
  def.pointer.influence_radius = 60.0f;
  def.pointer.tear_radius = 20.0f;
  InlineExecutor one;
  expect_same(def, one, 10, 5, 120, "crumpled, wide radii");
}

TEST(BoundedPointers, PointersOutsideTheClothAndDegenerateSegmentsMatch) {
  SimDef def = grid(81, 57);
  const StepConstants k = StepConstants::from(def);
  Cloth bounded(def.cloth, def.world, k.gravity_h2);
  Cloth full = bounded;
  StepScratch scratch;
  scratch.fit(bounded);
  InlineExecutor one;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float x0 = bounded.rest_x[0], y0 = bounded.rest_y[0];
  const std::vector<PointerSegment> segs = {
      {x0 + 100, y0 + 100, x0 + 100, y0 + 100, 3, 1, PointerAction::influence, 0},    // still
      {-1e5f, -1e5f, -1e5f + 1, -1e5f, 1, 0, PointerAction::influence, 1},            // far away
      {x0 - 50, y0 + 50, x0 + 500, y0 + 50, 9, 0, PointerAction::influence, 2},       // across
      {nan, y0 + 20, x0 + 30, y0 + 20, 1, 1, PointerAction::influence, 3},            // NaN
      {inf, y0 + 20, x0 + 30, y0 + 20, 1, 1, PointerAction::tear, 4},                 // inf
      {x0 + 200, y0 + 60, x0 + 200 + 1e-30f, y0 + 60, 0, 0, PointerAction::tear, 5},  // tiny segment
      {x0 + 150, y0 + 150, x0 + 150, y0 + 150, 0, 0, PointerAction::none, 6},
  };
  for (int n = 0; n < 10; ++n) {
    step(bounded, StepContext{k, segs, one, nullptr, &scratch});
    step(full, StepContext{k, segs, one});
    ASSERT_EQ(state_hash(bounded), state_hash(full)) << "substep " << n;
  }
}

// Particles scattered at distances within a few ulps of the radius around segments of
// every direction and scale: the rows the bound keeps must hold every particle the full
// scan's float arithmetic calls a hit.
TEST(BoundedPointers, ParticlesAtTheRadiusEdgeAreNeverSkipped) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  SimDef def = grid(64, 64);
  def.world.bounds = false;  // so the scattered positions stay as placed
  def.step.gravity = 0.0f;
  for (const float scale : {1.0f, 300.0f, 2e4f}) {
    for (const float radius : {0.5f, 15.0f, 233.0f}) {
      def.pointer.influence_radius = radius;
      const StepConstants k = StepConstants::from(def);
      Cloth bounded(def.cloth, def.world, 0.0f);
      // Segments at random places and directions, each particle placed at about the
      // radius from a point of one of them, nudged by a few ulps either way.
      std::vector<PointerSegment> segs;
      for (int s = 0; s < 8; ++s) {
        PointerSegment p{};
        p.from_x = scale * unit(rng);
        p.from_y = scale * unit(rng);
        const float len = unit(rng) < 0.5f ? 0.0f : radius * 3.0f * unit(rng);
        const float a = 6.2831853f * unit(rng);
        p.to_x = p.from_x + len * std::cos(a);
        p.to_y = p.from_y + len * std::sin(a);
        p.disp_x = 1.0f;
        p.action = PointerAction::influence;
        segs.push_back(p);
      }
      // Each band of 4 rows (a row of cells) a tight cluster at one spot about the radius
      // from its segment, so its boxes lie right at the edge of the segment's reach.
      float cx = 0.0f, cy = 0.0f;
      for (int r = 0; r < bounded.rows(); ++r) {
        if (r % StepScratch::kBandRows == 0) {
          const PointerSegment& p = segs[static_cast<std::size_t>(r / StepScratch::kBandRows) % segs.size()];
          const float t = unit(rng) < 0.3f ? (unit(rng) < 0.5f ? 0.0f : 1.0f) : unit(rng);
          // Around a still pointer, along an axis: where its reach's box is tight.
          const bool still = p.to_x == p.from_x && p.to_y == p.from_y;
          const float a =
              still ? 1.5707963f * static_cast<float>(static_cast<int>(unit(rng) * 4.0f)) : 6.2831853f * unit(rng);
          cx = p.from_x + t * (p.to_x - p.from_x) + radius * std::cos(a);
          cy = p.from_y + t * (p.to_y - p.from_y) + radius * std::sin(a);
        }
        for (int col = 0; col < bounded.columns(); ++col) {
          float x = cx, y = cy;
          for (int u = static_cast<int>(unit(rng) * 9.0f) - 4; u != 0; u += u > 0 ? -1 : 1) {
            x = std::nextafter(x, u > 0 ? 1e30f : -1e30f);
          }
          for (int u = static_cast<int>(unit(rng) * 9.0f) - 4; u != 0; u += u > 0 ? -1 : 1) {
            y = std::nextafter(y, u > 0 ? 1e30f : -1e30f);
          }
          const std::size_t i = bounded.slot(r, col);
          bounded.x[i] = bounded.prev_x[i] = x;
          bounded.y[i] = bounded.prev_y[i] = y;
        }
      }
      Cloth full = bounded;
      StepScratch scratch;
      scratch.fit(bounded);  // stale by construction: the stage measures the boxes
      InlineExecutor one;
      StepOutput a, b;
      stages::pointers(bounded, StepContext{k, segs, one, nullptr, &scratch}, a);
      stages::pointers(full, StepContext{k, segs, one}, b);
      std::size_t hits = 0;
      for (std::size_t i = 0; i < full.particle_count(); ++i) {
        ASSERT_EQ(std::bit_cast<std::uint32_t>(bounded.prev_x[i]), std::bit_cast<std::uint32_t>(full.prev_x[i]))
            << "scale " << scale << " radius " << radius << " particle " << i;
        hits += full.prev_x[i] != full.x[i] ? 1 : 0;
      }
      // Some inside, some outside: the edge really is exercised.
      EXPECT_GT(hits, 0u) << scale << " " << radius;
      EXPECT_LT(hits, full.particle_count()) << scale << " " << radius;
    }
  }
}

TEST(BoundedPointers, TheBoxesHoldTheirParticlesAndAStaleBoxMisses) {
  SimDef def = grid(81, 57);
  const StepConstants k = StepConstants::from(def);
  Cloth c(def.cloth, def.world, k.gravity_h2);
  StepScratch scratch;
  scratch.fit(c);
  InlineExecutor one;
  // A substep without pointers keeps no boxes; one with a pointer (here far away) does.
  step(c, StepContext{k, {}, one, nullptr, &scratch});
  EXPECT_FALSE(scratch.boxes_valid);
  const PointerSegment far{-1e5f, -1e5f, -1e5f, -1e5f, 1, 1, PointerAction::influence, 0};
  step(c, StepContext{k, std::span<const PointerSegment>(&far, 1), one, nullptr, &scratch});
  ASSERT_TRUE(scratch.boxes_valid);
  // 57 rows in bands of kBandRows; 41 even slots in cells of kCellSlots.
  constexpr int kRows = StepScratch::kBandRows, kSlots = StepScratch::kCellSlots;
  const std::size_t per_band = static_cast<std::size_t>((41 + kSlots - 1) / kSlots);
  ASSERT_EQ(scratch.bands.size(), static_cast<std::size_t>((57 + kRows - 1) / kRows));
  ASSERT_EQ(scratch.cells.size(), scratch.bands.size() * per_band);
  auto inside = [](const StepScratch::Box& b, float x, float y) {
    return b.min_x <= x && x <= b.max_x && b.min_y <= y && y <= b.max_y;
  };
  for (int r = 0; r < c.rows(); ++r) {
    for (int col = 0; col < c.columns(); ++col) {
      const std::size_t i = c.slot(r, col);
      const std::size_t band = static_cast<std::size_t>(r / kRows);
      const std::size_t cell = band * per_band + static_cast<std::size_t>(col / (2 * kSlots));
      EXPECT_TRUE(inside(scratch.cells[cell], c.x[i], c.y[i])) << r << "," << col;
      EXPECT_TRUE(inside(scratch.bands[band], c.x[i], c.y[i])) << r << "," << col;
    }
  }
  // Tight: a hanging cloth's cell spans its own rows and columns, not the cloth.
  EXPECT_EQ(scratch.cells[0].min_y, c.y[c.slot(0, 0)]);
  EXPECT_LT(scratch.cells[0].max_y, c.y[c.slot(kRows, 0)]);
  EXPECT_GT(scratch.cells[1].min_x, c.x[c.slot(0, 2 * kSlots - 1)]);

  // Row 40 moved up under a pointer without invalidate(): its stale box misses it, and
  // measured again it is hit.
  Cloth moved = c;
  const float py = c.y[c.slot(2, 0)];
  for (int col = 0; col < c.columns(); ++col) moved.y[moved.slot(40, col)] = py;
  const PointerSegment seg{c.x[c.slot(2, 40)], py, c.x[c.slot(2, 40)] + 1.0f, py, 5, 0, PointerAction::influence, 0};
  Cloth stale = moved;
  StepOutput o;
  stages::pointers(stale, StepContext{k, std::span<const PointerSegment>(&seg, 1), one, nullptr, &scratch}, o);
  EXPECT_EQ(stale.prev_x[stale.slot(40, 40)], moved.prev_x[moved.slot(40, 40)]) << "the stale box skipped row 40";
  scratch.invalidate();
  stages::pointers(moved, StepContext{k, std::span<const PointerSegment>(&seg, 1), one, nullptr, &scratch}, o);
  EXPECT_NE(moved.prev_x[moved.slot(40, 40)], stale.prev_x[stale.slot(40, 40)]) << "measured again, it is hit";
}

constexpr StepScratch::Box kEmptyBox{std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                                     std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};

// The box of cell g of `band`, as keep_boxes promises it: the min and max over the band's
// rows of the slots [16g, 16g + 16) of each half row, or for a half's last, partial cell
// the 16 slots ending at the half's end (all of them when the half has fewer).
StepScratch::Box expected_cell(const Cloth& c, int band, int g) {
  constexpr int kSlots = StepScratch::kCellSlots;
  StepScratch::Box box = kEmptyBox;
  const int rows_end = std::min(c.rows(), (band + 1) * StepScratch::kBandRows);
  for (int r = band * StepScratch::kBandRows; r < rows_end; ++r) {
    const std::size_t row = static_cast<std::size_t>(r) * static_cast<std::size_t>(c.columns());
    for (const auto& [first, n] : {std::pair{std::size_t{0}, c.even_count()},
                                   std::pair{static_cast<std::size_t>(c.even_count()), c.columns() - c.even_count()}}) {
      const int full = n / kSlots;
      if (g > full || (g == full && full * kSlots == n)) continue;
      const int begin = g < full ? g * kSlots : std::max(0, n - kSlots), end = g < full ? begin + kSlots : n;
      for (int s = begin; s < end; ++s) {
        const std::size_t i = row + first + static_cast<std::size_t>(s);
        box = {std::min(box.min_x, c.x[i]), std::max(box.max_x, c.x[i]), std::min(box.min_y, c.y[i]),
               std::max(box.max_y, c.y[i])};
      }
    }
  }
  return box;
}

void expect_box(const StepScratch::Box& got, const StepScratch::Box& want, const std::string& what) {
  EXPECT_EQ(got.min_x, want.min_x) << what;
  EXPECT_EQ(got.max_x, want.max_x) << what;
  EXPECT_EQ(got.min_y, want.min_y) << what;
  EXPECT_EQ(got.max_y, want.max_y) << what;
}

// Measured boxes are tight and whole: one particle at a time is pushed out past the rest
// in each direction, so each of the 16 lanes a cell folds holds each extreme in turn, in
// the full cells, the last partial cell and a half row shorter than one cell.
TEST(BoundedPointers, EachBoxIsExactlyItsParticlesBoundsWhicheverLaneHoldsTheExtreme) {
  for (const auto& [columns, rows] : {std::pair{81, 9}, std::pair{21, 6}}) {
    const SimDef def = grid(columns, rows);
    const StepConstants k = StepConstants::from(def);
    Cloth c(def.cloth, def.world, k.gravity_h2);
    StepScratch scratch;
    scratch.fit(c);
    InlineExecutor one;
    const PointerSegment far{-1e5f, -1e5f, -1e5f, -1e5f, 1, 1, PointerAction::influence, 0};
    const StepContext context{k, std::span<const PointerSegment>(&far, 1), one, nullptr, &scratch};
    const int band = 1, cells = StepScratch::cells_per_band(c);
    for (int col = 0; col < columns; ++col) {
      const int r = band * StepScratch::kBandRows + col % 2;
      const std::size_t i = c.slot(r, col);
      for (const auto& [dx, dy] :
           {std::pair{-500.0f, 0.0f}, std::pair{500.0f, 0.0f}, std::pair{0.0f, -500.0f}, std::pair{0.0f, 500.0f}}) {
        const float x = c.x[i], y = c.y[i];
        c.x[i] += dx;
        c.y[i] += dy;
        scratch.invalidate();
        StepOutput o;
        stages::pointers(c, context, o);
        ASSERT_TRUE(scratch.boxes_valid);
        const std::string what = std::to_string(columns) + " columns, column " + std::to_string(col) + " moved by (" +
                                 std::to_string(dx) + ", " + std::to_string(dy) + ")";
        StepScratch::Box whole = kEmptyBox;
        for (int g = 0; g < cells; ++g) {
          const StepScratch::Box want = expected_cell(c, band, g);
          expect_box(scratch.cells[static_cast<std::size_t>(band * cells + g)], want,
                     what + ", cell " + std::to_string(g));
          whole = {std::min(whole.min_x, want.min_x), std::max(whole.max_x, want.max_x),
                   std::min(whole.min_y, want.min_y), std::max(whole.max_y, want.max_y)};
        }
        expect_box(scratch.bands[static_cast<std::size_t>(band)], whole, what + ", its band");
        c.x[i] = x;
        c.y[i] = y;
      }
    }
  }
}

TEST(BoundedPointers, ScratchOfAnotherClothFallsBackToTheFullScan) {
  SimDef def = grid(81, 57);
  const StepConstants k = StepConstants::from(def);
  Cloth c(def.cloth, def.world, k.gravity_h2);
  Cloth full = c;
  StepScratch scratch;
  scratch.fit(Cloth(grid(40, 30).cloth, def.world, k.gravity_h2));
  ASSERT_FALSE(scratch.fits(c));
  InlineExecutor one;
  const std::vector<PointerSegment> segs = segments_at(c, 6, 3, 0);
  step(c, StepContext{k, segs, one, nullptr, &scratch});
  step(full, StepContext{k, segs, one});
  EXPECT_EQ(state_hash(c), state_hash(full));
}

}  // namespace
}  // namespace curtain::sim
