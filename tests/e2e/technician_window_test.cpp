// What a technician touches on site, done as a person does it: a real `curtain run` window
// on its own Xvfb under openbox, the mouse and keys from xdotool at a person's pace (one
// motion event per frame, presses held for frames), and the result read from the state
// file, the log and the screenshot's pixels.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/json.hpp"
#include "tests/support/process.hpp"
#include "tests/support/x_display.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;

// A run of curtain in a 640 × 480 window on a display of the test's own.
class TechnicianWindow : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(display_.up()); }

  // Starts curtain with the default cloth at rest (no gravity, so nothing moves unless
  // touched) plus `sets`; returns the window's id once it is drawn.
  std::string start(const std::vector<std::string>& sets, int port = 0) {
    dir_ = temp_dir("technician");
    state_ = unique_path("technician", "state.json");
    shot_ = unique_path("technician", "shot.png");
    std::vector<std::string> argv = {
        curtain_bin(),  "run",
        "--set",        "osc.ports=[" + (port > 0 ? std::to_string(port) : std::string()) + "]",
        "--set",        "sim.gravity_enabled=false",
        "--state-out",  state_,
        "--screenshot", shot_};
    for (const std::string& set : sets) argv.insert(argv.end(), {"--set", set});
    curtain_ = std::make_unique<Background>(display_.with_display(argv));
    EXPECT_TRUE(curtain_->wait_for_stderr("curtain running", 30s));
    return display_.find_window();
  }

  // SIGTERM: curtain writes the screenshot and the state file, then exits.
  ProcessResult stop() {
    ProcessResult r = curtain_->stop(SIGTERM);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r;
  }

  Json state() const { return Json::parse(read_file(state_)); }
  Picture shot() const { return load_picture(shot_); }

  OwnDisplay display_{"1280x800x24", true};
  std::unique_ptr<Background> curtain_;
  std::string dir_, state_, shot_;
};

// Nothing reached the cloth: no mouse source, no sample, not a particle moved.
void expect_cloth_untouched(const Json& s) {
  EXPECT_EQ(s["sources"]["seen"].number(), 0) << "the mouse touched the cloth";
  EXPECT_EQ(s["samples_applied"].number(), 0);
  EXPECT_EQ(s["mean_displacement"].number(), 0.0);
}

// The lines of `log` that contain `text`.
std::vector<std::string> lines_with(const std::string& log, const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < log.size()) {
    const std::size_t end = std::min(log.find('\n', start), log.size());
    const std::string line = log.substr(start, end - start);
    if (line.find(text) != std::string::npos) out.push_back(line);
    start = end + 1;
  }
  return out;
}

// Dear ImGui's dark style: a slider's grab, and a horizontal run of a color.
constexpr int kGrab[3] = {61, 133, 224};
bool bluish(const Picture& p, int x, int y) { return p.at(x, y)[2] - p.at(x, y)[0] > 40; }
struct Span {
  int first = -1, last = -1;
};
template <class Match>
Span run_through(const Picture& p, int x, int y, Match match) {
  Span s{x, x};
  if (!match(x, y)) return Span{};
  while (s.first > 0 && match(s.first - 1, y)) --s.first;
  while (s.last + 1 < p.width && match(s.last + 1, y)) ++s.last;
  return s;
}

// The panel's tear-radius slider (its row in a 640 × 480 window: the layout of Dear
// ImGui's default font and style), dragged across its track by a hand: it ends at the
// value under the pointer, the log says so once, and the cloth behind never moved.
TEST_F(TechnicianWindow, ASliderDraggedAcrossItsTrackEndsAtTheValueUnderThePointer) {
  const std::string window = start({"render.panel=true"});
  ASSERT_FALSE(window.empty());
  constexpr int kRow = 90, kFrom = 300, kTo = 430;
  const ProcessResult hand = Hand(window).pause(0.4).drag(kFrom, kRow, kTo, kRow, 30).perform(display_);
  ASSERT_EQ(hand.exit_code, 0) << hand.err;
  const ProcessResult r = stop();

  const std::vector<std::string> changes = lines_with(r.err, "panel: pointer.tear_radius: 8.0 -> ");
  ASSERT_EQ(changes.size(), 1u) << "one line for the whole drag:\n" << r.err;
  const double value = std::stod(changes[0].substr(changes[0].rfind("-> ") + 3));
  EXPECT_EQ(lines_with(r.err, "panel:").size(), 1u) << r.err;

  // The grab is under the pointer, and where it sits on the track is the value logged.
  const Picture p = shot();
  ASSERT_EQ(p.width, 640);
  int top = kRow;
  while (top > kRow - 15 && p.is(kTo, top - 1, kGrab[0], kGrab[1], kGrab[2], 20)) --top;
  ASSERT_TRUE(p.is(kTo, top, kGrab[0], kGrab[1], kGrab[2], 20)) << "no grab under the pointer at x " << kTo;
  const Span grab =
      run_through(p, kTo, top, [&](int x, int y) { return p.is(x, y, kGrab[0], kGrab[1], kGrab[2], 20); });
  const Span track = run_through(p, kTo, top, [&](int x, int y) { return bluish(p, x, y); });
  EXPECT_LE(grab.first, kTo);
  EXPECT_GE(grab.last, kTo);
  ASSERT_GT(track.last - track.first, 150) << "the slider's track";
  // Dear ImGui's slider: the grab's centre travels the track less 2 px of padding and
  // the grab itself at each end; the slider runs from 0 to 100 px.
  const double grab_w = grab.last - grab.first + 1, centre = 0.5 * (grab.first + grab.last + 1);
  const double from = track.first + 2 + grab_w / 2, span = (track.last - track.first + 1) - 4 - grab_w;
  EXPECT_NEAR(value, 100.0 * (centre - from) / span, 1.5) << "the value logged is not where the grab is";
  EXPECT_GT(value, 60.0) << "the drag moved the value past where it was pressed";
  expect_cloth_untouched(state());
}

// The panel's title bar, dragged down and to the left, carries the panel there; the
// cloth under the path is not pushed.
TEST_F(TechnicianWindow, ThePanelMovesByItsTitleBar) {
  const std::string window = start({"render.panel=true"});
  ASSERT_FALSE(window.empty());
  const ProcessResult hand = Hand(window).pause(0.4).drag(350, 17, 150, 300, 40).perform(display_);
  ASSERT_EQ(hand.exit_code, 0) << hand.err;
  stop();
  const Picture p = shot();
  ASSERT_EQ(p.width, 640);
  // The title bar's color (ImGui's TitleBgActive) around the pointer's end, none left
  // where it started.
  constexpr int kTitle[3] = {41, 74, 122};
  EXPECT_GT(p.count(60, 290, 400, 310, kTitle[0], kTitle[1], kTitle[2], 6), 1500);
  EXPECT_EQ(p.count(300, 0, 640, 30, kTitle[0], kTitle[1], kTitle[2], 6), 0);
  // Its sliders came along: a slider's grab below the title.
  EXPECT_GT(p.count(60, 310, 400, 480, kGrab[0], kGrab[1], kGrab[2], 20), 300);
  expect_cloth_untouched(state());
}

// Ctrl+click on a slider types a value: nothing changes while it is typed ("1", then
// "12"), and Enter applies it once, with one line in the log.
TEST_F(TechnicianWindow, ATypedValueAppliesOnceOnEnter) {
  const std::string window = start({"render.panel=true"});
  ASSERT_FALSE(window.empty());
  const ProcessResult typing = Hand(window)
                                   .focus()
                                   .pause(1.0)
                                   .move(380, 90)
                                   .pause(0.1)
                                   .key_down("ctrl")
                                   .pause(Hand::kFrameS * 3)
                                   .press()
                                   .pause(Hand::kFrameS * 4)
                                   .release()
                                   .pause(Hand::kFrameS * 3)
                                   .key_up("ctrl")
                                   .pause(0.2)
                                   .keys({"1", "2"}, 0.25)
                                   .perform(display_);
  ASSERT_EQ(typing.exit_code, 0) << typing.err;
  EXPECT_FALSE(curtain_->wait_for_stderr("panel:", 500ms)) << "a value being typed was applied";
  const ProcessResult enter = Hand(window).focus().keys({"Return"}).pause(0.2).perform(display_);
  ASSERT_EQ(enter.exit_code, 0) << enter.err;
  EXPECT_TRUE(curtain_->wait_for_stderr("panel: pointer.tear_radius: 8.0 -> 12.0", 5s));
  const ProcessResult r = stop();
  EXPECT_EQ(lines_with(r.err, "panel:").size(), 1u) << r.err;
  expect_cloth_untouched(state());
}

// The HUD, on: compact, translucent, in the bottom left corner, and the cloth's rows
// exactly as without it (the top rows, where a hand sweeps, above all).
TEST_F(TechnicianWindow, TheHudLeavesTheClothsTopRowsVisible) {
  ASSERT_FALSE(start({"render.hud=false"}).empty());
  std::this_thread::sleep_for(500ms);
  stop();
  const Picture plain = shot();
  ASSERT_FALSE(start({"render.hud=true"}).empty());
  std::this_thread::sleep_for(500ms);
  stop();
  const Picture hud = shot();
  ASSERT_EQ(plain.width, 640);
  ASSERT_EQ(hud.width, 640);
  auto differ = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += std::memcmp(plain.at(x, y), hud.at(x, y), 3) != 0;
    return n;
  };
  // The cloth hangs from y 25 to 305 (81 × 57 particles 5 px apart from x 120).
  EXPECT_EQ(differ(0, 0, 640, 320), 0) << "the HUD covers part of the cloth";
  EXPECT_GE(plain.count(120, 25, 521, 26, 0, 0, 0), 400) << "the cloth's top row, whole";
  EXPECT_GT(differ(0, 380, 320, 480), 3000) << "no HUD in the bottom left corner";
  EXPECT_EQ(differ(420, 320, 640, 480), 0) << "the HUD is not compact";
  // Translucent: Dear ImGui's window color (15, 15, 15) at 55 % over the white page.
  EXPECT_GT(hud.count(0, 380, 420, 480, 123, 123, 123, 8), 15000) << "the HUD's box is not translucent";
}

// A KinectV2 hand at the right edge, with the long body id KinectV2-OSC sends: its label
// in the raw-input overlay is drawn whole, inside the window, to the hand's left.
TEST_F(TechnicianWindow, TheRawInputOverlaysLabelsStayInsideTheWindow) {
  const int port = free_udp_port();
  ASSERT_FALSE(start({"render.raw_overlay=true", "render.markers=false"}, port).empty());
  // raw (0.95, -0.35) m is world (624, 400) under the default ranges.
  const std::string script = unique_path("technician", "hand.py");
  std::ofstream(script) << "import liblo, time\n"
                           "t = liblo.Address('127.0.0.1', "
                        << port
                        << ", liblo.UDP)\n"
                           "end = time.monotonic() + 1.5\n"
                           "while time.monotonic() < end:\n"
                           "    liblo.send(t, '/bodies/72057594037928243/joints/HandRight', ('f', 0.95), ('f', -0.35),"
                           " ('f', 2.0), 'Tracked')\n"
                           "    time.sleep(1 / 30)\n";
  ASSERT_EQ(run_process({"/usr/bin/python3", script}, 30s).exit_code, 0);
  stop();
  const Picture p = shot();
  ASSERT_EQ(p.width, 640);
  // The label's box: black at 2/3 over the white page, below and left of the hand.
  constexpr int kBox = 85;
  const int box = p.count(200, 395, 640, 440, kBox, kBox, kBox, 6);
  EXPECT_GT(box, 2000) << "no label near the hand";
  EXPECT_EQ(p.count(637, 380, 640, 460, kBox, kBox, kBox, 6), 0) << "the label runs to the window's edge";
  // Its text is there to read: white in the box.
  EXPECT_GT(p.count(300, 395, 637, 440, 255, 255, 255), 150);
  // A source was heard: no "no sources heard" note at the top.
  EXPECT_EQ(p.count(0, 0, 640, 22, kBox, kBox, kBox, 6), 0);
}

// The raw-input overlay, on, with nothing heard, says so at the top of the window, above
// the cloth: on with no input does not look like off.
TEST_F(TechnicianWindow, TheRawInputOverlaySaysWhenNoSourceIsHeard) {
  ASSERT_FALSE(start({"render.raw_overlay=true"}, free_udp_port()).empty());
  std::this_thread::sleep_for(500ms);
  stop();
  const Picture p = shot();
  ASSERT_EQ(p.width, 640);
  EXPECT_GT(p.count(0, 0, 640, 24, 85, 85, 85, 6), 1500) << "no note at the top";
  EXPECT_GT(p.count(0, 0, 640, 24, 255, 255, 255), 300) << "the note has no text";
  EXPECT_GE(p.count(120, 25, 521, 26, 0, 0, 0), 400) << "the note covers the cloth's top row";
}

// A machine that cannot keep up: with one substep of 1 ms a frame, every frame drops time.
// The log says so and why (the first drop at once, the rest by the end), and the state
// file has the frames' times and the reason.
TEST_F(TechnicianWindow, DroppedTimeIsExplainedInTheLogAndTheStateFile) {
  ASSERT_FALSE(start({"sim.timestep_ms=1", "sim.max_substeps=1"}).empty());
  EXPECT_TRUE(curtain_->wait_for_stderr("dropped ", 10s));
  std::this_thread::sleep_for(300ms);  // frames that drop more, for the last line
  const ProcessResult r = stop();
  const std::vector<std::string> drops = lines_with(r.err, "of sim time in ");
  ASSERT_GE(drops.size(), 2u) << "the first drop, and the rest at the end:\n" << r.err;
  EXPECT_LE(drops.size(), 3u) << "rate-limited:\n" << r.err;
  EXPECT_NE(drops[0].find("a replay of this run will not match it). The last: a "), std::string::npos) << drops[0];
  EXPECT_NE(drops[0].find("more than the 1 ms sim.max_substeps catches up"), std::string::npos) << drops[0];
  EXPECT_NE(r.err.find("window: OpenGL on "), std::string::npos) << r.err;
  const Json s = state();
  EXPECT_GT(s["dropped_time_s"].number(), 0.0);
  EXPECT_NE(s["dropped_why"].string().find("sim.max_substeps catches up"), std::string::npos);
  EXPECT_GT(s["frame_ms"]["count"].number(), 10);
  EXPECT_GT(s["frame_draw_ms"]["count"].number(), 10) << "a window draws every frame";
  EXPECT_LE(s["frame_ms"]["p50"].number(), s["frame_ms"]["max"].number());
}

}  // namespace
}  // namespace curtain::testing
