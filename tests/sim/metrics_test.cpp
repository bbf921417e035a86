// measure() on a small cloth moved by hand: each figure exactly, so a change to how one is
// summed, which links count or which particles are skipped shows.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "curtain/sim/cloth.hpp"
#include "curtain/sim/metrics.hpp"
#include "curtain/sim/sim_def.hpp"

namespace curtain::sim {
namespace {

// 4 columns by 3 rows, 10 px apart, the top row pinned: 12 particles, 3 x 3 horizontal and
// 4 x 2 vertical links.
Cloth small_cloth() {
  ClothDef def;
  def.columns = 4;
  def.rows = 3;
  def.spacing = 10.0f;
  def.pin = PinMode::top;
  return Cloth(def, WorldDef{}, 0.0f);
}

TEST(Measure, AClothAtRestHasItsLayoutsBoxAndNoStrainOrDisplacement) {
  const Cloth c = small_cloth();
  const ClothMetrics m = measure(c);
  EXPECT_EQ(m.particles, 12u);
  EXPECT_EQ(m.pinned, 4u);
  EXPECT_EQ(m.links_total, 17u);
  EXPECT_EQ(m.links_alive, 17u);
  EXPECT_TRUE(m.finite);
  const std::size_t first = c.slot(0, 0), last = c.slot(2, 3);
  EXPECT_EQ(m.bbox[0], c.x[first]);
  EXPECT_EQ(m.bbox[1], c.y[first]);
  EXPECT_EQ(m.bbox[2], c.x[last]);
  EXPECT_EQ(m.bbox[3], c.y[last]);
  EXPECT_NEAR(m.bbox[2] - m.bbox[0], 30.0, 1e-4);
  EXPECT_NEAR(m.bbox[3] - m.bbox[1], 20.0, 1e-4);
  EXPECT_NEAR(m.max_strain, 0.0, 1e-6);
  EXPECT_NEAR(m.rms_strain, 0.0, 1e-6);
  EXPECT_EQ(m.mean_displacement, 0.0);
}

// The bottom-right corner moved by (3, 4): 5 px of displacement over 12 particles, and its
// two links stretched to sqrt(13² + 4²) and sqrt(3² + 14²).
TEST(Measure, OneMovedParticleStrainsItsTwoLinksAndATornLinkNoLongerCounts) {
  Cloth c = small_cloth();
  const std::size_t corner = c.slot(2, 3);
  c.x[corner] += 3.0f;
  c.y[corner] += 4.0f;
  const double across = (std::sqrt(185.0) - 10.0) / 10.0, down = (std::sqrt(205.0) - 10.0) / 10.0;
  ClothMetrics m = measure(c);
  EXPECT_NEAR(m.mean_displacement, 5.0 / 12.0, 1e-6);
  EXPECT_NEAR(m.max_strain, down, 1e-5);
  EXPECT_NEAR(m.rms_strain, std::sqrt((across * across + down * down) / 17.0), 1e-5);
  EXPECT_EQ(m.bbox[2], c.x[corner]);
  EXPECT_EQ(m.bbox[3], c.y[corner]);

  c.vertical_alive[c.vertical_link_slot(1, 3)] = 0.0f;
  m = measure(c);
  EXPECT_EQ(m.links_total, 17u);
  EXPECT_EQ(m.links_alive, 16u);
  EXPECT_NEAR(m.max_strain, across, 1e-5) << "the torn link's strain is not counted";
  EXPECT_NEAR(m.rms_strain, std::sqrt(across * across / 16.0), 1e-5) << "over the 16 live links";
}

// A particle with a coordinate that is not finite clears `finite` and stays out of the box
// and the displacement (whose mean still divides by every particle). Here it is also 50 px
// right of its column, which the box would show. A link's strain is measured from the
// positions alone: a NaN position's links are skipped, a NaN previous position's are not.
TEST(Measure, ANonFiniteParticleIsFlaggedAndLeftOutOfTheBoxAndTheMean) {
  for (const bool previous : {false, true}) {
    Cloth c = small_cloth();
    const ClothMetrics rest = measure(c);
    const std::size_t corner = c.slot(2, 3), moved = c.slot(2, 0);
    (previous ? c.prev_y[corner] : c.y[corner]) = std::numeric_limits<float>::quiet_NaN();
    c.x[corner] += 50.0f;
    c.x[moved] -= 6.0f;
    const ClothMetrics m = measure(c);
    EXPECT_FALSE(m.finite) << previous;
    EXPECT_EQ(m.bbox[0], c.x[moved]) << previous;
    EXPECT_EQ(m.bbox[2], c.x[c.slot(0, 3)]) << previous;
    EXPECT_EQ(m.bbox[3], rest.bbox[3]) << "the bottom row still holds finite particles";
    EXPECT_NEAR(m.mean_displacement, 6.0 / 12.0, 1e-6) << previous;
    // The moved particle's link across is 16 px for 10; the corner's, 60 px.
    EXPECT_NEAR(m.max_strain, previous ? 5.0 : 0.6, 1e-5) << previous;
  }
}

}  // namespace
}  // namespace curtain::sim
