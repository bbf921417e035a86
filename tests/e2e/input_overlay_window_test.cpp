// The raw-input overlay and the calibration screen in a real window (Xvfb + Mesa), read
// back from the screenshot: the overlay's colors where the hand is, and only when it is on.
#include <gtest/gtest.h>

#include <stb_image.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/process.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;
const std::string kPython = "/usr/bin/python3";  // python3-liblo is built for Debian's python

struct Picture {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  // Pixels within `radius` of (cx, cy) whose color is within 40 of (r, g, b) per channel.
  int count_near(int cx, int cy, int radius, int r, int g, int b) const {
    int n = 0;
    for (int y = std::max(0, cy - radius); y < std::min(height, cy + radius); ++y) {
      for (int x = std::max(0, cx - radius); x < std::min(width, cx + radius); ++x) {
        const unsigned char* p =
            &rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3];
        n += std::abs(p[0] - r) < 40 && std::abs(p[1] - g) < 40 && std::abs(p[2] - b) < 40 ? 1 : 0;
      }
    }
    return n;
  }
};

Picture load(const std::string& path) {
  Picture p;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &p.width, &p.height, &channels, 3);
  if (!data) return p;
  p.rgb.assign(data, data + static_cast<std::size_t>(p.width) * static_cast<std::size_t>(p.height) * 3);
  stbi_image_free(data);
  return p;
}

const std::vector<std::string> kXvfb = {"xvfb-run", "-a", "-s", "-screen 0 1280x720x24 -noreset"};

// A KinectV2-OSC right hand held at raw (0, 0.15) m, 2 m from the sensor, at 30 Hz for
// `seconds`, from python3-liblo. Under the default ranges it is at world (320, 240).
ProcessResult hold_hand(int port, double seconds) {
  const std::string script = temp_dir("overlay") + "/hand-" + std::to_string(getpid()) + ".py";
  std::ofstream(script)
      << "import liblo, time\n"
         "t = liblo.Address('127.0.0.1', "
      << port
      << ", liblo.UDP)\n"
         "end = time.monotonic() + "
      << seconds
      << "\n"
         "while time.monotonic() < end:\n"
         "    liblo.send(t, '/bodies/1/joints/HandRight', ('f', 0.0), ('f', 0.15), ('f', 2.0), 'Tracked')\n"
         "    time.sleep(1 / 30)\n";
  return run_process({kPython, script}, 60s);
}

Picture run_with_hand(bool overlay, const std::string& name) {
  const int port = free_udp_port();
  const std::string shot = temp_dir("overlay") + "/" + name + "-" + std::to_string(getpid()) + ".png";
  std::vector<std::string> argv = kXvfb;
  const std::vector<std::string> run = {
      curtain_bin(),  "run",
      "--duration",   "4",
      "--screenshot", shot,
      "--set",        "osc.ports=[" + std::to_string(port) + "]",
      "--set",        overlay ? "render.raw_overlay=true" : "render.raw_overlay=false",
      "--set",        "render.markers=false",
      "--set",        "mapping.kinectv2.gate=\"depth\"",
      "--set",        "mapping.kinectv2.gate_max_m=1.5",
      "--set",        "mapping.kinectv2.transform=[1.0, 0, 60, 0, 1.0, 40, 0, 0, 1]",
      "--set",        "sim.gravity_enabled=false"};
  argv.insert(argv.end(), run.begin(), run.end());
  // The transform sends raw (x, y) to world (x + 60, y + 40): the hand's raw point is at
  // (320, 240) by the ranges and its mapped point at (380.x, 40.15).
  Background curtain(argv);
  EXPECT_TRUE(curtain.wait_for_stderr("curtain running", 60s));
  EXPECT_EQ(hold_hand(port, 2.5).exit_code, 0);
  const ProcessResult r = curtain.wait(60s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return load(shot);
}

constexpr int kAmber[3] = {255, 170, 0};  // the raw point
constexpr int kRed[3] = {255, 60, 60};    // the mapped point of a sample that did nothing

TEST(InputOverlay, ShowsTheRawPointTheMappedPointAndWhyTheHandDoesNothing) {
  const Picture on = run_with_hand(true, "on");
  ASSERT_EQ(on.width, 640);
  // The raw point's square at (320, 240), the mapped point at (60, 40.15): red, because the
  // gate (1.5 m) rejects a hand 2 m away.
  EXPECT_GT(on.count_near(320, 240, 8, kAmber[0], kAmber[1], kAmber[2]), 10);
  EXPECT_GT(on.count_near(60, 40, 7, kRed[0], kRed[1], kRed[2]), 40);
  const Picture off = run_with_hand(false, "off");
  ASSERT_EQ(off.width, 640);
  EXPECT_EQ(off.count_near(320, 240, 8, kAmber[0], kAmber[1], kAmber[2]), 0);
  EXPECT_EQ(off.count_near(60, 40, 7, kRed[0], kRed[1], kRed[2]), 0);
}

TEST(CalibrateWindow, DrawsTheFirstTargetAtTheInsetCorner) {
  const std::string shot = temp_dir("overlay") + "/calibrate-" + std::to_string(getpid()) + ".png";
  std::vector<std::string> argv = kXvfb;
  const std::vector<std::string> calibrate = {
      curtain_bin(), "calibrate", "--dialect",
      "kinectv2",    "--out",     temp_dir("overlay") + "/never.toml",
      "--timeout-s", "2",         "--screenshot",
      shot,          "--set",     "osc.ports=[" + std::to_string(free_udp_port()) + "]"};
  argv.insert(argv.end(), calibrate.begin(), calibrate.end());
  const ProcessResult r = run_process(argv, 60s);
  EXPECT_EQ(r.exit_code, 1) << r.err;  // nobody held a hand: no fit
  const Picture p = load(shot);
  ASSERT_EQ(p.width, 640) << r.err;
  // Target 1 of 4 at (64, 48), magenta; target 3 at (576, 432) is still grey.
  EXPECT_GT(p.count_near(64, 48, 26, 220, 0, 140), 60);
  EXPECT_EQ(p.count_near(576, 432, 26, 220, 0, 140), 0);
  EXPECT_GT(p.count_near(576, 432, 14, 150, 150, 150), 20);
}

}  // namespace
}  // namespace curtain::testing
