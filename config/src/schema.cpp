#include "curtain/config/schema.hpp"

#include "curtain/util/printable.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "curtain/input/homography.hpp"
#include "curtain/input/net_address.hpp"
#include "curtain/render/warp.hpp"
#include "curtain/sim/simd.hpp"
#include "curtain/sim/simulation.hpp"
#include "curtain/sim/value_range.hpp"

namespace curtain::config {

namespace {

std::string bound_text(double v);
std::string number_text(double v);
std::string quote(std::string_view s);
// One tuple as TOML: [15.0, 3, "approximate"].
std::string tuple_text(const Tuple& t);
// One element, or a tuple, as TOML with strings cut as echo() cuts them (for messages).
std::string shown_scalar(const Scalar& e);
std::string shown_tuple(const Tuple& t);

// "[lo, hi]" or "(lo, hi]".
std::string range_text(double lo, double hi, bool lo_exclusive) {
  return std::string(lo_exclusive ? "(" : "[") + bound_text(lo) + ", " + bound_text(hi) + "]";
}

// Builders. `ref` maps a Config to the field the key stands for; the getter reads the
// same field through it, so a key can never read one field and write another. `range` is
// the field's own `<field>_range` member (defs.hpp), in the key's unit: ranges are written
// there once, never here. `ref` is a FieldRef, not a template parameter, so that each
// builder is compiled once per field type instead of once per key (this file's build time).
template <class T>
using FieldRef = std::function<T&(Config&)>;
template <class Ref>
using FieldType = std::remove_reference_t<std::invoke_result_t<Ref, Config&>>;

template <class T>
Key integer_key_of(std::string name, std::string unit, std::string help, sim::ValueRange range, FieldRef<T> ref) {
  Key k;
  k.name = std::move(name);
  k.kind = Kind::integer;
  k.unit = std::move(unit);
  k.help = std::move(help);
  k.min = range.min;
  k.max = range.max;
  k.min_exclusive = range.min_exclusive;
  // The range must fit the field (an int, or an int64 for render.max_image_pixels), so a value the
  // range accepts is stored unchanged; checked once, when the schema is built.
  static_assert(std::is_integral_v<T>);
  if (!(range.min >= static_cast<double>(std::numeric_limits<T>::min()) &&
        range.max <= static_cast<double>(std::numeric_limits<T>::max()))) {
    throw std::logic_error(k.name + ": its range does not fit the field's type");
  }
  k.get = [ref](const Config& c) { return Value{static_cast<std::int64_t>(ref(const_cast<Config&>(c)))}; };
  k.set = [ref](Config& c, const Value& v) { ref(c) = static_cast<T>(std::get<std::int64_t>(v)); };
  return k;
}

template <class Ref>
Key integer_key(std::string name, std::string unit, std::string help, sim::ValueRange range, Ref ref) {
  return integer_key_of<FieldType<Ref>>(std::move(name), std::move(unit), std::move(help), range,
                                        FieldRef<FieldType<Ref>>(std::move(ref)));
}

// A float field shows as the shortest decimal that reads back as the same float
// ("0.15", not "0.150000006").
double shown(float v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::strtod(std::string(buf, end).c_str(), nullptr);
}
double shown(double v) { return v; }

template <class T>
Key number_key_of(std::string name, std::string unit, std::string help, sim::ValueRange range, FieldRef<T> ref) {
  const double lo = range.min, hi = range.max;
  const bool lo_exclusive = range.min_exclusive;
  Key k;
  k.name = std::move(name);
  k.kind = Kind::number;
  k.unit = std::move(unit);
  k.help = std::move(help);
  k.min = lo;
  k.max = hi;
  k.min_exclusive = lo_exclusive;
  static_assert(std::is_floating_point_v<T>);
  k.get = [ref](const Config& c) { return Value{shown(ref(const_cast<Config&>(c)))}; };
  k.set = [ref](Config& c, const Value& v) { ref(c) = static_cast<T>(std::get<double>(v)); };
  if constexpr (!std::is_same_v<T, double>) {
    // The range holds for the value the sim gets, not only for the double that was
    // read: 5e-324 passes (0, 1000] but is 0 as a float, and 1e39 is inf. Rounding to
    // float is monotonic, so this only refuses values that round onto an excluded bound
    // or overflow; every value that was accepted before and stays in range still is.
    k.check = [lo, hi, lo_exclusive](const Value& v) -> std::string {
      const double d = std::get<double>(v);
      const T stored = static_cast<T>(d);
      const T lo_t = static_cast<T>(lo), hi_t = static_cast<T>(hi);
      const bool below = lo_exclusive ? !(stored > lo_t) : !(stored >= lo_t);
      const bool overflows = std::isfinite(d) && !std::isfinite(stored);
      if (below || stored > hi_t || overflows) {
        return number_text(d) + " is out of range " + range_text(lo, hi, lo_exclusive) +
               " as a 32-bit float, which makes it " + number_text(static_cast<double>(stored));
      }
      return "";
    };
  }
  return k;
}

template <class Ref>
Key number_key(std::string name, std::string unit, std::string help, sim::ValueRange range, Ref ref) {
  return number_key_of<FieldType<Ref>>(std::move(name), std::move(unit), std::move(help), range,
                                       FieldRef<FieldType<Ref>>(std::move(ref)));
}

// A duration given in `unit_ns` units (1e6 for ms, 1e9 for s), stored as integer ns.
// `range` is in `unit`, like the key (e.g. ms), not in the field's ns.
Key duration_key(std::string name, std::string unit, double unit_ns, std::string help, sim::ValueRange range,
                 FieldRef<std::int64_t> ref) {
  const double lo = range.min, hi = range.max;
  Key k;
  k.name = std::move(name);
  k.kind = Kind::number;
  k.unit = std::move(unit);
  k.help = std::move(help);
  k.min = lo;
  k.max = hi;
  // The check below compares whole ns against both bounds inclusively.
  if (range.min_exclusive) throw std::logic_error(k.name + ": a duration's range cannot exclude its minimum");
  k.get = [ref, unit_ns](const Config& c) { return Value{static_cast<double>(ref(const_cast<Config&>(c))) / unit_ns}; };
  k.set = [ref, unit_ns](Config& c, const Value& v) {
    ref(c) = static_cast<std::int64_t>(std::llround(std::get<double>(v) * unit_ns));
  };
  // The range holds for the integer ns the sim gets: a value that rounds to fewer ns
  // than the bound allows (e.g. 1e-300 ms is 0 ns) or does not fit in 64 bits is refused.
  k.check = [lo, hi, unit_ns](const Value& v) -> std::string {
    const double ns = std::get<double>(v) * unit_ns;
    const bool fits = std::fabs(ns) < 9.0e18;  // llround is only defined within int64
    const long long stored = fits ? std::llround(ns) : 0;
    if (!fits || stored < std::llround(lo * unit_ns) || stored > std::llround(hi * unit_ns)) {
      return number_text(std::get<double>(v)) + " is out of range " + range_text(lo, hi, false) +
             (fits ? " once stored as " + std::to_string(stored) + " ns" : " once stored in ns");
    }
    return "";
  };
  return k;
}

Key bool_key(std::string name, std::string help, FieldRef<bool> ref) {
  Key k;
  k.name = std::move(name);
  k.kind = Kind::boolean;
  k.help = std::move(help);
  k.get = [ref](const Config& c) { return Value{ref(const_cast<Config&>(c))}; };
  k.set = [ref](Config& c, const Value& v) { ref(c) = std::get<bool>(v); };
  return k;
}

// An integer key that also takes "auto", stored as sim::StepDef::kAutoThreads.
Key threads_key(std::string name, std::string help, sim::ValueRange range, FieldRef<int> ref) {
  Key k = integer_key(std::move(name), "", std::move(help), range, ref);
  k.word = "auto";
  k.get = [ref](const Config& c) {
    const int v = ref(const_cast<Config&>(c));
    return v == sim::StepDef::kAutoThreads ? Value{std::string("auto")} : Value{static_cast<std::int64_t>(v)};
  };
  k.set = [ref](Config& c, const Value& v) {
    ref(c) = std::holds_alternative<std::string>(v) ? sim::StepDef::kAutoThreads
                                                    : static_cast<int>(std::get<std::int64_t>(v));
  };
  return k;
}

Key string_key(std::string name, std::string help, FieldRef<std::string> ref,
               std::function<std::string(const Value&)> check = {}) {
  Key k;
  k.name = std::move(name);
  k.kind = Kind::string;
  k.help = std::move(help);
  k.get = [ref](const Config& c) { return Value{ref(const_cast<Config&>(c))}; };
  k.set = [ref](Config& c, const Value& v) { ref(c) = std::get<std::string>(v); };
  k.check = std::move(check);
  return k;
}

// An enum spelled as one of `names`; `values[i]` is what names[i] means.
template <class E>
Key choice_key(std::string name, std::string help, std::vector<std::string> names, std::vector<E> values,
               FieldRef<E> ref) {
  Key k;
  k.name = std::move(name);
  k.kind = Kind::choice;
  k.help = std::move(help);
  k.choices = names;
  k.get = [ref, names, values](const Config& c) {
    const E e = ref(const_cast<Config&>(c));
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (values[i] == e) return Value{names[i]};
    }
    return Value{std::string{}};
  };
  k.set = [ref, names, values](Config& c, const Value& v) {
    const auto& s = std::get<std::string>(v);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == s) ref(c) = values[i];
    }
  };
  return k;
}

// sim.simd: every target name of every architecture is a choice (the docs are the same
// on every machine); one this CPU or build lacks is refused with what it does have.
Key simd_key() {
  std::vector<std::string> names;
  std::vector<sim::SimdTarget> values;
  for (const sim::SimdTargetName& n : sim::kSimdTargetNames) {
    names.emplace_back(n.name);
    values.push_back(n.target);
  }
  Key k = choice_key<sim::SimdTarget>(
      "sim.simd",
      "vector instructions of the step's kernels: \"auto\" picks the best this CPU has, a name forces one "
      "(for measurement); the state is bit-identical on every one",
      names, values, [](Config& c) -> sim::SimdTarget& { return c.sim.step.simd; });
  k.check = [](const Value& v) -> std::string {
    const std::string& name = std::get<std::string>(v);
    const auto target = sim::parse_simd_target(name);
    if (!target || sim::simd_target_available(*target)) return "";
    const std::vector<sim::SimdTarget> built = sim::built_simd_targets();
    const bool built_here = std::find(built.begin(), built.end(), *target) != built.end();
    std::string have;
    for (const sim::SimdTarget t : sim::available_simd_targets()) {
      have += (have.empty() ? "" : ", ") + std::string(sim::simd_target_name(t));
    }
    return "\"" + name + "\" is not available " +
           (built_here ? "on this CPU" : "in this build (another architecture's)") + "; this machine has " + have +
           " (\"auto\" picks the best)";
  };
  return k;
}

Key string_choice_key(std::string name, std::string help, std::vector<std::string> names, FieldRef<std::string> ref) {
  Key k = string_key(std::move(name), std::move(help), ref);
  k.kind = Kind::choice;
  k.choices = std::move(names);
  return k;
}

Key string_list_key(std::string name, std::string help, FieldRef<std::vector<std::string>> ref,
                    std::function<std::string(const Value&)> check = {}) {
  Key k;
  k.name = std::move(name);
  k.kind = Kind::string_list;
  k.help = std::move(help);
  k.get = [ref](const Config& c) { return Value{ref(const_cast<Config&>(c))}; };
  k.set = [ref](Config& c, const Value& v) { ref(c) = std::get<std::vector<std::string>>(v); };
  k.check = std::move(check);
  return k;
}

// `range` is each element's.
template <class T>
Key integer_list_key_of(std::string name, std::string help, sim::ValueRange range, FieldRef<std::vector<T>> ref) {
  Key k;
  k.name = std::move(name);
  k.kind = Kind::integer_list;
  k.help = std::move(help);
  k.min = range.min;
  k.max = range.max;
  // validate_value checks list elements against [min, max] only.
  if (range.min_exclusive) throw std::logic_error(k.name + ": a list's range cannot exclude its minimum");
  static_assert(std::is_integral_v<T>);
  if (!(range.min >= static_cast<double>(std::numeric_limits<T>::min()) &&
        range.max <= static_cast<double>(std::numeric_limits<T>::max()))) {
    throw std::logic_error(k.name + ": its range does not fit the field's type");
  }
  k.get = [ref](const Config& c) {
    std::vector<std::int64_t> out;
    for (const T v : ref(const_cast<Config&>(c))) out.push_back(static_cast<std::int64_t>(v));
    return Value{out};
  };
  k.set = [ref](Config& c, const Value& v) {
    auto& field = ref(c);
    field.clear();
    for (std::int64_t e : std::get<std::vector<std::int64_t>>(v)) field.push_back(static_cast<T>(e));
  };
  return k;
}

template <class Ref>
Key integer_list_key(std::string name, std::string help, sim::ValueRange range, Ref ref) {
  using T = typename FieldType<Ref>::value_type;
  return integer_list_key_of<T>(std::move(name), std::move(help), range, FieldRef<std::vector<T>>(std::move(ref)));
}

// A list of finite numbers (integers in the file are read as numbers); `check` sees the
// whole list (its length, what the numbers mean together).
Key number_list_key(std::string name, std::string unit, std::string help, FieldRef<std::vector<double>> ref,
                    std::function<std::string(const Value&)> check) {
  Key k;
  k.name = std::move(name);
  k.kind = Kind::number_list;
  k.unit = std::move(unit);
  k.help = std::move(help);
  k.min = -std::numeric_limits<double>::max();
  k.max = std::numeric_limits<double>::max();
  k.get = [ref](const Config& c) { return Value{ref(const_cast<Config&>(c))}; };
  k.set = [ref](Config& c, const Value& v) { ref(c) = std::get<std::vector<double>>(v); };
  k.check = std::move(check);
  return k;
}

// The ladder's h as its key's unit: ms, like sim.timestep_ms.
constexpr double kNsPerMs = 1e6;

std::string link_solve_name(sim::LinkSolve solve) {
  return solve == sim::LinkSolve::approximate ? "approximate" : "exact";
}

// One validated entry of sim.ladder as the level it stands for; an entry that gives no
// link solve runs exact.
QualityLevel level_of(const Tuple& t) {
  QualityLevel level;
  level.timestep_ns = std::llround(std::get<double>(t[0]) * kNsPerMs);
  level.iterations = static_cast<int>(std::get<std::int64_t>(t[1]));
  level.link_solve = t.size() > 2 && std::get<std::string>(t[2]) == "approximate" ? sim::LinkSolve::approximate
                                                                                  : sim::LinkSolve::exact;
  return level;
}

// sim.ladder: [[h_ms, K], ...], each entry optionally with its link solve ("exact" is
// written back without it).
Key ladder_key() {
  Key k;
  k.name = "sim.ladder";
  k.kind = Kind::tuple_list;
  k.help =
      "the levels of sim.quality = \"adaptive\", from the most accurate to the cheapest, each on the cloth's Pareto "
      "front (`curtain sweep --ladder F` writes them); level 0 is where it starts. The default is the default "
      "curtain's, from `bench/sweep_scenes.sh ladder` (docs/performance.md, What each level costs a visitor)";
  const sim::ValueRange h = sim::StepDef::timestep_ms_range, passes = sim::StepDef::iterations_range;
  k.fields = {TupleField{"h", Kind::number, "ms", h.min, h.max, {}},
              TupleField{"K", Kind::integer, "", passes.min, passes.max, {}},
              TupleField{"link solve", Kind::choice, "", 0, 0, {"exact", "approximate"}}};
  k.required_fields = 2;
  k.max_entries = QualityDef::kMaxLevels;
  k.get = [](const Config& c) {
    std::vector<Tuple> out;
    for (const QualityLevel& level : c.quality.ladder) {
      Tuple t{Scalar{static_cast<double>(level.timestep_ns) / kNsPerMs},
              Scalar{static_cast<std::int64_t>(level.iterations)}};
      if (level.link_solve != sim::LinkSolve::exact) t.emplace_back(link_solve_name(level.link_solve));
      out.push_back(std::move(t));
    }
    return Value{out};
  };
  k.set = [](Config& c, const Value& v) {
    c.quality.ladder.clear();
    for (const Tuple& t : std::get<std::vector<Tuple>>(v)) c.quality.ladder.push_back(level_of(t));
  };
  // What the entries mean together: at least one, and no level twice (h compared as the
  // ns it is stored as).
  k.check = [](const Value& v) -> std::string {
    const auto& entries = std::get<std::vector<Tuple>>(v);
    if (entries.empty()) return "needs at least one level (level 0 is where sim.quality = \"adaptive\" starts)";
    std::vector<QualityLevel> seen;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const QualityLevel level = level_of(entries[i]);
      if (std::find(seen.begin(), seen.end(), level) != seen.end()) {
        return "entry " + std::to_string(i + 1) + " " + tuple_text(entries[i]) + " repeats an earlier level";
      }
      seen.push_back(level);
    }
    return "";
  };
  return k;
}

// A key whose 0 means "off" and whose other values must reach `floor` (within the range).
Key zero_or_at_least(Key k, double floor) {
  k.check = [floor, unit = k.unit](const Value& v) -> std::string {
    const double d = std::get<double>(v);
    if (d == 0.0 || d >= floor) return "";
    return number_text(d) + " is below the floor of " + bound_text(floor) + (unit.empty() ? "" : " " + unit) +
           " (0 turns it off)";
  };
  return k;
}

std::string check_color(const Value& v) {
  const auto& s = std::get<std::string>(v);
  const bool ok = s.size() == 7 && s[0] == '#' && std::all_of(s.begin() + 1, s.end(), [](char ch) {
                    return std::isxdigit(static_cast<unsigned char>(ch)) != 0;
                  });
  return ok ? "" : "expected a color \"#rrggbb\", got " + shown_value(v);
}

// A file path: at most ConfigFileDef::kMaxPathBytes, without control characters (it is
// shown in the log and opened as it is).
std::string check_file_path(const Value& v) {
  const auto& s = std::get<std::string>(v);
  if (s.size() > ConfigFileDef::kMaxPathBytes) {
    return "a path of at most " + std::to_string(ConfigFileDef::kMaxPathBytes) + " bytes, got " + shown_value(v);
  }
  const bool control =
      std::any_of(s.begin(), s.end(), [](char ch) { return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f; });
  return control ? "a path has no control characters, got " + shown_value(v) : "";
}

// Joint and point names are matched against what a bridge sends and shown in the log,
// the monitor and the overlay: a control character in one (NUL, ESC, a newline, DEL) can
// never be meant, and the decoder cuts what it receives to kMaxNameBytes.
std::string check_names(const Value& v) {
  for (const std::string& name : std::get<std::vector<std::string>>(v)) {
    const bool control = std::any_of(name.begin(), name.end(),
                                     [](char ch) { return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f; });
    if (control) return "a name has no control characters (NUL, ESC, newline, DEL), got " + shown_value(Value{name});
    if (name.size() > input::kMaxNameBytes) {
      return "a name is at most " + std::to_string(input::kMaxNameBytes) + " bytes (what curtain reads of one), got " +
             shown_value(Value{name});
    }
  }
  return "";
}

std::string check_ip(const std::string& s) {
  return input::parse_ipv4(s) ? "" : "expected an IPv4 address such as \"127.0.0.1\", got " + shown_value(Value{s});
}

std::string check_ip_list(const Value& v) {
  for (const auto& s : std::get<std::vector<std::string>>(v)) {
    if (auto e = check_ip(s); !e.empty()) return e;
  }
  return "";
}

std::string check_endpoint(const std::string& s) {
  return input::parse_endpoint(s) ? "" : "expected \"host:port\" with an IPv4 host, got " + shown_value(Value{s});
}

std::string check_endpoint_list(const Value& v) {
  for (const auto& s : std::get<std::vector<std::string>>(v)) {
    if (auto e = check_endpoint(s); !e.empty()) return e;
  }
  return "";
}

// Each message is matched against a mapping's joints (and keep-alives go out per joint),
// so the list is short and has no repeats.
std::string check_joint_list(const Value& v) {
  const auto& joints = std::get<std::vector<std::string>>(v);
  if (joints.size() > input::MappingDef::kMaxJoints) {
    return std::to_string(joints.size()) + " joints; at most " + std::to_string(input::MappingDef::kMaxJoints);
  }
  for (auto joint = joints.begin(); joint != joints.end(); ++joint) {
    if (std::find(joints.begin(), joint, *joint) != joint) return shown_value(Value{*joint}) + " is listed twice";
  }
  return check_names(v);
}

using input::Dialect;
using input::GateMode;
using sim::PinMode;
using sim::PointerAction;

// The keys of one mapping under `p` ("mapping.tuio." or "custom.<name>."); `m` gives the
// mapping in a Config. d is Dialect::custom for a [custom.<name>] table.
template <class MapRef>
void add_mapping_fields(std::vector<Key>& keys, const std::string& p, Dialect d, MapRef m) {
  using input::MappingDef;
  keys.push_back(
      bool_key(p + "enabled", "accept this dialect at all", [m](Config& c) -> bool& { return m(c).enabled; }));
  if (input::has_joints(d)) {
    const char* help =
        d == Dialect::tuio    ? "TUIO profiles whose entries are pointers (2Dcur fingers, 2Dobj fiducials, 2Dblb blobs)"
        : d == Dialect::tuio2 ? "TUIO 2.0 components that are pointers (ptr, tok, bnd)"
        : d == Dialect::custom
            ? "joints used as pointers (from the address's {joint}, joint_arg or point_names); [] = every one"
            : "joint names used as pointers, as the bridge spells them";
    keys.push_back(string_list_key(
        p + "joints", std::string(help) + "; at most 64, none twice",
        [m](Config& c) -> std::vector<std::string>& { return m(c).joints; }, check_joint_list));
    keys.push_back(string_list_key(
        p + "tear_joints",
        "joints that tear while the others do what action says (one hand cuts, the other pushes); each must be in "
        "joints",
        [m](Config& c) -> std::vector<std::string>& { return m(c).tear_joints; }, check_joint_list));
  }
  const char* units = input::coordinate_unit(d);
  keys.push_back(number_key(p + "x_min", units, "input x that maps to the world box's left edge",
                            MappingDef::calibration_range, [m](Config& c) -> float& { return m(c).x_min; }));
  keys.push_back(number_key(p + "x_max", units, "input x that maps to the right edge (x_max < x_min flips the axis)",
                            MappingDef::calibration_range, [m](Config& c) -> float& { return m(c).x_max; }));
  keys.push_back(number_key(p + "y_min", units, "input y that maps to the world box's top edge",
                            MappingDef::calibration_range, [m](Config& c) -> float& { return m(c).y_min; }));
  keys.push_back(number_key(p + "y_max", units, "input y that maps to the bottom edge", MappingDef::calibration_range,
                            [m](Config& c) -> float& { return m(c).y_max; }));
  keys.push_back(
      bool_key(p + "mirror", "mirror horizontally after calibration", [m](Config& c) -> bool& { return m(c).mirror; }));
  keys.push_back(number_list_key(
      p + "transform", "",
      "raw (x, y) to world px: a row-major 3x3 homography, nine numbers (`curtain calibrate` fits it); replaces x_min "
      ".. y_max and mirror; [] = the ranges",
      [m](Config& c) -> std::vector<double>& { return m(c).transform; },
      [](const Value& v) {
        const auto& numbers = std::get<std::vector<double>>(v);
        return numbers.empty() ? std::string{} : input::transform_problem(numbers);
      }));
  keys.push_back(choice_key<PointerAction>(p + "action", "what these pointers do to the cloth",
                                           {"influence", "tear", "none"},
                                           {PointerAction::influence, PointerAction::tear, PointerAction::none},
                                           [m](Config& c) -> PointerAction& { return m(c).action; }));
  if (input::has_gate(d)) {
    const std::string torso = d == Dialect::custom
                                  ? std::string("; custom mappings have no torso, so not torso_distance")
                                  : std::string(" (its torso joint: ") + input::torso_joint(d) + ")";
    keys.push_back(choice_key<GateMode>(
        p + "gate", "when a hand acts: always, by depth from the sensor, or by distance in front of the torso" + torso,
        {"none", "depth", "torso_distance"}, {GateMode::none, GateMode::depth, GateMode::torso_distance},
        [m](Config& c) -> GateMode& { return m(c).gate; }));
    keys.push_back(number_key(p + "gate_min_m", "m", "gate window start", MappingDef::gate_range,
                              [m](Config& c) -> float& { return m(c).gate_min_m; }));
    keys.push_back(number_key(p + "gate_max_m", "m", "gate window end", MappingDef::gate_range,
                              [m](Config& c) -> float& { return m(c).gate_max_m; }));
  }
  if (d == Dialect::osceleton) {
    keys.push_back(choice_key<input::OsceletonCoordinates>(
        p + "coordinates",
        "how OSCeleton scales /joint: auto tells -xr's raw mm from the default by z (raw z is beyond 8); normalised; "
        "raw_mm (-xr). Calibrate in the normalised units either way",
        {"auto", "normalised", "raw_mm"},
        {input::OsceletonCoordinates::automatic, input::OsceletonCoordinates::normalised,
         input::OsceletonCoordinates::raw_mm},
        [m](Config& c) -> input::OsceletonCoordinates& { return m(c).coordinates; }));
    keys.push_back(number_key(p + "z_multiplier", "", "the -mz OSCeleton runs with, so the depth gates get metres",
                              MappingDef::z_multiplier_range, [m](Config& c) -> float& { return m(c).z_multiplier; }));
    keys.push_back(number_key(p + "z_offset", "", "the -oz OSCeleton runs with", MappingDef::z_offset_range,
                              [m](Config& c) -> float& { return m(c).z_offset; }));
  }
  keys.push_back(number_key(
      p + "filter_min_cutoff_hz", "Hz",
      "One Euro filter cutoff at rest; lower removes more still-hand jitter; 0 turns the filter off",
      MappingDef::filter_min_cutoff_hz_range, [m](Config& c) -> float& { return m(c).filter_min_cutoff_hz; }));
  keys.push_back(number_key(p + "filter_beta", "1/px",
                            "One Euro speed coefficient; higher follows fast moves with less lag",
                            MappingDef::filter_beta_range, [m](Config& c) -> float& { return m(c).filter_beta; }));
  keys.push_back(number_key(p + "filter_d_cutoff_hz", "Hz", "cutoff of the One Euro speed estimate",
                            MappingDef::filter_d_cutoff_hz_range,
                            [m](Config& c) -> float& { return m(c).filter_d_cutoff_hz; }));
  keys.push_back(number_key(p + "dead_zone_px", "px", "moves smaller than this from the last position sent are ignored",
                            MappingDef::dead_zone_px_range, [m](Config& c) -> float& { return m(c).dead_zone_px; }));
  keys.push_back(
      number_key(p + "max_speed_px_s", "px/s", "fastest a pointer may move; faster samples are limited to it",
                 MappingDef::max_speed_px_s_range, [m](Config& c) -> float& { return m(c).max_speed_px_s; }));
  keys.push_back(number_key(p + "force_scale", "", "multiplies pointer.force_scale for this dialect",
                            MappingDef::force_scale_range, [m](Config& c) -> float& { return m(c).force_scale; }));
  const bool alive_list = d == Dialect::tuio || d == Dialect::tuio2;
  keys.push_back(
      duration_key(p + "timeout_ms", "ms", 1e6,
                   alive_list ? "a cursor no message named for this long ends: the backstop for a tracker that died "
                                "(a server sends nothing while nothing moves; each alive list naming a cursor keeps "
                                "it); 0 = pointer.timeout_ms"
                              : "a source silent this long ends; 0 = pointer.timeout_ms",
                   MappingDef::timeout_ms_range, [m](Config& c) -> std::int64_t& { return m(c).timeout_ns; }));
}

void add_mapping_keys(std::vector<Key>& keys, Dialect d, std::size_t index) {
  const std::string p = std::string("mapping.") + input::dialect_name(d) + ".";
  add_mapping_fields(keys, p, d, [index](Config& c) -> input::MappingDef& { return c.input.mappings[index]; });
}

// The [custom.<name>] table `name` in a Config, added (with its defaults) when missing.
input::CustomMappingDef& custom_named(Config& c, const std::string& name) {
  for (auto& custom : c.input.custom) {
    if (custom.name == name) return custom;
  }
  input::CustomMappingDef custom;
  custom.name = name;
  c.input.custom.push_back(std::move(custom));
  return c.input.custom.back();
}

std::string check_address_pattern(const Value& v) {
  const auto& s = std::get<std::string>(v);
  if (s.empty() || s[0] != '/') return "expected an OSC address pattern starting with '/', got " + shown_value(v);
  for (char ch : s) {
    if (static_cast<unsigned char>(ch) < 0x21 || ch == 0x7f || ch == '#' || ch == ',') {
      return "an OSC address has no spaces, control characters, '#' or ','; got " + shown_value(v);
    }
  }
  return "";
}

// Another valid value of `key` than `current`, or nothing for keys whose values the cloth
// never reads (strings and lists).
std::optional<Value> other_value(const Key& key, const Value& current) {
  switch (key.kind) {
    case Kind::boolean:
      return Value{!std::get<bool>(current)};
    case Kind::integer: {
      if (!std::holds_alternative<std::int64_t>(current)) return Value{static_cast<std::int64_t>(key.min)};
      const auto v = std::get<std::int64_t>(current);
      return Value{v == static_cast<std::int64_t>(key.min) ? v + 1 : static_cast<std::int64_t>(key.min)};
    }
    case Kind::number: {
      const double v = std::get<double>(current);
      return Value{v == key.max ? (key.min_exclusive ? (key.min + key.max) / 2 : key.min) : key.max};
    }
    case Kind::choice:
      for (const std::string& c : key.choices) {
        if (Value{c} != current) return Value{c};
      }
      return std::nullopt;
    default:
      return std::nullopt;
  }
}

// "Changing it rebuilds the cloth" comes from the sim's own rule (sim::rebuilds_cloth),
// asked once per key with the key changed from its default, so it cannot drift.
void mark_cloth_rebuilds(std::vector<Key>& keys) {
  const Config defaults;
  for (Key& key : keys) {
    const std::optional<Value> other = other_value(key, key.get(defaults));
    if (!other) continue;
    Config changed = defaults;
    key.set(changed, *other);
    key.rebuilds_cloth = sim::rebuilds_cloth(defaults.sim, changed.sim);
  }
}

std::vector<Key> build_schema() {
  std::vector<Key> k;
  // [cloth]
  k.push_back(integer_key("cloth.columns", "", "particles per row (the original: 81, i.e. 80 intervals)",
                          sim::ClothDef::columns_range, [](Config& c) -> int& { return c.sim.cloth.columns; }));
  k.push_back(integer_key("cloth.rows", "",
                          "particles per column (the original: 57); not used when cloth.pin is \"floor\" or "
                          "\"top+floor\", which derive the rows",
                          sim::ClothDef::rows_range, [](Config& c) -> int& { return c.sim.cloth.rows; }));
  k.push_back(number_key("cloth.spacing", "px", "rest length of every link", sim::ClothDef::spacing_range,
                         [](Config& c) -> float& { return c.sim.cloth.spacing; }));
  k.push_back(choice_key<PinMode>(
      "cloth.pin",
      "which particles are fixed; \"floor\" and \"top+floor\" fix the bottom row on the floor line (world.height - "
      "world.margin), with as many rows as fit from cloth.top down to it at cloth.spacing, spread evenly",
      {"top", "bottom", "top+bottom", "corners", "none", "floor", "top+floor"},
      {PinMode::top, PinMode::bottom, PinMode::top_bottom, PinMode::corners, PinMode::none, PinMode::floor,
       PinMode::top_floor},
      [](Config& c) -> PinMode& { return c.sim.cloth.pin; }));
  k.push_back(integer_key("cloth.pin_every", "",
                          "pin every n-th particle of a pinned edge (curtain rings); the last one is always pinned",
                          sim::ClothDef::pin_every_range, [](Config& c) -> int& { return c.sim.cloth.pin_every; }));
  k.push_back(number_key("cloth.stiffness", "", "fraction of each link's error corrected per pass",
                         sim::ClothDef::stiffness_range, [](Config& c) -> float& { return c.sim.cloth.stiffness; }));
  k.push_back(number_key("cloth.top", "px", "top edge of the cloth at rest, from the top of the world box",
                         sim::ClothDef::top_range, [](Config& c) -> float& { return c.sim.cloth.top; }));
  // [world]
  k.push_back(number_key("world.width", "px", "width of the world box", sim::WorldDef::size_range,
                         [](Config& c) -> float& { return c.sim.world.width; }));
  k.push_back(number_key("world.height", "px", "height of the world box", sim::WorldDef::size_range,
                         [](Config& c) -> float& { return c.sim.world.height; }));
  k.push_back(bool_key("world.bounds", "reflect particles off the world box walls",
                       [](Config& c) -> bool& { return c.sim.world.bounds; }));
  k.push_back(number_key("world.margin", "px", "distance of the walls inside the box edges",
                         sim::WorldDef::margin_range, [](Config& c) -> float& { return c.sim.world.margin; }));
  // [sim]
  k.push_back(duration_key("sim.timestep_ms", "ms", 1e6, "h, the fixed substep length", sim::StepDef::timestep_ms_range,
                           [](Config& c) -> std::int64_t& { return c.sim.step.timestep_ns; }));
  k.push_back(integer_key("sim.iterations", "", "K, relaxation passes per substep", sim::StepDef::iterations_range,
                          [](Config& c) -> int& { return c.sim.step.iterations; }));
  k.push_back(integer_key("sim.max_substeps", "",
                          "most substeps per frame; the rest of the time is dropped and counted",
                          sim::StepDef::max_substeps_range, [](Config& c) -> int& { return c.sim.step.max_substeps; }));
  k.push_back(number_key(
      "sim.gravity", "px/s^2",
      "acceleration of gravity, down; 196 is what the original showed (its nominal 392 entered as 0.5·a·dt²)",
      sim::StepDef::gravity_range, [](Config& c) -> float& { return c.sim.step.gravity; }));
  k.push_back(bool_key("sim.gravity_enabled", "gravity on (the 'g' key and /curtain/gravity toggle it)",
                       [](Config& c) -> bool& { return c.sim.step.gravity_enabled; }));
  k.push_back(number_key("sim.damping", "1/s",
                         "velocity decays as exp(-damping·t); 0.15 matches the original at its 15 ms step",
                         sim::StepDef::damping_range, [](Config& c) -> float& { return c.sim.step.damping; }));
  k.push_back(threads_key("sim.threads",
                          "threads stepping the cloth; \"auto\" = 1 up to " +
                              std::to_string(sim::kAutoThreadsParticles) +
                              " particles (where a second thread does not reliably pay), else every hardware thread; "
                              "results are bit-identical for any count",
                          sim::StepDef::threads_range, [](Config& c) -> int& { return c.sim.step.threads; }));
  k.push_back(simd_key());
  k.push_back(choice_key<sim::LinkSolve>(
      "sim.link_solve",
      "how a relaxation pass corrects a link: exact (the length by its square root, the original) or approximate "
      "(Jakobsen's square-root-free first-order form around the rest length: cheaper, pulls far-stretched links "
      "harder)",
      {"exact", "approximate"}, {sim::LinkSolve::exact, sim::LinkSolve::approximate},
      [](Config& c) -> sim::LinkSolve& { return c.sim.step.link_solve; }));
  k.push_back(choice_key<QualityDef::Mode>(
      "sim.quality",
      "fixed: h, K and the link solve as set, whatever they cost; adaptive: the levels of sim.ladder, stepped down "
      "before the substeps fall behind the wall clock and back up when the level above fits sim.quality_budget "
      "(sim.timestep_ms, sim.iterations and sim.link_solve are then not used)",
      {"fixed", "adaptive"}, {QualityDef::Mode::fixed, QualityDef::Mode::adaptive},
      [](Config& c) -> QualityDef::Mode& { return c.quality.mode; }));
  k.push_back(ladder_key());
  k.push_back(number_key("sim.quality_budget", "",
                         "adaptive: the share of wall time the substeps may take over a window before the level steps "
                         "down; a level is stepped up to only when it is predicted to need at most 0.6 of the budget",
                         QualityDef::budget_range, [](Config& c) -> double& { return c.quality.budget; }));
  k.push_back(number_key("sim.quality_dwell_s", "s",
                         "adaptive: the least time at a level before stepping up (doubled after each step up that had "
                         "to be taken back, so a level that does not fit is not tried again every few seconds)",
                         QualityDef::dwell_s_range, [](Config& c) -> double& { return c.quality.dwell_s; }));
  k.push_back(bool_key("sim.sleep",
                       "let a still cloth with nobody near it sleep (an empty gallery costs almost no CPU)",
                       [](Config& c) -> bool& { return c.sim.step.sleep; }));
  k.push_back(number_key("sim.sleep_speed", "px/s", "a particle slower than this counts as still",
                         sim::StepDef::sleep_speed_range, [](Config& c) -> float& { return c.sim.step.sleep_speed; }));
  k.push_back(duration_key("sim.sleep_after_s", "s", 1e9, "how long the cloth must be still before it sleeps",
                           sim::StepDef::sleep_delay_s_range,
                           [](Config& c) -> std::int64_t& { return c.sim.step.sleep_delay_ns; }));
  // [tear]
  k.push_back(bool_key("tear.enabled", "links may break (off: the tear test costs nothing)",
                       [](Config& c) -> bool& { return c.sim.tear.enabled; }));
  k.push_back(number_key("tear.distance", "px",
                         "a link longer than this breaks; must exceed cloth.spacing; inf never tears",
                         sim::TearDef::distance_range, [](Config& c) -> float& { return c.sim.tear.distance; }));
  // [pointer]
  k.push_back(number_key("pointer.influence_radius", "px", "particles this close to a pointer's path move with it",
                         sim::PointerDef::influence_radius_range,
                         [](Config& c) -> float& { return c.sim.pointer.influence_radius; }));
  k.push_back(choice_key<sim::InfluenceProfile>(
      "pointer.profile",
      "how influence falls off: original (inside pointer.influence_radius a particle takes the hand's motion, outside "
      "nothing; the motion spread over whole substeps) or smooth (falls smoothly to 0 at the radius and follows the "
      "hand's path in time, so the motion converges as sim.timestep_ms shrinks)",
      {"original", "smooth"}, {sim::InfluenceProfile::original, sim::InfluenceProfile::smooth},
      [](Config& c) -> sim::InfluenceProfile& { return c.sim.pointer.profile; }));
  k.push_back(
      number_key("pointer.tear_radius", "px", "particles this close to a tearing pointer's path lose their links",
                 sim::PointerDef::tear_radius_range, [](Config& c) -> float& { return c.sim.pointer.tear_radius; }));
  k.push_back(
      number_key("pointer.force_scale", "", "multiplies the displacement pointers give the cloth (lower = gentler)",
                 sim::PointerDef::force_scale_range, [](Config& c) -> float& { return c.sim.pointer.force_scale; }));
  k.push_back(duration_key(
      "pointer.timeout_ms", "ms", 1e6, "a source silent this long ends; its next sample is a re-entry",
      sim::PointerDef::timeout_ms_range, [](Config& c) -> std::int64_t& { return c.sim.pointer.timeout_ns; }));
  k.push_back(number_key("pointer.mouse_force_scale", "", "multiplies pointer.force_scale for the mouse",
                         input::InputDef::mouse_force_scale_range,
                         [](Config& c) -> float& { return c.input.mouse_force_scale; }));
  // [osc]
  k.push_back(string_key(
      "osc.bind", "address the listeners bind to; a LAN address logs a warning naming the allow lists",
      [](Config& c) -> std::string& { return c.input.osc.bind; },
      [](const Value& v) { return check_ip(std::get<std::string>(v)); }));
  k.push_back(integer_list_key("osc.ports", "UDP ports; each decodes every dialect; [] disables OSC input",
                               input::OscDef::ports_range,
                               [](Config& c) -> std::vector<int>& { return c.input.osc.ports; }));
  k.push_back(string_key(
      "osc.synapse_keepalive", "host:port that receives Synapse keep-alives every 2 s; \"\" turns them off",
      [](Config& c) -> std::string& { return c.input.osc.synapse_keepalive; },
      [](const Value& v) {
        const auto& s = std::get<std::string>(v);
        return s.empty() ? std::string{} : check_endpoint(s);
      }));
  k.push_back(integer_key("osc.max_datagram", "bytes", "larger datagrams are counted as oversized and dropped",
                          input::OscDef::max_datagram_range,
                          [](Config& c) -> int& { return c.input.osc.max_datagram; }));
  k.push_back(integer_key("osc.receive_buffer", "bytes", "kernel receive buffer per socket",
                          input::OscDef::receive_buffer_range,
                          [](Config& c) -> int& { return c.input.osc.receive_buffer; }));
  // [control]
  k.push_back(string_list_key(
      "control.allow", "senders whose /curtain/reset, gravity, set and status are honoured",
      [](Config& c) -> std::vector<std::string>& { return c.input.control.allow; }, check_ip_list));
  k.push_back(number_key(
      "control.max_replies_per_s", "1/s",
      "most /curtain/status replies per second over all senders; the rest are counted, not answered; 0 = never reply",
      input::ControlDef::max_replies_per_s_range,
      [](Config& c) -> double& { return c.input.control.max_replies_per_s; }));
  k.push_back(integer_key(
      "control.reply_port", "",
      "port /curtain/status replies go to, at the sender's own address; a request's ,i port wins; 0 = the port it came "
      "from",
      input::ControlDef::reply_port_range, [](Config& c) -> int& { return c.input.control.reply_port; }));
  // [input]
  k.push_back(integer_key("input.max_sources", "", "most sources tracked at once; the oldest is evicted beyond it",
                          input::InputDef::max_sources_range, [](Config& c) -> int& { return c.input.max_sources; }));
  k.push_back(string_list_key(
      "input.allow", "senders whose input is accepted; [] accepts any",
      [](Config& c) -> std::vector<std::string>& { return c.input.allow; }, check_ip_list));
  k.push_back(integer_key(
      "input.queue_capacity", "samples", "samples waiting for the sim; beyond it they are dropped and counted",
      input::InputDef::queue_capacity_range, [](Config& c) -> int& { return c.input.queue_capacity; }));
  // [events]
  k.push_back(string_list_key(
      "events.targets",
      "\"host:port\" receivers of tear, pointer enter/leave and reset events; at most 16, since every event goes to "
      "each",
      [](Config& c) -> std::vector<std::string>& { return c.events.targets; },
      [](const Value& v) -> std::string {
        const std::size_t n = std::get<std::vector<std::string>>(v).size();
        if (n > EventsDef::kMaxTargets) {
          return std::to_string(n) + " targets; at most " + std::to_string(EventsDef::kMaxTargets) +
                 " (each event is sent to every one)";
        }
        return check_endpoint_list(v);
      }));
  k.push_back(number_key("events.max_per_s", "1/s",
                         "most events sent per second (each goes to every target); extra enter/leave events are "
                         "dropped and counted, tears wait for the next event",
                         EventsDef::max_per_s_range, [](Config& c) -> double& { return c.events.max_per_s; }));
  // [replay]
  k.push_back(number_key(
      "replay.max_gap_s", "s",
      "a longer gap between recorded datagrams is shortened to this (and counted); a jump back over 1 s is held",
      ReplayDef::max_gap_s_range, [](Config& c) -> double& { return c.replay.max_gap_s; }));
  // [record]
  k.push_back(integer_key(
      "record.keep", "",
      "files --record keeps, the current one included; an existing file is rotated to F.1.pcap, never overwritten",
      RecordDef::keep_range, [](Config& c) -> int& { return c.record.keep; }));
  k.push_back(
      zero_or_at_least(number_key("record.rotate_mb", "MB",
                                  "start a new recording file at this size; 0 = never, else at least 1 (and a file is "
                                  "at least 1 s old), so a flood or a tiny setting cannot start a file per datagram",
                                  RecordDef::rotate_mb_range, [](Config& c) -> double& { return c.record.rotate_mb; }),
                       RecordDef::rotate_mb_floor));
  k.push_back(
      zero_or_at_least(number_key("record.rotate_s", "s",
                                  "start a new recording file after this long; 0 = never, else at least 1: a file "
                                  "rotates at most once a second",
                                  RecordDef::rotate_s_range, [](Config& c) -> double& { return c.record.rotate_s; }),
                       RecordDef::rotate_s_floor));
  // [reset]
  k.push_back(number_key("reset.idle_s", "s", "restart after this long with no source while the cloth is torn; 0 = off",
                         ResetDef::idle_s_range, [](Config& c) -> double& { return c.reset.idle_s; }));
  k.push_back(number_key("reset.torn_fraction", "", "restart when more than this fraction of links is torn; 0 = off",
                         ResetDef::torn_fraction_range, [](Config& c) -> double& { return c.reset.torn_fraction; }));
  // [log]
  k.push_back(number_key("log.status_s", "s", "one status line every this many seconds; 0 = off",
                         LogDef::status_s_range, [](Config& c) -> double& { return c.log.status_s; }));
  k.push_back(string_choice_key("log.level", "least severe messages logged", {"debug", "info", "warn", "error"},
                                [](Config& c) -> std::string& { return c.log.level; }));
  // [config]
  k.push_back(string_key(
      "config.tuned_path",
      "the file `s` writes tuned values into, loaded on top of this one at start and reload (relative to this "
      "file's folder); \"\" = `s` writes into this file",
      [](Config& c) -> std::string& { return c.config.tuned_path; }, check_file_path));
  // [render]
  k.push_back(integer_key("render.window_width", "screen px", "window width when not fullscreen",
                          render::RenderDef::window_size_range,
                          [](Config& c) -> int& { return c.render.window_width; }));
  k.push_back(integer_key("render.window_height", "screen px", "window height when not fullscreen",
                          render::RenderDef::window_size_range,
                          [](Config& c) -> int& { return c.render.window_height; }));
  k.push_back(string_choice_key("render.window",
                                "auto: a window if there is a display, else headless; required: wait "
                                "render.display_wait_s for one, then exit 1 (for a supervisor to retry); off: headless",
                                {"auto", "required", "off"},
                                [](Config& c) -> std::string& { return c.render.window; }));
  k.push_back(number_key(
      "render.display_wait_s", "s", "how long render.window = \"required\" waits for a display before exiting 1",
      render::RenderDef::display_wait_s_range, [](Config& c) -> double& { return c.render.display_wait_s; }));
  k.push_back(bool_key("render.fullscreen", "start fullscreen (the 'f' key toggles)",
                       [](Config& c) -> bool& { return c.render.fullscreen; }));
  k.push_back(integer_key("render.display", "",
                          "display index (from 0) for the window and fullscreen; one that does not exist is an error "
                          "listing the displays there are",
                          render::RenderDef::display_range, [](Config& c) -> int& { return c.render.display; }));
  k.push_back(bool_key("render.hide_cursor", "hide the mouse cursor over the window",
                       [](Config& c) -> bool& { return c.render.hide_cursor; }));
  k.push_back(
      bool_key("render.vsync", "wait for the display refresh", [](Config& c) -> bool& { return c.render.vsync; }));
  k.push_back(
      integer_key("render.max_fps", "1/s",
                  "most frames per second of the window, whether or not vsync takes; 0 = no cap (never slows the sim)",
                  render::RenderDef::max_fps_range, [](Config& c) -> int& { return c.render.max_fps; }));
  k.push_back(string_key(
      "render.background", "background color", [](Config& c) -> std::string& { return c.render.background; },
      check_color));
  k.push_back(string_key(
      "render.line_color", "link color", [](Config& c) -> std::string& { return c.render.line_color; }, check_color));
  k.push_back(string_key(
      "render.letterbox_color",
      "color of the window outside the world box (the bars when the window's shape is not the world's)",
      [](Config& c) -> std::string& { return c.render.letterbox_color; }, check_color));
  k.push_back(number_key("render.line_width", "screen px", "link line width", render::RenderDef::line_width_range,
                         [](Config& c) -> float& { return c.render.line_width; }));
  k.push_back(
      string_choice_key("render.style",
                        "how the cloth is drawn: lines (the original: black links on white); shaded (cells filled with "
                        "render.cloth_color, darker where folded, render.back_color where turned over); textured "
                        "(render.texture on the cloth, shaded the same way). A torn cell shows what is behind",
                        {"lines", "shaded", "textured"}, [](Config& c) -> std::string& { return c.render.style; }));
  k.push_back(string_key("render.texture",
                         "PNG or JPEG image on the cloth in the textured style, stretched over its rest rectangle; a "
                         "relative path is relative to the config file's directory",
                         [](Config& c) -> std::string& { return c.render.texture; }));
  k.push_back(string_key("render.backdrop",
                         "PNG or JPEG image behind the curtain, stretched over the world box and seen through tears "
                         "(any style); \"\" = render.background",
                         [](Config& c) -> std::string& { return c.render.backdrop; }));
  k.push_back(integer_key(
      "render.max_image_pixels", "px",
      "most pixels (width x height) render.texture or render.backdrop may have, checked from the header before "
      "decoding; a decode may also use at most 20 bytes per pixel of it. 4096 x 4096 by default: twice a 4K "
      "projector's pixels, and an image is never shown larger than the window",
      render::RenderDef::max_image_pixels_range, [](Config& c) -> std::int64_t& { return c.render.max_image_pixels; }));
  k.push_back(string_key(
      "render.cloth_color", "front color of the cloth in the shaded style",
      [](Config& c) -> std::string& { return c.render.cloth_color; }, check_color));
  k.push_back(string_key(
      "render.back_color", "color where the cloth has turned over (shaded, textured); \"\" = the front darkened",
      [](Config& c) -> std::string& { return c.render.back_color; },
      [](const Value& v) { return std::get<std::string>(v).empty() ? std::string() : check_color(v); }));
  k.push_back(number_key("render.fold_shading", "",
                         "how dark a fully compressed cell gets (shaded, textured): brightness = 1 - fold_shading x (1 "
                         "- area / rest area); 0 = flat",
                         render::RenderDef::fold_shading_range,
                         [](Config& c) -> float& { return c.render.fold_shading; }));
  k.push_back(bool_key("render.interpolate",
                       "draw positions interpolated between the last two substeps (never changes the sim)",
                       [](Config& c) -> bool& { return c.render.interpolate; }));
  k.push_back(bool_key("render.hud", "show the HUD at start (the 'h' key toggles)",
                       [](Config& c) -> bool& { return c.render.hud; }));
  k.push_back(string_choice_key("render.hud_corner", "the window corner the HUD sits in",
                                {"bottom_left", "bottom_right", "top_left", "top_right"},
                                [](Config& c) -> std::string& { return c.render.hud_corner; }));
  k.push_back(bool_key("render.markers", "show a marker with its influence radius at every pointer",
                       [](Config& c) -> bool& { return c.render.markers; }));
  k.push_back(bool_key("render.panel", "show the tuning panel at start (the 'p' key toggles)",
                       [](Config& c) -> bool& { return c.render.panel; }));
  k.push_back(bool_key("render.raw_overlay",
                       "show the raw-input overlay at start (the 'i' key toggles): each source's raw point, its mapped "
                       "point, the gate's reading and why a sample did nothing",
                       [](Config& c) -> bool& { return c.render.raw_overlay; }));
  k.push_back(string_choice_key("render.quit_key", "key that quits; \"none\" for galleries", {"escape", "q", "none"},
                                [](Config& c) -> std::string& { return c.render.quit_key; }));
  // [mapping.<dialect>]
  for (std::size_t i = 0; i < input::kOscDialects.size(); ++i) add_mapping_keys(k, input::kOscDialects[i], i);
  mark_cloth_rebuilds(k);
  return k;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  if (v == std::floor(v) && std::fabs(v) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string bound_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

bool is_control(char ch) {
  const auto u = static_cast<unsigned char>(ch);
  return u < 0x20 || u == 0x7f;
}

char hex_digit(unsigned v) { return "0123456789abcdef"[v & 0xf]; }

// A TOML basic string: its output is also TOML (print_defaults, save), so control
// characters become TOML escapes (\n, \t, \u001b), never raw bytes.
std::string quote(std::string_view s) {
  std::string out = "\"";
  for (char ch : s) {
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (is_control(ch)) {
          out += "\\u00";
          out += hex_digit(static_cast<unsigned char>(ch) >> 4);
          out += hex_digit(static_cast<unsigned char>(ch));
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string scalar_text(const Scalar& e) {
  if (const auto* n = std::get_if<std::int64_t>(&e)) return std::to_string(*n);
  if (const auto* d = std::get_if<double>(&e)) return number_text(*d);
  return quote(std::get<std::string>(e));
}

std::string shown_scalar(const Scalar& e) {
  if (const auto* word = std::get_if<std::string>(&e)) return shown_value(Value{*word});
  return scalar_text(e);
}

std::string shown_tuple(const Tuple& t) {
  std::string out = "[";
  for (std::size_t i = 0; i < t.size(); ++i) out += (i ? ", " : "") + shown_scalar(t[i]);
  return out + "]";
}

std::string tuple_text(const Tuple& t) {
  std::string out = "[";
  for (std::size_t i = 0; i < t.size(); ++i) out += (i ? ", " : "") + scalar_text(t[i]);
  return out + "]";
}

// The first kEchoLimit bytes of `s`, not cutting a UTF-8 sequence in two.
std::string_view head(std::string_view s) {
  if (s.size() <= kEchoLimit) return s;
  std::size_t cut = kEchoLimit;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xc0) == 0x80) --cut;
  return s.substr(0, cut);
}

std::string bytes_note(std::size_t n) { return " (" + std::to_string(n) + " bytes)"; }

}  // namespace

const std::vector<Key>& schema() {
  static const std::vector<Key> keys = build_schema();
  return keys;
}

bool valid_custom_name(std::string_view name) {
  if (name.empty() || name.size() > 32) return false;
  return std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_' || ch == '-';
  });
}

std::optional<std::string_view> custom_mapping_name(std::string_view key) {
  constexpr std::string_view prefix = "custom.";
  if (key.substr(0, prefix.size()) != prefix) return std::nullopt;
  const std::string_view rest = key.substr(prefix.size());
  const auto dot = rest.find('.');
  if (dot == std::string_view::npos || !valid_custom_name(rest.substr(0, dot))) return std::nullopt;
  return rest.substr(0, dot);
}

std::vector<Key> custom_mapping_keys(const std::string& name) {
  using input::CustomMappingDef;
  std::vector<Key> k;
  const std::string p = "custom." + name + ".";
  auto c_of = [name](Config& c) -> CustomMappingDef& { return custom_named(c, name); };
  k.push_back(string_key(
      p + "address",
      "the OSC address pattern of the messages with points: '/'-separated literal parts, * (any one part), {id} (the "
      "part names the source), {joint} (names the joint); required",
      [c_of](Config& c) -> std::string& { return c_of(c).address; }, check_address_pattern));
  k.push_back(string_key(
      p + "types",
      "the type tags the message must have, without the ',' (e.g. \"sfff\"); \"\" = any whose coordinates are numbers",
      [c_of](Config& c) -> std::string& { return c_of(c).types; },
      [](const Value& v) -> std::string {
        const auto& s = std::get<std::string>(v);
        const bool ok =
            std::all_of(s.begin(), s.end(), [](char ch) { return std::isalpha(static_cast<unsigned char>(ch)) != 0; });
        return ok ? "" : "expected type tag letters such as \"sfff\", got " + shown_value(v);
      }));
  auto arg_key = [&](const char* leaf, const char* help, int CustomMappingDef::*field) {
    k.push_back(integer_key(p + leaf, "", help, CustomMappingDef::arg_range,
                            [c_of, field](Config& c) -> int& { return c_of(c).*field; }));
  };
  arg_key("id_arg",
          "argument (from 0) that holds the source id, a string or int; -1 = none ({id} in the address, or one source)",
          &CustomMappingDef::id_arg);
  arg_key("joint_arg", "argument that holds the joint name; -1 = none ({joint}, point_names, or no joint)",
          &CustomMappingDef::joint_arg);
  arg_key("x_arg", "argument that holds x (a float or int)", &CustomMappingDef::x_arg);
  arg_key("y_arg", "argument that holds y", &CustomMappingDef::y_arg);
  arg_key("z_arg", "argument that holds z, the depth for gate = \"depth\"; -1 = none", &CustomMappingDef::z_arg);
  k.push_back(integer_key(
      p + "points", "",
      "points in one message (e.g. 21 hand landmarks); point k's arguments are stride × k after the first's",
      CustomMappingDef::points_range, [c_of](Config& c) -> int& { return c_of(c).points; }));
  k.push_back(integer_key(p + "stride", "", "arguments from one point to the next, when points > 1",
                          CustomMappingDef::stride_range, [c_of](Config& c) -> int& { return c_of(c).stride; }));
  k.push_back(string_list_key(
      p + "point_names", "joint names of the points, in order; [] = \"0\", \"1\", ...",
      [c_of](Config& c) -> std::vector<std::string>& { return c_of(c).point_names; }, check_names));
  k.push_back(number_key(p + "z_to_m", "m per unit", "z to metres (0.001 for mm)", CustomMappingDef::z_to_m_range,
                         [c_of](Config& c) -> float& { return c_of(c).z_to_m; }));
  k.push_back(string_key(
      p + "end_address",
      "address pattern of the message that ends a user (every joint of it); \"\" = users end by timeout",
      [c_of](Config& c) -> std::string& { return c_of(c).end_address; },
      [](const Value& v) { return std::get<std::string>(v).empty() ? std::string() : check_address_pattern(v); }));
  k.push_back(
      integer_key(p + "end_id_arg", "",
                  "argument of the end message that holds the user's id; -1 = {id} in its address, or the one user",
                  CustomMappingDef::arg_range, [c_of](Config& c) -> int& { return c_of(c).end_id_arg; }));
  k.push_back(string_list_key(
      p + "ignore_addresses",
      "address patterns of the bridge's other messages (a user starts, a frame ends): claimed, so not counted as "
      "unknown",
      [c_of](Config& c) -> std::vector<std::string>& { return c_of(c).ignore_addresses; },
      [](const Value& v) -> std::string {
        for (const std::string& s : std::get<std::vector<std::string>>(v)) {
          if (std::string problem = check_address_pattern(Value{s}); !problem.empty()) return problem;
        }
        return "";
      }));
  add_mapping_fields(k, p, Dialect::custom, [c_of](Config& c) -> input::MappingDef& { return c_of(c).mapping; });
  return k;
}

namespace {

// The [[render.output]] table `index` in a Config, added (with its defaults, and any before
// it) when missing.
render::OutputDef& output_at(Config& c, std::size_t index) {
  if (c.render.outputs.size() <= index) c.render.outputs.resize(index + 1);
  return c.render.outputs[index];
}

// A list of `lengths` numbers (any one of them), each in `range`.
std::function<std::string(const Value&)> list_of(std::vector<std::size_t> lengths, std::string what,
                                                 sim::ValueRange range = {-1e6, 1e6}) {
  return [lengths, what, range](const Value& v) -> std::string {
    const std::size_t n = std::holds_alternative<std::vector<double>>(v)
                              ? std::get<std::vector<double>>(v).size()
                              : std::get<std::vector<std::int64_t>>(v).size();
    if (std::find(lengths.begin(), lengths.end(), n) == lengths.end()) {
      return "expected " + what + ", got " + std::to_string(n) + " numbers";
    }
    if (const auto* d = std::get_if<std::vector<double>>(&v)) {
      for (const double e : *d) {
        if (!(e >= range.min && e <= range.max)) {
          return number_text(e) + " is out of range " + range_text(range.min, range.max, false);
        }
      }
    }
    return "";
  };
}

// A getter that reads a missing table as its defaults, without adding it to the Config.
Key reads_missing_as_default(Key k, std::size_t index) {
  k.get = [inner = k.get, index](const Config& c) {
    if (index < c.render.outputs.size()) return inner(c);
    Config with_table;
    with_table.render.outputs.resize(index + 1);
    return inner(with_table);
  };
  return k;
}

// A [[render.output]]'s display: SDL's index, or a display's name.
template <class OutputRef>
Key output_display_key(const std::string& p, OutputRef o) {
  using render::OutputDef;
  Key display = integer_key(p + "display", "",
                            "the display this output fills, by SDL's index (from 0) or by name (the log lists them)",
                            OutputDef::display_range, [o](Config& c) -> int& { return o(c).display; });
  display.any_word = true;
  display.get = [o](const Config& c) {
    const OutputDef& d = o(const_cast<Config&>(c));
    return d.display_name.empty() ? Value{static_cast<std::int64_t>(d.display)} : Value{d.display_name};
  };
  display.set = [o](Config& c, const Value& v) {
    OutputDef& d = o(c);
    if (const auto* name = std::get_if<std::string>(&v)) {
      d.display_name = *name;
      d.display = 0;
    } else {
      d.display_name.clear();
      d.display = static_cast<int>(std::get<std::int64_t>(v));
    }
  };
  display.check = [](const Value& v) -> std::string {
    const auto* name = std::get_if<std::string>(&v);
    return name != nullptr && name->empty() ? "a display's name cannot be \"\"" : "";
  };
  return display;
}

}  // namespace

std::vector<Key> output_keys(std::size_t index) {
  using render::OutputDef;
  const std::string p = "render.output." + std::to_string(index) + ".";
  auto o = [index](Config& c) -> OutputDef& { return output_at(c, index); };
  std::vector<Key> k;
  k.push_back(output_display_key(p, o));
  k.push_back(number_list_key(
      p + "display_rect", "display px",
      "the part of the display it fills, [x, y, w, h]; [] = all of it. Outputs on one display must not overlap",
      [o](Config& c) -> std::vector<double>& { return o(c).display_rect; }, list_of({0, 4}, "[x, y, w, h] or []")));
  Key size = integer_list_key(p + "size", "", OutputDef::size_range,
                              [o](Config& c) -> std::vector<std::int64_t>& { return o(c).size; });
  size.unit = "output px";
  size.help =
      "[w, h]: the headless picture's size, and what corners and grid are given in (the window takes the "
      "display's size and scales them)";
  size.check = list_of({2}, "[w, h]");
  k.push_back(size);
  k.push_back(number_list_key(
      p + "world_rect", "world px", "the part of the world it shows, [x, y, w, h]; [] = all of it",
      [o](Config& c) -> std::vector<double>& { return o(c).world_rect; }, list_of({0, 4}, "[x, y, w, h] or []")));
  k.push_back(number_list_key(
      p + "corners", "output px",
      "where the world rectangle's top-left, top-right, bottom-right and bottom-left land, [x0, y0, ..., x3, y3] (a "
      "corner pin); [] = its letterboxed rectangle",
      [o](Config& c) -> std::vector<double>& { return o(c).corners; },
      [](const Value& v) -> std::string {
        const auto& c = std::get<std::vector<double>>(v);
        if (std::string problem = list_of({0, 8}, "8 numbers [x0, y0, x1, y1, x2, y2, x3, y3] or []")(v);
            !problem.empty()) {
          return problem;
        }
        if (c.empty()) return "";
        std::array<render::Point2, 4> corners{};
        for (std::size_t i = 0; i < 4; ++i) corners[i] = render::Point2{c[2 * i], c[2 * i + 1]};
        return render::corner_pin_problem(corners);
      }));
  Key grid_size = integer_list_key(
      p + "grid_size", "bilinear grid points [columns, rows] on top of the corner pin; [] = none",
      OutputDef::grid_points_range, [o](Config& c) -> std::vector<std::int64_t>& { return o(c).grid_size; });
  grid_size.check = list_of({0, 2}, "[columns, rows] or []");
  k.push_back(grid_size);
  k.push_back(number_list_key(
      p + "grid", "output px",
      "each grid point's offset from where the corner pin puts it, [dx, dy, ...] row by row from the top left; [] = "
      "none moved",
      [o](Config& c) -> std::vector<double>& { return o(c).grid; }, {}));
  auto blend_key = [&](const char* leaf, const char* help, sim::ValueRange range,
                       std::vector<double> OutputDef::*field) {
    Key key = number_list_key(
        p + leaf, "", help, [o, field](Config& c) -> std::vector<double>& { return o(c).*field; },
        list_of({1, 4}, "one number, or four (left, top, right, bottom)", range));
    key.min = range.min;
    key.max = range.max;
    key.one_or_list = true;
    k.push_back(key);
  };
  blend_key("blend_exponent", "the edge blend's curve where this output overlaps another (1 = linear ramp)",
            OutputDef::blend_exponent_range, &OutputDef::blend_exponent);
  blend_key("blend_gamma", "the projector's gamma, so the overlap's light (not its pixel values) adds up to 1",
            OutputDef::blend_gamma_range, &OutputDef::blend_gamma);
  blend_key("blend_luminance", "the blend's value at the middle of the overlap (0.5: even)",
            OutputDef::blend_luminance_range, &OutputDef::blend_luminance);
  auto channel_key = [&](const char* leaf, const char* help, sim::ValueRange range,
                         std::vector<double> OutputDef::*field) {
    Key key = number_list_key(
        p + leaf, "", help, [o, field](Config& c) -> std::vector<double>& { return o(c).*field; },
        list_of({1, 3}, "one number, or three (red, green, blue)", range));
    key.min = range.min;
    key.max = range.max;
    key.one_or_list = true;
    k.push_back(key);
  };
  channel_key("gain",
              "this output's brightness, for every channel or [r, g, b]: out = black_lift + (1 - black_lift) * gain "
              "* color",
              OutputDef::gain_range, &OutputDef::gain);
  channel_key("black_lift",
              "this output's black level, for every channel or [r, g, b], raised to match another "
              "projector's",
              OutputDef::black_lift_range, &OutputDef::black_lift);
  for (Key& key : k) key = reads_missing_as_default(std::move(key), index);
  return k;
}

std::optional<std::size_t> output_index(std::string_view name) {
  constexpr std::string_view kPrefix = "render.output.";
  if (name.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  const std::string_view rest = name.substr(kPrefix.size());
  const std::string_view digits = rest.substr(0, rest.find('.'));
  if (digits.empty() || digits.size() > 2 ||
      !std::all_of(digits.begin(), digits.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) {
    return std::nullopt;
  }
  if (digits.size() > 1 && digits[0] == '0') return std::nullopt;
  return static_cast<std::size_t>(std::stoi(std::string(digits)));
}

const Key* find_key(std::string_view name) {
  for (const Key& k : schema()) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

bool is_section(std::string_view name) {
  for (const Key& k : schema()) {
    if (k.name.size() > name.size() && k.name.compare(0, name.size(), name) == 0 && k.name[name.size()] == '.') {
      return true;
    }
  }
  return false;
}

std::string echo(std::string_view text, char open, char close) {
  const std::string_view h = head(text);
  std::string out = open + util::printable(h);
  if (h.size() == text.size()) return out + close;
  return out + "..." + close + bytes_note(text.size());
}

std::string shown_value(const Value& value) {
  if (const auto* s = std::get_if<std::string>(&value)) {
    const std::string_view h = head(*s);
    if (h.size() == s->size()) return quote(*s);
    std::string out = quote(h);
    out.insert(out.size() - 1, "...");
    return out + bytes_note(s->size());
  }
  auto list = [](const auto& items, auto item_text) {
    std::string out = "[";
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (out.size() > kEchoLimit) {
        return out + "...] (" + std::to_string(items.size()) + " items)";
      }
      out += (i ? ", " : "") + item_text(items[i]);
    }
    return out + "]";
  };
  if (const auto* v = std::get_if<std::vector<std::string>>(&value)) {
    return list(*v, [](const std::string& e) { return shown_value(Value{e}); });
  }
  if (const auto* v = std::get_if<std::vector<std::int64_t>>(&value)) {
    return list(*v, [](std::int64_t e) { return std::to_string(e); });
  }
  if (const auto* v = std::get_if<std::vector<double>>(&value)) {
    return list(*v, [](double e) { return number_text(e); });
  }
  if (const auto* v = std::get_if<std::vector<Tuple>>(&value)) {
    return list(*v, [](const Tuple& t) { return shown_tuple(t); });
  }
  return format_value(value);
}

std::string suggest_key(std::string_view unknown) {
  // Nothing is close to a name far longer than every key, and each edit distance costs
  // the two lengths' product: without this bound a 4 MiB name took 30 s here.
  static const std::size_t longest = [] {
    std::size_t n = 0;
    for (const Key& k : schema()) n = std::max(n, k.name.size());
    return n;
  }();
  if (unknown.size() > 2 * longest) return {};
  // In a [custom.<name>] table the candidates are that table's keys.
  std::vector<Key> custom;
  if (const auto mapping = custom_mapping_name(unknown)) custom = custom_mapping_keys(std::string(*mapping));
  if (const std::optional<std::size_t> index = output_index(unknown)) custom = output_keys(*index);
  const std::vector<Key>& candidates = custom.empty() ? schema() : custom;
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const Key& k : candidates) {
    const std::size_t d = edit_distance(unknown, k.name);
    if (d < best_distance) {
      best_distance = d;
      best = k.name;
    }
  }
  // Also match on the last part alone ("cloth.colums" vs "columns" in another section).
  const auto dot = unknown.rfind('.');
  const std::string_view leaf = dot == std::string_view::npos ? unknown : unknown.substr(dot + 1);
  for (const Key& k : candidates) {
    const std::string_view kleaf = std::string_view(k.name).substr(k.name.rfind('.') + 1);
    const std::size_t d = edit_distance(leaf, kleaf) + 1;
    if (d < best_distance) {
      best_distance = d;
      best = k.name;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, unknown.size() / 3);
  return best_distance <= limit ? best : std::string{};
}

std::string validate_value(const Key& key, Value& value) {
  auto type_error = [&](const char*) { return "expected " + describe(key) + ", got " + shown_value(value); };
  auto check_range = [&](double v) -> std::string {
    const bool below = key.min_exclusive ? !(v > key.min) : !(v >= key.min);
    if (std::isnan(v) || below || v > key.max) {
      return shown_value(value) + " is out of range " + range_text(key.min, key.max, key.min_exclusive);
    }
    return "";
  };
  std::string problem;
  switch (key.kind) {
    case Kind::boolean:
      if (!std::holds_alternative<bool>(value)) return type_error("true or false");
      break;
    case Kind::integer:
      if (!key.word.empty() && std::holds_alternative<std::string>(value) && std::get<std::string>(value) == key.word) {
        break;
      }
      if (key.any_word && std::holds_alternative<std::string>(value)) break;
      if (!std::holds_alternative<std::int64_t>(value)) return type_error("an integer");
      problem = check_range(static_cast<double>(std::get<std::int64_t>(value)));
      break;
    case Kind::number:
      if (std::holds_alternative<std::int64_t>(value)) {
        value = static_cast<double>(std::get<std::int64_t>(value));
      }
      if (!std::holds_alternative<double>(value)) return type_error("a number");
      problem = check_range(std::get<double>(value));
      break;
    case Kind::string:
      if (!std::holds_alternative<std::string>(value)) return type_error("a string");
      break;
    case Kind::choice: {
      if (!std::holds_alternative<std::string>(value)) return type_error("a string");
      const auto& s = std::get<std::string>(value);
      if (std::find(key.choices.begin(), key.choices.end(), s) == key.choices.end()) {
        return shown_value(Value{s}) + " is not " + describe(key);
      }
      break;
    }
    case Kind::string_list:
      if (!std::holds_alternative<std::vector<std::string>>(value)) return type_error("a list of strings");
      break;
    case Kind::integer_list:
      if (!std::holds_alternative<std::vector<std::int64_t>>(value)) return type_error("a list of integers");
      for (std::int64_t e : std::get<std::vector<std::int64_t>>(value)) {
        if (static_cast<double>(e) < key.min || static_cast<double>(e) > key.max) {
          return std::to_string(e) + " is out of range [" + bound_text(key.min) + ", " + bound_text(key.max) + "]";
        }
      }
      break;
    case Kind::tuple_list: {
      auto* entries = std::get_if<std::vector<Tuple>>(&value);
      if (!entries) return type_error("a list of lists");
      if (entries->size() > key.max_entries) {
        return std::to_string(entries->size()) + " entries; at most " + std::to_string(key.max_entries);
      }
      for (std::size_t i = 0; i < entries->size() && problem.empty(); ++i) {
        if (std::string p = validate_tuple(key, (*entries)[i]); !p.empty()) {
          problem = "entry " + std::to_string(i + 1) + ": " + p;
        }
      }
      break;
    }
    case Kind::number_list: {
      if (const auto* integers = std::get_if<std::vector<std::int64_t>>(&value)) {
        value = std::vector<double>(integers->begin(), integers->end());
      }
      if (key.one_or_list && std::holds_alternative<std::int64_t>(value)) {
        value = std::vector<double>{static_cast<double>(std::get<std::int64_t>(value))};
      }
      if (key.one_or_list && std::holds_alternative<double>(value))
        value = std::vector<double>{std::get<double>(value)};
      if (!std::holds_alternative<std::vector<double>>(value)) return type_error("a list of numbers");
      for (const double e : std::get<std::vector<double>>(value)) {
        if (!std::isfinite(e)) return number_text(e) + " is not a finite number";
        if (e < key.min || e > key.max) {
          return number_text(e) + " is out of range [" + bound_text(key.min) + ", " + bound_text(key.max) + "]";
        }
      }
      break;
    }
  }
  if (problem.empty() && key.check) problem = key.check(value);
  return problem;
}

std::string validate_tuple(const Key& key, Tuple& entry) {
  const std::size_t given = entry.size();
  if (given < key.required_fields || given > key.fields.size()) {
    std::string names;
    for (std::size_t i = 0; i < key.fields.size(); ++i) names += (i ? ", " : "") + key.fields[i].name;
    const std::string count = key.required_fields == key.fields.size()
                                  ? std::to_string(key.fields.size())
                                  : std::to_string(key.required_fields) + " to " + std::to_string(key.fields.size());
    return shown_tuple(entry) + " has " + std::to_string(given) + " elements; expected " + count + " (" + names + ")";
  }
  for (std::size_t i = 0; i < given; ++i) {
    const TupleField& f = key.fields[i];
    Scalar& e = entry[i];
    const std::string unit = f.unit.empty() ? "" : " " + f.unit;
    if (f.kind == Kind::number && std::holds_alternative<std::int64_t>(e)) {
      e = static_cast<double>(std::get<std::int64_t>(e));
    }
    if (f.kind == Kind::choice) {
      const auto* word = std::get_if<std::string>(&e);
      if (!word || std::find(f.choices.begin(), f.choices.end(), *word) == f.choices.end()) {
        std::string one_of;
        for (std::size_t c = 0; c < f.choices.size(); ++c) one_of += (c ? ", " : "") + quote(f.choices[c]);
        return f.name + ": expected one of " + one_of + ", got " + shown_scalar(e);
      }
      continue;
    }
    const bool integer = f.kind == Kind::integer;
    if (integer ? !std::holds_alternative<std::int64_t>(e) : !std::holds_alternative<double>(e)) {
      return f.name + ": expected " + (integer ? "an integer" : "a number") + ", got " + shown_scalar(e);
    }
    const double v = integer ? static_cast<double>(std::get<std::int64_t>(e)) : std::get<double>(e);
    if (std::isnan(v) || v < f.min || v > f.max) {
      const std::string shown = integer ? std::to_string(std::get<std::int64_t>(e)) : number_text(v);
      return f.name + ": " + shown + unit + " is out of range " + range_text(f.min, f.max, false) + unit;
    }
  }
  return "";
}

std::string format_value(const Value& value) {
  struct Formatter {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return number_text(d); }
    std::string operator()(const std::string& s) const { return quote(s); }
    std::string operator()(const std::vector<std::string>& v) const {
      std::string out = "[";
      for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + quote(v[i]);
      return out + "]";
    }
    std::string operator()(const std::vector<std::int64_t>& v) const {
      std::string out = "[";
      for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + std::to_string(v[i]);
      return out + "]";
    }
    std::string operator()(const std::vector<double>& v) const {
      std::string out = "[";
      for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + number_text(v[i]);
      return out + "]";
    }
    std::string operator()(const std::vector<Tuple>& v) const {
      std::string out = "[";
      for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + tuple_text(v[i]);
      return out + "]";
    }
  };
  return std::visit(Formatter{}, value);
}

std::string describe(const Key& key) {
  auto range = [&](const char* what) {
    std::string s = what;
    if (std::isfinite(key.min) || std::isfinite(key.max)) {
      s += std::string(", ") + (key.min_exclusive ? "(" : "[") + bound_text(key.min) + ", " + bound_text(key.max) + "]";
    }
    if (!key.unit.empty()) s += ", " + key.unit;
    return s;
  };
  switch (key.kind) {
    case Kind::boolean:
      return "true or false";
    case Kind::integer:
      return range("integer") + (key.word.empty() ? "" : " or " + quote(key.word)) + (key.any_word ? " or a name" : "");
    case Kind::number:
      return range("number");
    case Kind::string:
      return "string";
    case Kind::choice: {
      std::string s = "one of";
      for (std::size_t i = 0; i < key.choices.size(); ++i) s += (i ? ", " : " ") + quote(key.choices[i]);
      return s;
    }
    case Kind::string_list:
      return "list of strings";
    case Kind::integer_list:
      return range("list of integers");
    case Kind::number_list:
      return key.one_or_list ? range("number or list of numbers") : "list of numbers";
    case Kind::tuple_list: {
      // "list of [h, K] or [h, K, link solve] (h a number in [0.1, 100] ms, ...), at most 16"
      auto names = [&](std::size_t n) {
        std::string out = "[";
        for (std::size_t i = 0; i < n; ++i) out += (i ? ", " : "") + key.fields[i].name;
        return out + "]";
      };
      std::string s = "list of " + names(key.required_fields);
      for (std::size_t n = key.required_fields + 1; n <= key.fields.size(); ++n) s += " or " + names(n);
      s += " (";
      for (std::size_t i = 0; i < key.fields.size(); ++i) {
        const TupleField& f = key.fields[i];
        s += (i ? "; " : "") + f.name + " ";
        if (f.kind == Kind::choice) {
          s += "one of";
          for (std::size_t c = 0; c < f.choices.size(); ++c) s += (c ? ", " : " ") + quote(f.choices[c]);
        } else {
          s += std::string(f.kind == Kind::integer ? "an integer" : "a number") + " in " +
               range_text(f.min, f.max, false) + (f.unit.empty() ? "" : " " + f.unit);
        }
      }
      return s + "), at most " + std::to_string(key.max_entries);
    }
  }
  return "";
}

}  // namespace curtain::config
