// Every numeric key's documented range is enforced at both ends, for every key in the
// schema: the bounds themselves are accepted, one step outside is refused with a message
// that names the key and the range, NaN and infinities never get in, and a refused value
// leaves the config as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "curtain/config/load.hpp"
#include "curtain/config/schema.hpp"

namespace curtain::config {
namespace {

std::string toml_number(double v, Kind kind) {
  if (kind == Kind::integer) return std::to_string(static_cast<long long>(v));
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", v);
  std::string s = text;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

bool numeric(const Key& k) { return k.kind == Kind::integer || k.kind == Kind::number; }

// Just outside `bound`, in the direction `sign` (+1 above, -1 below).
double outside(const Key& k, double bound, int sign) {
  if (k.kind == Kind::integer) return bound + sign;
  const double step = std::max(1e-9, std::fabs(bound) * 1e-6);
  return bound + sign * step;
}

// Assigns `key=value` to a default config; returns the error text ("" when accepted).
std::string assign(const Key& k, const std::string& value, Config& c) {
  std::vector<Diagnostic> errors;
  apply_assignment(k.name + "=" + value, c, errors);
  return errors.empty() ? "" : errors.front().str();
}

// tear.distance = inf is how a user says "never tear" (the stability suite runs it), so
// its range is open above; every other number is bounded on both sides.
bool open_above_on_purpose(const Key& k) { return k.name == "tear.distance"; }

TEST(ConfigRanges, EveryNumericKeyHasAFiniteDocumentedRange) {
  for (const Key& k : schema()) {
    if (!numeric(k)) continue;
    EXPECT_TRUE(std::isfinite(k.min)) << k.name << " has no lower bound";
    if (!open_above_on_purpose(k)) {
      EXPECT_TRUE(std::isfinite(k.max)) << k.name << " has no upper bound";
    }
    EXPECT_LT(k.min, k.max) << k.name;
  }
}

TEST(ConfigRanges, BoundsAreAcceptedAndOneStepOutsideIsRefusedNamingTheKey) {
  int checked = 0;
  for (const Key& k : schema()) {
    if (!numeric(k) || !std::isfinite(k.min)) continue;
    ++checked;
    {
      Config c;
      const std::string top = std::isfinite(k.max) ? toml_number(k.max, k.kind) : "inf";
      EXPECT_EQ(assign(k, top, c), "") << k.name << " refuses its own maximum";
    }
    if (!k.min_exclusive) {
      Config c;
      EXPECT_EQ(assign(k, toml_number(k.min, k.kind), c), "") << k.name << " refuses its own minimum";
    } else {
      Config c;
      const std::string error = assign(k, toml_number(k.min, k.kind), c);
      EXPECT_NE(error.find(k.name), std::string::npos) << k.name << " accepts its excluded minimum";
    }
    for (int sign : {-1, +1}) {
      if (sign > 0 && !std::isfinite(k.max)) continue;
      const double bound = sign < 0 ? k.min : k.max;
      Config c;
      const Value before = k.get(c);
      const std::string error = assign(k, toml_number(outside(k, bound, sign), k.kind), c);
      EXPECT_NE(error.find(k.name), std::string::npos)
          << k.name << " accepts " << toml_number(outside(k, bound, sign), k.kind) << " (range " << describe(k) << ")";
      EXPECT_NE(error.find("range"), std::string::npos) << error;
      EXPECT_EQ(format_value(k.get(c)), format_value(before)) << k.name << ": a refused value was applied";
    }
  }
  EXPECT_GT(checked, 60) << "the schema has lost its numeric keys?";
}

TEST(ConfigRanges, NanAndInfinityAreRefusedForEveryNumber) {
  for (const Key& k : schema()) {
    if (k.kind != Kind::number) continue;
    for (const char* bad : {"nan", "inf", "-inf"}) {
      if (open_above_on_purpose(k) && std::string(bad) == "inf") continue;
      Config c;
      const std::string error = assign(k, bad, c);
      EXPECT_NE(error.find(k.name), std::string::npos) << k.name << " accepts " << bad;
    }
  }
}

// What the config accepts the sim does too: Simulation asserts on SimDef::problem() in
// builds with the sim's checks (server/sim/include/curtain/sim/assert.hpp), so no valid
// value of any key, at either end of its range or as any of its choices, may trip it.
TEST(ConfigRanges, EveryValueAKeyAcceptsLeavesTheSimDefWithoutAProblem) {
  EXPECT_EQ(Config{}.sim.problem(), "");
  int accepted = 0;
  for (const Key& k : schema()) {
    std::vector<std::string> values;
    if (numeric(k)) {
      values.push_back(toml_number(k.min_exclusive ? outside(k, k.min, +1) : k.min, k.kind));
      values.push_back(std::isfinite(k.max) ? toml_number(k.max, k.kind) : "inf");
      if (!k.word.empty()) values.push_back('"' + k.word + '"');
    } else if (k.kind == Kind::choice) {
      for (const std::string& choice : k.choices) values.push_back('"' + choice + '"');
    } else if (k.kind == Kind::boolean) {
      values = {"true", "false"};
    }
    for (const std::string& value : values) {
      Config c;
      if (!assign(k, value, c).empty()) continue;
      ++accepted;
      EXPECT_EQ(c.sim.problem(), "") << k.name << " = " << value;
    }
  }
  EXPECT_GT(accepted, 100) << "the schema has lost its keys?";
}

TEST(ConfigRanges, TheSameRangesApplyInAFile) {
  // One key from each section family, out of range in a file: the error has the position.
  std::vector<Diagnostic> errors;
  Config c;
  apply_toml("[sim]\ntimestep_ms = 500.0\niterations = 0\n[cloth]\nstiffness = 1.5\n", "f.toml", c, errors);
  ASSERT_EQ(errors.size(), 3u);
  std::string all;
  for (const Diagnostic& e : errors) all += e.str() + "\n";
  EXPECT_NE(all.find("f.toml:2:15: sim.timestep_ms: 500.0 is out of range [0.1, 100]"), std::string::npos) << all;
  EXPECT_NE(all.find("f.toml:3:14: sim.iterations: 0 is out of range"), std::string::npos) << all;
  EXPECT_NE(all.find("f.toml:5:13: cloth.stiffness: 1.5 is out of range (0, 1]"), std::string::npos) << all;
  EXPECT_EQ(c.sim.step.iterations, Config{}.sim.step.iterations);
}

}  // namespace
}  // namespace curtain::config

namespace curtain::config {
namespace {

// Every integer-list element's range is checked at both ends: no other test would notice
// a dropped upper bound.
TEST(Ranges, EveryIntegerListElementIsCheckedAtBothEnds) {
  for (const Key& k : schema()) {
    if (k.kind != Kind::integer_list) continue;
    SCOPED_TRACE(k.name);
    Config c;
    std::vector<Diagnostic> errors;
    const std::string lo = std::to_string(static_cast<long long>(k.min));
    const std::string hi = std::to_string(static_cast<long long>(k.max));
    apply_assignment(k.name + "=[" + lo + ", " + hi + "]", c, errors);
    EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors.front().str());
    for (const std::string& bad :
         {std::to_string(static_cast<long long>(k.max) + 1), std::to_string(static_cast<long long>(k.min) - 1)}) {
      errors.clear();
      apply_assignment(k.name + "=[" + lo + ", " + bad + "]", c, errors);
      ASSERT_EQ(errors.size(), 1u) << bad;
      EXPECT_NE(errors.front().message.find(bad), std::string::npos) << errors.front().str();
    }
  }
  Config c;
  std::vector<Diagnostic> errors;
  apply_assignment("osc.ports=[70000]", c, errors);
  EXPECT_EQ(errors.size(), 1u) << "osc.ports=[70000] passed";
}

// An empty gate window (min == max) is an error, not a gate that never opens.
TEST(Ranges, AGateWindowMustHaveRoom) {
  for (const char* dialect : {"synapse", "osceleton", "kinectv2"}) {
    SCOPED_TRACE(dialect);
    const std::string p = std::string("mapping.") + dialect + ".";
    for (const char* gate : {"depth", "torso_distance"}) {
      const LoadResult equal = load("", {p + "gate=" + gate, p + "gate_min_m=1.0", p + "gate_max_m=1.0"});
      EXPECT_FALSE(equal.ok()) << gate << " with an empty window was accepted";
      const LoadResult reversed = load("", {p + "gate=" + gate, p + "gate_min_m=2.0", p + "gate_max_m=1.0"});
      EXPECT_FALSE(reversed.ok());
      const LoadResult fine = load("", {p + "gate=" + gate, p + "gate_min_m=1.0", p + "gate_max_m=1.01"});
      EXPECT_TRUE(fine.ok()) << (fine.errors.empty() ? "" : fine.errors.front().str());
    }
    // With the gate off the window is not used, so it is not judged.
    EXPECT_TRUE(load("", {p + "gate=none", p + "gate_min_m=1.0", p + "gate_max_m=1.0"}).ok());
  }
}

}  // namespace
}  // namespace curtain::config
