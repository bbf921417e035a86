#include "tests/support/x_display.hpp"

#include <stb_image.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

namespace curtain::testing {

namespace {

std::string socket_path(int n) { return "/tmp/.X11-unix/X" + std::to_string(n); }
std::string lock_path(int n) { return "/tmp/.X" + std::to_string(n) + "-lock"; }

// The process id an X server wrote into display n's lock file, or -1.
int lock_owner(int n) {
  std::ifstream lock(lock_path(n));
  int pid = -1;
  return lock >> pid ? pid : -1;
}

}  // namespace

int free_display_number(int from) {
  while (std::filesystem::exists(lock_path(from)) || std::filesystem::exists(socket_path(from))) ++from;
  return from;
}

std::string display_name(int n) {
  std::string name = ":";  // (not ":" + to_string: GCC 12 warns -Wrestrict on that, wrongly)
  name += std::to_string(n);
  return name;
}

OwnDisplay::OwnDisplay(const std::string& screen, bool window_manager) {
  // Two tests can find the same number free at once (the lock appears only once Xvfb
  // runs): the one whose Xvfb does not hold the lock (another server's socket is there)
  // tries the next free number, so no test ever drives, or kills, another test's server.
  int n = 300 + static_cast<int>(getpid() % 500);
  for (int attempt = 0; attempt < 20; ++attempt, ++n) {
    n = free_display_number(n);
    x_ = std::make_unique<Background>(
        std::vector<std::string>{"Xvfb", display_name(n), "-screen", "0", screen, "-nolisten", "tcp", "-noreset"});
    const std::string socket = socket_path(n);
    for (int i = 0; i < 200 && !std::filesystem::exists(socket); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    const bool socket_there = std::filesystem::exists(socket);
    up_ = socket_there && lock_owner(n) == x_->pid();
    if (up_) break;
    x_->stop(SIGTERM);
    if (!socket_there) break;  // no server came up at all: another number will not help
  }
  if (!up_) return;
  name_ = display_name(n);
  if (window_manager) {
    wm_ = std::make_unique<Background>(std::vector<std::string>{"env", "DISPLAY=" + name_, "openbox"});
    // openbox's own windows exist once it manages the screen.
    up_ = run({"xdotool", "search", "--sync", "--class", "Openbox"}, std::chrono::seconds(20)).exit_code == 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
}

OwnDisplay::~OwnDisplay() {
  if (wm_) wm_->stop(SIGTERM);
  if (x_) x_->stop(SIGTERM);
}

void OwnDisplay::kill_server() {
  if (wm_) wm_->stop(SIGKILL);
  if (x_) x_->stop(SIGKILL);
  wm_.reset();  // reaped: the destructor has nothing left to stop
  x_.reset();
}

std::vector<std::string> OwnDisplay::with_display(const std::vector<std::string>& argv) const {
  std::vector<std::string> full = {"env", "-u", "WAYLAND_DISPLAY", "-u", "SDL_VIDEODRIVER", "DISPLAY=" + name_};
  full.insert(full.end(), argv.begin(), argv.end());
  return full;
}

ProcessResult OwnDisplay::run(const std::vector<std::string>& argv, std::chrono::milliseconds timeout) const {
  return run_process(with_display(argv), timeout);
}

std::string OwnDisplay::find_window(const std::string& name) const {
  const ProcessResult found =
      run({"xdotool", "search", "--sync", "--name", "^" + name + "$"}, std::chrono::seconds(30));
  if (found.exit_code != 0) return "";
  return found.out.substr(0, found.out.find('\n'));
}

Hand& Hand::move(int x, int y) {
  lines_.push_back("mousemove --window " + window_ + " " + std::to_string(x) + " " + std::to_string(y));
  return *this;
}

Hand& Hand::pause(double seconds) {
  char line[48];
  std::snprintf(line, sizeof line, "sleep %.4f", seconds);
  lines_.emplace_back(line);
  seconds_ += seconds;
  return *this;
}

Hand& Hand::press(int button) {
  lines_.push_back("mousedown " + std::to_string(button));
  return *this;
}

Hand& Hand::release(int button) {
  lines_.push_back("mouseup " + std::to_string(button));
  return *this;
}

Hand& Hand::drag(int x0, int y0, int x1, int y1, int frames, int button) {
  move(x0, y0).pause(0.2).press(button).pause(4 * kFrameS);
  for (int i = 1; i <= frames; ++i) move(x0 + (x1 - x0) * i / frames, y0 + (y1 - y0) * i / frames).pause(kFrameS);
  return pause(6 * kFrameS).release(button).pause(0.2);
}

Hand& Hand::focus() {
  lines_.push_back("windowfocus --sync " + window_);
  return *this;
}

Hand& Hand::key_down(const std::string& key) {
  lines_.push_back("keydown " + key);
  return *this;
}

Hand& Hand::key_up(const std::string& key) {
  lines_.push_back("keyup " + key);
  return *this;
}

Hand& Hand::keys(const std::vector<std::string>& keys, double gap_s) {
  for (const std::string& key : keys) {
    lines_.push_back("key " + key);
    pause(gap_s);
  }
  return *this;
}

ProcessResult Hand::perform(const OwnDisplay& display) const {
  const std::string path = unique_path("hand", "script.xdo");
  {
    std::ofstream script(path);
    for (const std::string& line : lines_) script << line << "\n";
  }
  const auto bound = std::chrono::milliseconds(static_cast<long>((seconds_ + 30.0) * 1000.0));
  return display.run({"xdotool", path}, bound);
}

bool Picture::is(int x, int y, int r, int g, int b, int tolerance) const {
  if (x < 0 || y < 0 || x >= width || y >= height) return false;
  const unsigned char* p = at(x, y);
  return std::abs(p[0] - r) <= tolerance && std::abs(p[1] - g) <= tolerance && std::abs(p[2] - b) <= tolerance;
}

int Picture::count(int x0, int y0, int x1, int y1, int r, int g, int b, int tolerance) const {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(width, x1); ++x) n += is(x, y, r, g, b, tolerance) ? 1 : 0;
  }
  return n;
}

Picture load_picture(const std::string& png_path) {
  Picture p;
  int channels = 0;
  unsigned char* data = stbi_load(png_path.c_str(), &p.width, &p.height, &channels, 3);
  if (data == nullptr) return Picture{};
  p.rgb.assign(data, data + static_cast<std::size_t>(p.width) * static_cast<std::size_t>(p.height) * 3);
  stbi_image_free(data);
  return p;
}

}  // namespace curtain::testing
