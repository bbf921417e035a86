// Projection mapping end to end: `curtain run` with [[render.output]] tables, read back
// from the X server's own pixels (xwd of an Xvfb root window, the window's GL picture) and
// from curtain's --headless --screenshot (the CPU rasteriser, F.0.png, F.1.png, ...).
//
// SDL 2.26 on Debian 12 sees Xvfb's Xinerama screens as one display (Xvfb puts every
// screen at 0,0), so two projectors are one wide Xvfb screen split by display_rect, which
// is also what a video splitter gives a gallery machine.
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <array>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "tests/support/x_display.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;

// Every channel above 200: the white world's pixels.
bool white(const Picture& p, int x, int y) {
  const unsigned char* c = p.at(x, y);
  return c[0] > 200 && c[1] > 200 && c[2] > 200;
}
// The red channel, 0..1 (these pictures are grey).
double grey(const Picture& p, int x, int y) { return p.at(x, y)[0] / 255.0; }

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3]));
}

// An XWD dump (X11/XWDFile.h: a header of big-endian 32-bit fields, the window's name, the
// color map, then the rows) of a TrueColor screen, 32 bits per pixel.
Picture parse_xwd(const std::string& data) {
  Picture p;
  if (data.size() < 100) return p;
  const std::uint32_t header = be32(data, 0), bits_per_pixel = be32(data, 44), bytes_per_line = be32(data, 48);
  const std::uint32_t byte_order = be32(data, 28), colors = be32(data, 76);
  p.width = static_cast<int>(be32(data, 16));
  p.height = static_cast<int>(be32(data, 20));
  const std::size_t start = header + colors * 12u;
  if (bits_per_pixel != 32 || data.size() < start + static_cast<std::size_t>(bytes_per_line) * p.height) return {};
  p.rgb.resize(static_cast<std::size_t>(p.width) * static_cast<std::size_t>(p.height) * 3);
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) {
      const std::size_t o = start + static_cast<std::size_t>(y) * bytes_per_line + static_cast<std::size_t>(x) * 4;
      const auto b = [&](std::size_t k) { return static_cast<unsigned char>(data[o + k]); };
      // Masks 0xff0000, 0xff00, 0xff: in LSBFirst order the bytes are blue, green, red.
      unsigned char* q = &p.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width) + x) * 3];
      q[0] = byte_order == 0 ? b(2) : b(1);
      q[1] = byte_order == 0 ? b(1) : b(2);
      q[2] = byte_order == 0 ? b(0) : b(3);
    }
  }
  return p;
}

// A display of the test's own (x_display.hpp: Xvfb, openbox when asked, as a gallery's
// kiosk session has) whose root window the test reads back through xwd.
class Screen {
 public:
  explicit Screen(const std::string& size, bool window_manager = false) : display_(size, window_manager) {}
  bool up() const { return display_.up(); }
  std::vector<std::string> with_display(const std::vector<std::string>& argv) const {
    return display_.with_display(argv);
  }
  ProcessResult run(const std::vector<std::string>& argv) const { return display_.run(argv, 60s); }
  Picture grab() const { return parse_xwd(run({"xwd", "-root", "-silent"}).out); }
  // The root window once curtain has drawn: `ready` holds for its pixels.
  template <class Ready>
  Picture grab_when(Ready ready) const {
    Picture p;
    for (int i = 0; i < 100; ++i) {
      p = grab();
      if (p.width > 0 && ready(p)) return p;
      std::this_thread::sleep_for(100ms);
    }
    return p;
  }

 private:
  OwnDisplay display_;
};

// curtain run with `config` in a window on `screen`, ending by itself after `duration_s`
// (a test ends it sooner with SIGTERM), once it runs; nothing if it did not start.
std::unique_ptr<Background> start_window(const Screen& screen, const std::string& config,
                                         const std::string& duration_s) {
  auto curtain = std::make_unique<Background>(
      screen.with_display({curtain_bin(), "run", "--config", config, "--duration", duration_s}));
  if (!curtain->wait_for_stderr("curtain running", 30s)) return nullptr;
  return curtain;
}

// `--headless --screenshot`: the CPU rasteriser's picture of `config` after 0.2 s, in `shot`.
ProcessResult headless_shot(const std::string& config, const std::string& shot) {
  return run_process(
      {curtain_bin(), "run", "--headless", "--config", config, "--duration", "0.2", "--screenshot", shot}, 60s);
}

// Each xdotool command on `screen`, 150 ms apart (a frame or more, so curtain sees each).
void xdotool_steps(const Screen& screen, const std::vector<std::vector<std::string>>& steps) {
  for (const std::vector<std::string>& args : steps) {
    std::vector<std::string> argv = {"xdotool"};
    argv.insert(argv.end(), args.begin(), args.end());
    EXPECT_EQ(screen.run(argv).exit_code, 0);
    std::this_thread::sleep_for(150ms);
  }
}

std::string write_config(const std::string& name, const std::string& text) {
  const std::string path = temp_dir("projection") + "/" + name + ".toml";
  std::ofstream(path) << text;
  return path;
}

// A white world whose cloth is drawn white too: the picture is the world box alone.
const std::string kWhiteWorld =
    "[osc]\nports = []\n[render]\nbackground = \"#ffffff\"\nline_color = \"#ffffff\"\nmarkers = false\nvsync = "
    "false\n[sim]\ngravity_enabled = false\n";

struct Corner {
  double x, y;
};

// The white pixel of the world's picture that reaches furthest out towards `corner` (away
// from `centre`), from the few pixels around it; its distance from the corner, px.
double corner_miss(const Picture& p, Corner corner, Corner centre) {
  const double dx = corner.x - centre.x, dy = corner.y - centre.y, n = std::hypot(dx, dy);
  double best_reach = -1e9, miss = 1e9;
  for (int y = static_cast<int>(corner.y) - 6; y <= static_cast<int>(corner.y) + 6; ++y) {
    for (int x = static_cast<int>(corner.x) - 6; x <= static_cast<int>(corner.x) + 6; ++x) {
      if (x < 0 || y < 0 || x >= p.width || y >= p.height || !white(p, x, y)) continue;
      const double reach = ((x + 0.5 - centre.x) * dx + (y + 0.5 - centre.y) * dy) / n;
      if (reach <= best_reach) continue;
      best_reach = reach;
      // The distance from the corner to the pixel's square.
      const double ox = std::max({x - corner.x, 0.0, corner.x - (x + 1)});
      const double oy = std::max({y - corner.y, 0.0, corner.y - (y + 1)});
      miss = std::hypot(ox, oy);
    }
  }
  return miss;
}

void expect_corners_at(const Picture& p, const std::vector<Corner>& corners) {
  ASSERT_GT(p.width, 0);
  Corner centre{0, 0};
  for (const Corner& c : corners) centre = {centre.x + c.x / 4, centre.y + c.y / 4};
  for (const Corner& c : corners) EXPECT_LE(corner_miss(p, c, centre), 1.0) << "corner " << c.x << "," << c.y;
  EXPECT_TRUE(white(p, static_cast<int>(centre.x), static_cast<int>(centre.y)));
}

const std::vector<Corner> kPin = {{60, 40}, {590, 20}, {620, 455}, {30, 430}};
const std::string kPinOutput = "[[render.output]]\nsize = [640, 480]\ncorners = [60, 40, 590, 20, 620, 455, 30, 430]\n";

// The display named as SDL names it ("screen": Xvfb's one RandR output); with a window
// manager, the borderless window still covers the display, undecorated, from 0,0.
void expect_pinned_corners_in_the_window(bool window_manager) {
  Screen screen("640x480x24", window_manager);
  ASSERT_TRUE(screen.up());
  const std::string config = write_config("pin", kWhiteWorld + kPinOutput + "display = \"screen\"\n");
  auto curtain = start_window(screen, config, "10");
  ASSERT_TRUE(curtain) << "curtain did not start";
  const Picture p = screen.grab_when([](const Picture& q) { return white(q, 320, 240); });
  expect_corners_at(p, kPin);
  EXPECT_FALSE(white(p, 2, p.height - 3)) << "outside the pin: the projector's black";
  curtain->stop(SIGTERM);
}

TEST(Projection, ACornerPinPutsTheWorldsCornersAtThePinnedPixelsInTheWindow) {
  expect_pinned_corners_in_the_window(false);
}

TEST(Projection, ACornerPinPutsTheWorldsCornersAtThePinnedPixelsUnderOpenbox) {
  expect_pinned_corners_in_the_window(true);
}

// The mouse acts through the warp: a press at a window pixel touches the world point the
// pin draws there, so its marker ring (drawn through the pin too) is centred under the
// mouse. Without the warp's inverse it would be at the pin's image of that pixel, (292, 234).
TEST(Projection, TheMouseTouchesTheWorldPointDrawnUnderIt) {
  Screen screen("640x480x24");
  ASSERT_TRUE(screen.up());
  std::string world = kWhiteWorld;
  world.replace(world.find("markers = false"), 15, "markers = true");
  auto curtain = start_window(screen, write_config("mouse", world + kPinOutput), "10");
  ASSERT_TRUE(curtain) << "curtain did not start";
  ASSERT_GT(screen.grab_when([](const Picture& q) { return white(q, 320, 240); }).width, 0);
  EXPECT_EQ(screen.run({"xdotool", "mousemove", "300", "250", "mousedown", "1"}).exit_code, 0);
  // The ring (blue, anti-aliased into the white) weighted by how far its red is from white's.
  auto ring_centre = [](const Picture& q) {
    double weight = 0, sx = 0, sy = 0;
    int blue = 0;
    for (int y = 150; y < 350; ++y) {
      for (int x = 200; x < 440; ++x) {
        const unsigned char* c = q.at(x, y);
        if (c[2] < c[0] + 40) continue;  // not bluish: the white world
        const double w = (255.0 - c[0]) / 255.0;
        weight += w;
        sx += w * (x + 0.5);
        sy += w * (y + 0.5);
        blue += c[0] < 120;
      }
    }
    return blue > 20 ? std::optional<Corner>(Corner{sx / weight, sy / weight}) : std::nullopt;
  };
  const Picture p = screen.grab_when([&](const Picture& q) { return ring_centre(q).has_value(); });
  EXPECT_EQ(screen.run({"xdotool", "mouseup", "1"}).exit_code, 0);
  curtain->stop(SIGTERM);
  const std::optional<Corner> centre = ring_centre(p);
  ASSERT_TRUE(centre.has_value()) << "no influence marker";
  EXPECT_NEAR(centre->x, 300.0, 1.5);
  EXPECT_NEAR(centre->y, 250.0, 1.5);
}

TEST(Projection, ACornerPinPutsTheWorldsCornersAtThePinnedPixelsHeadless) {
  const std::string shot = temp_dir("projection") + "/pin-headless.png";
  const ProcessResult r = headless_shot(write_config("pin-headless", kWhiteWorld + kPinOutput), shot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Picture p = load_picture(shot);
  ASSERT_EQ(p.width, 640);
  expect_corners_at(p, kPin);
}

// The pinned top row (world y 25, x 120 to 520; 5 particles 100 px apart, so few links
// hang from it) under a strong perspective pin, in the window: per output column, the
// darkness-weighted centre of the row's few pixels, away from the links hanging from it,
// lies on one straight line, the pin's image of the row.
TEST(Projection, ThePinnedTopRowStaysStraightUnderAPerspectiveWarp) {
  Screen screen("640x480x24");
  ASSERT_TRUE(screen.up());
  const std::string config =
      "[osc]\nports = []\n[render]\nmarkers = false\nvsync = false\n[sim]\ngravity_enabled = false\n"
      "[cloth]\ncolumns = 5\nrows = 2\nspacing = 100\n[tear]\ndistance = 1000\n[[render.output]]\nsize = [640, "
      "480]\ncorners = [80, 90, 600, 10, 630, 470, 10, 400]\n";
  auto curtain = start_window(screen, write_config("row", config), "10");
  ASSERT_TRUE(curtain) << "curtain did not start";
  const Picture p = screen.grab_when([](const Picture& q) { return white(q, 320, 300); });
  ASSERT_GT(p.width, 0);
  curtain->stop(SIGTERM);
  // The row's ends through the pin (the world is 640 x 480, the pin maps it whole).
  auto pin = [](double u, double v) {
    const double x0 = 80, y0 = 90, x1 = 600, y1 = 10, x2 = 630, y2 = 470, x3 = 10, y3 = 400;
    const double dx1 = x1 - x2, dx2 = x3 - x2, dx3 = x0 - x1 + x2 - x3, dy1 = y1 - y2, dy2 = y3 - y2,
                 dy3 = y0 - y1 + y2 - y3;
    const double den = dx1 * dy2 - dx2 * dy1, g = (dx3 * dy2 - dx2 * dy3) / den, h = (dx1 * dy3 - dx3 * dy1) / den;
    const double w = g * u + h * v + 1;
    return Corner{((x1 - x0 + g * x1) * u + (x3 - x0 + h * x3) * v + x0) / w,
                  ((y1 - y0 + g * y1) * u + (y3 - y0 + h * y3) * v + y0) / w};
  };
  const Corner a = pin(120.0 / 640, 25.5 / 480), b = pin(520.0 / 640, 25.5 / 480);
  auto expected_y = [&](int x) { return a.y + (b.y - a.y) * (x + 0.5 - a.x) / (b.x - a.x); };
  // Where a link goes down from the row (and 4 px either side), the row is not measured.
  std::vector<bool> hanging(static_cast<std::size_t>(p.width), false);
  for (int x = 0; x < p.width; ++x) {
    for (int y = static_cast<int>(expected_y(x) + 3.0); y <= static_cast<int>(expected_y(x)) + 8; ++y) {
      if (y >= 0 && y < p.height && 1.0 - grey(p, x, y) > 0.2) {
        for (int k = std::max(0, x - 4); k <= std::min(p.width - 1, x + 4); ++k)
          hanging[static_cast<std::size_t>(k)] = true;
      }
    }
  }
  std::vector<std::pair<double, double>> centres;  // x, y
  for (int x = static_cast<int>(a.x) + 4; x < static_cast<int>(b.x) - 4; ++x) {
    if (hanging[static_cast<std::size_t>(x)]) continue;
    const double expected = expected_y(x);
    double weight = 0, sum = 0;
    for (int y = static_cast<int>(expected) - 3; y <= static_cast<int>(expected + 2.5); ++y) {
      const double dark = 1.0 - grey(p, x, y);
      weight += dark;
      sum += dark * (y + 0.5);
    }
    if (weight > 0.5) centres.push_back({x + 0.5, sum / weight});
  }
  ASSERT_GT(centres.size(), 100u);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : centres) {
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double n = static_cast<double>(centres.size());
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), offset = (sy - slope * sx) / n;
  double worst = 0, worst_expected = 0;
  for (const auto& [x, y] : centres) {
    worst = std::max(worst, std::fabs(y - (slope * x + offset)));
    worst_expected = std::max(worst_expected, std::fabs(y - (a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x))));
  }
  EXPECT_LE(worst, 0.5) << "the row bends";
  EXPECT_LE(worst_expected, 1.0) << "the row is not where the pin puts it";
}

// Two outputs side by side on one 800 x 480 screen, showing world x 0..400 and 240..640:
// across the 160 px overlap each fades (gamma 2.2, exponent 2, luminance 0.5 per edge), and
// the two outputs' light, each pixel linearised with the gamma, adds up to 1.
const std::string kTwoOutputs =
    "[[render.output]]\ndisplay_rect = [0, 0, 400, 480]\nsize = [400, 480]\nworld_rect = [0, 0, 400, 480]\n"
    "[[render.output]]\ndisplay_rect = [400, 0, 400, 480]\nsize = [400, 480]\nworld_rect = [240, 0, 400, 480]\n";

void expect_blend_adds_up(const Picture& left, const Picture& right) {
  ASSERT_EQ(left.width, 400);
  ASSERT_EQ(right.width, 400);
  double worst = 0;
  for (int x = 240; x < 400; ++x) {
    for (int y : {100, 240, 380}) {
      const double sum = std::pow(grey(left, x, y), 2.2) + std::pow(grey(right, x - 240, y), 2.2);
      worst = std::max(worst, std::fabs(sum - 1.0));
    }
  }
  EXPECT_LE(worst, 0.03);
  // Outside the overlap each is at full white; at its middle each gives half the light.
  EXPECT_TRUE(white(left, 100, 240));
  EXPECT_TRUE(white(right, 300, 240));
  EXPECT_NEAR(std::pow(grey(left, 320, 240), 2.2), 0.5, 0.03);
}

Picture crop(const Picture& p, int left, int width) {
  Picture out;
  out.width = width;
  out.height = p.height;
  for (int y = 0; y < p.height; ++y) {
    out.rgb.insert(out.rgb.end(), p.at(left, y), p.at(left, y) + static_cast<std::size_t>(width) * 3);
  }
  return out;
}

TEST(Projection, AcrossAnOverlapTheTwoOutputsLightAddsUpInTheWindow) {
  Screen screen("800x480x24");
  ASSERT_TRUE(screen.up());
  auto curtain = start_window(screen, write_config("blend", kWhiteWorld + kTwoOutputs), "10");
  ASSERT_TRUE(curtain) << "curtain did not start";
  const Picture p = screen.grab_when([](const Picture& q) { return white(q, 100, 240) && white(q, 700, 240); });
  curtain->stop(SIGTERM);
  ASSERT_EQ(p.width, 800);
  expect_blend_adds_up(crop(p, 0, 400), crop(p, 400, 400));
}

TEST(Projection, AcrossAnOverlapTheTwoOutputsLightAddsUpHeadless) {
  const std::string shot = temp_dir("projection") + "/blend.png";
  const ProcessResult r = headless_shot(write_config("blend-headless", kWhiteWorld + kTwoOutputs), shot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(shot)) << "two outputs write shot.0.png and shot.1.png";
  expect_blend_adds_up(load_picture(temp_dir("projection") + "/blend.0.png"),
                       load_picture(temp_dir("projection") + "/blend.1.png"));
}

// A projector's color matched per channel: white through gain [1, 0.5, 0.25] and black
// lift [0, 0, 0.2] is (1, 0.5, 0.2 + 0.8 * 0.25) = (255, 128, 102), in the window (GL) and
// the CPU rasteriser alike.
TEST(Projection, GainAndBlackLiftPerChannelColorTheOutput) {
  const std::string config = write_config(
      "color", kWhiteWorld + "[[render.output]]\nsize = [640, 480]\ngain = [1, 0.5, 0.25]\nblack_lift = [0, 0, 0.2]\n");
  auto expect_color = [](const Picture& p, const char* where) {
    ASSERT_GT(p.width, 0) << where;
    const unsigned char* c = p.at(320, 240);
    EXPECT_NEAR(c[0], 255, 1) << where;
    EXPECT_NEAR(c[1], 128, 1) << where;
    EXPECT_NEAR(c[2], 102, 1) << where;
  };
  const std::string shot = temp_dir("projection") + "/color.png";
  const ProcessResult r = headless_shot(config, shot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_color(load_picture(shot), "headless");
  Screen screen("640x480x24");
  ASSERT_TRUE(screen.up());
  auto curtain = start_window(screen, config, "10");
  ASSERT_TRUE(curtain) << "curtain did not start";
  expect_color(screen.grab_when([](const Picture& q) { return q.at(320, 240)[0] > 200; }), "window");
  curtain->stop(SIGTERM);
}

// A backdrop of black stripes every 16 px (2 px wide, from x = 0) and the cloth shrunk to
// one white cell, so the picture is the backdrop alone.
std::string stripes_config(const std::string& grid) {
  const std::string backdrop = temp_dir("projection") + "/stripes.png";
  std::vector<unsigned char> rgb(640 * 480 * 3, 255);
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      if (x % 16 < 2 || y % 16 < 2) std::fill_n(&rgb[(static_cast<std::size_t>(y) * 640 + x) * 3], 3, 0);
    }
  }
  stbi_write_png(backdrop.c_str(), 640, 480, 3, rgb.data(), 640 * 3);
  std::string config = kWhiteWorld;
  config.insert(config.find("[render]\n") + 9, "backdrop = \"" + backdrop + "\"\n");
  return config +
         "[cloth]\ncolumns = 2\nrows = 2\nspacing = 1\n[tear]\ndistance = 2\n"
         "[[render.output]]\nsize = [640, 480]\ngrid_size = [5, 5]\n" +
         grid;
}

// Grid point (1, 1) of a 5 x 5 grid sits at output (160, 120); moved 20 px right, the
// stripe under it moves 20 px, and outside its four cells (x 0..320, y 0..240) no pixel
// changes. `screen`: the window's --screenshot on that X server; none: --headless.
void expect_grid_point_moves_only_its_cells(const Screen* screen, const std::string& tag) {
  const std::string dir = temp_dir("projection");
  auto shot = [&](const std::string& name, const std::string& grid) {
    const std::string png = dir + "/" + tag + name + ".png";
    std::vector<std::string> argv = {
        curtain_bin(), "run", "--config",     write_config(tag + name, stripes_config(grid)),
        "--duration",  "0.2", "--screenshot", png};
    if (screen == nullptr) argv.insert(argv.begin() + 2, "--headless");
    if (screen != nullptr) argv.insert(argv.end(), {"--set", "render.window=\"required\""});  // GL, not the CPU
    const ProcessResult r = screen != nullptr ? screen->run(argv) : run_process(argv, 60s);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return load_picture(png);
  };
  std::string moved = "grid = [";
  for (int k = 0; k < 25; ++k) moved += std::string(k ? ", " : "") + (k == 6 ? "20, 0" : "0, 0");
  moved += "]\n";
  const Picture before = shot("grid-before", ""), after = shot("grid-after", moved);
  ASSERT_EQ(before.width, 640);
  ASSERT_EQ(after.width, 640);
  auto stripe_centre = [](const Picture& p, int from, int to, int y) {
    double weight = 0, sum = 0;
    for (int x = from; x < to; ++x) {
      weight += 1.0 - grey(p, x, y);
      sum += (1.0 - grey(p, x, y)) * (x + 0.5);
    }
    return sum / weight;
  };
  // Row 121: between the horizontal stripes at 112 and 128.
  const double was = stripe_centre(before, 152, 170, 121), now = stripe_centre(after, 172, 190, 121);
  EXPECT_NEAR(was, 161.0, 0.25);
  EXPECT_NEAR(now - was, 20.0, 0.5);
  int changed_outside = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      if (x < 321 && y < 241) continue;
      for (int k = 0; k < 3; ++k) changed_outside += std::abs(before.at(x, y)[k] - after.at(x, y)[k]) > 1;
    }
  }
  EXPECT_EQ(changed_outside, 0);
}

TEST(Projection, AGridPointMoved20PxMovesThePictureUnderItAndNothingOutsideItsCells) {
  expect_grid_point_moves_only_its_cells(nullptr, "headless-");
}

TEST(Projection, AGridPointMoved20PxMovesThePictureUnderItAndNothingOutsideItsCellsInTheWindow) {
  Screen screen("640x480x24");
  ASSERT_TRUE(screen.up());
  expect_grid_point_moves_only_its_cells(&screen, "window-");
}

// How many pixels within `reach` of (cx, cy) have color `rgb` (each channel within 40).
int color_near(const Picture& p, int cx, int cy, int reach, std::array<int, 3> rgb) {
  int n = 0;
  for (int y = cy - reach; y <= cy + reach; ++y) {
    for (int x = cx - reach; x <= cx + reach; ++x) {
      if (x < 0 || y < 0 || x >= p.width || y >= p.height) continue;
      const unsigned char* q = p.at(x, y);
      n += std::abs(q[0] - rgb[0]) < 40 && std::abs(q[1] - rgb[1]) < 40 && std::abs(q[2] - rgb[2]) < 40;
    }
  }
  return n;
}

// Warp mode's test pattern (cyan, #00d9ff) within 2 px of (x, y).
bool test_pattern_at(const Picture& p, int x, int y) {
  return p.width > 0 && color_near(p, x, y, 2, {0, 217, 255}) > 0;
}

// Warp mode: 'w' over the output, a real X drag from near the top-left corner's handle
// to (43, 33) (the press at (3, 3) holds the handle 3 px off, so the corner goes to
// (40, 30)), a nudge right (1 px) and one down with Shift (10 px), then 's' writes the
// pin into the config file, and the X server's pixels show the world's corner there.
TEST(Projection, WarpModeDragsACornerWithTheMouseAndSSavesIt) {
  Screen screen("640x480x24");
  ASSERT_TRUE(screen.up());
  const std::string config =
      write_config("warp-mode", "# aimed on site\n" + kWhiteWorld + "\n[[render.output]]\nsize = [640, 480]\n");
  auto curtain = start_window(screen, config, "20");
  ASSERT_TRUE(curtain) << "curtain did not start";
  ASSERT_GT(screen.grab_when([](const Picture& q) { return white(q, 320, 240); }).width, 0);
  auto x = [&](const std::vector<std::string>& args) { xdotool_steps(screen, {args}); };
  x({"mousemove", "3", "3"});
  x({"key", "w"});
  // While aiming: the test pattern (the world box's tenths, cyan) and the corners' handles.
  const Picture aiming = screen.grab_when([](const Picture& q) { return test_pattern_at(q, 320, 100); });
  EXPECT_TRUE(test_pattern_at(aiming, 320, 100) && test_pattern_at(aiming, 100, 240));
  EXPECT_FALSE(test_pattern_at(aiming, 350, 120)) << "between the pattern's lines";
  EXPECT_GT(color_near(aiming, 634, 474, 6, {255, 60, 200}), 0) << "the bottom-right corner's handle";
  x({"mousedown", "1"});
  for (const auto& [mx, my] : std::vector<std::pair<int, int>>{{13, 10}, {25, 20}, {43, 33}}) {
    x({"mousemove", std::to_string(mx), std::to_string(my)});
  }
  x({"mouseup", "1"});
  x({"key", "Right"});
  x({"key", "shift+Down"});
  x({"key", "s"});
  EXPECT_TRUE(curtain->wait_for_stderr("config saved to " + config, 20s));
  x({"key", "w"});  // out of warp mode: no test pattern over the picture
  const Picture p = screen.grab_when([](const Picture& q) { return !white(q, 20, 20) && white(q, 320, 240); });
  const ProcessResult r = curtain->stop(SIGTERM);
  const std::string saved = read_file(config);
  EXPECT_NE(saved.find("# aimed on site\n"), std::string::npos) << saved;
  EXPECT_NE(saved.find("[[render.output]]\nsize = [640, 480]\ncorners = [41.0, 40.0, 640.0, 0.0, 640.0, 480.0, 0.0, "
                       "480.0]\n"),
            std::string::npos)
      << saved << r.err;
  expect_corners_at(p, {{41, 40}, {640, 0}, {640, 480}, {0, 480}});
  EXPECT_FALSE(test_pattern_at(p, 320, 100)) << "warp mode left: no test pattern";
}

// The numbers of `key = [...]` in a TOML text, from `from` on.
std::vector<double> numbers_of(const std::string& text, const std::string& key, std::size_t from = 0) {
  std::vector<double> out;
  const std::size_t at = text.find("\n" + key + " = [", from);
  if (at == std::string::npos) return out;
  std::istringstream list(text.substr(at + key.size() + 5, text.find(']', at) - at - key.size() - 5));
  for (std::string item; std::getline(list, item, ',');) out.push_back(std::stod(item));
  return out;
}

// A grid point's handle: the centre of a 3 x 3 grid, at output (320, 240), dragged 20 px
// right with the mouse and nudged 1 px down: `s` saves its offset and no other point's.
TEST(Projection, WarpModeDragsAGridPointAndSSavesTheGrid) {
  Screen screen("640x480x24");
  ASSERT_TRUE(screen.up());
  const std::string config =
      write_config("warp-grid", kWhiteWorld + "\n[[render.output]]\nsize = [640, 480]\ngrid_size = [3, 3]\n");
  auto curtain = start_window(screen, config, "20");
  ASSERT_TRUE(curtain) << "curtain did not start";
  ASSERT_GT(screen.grab_when([](const Picture& q) { return white(q, 320, 240); }).width, 0);
  xdotool_steps(screen, {{"mousemove", "321", "241"},
                         {"key", "w"},
                         {"mousedown", "1"},
                         {"mousemove", "330", "241"},
                         {"mousemove", "341", "241"},
                         {"mouseup", "1"},
                         {"key", "Down"},
                         {"key", "s"}});
  EXPECT_TRUE(curtain->wait_for_stderr("config saved to " + config, 20s));
  const ProcessResult r = curtain->stop(SIGTERM);
  const std::vector<double> grid = numbers_of(read_file(config), "grid");
  ASSERT_EQ(grid.size(), 18u) << read_file(config) << r.err;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const double expected = k == 8 ? 20.0 : (k == 9 ? 1.0 : 0.0);  // point (1, 1): x, y
    EXPECT_NEAR(grid[k], expected, 1e-6) << "grid[" << k << "]";
  }
  EXPECT_TRUE(numbers_of(read_file(config), "corners").empty()) << "a grid point moves no corner";
}

// The same keys on the second of two outputs (the right half of an 800 x 480 screen): 'w'
// over it aims it, its top-left handle (screen (400, 0)) dragged to (430, 20) and nudged
// 10 px right, and 's' writes the corners into the second [[render.output]] table.
TEST(Projection, WarpModeAimsTheOutputUnderTheMouseAndSavesItsOwnTable) {
  Screen screen("800x480x24");
  ASSERT_TRUE(screen.up());
  const std::string config = write_config("warp-mode-two", kWhiteWorld + kTwoOutputs);
  auto curtain = start_window(screen, config, "20");
  ASSERT_TRUE(curtain) << "curtain did not start";
  ASSERT_GT(screen.grab_when([](const Picture& q) { return white(q, 700, 240); }).width, 0);
  xdotool_steps(screen, {{"mousemove", "600", "240"},
                         {"key", "w"},
                         {"mousemove", "402", "2"},
                         {"mousedown", "1"},
                         {"mousemove", "415", "10"},
                         {"mousemove", "432", "22"},
                         {"mouseup", "1"},
                         {"key", "shift+Right"},
                         {"key", "s"}});
  EXPECT_TRUE(curtain->wait_for_stderr("config saved to " + config, 20s));
  const ProcessResult r = curtain->stop(SIGTERM);
  const std::string saved = read_file(config);
  const std::size_t second = saved.rfind("[[render.output]]");
  ASSERT_NE(second, std::string::npos) << saved;
  EXPECT_NE(saved.find("corners = [40.0, 20.0, 400.0, 0.0, 400.0, 480.0, 0.0, 480.0]", second), std::string::npos)
      << saved << r.err;
  EXPECT_EQ(saved.substr(0, second).find("corners"), std::string::npos) << "the first output is untouched";
  EXPECT_NE(r.err.find("render.output.1.corners: [] -> [30.0, 20.0,"), std::string::npos) << r.err;
}

// calibrate's targets are drawn through the warp: target 1 (world (64, 48), 10 % in from
// the top-left) is where the pin puts that world point, not at (64, 48) of the output.
TEST(Projection, CalibratesTargetsLandWhereTheWarpPutsThem) {
  Screen screen("640x480x24");
  ASSERT_TRUE(screen.up());
  const std::string shot = temp_dir("projection") + "/calibrate.png";
  const std::string config =
      write_config("calibrate", "[osc]\nports = [" + std::to_string(free_udp_port()) +
                                    "]\n[[render.output]]\nsize = [640, 480]\ncorners = [200, 150, 600, 100, 620, "
                                    "460, 180, 440]\n");
  const ProcessResult r =
      screen.run({curtain_bin(), "calibrate", "--dialect", "kinectv2", "--config", config, "--out",
                  temp_dir("projection") + "/never.toml", "--timeout-s", "2", "--screenshot", shot});
  EXPECT_EQ(r.exit_code, 1) << r.err;  // nobody held a hand: no fit
  const Picture p = load_picture(shot);
  ASSERT_EQ(p.width, 640) << r.err;
  auto magenta_near = [&](double cx, double cy, int reach) {
    int n = 0;
    for (int y = static_cast<int>(cy) - reach; y <= static_cast<int>(cy) + reach; ++y) {
      for (int x = static_cast<int>(cx) - reach; x <= static_cast<int>(cx) + reach; ++x) {
        if (x < 0 || y < 0 || x >= p.width || y >= p.height) continue;
        const unsigned char* q = p.at(x, y);
        n += std::abs(q[0] - 220) < 40 && q[1] < 60 && std::abs(q[2] - 140) < 40;
      }
    }
    return n;
  };
  // The pin of (0.1, 0.1) (Heckbert's square-to-quad map, as warp.cpp computes it).
  const double x0 = 200, y0 = 150, x1 = 600, y1 = 100, x2 = 620, y2 = 460, x3 = 180, y3 = 440;
  const double dx1 = x1 - x2, dx2 = x3 - x2, dx3 = x0 - x1 + x2 - x3, dy1 = y1 - y2, dy2 = y3 - y2,
               dy3 = y0 - y1 + y2 - y3;
  const double den = dx1 * dy2 - dx2 * dy1, g = (dx3 * dy2 - dx2 * dy3) / den, h = (dx1 * dy3 - dx3 * dy1) / den;
  const double u = 0.1, v = 0.1, w = g * u + h * v + 1;
  const double tx = ((x1 - x0 + g * x1) * u + (x3 - x0 + h * x3) * v + x0) / w;
  const double ty = ((y1 - y0 + g * y1) * u + (y3 - y0 + h * y3) * v + y0) / w;
  EXPECT_GT(magenta_near(tx, ty, 26), 60) << tx << "," << ty;
  EXPECT_EQ(magenta_near(64, 48, 26), 0);
}

// What a reload asks of the outputs that the window cannot do is told in the log, once,
// and the outputs stay: a display that is not there, then no table at all.
TEST(Projection, AReloadedTableTheWindowCannotShowIsToldAndTheOutputsStay) {
  Screen screen("640x480x24");
  ASSERT_TRUE(screen.up());
  const std::string table = "[[render.output]]\nsize = [640, 480]\n";
  const std::string config = write_config("reload", kWhiteWorld + table);
  auto curtain = start_window(screen, config, "20");
  ASSERT_TRUE(curtain) << "curtain did not start";
  std::ofstream(config) << kWhiteWorld + table + "display = 3\n";
  EXPECT_TRUE(
      curtain->wait_for_stderr("render.output.0.display = 3 is not a display here; the displays are: 0 "
                               "\"screen\" 640x480 at 0,0; the outputs stay as they were",
                               10s));
  std::ofstream(config) << kWhiteWorld;
  EXPECT_TRUE(curtain->wait_for_stderr(
      "render.output: the last [[render.output]] table was removed; the outputs stay until the next start", 10s));
  const ProcessResult r = curtain->stop(SIGTERM);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// Without tables: 'w' says what warp mode needs, and a table added by a reload waits for
// the next start, each said in the log.
TEST(Projection, WithoutTablesWarpModeAndAnAddedTableAreToldInTheLog) {
  Screen screen("640x480x24");
  ASSERT_TRUE(screen.up());
  const std::string config = write_config("no-table", kWhiteWorld);
  auto curtain = start_window(screen, config, "20");
  ASSERT_TRUE(curtain) << "curtain did not start";
  ASSERT_GT(screen.grab_when([](const Picture& q) { return white(q, 320, 240); }).width, 0);
  EXPECT_EQ(screen.run({"xdotool", "mousemove", "320", "240", "key", "w"}).exit_code, 0);
  EXPECT_TRUE(curtain->wait_for_stderr("warp mode ('w') aims [[render.output]] tables and this run has none", 10s));
  std::ofstream(config) << kWhiteWorld + "[[render.output]]\n";
  EXPECT_TRUE(curtain->wait_for_stderr(
      "render.output: [[render.output]] tables take effect at the next start; this run keeps its letterboxed window",
      10s));
  const ProcessResult r = curtain->stop(SIGTERM);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(Projection, BadWarpsAreConfigErrorsAtTheirKey) {
  const std::string folded = write_config("folded", "[[render.output]]\ncorners = [0, 0, 640, 480, 640, 0, 0, 480]\n");
  const ProcessResult r = run_process({curtain_bin(), "check-config", folded}, 30s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(folded + ":2:11: render.output.0.corners: the corner pin folds over"), std::string::npos)
      << r.err;
  const std::string outside = write_config(
      "outside", "[[render.output]]\nsize = [640, 480]\ngrid_size = [2, 2]\ngrid = [0, 0, 0, 0, 0, 25, 0, 0]\n");
  const ProcessResult o = run_process({curtain_bin(), "check-config", outside}, 30s);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find(outside + ":4:8: render.output.0.grid: grid point (0, 1) lands at (0, 505), outside the "
                                 "output"),
            std::string::npos)
      << o.err;
  const std::string overlap = write_config("overlap", "[[render.output]]\n[[render.output]]\ndisplay = 0\n");
  const ProcessResult v = run_process({curtain_bin(), "check-config", overlap}, 30s);
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_NE(v.err.find(overlap + ":3:11: render.output.1.display_rect: overlaps render.output.0"), std::string::npos)
      << v.err;
}

}  // namespace
}  // namespace curtain::testing
