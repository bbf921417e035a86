// The defs' problem(): every field against the range declared beside it, as the config
// schema checks it (config/src/schema.cpp), so a def the config accepts has no problem.
#include "curtain/sim/sim_def.hpp"

#include <charconv>
#include <cmath>
#include <initializer_list>

namespace curtain::sim {

namespace {

// Whole numbers as integers (1000000, not 1e+06), the rest as the shortest decimal.
std::string text(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}

std::string outside(const char* field, double value, double lo, double hi, bool lo_exclusive, const char* unit = "") {
  return std::string(field) + " = " + text(value) + " is outside " + (lo_exclusive ? "(" : "[") + text(lo) + ", " +
         text(hi) + "]" + unit;
}

std::string check(const char* field, int value, const ValueRange& range) {
  return range.contains(static_cast<double>(value))
             ? std::string()
             : outside(field, static_cast<double>(value), range.min, range.max, range.min_exclusive);
}

// Against the bounds as floats, as the config checks the float the sim gets.
std::string check(const char* field, float value, const ValueRange& range) {
  const float lo = static_cast<float>(range.min), hi = static_cast<float>(range.max);
  const bool in = (range.min_exclusive ? value > lo : value >= lo) && value <= hi;
  return in ? std::string() : outside(field, value, range.min, range.max, range.min_exclusive);
}

// A duration in ns whose range is in units of `unit_ns` ns (the config key's ms or s).
std::string check_ns(const char* field, std::int64_t ns, const ValueRange& range, double unit_ns) {
  const long long lo = std::llround(range.min * unit_ns), hi = std::llround(range.max * unit_ns);
  if (ns >= lo && ns <= hi) return {};
  return outside(field, static_cast<double>(ns), static_cast<double>(lo), static_cast<double>(hi), false, " ns");
}

template <class Enum>
std::string check_enum(const char* field, Enum value, Enum last) {
  if (static_cast<int>(value) <= static_cast<int>(last)) return {};
  return std::string(field) + " = " + std::to_string(static_cast<int>(value)) + " is not one of its values";
}

std::string first(std::initializer_list<std::string> problems) {
  for (const std::string& p : problems) {
    if (!p.empty()) return p;
  }
  return {};
}

std::string prefixed(const char* part, std::string problem) { return problem.empty() ? problem : part + problem; }

constexpr double kMs = 1e6, kS = 1e9;

}  // namespace

std::string ClothDef::problem() const {
  return first({check("columns", columns, columns_range), check("rows", rows, rows_range),
                check("spacing", spacing, spacing_range), check_enum("pin", pin, PinMode::top_floor),
                check("pin_every", pin_every, pin_every_range), check("stiffness", stiffness, stiffness_range),
                check("top", top, top_range)});
}

std::string WorldDef::problem() const {
  return first(
      {check("width", width, size_range), check("height", height, size_range), check("margin", margin, margin_range)});
}

std::string TearDef::problem() const { return check("distance", distance, distance_range); }

std::string PointerDef::problem() const {
  return first({check("influence_radius", influence_radius, influence_radius_range),
                check("tear_radius", tear_radius, tear_radius_range),
                check("force_scale", force_scale, force_scale_range),
                check_ns("timeout_ns", timeout_ns, timeout_ms_range, kMs),
                check_enum("profile", profile, InfluenceProfile::smooth)});
}

std::string StepDef::problem() const {
  return first({check_ns("timestep_ns", timestep_ns, timestep_ms_range, kMs),
                check("iterations", iterations, iterations_range), check("gravity", gravity, gravity_range),
                check("damping", damping, damping_range), check("sleep_speed", sleep_speed, sleep_speed_range),
                check_ns("sleep_delay_ns", sleep_delay_ns, sleep_delay_s_range, kS),
                check("max_substeps", max_substeps, max_substeps_range),
                threads == kAutoThreads ? std::string() : check("threads", threads, threads_range),
                check_enum("simd", simd, SimdTarget::sve2)});
}

std::string SimDef::problem() const {
  return first({prefixed("cloth.", cloth.problem()), prefixed("world.", world.problem()),
                prefixed("step.", step.problem()), prefixed("tear.", tear.problem()),
                prefixed("pointer.", pointer.problem())});
}

}  // namespace curtain::sim
