// The kernels' one source, compiled once per target (see kernels.hpp for the contract).
// Included by kernels.cpp through hwy/foreach_target.h and by kernels_scalar.cpp; each
// inclusion defines curtain::sim::<target namespace>::kTable.
//
// Each kernel is a block function over a vector tag D, run over whole vectors of the
// range and then over the lanes left (for_lanes): the same operations either way, so how
// a range falls into vectors never changes a bit. Every expression keeps the scalar
// rule's order of operations (written in the comments).

// Per-target include guard (Highway's convention: toggled by foreach_target).
#if defined(CURTAIN_SIM_KERNELS_INL_HPP_) == defined(HWY_TARGET_TOGGLE)
#ifdef CURTAIN_SIM_KERNELS_INL_HPP_
#undef CURTAIN_SIM_KERNELS_INL_HPP_
#else
#define CURTAIN_SIM_KERNELS_INL_HPP_
#endif

#include <cstddef>
#include <cstdint>

#include "curtain/sim/assert.hpp"
#include "hwy/highway.h"
#include "kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace curtain::sim {
namespace HWY_NAMESPACE {
// Internal linkage: each translation unit reaches only its own targets' tables.
namespace {
namespace hn = hwy::HWY_NAMESPACE;

// How a block reaches memory. Whole: a whole vector of its tag, plain unaligned loads
// and stores. First: the first `count` lanes only (a run's last, partial vector), on SVE,
// whose predicated loads and stores leave the other lanes' memory alone. The other lanes
// read as 0, which every kernel treats as inactive (inverse mass 0, a dead link), and
// are never written.
struct Whole {
  template <class D>
  HWY_INLINE hn::Vec<D> load(D d, const float* p) const {
    return hn::LoadU(d, p);
  }
  template <class D>
  HWY_INLINE void store(D d, hn::Vec<D> v, float* p) const {
    hn::StoreU(v, d, p);
  }
};
struct First {
  std::size_t count;
  template <class D>
  HWY_INLINE hn::Vec<D> load(D d, const float* p) const {
    return hn::MaskedLoad(hn::FirstN(d, count), d, p);
  }
  template <class D>
  HWY_INLINE void store(D d, hn::Vec<D> v, float* p) const {
    hn::BlendedStore(v, hn::FirstN(d, count), d, p);
  }
};
// Fixed-width targets take a run's remainder in halving vectors instead (for AVX-512: 8,
// 4, 2 lanes, then one at a time): masked stores there stall the loads that read the
// same floats soon after (the next color set), and one lane at a time costs up to 15
// iterations a run.
#if HWY_TARGET == HWY_SVE || HWY_TARGET == HWY_SVE2
constexpr bool kMaskedTail = true;
#else
constexpr bool kMaskedTail = false;
#endif

// The lanes of [i, stop) left after the whole vectors of D's double: at most one vector
// of each halving width, then one lane at a time.
template <class D, class Block>
HWY_INLINE void for_remaining_lanes(D d, std::size_t i, std::size_t stop, Block& block) {
  if constexpr (hn::MaxLanes(D()) > 1) {
    const std::size_t lanes = hn::Lanes(d);
    if (stop - i >= lanes) {
      block(d, Whole{}, i);
      i += lanes;
    }
    for_remaining_lanes(hn::Half<D>(), i, stop, block);
  } else {
    for (; i < stop; ++i) block(d, Whole{}, i);
  }
}

// Runs block(d, memory, i) over [begin, end): whole vectors of the widest tag, then the
// rest as one masked vector (SVE) or in narrower vectors: the same operations on every
// lane either way, so how a range falls into vectors changes no bit. Callers copy their
// constants into locals first: the kernels' float stores could otherwise alias the
// caller's structs, and every block would load them again.
template <bool Masked = kMaskedTail, class Block>
HWY_INLINE void for_lanes(int begin, int end, Block&& block) {
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  std::size_t i = static_cast<std::size_t>(begin);
  const std::size_t stop = static_cast<std::size_t>(end);
  for (; i + lanes <= stop; i += lanes) block(d, Whole{}, i);
  if constexpr (Masked) {
    if (i < stop) block(d, First{stop - i}, i);
  } else if constexpr (HWY_HAVE_SCALABLE) {
    // SVE without its predicates (the byte stores of mark_tear_hits): one lane at a time.
    const hn::CappedTag<float, 1> d1;
    for (; i < stop; ++i) block(d1, Whole{}, i);
  } else if constexpr (hn::MaxLanes(decltype(d)()) > 1) {
    for_remaining_lanes(hn::Half<decltype(d)>(), i, stop, block);
  }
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

// Whether any lane lies in the segment's reach (SegmentGeometry): a vector with none
// cannot have a particle within the radius, and the kernels skip it.
template <class D>
HWY_INLINE bool any_in_reach(D d, const SegmentGeometry& g, hn::Vec<D> x, hn::Vec<D> y) {
  const auto in_x = hn::And(hn::Ge(x, hn::Set(d, g.lo_x)), hn::Le(x, hn::Set(d, g.hi_x)));
  const auto in_y = hn::And(hn::Ge(y, hn::Set(d, g.lo_y)), hn::Le(y, hn::Set(d, g.hi_y)));
  return !hn::AllFalse(d, hn::And(in_x, in_y));
}

// hit = d² < r² && w > 0; prev = hit ? x - disp : prev. Most particles are not hit, so a
// vector without a hit stores nothing.
void influence(const ParticleArrays& p_in, int begin, int end, const SegmentGeometry& g_in, float radius2) {
  CURTAIN_ASSERT(0 <= begin && begin <= end, "a kernel's range must be [begin, end) with 0 <= begin <= end");
  const ParticleArrays p = p_in;
  const SegmentGeometry g = g_in;
  for_lanes(begin, end, [&](auto d, const auto& memory, std::size_t i) {
    const auto x = memory.load(d, p.x + i);
    const auto y = memory.load(d, p.y + i);
    // Nearly every particle is out of reach: no distance, no inverse mass.
    if (!any_in_reach(d, g, x, y)) return;
    const auto near = hn::Lt(distance2(d, g, x, y), hn::Set(d, radius2));
    if (hn::AllFalse(d, near)) return;
    const auto hit = hn::And(near, hn::Gt(memory.load(d, p.inv_mass + i), hn::Zero(d)));
    memory.store(d, hn::IfThenElse(hit, hn::Sub(x, hn::Set(d, g.disp_x)), memory.load(d, p.prev_x + i)), p.prev_x + i);
    memory.store(d, hn::IfThenElse(hit, hn::Sub(y, hn::Set(d, g.disp_y)), memory.load(d, p.prev_y + i)), p.prev_y + i);
  });
}

// u = 1 - d²·(1/r²); weight = u > 0 && w > 0 ? u·u·follow : 0; v = x - prev;
// prev = weight > 0 ? x - (v + weight·(disp - v)) : prev.
void influence_smooth(const ParticleArrays& p_in, int begin, int end, const SegmentGeometry& g_in, float radius2,
                      float follow) {
  CURTAIN_ASSERT(0 <= begin && begin <= end, "a kernel's range must be [begin, end) with 0 <= begin <= end");
  const ParticleArrays p = p_in;
  const SegmentGeometry g = g_in;
  const float inv_radius2 = 1.0f / radius2;
  for_lanes(begin, end, [&](auto d, const auto& memory, std::size_t i) {
    const auto zero = hn::Zero(d);
    const auto x = memory.load(d, p.x + i);
    const auto y = memory.load(d, p.y + i);
    if (!any_in_reach(d, g, x, y)) return;
    const auto u = hn::Sub(hn::Set(d, 1.0f), hn::Mul(distance2(d, g, x, y), hn::Set(d, inv_radius2)));
    const auto near = hn::Gt(u, zero);
    if (hn::AllFalse(d, near)) return;
    const auto touched = hn::And(near, hn::Gt(memory.load(d, p.inv_mass + i), zero));
    const auto weight = hn::IfThenElseZero(touched, hn::Mul(hn::Mul(u, u), hn::Set(d, follow)));
    const auto moves = hn::Gt(weight, zero);
    if (hn::AllFalse(d, moves)) return;
    const auto px = memory.load(d, p.prev_x + i);
    const auto py = memory.load(d, p.prev_y + i);
    const auto vx = hn::Sub(x, px);
    const auto vy = hn::Sub(y, py);
    const auto nx = hn::Sub(x, hn::Add(vx, hn::Mul(weight, hn::Sub(hn::Set(d, g.disp_x), vx))));
    const auto ny = hn::Sub(y, hn::Add(vy, hn::Mul(weight, hn::Sub(hn::Set(d, g.disp_y), vy))));
    memory.store(d, hn::IfThenElse(moves, nx, px), p.prev_x + i);
    memory.store(d, hn::IfThenElse(moves, ny, py), p.prev_y + i);
  });
}

// hit[i] = d² < r² ? 1 : 0.
void mark_tear_hits(const float* x, const float* y, std::uint8_t* hit, int begin, int end, const SegmentGeometry& g_in,
                    float radius2) {
  CURTAIN_ASSERT(0 <= begin && begin <= end, "a kernel's range must be [begin, end) with 0 <= begin <= end");
  const SegmentGeometry g = g_in;
  // Rare (a tearing pointer's reach): its byte stores take the unmasked tail.
  for_lanes<false>(begin, end, [&](auto d, const Whole&, std::size_t i) {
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
template <class D, class Memory>
HWY_INLINE hn::Mask<D> integrate_block(D d, const Memory& memory, const ParticleArrays& p, const IntegrateConstants& k,
                                       std::size_t i) {
  const auto zero = hn::Zero(d);
  const auto damp = hn::Set(d, k.damping_factor);
  const auto still = hn::Set(d, k.sleep_motion);
  const auto x = memory.load(d, p.x + i);
  const auto y = memory.load(d, p.y + i);
  const auto px = memory.load(d, p.prev_x + i);
  const auto py = memory.load(d, p.prev_y + i);
  const auto vx = hn::Sub(x, px);
  const auto vy = hn::Sub(y, py);
  const auto free = hn::Gt(memory.load(d, p.inv_mass + i), zero);
  const auto nx = hn::Add(x, hn::Mul(vx, damp));
  const auto ny = hn::Add(hn::Add(y, hn::Mul(vy, damp)), hn::Set(d, k.gravity_h2));
  memory.store(d, hn::IfThenElse(free, x, px), p.prev_x + i);
  memory.store(d, hn::IfThenElse(free, y, py), p.prev_y + i);
  memory.store(d, hn::IfThenElse(free, nx, x), p.x + i);
  memory.store(d, hn::IfThenElse(free, ny, y), p.y + i);
  const auto is_still = hn::And(hn::Le(hn::Abs(vx), still), hn::Le(hn::Abs(vy), still));
  return hn::AndNot(is_still, free);
}

// The moving particles are counted per lane in integers (a lane's mask is -1) and the
// lanes added at the end: exact, and no population count per vector.
std::uint32_t integrate(const ParticleArrays& p_in, int begin, int end, const IntegrateConstants& k_in) {
  CURTAIN_ASSERT(0 <= begin && begin <= end, "a kernel's range must be [begin, end) with 0 <= begin <= end");
  const ParticleArrays p = p_in;
  const IntegrateConstants k = k_in;
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const std::size_t lanes = hn::Lanes(d);
  auto minus_counts = hn::Zero(di);
  std::size_t i = static_cast<std::size_t>(begin);
  const std::size_t stop = static_cast<std::size_t>(end);
  for (; i + lanes <= stop; i += lanes) {
    const auto moved = hn::RebindMask(di, integrate_block(d, Whole{}, p, k, i));
    minus_counts = hn::Add(minus_counts, hn::VecFromMask(di, moved));
  }
  std::int64_t moving = -hn::GetLane(hn::SumOfLanes(di, minus_counts));
  auto tail = [&](auto dt, const auto& memory, std::size_t at) {
    moving += static_cast<std::int64_t>(hn::CountTrue(dt, integrate_block(dt, memory, p, k, at)));
  };
  if constexpr (kMaskedTail) {
    if (i < stop) tail(d, First{stop - i}, i);
  } else if constexpr (hn::MaxLanes(decltype(d)()) > 1) {
    for_remaining_lanes(hn::Half<decltype(d)>(), i, stop, tail);
  }
  return static_cast<std::uint32_t>(moving);
}

// ---- relax ---------------------------------------------------------------------------

// d from l² = dx·dx + dy·dy: its square root, or l² itself for the approximate solve.
template <bool Approximate, class V>
HWY_INLINE V length_or_square(V length2) {
  if constexpr (Approximate) {
    return length2;
  } else {
    return hn::Sqrt(length2);
  }
}

// One block of links i.. (see Kernels::relax):
//   dx = ax - bx; dy = ay - by; d = sqrt(dx·dx + dy·dy)
//   Tear: breaks = live != 0 && d > tear_distance; a breaking link's flag becomes
//         kJustTorn (stored only for a block with a break) and it counts as dead
//   denom = d·(wa + wb); solve = live != 0 && denom > 0 (d = 0 has no direction)
//   f = solve ? (rest - d) / denom · stiffness : 0; fa = wa·f; fb = wb·f
//   a += d·fa and b -= d·fb for each end with w > 0; the other end keeps its bits.
// Unweighted, wa = wb = 1: 1·f and d·(1 + 1) are f and d·2 exactly, so the same bits.
// Approximate (Jakobsen's, LinkSolve::approximate), with rest and tear_distance holding
// their squares r² and t²: d above is l² = dx·dx + dy·dy itself (no root), so the tear
// test is l² > t², and denom = (l² + r²)·(wa + wb); solve also needs l² > 0 (the exact
// rule's d = 0 skip, which denom > 0 no longer implies); f = (r² - l²) / denom ·
// stiffness. The rest is the same.
template <bool Tear, bool Weighted, bool Approximate, class D, class Memory>
HWY_INLINE bool relax_block(D d, const Memory& memory, const LinkRun& run, const RelaxConstants& k, std::size_t i) {
  const auto zero = hn::Zero(d);
  const auto one = hn::Set(d, 1.0f);
  const auto ax = memory.load(d, run.ax + i);
  const auto ay = memory.load(d, run.ay + i);
  const auto bx = memory.load(d, run.bx + i);
  const auto by = memory.load(d, run.by + i);
  const auto dx = hn::Sub(ax, bx);
  const auto dy = hn::Sub(ay, by);
  const auto dist = length_or_square<Approximate>(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)));
  auto live = memory.load(d, run.alive + i);
  bool broke = false;
  if constexpr (Tear) {
    const auto breaks = hn::And(hn::Ne(live, zero), hn::Gt(dist, hn::Set(d, k.tear_distance)));
    broke = !hn::AllFalse(d, breaks);
    if (broke) {
      memory.store(d, hn::IfThenElse(breaks, hn::Set(d, kJustTorn), live), run.alive + i);
      live = hn::IfThenZeroElse(breaks, live);
    }
  }
  auto wa = one, wb = one, weight_sum = hn::Set(d, 2.0f);
  if constexpr (Weighted) {
    wa = memory.load(d, run.aw + i);
    wb = memory.load(d, run.bw + i);
    weight_sum = hn::Add(wa, wb);
  }
  auto denom = hn::Mul(dist, weight_sum);
  if constexpr (Approximate) denom = hn::Mul(hn::Add(dist, hn::Set(d, k.rest)), weight_sum);
  auto solve = hn::And(hn::Ne(live, zero), hn::Gt(denom, zero));
  if constexpr (Approximate) solve = hn::And(solve, hn::Gt(dist, zero));
  const auto f = hn::IfThenElseZero(
      solve,
      hn::Mul(hn::Div(hn::Sub(hn::Set(d, k.rest), dist), hn::IfThenElse(solve, denom, one)), hn::Set(d, k.stiffness)));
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
    memory.store(d, hn::IfThenElse(a_free, nax, ax), run.ax + i);
    memory.store(d, hn::IfThenElse(a_free, nay, ay), run.ay + i);
    memory.store(d, hn::IfThenElse(b_free, nbx, bx), run.bx + i);
    memory.store(d, hn::IfThenElse(b_free, nby, by), run.by + i);
  } else {
    memory.store(d, nax, run.ax + i);
    memory.store(d, nay, run.ay + i);
    memory.store(d, nbx, run.bx + i);
    memory.store(d, nby, run.by + i);
  }
  return broke;
}

template <bool Tear, bool Weighted, bool Approximate = false>
bool relax_links(const LinkRun& run_in, const RelaxConstants& k_in) {
  CURTAIN_ASSERT(run_in.n >= 0, "a run holds no negative number of links");
  CURTAIN_ASSERT(!Weighted || run_in.n == 0 || (run_in.aw != nullptr && run_in.bw != nullptr),
                 "the weighted kernel needs both ends' inverse masses");
  const LinkRun run = run_in;
  const RelaxConstants k = k_in;
  bool broke = false;
  for_lanes(0, run.n, [&](auto d, const auto& memory, std::size_t i) {
    broke |= relax_block<Tear, Weighted, Approximate>(d, memory, run, k, i);
  });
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
  CURTAIN_ASSERT(0 <= begin && begin <= end, "a kernel's range must be [begin, end) with 0 <= begin <= end");
  const ParticleArrays p = p_in;
  const Walls w = w_in;
  for_lanes(begin, end, [&](auto d, const auto& memory, std::size_t i) {
    const auto x = memory.load(d, p.x + i);
    const auto y = memory.load(d, p.y + i);
    const auto outside_x = hn::Or(hn::Lt(x, hn::Set(d, w.lo_x)), hn::Gt(x, hn::Set(d, w.hi_x)));
    const auto outside_y = hn::Or(hn::Lt(y, hn::Set(d, w.lo_y)), hn::Gt(y, hn::Set(d, w.hi_y)));
    // Nearly every particle is inside: its inverse mass is not even loaded.
    if (hn::AllFalse(d, hn::Or(outside_x, outside_y))) return;
    const auto free = hn::Gt(memory.load(d, p.inv_mass + i), hn::Zero(d));
    const auto out_x = hn::And(free, outside_x);
    const auto out_y = hn::And(free, outside_y);
    if (!hn::AllFalse(d, out_x)) {
      memory.store(d, hn::IfThenElse(out_x, reflect(d, x, w.lo_x, w.hi_x), x), p.x + i);
    }
    if (!hn::AllFalse(d, out_y)) {
      memory.store(d, hn::IfThenElse(out_y, reflect(d, y, w.lo_y, w.hi_y), y), p.y + i);
    }
  });
}

// ---- the table -----------------------------------------------------------------------

constexpr SimdTarget this_target() {
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
  // One lane, or Highway's 128-bit emulation: foreach_target's fallback, compiled in
  // kernels.cpp but never listed (kernels_scalar.cpp's one-lane table is the scalar one).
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
    &relax_links<false, false, true>,
    &relax_links<false, true, true>,
    &relax_links<true, false, true>,
    &relax_links<true, true, true>,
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
