// The kernels' one source, compiled once per target (see kernels.hpp for the contract).
// Included by kernels.cpp through hwy/foreach_target.h and by kernels_scalar.cpp; each
// inclusion defines curtain::sim::<target namespace>::kTable.
//
// Each kernel is a block function over a vector tag D, run over whole vectors of the
// range and then, for the lanes left, one lane at a time (CappedTag<float, 1>): the same
// operations either way, so how a range falls into vectors never changes a bit. Every
// expression keeps the scalar rule's order of operations (written in the comments).

// Per-target include guard (Highway's convention: toggled by foreach_target).
#if defined(CURTAIN_SIM_KERNELS_INL_HPP_) == defined(HWY_TARGET_TOGGLE)
#ifdef CURTAIN_SIM_KERNELS_INL_HPP_
#undef CURTAIN_SIM_KERNELS_INL_HPP_
#else
#define CURTAIN_SIM_KERNELS_INL_HPP_
#endif

#include <cstddef>
#include <cstdint>

#include "hwy/highway.h"
#include "server/sim/kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace curtain::sim {
namespace HWY_NAMESPACE {
// Internal linkage: each translation unit reaches only its own targets' tables.
namespace {
namespace hn = hwy::HWY_NAMESPACE;

// Runs block(d, i) over [begin, end): whole vectors of D, then the rest lane by lane.
// Callers copy their constants into locals first: the kernels' float stores could
// otherwise alias the caller's structs, and every block would load them again.
template <class Block>
HWY_INLINE void for_lanes(int begin, int end, Block&& block) {
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  std::size_t i = static_cast<std::size_t>(begin);
  const std::size_t stop = static_cast<std::size_t>(end);
  for (; i + lanes <= stop; i += lanes) block(d, i);
  const hn::CappedTag<float, 1> d1;
  for (; i < stop; ++i) block(d1, i);
}

// ---- pointers ------------------------------------------------------------------------

// Squared distance from (px, py) to the segment:
//   q = p - a; t = (qx·ex + qy·ey)·inv_len2, clamped as t < 0 ? 0 : (t > 1 ? 1 : t)
//   (a NaN t stays NaN and hits nothing); c = q - t·e; c·c.
// (The broadcasts are made here, not kept in a struct: SVE vectors are sizeless and
// cannot be members. The segment is a local copy, so the compiler hoists them.)
template <class D>
HWY_INLINE hn::Vec<D> distance2(D d, const SegmentGeometry& g, hn::Vec<D> px, hn::Vec<D> py) {
  const auto zero = hn::Zero(d);
  const auto one = hn::Set(d, 1.0f);
  const auto ex = hn::Set(d, g.ex);
  const auto ey = hn::Set(d, g.ey);
  const auto qx = hn::Sub(px, hn::Set(d, g.ax));
  const auto qy = hn::Sub(py, hn::Set(d, g.ay));
  auto t = hn::Mul(hn::Add(hn::Mul(qx, ex), hn::Mul(qy, ey)), hn::Set(d, g.inv_len2));
  t = hn::IfThenElse(hn::Lt(t, zero), zero, hn::IfThenElse(hn::Gt(t, one), one, t));
  const auto cx = hn::Sub(qx, hn::Mul(t, ex));
  const auto cy = hn::Sub(qy, hn::Mul(t, ey));
  return hn::Add(hn::Mul(cx, cx), hn::Mul(cy, cy));
}

// hit = d² < r² && w > 0; prev = hit ? x - disp : prev. Most particles are not hit, so a
// vector without a hit stores nothing.
void influence(const ParticleArrays& p_in, int begin, int end, const SegmentGeometry& g_in, float radius2) {
  const ParticleArrays p = p_in;
  const SegmentGeometry g = g_in;
  for_lanes(begin, end, [&](auto d, std::size_t i) {
    const auto x = hn::LoadU(d, p.x + i);
    const auto y = hn::LoadU(d, p.y + i);
    const auto free = hn::Gt(hn::LoadU(d, p.inv_mass + i), hn::Zero(d));
    const auto hit = hn::And(hn::Lt(distance2(d, g, x, y), hn::Set(d, radius2)), free);
    if (hn::AllFalse(d, hit)) return;
    hn::StoreU(hn::IfThenElse(hit, hn::Sub(x, hn::Set(d, g.disp_x)), hn::LoadU(d, p.prev_x + i)), d, p.prev_x + i);
    hn::StoreU(hn::IfThenElse(hit, hn::Sub(y, hn::Set(d, g.disp_y)), hn::LoadU(d, p.prev_y + i)), d, p.prev_y + i);
  });
}

// u = 1 - d²·(1/r²); weight = u > 0 && w > 0 ? u·u·follow : 0; v = x - prev;
// prev = weight > 0 ? x - (v + weight·(disp - v)) : prev.
void influence_smooth(const ParticleArrays& p_in, int begin, int end, const SegmentGeometry& g_in, float radius2,
                      float follow) {
  const ParticleArrays p = p_in;
  const SegmentGeometry g = g_in;
  const float inv_radius2 = 1.0f / radius2;
  for_lanes(begin, end, [&](auto d, std::size_t i) {
    const auto zero = hn::Zero(d);
    const auto x = hn::LoadU(d, p.x + i);
    const auto y = hn::LoadU(d, p.y + i);
    const auto u = hn::Sub(hn::Set(d, 1.0f), hn::Mul(distance2(d, g, x, y), hn::Set(d, inv_radius2)));
    const auto touched = hn::And(hn::Gt(u, zero), hn::Gt(hn::LoadU(d, p.inv_mass + i), zero));
    const auto weight = hn::IfThenElseZero(touched, hn::Mul(hn::Mul(u, u), hn::Set(d, follow)));
    const auto moves = hn::Gt(weight, zero);
    if (hn::AllFalse(d, moves)) return;
    const auto px = hn::LoadU(d, p.prev_x + i);
    const auto py = hn::LoadU(d, p.prev_y + i);
    const auto vx = hn::Sub(x, px);
    const auto vy = hn::Sub(y, py);
    const auto nx = hn::Sub(x, hn::Add(vx, hn::Mul(weight, hn::Sub(hn::Set(d, g.disp_x), vx))));
    const auto ny = hn::Sub(y, hn::Add(vy, hn::Mul(weight, hn::Sub(hn::Set(d, g.disp_y), vy))));
    hn::StoreU(hn::IfThenElse(moves, nx, px), d, p.prev_x + i);
    hn::StoreU(hn::IfThenElse(moves, ny, py), d, p.prev_y + i);
  });
}

// hit[i] = d² < r² ? 1 : 0.
void mark_tear_hits(const float* x, const float* y, std::uint8_t* hit, int begin, int end, const SegmentGeometry& g_in,
                    float radius2) {
  const SegmentGeometry g = g_in;
  for_lanes(begin, end, [&](auto d, std::size_t i) {
    const auto m = hn::Lt(distance2(d, g, hn::LoadU(d, x + i), hn::LoadU(d, y + i)), hn::Set(d, radius2));
    const hn::Rebind<std::int32_t, decltype(d)> di;
    const hn::Rebind<std::uint8_t, decltype(d)> du8;
    const auto ones = hn::IfThenElseZero(hn::RebindMask(di, m), hn::Set(di, 1));
    hn::StoreU(hn::DemoteTo(du8, ones), du8, hit + i);
  });
}

// ---- integrate -----------------------------------------------------------------------

// v = x - prev; free = w > 0; x' = x + v·damp, y' = y + v·damp + g (in that order);
// prev' = x; pinned particles keep all four values. Returns the mask of free particles
// with !(|vx| <= still && |vy| <= still): they moved.
template <class D>
HWY_INLINE hn::Mask<D> integrate_block(D d, const ParticleArrays& p, const IntegrateConstants& k, std::size_t i) {
  const auto zero = hn::Zero(d);
  const auto damp = hn::Set(d, k.damping_factor);
  const auto still = hn::Set(d, k.sleep_motion);
  const auto x = hn::LoadU(d, p.x + i);
  const auto y = hn::LoadU(d, p.y + i);
  const auto px = hn::LoadU(d, p.prev_x + i);
  const auto py = hn::LoadU(d, p.prev_y + i);
  const auto vx = hn::Sub(x, px);
  const auto vy = hn::Sub(y, py);
  const auto free = hn::Gt(hn::LoadU(d, p.inv_mass + i), zero);
  const auto nx = hn::Add(x, hn::Mul(vx, damp));
  const auto ny = hn::Add(hn::Add(y, hn::Mul(vy, damp)), hn::Set(d, k.gravity_h2));
  hn::StoreU(hn::IfThenElse(free, x, px), d, p.prev_x + i);
  hn::StoreU(hn::IfThenElse(free, y, py), d, p.prev_y + i);
  hn::StoreU(hn::IfThenElse(free, nx, x), d, p.x + i);
  hn::StoreU(hn::IfThenElse(free, ny, y), d, p.y + i);
  const auto is_still = hn::And(hn::Le(hn::Abs(vx), still), hn::Le(hn::Abs(vy), still));
  return hn::AndNot(is_still, free);
}

// The moving particles are counted per lane in integers (a lane's mask is -1) and the
// lanes added at the end: exact, and no population count per vector.
std::uint32_t integrate(const ParticleArrays& p_in, int begin, int end, const IntegrateConstants& k_in) {
  const ParticleArrays p = p_in;
  const IntegrateConstants k = k_in;
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const std::size_t lanes = hn::Lanes(d);
  auto minus_counts = hn::Zero(di);
  std::size_t i = static_cast<std::size_t>(begin);
  const std::size_t stop = static_cast<std::size_t>(end);
  for (; i + lanes <= stop; i += lanes) {
    const auto moved = hn::RebindMask(di, integrate_block(d, p, k, i));
    minus_counts = hn::Add(minus_counts, hn::VecFromMask(di, moved));
  }
  std::int64_t moving = -hn::GetLane(hn::SumOfLanes(di, minus_counts));
  const hn::CappedTag<float, 1> d1;
  for (; i < stop; ++i) moving += static_cast<std::int64_t>(hn::CountTrue(d1, integrate_block(d1, p, k, i)));
  return static_cast<std::uint32_t>(moving);
}

// ---- relax ---------------------------------------------------------------------------

// One block of links i.. (see Kernels::relax):
//   dx = ax - bx; dy = ay - by; d = sqrt(dx·dx + dy·dy)
//   Tear: breaks = live != 0 && d > tear_distance; a breaking link's flag becomes
//         kJustTorn (stored only for a block with a break) and it counts as dead
//   denom = d·(wa + wb); solve = live != 0 && denom > 0 (d = 0 has no direction)
//   f = solve ? (rest - d) / denom · stiffness : 0; fa = wa·f; fb = wb·f
//   a += d·fa and b -= d·fb for each end with w > 0; the other end keeps its bits.
// Unweighted, wa = wb = 1: 1·f and d·(1 + 1) are f and d·2 exactly, so the same bits.
template <bool Tear, bool Weighted, class D>
HWY_INLINE bool relax_block(D d, const LinkRun& run, const RelaxConstants& k, std::size_t i) {
  const auto zero = hn::Zero(d);
  const auto one = hn::Set(d, 1.0f);
  const auto ax = hn::LoadU(d, run.ax + i);
  const auto ay = hn::LoadU(d, run.ay + i);
  const auto bx = hn::LoadU(d, run.bx + i);
  const auto by = hn::LoadU(d, run.by + i);
  const auto dx = hn::Sub(ax, bx);
  const auto dy = hn::Sub(ay, by);
  const auto dist = hn::Sqrt(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)));
  auto live = hn::LoadU(d, run.alive + i);
  bool broke = false;
  if constexpr (Tear) {
    const auto breaks = hn::And(hn::Ne(live, zero), hn::Gt(dist, hn::Set(d, k.tear_distance)));
    broke = !hn::AllFalse(d, breaks);
    if (broke) {
      hn::StoreU(hn::IfThenElse(breaks, hn::Set(d, kJustTorn), live), d, run.alive + i);
      live = hn::IfThenZeroElse(breaks, live);
    }
  }
  auto wa = one, wb = one, weight_sum = hn::Set(d, 2.0f);
  if constexpr (Weighted) {
    wa = hn::LoadU(d, run.aw + i);
    wb = hn::LoadU(d, run.bw + i);
    weight_sum = hn::Add(wa, wb);
  }
  const auto denom = hn::Mul(dist, weight_sum);
  const auto solve = hn::And(hn::Ne(live, zero), hn::Gt(denom, zero));
  const auto f = hn::IfThenElseZero(
      solve, hn::Mul(hn::Div(hn::Sub(hn::Set(d, k.rest), dist), hn::IfThenElse(solve, denom, one)),
                     hn::Set(d, k.stiffness)));
  auto fa = f, fb = f;
  if constexpr (Weighted) {
    fa = hn::Mul(wa, f);
    fb = hn::Mul(wb, f);
  }
  const auto nax = hn::Add(ax, hn::Mul(dx, fa));
  const auto nay = hn::Add(ay, hn::Mul(dy, fa));
  const auto nbx = hn::Sub(bx, hn::Mul(dx, fb));
  const auto nby = hn::Sub(by, hn::Mul(dy, fb));
  if constexpr (Weighted) {
    const auto a_free = hn::Gt(wa, zero);
    const auto b_free = hn::Gt(wb, zero);
    hn::StoreU(hn::IfThenElse(a_free, nax, ax), d, run.ax + i);
    hn::StoreU(hn::IfThenElse(a_free, nay, ay), d, run.ay + i);
    hn::StoreU(hn::IfThenElse(b_free, nbx, bx), d, run.bx + i);
    hn::StoreU(hn::IfThenElse(b_free, nby, by), d, run.by + i);
  } else {
    hn::StoreU(nax, d, run.ax + i);
    hn::StoreU(nay, d, run.ay + i);
    hn::StoreU(nbx, d, run.bx + i);
    hn::StoreU(nby, d, run.by + i);
  }
  return broke;
}

template <bool Tear, bool Weighted>
bool relax_links(const LinkRun& run_in, const RelaxConstants& k_in) {
  const LinkRun run = run_in;
  const RelaxConstants k = k_in;
  bool broke = false;
  for_lanes(0, run.n, [&](auto d, std::size_t i) { broke |= relax_block<Tear, Weighted>(d, run, k, i); });
  return broke;
}

// ---- bounds --------------------------------------------------------------------------

// reflect(v) = v < lo ? 2·lo - v : (v > hi ? 2·hi - v : v), then clamped to [lo, hi] as
// r < lo ? lo : r and then > hi ? hi : that.
template <class D>
HWY_INLINE hn::Vec<D> reflect(D d, hn::Vec<D> v, float lo, float hi) {
  const auto vlo = hn::Set(d, lo);
  const auto vhi = hn::Set(d, hi);
  const auto low = hn::Sub(hn::Set(d, 2.0f * lo), v);
  const auto high = hn::Sub(hn::Set(d, 2.0f * hi), v);
  const auto r = hn::IfThenElse(hn::Lt(v, vlo), low, hn::IfThenElse(hn::Gt(v, vhi), high, v));
  const auto at_least_lo = hn::IfThenElse(hn::Lt(r, vlo), vlo, r);
  return hn::IfThenElse(hn::Gt(at_least_lo, vhi), vhi, at_least_lo);
}

// A free particle outside the walls on an axis is reflected on that axis; the rest are
// not stored (reflect() would return them unchanged anyway, NaN included).
void bounds(const ParticleArrays& p_in, int begin, int end, const Walls& w_in) {
  const ParticleArrays p = p_in;
  const Walls w = w_in;
  for_lanes(begin, end, [&](auto d, std::size_t i) {
    const auto x = hn::LoadU(d, p.x + i);
    const auto y = hn::LoadU(d, p.y + i);
    const auto free = hn::Gt(hn::LoadU(d, p.inv_mass + i), hn::Zero(d));
    const auto out_x = hn::And(free, hn::Or(hn::Lt(x, hn::Set(d, w.lo_x)), hn::Gt(x, hn::Set(d, w.hi_x))));
    const auto out_y = hn::And(free, hn::Or(hn::Lt(y, hn::Set(d, w.lo_y)), hn::Gt(y, hn::Set(d, w.hi_y))));
    if (!hn::AllFalse(d, out_x)) {
      hn::StoreU(hn::IfThenElse(out_x, reflect(d, x, w.lo_x, w.hi_x), x), d, p.x + i);
    }
    if (!hn::AllFalse(d, out_y)) {
      hn::StoreU(hn::IfThenElse(out_y, reflect(d, y, w.lo_y, w.hi_y), y), d, p.y + i);
    }
  });
}

// ---- the table -----------------------------------------------------------------------

constexpr SimdTarget this_target() {
#if HWY_TARGET == HWY_SCALAR
  return SimdTarget::scalar;
#elif HWY_ARCH_X86 && HWY_TARGET == HWY_SSSE3
  return SimdTarget::sse2;  // see kernels.cpp
#elif HWY_ARCH_X86 && HWY_TARGET == HWY_SSE4
  return SimdTarget::sse4;
#elif HWY_ARCH_X86 && HWY_TARGET == HWY_AVX2
  return SimdTarget::avx2;
#elif HWY_ARCH_X86 && HWY_TARGET == HWY_AVX3
  return SimdTarget::avx512;
#elif HWY_ARCH_ARM && HWY_TARGET == HWY_NEON
  return SimdTarget::neon;
#elif HWY_ARCH_ARM && HWY_TARGET == HWY_SVE
  return SimdTarget::sve;
#elif HWY_ARCH_ARM && HWY_TARGET == HWY_SVE2
  return SimdTarget::sve2;
#else
#error "a Highway target the kernels have no name for: disable it in server/sim/CMakeLists.txt"
#endif
}

constexpr Kernels kTable{
    this_target(),
    &integrate,
    &relax_links<false, false>,
    &relax_links<false, true>,
    &relax_links<true, false>,
    &relax_links<true, true>,
    &bounds,
    &influence,
    &influence_smooth,
    &mark_tear_hits,
};

}  // namespace
}  // namespace HWY_NAMESPACE
}  // namespace curtain::sim
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
