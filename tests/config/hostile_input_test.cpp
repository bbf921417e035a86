// The loader never crashes, stalls or prints an unplaceable or multi-line error,
// whatever the file or --set holds: oversized and deeply nested text is refused before
// toml++ sees it, long names are not searched or echoed whole, every rule between keys
// points at a key the user gave, control characters are escaped, and ranges hold for
// the value the sim stores (a float, or integer ns), not only for the double read.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "curtain/config/load.hpp"
#include "curtain/config/schema.hpp"

namespace curtain::config {
namespace {

std::vector<Diagnostic> apply(const std::string& text) {
  Config c;
  std::vector<Diagnostic> errors;
  apply_toml(text, "h.toml", c, errors);
  return errors;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  return path;
}

std::string dotted(int parts) {
  std::string s = "a";
  for (int i = 1; i < parts; ++i) s += ".a";
  return s;
}

std::string repeat(const std::string& s, std::size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

bool has_control(const std::string& s) {
  for (char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f) return true;
  }
  return false;
}

std::string all(const std::vector<Diagnostic>& errors) {
  std::string out;
  for (const Diagnostic& e : errors) out += e.str() + "\n";
  return out;
}

// --- 1. size and depth -------------------------------------------------------------

TEST(ConfigHostile, HeaderWith100000DottedPartsIsRefusedWithAPosition) {
  // Before the limit this overflowed the stack inside toml++ (so did 50,000 parts).
  const auto errors = apply("[cloth]\ncolumns = 10\n[" + dotted(100000) + "]\n");
  ASSERT_EQ(errors.size(), 1u) << all(errors);
  EXPECT_EQ(errors[0].line, 3);
  EXPECT_EQ(errors[0].column, 2);
  EXPECT_NE(errors[0].message.find("more than 16 dotted parts"), std::string::npos) << errors[0].message;
}

TEST(ConfigHostile, ArrayOfTablesHeaderKeyLineAndInlineKeyWithManyPartsAreRefused) {
  for (const std::string& text : {"[[" + dotted(100000) + "]]\n", "\n  " + dotted(100000) + " = 1\n",
                                  "x = 1\ny = {" + dotted(100000) + " = 1}\n"}) {
    const auto errors = apply(text);
    ASSERT_EQ(errors.size(), 1u) << all(errors);
    EXPECT_GT(errors[0].line, 0);
    EXPECT_GT(errors[0].column, 0);
    EXPECT_NE(errors[0].message.find("dotted parts"), std::string::npos) << errors[0].message;
  }
  EXPECT_EQ(apply("[[" + dotted(100000) + "]]\n")[0].column, 3);
  EXPECT_EQ(apply("\n  " + dotted(100000) + " = 1\n")[0].line, 2);
  EXPECT_EQ(apply("\n  " + dotted(100000) + " = 1\n")[0].column, 3);
  EXPECT_EQ(apply("x = 1\ny = {" + dotted(100000) + " = 1}\n")[0].column, 6);
}

// A key that starts with a dot (an empty first part, which toml++ would refuse anyway)
// is counted from its own first byte: refused at its own line and column, not at the key
// before it.
TEST(ConfigHostile, AKeyStartingWithADotIsRefusedWhereItStarts) {
  for (const std::string& key : {repeat(".", 100000), "." + dotted(100000)}) {
    const auto errors = apply("x = 1\n  " + key + " = 1\n");
    ASSERT_EQ(errors.size(), 1u) << all(errors);
    EXPECT_EQ(errors[0].line, 2);
    EXPECT_EQ(errors[0].column, 3);
    EXPECT_NE(errors[0].message.find("more than 16 dotted parts"), std::string::npos) << errors[0].message;
  }
}

TEST(ConfigHostile, SixteenPartsPassTheScanSeventeenDoNot) {
  const auto sixteen = apply(dotted(16) + " = 1\n");
  ASSERT_EQ(sixteen.size(), 1u);
  EXPECT_NE(sixteen[0].message.find("unknown table [a]"), std::string::npos) << sixteen[0].message;
  const auto seventeen = apply("[" + dotted(17) + "]\n");
  ASSERT_EQ(seventeen.size(), 1u);
  EXPECT_NE(seventeen[0].message.find("more than 16 dotted parts"), std::string::npos);
  // Spaces around the dots and quoted parts count the same.
  const auto spaced = apply("a . 'b' . \"c\"" + repeat(" . a", 14) + " = 1\n");
  ASSERT_EQ(spaced.size(), 1u);
  EXPECT_NE(spaced[0].message.find("more than 16 dotted parts"), std::string::npos) << spaced[0].message;
}

TEST(ConfigHostile, DeeplyNestedArraysAndInlineTablesAreRefusedWithAPosition) {
  const auto arrays = apply("[osc]\nports = " + repeat("[", 100000) + repeat("]", 100000) + "\n");
  ASSERT_EQ(arrays.size(), 1u) << all(arrays);
  EXPECT_EQ(arrays[0].line, 2);
  EXPECT_EQ(arrays[0].column, 8 + 33) << "at the 33rd bracket";
  EXPECT_NE(arrays[0].message.find("nested more than 32 deep"), std::string::npos) << arrays[0].message;
  const auto tables = apply("a = " + repeat("{a=", 100000) + "1" + repeat("}", 100000) + "\n");
  ASSERT_EQ(tables.size(), 1u);
  EXPECT_EQ(tables[0].line, 1);
  EXPECT_NE(tables[0].message.find("nested more than 32 deep"), std::string::npos);
  // 32 deep passes the scan (and is then the wrong type); mixed nesting counts both.
  const auto ok = apply("[osc]\nports = " + repeat("[", 32) + repeat("]", 32) + "\n");
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_NE(ok[0].message.find("osc.ports: expected"), std::string::npos) << ok[0].message;
  EXPECT_NE(apply("a = " + repeat("[{a=", 17) + "1" + repeat("}]", 17) + "\n")[0].message.find("32 deep"),
            std::string::npos);
  // Multi-line arrays: the position is the line of the bracket.
  const auto lines = apply("a = [\n" + repeat("[\n", 40) + "]\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].line, 33);
  EXPECT_EQ(lines[0].column, 1);
}

TEST(ConfigHostile, DotsAndBracketsInStringsAndCommentsAreNotCounted) {
  const std::string many_dots = repeat("x.", 40), many_brackets = repeat("[{", 40);
  const std::string text = "# " + many_brackets + " " + many_dots +
                           "\n"
                           "[mapping.kinectv2] # [" +
                           many_dots +
                           "]\n"
                           "joints = [\"" +
                           many_dots + many_brackets + "\", '" + many_brackets + "', \"\\\"" + many_brackets +
                           "\",\n"
                           "  \"\"\"" +
                           many_brackets + "\n" + many_dots + "\\\"\"\"" + many_brackets + "\"\"\"\", # " +
                           many_brackets +
                           "\n"
                           "  '''" +
                           many_brackets + "\n" + many_dots +
                           "''''', \"\",\n"
                           "]\n"
                           "\"" +
                           many_dots + "\" = 1\n";
  // No limit error: the joints are read as strings, and refused only as names (the first
  // one is longer than a name may be), and the quoted key at the end is one unknown key.
  const auto errors = apply(text);
  ASSERT_EQ(errors.size(), 2u) << all(errors);
  EXPECT_EQ(errors[0].line, 3);
  EXPECT_EQ(errors[0].message,
            "mapping.kinectv2.joints: a name is at most 64 bytes (what curtain reads of one), got \"" + many_dots +
                "...\" (160 bytes)");
  EXPECT_EQ(errors[1].line, 9);
  EXPECT_NE(errors[1].message.find("unknown key 'mapping.kinectv2.x.x."), std::string::npos) << errors[1].message;
  const toml::table t = toml::parse(text.substr(0, text.rfind('"' + many_dots)));
  const toml::array& joints = *t["mapping"]["kinectv2"]["joints"].as_array();
  ASSERT_EQ(joints.size(), 6u);
  EXPECT_EQ(joints[2].value<std::string>(), "\"" + many_brackets);
  EXPECT_EQ(joints[3].value<std::string>(), many_brackets + "\n" + many_dots + "\"\"\"" + many_brackets + "\"");
  EXPECT_EQ(joints[4].value<std::string>(), many_brackets + "\n" + many_dots + "''");
}

// After every kind of string the scan goes on counting from the byte after its closing
// quote: a 33rd bracket right after it is refused at its own line and column (columns
// count code points). Each string holds what would end a wrongly read one early or late.
TEST(ConfigHostile, TheScanResumesJustAfterEveryKindOfStringAndCountsColumnsInCodePoints) {
  const std::string strings[] = {
      "\"\xc3\xa9.[{\"",     // basic, with a two-byte code point
      "'[{\\'",              // literal: a backslash escapes nothing
      "\"\\\"[{\"",          // basic: an escaped quote
      "\"\\\\\"",            // basic: an escaped backslash, then the closing quote
      "\"\"\"\"\"\"",        // empty multi-line basic
      "\"\"\"a\"\"\"\"",     // multi-line basic ending in a quote: a"
      "\"\"\"\\\"\"\"\"",    // multi-line basic: an escaped quote, then the close
      "''''''",              // empty multi-line literal
      "'''\\'''",            // multi-line literal: a backslash escapes nothing
      "'''[\n{\xc3\xa9'''",  // multi-line literal over two lines
  };
  for (const std::string& string : strings) {
    SCOPED_TRACE(string);
    const std::string before = "[osc]\nports = [" + string + ", " + repeat("[", 31);
    const auto errors = apply(before + repeat("[", 9) + repeat("]", 41) + "\n");
    ASSERT_EQ(errors.size(), 1u) << all(errors);
    EXPECT_NE(errors[0].message.find("nested more than 32 deep"), std::string::npos) << errors[0].message;
    int column = 1;
    for (std::size_t k = before.rfind('\n') + 1; k < before.size(); ++k) {
      column += (static_cast<unsigned char>(before[k]) & 0xc0) != 0x80;
    }
    EXPECT_EQ(errors[0].line, 1 + static_cast<int>(std::count(before.begin(), before.end(), '\n')));
    EXPECT_EQ(errors[0].column, column) << "at the 33rd bracket";
  }
}

TEST(ConfigHostile, TextOverOneMebibyteIsRefusedBeforeParsing) {
  const std::string exactly = repeat("#", (1u << 20) - 1) + "\n";
  EXPECT_TRUE(apply(exactly).empty());
  const auto over = apply(exactly + "\n");
  ASSERT_EQ(over.size(), 1u);
  EXPECT_EQ(over[0].str(), "h.toml:1:1: the config is 1048577 bytes; the limit is 1048576");
}

TEST(ConfigHostile, ALargeFileIsRefusedByItsSize) {
  const std::string path = write_file("large.toml", "[cloth]\n" + repeat("# padding\n", 300000));
  const LoadResult r = load(path, {});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].str(), path + ":1:1: the config file is 3000008 bytes; the limit is 1048576");
}

TEST(ConfigHostile, AnEndlessFileIsRefusedAfterOneMebibyte) {
  const LoadResult r = load("/dev/zero", {});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 1);
  EXPECT_NE(r.errors[0].message.find("more than 1048576 bytes"), std::string::npos) << r.errors[0].message;
}

TEST(ConfigHostile, ADirectoryIsNotAConfigFile) {
  const LoadResult r = load(::testing::TempDir(), {});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].message.find("cannot read the config file"), std::string::npos);
}

TEST(ConfigHostile, HugeHeaderInAFileIsRefusedWithItsPosition) {
  const std::string path = write_file("header.toml", "[cloth]\nrows = 10\n[" + dotted(100000) + "]\n");
  const LoadResult r = load(path, {});
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].str().rfind(path + ":3:2: ", 0), 0u) << r.errors[0].str();
}

TEST(ConfigHostile, SetValuesGoThroughTheSameLimits) {
  Config c;
  std::vector<Diagnostic> errors;
  apply_assignment("osc.ports=" + repeat("[", 100000), c, errors);
  apply_assignment("osc.ports={" + dotted(100000) + "=1}", c, errors);
  apply_assignment("osc.ports=" + repeat("1", (1u << 20) + 1), c, errors);
  ASSERT_EQ(errors.size(), 3u) << all(errors);
  EXPECT_EQ(errors[0].str(), "--set: osc.ports: the value has arrays and inline tables nested more than 32 deep");
  EXPECT_EQ(errors[1].str(),
            "--set: osc.ports: the value has a key with more than 16 dotted parts; no curtain key has more than 3");
  EXPECT_EQ(errors[2].str(), "--set: osc.ports: the value is 1048577 bytes; the limit is 1048576");
  EXPECT_EQ(c.input.osc.ports, Config{}.input.osc.ports);
}

// --- 2. long names and values ------------------------------------------------------

TEST(ConfigHostile, AFourMebibyteUnknownKeyIsRefusedQuicklyAndEchoedShort) {
  // An unbounded did-you-mean search takes 30 s over a name this long.
  const std::string name(4u << 20, 'a');
  Config c;
  std::vector<Diagnostic> errors;
  for (int i = 0; i < 20; ++i) apply_assignment(name + "=1", c, errors);
  ASSERT_EQ(errors.size(), 20u);
  EXPECT_EQ(errors[0].str(), "--set: unknown key '" + std::string(80, 'a') + "...' (4194304 bytes)");
  EXPECT_EQ(suggest_key(name), "");
  EXPECT_EQ(suggest_key("cloth." + std::string(100, 'x') + ".columns"), "");
}

// A color is '#' and exactly six hex digits, either case; an address pattern starts
// with '/'; an output's index is a decimal of one or two digits with no leading zero.
TEST(ConfigHostile, ColorsAddressPatternsAndOutputIndicesHaveTheirExactForms) {
  auto problem = [](const std::string& assignment) {
    Config c;
    std::vector<Diagnostic> errors;
    apply_assignment(assignment, c, errors);
    return errors.empty() ? std::string() : errors.front().str();
  };
  EXPECT_EQ(problem("render.background=\"#FfA0b9\""), "");
  for (const char* bad : {"#fffffff", "#fffff", "ffffff1", "#fffffg", "#"}) {
    EXPECT_EQ(problem(std::string("render.background=\"") + bad + "\""),
              std::string("--set: render.background: expected a color \"#rrggbb\", got \"") + bad + "\"");
  }
  EXPECT_EQ(problem("custom.hands.address=\"/h\""), "");
  for (const char* bad : {"h/x", ""}) {
    EXPECT_EQ(problem(std::string("custom.hands.address=\"") + bad + "\""),
              std::string("--set: custom.hands.address: expected an OSC address pattern starting with '/', got \"") +
                  bad + "\"");
  }
  EXPECT_EQ(problem("render.output.0.gain=1.0"), "");
  for (const char* bad : {"render.output.00.gain", "render.output.01.gain", "render.output.100.gain",
                          "render.output.x.gain", "render.output..gain"}) {
    EXPECT_NE(problem(std::string(bad) + "=1.0").find(std::string("unknown key '") + bad + "'"), std::string::npos)
        << problem(std::string(bad) + "=1.0");
  }
}

// A long name is echoed up to its 80th byte, but never through the middle of a UTF-8
// sequence: one that starts at byte 80 is left out whole.
TEST(ConfigHostile, AnEchoIsCutBeforeACodePointThatCrossesItsLimit) {
  Config c;
  std::vector<Diagnostic> errors;
  apply_assignment(std::string(79, 'a') + "\xc3\xa9" + std::string(20, 'a') + "=1", c, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].str(), "--set: unknown key '" + std::string(79, 'a') + "...' (101 bytes)");
}

TEST(ConfigHostile, ANearlyOneMebibyteKeyInAFileIsRefusedQuicklyAndEchoedShort) {
  const std::string name((1u << 20) - 100, 'b');
  for (int i = 0; i < 10; ++i) {
    const auto errors = apply("[cloth]\n" + name + " = 1\n");
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].str(), "h.toml:2:1: unknown key 'cloth." + std::string(74, 'b') + "...' (1048482 bytes)");
  }
  const auto table = apply("[" + name + "]\n");
  ASSERT_EQ(table.size(), 1u);
  EXPECT_EQ(table[0].message, "unknown table [" + std::string(80, 'b') + "...] (1048476 bytes)");
}

TEST(ConfigHostile, LongValuesAreEchoedShort) {
  const std::string long_text(100000, 'c');
  for (const char* key_name :
       {"render.background", "osc.bind", "cloth.pin", "osc.synapse_keepalive", "cloth.columns"}) {
    const std::string key = key_name;
    Config c;
    std::vector<Diagnostic> errors;
    apply_toml(
        "[" + key.substr(0, key.find('.')) + "]\n" + key.substr(key.find('.') + 1) + " = \"" + long_text + "\"\n",
        "h.toml", c, errors);
    ASSERT_EQ(errors.size(), 1u) << key;
    EXPECT_LT(errors[0].message.size(), 400u) << errors[0].message;
    EXPECT_NE(errors[0].message.find("...\" (100000 bytes)"), std::string::npos) << errors[0].message;
    EXPECT_NE(errors[0].message.find(key), std::string::npos) << errors[0].message;
  }
  const std::vector<std::int64_t> many(5000, 7);
  EXPECT_LT(shown_value(Value{many}).size(), 120u);
  EXPECT_NE(shown_value(Value{many}).find("(5000 items)"), std::string::npos);
  Config c;
  std::vector<Diagnostic> errors;
  apply_assignment("osc.ports=[" + repeat("1.5, ", 20000) + "1.5]", c, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_LT(errors[0].message.size(), 400u) << errors[0].message;
  apply_assignment(repeat("x", 100000), c, errors);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[1].message, "expected key=value, got '" + std::string(80, 'x') + "...' (100000 bytes)");
}

TEST(ConfigHostile, ShortNamesStillGetSuggestions) {
  EXPECT_EQ(suggest_key("cloth.colums"), "cloth.columns");
  EXPECT_EQ(suggest_key("mapping.kinectv2.gate_max"), "mapping.kinectv2.gate_max_m");
}

// Every letter counts, the first ones too: a name that only ends like a key is too far
// from it to be a typo of it.
TEST(ConfigHostile, ANameThatOnlyEndsLikeAKeyGetsNoSuggestion) {
  EXPECT_EQ(suggest_key("render.marker"), "render.markers");
  EXPECT_EQ(suggest_key("projectormarkers"), "");
  EXPECT_EQ(suggest_key("render.projectormarkers"), "");
}

// --- 3. rules between keys point at a key the user gave ----------------------------

struct RuleCase {
  const char* file;
  int line;                 // where the error must point
  const char* starts_with;  // the message's start
  const char* mentions;     // another key the message must name
};

TEST(ConfigHostile, EveryRuleBetweenKeysHasTheLineOfAKeyTheFileSet) {
  const RuleCase cases[] = {
      // tear.distance (default 50) vs cloth.spacing, in both directions.
      {"[cloth]\nspacing = 60\n", 2, "tear.distance: must exceed cloth.spacing (60.0)", "tear.distance is 50.0"},
      {"[tear]\ndistance = 4\n", 2, "tear.distance: must exceed cloth.spacing (5.0)", "cloth.spacing"},
      {"[cloth]\nspacing = 60\n[tear]\ndistance = 40\n", 4, "tear.distance: must exceed", "cloth.spacing"},
      {"[tear]\nenabled = true\n[cloth]\nspacing = 60\n", 4, "tear.distance: must exceed", "cloth.spacing"},
      // world.margin (default 1) vs world.width / world.height.
      {"[world]\nwidth = 2\n", 2, "world.margin: leaves no room: world.width (2.0)", "world.width"},
      {"[world]\n\nheight = 1.5\n", 3, "world.margin: leaves no room: world.height (1.5)", "world.height"},
      {"[world]\nwidth = 100\nmargin = 60\n", 3, "world.margin: leaves no room", "world.width (100.0)"},
      // mapping x/y: the max when set, else the min.
      {"[mapping.tuio]\nx_min = 1.0\n", 2, "mapping.tuio.x_max: must differ from x_min (1.0)",
       "mapping.tuio.x_max is 1.0"},
      {"[mapping.tuio]\nx_max = 0.0\n", 2, "mapping.tuio.x_max: must differ from x_min (0.0)", "x_min"},
      {"[mapping.pointer]\ny_min = 1.0\n", 2, "mapping.pointer.y_max: must differ from y_min (1.0)", "y_min"},
      {"[mapping.tuio]\ny_min = 3\ny_max = 3\n", 3, "mapping.tuio.y_max: must differ", "y_min"},
      // the gate window: max, else min, else the gate that turned the rule on.
      {"[mapping.kinectv2]\ngate = \"depth\"\ngate_min_m = 10\n", 3,
       "mapping.kinectv2.gate_max_m: must exceed gate_min_m (10.0)", "gate_max_m is 10.0"},
      {"[mapping.synapse]\ngate_min_m = 10\ngate = \"depth\"\n", 2, "mapping.synapse.gate_max_m: must exceed",
       "gate_min_m"},
      {"[mapping.osceleton]\ngate_max_m = 0.1\ngate = \"torso_distance\"\n", 2,
       "mapping.osceleton.gate_max_m: must exceed gate_min_m (0.25)", "gate_min_m"},
  };
  int n = 0;
  for (const RuleCase& rc : cases) {
    const std::string path = write_file("rule" + std::to_string(n++) + ".toml", rc.file);
    const LoadResult r = load(path, {});
    ASSERT_EQ(r.errors.size(), 1u) << rc.file << all(r.errors);
    const Diagnostic& e = r.errors[0];
    EXPECT_EQ(e.source, path) << rc.file;
    EXPECT_EQ(e.line, rc.line) << rc.file << e.str();
    EXPECT_GT(e.column, 0) << e.str();
    EXPECT_EQ(e.message.rfind(rc.starts_with, 0), 0u) << e.message;
    EXPECT_NE(e.message.find(rc.mentions), std::string::npos) << e.message;
  }
}

TEST(ConfigHostile, TheDefaultsPassEveryRule) {
  // So a failing rule always involves a key the user gave, which is where it points.
  std::vector<Diagnostic> errors;
  validate(Config{}, errors);
  EXPECT_TRUE(errors.empty()) << all(errors);
}

TEST(ConfigHostile, RulesBrokenBySetSayItAndNameTheKeys) {
  const LoadResult r = load("", {"cloth.spacing=60", "world.width=2"});
  ASSERT_EQ(r.errors.size(), 2u) << all(r.errors);
  EXPECT_EQ(r.errors[0].str(),
            "--set: tear.distance: must exceed cloth.spacing (60.0), or every link tears at rest "
            "(tear.distance is 50.0, its default)");
  EXPECT_EQ(r.errors[1].str(),
            "--set: world.margin: leaves no room: world.width (2.0) must exceed twice the margin "
            "(world.margin is 1.0, its default)");
  // The file's key wins over a --set one when the file set the key the rule is about.
  const std::string path = write_file("rule_set.toml", "[tear]\n\ndistance = 30\n");
  const LoadResult mixed = load(path, {"cloth.spacing=40"});
  ASSERT_EQ(mixed.errors.size(), 1u);
  EXPECT_EQ(mixed.errors[0].line, 3);
}

// --- 4. no raw control characters --------------------------------------------------

TEST(ConfigHostile, AQuotedKeyWithANewlineIsEscapedInTheMessage) {
  const auto errors = apply("\"a\\nb\" = 1\n\"\\u001b[31mred\\t\" = 2\n");
  ASSERT_EQ(errors.size(), 2u);
  const std::string text = all(errors);  // toml++ gives the keys sorted, not in file order
  EXPECT_NE(text.find("h.toml:1:1: unknown key 'a\\nb'\n"), std::string::npos) << text;
  EXPECT_NE(text.find("h.toml:2:1: unknown key '\\x1b[31mred\\t'\n"), std::string::npos) << text;
  for (const Diagnostic& e : errors) EXPECT_FALSE(has_control(e.message) || has_control(e.str())) << e.str();
}

TEST(ConfigHostile, StringValuesWithControlCharactersAreEscapedInTheMessage) {
  const std::string lines[] = {
      "[render]\nbackground = \"#12\\n34\"\n",
      "[osc]\nbind = \"1.2.3.4\\r\\n\"\n",
      "[cloth]\npin = \"top\\u0007\"\n",
      "[osc]\nsynapse_keepalive = \"a\\u007f:1\"\n",
      "[cloth]\ncolumns = \"\\b\\f\"\n",
      "[\"cl\\noth\"]\nx = 1\n",
      "[control]\nallow = [\"1.1.1.1\", \"\\n\"]\n",
      "[events]\ntargets = [\"\\t\"]\n",
  };
  for (const std::string& text : lines) {
    const auto errors = apply(text);
    ASSERT_EQ(errors.size(), 1u) << text;
    EXPECT_FALSE(has_control(errors[0].message)) << errors[0].message;
    EXPECT_GT(errors[0].line, 0) << errors[0].str();
  }
  EXPECT_NE(apply(lines[0])[0].message.find("got \"#12\\n34\""), std::string::npos) << apply(lines[0])[0].message;
  EXPECT_NE(apply(lines[2])[0].message.find("\"top\\u0007\" is not one of"), std::string::npos);
}

TEST(ConfigHostile, SetTextWithControlCharactersIsEscaped) {
  Config c;
  std::vector<Diagnostic> errors;
  apply_assignment("cloth.pin=to\np", c, errors);
  apply_assignment("clo\nth=1", c, errors);
  apply_assignment("no equals\x1b", c, errors);
  apply_assignment("osc.ports=[\"\\n\"]", c, errors);
  ASSERT_EQ(errors.size(), 4u);
  for (const Diagnostic& e : errors) EXPECT_FALSE(has_control(e.str()) || has_control(e.message)) << e.str();
  EXPECT_EQ(errors[1].str(), "--set: unknown key 'clo\\nth'");
  EXPECT_EQ(errors[2].str(), "--set: expected key=value, got 'no equals\\x1b'");
}

// Joint and point names are compared with what a bridge sends and shown in the log, the
// monitor and the overlay: a control character in one is never meant, so the file is
// refused where the name is, not loaded with it.
TEST(ConfigHostile, ControlCharactersInJointAndPointNamesAreRefusedAtTheirPosition) {
  const char* const names[] = {"a\\u0000b",   "\\u001b[31mred", "ring\\u0007",
                               "two\\nlines", "unit\\u001f",    "del\\u007f"};
  for (const char* name : names) {
    const std::string list = std::string("[\"HandRight\", \"") + name + "\"]";
    const std::string files[] = {
        "[mapping.kinectv2]\njoints = " + list + "\n",
        "[mapping.kinectv2]\ntear_joints = " + list + "\n",
        "[custom.hands]\naddress = \"/h\"\npoints = 2\nstride = 2\npoint_names = " + list + "\n",
    };
    for (const std::string& text : files) {
      Config c;
      std::vector<Diagnostic> errors;
      apply_toml(text, "h.toml", c, errors);
      ASSERT_EQ(errors.size(), 1u) << text << all(errors);
      EXPECT_EQ(errors[0].line, text.starts_with("[custom") ? 5 : 2) << errors[0].str();
      EXPECT_GT(errors[0].column, 1) << errors[0].str();
      EXPECT_NE(errors[0].message.find("a name has no control characters (NUL, ESC, newline, DEL), got \"" +
                                       std::string(name) + "\""),
                std::string::npos)
          << errors[0].message;
      EXPECT_FALSE(has_control(errors[0].str()));
      EXPECT_EQ(c.input.mappings[static_cast<std::size_t>(input::Dialect::kinectv2)].joints,
                Config{}.input.mappings[static_cast<std::size_t>(input::Dialect::kinectv2)].joints);
    }
  }
  Config c;
  std::vector<Diagnostic> errors;
  apply_assignment("mapping.kinectv2.joints=[\"a\\u001bb\"]", c, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].str(),
            "--set: mapping.kinectv2.joints: a name has no control characters (NUL, ESC, newline, DEL), "
            "got \"a\\u001bb\"");
}

TEST(ConfigHostile, NamesLongerThanTheDecoderReadsAreRefusedAndOthersKept) {
  Config c;
  std::vector<Diagnostic> errors;
  apply_assignment("mapping.kinectv2.joints=[\"" + std::string(65, 'j') + "\"]", c, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("a name is at most 64 bytes"), std::string::npos) << errors[0].message;
  const std::string longest(64, 'j'), accented = "main_gauche_\xc3\xa9";
  apply_assignment("mapping.kinectv2.joints=[\"" + longest + "\", \"" + accented + "\", \"Hand Left\"]", c, errors);
  EXPECT_EQ(errors.size(), 1u) << all(errors);
  EXPECT_EQ(c.input.mappings[static_cast<std::size_t>(input::Dialect::kinectv2)].joints,
            (std::vector<std::string>{longest, accented, "Hand Left"}));
}

// config.tuned_path is opened as it is and shown in the log: a space, UTF-8 and the
// longest path are what people have; a control character (below 0x20, or DEL) or a
// longer path never is, and is refused where it stands, the path left as it was.
TEST(ConfigHostile, ATunedPathTakesSpacesAndUtf8ButNoControlCharacterNorMoreThan4096Bytes) {
  const std::string fine[] = {"/var/lib/curtain/my show/tuned 2.toml", "caf\xc3\xa9/tuned.toml", " ",
                              "~!#$%&()*+,-.:;<=>?@[]^_`{|}", std::string(ConfigFileDef::kMaxPathBytes, 'p')};
  for (const std::string& path : fine) {
    Config c;
    std::vector<Diagnostic> errors;
    apply_assignment("config.tuned_path=" + path, c, errors);
    EXPECT_TRUE(errors.empty()) << path.substr(0, 40) << ": " << all(errors);
    EXPECT_EQ(c.config.tuned_path, path);
  }
  const char* const controls[] = {"\\u0000", "\\u0001", "\\t", "\\n", "\\u001b", "\\u001f", "\\u007f"};
  for (const char* control : controls) {
    Config c;
    std::vector<Diagnostic> errors;
    const std::string text = std::string("[config]\ntuned_path = \"a") + control + "b.toml\"\n";
    apply_toml(text, "h.toml", c, errors);
    ASSERT_EQ(errors.size(), 1u) << control << all(errors);
    EXPECT_EQ(errors[0].line, 2) << errors[0].str();
    EXPECT_NE(errors[0].message.find("a path has no control characters, got \"a"), std::string::npos)
        << errors[0].message;
    EXPECT_FALSE(has_control(errors[0].str())) << errors[0].str();
    EXPECT_EQ(c.config.tuned_path, "") << control;
  }
  Config c;
  std::vector<Diagnostic> errors;
  apply_assignment("config.tuned_path=" + std::string(ConfigFileDef::kMaxPathBytes + 1, 'p'), c, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("a path of at most 4096 bytes, got "), std::string::npos) << errors[0].message;
  EXPECT_EQ(c.config.tuned_path, "");
}

TEST(ConfigHostile, AnAddressPatternWithDelIsRefused) {
  const auto errors = apply("[custom.hands]\naddress = \"/h\\u007f\"\n");
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors[0].line, 2);
  EXPECT_NE(errors[0].message.find("an OSC address has no spaces, control characters"), std::string::npos)
      << errors[0].message;
}

TEST(ConfigHostile, MessagesAreAsciiSoTheLogNeedNotEscapeThem) {
  // Non-ASCII bytes in an echoed value come out as \xNN, like every other byte the log
  // would otherwise have to escape; curtain's own words are ASCII.
  Config c;
  std::vector<Diagnostic> errors;
  apply_assignment("cloth.pin=to\xc2\x9bp", c, errors);
  apply_assignment("sim.gravity=\"fast\"", c, errors);
  apply_assignment(repeat("k", 200) + "=1", c, errors);
  ASSERT_EQ(errors.size(), 3u);
  for (const Diagnostic& e : errors) {
    for (const char ch : e.str()) EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << e.str();
  }
  EXPECT_NE(errors[0].str().find("to\\xc2\\x9bp"), std::string::npos) << errors[0].str();
  EXPECT_NE(errors[1].str().find("px/s^2"), std::string::npos) << errors[1].str();
  EXPECT_NE(errors[2].str().find("...' (200 bytes)"), std::string::npos) << errors[2].str();
}

TEST(ConfigHostile, DiagnosticStrEscapesWhateverItIsGiven) {
  const Diagnostic d{"f\n.toml", 2, 3, "one\ntwo\tthree\x01"};
  EXPECT_EQ(d.str(), "f\\n.toml:2:3: one\\ntwo\\tthree\\x01");
}

TEST(ConfigHostile, FormattedStringsStayTomlThatReadsBack) {
  // format_value writes config files (print_defaults, save): its escapes are TOML's.
  const std::string odd = "a\nb\t\"c\\\x01\x1b\x7f";
  EXPECT_EQ(format_value(Value{odd}), "\"a\\nb\\t\\\"c\\\\\\u0001\\u001b\\u007f\"");
  const toml::table t = toml::parse("v = " + format_value(Value{odd}) + "\n");
  EXPECT_EQ(t["v"].value<std::string>(), odd);
}

// --- 5. ranges hold for the stored value -------------------------------------------

std::string set_error(const std::string& assignment, Config& c) {
  std::vector<Diagnostic> errors;
  apply_assignment(assignment, c, errors);
  return errors.empty() ? "" : errors[0].str();
}

TEST(ConfigHostile, ANumberThatBecomesZeroAsAFloatIsRefused) {
  Config c;
  const std::string e = set_error("cloth.spacing=5e-324", c);
  EXPECT_EQ(e.rfind("--set: cloth.spacing: ", 0), 0u) << e;
  EXPECT_NE(e.find("is out of range (0, 1000] as a 32-bit float, which makes it 0.0"), std::string::npos) << e;
  EXPECT_EQ(c.sim.cloth.spacing, Config{}.sim.cloth.spacing);
  for (const char* a : {"cloth.stiffness=1e-46", "tear.distance=1e-300", "mapping.tuio.max_speed_px_s=1e-50"}) {
    EXPECT_NE(set_error(a, c).find("out of range"), std::string::npos) << a;
  }
  const auto errors = apply("[cloth]\nspacing = 5e-324\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].line, 2);
  EXPECT_EQ(errors[0].column, 11);
  // The smallest float above the bound is still fine.
  EXPECT_EQ(set_error("cloth.spacing=1.5e-45", c), "");
  EXPECT_GT(c.sim.cloth.spacing, 0.0f);
}

TEST(ConfigHostile, ANumberThatOverflowsAFloatIsRefusedButInfStaysNeverTear) {
  Config c;
  const std::string e = set_error("tear.distance=1e39", c);
  EXPECT_NE(e.find("tear.distance: 1e+39 is out of range (0, inf] as a 32-bit float, which makes it inf"),
            std::string::npos)
      << e;
  EXPECT_EQ(set_error("tear.distance=3e38", c), "");
  EXPECT_EQ(set_error("tear.distance=inf", c), "");
  EXPECT_TRUE(std::isinf(c.sim.tear.distance));
}

TEST(ConfigHostile, DurationsAreCheckedAsTheStoredNanoseconds) {
  Config c;
  EXPECT_NE(set_error("sim.timestep_ms=1e-300", c).find("sim.timestep_ms"), std::string::npos);
  EXPECT_NE(set_error("pointer.timeout_ms=1e300", c).find("pointer.timeout_ms"), std::string::npos);
  EXPECT_NE(set_error("pointer.timeout_ms=9223372036854775807", c).find("out of range"), std::string::npos);
  EXPECT_EQ(c.sim.step.timestep_ns, Config{}.sim.step.timestep_ns);
  EXPECT_EQ(c.sim.pointer.timeout_ns, Config{}.sim.pointer.timeout_ns);
  // The check itself, below the range check: it refuses what does not survive the
  // conversion to ns, whatever the range says.
  const Key* timestep = find_key("sim.timestep_ms");
  ASSERT_NE(timestep, nullptr);
  ASSERT_TRUE(static_cast<bool>(timestep->check));
  EXPECT_EQ(timestep->check(Value{1e-300}), "1e-300 is out of range [0.1, 100] once stored as 0 ns");
  EXPECT_NE(timestep->check(Value{1e300}).find("out of range"), std::string::npos);
  EXPECT_EQ(timestep->check(Value{0.1}), "");
  EXPECT_EQ(timestep->check(Value{100.0}), "");
  const Key* timeout = find_key("pointer.timeout_ms");
  ASSERT_NE(timeout, nullptr);
  EXPECT_NE(timeout->check(Value{1e13}).find("out of range"), std::string::npos);
  EXPECT_EQ(timeout->check(Value{3.6e6}), "");
  EXPECT_EQ(set_error("pointer.timeout_ms=3600000", c), "");
  EXPECT_EQ(c.sim.pointer.timeout_ns, 3'600'000'000'000);
}

// Settings whose smallest values would make one datagram cost a file each: a rotation
// floor (0 still means never), and at most 16 event targets, at file:line:col.
TEST(ConfigHostile, RotationHasAFloorAndZeroStillMeansNever) {
  Config c;
  EXPECT_EQ(set_error("record.rotate_mb=0.004", c),
            "--set: record.rotate_mb: 0.004 is below the floor of 1 MB (0 turns it off)");
  EXPECT_EQ(set_error("record.rotate_s=0.01", c),
            "--set: record.rotate_s: 0.01 is below the floor of 1 s (0 turns it off)");
  EXPECT_NE(set_error("record.rotate_mb=5e-324", c).find("below the floor"), std::string::npos);
  EXPECT_EQ(c.record.rotate_mb, Config{}.record.rotate_mb);
  EXPECT_EQ(set_error("record.rotate_mb=0", c), "");
  EXPECT_EQ(set_error("record.rotate_s=0", c), "");
  EXPECT_EQ(set_error("record.rotate_mb=1", c), "");
  EXPECT_EQ(set_error("record.rotate_s=1", c), "");
  EXPECT_EQ(c.record.rotate_mb, 1.0);
  const auto errors = apply("[record]\nkeep = 10000\nrotate_mb = 0.001\n");
  ASSERT_EQ(errors.size(), 1u) << all(errors);
  EXPECT_EQ(errors[0].line, 3);
  EXPECT_EQ(errors[0].column, 13);
}

TEST(ConfigHostile, EventTargetsAreCappedAtSixteen) {
  auto list = [](int n) {
    std::string text = "[";
    for (int i = 0; i < n; ++i) text += (i ? ", \"127.0.0.1:" : "\"127.0.0.1:") + std::to_string(9000 + i) + "\"";
    return text + "]";
  };
  auto targets = [&](int n) { return "[events]\ntargets = " + list(n) + "\n"; };
  EXPECT_TRUE(apply(targets(16)).empty()) << all(apply(targets(16)));
  const auto errors = apply(targets(5000));
  ASSERT_EQ(errors.size(), 1u) << all(errors);
  EXPECT_EQ(errors[0].line, 2);
  EXPECT_EQ(errors[0].column, 11);
  EXPECT_NE(errors[0].message.find("5000 targets; at most 16"), std::string::npos) << errors[0].str();
  Config c;
  EXPECT_NE(set_error("events.targets=" + list(17), c).find("17 targets; at most 16"), std::string::npos);
  EXPECT_TRUE(c.events.targets.empty());
}

// Every message is matched against a mapping's joints, and MediaPipe observes (and
// Synapse keeps alive) each listed joint: a list of thousands, or repeats, multiplied
// every datagram's work.
TEST(ConfigHostile, JointListsAreShortAndHaveNoRepeats) {
  Config c;
  std::string many = "[";
  for (int i = 0; i < 65; ++i) many += (i ? ", \"j" : "\"j") + std::to_string(i) + "\"";
  many += "]";
  EXPECT_NE(set_error("mapping.mediapipe.joints=" + many, c).find("65 joints; at most 64"), std::string::npos);
  EXPECT_EQ(set_error("mapping.mediapipe.joints=[\"right_wrist\", \"right_wrist\"]", c),
            "--set: mapping.mediapipe.joints: \"right_wrist\" is listed twice");
  EXPECT_EQ(c.input.mappings[static_cast<std::size_t>(input::Dialect::mediapipe)].joints,
            Config{}.input.mappings[static_cast<std::size_t>(input::Dialect::mediapipe)].joints);
  const auto errors = apply("[mapping.synapse]\ntear_joints = [\"lefthand\", \"lefthand\"]\n");
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors[0].line, 2);
  EXPECT_NE(errors[0].message.find("is listed twice"), std::string::npos) << errors[0].str();
}

TEST(ConfigHostile, IntegerRangesFitAnInt) {
  for (const Key& k : schema()) {
    if (k.kind != Kind::integer && k.kind != Kind::integer_list) continue;
    EXPECT_GE(k.min, static_cast<double>(INT_MIN)) << k.name;
    EXPECT_LE(k.max, static_cast<double>(INT_MAX)) << k.name;
  }
  Config c;
  EXPECT_NE(set_error("osc.receive_buffer=4294967296", c).find("out of range"), std::string::npos);
  EXPECT_NE(set_error("osc.ports=[4294967297]", c).find("out of range"), std::string::npos);
  EXPECT_NE(set_error("cloth.columns=9223372036854775807", c).find("out of range"), std::string::npos);
  EXPECT_EQ(c.input.osc.receive_buffer, Config{}.input.osc.receive_buffer);
}

}  // namespace
}  // namespace curtain::config

namespace curtain::config {
namespace {

// 80,000 short unknown keys in a file under the size limit took 22 s (a did-you-mean
// search for each) and printed 80,000 lines.
TEST(ConfigHostile, ManyUnknownKeysGiveTwentyErrorsAndOneSummaryWithALocation) {
  std::string text = "[cloth]\n";
  for (int i = 0; i < 80000; ++i) {
    // Appended piece by piece: GCC 12 warns -Wrestrict, wrongly, on "k" + to_string(...).
    text += 'k';
    text += std::to_string(100000 + i);
    text += " = 1\n";
  }
  ASSERT_LT(text.size(), 1u << 20);
  const std::string path = ::testing::TempDir() + "/many-keys.toml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs(text.c_str(), f);
  std::fclose(f);
  const LoadResult r = load(path, {});
  ASSERT_EQ(r.errors.size(), 21u);
  EXPECT_EQ(r.errors[0].line, 2);
  EXPECT_NE(r.errors[0].message.find("unknown key"), std::string::npos);
  EXPECT_EQ(r.errors.back().message, "79980 more errors from here on, not shown");
  EXPECT_EQ(r.errors.back().line, 22);
  // The same through apply_toml.
  Config c;
  std::vector<Diagnostic> errors;
  apply_toml(text, "text", c, errors);
  EXPECT_EQ(errors.size(), 21u);
}

}  // namespace
}  // namespace curtain::config
