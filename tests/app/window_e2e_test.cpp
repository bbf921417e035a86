// The window as a visitor and a technician use it: a real curtain process with a real
// window on Xvfb (Mesa llvmpipe), real X mouse input from xdotool, and the state file and
// screenshot it writes when stopped. Also: no display at all and no --headless.
#include <gtest/gtest.h>

#include <csignal>
#include <thread>
#include <unistd.h>

#include "tests/support/json.hpp"
#include "tests/support/process.hpp"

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
      {"xvfb-run", "-a", "-s", "-screen 0 1280x720x24 -noreset", CURTAIN_MOUSE_DRAG_SCRIPT, curtain_bin(), state,
       shot, "--set", "osc.ports=[]", "--set", "sim.gravity_enabled=false", "--set", "render.hud=true"},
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
  std::vector<std::string> with_window = {"xvfb-run", "-a", "-s", "-screen 0 1280x720x24 -noreset", curtain_bin(),
                                          "replay"};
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

// A gallery config (render.window = "required") on a machine whose X never comes up:
// it waits render.display_wait_s, then exits 1 so systemd starts it again, instead of
// running headless for weeks.
TEST(WindowE2e, ARequiredWindowWithoutADisplayExits1AfterTheWait) {
  const auto started = std::chrono::steady_clock::now();
  const ProcessResult r = run_process({"env", "-u", "DISPLAY", "-u", "WAYLAND_DISPLAY", "-u", "SDL_VIDEODRIVER",
                                       curtain_bin(), "run", "--set", "osc.ports=[]", "--set",
                                       "render.window=\"required\"", "--set", "render.display_wait_s=1.5",
                                       "--duration", "5"},
                                      std::chrono::seconds(30));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("waiting up to 1.5 s for the display"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("exiting 1 after waiting 1.5 s"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("running headless"), std::string::npos) << r.err;
  EXPECT_GE(took, 1.5) << "it waited";
}

// The reboot case: curtain starts before X. With render.window = "required" it waits,
// and the window opens as soon as the display is there.
TEST(WindowE2e, ARequiredWindowOpensWhenTheDisplayComesUpLate) {
  int display = 90 + static_cast<int>(getpid() % 100);
  while (access(("/tmp/.X11-unix/X" + std::to_string(display)).c_str(), F_OK) == 0) ++display;
  const std::string name = ":" + std::to_string(display);
  const std::string dir = temp_dir("window-e2e-late");
  const std::string state = dir + "/state.json";
  Background curtain({"env", "-u", "WAYLAND_DISPLAY", "-u", "SDL_VIDEODRIVER", "DISPLAY=" + name, curtain_bin(), "run",
                      "--set", "osc.ports=[]", "--set", "render.window=\"required\"", "--set",
                      "render.display_wait_s=60", "--duration", "1.5", "--state-out", state});
  ASSERT_TRUE(curtain.wait_for_stderr("waiting up to 60 s for the display"));
  Background x({"Xvfb", name, "-screen", "0", "800x600x24", "-nolisten", "tcp", "-noreset"});
  const ProcessResult r = curtain.wait(std::chrono::seconds(90));
  x.stop(SIGTERM);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("the display is there: window open"), std::string::npos) << r.err;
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
                      "--set", "osc.ports=[" + std::to_string(port) + "]", "--state-out", state, "--screenshot",
                      shot, "--duration", "3"});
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
  // sender's port (README: input): five sends, five sources.
  EXPECT_EQ(s["sources"]["by_dialect"]["pointer"].number(), 5) << read_file(state);
  EXPECT_EQ(s["samples_applied"].number(), 5);
  EXPECT_GT(s["osc"]["messages"].number(), 4);
  // The screenshot falls back to the CPU picture, same size as the window would have been.
  const Png png = png_header(read_file(shot));
  ASSERT_TRUE(png.ok) << r.err;
  EXPECT_EQ(png.width, 640u);
  EXPECT_EQ(png.height, 480u);
}

}  // namespace
}  // namespace curtain::testing
