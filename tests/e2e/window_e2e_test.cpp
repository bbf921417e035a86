// The window as a visitor and a technician use it: a real curtain process with a real
// window on Xvfb (Mesa llvmpipe), real X mouse input from xdotool, and the state file and
// screenshot it writes when stopped. Also: no display at all and no --headless.
#include <gtest/gtest.h>

#include <stb_image.h>

#include <unistd.h>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "tests/support/json.hpp"
#include "tests/support/notify_socket.hpp"
#include "tests/support/process.hpp"
#include "tests/support/x_display.hpp"

namespace curtain::testing {
namespace {

struct Png {
  bool ok = false;
  unsigned width = 0, height = 0;
};

Png png_header(const std::string& bytes) {
  Png p;
  if (bytes.size() < 24 || bytes.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) != 0) return p;
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(bytes[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 3]));
  };
  p.ok = true;
  p.width = be32(16);
  p.height = be32(20);
  return p;
}

// Left drag then right drag through a window on a fresh Xvfb (mouse_drag.sh).
TEST(WindowE2e, MouseDragsMoveAndTearTheClothThroughTheSourceCounters) {
  const std::string dir = temp_dir("window-e2e");
  const std::string state = dir + "/state.json", shot = dir + "/shot.png";
  const ProcessResult r = run_process(
      {"xvfb-run", "-a", "-s", "-screen 0 1280x720x24 -noreset", CURTAIN_MOUSE_DRAG_SCRIPT, curtain_bin(), state, shot,
       "--set", "osc.ports=[]", "--set", "sim.gravity_enabled=false", "--set", "render.hud=true"},
      std::chrono::seconds(90));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err.find("running headless"), std::string::npos) << "a window was expected: " << r.err;
  const Json s = Json::parse(read_file(state));
  // Without gravity a cloth nobody touches stays exactly at rest (mean displacement 0):
  // everything here came from the mouse.
  EXPECT_GT(s["mean_displacement"].number(), 1.0);
  EXPECT_GT(s["links_torn"].number(), 0) << "the right drag tears";
  EXPECT_EQ(s["links_torn"].number(), s["links_total"].number() - s["links_alive"].number());
  // The mouse is a source like any OSC hand: seen once, two gestures (appearances), gone.
  EXPECT_EQ(s["sources"]["by_dialect"]["mouse"].number(), 1);
  EXPECT_EQ(s["sources"]["seen"].number(), 1);
  EXPECT_EQ(s["sources"]["appearances_by_dialect"]["mouse"].number(), 2);
  EXPECT_EQ(s["sources"]["active"].number(), 0);
  EXPECT_GT(s["samples_applied"].number(), 10);  // one per frame while a button is held
  EXPECT_TRUE(s["finite"].boolean());
  const Png png = png_header(read_file(shot));
  ASSERT_TRUE(png.ok) << "no screenshot at " << shot;
  EXPECT_EQ(png.width, 640u);
  EXPECT_EQ(png.height, 480u);
}

// A replay in a window runs the same runtime as a live run, paced by the recorded times,
// and ends in the same state as the headless replay: its window only shows the recording.
TEST(WindowE2e, AReplayInAWindowEndsWhereTheHeadlessReplayDoes) {
  const std::string dir = temp_dir("window-e2e");
  const std::string session = std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/armsup.osceleton.pcap";
  const std::string windowed = dir + "/replay-window.json", headless = dir + "/replay-headless.json";
  const std::string shot = dir + "/replay-window.png";
  const std::vector<std::string> common = {session, "--stop-at", "2.5", "--set", "render.hud=true"};
  std::vector<std::string> with_window = {"xvfb-run",    "-a",    "-s", "-screen 0 1280x720x24 -noreset",
                                          curtain_bin(), "replay"};
  with_window.insert(with_window.end(), common.begin(), common.end());
  with_window.insert(with_window.end(), {"--window", "--state-out", windowed, "--screenshot", shot});
  const ProcessResult w = run_process(with_window, std::chrono::seconds(90));
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_EQ(w.err.find("replaying headless"), std::string::npos) << "a window was expected: " << w.err;
  std::vector<std::string> without = {curtain_bin(), "replay"};
  without.insert(without.end(), common.begin(), common.end());
  without.insert(without.end(), {"--state-out", headless});
  const ProcessResult h = run_process(without, std::chrono::seconds(60));
  ASSERT_EQ(h.exit_code, 0) << h.err;
  const Json a = Json::parse(read_file(windowed)), b = Json::parse(read_file(headless));
  EXPECT_EQ(a["state_hash"].string(), b["state_hash"].string());
  EXPECT_GT(a["mean_displacement"].number(), 1.0) << "the recorded hands moved the cloth";
  EXPECT_GT(a["frames"].number(), 100) << "one frame per substep of 2.5 s";
  const Png png = png_header(read_file(shot));
  ASSERT_TRUE(png.ok) << "no screenshot at " << shot;
  EXPECT_EQ(png.width, 640u);
}

// The lines from the one that starts the wait to the end of `err`.
std::size_t lines_from(const std::string& err, const std::string& first) {
  const std::size_t at = err.find(first);
  if (at == std::string::npos) return 0;
  const std::size_t start = err.rfind('\n', at);
  std::size_t lines = 0;
  for (std::size_t i = start == std::string::npos ? 0 : start + 1; i < err.size(); ++i) lines += err[i] == '\n';
  return lines;
}

// A gallery config (render.window = "required") on a machine whose X never comes up:
// it waits render.display_wait_s, then exits 1 so systemd starts it again, instead of
// running headless for weeks. As a system service sees it (no XDG_RUNTIME_DIR), the wait
// is two lines of curtain's own, not a line of libwayland's per retry.
TEST(WindowE2e, ARequiredWindowWithoutADisplayExits1AfterTheWait) {
  const auto started = std::chrono::steady_clock::now();
  const ProcessResult r =
      run_process({"env", "-u", "DISPLAY", "-u", "WAYLAND_DISPLAY", "-u", "SDL_VIDEODRIVER", "-u", "XDG_RUNTIME_DIR",
                   curtain_bin(), "run", "--set", "osc.ports=[]", "--set", "render.window=\"required\"", "--set",
                   "render.display_wait_s=1.5", "--duration", "5"},
                  std::chrono::seconds(30));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("waiting up to 1.5 s for the display"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("exiting 1 after waiting 1.5 s"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("running headless"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("XDG_RUNTIME_DIR"), std::string::npos) << r.err;
  EXPECT_LE(lines_from(r.err, "waiting up to"), 3u) << r.err;
  EXPECT_GE(took, 1.5) << "it waited";
}

// The reboot case: curtain starts before X. With render.window = "required" it waits,
// and the window opens as soon as the display is there.
TEST(WindowE2e, ARequiredWindowOpensWhenTheDisplayComesUpLate) {
  // Above OwnDisplay's numbers (from 300) and xvfb-run -a's (from 99), which other tests
  // take meanwhile: this one's server comes up only later.
  const std::string name = display_name(free_display_number(900 + static_cast<int>(getpid() % 100)));
  const std::string dir = temp_dir("window-e2e-late");
  const std::string state = dir + "/state.json";
  Background curtain({"env",
                      "-u",
                      "WAYLAND_DISPLAY",
                      "-u",
                      "SDL_VIDEODRIVER",
                      "-u",
                      "XDG_RUNTIME_DIR",
                      "DISPLAY=" + name,
                      curtain_bin(),
                      "run",
                      "--set",
                      "osc.ports=[]",
                      "--set",
                      "render.window=\"required\"",
                      "--set",
                      "render.display_wait_s=60",
                      "--duration",
                      "1.5",
                      "--state-out",
                      state});
  ASSERT_TRUE(curtain.wait_for_stderr("waiting up to 60 s for the display"));
  Background x({"Xvfb", name, "-screen", "0", "800x600x24", "-nolisten", "tcp", "-noreset"});
  const ProcessResult r = curtain.wait(std::chrono::seconds(90));
  x.stop(SIGTERM);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("the display is there: window open"), std::string::npos) << r.err;
  // From "waiting" to "the display is there", both included: at most 3 lines, however
  // many times it retried.
  const std::size_t waited = lines_from(r.err, "waiting up to"), after = lines_from(r.err, "the display is there");
  EXPECT_LE(waited - after + 1, 3u) << r.err;
  EXPECT_EQ(r.err.find("XDG_RUNTIME_DIR"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("running headless"), std::string::npos) << r.err;
  EXPECT_GT(Json::parse(read_file(state))["frames"].number(), 10) << "it ran with its window";
}

TEST(WindowE2e, WindowOffIsHeadlessWithoutAWarning) {
  const ProcessResult r = run_process({"env", "-u", "DISPLAY", curtain_bin(), "run", "--set", "osc.ports=[]", "--set",
                                       "render.window=\"off\"", "--duration", "0.5"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("no window"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(" warn "), std::string::npos) << r.err;
}

TEST(WindowE2e, WithoutADisplayItSaysSoOnceAndCarriesOnHeadless) {
  const std::string dir = temp_dir("window-e2e-nodisplay");
  const std::string state = dir + "/state.json", shot = dir + "/shot.png";
  const int port = free_udp_port();
  // env -u: no X, no Wayland, no driver forced; exactly a server box with no monitor.
  Background curtain({"env", "-u", "DISPLAY", "-u", "WAYLAND_DISPLAY", "-u", "SDL_VIDEODRIVER", curtain_bin(), "run",
                      "--set", "osc.ports=[" + std::to_string(port) + "]", "--state-out", state, "--screenshot", shot,
                      "--duration", "3"});
  // OSC keeps working: a generic pointer from liblo's oscsend reaches the sim.
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  for (int i = 0; i < 5; ++i) {
    const ProcessResult send = run_process({"oscsend", "127.0.0.1", std::to_string(port), "/curtain/pointer", "sff",
                                            "7", std::to_string(0.3 + 0.05 * i), "0.3"});
    ASSERT_EQ(send.exit_code, 0) << send.err;
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
  }
  const ProcessResult r = curtain.wait(std::chrono::seconds(30));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::size_t lines = 0;
  for (std::size_t at = r.err.find("running headless"); at != std::string::npos;
       at = r.err.find("running headless", at + 1)) {
    ++lines;
  }
  EXPECT_EQ(lines, 1u) << r.err;
  const Json s = Json::parse(read_file(state));
  // Each oscsend is a new socket with its own port, and a source's identity includes the
  // sender's port (docs/architecture.md, "Sources"): five sends, five sources.
  EXPECT_EQ(s["sources"]["by_dialect"]["pointer"].number(), 5) << read_file(state);
  EXPECT_EQ(s["samples_applied"].number(), 5);
  EXPECT_GT(s["osc"]["messages"].number(), 4);
  // The screenshot falls back to the CPU picture, same size as the window would have been.
  const Png png = png_header(read_file(shot));
  ASSERT_TRUE(png.ok) << r.err;
  EXPECT_EQ(png.width, 640u);
  EXPECT_EQ(png.height, 480u);
}

// ---- Fullscreen, render.display, render.max_fps, a minimised window --------------------

struct Screenshot {
  int width = 0, height = 0;
  std::vector<unsigned char> pixels;
  const unsigned char* at(int x, int y) const {
    return &pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3];
  }
  // The cloth's black lines, not the dark grey bars (render.letterbox_color, #303030).
  bool dark(int x, int y) const {
    const unsigned char* p = at(x, y);
    return p[0] < 40 && p[1] < 40 && p[2] < 40;
  }
  bool letterbox(int x, int y) const {
    const unsigned char* p = at(x, y);
    return p[0] == 0x30 && p[1] == 0x30 && p[2] == 0x30;
  }
};

Screenshot load_screenshot(const std::string& path) {
  Screenshot image;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &image.width, &image.height, &channels, 3);
  if (data == nullptr) return Screenshot{};
  image.pixels.assign(data, data + static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
  stbi_image_free(data);
  return image;
}

// The topmost row with a dark pixel and the first and last dark pixel in it.
struct TopRow {
  int y = -1, first = -1, last = -1;
};
TopRow top_row(const Screenshot& image) {
  TopRow row;
  for (int y = 0; y < image.height && row.y < 0; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (!image.dark(x, y)) continue;
      if (row.first < 0) row.first = x;
      row.last = x;
      row.y = y;
    }
  }
  return row;
}

// `curtain run` fullscreen on a 1280 × 800 display, without gravity so the cloth hangs
// exactly where it starts: the screenshot is the display's size and shows the whole
// world (640 × 480) letterboxed in it, scaled by 800 / 480 with bars of 106 px left and
// right. The cloth's top row, world x 120 to 520 at y 25, spans 667 px from x 306, not
// the 400 px of a 640 × 480 window or a quarter of the picture.
void expect_fullscreen_fills_the_display(bool window_manager) {
  OwnDisplay display("1280x800x24", window_manager);
  ASSERT_TRUE(display.up());
  const std::string dir = temp_dir(window_manager ? "window-e2e-fs-wm" : "window-e2e-fs");
  const std::string shot = dir + "/shot.png";
  const ProcessResult r = display.run({curtain_bin(), "run", "--set", "osc.ports=[]", "--set", "render.fullscreen=true",
                                       "--set", "sim.gravity_enabled=false", "--duration", "2", "--screenshot", shot},
                                      std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("running headless"), std::string::npos) << r.err;
  const Screenshot image = load_screenshot(shot);
  ASSERT_EQ(image.width, 1280) << r.err;
  ASSERT_EQ(image.height, 800);
  const double scale = 800.0 / 480.0, left = (1280 - 1067) / 2;
  const TopRow row = top_row(image);
  EXPECT_NEAR(row.y, 25 * scale, 3.0);
  EXPECT_NEAR(row.first, left + 120 * scale, 3.0);
  EXPECT_NEAR(row.last, left + 520 * scale, 3.0);
  // The bars and the far corners are painted in render.letterbox_color (dark grey, so
  // the world box's edge shows when aiming a projector), not left as a black frame; the
  // world box's own corners are the white background.
  for (const auto& [x, y] :
       std::vector<std::pair<int, int>>{{0, 0}, {1279, 0}, {0, 799}, {1279, 799}, {50, 400}, {1230, 400}}) {
    EXPECT_TRUE(image.letterbox(x, y)) << x << "," << y;
  }
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{{110, 0}, {1169, 799}}) {
    EXPECT_EQ(image.at(x, y)[0], 255) << x << "," << y;
  }
  // The cloth reaches down to world y 305 (81 × 57 particles 5 px apart).
  int bottom = -1;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.dark(x, y)) bottom = y;
    }
  }
  EXPECT_NEAR(bottom, 305 * scale, 3.0);
}

TEST(WindowE2e, FullscreenFillsTheDisplayLetterboxedWithoutAWindowManager) {
  expect_fullscreen_fills_the_display(false);
}

TEST(WindowE2e, FullscreenFillsTheDisplayLetterboxedUnderOpenbox) { expect_fullscreen_fills_the_display(true); }

// render.display names a display that is not there: an error that lists the ones there
// are, never a silent move to display 0.
TEST(WindowE2e, AMissingDisplayIsNamedWithTheDisplaysThereAre) {
  OwnDisplay display("1280x800x24", false);
  ASSERT_TRUE(display.up());
  const ProcessResult automatic =
      display.run({curtain_bin(), "run", "--set", "osc.ports=[]", "--set", "render.display=5", "--duration", "0.5"});
  EXPECT_EQ(automatic.exit_code, 0) << automatic.err;
  const std::string listed = "render.display = 5 does not exist: there is 1 display: 0 \"";
  EXPECT_NE(automatic.err.find("no window (" + listed), std::string::npos) << automatic.err;
  EXPECT_NE(automatic.err.find("1280x800 at 0,0): running headless"), std::string::npos) << automatic.err;

  const ProcessResult required =
      display.run({curtain_bin(), "run", "--set", "osc.ports=[]", "--set", "render.display=5", "--set",
                   "render.window=\"required\"", "--set", "render.display_wait_s=0.5", "--duration", "5"});
  EXPECT_EQ(required.exit_code, 1) << required.err;
  EXPECT_NE(required.err.find("no window (" + listed), std::string::npos) << required.err;
  EXPECT_NE(required.err.find("1280x800 at 0,0) and render.window = \"required\": exiting 1"), std::string::npos)
      << required.err;
}

// render.max_fps holds with vsync off (where the loop would wake once per substep, 67
// times a second at h = 15 ms) and with vsync asked for on Xvfb, whose swap does not wait
// (hundreds of frames a second without the cap). The state file's "frames" counts the
// loop's frames; a count over the run, so a slow machine only makes it smaller.
void expect_frames_capped(const std::string& vsync, int max_fps) {
  OwnDisplay display("1280x800x24", false);
  ASSERT_TRUE(display.up());
  const std::string state = temp_dir("window-e2e-fps") + "/state-" + vsync + ".json";
  constexpr double kSeconds = 3.0;
  const ProcessResult r =
      display.run({curtain_bin(), "run", "--set", "osc.ports=[]", "--set", "sim.gravity_enabled=false", "--set",
                   "sim.sleep_after_s=0.5", "--set", "render.vsync=" + vsync, "--set",
                   "render.max_fps=" + std::to_string(max_fps), "--duration", "3", "--state-out", state});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("running headless"), std::string::npos) << r.err;
  const Json s = Json::parse(read_file(state));
  EXPECT_TRUE(s["asleep"].boolean()) << "a cloth nobody touches, without gravity, sleeps";
  EXPECT_LE(s["frames"].number(), max_fps * kSeconds * 1.1);
  EXPECT_GT(s["frames"].number(), 5) << "it ran with its window";
}

TEST(WindowE2e, MaxFpsCapsTheLoopWithVsyncOff) { expect_frames_capped("false", 20); }
TEST(WindowE2e, MaxFpsCapsTheLoopWhenVsyncDoesNotWait) { expect_frames_capped("true", 40); }

// The tests' own X servers: two started at the same moment (here from one process, so
// both first try the same display number) are two servers, each its own Xvfb's, so a
// test that kills its server never takes another test's windows with it.
TEST(WindowE2e, TwoTestDisplaysStartedAtOnceAreTwoServers) {
  std::unique_ptr<OwnDisplay> a, b;
  std::thread other([&] { b = std::make_unique<OwnDisplay>("320x240x24", false); });
  a = std::make_unique<OwnDisplay>("320x240x24", false);
  other.join();
  ASSERT_TRUE(a->up());
  ASSERT_TRUE(b->up());
  EXPECT_NE(a->name(), b->name());
  a->kill_server();
  const ProcessResult r = b->run({"xdotool", "getdisplaygeometry"}, std::chrono::seconds(10));
  EXPECT_EQ(r.exit_code, 0) << "the other server went with it: " << r.err;
  EXPECT_EQ(r.out, "320 240\n");
}

// Minimised under a window manager, the window draws nothing and the loop slows to about
// 10 frames a second, yet the sim keeps time: --stop-at 6 ends after exactly its 400
// substeps, about 6 s after the start, with no time dropped.
TEST(WindowE2e, AMinimisedWindowSlowsTheLoopButTheSimKeepsTime) {
  OwnDisplay display("1280x800x24", true);
  ASSERT_TRUE(display.up());
  const std::string state = temp_dir("window-e2e-min") + "/state.json";
  constexpr int kMaxFps = 60;
  const auto started = std::chrono::steady_clock::now();
  Background curtain(
      display.with_display({curtain_bin(), "run", "--set", "osc.ports=[]", "--set",
                            "render.max_fps=" + std::to_string(kMaxFps), "--stop-at", "6", "--state-out", state}));
  const ProcessResult found =
      display.run({"xdotool", "search", "--sync", "--name", "^curtain$"}, std::chrono::seconds(30));
  ASSERT_EQ(found.exit_code, 0) << found.err;
  const std::string window = found.out.substr(0, found.out.find('\n'));
  const ProcessResult minimised =
      display.run({"xdotool", "windowminimize", "--sync", window}, std::chrono::seconds(20));
  ASSERT_EQ(minimised.exit_code, 0) << minimised.err;
  const double shown_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const ProcessResult r = curtain.wait(std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json s = Json::parse(read_file(state));
  EXPECT_EQ(s["substeps"].number(), 400) << "--stop-at 6 at h = 15 ms";
  EXPECT_LT(s["dropped_time_s"].number(), 0.3) << "the slow loop still runs every substep";
  const double wall = s["wall_time_s"].number();
  EXPECT_LT(wall, 7.5) << "sim time kept up with the wall while minimised";
  // Shown for at most shown_s at up to kMaxFps, then at most ~13 frames a second (10, or
  // every sim.max_substeps substeps); unthrottled it would be kMaxFps all along.
  const double most = shown_s * kMaxFps * 1.1 + (wall - std::min(wall, shown_s)) * 20.0 + 10.0;
  EXPECT_LE(s["frames"].number(), most) << "shown for " << shown_s << " s of " << wall << " s";
  EXPECT_LT(s["frames"].number(), wall * kMaxFps * 0.6) << "shown for " << shown_s << " s of " << wall << " s";
}

// ---- The X server dies mid-run --------------------------------------------------------

// The status line systemd shows (systemctl status) when curtain stops: the last STATUS=
// sent before STOPPING=1; "" if none was.
std::string last_status_before_stopping(const std::vector<std::string>& sent) {
  std::string status;
  for (const std::string& m : sent) {
    if (m.find("STOPPING=1") != std::string::npos) break;
    const std::size_t at = m.find("STATUS=");
    if (at != std::string::npos) status = m.substr(at, m.find('\n', at) - at);
  }
  return status;
}

// Xvfb killed under a running window: "required" exits 1 at once (for systemd to start it
// again), "auto" says so once and carries on headless, the sim keeping time, and tells
// systemd it now runs headless; neither hangs or spins.
void expect_survives_a_killed_x_server(const std::string& window_mode) {
  OwnDisplay display("800x600x24", false);
  ASSERT_TRUE(display.up());
  NotifySocket systemd;
  ASSERT_TRUE(systemd.bound()) << systemd.path();
  const std::string state = temp_dir("window-e2e-xdies-" + window_mode) + "/state.json";
  Background curtain(display.with_display({"env", "NOTIFY_SOCKET=" + systemd.path(), curtain_bin(), "run", "--set",
                                           "osc.ports=[]", "--set", "render.window=\"" + window_mode + "\"", "--set",
                                           "log.status_s=0", "--duration", "4", "--state-out", state}));
  const ProcessResult found =
      display.run({"xdotool", "search", "--sync", "--name", "^curtain$"}, std::chrono::seconds(30));
  ASSERT_EQ(found.exit_code, 0) << found.err;
  const auto killed = std::chrono::steady_clock::now();
  display.kill_server();
  const ProcessResult r = curtain.wait(std::chrono::seconds(30));
  const double after_kill = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  ASSERT_FALSE(r.timed_out) << "hung after the X server died: " << r.err;
  EXPECT_NE(r.err.find("the display is gone"), std::string::npos) << r.err;
  if (window_mode == "required") {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_LT(after_kill, 3.0) << "a required window exits at once, not at --duration";
    return;
  }
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("running headless"), std::string::npos) << r.err;
  const std::vector<std::string> sent = systemd.take_waiting();
  EXPECT_NE(joined(sent).find("READY=1\nSTATUS=running, window up"), std::string::npos) << joined(sent);
  EXPECT_EQ(last_status_before_stopping(sent), "STATUS=running headless: the display is gone") << joined(sent);
  const Json s = Json::parse(read_file(state));
  EXPECT_LT(s["dropped_time_s"].number(), 0.5) << "the sim kept time without its window";
  EXPECT_GT(s["substeps"].number(), 200) << "4 s at h = 15 ms, the last ones headless";
}

TEST(WindowE2e, AKilledXServerEndsARequiredWindowWithExit1) { expect_survives_a_killed_x_server("required"); }
TEST(WindowE2e, AKilledXServerLeavesAnAutoWindowRunningHeadless) { expect_survives_a_killed_x_server("auto"); }

}  // namespace
}  // namespace curtain::testing
