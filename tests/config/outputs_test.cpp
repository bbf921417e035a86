// [[render.output]]: the array of tables read from a file (each table's keys checked at
// their file:line:col), --set's render.output.<n>.<key>, the warp checks (a folded corner
// pin, a grid point outside the output, two outputs on one part of a display), the
// generated docs, and the saver writing an output's keys back into its own table.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <toml++/toml.h>

#include "curtain/config/load.hpp"
#include "curtain/config/save.hpp"
#include "curtain/config/schema.hpp"
#include "tests/support/process.hpp"

namespace curtain::config {
namespace {

using testing::unique_path;

LoadResult load_text(const std::string& text, const std::vector<std::string>& sets = {}) {
  const std::string path = unique_path("config-outputs", "outputs.toml");
  std::ofstream(path, std::ios::binary) << text;
  LoadResult r = load(path, sets);
  for (Diagnostic& d : r.errors) {
    if (d.source == path) d.source = "F";
  }
  return r;
}

std::string errors_of(const LoadResult& r) {
  std::string out;
  for (const Diagnostic& d : r.errors) out += d.str() + "\n";
  return out;
}

TEST(ConfigOutputs, NoTableMeansNoOutputs) {
  const LoadResult r = load_text("[render]\nstyle = \"lines\"\n");
  ASSERT_TRUE(r.ok()) << errors_of(r);
  EXPECT_TRUE(r.config.render.outputs.empty());
}

TEST(ConfigOutputs, EachTableIsAnOutputWithItsKeysAndTheRestDefault) {
  const LoadResult r = load_text(
      "[[render.output]]\ndisplay = 1\nworld_rect = [0, 0, 400, 400]\ncorners = [10, 20, 600, 0, 640, 480, 0, 470]\n"
      "blend_gamma = 1.8\n\n[[render.output]]\ndisplay = \"HDMI-2\"\ngrid_size = [3, 2]\n"
      "blend_exponent = [1, 2, 3, 4]\ngain = [1.0, 0.95, 0.8]\nblack_lift = 0.02\n");
  ASSERT_TRUE(r.ok()) << errors_of(r);
  ASSERT_EQ(r.config.render.outputs.size(), 2u);
  const render::OutputDef& a = r.config.render.outputs[0];
  EXPECT_EQ(a.display, 1);
  EXPECT_EQ(a.display_name, "");
  EXPECT_EQ(a.world_rect, (std::vector<double>{0, 0, 400, 400}));
  EXPECT_EQ(a.corners, (std::vector<double>{10, 20, 600, 0, 640, 480, 0, 470}));
  EXPECT_EQ(a.blend_gamma, (std::vector<double>{1.8}));
  EXPECT_EQ(a.size, (std::vector<std::int64_t>{1920, 1080}));
  const render::OutputDef& b = r.config.render.outputs[1];
  EXPECT_EQ(b.display_name, "HDMI-2");
  EXPECT_EQ(b.grid_size, (std::vector<std::int64_t>{3, 2}));
  EXPECT_EQ(b.blend_exponent, (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(b.gain, (std::vector<double>{1.0, 0.95, 0.8}));
  EXPECT_EQ(b.black_lift, (std::vector<double>{0.02}));
}

TEST(ConfigOutputs, AnEmptyTableIsAnOutputWithEveryDefault) {
  const LoadResult r = load_text("[[render.output]]\n");
  ASSERT_TRUE(r.ok()) << errors_of(r);
  ASSERT_EQ(r.config.render.outputs.size(), 1u);
  EXPECT_EQ(r.config.render.outputs[0], render::OutputDef{});
}

TEST(ConfigOutputs, AnUnknownOrBadKeyInATableIsReportedAtItsLine) {
  const LoadResult r = load_text("[[render.output]]\ngain = 1\n\n[[render.output]]\ncorner = [1, 2]\ngain = 9\n");
  EXPECT_EQ(errors_of(r),
            "F:5:1: unknown key 'render.output.1.corner'; did you mean 'render.output.1.corners'?\n"
            "F:6:8: render.output.1.gain: 9.0 is out of range [0, 4]\n");
}

TEST(ConfigOutputs, AFoldedCornerPinIsRefusedAtItsKey) {
  // Top-right and bottom-right swapped: the quadrilateral crosses itself.
  const LoadResult r = load_text("[[render.output]]\nsize = [640, 480]\ncorners = [0, 0, 640, 480, 640, 0, 0, 480]\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 3);
  EXPECT_EQ(r.errors[0].column, 11);
  EXPECT_NE(r.errors[0].message.find("render.output.0.corners: the corner pin folds over"), std::string::npos)
      << r.errors[0].message;
}

TEST(ConfigOutputs, AMirroredCornerPinIsFine) {
  const LoadResult r = load_text("[[render.output]]\nsize = [640, 480]\ncorners = [640, 0, 0, 0, 0, 480, 640, 480]\n");
  EXPECT_TRUE(r.ok()) << errors_of(r);
}

TEST(ConfigOutputs, AGridPointOutsideTheOutputIsRefusedAtTheGrid) {
  // The default world (640 x 480) letterboxed fills a 640 x 480 output; the top-left point
  // moved 5 px left leaves it.
  const LoadResult r =
      load_text("[[render.output]]\nsize = [640, 480]\ngrid_size = [2, 2]\ngrid = [-5, 0, 0, 0, 0, 0, 0, 0]\n");
  ASSERT_EQ(r.errors.size(), 1u) << errors_of(r);
  EXPECT_EQ(r.errors[0].str(),
            "F:4:8: render.output.0.grid: grid point (0, 0) lands at (-5, 0), outside the output (0...640 x 0...480 "
            "px)");
}

TEST(ConfigOutputs, AGridOfTheWrongLengthIsRefused) {
  const LoadResult r = load_text("[[render.output]]\ngrid_size = [3, 3]\ngrid = [0, 0]\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 3);
  EXPECT_NE(r.errors[0].message.find("expected 18 numbers"), std::string::npos) << r.errors[0].message;
}

TEST(ConfigOutputs, TwoOutputsOnOneDisplayMustNotOverlap) {
  const LoadResult whole = load_text("[[render.output]]\n\n[[render.output]]\ndisplay = 0\n");
  ASSERT_EQ(whole.errors.size(), 1u);
  EXPECT_EQ(whole.errors[0].line, 4) << "at the second output's display";
  EXPECT_NE(whole.errors[0].message.find("overlaps render.output.0 on the same display"), std::string::npos);

  const LoadResult split = load_text(
      "[[render.output]]\ndisplay_rect = [0, 0, 640, 480]\n\n[[render.output]]\ndisplay_rect = [640, 0, 640, 480]\n");
  EXPECT_TRUE(split.ok()) << errors_of(split);
  const LoadResult overlap = load_text(
      "[[render.output]]\ndisplay_rect = [0, 0, 640, 480]\n\n[[render.output]]\ndisplay_rect = [600, 0, 640, 480]\n");
  ASSERT_EQ(overlap.errors.size(), 1u);
  EXPECT_EQ(overlap.errors[0].line, 5);
  EXPECT_EQ(overlap.errors[0].column, 16);
  const LoadResult two_displays = load_text("[[render.output]]\n\n[[render.output]]\ndisplay = 1\n");
  EXPECT_TRUE(two_displays.ok()) << errors_of(two_displays);
}

TEST(ConfigOutputs, AWorldRectOutsideTheWorldIsRefused) {
  const LoadResult r = load_text("[[render.output]]\nworld_rect = [400, 0, 400, 480]\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 2);
  EXPECT_NE(r.errors[0].message.find("reaches outside the world box"), std::string::npos) << r.errors[0].message;
}

TEST(ConfigOutputs, OutputsAreATableArrayNotATableOrAValue) {
  EXPECT_NE(errors_of(load_text("[render.output]\ngain = 1\n")).find("write [[render.output]]"), std::string::npos);
  EXPECT_NE(errors_of(load_text("[render]\noutput = 3\n")).find("is an array of tables"), std::string::npos);
  std::string nine;
  for (int i = 0; i < 9; ++i) nine += "[[render.output]]\ndisplay = " + std::to_string(i) + "\n";
  EXPECT_NE(errors_of(load_text(nine)).find("at most 8 [[render.output]] tables"), std::string::npos);
}

// display_rect, world_rect and corners take each number from -1e6 to 1e6, both bounds
// included, and the lengths their help names; a number past a bound (a float or an
// integer) or another length is refused at its key. (Other checks may still refuse a
// rectangle inside the range, e.g. one outside the world: only the range is asserted.)
TEST(ConfigOutputs, RectanglesAndCornersTakeNumbersFromMinusToPlusAMillion) {
  const std::string out_of_range = " is out of range [-1e+06, 1e+06]";
  struct Case {
    std::string key;
    std::string middle;  // the numbers between the first and the last
    std::string lengths;
  };
  const Case cases[] = {{"display_rect", "0.0, 1.0", "expected [x, y, w, h] or [], got 3 numbers"},
                        {"world_rect", "0.0, 1.0", "expected [x, y, w, h] or [], got 3 numbers"},
                        {"corners", "0.0, 1.0, 0.0, 1.0, 1.0, 0.0",
                         "expected 8 numbers [x0, y0, x1, y1, x2, y2, x3, y3] or [], got 3 numbers"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key);
    const std::string name = "render.output.0." + c.key;
    auto errors_for = [&](const std::string& first, const std::string& last = "1.0") {
      const std::string list = "[" + first + ", " + c.middle + ", " + last + "]";
      return errors_of(load_text("[[render.output]]\n" + c.key + " = " + list + "\n"));
    };
    for (const std::string bound : {"1e6", "-1e6", "999999.5", "-999999.5"}) {
      EXPECT_EQ(errors_for(bound).find("out of range"), std::string::npos) << bound;
      EXPECT_EQ(errors_for("0.0", bound).find("out of range"), std::string::npos) << bound;
    }
    EXPECT_NE(errors_for("1000000.5").find(name + ": 1000000.5" + out_of_range), std::string::npos);
    EXPECT_NE(errors_for("-1000000.5").find(name + ": -1000000.5" + out_of_range), std::string::npos);
    EXPECT_NE(errors_for("2000000").find(out_of_range), std::string::npos) << "an integer too";
    EXPECT_NE(errors_for("0.0", "1e9").find(out_of_range), std::string::npos) << "the last number as the first";
    const LoadResult three = load_text("[[render.output]]\n" + c.key + " = [1.0, 2.0, 3.0]\n");
    EXPECT_NE(errors_of(three).find(name + ": " + c.lengths), std::string::npos) << errors_of(three);
    EXPECT_TRUE(load_text("[[render.output]]\n" + c.key + " = []\n").ok()) << "[] is the default";
  }
}

TEST(ConfigOutputs, SetChangesAnOutputOrAddsTheNextOne) {
  const LoadResult r = load("", {"render.output.0.corners=[0, 0, 100, 0, 100, 100, 0, 100]",
                                 "render.output.1.display=\"DP-1\"", "render.output.0.blend_luminance=0.4"});
  ASSERT_TRUE(r.ok()) << errors_of(r);
  ASSERT_EQ(r.config.render.outputs.size(), 2u);
  EXPECT_EQ(r.config.render.outputs[0].corners.size(), 8u);
  EXPECT_EQ(r.config.render.outputs[0].blend_luminance, (std::vector<double>{0.4}));
  EXPECT_EQ(r.config.render.outputs[1].display_name, "DP-1");
  const LoadResult gap = load("", {"render.output.1.gain=1.0"});
  ASSERT_EQ(gap.errors.size(), 1u);
  EXPECT_EQ(gap.errors[0].str(), "--set: render.output.1.gain: there are 0 outputs; the next one is render.output.0");
}

TEST(ConfigOutputs, SetPastTheNextOutputCountsTheOutputsInTheMessage) {
  const LoadResult one = load("", {"render.output.0.gain=1.0", "render.output.2.gain=1.0"});
  ASSERT_EQ(one.errors.size(), 1u) << errors_of(one);
  EXPECT_EQ(one.errors[0].str(), "--set: render.output.2.gain: there is 1 output; the next one is render.output.1");
  const LoadResult two = load("", {"render.output.0.gain=1.0", "render.output.1.gain=1.0", "render.output.3.gain=1.0"});
  ASSERT_EQ(two.errors.size(), 1u) << errors_of(two);
  EXPECT_EQ(two.errors[0].str(), "--set: render.output.3.gain: there are 2 outputs; the next one is render.output.2");
}

TEST(ConfigOutputs, TheGeneratedDocsDescribeTheTable) {
  const std::string defaults = print_defaults();
  EXPECT_NE(defaults.find("# [[render.output]]\n# display = 0"), std::string::npos);
  EXPECT_NE(defaults.find("# corners = []"), std::string::npos);
  const std::string markdown = print_markdown_table();
  for (const char* leaf : {"display", "display_rect", "size", "world_rect", "corners", "grid_size", "grid",
                           "blend_exponent", "blend_gamma", "blend_luminance", "gain", "black_lift"}) {
    EXPECT_NE(markdown.find(std::string("| `render.output.<n>.") + leaf + "` |"), std::string::npos) << leaf;
  }
  // Loading the printed defaults still gives no outputs.
  const LoadResult r = load_text(defaults);
  ASSERT_TRUE(r.ok()) << errors_of(r);
  EXPECT_TRUE(r.config.render.outputs.empty());
}

// ---- The saver.

std::string updated(std::string_view text, const KeyChanges& changes) {
  const TextUpdate u = update_toml_text(text, changes);
  EXPECT_TRUE(u.ok) << u.error << "\n--- text:\n" << text;
  return u.text;
}

TEST(ConfigOutputsSave, AValueInTheSecondTableIsReplacedWhereItIs) {
  const std::string text =
      "# two projectors\n[[render.output]]\ncorners = [0, 0, 10, 0, 10, 10, 0, 10]  # left\n\n"
      "[[render.output]]\ndisplay = 1\ncorners = [0, 0, 20, 0, 20, 20, 0, 20]  # right\n";
  EXPECT_EQ(updated(text, {{"render.output.1.corners", "[1.0, 2.0, 20.0, 0.0, 20.0, 20.0, 0.0, 20.0]"}}),
            "# two projectors\n[[render.output]]\ncorners = [0, 0, 10, 0, 10, 10, 0, 10]  # left\n\n"
            "[[render.output]]\ndisplay = 1\ncorners = [1.0, 2.0, 20.0, 0.0, 20.0, 20.0, 0.0, 20.0]  # right\n");
}

TEST(ConfigOutputsSave, AMissingKeyGoesIntoItsOwnTable) {
  const std::string text = "[[render.output]]\ndisplay = 0\n\n[[render.output]]\n\n[render]\nhud = true\n";
  const std::string out = updated(text, {{"render.output.1.grid", "[1.0, 0.0]"}, {"render.output.0.gain", "0.5"}});
  EXPECT_EQ(out,
            "[[render.output]]\ndisplay = 0\ngain = 0.5\n\n[[render.output]]\ngrid = [1.0, 0.0]\n\n[render]\nhud = "
            "true\n");
  const toml::table t = toml::parse(out);
  EXPECT_EQ(t.at_path("render.output[1].grid[0]").value<double>(), 1.0);
  EXPECT_EQ(t.at_path("render.hud").value<bool>(), true);
}

TEST(ConfigOutputsSave, TheNextTableIsAppendedAndAFileWithoutOneGetsItsFirst) {
  EXPECT_EQ(updated("[[render.output]]\ndisplay = 0\n", {{"render.output.1.display", "1"}}),
            "[[render.output]]\ndisplay = 0\n\n[[render.output]]\ndisplay = 1\n");
  EXPECT_EQ(
      updated("[render]\nhud = true\n", {{"render.output.0.corners", "[0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0]"}}),
      "[render]\nhud = true\n\n[[render.output]]\ncorners = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0]\n");
  const TextUpdate gap = update_toml_text("", {{"render.output.2.gain", "1.0"}});
  EXPECT_FALSE(gap.ok);
}

TEST(ConfigOutputsSave, SaveConfigWritesTheWarpKeysThatChanged) {
  const std::string path = unique_path("config-outputs", "warp-save.toml");
  const std::string text = "# site\n[[render.output]]\nsize = [640, 480]\n";
  std::ofstream(path, std::ios::binary) << text;
  const LoadResult started = load(path, {});
  ASSERT_TRUE(started.ok());
  Config now = started.config;
  now.render.outputs[0].corners = {5, 6, 630, 0, 640, 480, 0, 470};
  const SaveResult saved = save_config(path, started.config, now);
  ASSERT_TRUE(saved.ok) << saved.error;
  EXPECT_EQ(saved.changed, 1u);
  const LoadResult reread = load(path, {});
  ASSERT_TRUE(reread.ok());
  EXPECT_EQ(reread.config.render.outputs, now.render.outputs);
}

}  // namespace
}  // namespace curtain::config
