// Every vector target gives the same bits. The kernels one by one, on every target this
// CPU runs, against the scalar rule they implement (the plain loops below, the step's
// arithmetic as it was written before the kernels were vectorised by hand) on the edge
// cases: zero-length links, pinned ends, links that break in the same pass, runs shorter
// than a vector, unaligned starts, denormals, NaN. Then whole scenes (hands, tears, pins,
// grids narrower than a vector) hashed on every target and with several threads.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "curtain/sim/metrics.hpp"
#include "curtain/sim/simd.hpp"
#include "curtain/sim/simulation.hpp"
#include "kernels.hpp"
#include "tests/sim/scene.hpp"

#ifdef CURTAIN_TEST_AGAINST_HWY
#include "hwy/targets.h"
#endif

namespace curtain::sim {
// gtest prints a target by its name.
void PrintTo(SimdTarget target, std::ostream* os) { *os << simd_target_name(target); }
}  // namespace curtain::sim

namespace curtain::sim::testing {
namespace {

std::string target_name(const ::testing::TestParamInfo<SimdTarget>& info) {
  return std::string(simd_target_name(info.param));
}

// Equal bits; two NaNs count as equal (which NaN an operation returns is the hardware's:
// x86 and Arm make different ones, and the sim never makes one from finite input).
bool same(float a, float b) {
  return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b) || (std::isnan(a) && std::isnan(b));
}

::testing::AssertionResult same_arrays(const std::vector<float>& got, const std::vector<float>& want,
                                       const char* what) {
  if (got.size() != want.size()) return ::testing::AssertionFailure() << what << ": sizes differ";
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (!same(got[i], want[i])) {
      return ::testing::AssertionFailure()
             << what << "[" << i << "] = " << got[i] << " (0x" << std::hex << std::bit_cast<std::uint32_t>(got[i])
             << "), want " << want[i] << " (0x" << std::bit_cast<std::uint32_t>(want[i]) << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

// A small deterministic generator, the same on every platform.
class Lcg {
 public:
  explicit Lcg(std::uint32_t seed) : s_(seed) {}
  float uniform(float lo, float hi) {
    s_ = s_ * 1664525u + 1013904223u;
    return lo + (hi - lo) * static_cast<float>(s_ >> 8) / 16777216.0f;
  }

 private:
  std::uint32_t s_;
};

// Run lengths: empty, shorter than every vector, around 4, 8, 16 and 64 lanes, longer.
const std::vector<int> kRunLengths = {0, 1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 33, 63, 64, 65, 130};
// Starts 0..3 floats into an array: unaligned for every vector width.
constexpr int kOffsets = 4;

TEST(SimdTargets, ScalarIsAlwaysThereAndAutoPicksTheBest) {
  const std::vector<SimdTarget> available = available_simd_targets();
  ASSERT_FALSE(available.empty());
  EXPECT_EQ(available.back(), SimdTarget::scalar);
  EXPECT_EQ(resolve_simd_target(SimdTarget::automatic), available.front());
  EXPECT_TRUE(simd_target_available(SimdTarget::automatic));
  for (const SimdTarget t : available) {
    EXPECT_EQ(resolve_simd_target(t), t);
    EXPECT_EQ(kernels_for(t).target, t) << simd_target_name(t);
    EXPECT_EQ(parse_simd_target(simd_target_name(t)), t);
  }
  for (const SimdTargetName& n : kSimdTargetNames) {
    EXPECT_EQ(parse_simd_target(n.name), n.target);
    if (!simd_target_available(n.target)) {
      EXPECT_EQ(resolve_simd_target(n.target), available.front()) << "an unavailable target falls back: " << n.name;
    }
  }
  EXPECT_FALSE(parse_simd_target("avx1024").has_value());
  // The other architecture's targets are not built.
#if defined(__x86_64__)
  EXPECT_FALSE(kernels_built(SimdTarget::neon));
  EXPECT_TRUE(simd_target_available(SimdTarget::sse2)) << "every x86-64 CPU runs the baseline";
#elif defined(__aarch64__)
  EXPECT_FALSE(kernels_built(SimdTarget::avx2));
  EXPECT_TRUE(simd_target_available(SimdTarget::neon)) << "every aarch64 CPU runs NEON";
#endif
}

#ifdef CURTAIN_TEST_AGAINST_HWY
// The sim's own CPU check (simd.cpp) agrees with Highway's (libhwy's SupportedTargets) on
// this machine. Highway also asks for AES and CLMUL from its SSE4 and AVX targets, which
// the kernels do not use; every CPU with AVX2 has them, and so does this test's host.
TEST(SimdTargets, DetectionAgreesWithHighway) {
  const std::int64_t hwy = hwy::SupportedTargets();
  EXPECT_EQ(simd_target_available(SimdTarget::avx512), (hwy & HWY_AVX3) != 0);
  EXPECT_EQ(simd_target_available(SimdTarget::avx2), (hwy & HWY_AVX2) != 0);
  EXPECT_EQ(simd_target_available(SimdTarget::sse4), (hwy & HWY_SSE4) != 0);
}
#endif

class Kernel : public ::testing::TestWithParam<SimdTarget> {
 protected:
  const Kernels& k() const { return kernels_for(GetParam()); }
};
INSTANTIATE_TEST_SUITE_P(Available, Kernel, ::testing::ValuesIn(available_simd_targets()), target_name);

// ---- relax ---------------------------------------------------------------------------

// The rule (the step's relaxation loop before the kernels): one link at a time.
bool relax_rule(float* ax, float* ay, const float* aw, float* bx, float* by, const float* bw, LinkFlag* alive, int n,
                const RelaxConstants& k, bool tear, bool weighted) {
  bool broke = false;
  for (int i = 0; i < n; ++i) {
    const float dx = ax[i] - bx[i];
    const float dy = ay[i] - by[i];
    const float d = std::sqrt(dx * dx + dy * dy);
    LinkFlag live = alive[i];
    if (tear) {
      const bool breaks = live != 0.0f && d > k.tear_distance;
      if (breaks) {
        alive[i] = kJustTorn;
        broke = true;
      }
      live = breaks ? 0.0f : live;
    }
    const float wa = weighted ? aw[i] : 1.0f;
    const float wb = weighted ? bw[i] : 1.0f;
    const float denom = d * (wa + wb);
    const bool solve = live != 0.0f && denom > 0.0f;
    const float f = solve ? (k.rest - d) / (solve ? denom : 1.0f) * k.stiffness : 0.0f;
    const float fa = wa * f;
    const float fb = wb * f;
    const float nax = ax[i] + dx * fa, nay = ay[i] + dy * fa;
    const float nbx = bx[i] - dx * fb, nby = by[i] - dy * fb;
    ax[i] = wa > 0.0f ? nax : ax[i];
    ay[i] = wa > 0.0f ? nay : ay[i];
    bx[i] = wb > 0.0f ? nbx : bx[i];
    by[i] = wb > 0.0f ? nby : by[i];
  }
  return broke;
}

// The approximate rule (LinkSolve::approximate, Jakobsen's): no square root; k.rest and
// k.tear_distance hold the squares of the rest length and the tear distance.
bool relax_approximate_rule(float* ax, float* ay, const float* aw, float* bx, float* by, const float* bw,
                            LinkFlag* alive, int n, const RelaxConstants& k, bool tear, bool weighted) {
  bool broke = false;
  for (int i = 0; i < n; ++i) {
    const float dx = ax[i] - bx[i];
    const float dy = ay[i] - by[i];
    const float length2 = dx * dx + dy * dy;
    LinkFlag live = alive[i];
    if (tear) {
      const bool breaks = live != 0.0f && length2 > k.tear_distance;
      if (breaks) {
        alive[i] = kJustTorn;
        broke = true;
      }
      live = breaks ? 0.0f : live;
    }
    const float wa = weighted ? aw[i] : 1.0f;
    const float wb = weighted ? bw[i] : 1.0f;
    const float denom = (length2 + k.rest) * (wa + wb);
    const bool solve = live != 0.0f && denom > 0.0f && length2 > 0.0f;
    const float f = solve ? (k.rest - length2) / denom * k.stiffness : 0.0f;
    const float fa = wa * f;
    const float fb = wb * f;
    const float nax = ax[i] + dx * fa, nay = ay[i] + dy * fa;
    const float nbx = bx[i] - dx * fb, nby = by[i] - dy * fb;
    ax[i] = wa > 0.0f ? nax : ax[i];
    ay[i] = wa > 0.0f ? nay : ay[i];
    bx[i] = wb > 0.0f ? nbx : bx[i];
    by[i] = wb > 0.0f ? nby : by[i];
  }
  return broke;
}

struct LinkArrays {
  std::vector<float> ax, ay, aw, bx, by, bw, alive;
  LinkRun run(int offset, int n, bool weighted) {
    return LinkRun{ax.data() + offset,
                   ay.data() + offset,
                   weighted ? aw.data() + offset : nullptr,
                   bx.data() + offset,
                   by.data() + offset,
                   weighted ? bw.data() + offset : nullptr,
                   alive.data() + offset,
                   n};
  }
};

// Links of every kind in turn: stretched, compressed, zero length (coincident ends), a
// pinned, b pinned, both pinned, dead, longer than the tear distance (several in a row,
// so some vectors break more than one), a denormal length (1e-20: its square is
// subnormal, which flush-to-zero would make 0 and leave the link uncorrected), a NaN end
// and an end far away.
LinkArrays links(int size, bool weighted, std::uint32_t seed) {
  LinkArrays a;
  Lcg rng(seed);
  for (int i = 0; i < size; ++i) {
    float ax = rng.uniform(0.0f, 600.0f), ay = rng.uniform(0.0f, 400.0f);
    float len = rng.uniform(5.5f, 9.0f), angle = rng.uniform(0.0f, 6.2831853f);
    float aw = 1.0f, bw = 1.0f, alive = 1.0f;
    switch (i % 13) {
      case 1:
        len = rng.uniform(0.5f, 4.5f);
        break;
      case 2:
        len = 0.0f;
        break;
      case 3:
        aw = 0.0f;
        break;
      case 4:
        bw = 0.0f;
        break;
      case 5:
        aw = bw = 0.0f;
        break;
      case 6:
        alive = 0.0f;
        break;
      case 7:
      case 8:
      case 9:
        len = rng.uniform(51.0f, 90.0f);
        break;
      case 10:
        ax = 1e-20f;
        ay = 0.0f;
        len = 1e-20f;
        angle = 0.0f;
        break;
      case 11:
        ax = std::numeric_limits<float>::quiet_NaN();
        break;
      case 12:
        len = 1e6f;
        break;
      default:
        break;
    }
    if (!weighted) aw = bw = 1.0f;  // the unweighted kernels serve rows without pins
    a.ax.push_back(ax);
    a.ay.push_back(ay);
    a.bx.push_back(i % 13 == 10 ? 0.0f : ax - len * std::cos(angle));
    a.by.push_back(i % 13 == 10 ? 0.0f : ay - len * std::sin(angle));
    a.aw.push_back(aw);
    a.bw.push_back(bw);
    a.alive.push_back(alive);
  }
  return a;
}

void expect_relax_matches_rule(const Kernels& kernels, bool tear, bool weighted, bool approximate = false) {
  // The approximate kernels take the squares of the rest length and the tear distance.
  const RelaxConstants k = approximate ? RelaxConstants{25.0f, 0.8f, 2500.0f} : RelaxConstants{5.0f, 0.8f, 50.0f};
  auto* const exact = tear ? (weighted ? kernels.relax_tear_weighted : kernels.relax_tear)
                           : (weighted ? kernels.relax_weighted : kernels.relax);
  auto* const approximated = tear
                                 ? (weighted ? kernels.relax_approximate_tear_weighted : kernels.relax_approximate_tear)
                                 : (weighted ? kernels.relax_approximate_weighted : kernels.relax_approximate);
  auto* const kernel = approximate ? approximated : exact;
  auto* const rule = approximate ? relax_approximate_rule : relax_rule;
  for (const int n : kRunLengths) {
    for (int offset = 0; offset < kOffsets; ++offset) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", offset " + std::to_string(offset));
      const std::uint32_t seed = static_cast<std::uint32_t>(n * 7 + offset);
      LinkArrays got = links(offset + n + 1, weighted, seed);
      LinkArrays want = got;
      const bool got_broke = kernel(got.run(offset, n, weighted), k);
      const LinkRun w = want.run(offset, n, weighted);
      const bool want_broke = rule(w.ax, w.ay, w.aw, w.bx, w.by, w.bw, w.alive, n, k, tear, weighted);
      EXPECT_EQ(got_broke, want_broke);
      // The arrays past the run (and before it) must be untouched: compared whole.
      EXPECT_TRUE(same_arrays(got.ax, want.ax, "ax"));
      EXPECT_TRUE(same_arrays(got.ay, want.ay, "ay"));
      EXPECT_TRUE(same_arrays(got.bx, want.bx, "bx"));
      EXPECT_TRUE(same_arrays(got.by, want.by, "by"));
      EXPECT_TRUE(same_arrays(got.alive, want.alive, "alive"));
    }
  }
}

TEST_P(Kernel, RelaxMatchesTheRule) { expect_relax_matches_rule(k(), false, false); }
TEST_P(Kernel, RelaxWeightedMatchesTheRule) { expect_relax_matches_rule(k(), false, true); }
TEST_P(Kernel, RelaxWithTearTestMatchesTheRule) { expect_relax_matches_rule(k(), true, false); }
TEST_P(Kernel, RelaxWeightedWithTearTestMatchesTheRule) { expect_relax_matches_rule(k(), true, true); }
TEST_P(Kernel, ApproximateRelaxMatchesItsRule) { expect_relax_matches_rule(k(), false, false, true); }
TEST_P(Kernel, ApproximateRelaxWeightedMatchesItsRule) { expect_relax_matches_rule(k(), false, true, true); }
TEST_P(Kernel, ApproximateRelaxWithTearTestMatchesItsRule) { expect_relax_matches_rule(k(), true, false, true); }
TEST_P(Kernel, ApproximateRelaxWeightedWithTearTestMatchesItsRule) { expect_relax_matches_rule(k(), true, true, true); }

// The approximate solve changes what the rule does, not only its bits: a link brought
// towards its rest length without a square root. At rest nothing moves; a link stretched
// to twice its length is pulled by (r² - 4r²)/(5r²) = -0.6 of its vector over both ends
// (the exact rule: -0.5); repeated passes bring it to rest.
TEST_P(Kernel, ApproximateSolveComesToRestAtTheRestLength) {
  std::vector<float> ax = {0.0f, 0.0f}, ay = {0.0f, 0.0f}, bx = {5.0f, 10.0f}, by = {0.0f, 0.0f}, alive = {1.0f, 1.0f};
  const LinkRun run{ax.data(), ay.data(), nullptr, bx.data(), by.data(), nullptr, alive.data(), 2};
  const RelaxConstants squared{25.0f, 1.0f, 2500.0f};
  k().relax_approximate(run, squared);
  EXPECT_EQ(ax[0], 0.0f) << "a link at rest does not move";
  EXPECT_EQ(bx[0], 5.0f);
  EXPECT_FLOAT_EQ(bx[1] - ax[1], 4.0f) << "10 px pulled by 0.6 of itself: 4 px";
  for (int pass = 0; pass < 20; ++pass) k().relax_approximate(run, squared);
  EXPECT_NEAR(bx[1] - ax[1], 5.0f, 1e-5f);
  // A zero-length link is skipped, as by the exact rule: no direction to push along.
  std::vector<float> zx = {3.0f}, zy = {4.0f}, zbx = {3.0f}, zby = {4.0f}, zalive = {1.0f};
  const LinkRun zero{zx.data(), zy.data(), nullptr, zbx.data(), zby.data(), nullptr, zalive.data(), 1};
  k().relax_approximate(zero, squared);
  EXPECT_EQ(zx[0], 3.0f);
  EXPECT_EQ(zbx[0], 3.0f);
}

TEST_P(Kernel, ASubnormalLengthIsCorrectedNotFlushedToZero) {
  // dx = 1e-20: dx² = 1e-40 is subnormal. Without flush-to-zero d is about 1e-20 (the
  // subnormal square keeps fewer bits) and the link is pushed apart to about the rest
  // length; with it d = 0 and nothing would move.
  std::vector<float> ax(20, 1e-20f), ay(20, 0.0f), bx(20, 0.0f), by(20, 0.0f), alive(20, 1.0f);
  const LinkRun run{ax.data(), ay.data(), nullptr, bx.data(), by.data(), nullptr, alive.data(), 20};
  k().relax(run, RelaxConstants{5.0f, 1.0f, 50.0f});
  for (int i = 0; i < 20; ++i) {
    EXPECT_NEAR(ax[i], 2.5f, 1e-4f) << i;
    EXPECT_NEAR(bx[i], -2.5f, 1e-4f) << i;
  }
}

TEST_P(Kernel, TearsWithinOneRunAreAllMarkedAndNotCorrected) {
  // Every other link of a run longer than the tear distance: each breaks (its flag is
  // kJustTorn), keeps its ends where they were, and the links between are corrected.
  constexpr int n = 37;
  std::vector<float> ax(n), ay(n, 0.0f), bx(n), by(n, 0.0f), alive(n, 1.0f);
  for (int i = 0; i < n; ++i) {
    ax[i] = static_cast<float>(i) * 200.0f;
    bx[i] = ax[i] + (i % 2 == 0 ? 60.0f : 6.0f);
  }
  const std::vector<float> ax0 = ax, bx0 = bx;
  const LinkRun run{ax.data(), ay.data(), nullptr, bx.data(), by.data(), nullptr, alive.data(), n};
  EXPECT_TRUE(k().relax_tear(run, RelaxConstants{5.0f, 1.0f, 50.0f}));
  for (int i = 0; i < n; ++i) {
    if (i % 2 == 0) {
      EXPECT_EQ(alive[i], kJustTorn) << i;
      EXPECT_EQ(ax[i], ax0[i]) << i;
      EXPECT_EQ(bx[i], bx0[i]) << i;
    } else {
      EXPECT_EQ(alive[i], 1.0f) << i;
      EXPECT_FLOAT_EQ(bx[i] - ax[i], 5.0f) << i;
    }
  }
  // A second pass breaks nothing more.
  for (float& a : alive) a = a == kJustTorn ? 0.0f : a;
  EXPECT_FALSE(k().relax_tear(run, RelaxConstants{5.0f, 1.0f, 50.0f}));
}

// ---- integrate, bounds, pointers -------------------------------------------------------

struct Particles {
  std::vector<float> x, y, px, py, w;
  ParticleArrays arrays() { return ParticleArrays{x.data(), y.data(), px.data(), py.data(), w.data()}; }
};

// Particles inside and outside the walls [1, 639] × [1, 479], far outside, on the walls,
// pinned (inside and outside), NaN and infinite, moving and still (velocity exactly the
// sleep threshold, just above, NaN).
Particles particles(int size, std::uint32_t seed) {
  Particles p;
  Lcg rng(seed);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < size; ++i) {
    float x = rng.uniform(-50.0f, 700.0f), y = rng.uniform(-50.0f, 530.0f);
    float vx = rng.uniform(-3.0f, 3.0f), vy = rng.uniform(-3.0f, 3.0f), w = 1.0f;
    switch (i % 11) {
      case 1:
        x = 1.0f;
        y = 479.0f;
        break;
      case 2:
        x = -5000.0f;
        y = 9000.0f;
        break;  // further out than the box is wide
      case 3:
        w = 0.0f;
        x = -20.0f;
        break;
      case 4:
        vx = 0.0075f;
        vy = -0.0075f;
        break;  // exactly the threshold: still
      case 5:
        vx = 0.0076f;
        vy = 0.0f;
        break;
      case 6:
        x = nan;
        break;
      case 7:
        vy = nan;
        break;
      case 8:
        y = inf;
        break;
      case 9:
        w = 0.0f;
        break;
      default:
        break;
    }
    p.x.push_back(x);
    p.y.push_back(y);
    p.px.push_back(x - vx);
    p.py.push_back(y - vy);
    p.w.push_back(w);
  }
  return p;
}

void expect_same_particles(const Particles& got, const Particles& want) {
  EXPECT_TRUE(same_arrays(got.x, want.x, "x"));
  EXPECT_TRUE(same_arrays(got.y, want.y, "y"));
  EXPECT_TRUE(same_arrays(got.px, want.px, "prev_x"));
  EXPECT_TRUE(same_arrays(got.py, want.py, "prev_y"));
}

std::uint32_t integrate_rule(Particles& p, int begin, int end, const IntegrateConstants& k) {
  std::uint32_t moving = 0;
  for (int i = begin; i < end; ++i) {
    const float xi = p.x[i], yi = p.y[i], pxi = p.px[i], pyi = p.py[i];
    const float vx = xi - pxi;
    const float vy = yi - pyi;
    const bool free = p.w[i] > 0.0f;
    const float nx = xi + vx * k.damping_factor;
    const float ny = yi + vy * k.damping_factor + k.gravity_h2;
    p.px[i] = free ? xi : pxi;
    p.py[i] = free ? yi : pyi;
    p.x[i] = free ? nx : xi;
    p.y[i] = free ? ny : yi;
    const bool is_still = std::fabs(vx) <= k.sleep_motion && std::fabs(vy) <= k.sleep_motion;
    moving += free && !is_still ? 1u : 0u;
  }
  return moving;
}

TEST_P(Kernel, IntegrateMatchesTheRule) {
  const IntegrateConstants c{0.99775f, 0.0441f, 0.0075f};
  for (const int n : kRunLengths) {
    for (int offset = 0; offset < kOffsets; ++offset) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", offset " + std::to_string(offset));
      Particles got = particles(offset + n + 1, static_cast<std::uint32_t>(n + 31 * offset));
      Particles want = got;
      EXPECT_EQ(k().integrate(got.arrays(), offset, offset + n, c), integrate_rule(want, offset, offset + n, c));
      expect_same_particles(got, want);
    }
  }
}

float reflect_rule(float v, float lo, float hi) {
  const float low = 2.0f * lo - v;
  const float high = 2.0f * hi - v;
  const float r = v < lo ? low : (v > hi ? high : v);
  const float at_least_lo = r < lo ? lo : r;
  return at_least_lo > hi ? hi : at_least_lo;
}

void bounds_rule(Particles& p, int begin, int end, const Walls& w) {
  for (int i = begin; i < end; ++i) {
    const bool free = p.w[i] > 0.0f;
    if (free && (p.x[i] < w.lo_x || p.x[i] > w.hi_x)) p.x[i] = reflect_rule(p.x[i], w.lo_x, w.hi_x);
    if (free && (p.y[i] < w.lo_y || p.y[i] > w.hi_y)) p.y[i] = reflect_rule(p.y[i], w.lo_y, w.hi_y);
  }
}

TEST_P(Kernel, BoundsMatchTheRule) {
  const Walls walls{1.0f, 639.0f, 1.0f, 479.0f};
  for (const int n : kRunLengths) {
    for (int offset = 0; offset < kOffsets; ++offset) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", offset " + std::to_string(offset));
      Particles got = particles(offset + n + 1, static_cast<std::uint32_t>(3 * n + offset));
      Particles want = got;
      k().bounds(got.arrays(), offset, offset + n, walls);
      bounds_rule(want, offset, offset + n, walls);
      expect_same_particles(got, want);
    }
  }
}

float distance2_rule(const SegmentGeometry& g, float px, float py) {
  const float qx = px - g.ax;
  const float qy = py - g.ay;
  float t = (qx * g.ex + qy * g.ey) * g.inv_len2;
  t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
  const float cx = qx - t * g.ex;
  const float cy = qy - t * g.ey;
  return cx * cx + cy * cy;
}

// A pointer of radius 15 from (300, 200) by (e_x, e_y) (zero: a still pointer).
SegmentGeometry segment(float ex, float ey) {
  const PointerSegment s{300.0f, 200.0f, 300.0f + ex, 200.0f + ey, 4.0f, -3.0f, PointerAction::influence, 0};
  return segment_geometry(s, 15.0f);
}

// Particles spread around the segment, most within 60 px, a few exactly on the radius.
Particles around_segment(int size, std::uint32_t seed) {
  Particles p = particles(size, seed);
  Lcg rng(seed + 1);
  for (int i = 0; i < size; ++i) {
    if (i % 11 == 6 || i % 11 == 8) continue;  // keep the NaN and the infinite one
    p.x[static_cast<std::size_t>(i)] = 300.0f + rng.uniform(-60.0f, 60.0f);
    p.y[static_cast<std::size_t>(i)] = 200.0f + rng.uniform(-60.0f, 60.0f);
    if (i % 11 == 10) {  // exactly 15 px from the still pointer's point
      p.x[static_cast<std::size_t>(i)] = 315.0f;
      p.y[static_cast<std::size_t>(i)] = 200.0f;
    }
  }
  return p;
}

TEST_P(Kernel, PointerInfluenceMatchesTheRule) {
  for (const SegmentGeometry g : {segment(30.0f, 10.0f), segment(0.0f, 0.0f)}) {
    for (const int n : kRunLengths) {
      for (int offset = 0; offset < kOffsets; ++offset) {
        SCOPED_TRACE("n = " + std::to_string(n) + ", offset " + std::to_string(offset));
        const float r2 = 225.0f, follow = 0.26f;
        Particles got = around_segment(offset + n + 1, static_cast<std::uint32_t>(n + 5 * offset));
        Particles want = got;
        k().influence(got.arrays(), offset, offset + n, g, r2);
        for (int i = offset; i < offset + n; ++i) {
          const bool hit = distance2_rule(g, want.x[i], want.y[i]) < r2 && want.w[i] > 0.0f;
          want.px[i] = hit ? want.x[i] - g.disp_x : want.px[i];
          want.py[i] = hit ? want.y[i] - g.disp_y : want.py[i];
        }
        expect_same_particles(got, want);

        Particles got_smooth = around_segment(offset + n + 1, static_cast<std::uint32_t>(n + 5 * offset));
        Particles want_smooth = got_smooth;
        k().influence_smooth(got_smooth.arrays(), offset, offset + n, g, r2, follow);
        const float inv_r2 = 1.0f / r2;
        for (int i = offset; i < offset + n; ++i) {
          Particles& p = want_smooth;
          const float u = 1.0f - distance2_rule(g, p.x[i], p.y[i]) * inv_r2;
          const float weight = u > 0.0f && p.w[i] > 0.0f ? u * u * follow : 0.0f;
          const float vx = p.x[i] - p.px[i];
          const float vy = p.y[i] - p.py[i];
          p.px[i] = weight > 0.0f ? p.x[i] - (vx + weight * (g.disp_x - vx)) : p.px[i];
          p.py[i] = weight > 0.0f ? p.y[i] - (vy + weight * (g.disp_y - vy)) : p.py[i];
        }
        expect_same_particles(got_smooth, want_smooth);

        std::vector<std::uint8_t> hit(static_cast<std::size_t>(offset + n + 1), 7);
        std::vector<std::uint8_t> want_hit = hit;
        k().mark_tear_hits(got.x.data(), got.y.data(), hit.data(), offset, offset + n, g, 64.0f);
        for (int i = offset; i < offset + n; ++i) want_hit[i] = distance2_rule(g, got.x[i], got.y[i]) < 64.0f ? 1 : 0;
        EXPECT_EQ(hit, want_hit);
      }
    }
  }
}

// Particles on the radius around both ends and the middle of a segment, just inside and
// just outside it: the reach box the kernels test first must never leave one out.
TEST_P(Kernel, PointersReachKeepsEveryParticleOnTheRadius) {
  for (const SegmentGeometry g : {segment(30.0f, 10.0f), segment(0.0f, 0.0f), segment(-0.001f, 200.0f)}) {
    Particles p;
    for (const float scale : {1.0f - 1e-6f, 1.0f, 1.0f + 1e-6f}) {
      for (const float along : {0.0f, 0.5f, 1.0f}) {
        for (int a = 0; a < 64; ++a) {
          const float angle = 6.2831853f * static_cast<float>(a) / 64.0f;
          const float r = 15.0f * scale;
          p.x.push_back(g.ax + along * g.ex + r * std::cos(angle));
          p.y.push_back(g.ay + along * g.ey + r * std::sin(angle));
          p.px.push_back(p.x.back());
          p.py.push_back(p.y.back());
          p.w.push_back(1.0f);
        }
      }
    }
    const int n = static_cast<int>(p.x.size());
    Particles got = p, want = p, got_smooth = p, want_smooth = p;
    k().influence(got.arrays(), 0, n, g, 225.0f);
    k().influence_smooth(got_smooth.arrays(), 0, n, g, 225.0f, 0.26f);
    int hits = 0;
    for (int i = 0; i < n; ++i) {
      const float d2 = distance2_rule(g, p.x[i], p.y[i]);
      if (d2 < 225.0f) {
        ++hits;
        want.px[i] = p.x[i] - g.disp_x;
        want.py[i] = p.y[i] - g.disp_y;
      }
      const float u = 1.0f - d2 * (1.0f / 225.0f);
      const float weight = u > 0.0f ? u * u * 0.26f : 0.0f;
      if (weight > 0.0f) {
        const float vx = p.x[i] - p.px[i], vy = p.y[i] - p.py[i];
        want_smooth.px[i] = p.x[i] - (vx + weight * (g.disp_x - vx));
        want_smooth.py[i] = p.y[i] - (vy + weight * (g.disp_y - vy));
      }
    }
    EXPECT_GT(hits, n / 4) << "the ring straddles the radius";
    EXPECT_LT(hits, n);
    expect_same_particles(got, want);
    expect_same_particles(got_smooth, want_smooth);
  }
}

// ---- whole scenes ----------------------------------------------------------------------

// Runs every task on a thread of its own (the real thing: stores from several cores).
class ThreadsExecutor final : public Executor {
 public:
  explicit ThreadsExecutor(int threads) : threads_(threads) {}
  int concurrency() const override { return threads_; }
  void run(int count, TaskRef task) override {
    std::vector<std::thread> others;
    for (int i = 1; i < count; ++i) others.emplace_back([task, i] { task(i); });
    task(0);
    for (std::thread& t : others) t.join();
  }

 private:
  int threads_;
};

struct Grid {
  int columns, rows;
};

// Hands pushing and a tearing pointer across the cloth, links that tear by stretching,
// pins on both edges every third column (the weighted kernels), bounds: 40 substeps.
std::uint64_t scene_hash(Grid grid, SimdTarget target, Executor& executor, std::uint64_t* tears = nullptr,
                         LinkSolve solve = LinkSolve::exact) {
  SimDef def = default_scene();
  def.cloth.columns = grid.columns;
  def.cloth.rows = grid.rows;
  def.cloth.pin = PinMode::top_bottom;
  def.cloth.pin_every = 3;
  def.world.width = std::max(640.0f, 5.0f * static_cast<float>(grid.columns) + 100.0f);
  def.world.height = std::max(480.0f, 5.0f * static_cast<float>(grid.rows) + 100.0f);
  def.tear.distance = 12.0f;
  def.step.simd = target;
  def.step.link_solve = solve;
  Simulation sim(def, 4);
  const float left = sim.cloth().rest_x[0], right = sim.cloth().rest_x[sim.cloth().slot(0, grid.columns - 1)];
  const float top = sim.cloth().rest_y[0], bottom = sim.cloth().rest_y[sim.cloth().slot(grid.rows - 1, 0)];
  const float middle = 0.5f * (top + bottom);
  for (const auto& s : sweep(0, 0, 400 * kMs, middle, left - 20.0f, right + 20.0f)) sim.push(s);
  for (const auto& s :
       sweep(1, 100 * kMs, 300 * kMs, 0.5f * (top + middle), right + 10.0f, left - 10.0f, PointerAction::tear)) {
    sim.push(s);
  }
  for (int i = 0; i < 40; ++i) sim.substep(executor);
  if (tears != nullptr) *tears = sim.counters().tears_total;
  return state_hash(sim.cloth());
}

class Scene : public ::testing::TestWithParam<SimdTarget> {};
INSTANTIATE_TEST_SUITE_P(Available, Scene, ::testing::ValuesIn(available_simd_targets()), target_name);

// The scalar reference on one task against this target on one task, on real threads
// and, unless `wide` (the wavefront's grids, where Determinism.SplitWork already splits
// every way), on split tasks.
void expect_scalar_references_hash(Grid g, SimdTarget target, bool wide = false, LinkSolve solve = LinkSolve::exact) {
  SCOPED_TRACE(std::to_string(g.columns) + "x" + std::to_string(g.rows));
  InlineExecutor one;
  std::uint64_t tears = 0;
  const std::uint64_t reference = scene_hash(g, SimdTarget::scalar, one, &tears, solve);
  if (g.columns * g.rows >= 1000) {
    EXPECT_GT(tears, 0u) << "the scene must tear";
  }
  EXPECT_EQ(scene_hash(g, target, one, nullptr, solve), reference);
  ThreadsExecutor threads(2);
  EXPECT_EQ(scene_hash(g, target, threads, nullptr, solve), reference);
  if (wide) return;
  SplitExecutor three(3), seven(7);
  EXPECT_EQ(scene_hash(g, target, three, nullptr, solve), reference);
  EXPECT_EQ(scene_hash(g, target, seven, nullptr, solve), reference);
}

// The set-by-set pass (81×57) and grids narrower than one vector (2, 3 and 5 columns) or
// only a few rows high.
TEST_P(Scene, SameHashAsTheScalarReferenceForAnyThreadCount) {
  for (const Grid g : {Grid{81, 57}, Grid{2, 40}, Grid{3, 9}, Grid{5, 30}, Grid{17, 3}}) {
    expect_scalar_references_hash(g, GetParam());
  }
}

// The wavefront pass (more than 32,768 particles; odd columns and rows).
TEST_P(Scene, WavefrontGridsGiveTheScalarReferencesHash) {
  expect_scalar_references_hash(Grid{181, 199}, GetParam(), true);
}

// The approximate link solve keeps the rule: the same bits on every target and for any
// split, set by set and as a wavefront; and it is a different rule from the exact one.
TEST_P(Scene, TheApproximateSolveGivesTheScalarReferencesHashToo) {
  for (const Grid g : {Grid{81, 57}, Grid{3, 9}, Grid{17, 3}}) {
    expect_scalar_references_hash(g, GetParam(), false, LinkSolve::approximate);
  }
  expect_scalar_references_hash(Grid{181, 199}, GetParam(), true, LinkSolve::approximate);
  InlineExecutor one;
  EXPECT_NE(scene_hash(Grid{81, 57}, GetParam(), one, nullptr, LinkSolve::approximate),
            scene_hash(Grid{81, 57}, GetParam(), one));
}

}  // namespace
}  // namespace curtain::sim::testing
