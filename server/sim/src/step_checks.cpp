#include "step_checks.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace curtain::sim {

namespace {

// Logical (row, column) of storage slot i, for messages.
std::string particle_at(const Cloth& c, std::size_t i) {
  const std::size_t columns = static_cast<std::size_t>(c.columns());
  const std::size_t even = static_cast<std::size_t>(c.even_count());
  const std::size_t j = i % columns;
  const std::size_t col = j < even ? 2 * j : 2 * (j - even) + 1;
  return "particle (" + std::to_string(i / columns) + ", " + std::to_string(col) + ")";
}

bool finite(float v) { return std::isfinite(v); }

bool segment_finite(const PointerSegment& s) {
  return finite(s.from_x) && finite(s.from_y) && finite(s.to_x) && finite(s.to_y) && finite(s.disp_x) &&
         finite(s.disp_y);
}

bool particle_finite(const Cloth& c, std::size_t i) {
  return finite(c.x[i]) && finite(c.y[i]) && finite(c.prev_x[i]) && finite(c.prev_y[i]);
}

// Integer reductions without a branch per value, so GCC vectorises them (it leaves a
// reduction of bools scalar): the checks run on every substep.
bool all_finite(const std::vector<float>& values) {
  // The largest magnitude's bits: every finite float's lie below infinity's, a NaN's above.
  std::uint32_t largest = 0;
  for (const float v : values) largest = std::max(largest, std::bit_cast<std::uint32_t>(v) & 0x7fffffffu);
  return largest < 0x7f800000u;
}

bool state_finite(const Cloth& c) {
  return all_finite(c.x) && all_finite(c.y) && all_finite(c.prev_x) && all_finite(c.prev_y);
}

// Whether any free particle lies outside [lo, hi] on the axis `values` holds.
bool free_outside(const std::vector<float>& values, const std::vector<float>& inv_mass, float lo, float hi) {
  std::uint32_t outside = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    outside |= static_cast<std::uint32_t>(inv_mass[i] != 0.0f && (values[i] < lo || values[i] > hi));
  }
  return outside != 0;
}

std::string arrays_problem(const Cloth& c) {
  const std::size_t n = static_cast<std::size_t>(c.columns()) * static_cast<std::size_t>(c.rows());
  if (c.x.size() != n || c.y.size() != n || c.prev_x.size() != n || c.prev_y.size() != n || c.inv_mass.size() != n) {
    return "x, y, prev_x, prev_y and inv_mass must each hold columns * rows values";
  }
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max())) return "the stages index particles with int";
  if (c.horizontal_alive.size() != static_cast<std::size_t>(c.columns() - 1) * static_cast<std::size_t>(c.rows()) ||
      c.vertical_alive.size() != static_cast<std::size_t>(c.columns()) * static_cast<std::size_t>(c.rows() - 1)) {
    return "the link flags must be (columns - 1) * rows horizontal and columns * (rows - 1) vertical";
  }
  return {};
}

std::string constants_problem(const StepConstants& k) {
  if (k.iterations < 1) return "K, the relaxation passes, must be at least 1";
  if (!(k.rest > 0.0f) || !finite(k.rest)) return "the links' rest length must be positive and finite";
  if (!(k.stiffness > 0.0f && k.stiffness <= 1.0f)) return "the stiffness must lie in (0, 1]";
  if (!(k.damping_factor >= 0.0f && k.damping_factor <= 1.0f))
    return "the velocity kept per substep must lie in [0, 1]";
  if (!finite(k.gravity_h2)) return "the gravity gain per substep must be finite";
  if (k.tear && !(k.tear_distance > 0.0f)) return "the tear distance must be positive";
  if (!(k.influence_radius >= 0.0f && k.tear_radius >= 0.0f && finite(k.influence_radius2) && finite(k.tear_radius2))) {
    return "the pointer radii must be finite and not negative";
  }
  if (!(k.smooth_follow >= 0.0f && k.smooth_follow <= 1.0f)) return "the smooth profile's fraction must lie in [0, 1]";
  if (!(k.sleep_motion >= 0.0f)) return "the still threshold must not be negative";
  if (k.bounds && !(finite(k.lo_x) && finite(k.hi_x) && finite(k.lo_y) && finite(k.hi_y))) {
    return "the walls must be finite";
  }
  if (k.kernels == nullptr || k.simd == SimdTarget::automatic) return "no kernels: StepConstants::from resolves them";
  return {};
}

// FNV-1a over the bits of every pinned particle's position and previous position.
std::uint64_t pinned_hash(const Cloth& c) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  auto add = [&h](float v) {
    h ^= std::bit_cast<std::uint32_t>(v);
    h *= 0x100000001b3ULL;
  };
  const std::size_t columns = static_cast<std::size_t>(c.columns());
  for (int r = 0; r < c.rows(); ++r) {
    if (!c.row_has_pin(r)) continue;
    for (std::size_t i = static_cast<std::size_t>(r) * columns; i < (static_cast<std::size_t>(r) + 1) * columns; ++i) {
      if (c.inv_mass[i] != 0.0f) continue;
      add(c.x[i]);
      add(c.y[i]);
      add(c.prev_x[i]);
      add(c.prev_y[i]);
    }
  }
  return h;
}

}  // namespace

std::string step_entry_problem(const Cloth& cloth, const StepContext& ctx) {
  if (std::string p = arrays_problem(cloth); !p.empty()) return p;
  if (std::string p = constants_problem(ctx.constants); !p.empty()) return p;
  for (const PointerSegment& s : ctx.pointers) {
    if (static_cast<int>(s.action) > static_cast<int>(PointerAction::tear)) return "a segment has no known action";
  }
  return {};
}

std::string segments_problem(std::span<const PointerSegment> segments, std::size_t capacity) {
  // The message is built only for a segment that fails: this runs on every substep.
  auto of_source = [](const PointerSegment& s, const char* what) {
    return "the segment of source " + std::to_string(s.source) + what;
  };
  for (const PointerSegment& s : segments) {
    if (!segment_finite(s)) return of_source(s, " is not finite");
    if (s.source >= capacity) return of_source(s, " names no slot");
    if (s.action != PointerAction::influence && s.action != PointerAction::tear) return of_source(s, " does not act");
  }
  return {};
}

SubstepBefore SubstepBefore::of(const Cloth& cloth, std::span<const PointerSegment> segments) {
  SubstepBefore b;
  b.finite = true;
  for (const PointerSegment& s : segments) b.finite = b.finite && segment_finite(s);
  b.finite = b.finite && state_finite(cloth);
  b.pinned_state = pinned_hash(cloth);
  return b;
}

std::string substep_problem(const SubstepBefore& before, const Cloth& cloth, const StepConstants& k) {
  if (pinned_hash(cloth) != before.pinned_state) return "a pinned particle moved in the substep";
  if (!before.finite) return {};
  // A margin over half the box leaves no room between two walls (the config refuses it):
  // bounds then clamps onto one of them, so that axis has no inside to check.
  const bool walls_x = k.bounds && k.lo_x <= k.hi_x, walls_y = k.bounds && k.lo_y <= k.hi_y;
  if (state_finite(cloth) && !(walls_x && free_outside(cloth.x, cloth.inv_mass, k.lo_x, k.hi_x)) &&
      !(walls_y && free_outside(cloth.y, cloth.inv_mass, k.lo_y, k.hi_y))) {
    return {};
  }
  // Something is wrong: find the first particle, for the message.
  for (std::size_t i = 0; i < cloth.particle_count(); ++i) {
    if (!particle_finite(cloth, i)) return particle_at(cloth, i) + " is not finite after a substep from a finite state";
    if (cloth.inv_mass[i] == 0.0f) continue;
    const float x = cloth.x[i], y = cloth.y[i];
    if ((walls_x && (x < k.lo_x || x > k.hi_x)) || (walls_y && (y < k.lo_y || y > k.hi_y))) {
      return particle_at(cloth, i) + " is free and outside the walls after the bounds stage";
    }
  }
  return {};
}

std::string run_problem(const Cloth& c, LinkSet set, int r, std::size_t a0, std::size_t b0, const LinkFlag* alive,
                        int n) {
  const std::size_t count = static_cast<std::size_t>(n);
  const std::size_t particles = c.particle_count();
  if (n < 0 || a0 + count > particles || b0 + count > particles) return "a link's end lies outside the particle arrays";
  if (n > 0 && a0 < b0 + count && b0 < a0 + count) return "a run's two ends overlap: a particle in two of its links";
  const bool vertical = set == LinkSet::vertical_even || set == LinkSet::vertical_odd;
  const std::vector<LinkFlag>& flags = vertical ? c.vertical_alive : c.horizontal_alive;
  // alive may point one past the end of the flags (an empty run): compared as addresses.
  const auto base = reinterpret_cast<std::uintptr_t>(flags.data());
  const auto at = reinterpret_cast<std::uintptr_t>(alive);
  if (at < base || (at - base) % sizeof(LinkFlag) != 0 || (at - base) / sizeof(LinkFlag) + count > flags.size()) {
    return "a run's flags lie outside its flag array";
  }
  const std::size_t flag = (at - base) / sizeof(LinkFlag);
  const int columns = c.columns();
  if (!vertical && (r < 0 || r >= c.rows())) return "a horizontal run lies in a row outside the cloth";
  bool first_link = true;
  int links = 0;
  switch (set) {
    case LinkSet::horizontal_even:
      links = columns / 2;
      first_link = n == 0 || (a0 == c.slot(r, 0) && b0 == c.slot(r, 1) && flag == c.horizontal_link_slot(r, 0));
      break;
    case LinkSet::horizontal_odd:
      links = (columns - 1) / 2;
      first_link = n == 0 || (a0 == c.slot(r, 1) && b0 == c.slot(r, 2) && flag == c.horizontal_link_slot(r, 1));
      break;
    case LinkSet::vertical_even:
    case LinkSet::vertical_odd: {
      const int q = 2 * r + (set == LinkSet::vertical_odd ? 1 : 0);
      if (q < 0 || q + 1 >= c.rows()) return "a vertical run joins rows outside the cloth";
      links = columns;
      first_link = a0 == c.slot(q, 0) && b0 == c.slot(q + 1, 0) && flag == c.vertical_link_slot(q, 0);
      break;
    }
  }
  if (n != links) return "a run does not hold every link of its set in its row";
  if (!first_link) return "a run does not start at its set's first link in its row";
  return {};
}

std::string split_problem(int items, int tasks) {
  if (items < 0 || tasks < 1) return "a split needs items >= 0 and at least one task";
  int end = 0;
  for (int t = 0; t < tasks; ++t) {
    const Range part = split_range(items, tasks, t);
    if (part.begin != end || part.end < part.begin) return "the tasks' ranges overlap or leave a gap";
    end = part.end;
  }
  if (end != items) return "the tasks' ranges do not end at the last item";
  return {};
}

}  // namespace curtain::sim
