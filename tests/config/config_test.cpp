#include <gtest/gtest.h>

#include <cmath>

#include "curtain/config/load.hpp"
#include "curtain/config/schema.hpp"
#include "curtain/sim/sim_def.hpp"
#include "curtain/sim/simd.hpp"

namespace curtain::config {
namespace {

Config apply_text(std::string_view toml, std::vector<Diagnostic>& errors) {
  Config c;
  apply_toml(toml, "test.toml", c, errors);
  return c;
}

TEST(ConfigSchema, EveryKeyHasHelpAndAGetterThatReadsTheDefault) {
  const Config defaults;
  for (const Key& k : schema()) {
    EXPECT_FALSE(k.help.empty()) << k.name;
    EXPECT_NE(k.name.find('.'), std::string::npos) << k.name;
    Value v = k.get(defaults);
    EXPECT_EQ(validate_value(k, v), "") << k.name << " default " << format_value(v) << " must be valid";
  }
}

TEST(ConfigSchema, ACustomMappingsNameIsTheValidWordBetweenCustomAndTheLeaf) {
  EXPECT_EQ(custom_mapping_name("custom.my-bridge_2.address"), "my-bridge_2");
  EXPECT_EQ(custom_mapping_name("custom.a.not_a_leaf_yet"), "a");  // the leaf is the key list's to judge
  EXPECT_EQ(custom_mapping_name("custom." + std::string(32, 'n') + ".x_arg"), std::string(32, 'n'));
  EXPECT_EQ(custom_mapping_name("custom." + std::string(33, 'n') + ".x_arg"), std::nullopt);
  EXPECT_EQ(custom_mapping_name("custom.a"), std::nullopt);       // a table, not a key
  EXPECT_EQ(custom_mapping_name("custom..x_arg"), std::nullopt);  // no name
  EXPECT_EQ(custom_mapping_name("custom.a b.x_arg"), std::nullopt);
  EXPECT_EQ(custom_mapping_name("mapping.tuio.x_arg"), std::nullopt);
  EXPECT_EQ(custom_mapping_name("customs.a.x_arg"), std::nullopt);
}

TEST(ConfigSchema, ContractKeysExistWithTheirDefaults) {
  const Config d;
  auto value = [&](const char* name) {
    const Key* k = find_key(name);
    EXPECT_NE(k, nullptr) << name;
    return k ? format_value(k->get(d)) : std::string();
  };
  EXPECT_EQ(value("cloth.columns"), "81");
  EXPECT_EQ(value("cloth.rows"), "57");
  EXPECT_EQ(value("cloth.spacing"), "5.0");
  EXPECT_EQ(value("cloth.pin"), "\"top\"");
  EXPECT_EQ(value("cloth.pin_every"), "1");
  EXPECT_EQ(value("world.width"), "640.0");
  EXPECT_EQ(value("world.height"), "480.0");
  EXPECT_EQ(value("sim.timestep_ms"), "15.0");
  EXPECT_EQ(value("sim.iterations"), "3");
  EXPECT_EQ(value("sim.max_substeps"), "5");
  EXPECT_EQ(value("sim.gravity"), "196.0");
  EXPECT_EQ(value("tear.enabled"), "true");
  EXPECT_EQ(value("tear.distance"), "50.0");
  EXPECT_EQ(value("pointer.influence_radius"), "15.0");
  EXPECT_EQ(value("pointer.tear_radius"), "8.0");
  EXPECT_EQ(value("pointer.force_scale"), "1.0");
  EXPECT_EQ(value("pointer.timeout_ms"), "500.0");
  EXPECT_EQ(value("osc.bind"), "\"127.0.0.1\"");
  // Synapse's, OSCeleton's and TUIO's ports, then mediapipe-osc's and NI mate's: every
  // bridge's own default port that does not clash (docs/bridges.md).
  EXPECT_EQ(value("osc.ports"), "[12345, 7110, 3333, 7500, 7000]");
  EXPECT_EQ(value("osc.synapse_keepalive"), "\"127.0.0.1:12346\"");
  EXPECT_EQ(value("control.allow"), "[\"127.0.0.1\"]");
  EXPECT_EQ(value("input.max_sources"), "64");
  EXPECT_EQ(value("input.allow"), "[]");
  EXPECT_EQ(value("events.targets"), "[]");
  EXPECT_EQ(value("reset.idle_s"), "120.0");
  EXPECT_EQ(value("reset.torn_fraction"), "0.5");
}

TEST(ConfigLoad, PrintedDefaultsLoadBackToTheDefaults) {
  std::vector<Diagnostic> errors;
  const Config loaded = apply_text(print_defaults(), errors);
  ASSERT_TRUE(errors.empty()) << errors.front().str();
  const Config defaults;
  for (const Key& k : schema()) {
    EXPECT_EQ(format_value(k.get(loaded)), format_value(k.get(defaults))) << k.name;
  }
  const std::string text = print_defaults();
  for (const Key& k : schema()) {
    // The printed comment starts with a capital letter; the rest is the help verbatim.
    EXPECT_NE(text.find(k.help.substr(1)), std::string::npos) << "the printed file explains " << k.name;
  }
}

TEST(ConfigLoad, ValuesApply) {
  std::vector<Diagnostic> errors;
  const Config c = apply_text(R"(
[cloth]
columns = 40
pin = "top+bottom"
[sim]
timestep_ms = 7.5
[tear]
distance = inf
[osc]
ports = [9000, 9001]
[mapping.kinectv2]
joints = ["HandLeft"]
gate = "torso_distance"
)",
                              errors);
  ASSERT_TRUE(errors.empty()) << errors.front().str();
  EXPECT_EQ(c.sim.cloth.columns, 40);
  EXPECT_EQ(c.sim.cloth.pin, sim::PinMode::top_bottom);
  EXPECT_EQ(c.sim.step.timestep_ns, 7'500'000);
  EXPECT_TRUE(std::isinf(c.sim.tear.distance));
  EXPECT_EQ(c.input.osc.ports, (std::vector<int>{9000, 9001}));
  EXPECT_EQ(c.input.mappings[static_cast<std::size_t>(input::Dialect::kinectv2)].joints,
            (std::vector<std::string>{"HandLeft"}));
  EXPECT_EQ(c.input.mappings[static_cast<std::size_t>(input::Dialect::kinectv2)].gate, input::GateMode::torso_distance);
}

TEST(ConfigLoad, UnknownKeyIsAnErrorWithPositionAndSuggestion) {
  std::vector<Diagnostic> errors;
  apply_text("[cloth]\ncolumns = 10\ncolums = 12\n", errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].line, 3);
  EXPECT_EQ(errors[0].column, 1);
  EXPECT_NE(errors[0].message.find("cloth.colums"), std::string::npos);
  EXPECT_NE(errors[0].message.find("did you mean 'cloth.columns'"), std::string::npos) << errors[0].message;
  EXPECT_EQ(errors[0].str().rfind("test.toml:3:1: ", 0), 0u) << errors[0].str();
}

TEST(ConfigLoad, UnknownSectionIsAnError) {
  std::vector<Diagnostic> errors;
  apply_text("[clth]\ncolumns = 10\n", errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("unknown table [clth]"), std::string::npos) << errors[0].message;
}

TEST(ConfigLoad, TypeAndRangeErrorsPointAtTheValue) {
  std::vector<Diagnostic> errors;
  apply_text("[cloth]\ncolumns = \"many\"\nrows = 1\n[sim]\niterations = 2.5\n", errors);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].str(), "test.toml:2:11: cloth.columns: expected integer, [2, 4096], got \"many\"");
  EXPECT_EQ(errors[1].line, 3);
  EXPECT_NE(errors[1].message.find("cloth.rows: 1 is out of range [2, 4096]"), std::string::npos) << errors[1].message;
  EXPECT_NE(errors[2].message.find("sim.iterations"), std::string::npos);
}

TEST(ConfigLoad, SyntaxErrorHasAPosition) {
  std::vector<Diagnostic> errors;
  apply_text("[cloth]\ncolumns = = 3\n", errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].line, 2);
  EXPECT_GT(errors[0].column, 0);
}

TEST(ConfigSet, ValuesAreTomlElseStrings) {
  Config c;
  std::vector<Diagnostic> errors;
  apply_assignment("cloth.pin=top+bottom", c, errors);
  apply_assignment("cloth.columns=100", c, errors);
  apply_assignment("osc.ports=[9000]", c, errors);
  apply_assignment("osc.synapse_keepalive=", c, errors);
  apply_assignment("render.background=\"#101010\"", c, errors);
  apply_assignment("tear.enabled=false", c, errors);
  ASSERT_TRUE(errors.empty()) << errors.front().str();
  EXPECT_EQ(c.sim.cloth.pin, sim::PinMode::top_bottom);
  EXPECT_EQ(c.sim.cloth.columns, 100);
  EXPECT_EQ(c.input.osc.ports, std::vector<int>{9000});
  EXPECT_EQ(c.input.osc.synapse_keepalive, "");
  EXPECT_EQ(c.render.background, "#101010");
  EXPECT_FALSE(c.sim.tear.enabled);
  apply_assignment("osc.synapse_keepalive=\"\"", c, errors);
  EXPECT_TRUE(errors.empty());
}

TEST(ConfigSet, BadValuesNameTheKey) {
  Config c;
  std::vector<Diagnostic> errors;
  apply_assignment("cloth.columns=1", c, errors);
  apply_assignment("cloth.pin=sideways", c, errors);
  apply_assignment("sim.timestep_ms=abc", c, errors);
  apply_assignment("clth.columns=3", c, errors);
  apply_assignment("osc.bind=999.1.1.1", c, errors);
  ASSERT_EQ(errors.size(), 5u);
  EXPECT_EQ(errors[0].str(), "--set: cloth.columns: 1 is out of range [2, 4096]");
  EXPECT_NE(errors[1].str().find("cloth.pin: \"sideways\" is not one of \"top\""), std::string::npos)
      << errors[1].str();
  EXPECT_NE(errors[2].str().find("sim.timestep_ms"), std::string::npos);
  EXPECT_NE(errors[3].str().find("did you mean 'cloth.columns'"), std::string::npos) << errors[3].str();
  EXPECT_NE(errors[4].str().find("osc.bind"), std::string::npos);
  EXPECT_EQ(c.sim.cloth.columns, 81) << "nothing invalid is applied";
}

TEST(ConfigValidate, RulesBetweenKeysPointAtTheLastSetting) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/rules.toml";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("[cloth]\nspacing = 10\n[tear]\ndistance = 8\n", f);
  std::fclose(f);
  const LoadResult r = load(path, {});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 4);
  EXPECT_NE(r.errors[0].message.find("tear.distance: must exceed cloth.spacing"), std::string::npos)
      << r.errors[0].message;
  const LoadResult fixed = load(path, {"tear.distance=20"});
  EXPECT_TRUE(fixed.ok());
}

TEST(ConfigLoad, SetWinsOverTheFile) {
  const std::string path = ::testing::TempDir() + "/set.toml";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("[cloth]\ncolumns = 20\n", f);
  std::fclose(f);
  const LoadResult r = load(path, {"cloth.columns=30"});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config.sim.cloth.columns, 30);
}

TEST(ConfigLoad, MissingFileIsAClearError) {
  const LoadResult r = load("/nonexistent/curtain.toml", {});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].str(), "/nonexistent/curtain.toml: cannot read the config file");
}

// sim.ladder: a list of [h_ms, K] or [h_ms, K, link solve]; an error names the entry and
// the element, at the entry's place in the file.
TEST(ConfigLadder, LevelsReadWithTheirLinkSolveAndWriteBack) {
  std::vector<Diagnostic> errors;
  const Config c =
      apply_text("[sim]\nquality = \"adaptive\"\nladder = [[5, 10], [15.5, 3], [30, 1, \"approximate\"]]\n", errors);
  ASSERT_TRUE(errors.empty()) << errors.front().str();
  EXPECT_EQ(c.quality.mode, QualityDef::Mode::adaptive);
  ASSERT_EQ(c.quality.ladder.size(), 3u);
  EXPECT_EQ(c.quality.ladder[1], (QualityLevel{15'500'000, 3, sim::LinkSolve::exact}));
  EXPECT_EQ(c.quality.ladder[2], (QualityLevel{30'000'000, 1, sim::LinkSolve::approximate}));
  EXPECT_EQ(format_value(find_key("sim.ladder")->get(c)), "[[5.0, 10], [15.5, 3], [30.0, 1, \"approximate\"]]");
}

TEST(ConfigLadder, ABadEntryIsNamedWhereItStands) {
  struct Case {
    const char* toml;
    const char* says;
  };
  const Case cases[] = {
      {"[sim]\nladder = [[15, 3],\n  [20, 0]]\n", "test.toml:3:3: sim.ladder: entry 2: K: 0 is out of range [1, 1000]"},
      {"[sim]\nladder = [[15, 3], [20]]\n",
       "sim.ladder: entry 2: [20] has 1 elements; expected 2 to 3 (h, K, link solve)"},
      {"[sim]\nladder = [[15, 3, \"fast\"]]\n",
       "entry 1: link solve: expected one of \"exact\", \"approximate\", got \"fast\""},
      {"[sim]\nladder = [[15, 2.5]]\n", "entry 1: K: expected an integer, got 2.5"},
      {"[sim]\nladder = [[0.01, 3]]\n", "entry 1: h: 0.01 ms is out of range [0.1, 100] ms"},
      {"[sim]\nladder = [15, 3]\n", "entry 1: expected an array such as [15, 3]"},
      {"[sim]\nladder = []\n", "needs at least one level"},
      {"[sim]\nladder = [[15, 3], [15.0, 3, \"exact\"]]\n", "entry 2 [15.0, 3, \"exact\"] repeats an earlier level"},
  };
  for (const Case& k : cases) {
    std::vector<Diagnostic> errors;
    const Config c = apply_text(k.toml, errors);
    ASSERT_EQ(errors.size(), 1u) << k.toml;
    EXPECT_NE(errors[0].str().find(k.says), std::string::npos) << errors[0].str();
    EXPECT_EQ(c.quality.ladder, QualityDef{}.ladder) << "nothing invalid is applied";
  }
  std::vector<Diagnostic> errors;
  Config c;
  std::string many = "sim.ladder=[";
  for (int i = 1; i <= 17; ++i) many += (i > 1 ? ", [" : "[") + std::to_string(i) + ", 1]";
  apply_assignment(many + "]", c, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].str().find("17 entries; at most 16"), std::string::npos) << errors[0].str();
}

LoadResult load_text(const std::string& name, const char* text, const std::vector<std::string>& sets = {}) {
  const std::string path = ::testing::TempDir() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text, f);
  std::fclose(f);
  return load(path, sets);
}

TEST(ConfigFloorPin, FloorAndTopPlusFloorAreChoicesOfClothPin) {
  for (const char* mode : {"floor", "top+floor"}) {
    const LoadResult r = load("", {std::string("cloth.pin=") + mode});
    ASSERT_TRUE(r.ok()) << mode << ": " << r.errors.front().str();
    EXPECT_TRUE(sim::pins_on_floor(r.config.sim.cloth.pin)) << mode;
    Config c = r.config;
    EXPECT_EQ(format_value(find_key("cloth.pin")->get(c)), std::string("\"") + mode + "\"") << "reads back";
  }
  EXPECT_EQ(load("", {"cloth.pin=floor"}).config.sim.cloth.pin, sim::PinMode::floor);
  EXPECT_EQ(load("", {"cloth.pin=top+floor"}).config.sim.cloth.pin, sim::PinMode::top_floor);
}

// The rules between keys at their edges: each holds exactly at its bound. The largest
// grid the ranges allow, 4096 x 4096, is the 16,777,216 particles curtain takes (loading
// alone shows it; no cloth is made).
TEST(ConfigRules, EachRuleBetweenKeysHoldsExactlyAtItsEdge) {
  EXPECT_TRUE(load("", {"cloth.columns=4096", "cloth.rows=4096"}).ok()) << "16,777,216 particles";
  EXPECT_TRUE(load("", {"cloth.columns=4096", "cloth.rows=4096", "cloth.pin=top+bottom"}).ok());
  EXPECT_FALSE(load("", {"cloth.columns=4097", "cloth.rows=4096"}).ok()) << "past the columns' range";
  EXPECT_FALSE(load("", {"cloth.columns=4096", "cloth.rows=4097"}).ok()) << "past the rows' range";

  EXPECT_FALSE(load("", {"tear.distance=5", "cloth.spacing=5"}).ok()) << "every link would tear at rest";
  EXPECT_TRUE(load("", {"tear.distance=5.001", "cloth.spacing=5"}).ok());
  EXPECT_TRUE(load("", {"tear.distance=5", "cloth.spacing=5", "tear.enabled=false"}).ok()) << "tearing off";

  EXPECT_FALSE(load("", {"world.width=200", "world.margin=100"}).ok()) << "no room between the margins";
  EXPECT_TRUE(load("", {"world.width=200.5", "world.margin=100"}).ok());
  EXPECT_FALSE(load("", {"world.height=200", "world.margin=100"}).ok());
  EXPECT_TRUE(load("", {"world.height=200.5", "world.margin=100"}).ok());
}

TEST(ConfigFloorPin, ClothTopBelowTheFloorIsAnErrorNamingTheKeysAtTheLineThatSetIt) {
  const LoadResult r = load_text("floor.toml", "[cloth]\npin = \"top+floor\"\ntop = 500.0\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 3) << "at cloth.top, the key the message is about";
  const std::string& m = r.errors[0].message;
  for (const char* part :
       {"cloth.top:", "cloth.spacing (5.0)", "world.height - world.margin (479.0)", "\"top+floor\""}) {
    EXPECT_NE(m.find(part), std::string::npos) << part << " in: " << m;
  }
  // Less than one spacing above the floor leaves no room for two rows either.
  EXPECT_FALSE(load("", {"cloth.pin=floor", "cloth.top=475"}).ok());
  EXPECT_TRUE(load("", {"cloth.pin=floor", "cloth.top=474"}).ok()) << "exactly one spacing: two rows";
  // The same layout is fine in a mode that does not reach the floor.
  EXPECT_TRUE(load("", {"cloth.pin=top+bottom", "cloth.top=500"}).ok());
}

TEST(ConfigFloorPin, ALowerFloorFromTheWorldIsAnErrorAtTheWorldKey) {
  const LoadResult r = load_text("floor-world.toml", "[cloth]\npin = \"floor\"\n[world]\nheight = 20.0\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 2) << "cloth.top is not set: the first named key given is cloth.pin";
  EXPECT_NE(r.errors[0].message.find("(cloth.top is 25.0, its default)"), std::string::npos) << r.errors[0].message;
  EXPECT_NE(r.errors[0].message.find("(19.0)"), std::string::npos) << r.errors[0].message;
}

TEST(ConfigFloorPin, MoreRowsThanTheGridAllowsIsAnError) {
  const LoadResult r = load("", {"cloth.pin=floor", "cloth.spacing=0.05", "tear.distance=1"});
  ASSERT_EQ(r.errors.size(), 1u);
  const std::string& m = r.errors[0].message;
  EXPECT_EQ(m.rfind("cloth.spacing: fits 9080.0 rows", 0), 0u) << m;
  EXPECT_NE(m.find("at most 4096"), std::string::npos) << m;
  EXPECT_TRUE(load("", {"cloth.pin=top", "cloth.spacing=0.05", "tear.distance=1"}).ok())
      << "only the floor modes derive rows";
}

TEST(ConfigTearJoints, EveryJointDialectHasTheKeyWithDefaultEmpty) {
  const Config d;
  for (const char* dialect : {"synapse", "osceleton", "nuitrack", "osceleton2", "kinectv2", "azure", "tuio", "tuio2",
                              "mediapipe", "ofxsynapse", "nimate"}) {
    const Key* k = find_key(std::string("mapping.") + dialect + ".tear_joints");
    ASSERT_NE(k, nullptr) << dialect;
    EXPECT_EQ(format_value(k->get(d)), "[]");
    EXPECT_EQ(k->kind, Kind::string_list);
  }
  // /curtain/pointer ids and Kinect2OSC's blobs have no joints, so no tear joints either
  // (TUIO's joints are its profiles: a fiducial may cut while fingers push).
  EXPECT_EQ(find_key("mapping.pointer.tear_joints"), nullptr);
  EXPECT_EQ(find_key("mapping.kinect2osc.tear_joints"), nullptr);
}

TEST(ConfigTearJoints, ATearJointMustAlsoBeAJoint) {
  const LoadResult ok = load_text("tear-ok.toml", "[mapping.synapse]\ntear_joints = [\"lefthand\"]\n");
  ASSERT_TRUE(ok.ok()) << ok.errors.front().str();
  const auto& m = ok.config.input.mappings[static_cast<std::size_t>(input::Dialect::synapse)];
  EXPECT_EQ(m.tear_joints, std::vector<std::string>{"lefthand"});
  EXPECT_EQ(m.joints, (std::vector<std::string>{"righthand", "lefthand"}));

  const LoadResult r =
      load_text("tear-bad.toml", "[mapping.kinectv2]\njoints = [\"HandRight\"]\ntear_joints = [\"HandLeft\"]\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 3);
  EXPECT_EQ(r.errors[0].message,
            "mapping.kinectv2.tear_joints: \"HandLeft\" is not in mapping.kinectv2.joints ([\"HandRight\"]); "
            "a tear joint must also be listed there");
  EXPECT_FALSE(load("", {"mapping.osceleton.tear_joints=[\"l_hand\", \"head\"]"}).ok());
  EXPECT_TRUE(load("", {"mapping.osceleton.tear_joints=[\"l_hand\"]"}).ok());
}

}  // namespace
}  // namespace curtain::config

namespace curtain::config {
namespace {

TEST(ConfigThreads, AutoIsTheDefaultAndACountOrAutoIsAccepted) {
  Config c;
  EXPECT_EQ(c.sim.step.threads, sim::StepDef::kAutoThreads);
  const Key* key = find_key("sim.threads");
  ASSERT_NE(key, nullptr);
  EXPECT_EQ(format_value(key->get(c)), "\"auto\"");
  std::vector<Diagnostic> errors;
  apply_assignment("sim.threads=2", c, errors);
  ASSERT_TRUE(errors.empty()) << errors.front().str();
  EXPECT_EQ(c.sim.step.threads, 2);
  EXPECT_EQ(format_value(key->get(c)), "2");
  apply_assignment("sim.threads=auto", c, errors);
  ASSERT_TRUE(errors.empty()) << errors.front().str();
  EXPECT_EQ(c.sim.step.threads, sim::StepDef::kAutoThreads);
  const Config from_file = apply_text("[sim]\nthreads = 3\n", errors);
  ASSERT_TRUE(errors.empty()) << errors.front().str();
  EXPECT_EQ(from_file.sim.step.threads, 3);
  // Neither another word nor 0 (which would mean auto inside) is a count.
  apply_assignment("sim.threads=many", c, errors);
  apply_assignment("sim.threads=0", c, errors);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].str().find("or \"auto\""), std::string::npos) << errors[0].str();
  EXPECT_NE(errors[1].str().find("out of range [1, 64]"), std::string::npos) << errors[1].str();
  EXPECT_EQ(c.sim.step.threads, sim::StepDef::kAutoThreads);
}

TEST(ConfigSimd, AutoIsTheDefaultAndOnlyATargetThisMachineRunsIsAccepted) {
  Config c;
  EXPECT_EQ(c.sim.step.simd, sim::SimdTarget::automatic);
  const Key* key = find_key("sim.simd");
  ASSERT_NE(key, nullptr);
  EXPECT_EQ(format_value(key->get(c)), "\"auto\"");
  std::vector<Diagnostic> errors;
  apply_assignment("sim.simd=scalar", c, errors);
  ASSERT_TRUE(errors.empty()) << errors.front().str();
  EXPECT_EQ(c.sim.step.simd, sim::SimdTarget::scalar);
  const sim::SimdTarget best = sim::available_simd_targets().front();
  const Config from_file = apply_text("[sim]\nsimd = \"" + std::string(sim::simd_target_name(best)) + "\"\n", errors);
  ASSERT_TRUE(errors.empty()) << errors.front().str();
  EXPECT_EQ(from_file.sim.step.simd, best);
  // Another architecture's target is a known name that this build refuses, saying what
  // the machine has; an unknown name lists the choices.
#if defined(__aarch64__)
  const char* foreign = "sim.simd=avx2";
#else
  const char* foreign = "sim.simd=neon";
#endif
  apply_assignment(foreign, c, errors);
  apply_assignment("sim.simd=avx1024", c, errors);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].str().find("not available in this build"), std::string::npos) << errors[0].str();
  EXPECT_NE(errors[0].str().find("this machine has"), std::string::npos) << errors[0].str();
  EXPECT_NE(errors[0].str().find("scalar"), std::string::npos) << errors[0].str();
  EXPECT_NE(errors[1].str().find("\"avx512\""), std::string::npos) << errors[1].str();
  EXPECT_EQ(c.sim.step.simd, sim::SimdTarget::scalar);
}

// mapping.<dialect>.transform: nine numbers, integers read as numbers, checked together.
TEST(ConfigTransform, NineNumbersLoadAndReplaceNothingElse) {
  const LoadResult r = load_text("transform.toml", "[mapping.tuio]\ntransform = [640, 0, 0, 0, 480.5, 0, 0, 0, 1]\n");
  ASSERT_TRUE(r.ok()) << r.errors.front().str();
  const auto& m = r.config.input.mappings[static_cast<std::size_t>(input::Dialect::tuio)];
  EXPECT_EQ(m.transform, (std::vector<double>{640, 0, 0, 0, 480.5, 0, 0, 0, 1}));
  EXPECT_FLOAT_EQ(m.x_max, input::MappingDef{}.x_max) << "the ranges stay as they were";
  EXPECT_TRUE(input::MappingDef{}.transform.empty()) << "no transform by default";
}

TEST(ConfigTransform, AWrongLengthANonNumberOrASingularMatrixIsAnErrorAtTheValue) {
  const std::pair<const char*, const char*> cases[] = {
      {"[mapping.kinectv2]\ntransform = [1, 2, 3]\n", "nine numbers"},
      {"[mapping.kinectv2]\ntransform = [1, 2, 3, 2, 4, 6, 0, 0, 1]\n", "not invertible"},
      {"[mapping.kinectv2]\ntransform = [1, 0, 0, 0, 1, 0, 0, 0, nan]\n", "not a finite number"},
      {"[mapping.kinectv2]\ntransform = [1, 0, \"x\", 0, 1, 0, 0, 0, 1]\n", "expected list of numbers"},
      {"[custom.hands]\naddress = \"/h/{id}\"\ntransform = [0, 0, 0, 0, 0, 0, 0, 0, 0]\n", "not invertible"},
  };
  for (const auto& [text, problem] : cases) {
    const LoadResult r = load_text("bad-transform.toml", text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.errors.front().message.find(problem), std::string::npos) << r.errors.front().str();
    EXPECT_NE(r.errors.front().message.find("transform"), std::string::npos) << r.errors.front().str();
    EXPECT_GT(r.errors.front().line, 1) << "at the value's line";
  }
}

TEST(ConfigTransform, SetTakesAListAndTheDefaultsPrintAnEmptyOne) {
  const LoadResult r = load_text("empty.toml", "", {"mapping.osceleton.transform=[2, 0, 1, 0, 2, 1, 0, 0, 1]"});
  ASSERT_TRUE(r.ok()) << r.errors.front().str();
  EXPECT_EQ(r.config.input.mappings[static_cast<std::size_t>(input::Dialect::osceleton)].transform.size(), 9u);
  EXPECT_NE(print_defaults().find("transform = []"), std::string::npos);
  const LoadResult cleared = load_text("empty.toml", "[mapping.osceleton]\ntransform = [2, 0, 1, 0, 2, 1, 0, 0, 1]\n",
                                       {"mapping.osceleton.transform=[]"});
  ASSERT_TRUE(cleared.ok());
  EXPECT_TRUE(cleared.config.input.mappings[static_cast<std::size_t>(input::Dialect::osceleton)].transform.empty());
}

// A table's name given a value is refused with the way to give its keys; a custom
// mapping cannot gate by a torso it does not have, where a built-in one can.
TEST(ConfigTables, ATableGivenAValueAndACustomTorsoGateAreRefusedSayingWhy) {
  for (const std::string table : {"mapping", "custom", "custom.hands"}) {
    SCOPED_TRACE(table);
    const LoadResult r = load_text("table.toml", ("\n" + table + " = 1\n").c_str());
    ASSERT_EQ(r.errors.size(), 1u) << r.errors.front().str();
    EXPECT_EQ(r.errors[0].message, "'" + table + "' is a table; give its keys, e.g. [" + table + "]");
    EXPECT_EQ(r.errors[0].line, 2);
  }
  const LoadResult custom =
      load_text("gate.toml", "[custom.hands]\naddress = \"/h\"\nz_arg = 2\ngate = \"torso_distance\"\n");
  ASSERT_EQ(custom.errors.size(), 1u) << custom.errors.front().str();
  EXPECT_EQ(custom.errors[0].message,
            "custom.hands.gate: a custom mapping has no torso joint to measure from; use \"depth\" (with z_arg) or "
            "\"none\"");
  EXPECT_EQ(custom.errors[0].line, 4);
  EXPECT_TRUE(
      load_text("gate.toml", "[custom.hands]\naddress = \"/h\"\nz_arg = 2\ngate = \"depth\"\ngate_max_m = 2.0\n").ok());
  EXPECT_TRUE(load_text("gate.toml", "[mapping.kinectv2]\ngate = \"torso_distance\"\n").ok());
}

// A [custom.<name>] name is letters, digits, '_' and '-', at most 32 of them: 32 loads as a
// mapping of that name, 33 or another character is an unknown table, not a mapping.
TEST(ConfigCustomName, ThirtyTwoLettersDigitsUnderscoresAndHyphensAreANameAndNoMore) {
  const std::string longest = "Ab3_-" + std::string(27, 'z');
  ASSERT_EQ(longest.size(), 32u);
  const LoadResult ok = load_text("custom.toml", ("[custom." + longest + "]\naddress = \"/h\"\n").c_str());
  ASSERT_TRUE(ok.ok()) << ok.errors.front().str();
  ASSERT_EQ(ok.config.input.custom.size(), 1u);
  EXPECT_EQ(ok.config.input.custom[0].name, longest);
  for (const std::string& bad : {longest + "z", std::string("a!b"), std::string("a b"), std::string("\"\"")}) {
    SCOPED_TRACE(bad);
    const LoadResult r = load_text("custom.toml", ("[custom." + bad + "]\naddress = \"/h\"\n").c_str());
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(r.config.input.custom.empty());
  }
}

// Sixteen [custom.<name>] mappings load; one more is refused at its table's name and the
// sixteen stay (toml++ gives the tables in name order, so the one refused is the last by
// name: here also the last in the file). A config applied on top of sixteen may still
// change one of them, but not add another.
TEST(ConfigCustomName, SixteenMappingsLoadAndASeventeenthIsRefusedAtItsName) {
  std::string sixteen;
  for (int i = 10; i < 26; ++i) sixteen += "[custom.m" + std::to_string(i) + "]\naddress = \"/m\"\n";
  const LoadResult ok = load_text("sixteen.toml", sixteen.c_str());
  ASSERT_TRUE(ok.ok()) << ok.errors.front().str();
  EXPECT_EQ(ok.config.input.custom.size(), 16u);

  const LoadResult more = load_text("sixteen.toml", (sixteen + "[custom.n]\naddress = \"/e\"\n").c_str());
  ASSERT_EQ(more.errors.size(), 1u);
  EXPECT_EQ(more.errors[0].message, "at most 16 [custom.<name>] mappings");
  EXPECT_EQ(more.errors[0].line, 33);
  EXPECT_EQ(more.errors[0].column, 9) << "at the name";
  ASSERT_EQ(more.config.input.custom.size(), 16u);
  EXPECT_EQ(more.config.input.custom.back().name, "m25");

  Config c = ok.config;
  std::vector<Diagnostic> errors;
  apply_toml("[custom.m13]\naddress = \"/again\"\n", "layer.toml", c, errors);
  EXPECT_TRUE(errors.empty()) << errors.front().str();
  ASSERT_EQ(c.input.custom.size(), 16u);
  EXPECT_EQ(c.input.custom[3].address, "/again");
  apply_toml("[custom.n]\naddress = \"/new\"\n", "layer.toml", c, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].str(), "layer.toml:1:9: at most 16 [custom.<name>] mappings");
  EXPECT_EQ(c.input.custom.size(), 16u);
}

// --set adds a mapping as a file's table does, so it is held to the same 16: a key of one
// of the 16 is set, a key of a seventeenth is refused and adds nothing.
TEST(ConfigCustomName, SetCanEditOneOfSixteenMappingsButNotAddASeventeenth) {
  Config c;
  std::vector<Diagnostic> errors;
  for (int i = 10; i < 26; ++i) apply_assignment("custom.m" + std::to_string(i) + ".address=\"/m\"", c, errors);
  ASSERT_TRUE(errors.empty()) << errors.front().str();
  ASSERT_EQ(c.input.custom.size(), 16u);
  apply_assignment("custom.m13.address=\"/again\"", c, errors);
  EXPECT_TRUE(errors.empty()) << errors.front().str();
  EXPECT_EQ(c.input.custom[3].address, "/again");
  apply_assignment("custom.n.address=\"/new\"", c, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].str(), "--set: custom.n.address: at most 16 [custom.<name>] mappings");
  EXPECT_EQ(c.input.custom.size(), 16u);
  const LoadResult loaded = load_text("custom-set.toml", "", {"custom.a.address=\"/a\""});
  EXPECT_TRUE(loaded.ok()) << loaded.errors.front().str();
}

}  // namespace
}  // namespace curtain::config
