// A real X display for window tests, and a person's hand on its mouse and keyboard.
// Xvfb on a free display number (with openbox when a window manager matters), curtain
// run with DISPLAY set to it, and xdotool driving the pointer at a person's pace: one
// motion event per frame (60 Hz) from a single xdotool process reading a script, so a
// drag is dozens of small moves with the button held, as a hand makes it.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "tests/support/process.hpp"

namespace curtain::testing {

// The first X display number from `from` with neither a lock file nor a socket: free
// now, though another test may take it before a server comes up (OwnDisplay checks).
int free_display_number(int from);
// ":n", as DISPLAY takes it.
std::string display_name(int n);

class OwnDisplay {
 public:
  // `screen` as Xvfb takes it ("1280x800x24"); `window_manager`: openbox on it.
  OwnDisplay(const std::string& screen, bool window_manager);
  ~OwnDisplay();
  OwnDisplay(const OwnDisplay&) = delete;
  OwnDisplay& operator=(const OwnDisplay&) = delete;
  bool up() const { return up_; }
  const std::string& name() const { return name_; }
  // The X server dies at once (SIGKILL), as a crashed or restarted X does.
  void kill_server();
  // argv run with DISPLAY set to this server, nothing else chosen for SDL.
  std::vector<std::string> with_display(const std::vector<std::string>& argv) const;
  ProcessResult run(const std::vector<std::string>& argv,
                    std::chrono::milliseconds timeout = std::chrono::seconds(60)) const;
  // The id of the first window named exactly `name`, waiting up to 30 s for it; "" if none.
  std::string find_window(const std::string& name = "curtain") const;

 private:
  std::string name_;
  std::unique_ptr<Background> x_, wm_;
  bool up_ = false;
};

// xdotool commands for one script, run by one xdotool process on the display. Positions
// are window coordinates of `window`.
class Hand {
 public:
  static constexpr double kFrameS = 1.0 / 60.0;
  explicit Hand(std::string window) : window_(std::move(window)) {}
  Hand& move(int x, int y);
  Hand& pause(double seconds);
  Hand& press(int button = 1);
  Hand& release(int button = 1);
  // Presses at (x0, y0), moves to (x1, y1) in `frames` steps one frame apart, holds a
  // few frames, releases.
  Hand& drag(int x0, int y0, int x1, int y1, int frames = 30, int button = 1);
  // Gives the window the keyboard and waits until it has it: keys go to the focused
  // window, which on a loaded machine may not yet be the one just mapped.
  Hand& focus();
  Hand& key_down(const std::string& key);
  Hand& key_up(const std::string& key);
  // Keys one by one, `gap_s` apart ("ctrl+a", "1", "Return").
  Hand& keys(const std::vector<std::string>& keys, double gap_s = 0.12);
  // Runs the script on `display` (bounded by its own length plus 30 s).
  ProcessResult perform(const OwnDisplay& display) const;

 private:
  std::string window_;
  std::vector<std::string> lines_;
  double seconds_ = 0.0;
};

// A screenshot's pixels (stb_image), RGB.
struct Picture {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const {
    return &rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3];
  }
  // Every channel within `tolerance` of (r, g, b).
  bool is(int x, int y, int r, int g, int b, int tolerance = 0) const;
  // Pixels in [x0, x1) × [y0, y1), clipped, whose color is within `tolerance` of (r, g, b).
  int count(int x0, int y0, int x1, int y1, int r, int g, int b, int tolerance = 0) const;
};
Picture load_picture(const std::string& png_path);

}  // namespace curtain::testing
