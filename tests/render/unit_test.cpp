// The window's pure parts, no display needed: framing, colors, TOML text, key mapping,
// the mouse gesture, the ClothView → segments step both renderers share, the mouse through
// an output's warp, the raw-input overlay through it (ImGui's draw lists, no GL), an
// output's part of the backdrop, and writing a PNG.
#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <tuple>
#include <utility>

#include "framing.hpp"
#include "key_trickle.hpp"
#include "link_segments.hpp"
#include "output_raster.hpp"
#include "outputs.hpp"
#include "overlays.hpp"
#include "platform.hpp"
#include "style.hpp"
#include "tests/render/render_test_support.hpp"

namespace curtain::render {
namespace {

TEST(Letterbox, SameAspectFillsTheFramebuffer) {
  const Letterbox box = Letterbox::fit(640.0f, 480.0f, 640, 480);
  EXPECT_EQ(box.left, 0);
  EXPECT_EQ(box.top, 0);
  EXPECT_EQ(box.width, 640);
  EXPECT_EQ(box.height, 480);
  EXPECT_FLOAT_EQ(box.to_pixel_x(100.0f), 100.0f);
}

TEST(Letterbox, WiderWindowGetsBarsLeftAndRight) {
  const Letterbox box = Letterbox::fit(640.0f, 480.0f, 800, 480);
  EXPECT_EQ(box.left, 80);
  EXPECT_EQ(box.top, 0);
  EXPECT_EQ(box.width, 640);
  EXPECT_EQ(box.height, 480);
}

TEST(Letterbox, TallerWindowGetsBarsTopAndBottomAndScales) {
  const Letterbox box = Letterbox::fit(1280.0f, 480.0f, 800, 480);  // scale 0.625
  EXPECT_EQ(box.left, 0);
  EXPECT_EQ(box.top, 90);
  EXPECT_EQ(box.width, 800);
  EXPECT_EQ(box.height, 300);
  const WorldPoint centre = box.to_world(400.0f, 240.0f);
  EXPECT_FLOAT_EQ(centre.x, 640.0f);
  EXPECT_FLOAT_EQ(centre.y, 240.0f);
}

TEST(Letterbox, ToWorldInvertsToPixel) {
  const Letterbox box = Letterbox::fit(1300.0f, 1400.0f, 1280, 720);
  for (const float x : {0.0f, 1.0f, 650.0f, 1299.0f}) {
    const WorldPoint back = box.to_world(box.to_pixel_x(x), box.to_pixel_y(x));
    EXPECT_NEAR(back.x, x, 1e-3f);
    EXPECT_NEAR(back.y, x, 1e-3f);
  }
}

TEST(Letterbox, MinimisedWindowIsEmptyAndHarmless) {
  const Letterbox box = Letterbox::fit(640.0f, 480.0f, 0, 0);
  EXPECT_TRUE(box.empty());
  const WorldPoint p = box.to_world(10.0f, 10.0f);
  EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
}

// A world of no size (or a negative one) is framed as 1 px; a box never shrinks below a
// pixel nor grows past the framebuffer; one side of the framebuffer missing is minimised.
TEST(Letterbox, ADegenerateWorldOrFramebufferStillFramesWholePixels) {
  const Letterbox zero = Letterbox::fit(0.0f, -5.0f, 300, 200);
  EXPECT_EQ(std::pair(zero.world_width, zero.world_height), std::pair(1.0f, 1.0f));
  EXPECT_EQ(std::tuple(zero.left, zero.top, zero.width, zero.height), std::tuple(50, 0, 200, 200));
  const Letterbox sliver = Letterbox::fit(10000.0f, 1.0f, 300, 200);  // 0.03 px tall: 1
  EXPECT_EQ(std::tuple(sliver.left, sliver.top, sliver.width, sliver.height), std::tuple(0, 99, 300, 1));
  const Letterbox column = Letterbox::fit(1.0f, 10000.0f, 300, 200);
  EXPECT_EQ(std::tuple(column.left, column.top, column.width, column.height), std::tuple(149, 0, 1, 200));
  EXPECT_TRUE(Letterbox::fit(640.0f, 480.0f, 0, 480).empty());
  EXPECT_TRUE(Letterbox::fit(640.0f, 480.0f, 640, -1).empty());
  EXPECT_TRUE(Letterbox::fit(640.0f, 480.0f, -1, 480).empty());
  EXPECT_TRUE(Letterbox::fit(640.0f, 480.0f, 640, 0).empty());
  EXPECT_TRUE(Letterbox::fit(640.0f, 480.0f, -640, -480).empty());
  // The mouse in the bars maps outside the world, as is.
  const Letterbox box = Letterbox::fit(640.0f, 480.0f, 800, 480);  // 80 px bars left and right
  const WorldPoint bar = box.to_world(40.0f, 240.0f);
  EXPECT_FLOAT_EQ(bar.x, -40.0f);
  EXPECT_FLOAT_EQ(bar.y, 240.0f);
}

TEST(Style, ParsesHexColorsAndKeepsDefaultsOnGarbage) {
  Rgb8 c;
  ASSERT_TRUE(parse_color("#1a2B3c", c));
  EXPECT_EQ(c, (Rgb8{0x1a, 0x2b, 0x3c}));
  EXPECT_FALSE(parse_color("1a2b3c", c));
  EXPECT_FALSE(parse_color("#1a2b3", c));
  EXPECT_FALSE(parse_color("#1a2b3g", c));
  RenderDef def;
  def.background = "white";
  def.line_color = "#ff0000";
  const Style style = resolve_style(def);
  EXPECT_EQ(style.background, (Color{1.0f, 1.0f, 1.0f}));
  EXPECT_EQ(style.line, (Color{1.0f, 0.0f, 0.0f}));
}

// A config's bytes become a Color and come back as the same bytes, so drawing a "#rrggbb"
// writes exactly those bytes; a color outside 0..1 (shading's sums) clamps.
TEST(Style, EveryByteRoundTripsThroughAColor) {
  for (int v = 0; v < 256; ++v) {
    const auto byte = static_cast<std::uint8_t>(v);
    const Rgb8 c{byte, static_cast<std::uint8_t>(255 - v), byte};
    EXPECT_EQ(to_rgb8(to_color(c)), c) << v;
  }
  EXPECT_EQ(to_rgb8(Color{-0.5f, 1.5f, 0.5f}), (Rgb8{0, 255, 128}));
}

// fold_shading and line_width outside what they can mean (the config refuses those first)
// fall back to RenderDef's defaults; every value in fold_shading's range, both ends
// included, and every positive width is drawn as set.
TEST(Style, FoldShadingAndLineWidthOutsideTheirRangeFallBackToTheDefaults) {
  const auto fold = [](float value) {
    RenderDef def;
    def.fold_shading = value;
    return resolve_style(def).fold_shading;
  };
  const auto lo = static_cast<float>(RenderDef::fold_shading_range.min);
  const auto hi = static_cast<float>(RenderDef::fold_shading_range.max);
  const float fallback = RenderDef{}.fold_shading;
  for (const float kept : {lo, 0.25f, 0.5f, fallback, 0.9f, hi}) EXPECT_EQ(fold(kept), kept) << kept;
  const float inf = std::numeric_limits<float>::infinity();
  for (const float refused : {std::nextafter(lo, -1.0f), -0.5f, std::nextafter(hi, 2.0f), 1.5f, inf, -inf,
                              std::numeric_limits<float>::quiet_NaN()}) {
    EXPECT_EQ(fold(refused), fallback) << refused;
  }

  const auto width = [](float value) {
    RenderDef def;
    def.line_width = value;
    return resolve_style(def).line_width;
  };
  for (const float kept : {static_cast<float>(RenderDef::line_width_range.min), 1.0f, 2.5f,
                           static_cast<float>(RenderDef::line_width_range.max)}) {
    EXPECT_EQ(width(kept), kept) << kept;
  }
  for (const float refused : {0.0f, -0.0f, -3.0f, -inf, std::numeric_limits<float>::quiet_NaN()}) {
    EXPECT_EQ(width(refused), RenderDef{}.line_width) << refused;
  }
}

// Every other setting resolve_style reads comes through as set.
TEST(Style, EverySettingComesThroughResolved) {
  RenderDef def;
  def.style = "textured";
  def.cloth_color = "#102030";
  def.back_color = "#405060";
  def.letterbox_color = "#708090";
  def.interpolate = true;
  def.markers = false;
  def.hud_corner = "top_right";
  const Style style = resolve_style(def);
  EXPECT_EQ(style.cloth, ClothStyle::textured);
  EXPECT_EQ(style.front, to_color({0x10, 0x20, 0x30}));
  EXPECT_TRUE(style.back_is_color);
  EXPECT_EQ(style.back, to_color({0x40, 0x50, 0x60}));
  EXPECT_EQ(style.letterbox, to_color({0x70, 0x80, 0x90}));
  EXPECT_TRUE(style.interpolate);
  EXPECT_FALSE(style.markers);
  EXPECT_EQ(style.hud_corner, HudCorner::top_right);
  def.back_color = "";  // no color: the front darkened
  EXPECT_FALSE(resolve_style(def).back_is_color);
}

// Every hex digit either case reads as its value; the characters just beside the digit
// ranges (/ : @ G ` g) and a missing # do not.
TEST(Style, EachHexDigitReadsAsItsValueAndItsNeighboursAreRefused) {
  Rgb8 c;
  ASSERT_TRUE(parse_color("#09afAF", c));
  EXPECT_EQ(c, (Rgb8{0x09, 0xaf, 0xaf}));
  ASSERT_TRUE(parse_color("#90FAfa", c));
  EXPECT_EQ(c, (Rgb8{0x90, 0xfa, 0xfa}));
  for (const char bad : {'/', ':', '@', 'G', '`', 'g'}) {
    for (int at = 1; at < 7; ++at) {
      std::string text = "#000000";
      text[static_cast<std::size_t>(at)] = bad;
      EXPECT_FALSE(parse_color(text, c)) << text;
    }
  }
  EXPECT_FALSE(parse_color("x000000", c));
  EXPECT_FALSE(parse_color("#0000000", c));
}

// The front is its color times |shade|; the back is the back color, or the front darkened
// by kBackDarkening, times |shade|.
TEST(Style, ShadeScalesTheFrontAndTheBackIsItsColorOrTheFrontDarkened) {
  Style style;
  const Color base{0.8f, 0.4f, 0.2f};
  EXPECT_EQ(shade_color(style, base, 0.5f), (Color{0.4f, 0.2f, 0.1f}));
  EXPECT_EQ(shade_color(style, base, 1.0f), base);
  EXPECT_EQ(shade_color(style, base, 0.0f), (Color{0.0f, 0.0f, 0.0f}));
  EXPECT_EQ(shade_color(style, base, -0.5f),
            (Color{0.8f * kBackDarkening * 0.5f, 0.4f * kBackDarkening * 0.5f, 0.2f * kBackDarkening * 0.5f}));
  style.back_is_color = true;
  style.back = Color{0.1f, 0.6f, 1.0f};
  EXPECT_EQ(shade_color(style, base, -0.5f), (Color{0.05f, 0.3f, 0.5f}));
  EXPECT_EQ(shade_color(style, base, 0.5f), (Color{0.4f, 0.2f, 0.1f})) << "the front keeps its color";
}

// Each pointer action's marker: blue at the influence radius, red at the tear radius,
// grey (at the influence radius) for none.
TEST(Style, EachPointerActionHasItsMarkerColorAndRadius) {
  const MarkerLook influence = marker_look(sim::PointerAction::influence, 30.0f, 12.0f);
  EXPECT_EQ(influence.color, to_color({40, 110, 230}));
  EXPECT_EQ(influence.radius_world, 30.0f);
  const MarkerLook tear = marker_look(sim::PointerAction::tear, 30.0f, 12.0f);
  EXPECT_EQ(tear.color, to_color({225, 40, 35}));
  EXPECT_EQ(tear.radius_world, 12.0f);
  const MarkerLook none = marker_look(sim::PointerAction::none, 30.0f, 12.0f);
  EXPECT_EQ(none.color, to_color({150, 150, 150}));
  EXPECT_EQ(none.radius_world, 30.0f);
}

// Each name of render.style and render.hud_corner, and what any other text falls back to.
TEST(Style, EachStyleAndHudCornerNameIsItsValue) {
  EXPECT_EQ(parse_cloth_style("lines"), ClothStyle::lines);
  EXPECT_EQ(parse_cloth_style("shaded"), ClothStyle::shaded);
  EXPECT_EQ(parse_cloth_style("textured"), ClothStyle::textured);
  EXPECT_EQ(parse_cloth_style("Shaded"), ClothStyle::lines);
  EXPECT_EQ(parse_hud_corner("bottom_left"), HudCorner::bottom_left);
  EXPECT_EQ(parse_hud_corner("bottom_right"), HudCorner::bottom_right);
  EXPECT_EQ(parse_hud_corner("top_left"), HudCorner::top_left);
  EXPECT_EQ(parse_hud_corner("top_right"), HudCorner::top_right);
  EXPECT_EQ(parse_hud_corner("middle"), HudCorner::bottom_left);
}

TEST(TomlText, FloatsAlwaysReadAsFloatsAndRoundTrip) {
  EXPECT_EQ(toml_float(0.5f), "0.5");
  EXPECT_EQ(toml_float(196.0f), "196.0");
  EXPECT_EQ(toml_float(-3.0f), "-3.0");
  EXPECT_EQ(toml_float(15.25f), "15.25");
  EXPECT_EQ(toml_float(1e-5f), "1e-05");
  EXPECT_EQ(toml_float(std::numeric_limits<float>::infinity()), "inf");
  EXPECT_EQ(std::stof(toml_float(0.1f)), 0.1f);
  EXPECT_EQ(toml_int(3), "3");
}

SDL_KeyboardEvent key(SDL_Keycode code, Uint16 mod = KMOD_NONE, Uint8 repeat = 0) {
  SDL_KeyboardEvent event{};
  event.type = SDL_KEYDOWN;
  event.repeat = repeat;
  event.keysym.sym = code;
  event.keysym.mod = mod;
  return event;
}

TEST(Keys, MapToCommands) {
  EXPECT_EQ(key_command(key(SDLK_r), QuitKey::escape), KeyCommand::restart);
  EXPECT_EQ(key_command(key(SDLK_g), QuitKey::escape), KeyCommand::toggle_gravity);
  EXPECT_EQ(key_command(key(SDLK_s), QuitKey::escape), KeyCommand::save_config);
  EXPECT_EQ(key_command(key(SDLK_h), QuitKey::escape), KeyCommand::toggle_hud);
  EXPECT_EQ(key_command(key(SDLK_p), QuitKey::escape), KeyCommand::toggle_panel);
  EXPECT_EQ(key_command(key(SDLK_f), QuitKey::escape), KeyCommand::toggle_fullscreen);
  EXPECT_EQ(key_command(key(SDLK_x), QuitKey::escape), KeyCommand::none);
}

TEST(Keys, QuitKeyFollowsTheConfig) {
  EXPECT_EQ(parse_quit_key("escape"), QuitKey::escape);
  EXPECT_EQ(parse_quit_key("q"), QuitKey::q);
  EXPECT_EQ(parse_quit_key("none"), QuitKey::none);
  EXPECT_EQ(key_command(key(SDLK_ESCAPE), QuitKey::escape), KeyCommand::quit);
  EXPECT_EQ(key_command(key(SDLK_q), QuitKey::escape), KeyCommand::none);
  EXPECT_EQ(key_command(key(SDLK_q), QuitKey::q), KeyCommand::quit);
  EXPECT_EQ(key_command(key(SDLK_ESCAPE), QuitKey::q), KeyCommand::none);
  EXPECT_EQ(key_command(key(SDLK_ESCAPE), QuitKey::none), KeyCommand::none);
  EXPECT_EQ(key_command(key(SDLK_q), QuitKey::none), KeyCommand::none);
}

// The quit key is that one key: none of the keys coded below or above it quits.
TEST(Keys, OnlyTheQuitKeyItselfQuits) {
  for (const SDL_Keycode other : {SDLK_BACKSPACE, SDLK_TAB, SDLK_RETURN, SDLK_SPACE, SDLK_a, SDLK_p}) {
    EXPECT_NE(key_command(key(other), QuitKey::escape), KeyCommand::quit) << other;
    EXPECT_NE(key_command(key(other), QuitKey::q), KeyCommand::quit) << other;
    EXPECT_NE(key_command(key(other), QuitKey::none), KeyCommand::quit) << other;
  }
  EXPECT_EQ(key_command(key(SDLK_r), QuitKey::q), KeyCommand::restart);
  EXPECT_EQ(key_command(key(SDLK_DELETE), QuitKey::escape), KeyCommand::none);
  EXPECT_EQ(key_command(key(SDLK_z), QuitKey::q), KeyCommand::none);
}

TEST(Keys, RepeatsAndChordsAreIgnored) {
  EXPECT_EQ(key_command(key(SDLK_r, KMOD_NONE, 1), QuitKey::escape), KeyCommand::none);
  EXPECT_EQ(key_command(key(SDLK_r, KMOD_LCTRL), QuitKey::escape), KeyCommand::none);
  EXPECT_EQ(key_command(key(SDLK_s, KMOD_RALT), QuitKey::escape), KeyCommand::none);
  EXPECT_EQ(key_command(key(SDLK_r, KMOD_LSHIFT), QuitKey::escape), KeyCommand::restart);
}

SDL_Event button(bool down, Uint8 which, int x, int y) {
  SDL_Event event{};
  event.type = down ? SDL_MOUSEBUTTONDOWN : SDL_MOUSEBUTTONUP;
  event.button.button = which;
  event.button.x = x;
  event.button.y = y;
  return event;
}

TEST(MouseGesture, ClickShorterThanAFrameStillTouchesTheCloth) {
  MouseGesture gesture;
  const Letterbox box = Letterbox::fit(640.0f, 480.0f, 640, 480);
  gesture.handle(button(true, SDL_BUTTON_LEFT, 10, 20), false);
  gesture.handle(button(false, SDL_BUTTON_LEFT, 10, 20), false);
  std::vector<WindowEvent> out;
  gesture.finish_poll(box, 1.0f, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].kind, WindowEvent::Kind::mouse);
  EXPECT_EQ(out[0].x, 10.0f);
  EXPECT_EQ(out[1].kind, WindowEvent::Kind::mouse_up);
  out.clear();
  gesture.finish_poll(box, 1.0f, out);
  EXPECT_TRUE(out.empty());
}

TEST(MouseGesture, PressOnThePanelIsNotCurtainInput) {
  MouseGesture gesture;
  const Letterbox box = Letterbox::fit(640.0f, 480.0f, 640, 480);
  gesture.handle(button(true, SDL_BUTTON_LEFT, 600, 20), true);
  std::vector<WindowEvent> out;
  gesture.finish_poll(box, 1.0f, out);
  EXPECT_TRUE(out.empty());
  gesture.handle(button(false, SDL_BUTTON_LEFT, 600, 20), false);
  gesture.finish_poll(box, 1.0f, out);
  EXPECT_TRUE(out.empty());
}

TEST(MouseGesture, HighDensityScreensMapPointsToPixels) {
  MouseGesture gesture;
  const Letterbox box = Letterbox::fit(640.0f, 480.0f, 1280, 960);  // 2 px per point
  gesture.handle(button(true, SDL_BUTTON_RIGHT, 100, 50), false);
  std::vector<WindowEvent> out;
  gesture.finish_poll(box, 2.0f, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FLOAT_EQ(out[0].x, 100.0f);
  EXPECT_FLOAT_EQ(out[0].y, 50.0f);
  EXPECT_EQ(out[0].action, sim::PointerAction::tear);
}

TEST(MouseGesture, LostFocusEndsTheGesture) {
  MouseGesture gesture;
  const Letterbox box = Letterbox::fit(640.0f, 480.0f, 640, 480);
  gesture.handle(button(true, SDL_BUTTON_LEFT, 10, 20), false);
  std::vector<WindowEvent> out;
  gesture.finish_poll(box, 1.0f, out);
  gesture.cancel();
  out.clear();
  gesture.finish_poll(box, 1.0f, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, WindowEvent::Kind::mouse_up);
}

// The two keys MapToCommands leaves out, a chord with the system key, and what an
// unknown quit-key name falls back to.
TEST(Keys, TheOverlayAndWarpKeysAndTheSystemChord) {
  EXPECT_EQ(key_command(key(SDLK_i), QuitKey::escape), KeyCommand::toggle_raw_overlay);
  EXPECT_EQ(key_command(key(SDLK_w), QuitKey::escape), KeyCommand::toggle_warp_mode);
  EXPECT_EQ(key_command(key(SDLK_w, KMOD_LGUI), QuitKey::escape), KeyCommand::none);
  EXPECT_EQ(key_command(key(SDLK_ESCAPE, KMOD_RCTRL), QuitKey::escape), KeyCommand::none);
  EXPECT_EQ(parse_quit_key("Q"), QuitKey::escape);
  EXPECT_EQ(parse_quit_key(""), QuitKey::escape);
}

// A drag: each poll while held sends one `mouse` where the pointer is (still or moved),
// the middle button tears as the right one does, and the gesture ends only when every
// button is up: then one `mouse_up`.
TEST(MouseGesture, AHeldButtonSendsEveryPollUntilTheLastButtonIsUp) {
  MouseGesture gesture;
  const Letterbox box = Letterbox::fit(640.0f, 480.0f, 640, 480);
  std::vector<WindowEvent> out;
  gesture.handle(button(true, SDL_BUTTON_LEFT, 10, 20), false);
  gesture.finish_poll(box, 1.0f, out);
  gesture.finish_poll(box, 1.0f, out);  // held still
  SDL_Event motion{};
  motion.type = SDL_MOUSEMOTION;
  motion.motion.x = 30;
  motion.motion.y = 40;
  gesture.handle(motion, false);
  gesture.finish_poll(box, 1.0f, out);
  ASSERT_EQ(out.size(), 3u);
  for (const WindowEvent& e : out) {
    EXPECT_EQ(e.kind, WindowEvent::Kind::mouse);
    EXPECT_EQ(e.action, sim::PointerAction::influence);
  }
  EXPECT_EQ(std::pair(out[1].x, out[1].y), std::pair(10.0f, 20.0f));
  EXPECT_EQ(std::pair(out[2].x, out[2].y), std::pair(30.0f, 40.0f));
  EXPECT_EQ(gesture.position(), (std::array<int, 2>{30, 40}));
  out.clear();
  gesture.handle(button(true, SDL_BUTTON_MIDDLE, 31, 41), false);
  gesture.handle(button(false, SDL_BUTTON_LEFT, 31, 41), false);
  gesture.finish_poll(box, 1.0f, out);
  ASSERT_EQ(out.size(), 1u) << "the middle button is still down";
  EXPECT_EQ(out[0].action, sim::PointerAction::tear);
  out.clear();
  gesture.handle(button(false, SDL_BUTTON_MIDDLE, 32, 42), false);
  gesture.finish_poll(box, 1.0f, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, WindowEvent::Kind::mouse_up);
  EXPECT_EQ(gesture.position(), (std::array<int, 2>{32, 42}));
  out.clear();
  gesture.finish_poll(box, 1.0f, out);
  EXPECT_TRUE(out.empty());
}

sim::ClothView two_by_two() {
  sim::ClothView view;
  view.columns = 2;
  view.rows = 2;
  view.world_width = 10.0f;
  view.world_height = 10.0f;
  view.positions = {0, 0, 5, 0, 0, 5, 5, 5};
  view.links = {0, 1, 2, 3, 0, 2};  // three of the four links live
  return view;
}

TEST(LinkSegments, OneSegmentPerLiveLink) {
  std::vector<float> out;
  build_link_segments(two_by_two(), false, out);
  ASSERT_EQ(out.size(), 12u);
  EXPECT_EQ((std::vector<float>(out.begin(), out.begin() + 4)), (std::vector<float>{0, 0, 5, 0}));
  sim::ClothView torn = two_by_two();
  torn.links.clear();
  build_link_segments(torn, false, out);
  EXPECT_TRUE(out.empty());
}

TEST(LinkSegments, InterpolatesOnlyWhenAskedAndFilled) {
  sim::ClothView view = two_by_two();
  view.previous = {0, 0, 5, 0, 0, 5, 5, 5};
  view.positions = {2, 2, 7, 2, 2, 7, 7, 7};
  view.alpha = 0.25f;
  std::vector<float> out;
  build_link_segments(view, true, out);
  EXPECT_FLOAT_EQ(out[0], 0.5f);
  EXPECT_FLOAT_EQ(out[2], 5.5f);
  build_link_segments(view, false, out);
  EXPECT_FLOAT_EQ(out[0], 2.0f);
  view.previous.clear();  // asked, but the snapshot has no previous positions
  build_link_segments(view, true, out);
  EXPECT_FLOAT_EQ(out[0], 2.0f);
}

// A frame is never drawn past the newest substep nor before the previous one: a view's
// alpha outside 0..1 (the runtime's own, leftover / h, is inside; another caller's may not
// be) is clamped, as the shaded mesh clamps it, so lines and triangles stay together.
TEST(LinkSegments, AnAlphaOutsideZeroToOneDrawsTheNearestSubstep) {
  sim::ClothView view = two_by_two();
  view.previous = {0, 0, 5, 0, 0, 5, 5, 5};
  view.positions = {2, 2, 7, 2, 2, 7, 7, 7};
  std::vector<float> out;
  view.alpha = 1.5f;
  build_link_segments(view, true, out);
  EXPECT_FLOAT_EQ(out[0], 2.0f) << "the newest positions, not extrapolated to 3";
  EXPECT_FLOAT_EQ(out[3], 2.0f);
  view.alpha = -0.5f;
  build_link_segments(view, true, out);
  EXPECT_FLOAT_EQ(out[0], 0.0f) << "the previous positions";
  EXPECT_FLOAT_EQ(out[2], 5.0f);
}

TEST(LinkSegments, SkipsLinksToMissingParticles) {
  sim::ClothView view = two_by_two();
  view.links.push_back(3);
  view.links.push_back(99);
  std::vector<float> out;
  build_link_segments(view, false, out);
  EXPECT_EQ(out.size(), 12u);
}

// Either end may be the missing one, and the first of the particles past the last counts
// as missing; the links around them come out as they would alone, in their order.
TEST(LinkSegments, ALinkMissingEitherEndIsSkippedAndTheOthersKeepTheirOrder) {
  sim::ClothView view = two_by_two();
  view.links = {99, 0, 0, 1, 1, 4, 4, 4, 2, 3};
  std::vector<float> out;
  build_link_segments(view, false, out);
  EXPECT_EQ(out, (std::vector<float>{0, 0, 5, 0, 0, 5, 5, 5}));
}

// ---- Outputs: the mouse through the warp, the backdrop under the world rectangle ----------

OutputDef output_showing(std::vector<double> world_rect) {
  OutputDef def;
  def.size = {400, 300};
  def.world_rect = std::move(world_rect);
  return def;
}

// Two projectors side by side, each showing its half of an 800 x 300 world: a window point
// maps back to the world point its output draws there, as world_to_window puts it.
TEST(OutputsMouse, AWindowPointMapsToTheWorldPointItsOutputDrawsThere) {
  const Outputs outputs({output_showing({0, 0, 400, 300}), output_showing({400, 0, 400, 300})},
                        {SDL_Rect{0, 0, 400, 300}, SDL_Rect{400, 0, 400, 300}}, 800.0f, 300.0f);
  const std::optional<Point2> left = outputs.window_to_world(Point2{100.0, 75.0}, 1.0);
  ASSERT_TRUE(left.has_value());
  EXPECT_NEAR(left->x, 100.0, 1e-6);
  EXPECT_NEAR(left->y, 75.0, 1e-6);
  const std::optional<Point2> right = outputs.window_to_world(Point2{500.0, 225.0}, 1.0);
  ASSERT_TRUE(right.has_value());
  EXPECT_NEAR(right->x, 500.0, 1e-6);
  EXPECT_NEAR(right->y, 225.0, 1e-6);
  // At 2 framebuffer px a point, and back through world_to_window.
  const Point2 world{650.0, 120.0};
  const std::optional<Point2> px = outputs.world_to_window(1, world, 2.0);
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x, 1300.0, 1e-6);
  const std::optional<Point2> back = outputs.window_to_world(*px, 2.0);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->x, world.x, 1e-6);
  EXPECT_NEAR(back->y, world.y, 1e-6);
}

// An output showing a part of the world shows the same part of the backdrop, resampled as
// GL samples its texture: here the lower half of a 4 x 8 backdrop stretched over a
// 100 x 100 world, so each output pixel lands on one backdrop texel's centre.
TEST(OutputsBackdrop, AnOutputShowsThePartOfTheBackdropUnderItsWorldRectangle) {
  RgbImage backdrop;
  backdrop.width = 4;
  backdrop.height = 8;
  for (int y = 0; y < backdrop.height; ++y) {
    for (int x = 0; x < backdrop.width; ++x) {
      backdrop.pixels.insert(backdrop.pixels.end(),
                             {static_cast<std::uint8_t>(30 * x), static_cast<std::uint8_t>(30 * y), 7});
    }
  }
  const RgbImage lower = crop_backdrop(backdrop, Rect2{0.0, 50.0, 100.0, 50.0}, 100.0, 100.0, 4, 4);
  ASSERT_EQ(lower.width, 4);
  ASSERT_EQ(lower.height, 4);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) {
      const std::uint8_t* p = &lower.pixels[static_cast<std::size_t>(y * 4 + x) * 3];
      EXPECT_EQ((std::vector<int>{p[0], p[1], p[2]}), (std::vector<int>{30 * x, 30 * (y + 4), 7}))
          << "output pixel " << x << ", " << y;
    }
  }
}

// Between texel centres the backdrop is mixed linearly, and beyond the outer centres it
// is clamped to the edge texel, as GL_LINEAR with CLAMP_TO_EDGE samples it.
TEST(OutputsBackdrop, BetweenTexelCentresTheBackdropIsMixedAndAtItsEdgesClamped) {
  RgbImage backdrop;
  backdrop.width = 2;
  backdrop.height = 1;
  backdrop.pixels = {0, 200, 40, 100, 0, 40};
  const RgbImage wide = crop_backdrop(backdrop, Rect2{0.0, 0.0, 10.0, 10.0}, 10.0, 10.0, 4, 3);
  ASSERT_EQ(wide.pixels.size(), 4u * 3u * 3u);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      const std::uint8_t* p = &wide.pixels[static_cast<std::size_t>(y * 4 + x) * 3];
      const int red[] = {0, 25, 75, 100}, green[] = {200, 150, 50, 0};
      EXPECT_EQ((std::vector<int>{p[0], p[1], p[2]}), (std::vector<int>{red[x], green[x], 40})) << x << ", " << y;
    }
  }
}

RgbImage gradient(int w, int h) {
  RgbImage image;
  image.width = w;
  image.height = h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      image.pixels.insert(image.pixels.end(),
                          {static_cast<std::uint8_t>(30 * x), static_cast<std::uint8_t>(60 * y), 8});
  return image;
}

// Through the pin alone each output pixel samples the picture's texel under its centre:
// unwarped it is the picture, mirrored (a rear projector's corners) it is the picture
// mirrored, and the blend's gain scales every pixel.
TEST(OutputsWarpPicture, EachPixelTakesTheTexelThePinPutsUnderItsCentre) {
  const RgbImage picture = gradient(8, 4);
  auto warped = [&](std::vector<double> corners, const EdgeBlend& blend) {
    OutputDef def;
    def.size = {8, 4};
    def.corners = std::move(corners);
    std::string error;
    const std::optional<Warp> warp = resolve_warp(def, 8.0, 4.0, 8, 4, error);
    EXPECT_TRUE(warp.has_value()) << error;
    return warp ? warp_picture(picture, *warp, build_warp_mesh(*warp), blend) : RgbImage{};
  };
  const RgbImage same = warped({}, EdgeBlend{});
  EXPECT_EQ(same.width, 8);
  EXPECT_EQ(same.height, 4);
  EXPECT_EQ(same.pixels, picture.pixels);
  const RgbImage mirrored = warped({8, 0, 0, 0, 0, 4, 8, 4}, EdgeBlend{});
  ASSERT_EQ(mirrored.pixels.size(), picture.pixels.size());
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 8; ++x) {
      const std::size_t at = static_cast<std::size_t>(y * 8 + x) * 3,
                        from = static_cast<std::size_t>(y * 8 + 7 - x) * 3;
      EXPECT_EQ((std::vector<int>{mirrored.pixels[at], mirrored.pixels[at + 1]}),
                (std::vector<int>{picture.pixels[from], picture.pixels[from + 1]}))
          << x << ", " << y;
    }
  }
  EdgeBlend half;
  half.gain = {0.5, 0.5, 0.5};
  const RgbImage dimmed = warped({}, half);
  ASSERT_EQ(dimmed.pixels.size(), picture.pixels.size());
  for (std::size_t i = 0; i < picture.pixels.size(); ++i) EXPECT_EQ(dimmed.pixels[i], picture.pixels[i] / 2) << i;
  // A pin over the left half leaves the right half black.
  const RgbImage left = warped({0, 0, 4, 0, 4, 4, 0, 4}, EdgeBlend{});
  ASSERT_EQ(left.pixels.size(), picture.pixels.size());
  for (int y = 0; y < 4; ++y)
    for (int x = 4; x < 8; ++x)
      EXPECT_EQ(left.pixels[static_cast<std::size_t>(y * 8 + x) * 3 + 2], 0) << x << ", " << y;
  EXPECT_EQ(left.pixels[2], 8);
}

// An output's view: its world rectangle stretched over its size, every position, marker
// and length scaled with it.
TEST(OutputsView, TheWorldRectangleIsStretchedOverTheOutputsSize) {
  sim::ClothView view;
  view.world_width = 800;
  view.world_height = 600;
  view.positions = {150, 80, 300, 150};
  view.previous = {100, 50, 120, 60};
  view.pointers.push_back(sim::PointerMarker{3, 200, 100, {}});
  view.rest_dx = 10;
  view.rest_dy = 5;
  view.influence_radius = 20;
  view.tear_radius = 7;
  const sim::ClothView out = output_view(view, Rect2{100, 50, 200, 100}, 400, 300);  // x2 across, x3 down
  EXPECT_EQ(out.positions, (std::vector<float>{100, 90, 400, 300}));
  EXPECT_EQ(out.previous, (std::vector<float>{0, 0, 40, 30}));
  ASSERT_EQ(out.pointers.size(), 1u);
  EXPECT_EQ(std::pair(out.pointers[0].x, out.pointers[0].y), std::pair(200.0f, 150.0f));
  EXPECT_EQ(std::pair(out.world_width, out.world_height), std::pair(400.0f, 300.0f));
  EXPECT_EQ(std::pair(out.rest_dx, out.rest_dy), std::pair(20.0f, 15.0f));
  EXPECT_EQ(std::pair(out.influence_radius, out.tear_radius), std::pair(40.0f, 14.0f));
}

// One output's screenshot keeps its name; several are numbered before the extension.
TEST(OutputsPng, SeveralOutputsAreNumberedBeforeTheExtension) {
  EXPECT_EQ(output_png_path("shot.png", 0, 1), "shot.png");
  EXPECT_EQ(output_png_path("shot.png", 0, 2), "shot.0.png");
  EXPECT_EQ(output_png_path("out/shot.png", 12, 13), "out/shot.12.png");
  EXPECT_EQ(output_png_path("shot", 1, 2), "shot.1");
  EXPECT_EQ(output_png_path("run.v2/shot", 1, 2), "run.v2/shot.1");
}

// --- the raw-input overlay through the outputs ---------------------------------------

// What one ImGui frame puts on the foreground list when `outputs` draw `overlay` at `ppp`
// framebuffer px per point: no GL, ImGui only records it. The marks are the vertices in
// color: the labels' text is white on black.
struct DrawnOverlay {
  std::size_t vertices = 0, mark_vertices = 0;
  ImVec2 min{INFINITY, INFINITY}, max{-INFINITY, -INFINITY};  // the marks' bounds, ImGui points
  Point2 centre() const { return Point2{(min.x + max.x) / 2.0, (min.y + max.y) / 2.0}; }
};

DrawnOverlay draw_overlay(const Outputs& outputs, const InputOverlay& overlay, double ppp) {
  ImGuiContext* context = ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  const SDL_Rect u = outputs.bounds();
  io.DisplaySize = ImVec2(static_cast<float>(u.w), static_cast<float>(u.h));
  io.DeltaTime = 1.0f / 60.0f;
  io.Fonts->Build();
  ImGui::NewFrame();
  outputs.draw_input_overlay(overlay, ppp);
  DrawnOverlay drawn;
  for (const ImDrawVert& v : ImGui::GetForegroundDrawList()->VtxBuffer) {
    ++drawn.vertices;
    const ImU32 rgb = v.col & ~IM_COL32_A_MASK;
    if (rgb == (IM_COL32_WHITE & ~IM_COL32_A_MASK) || rgb == 0) continue;
    ++drawn.mark_vertices;
    drawn.min = ImVec2(std::min(drawn.min.x, v.pos.x), std::min(drawn.min.y, v.pos.y));
    drawn.max = ImVec2(std::max(drawn.max.x, v.pos.x), std::max(drawn.max.y, v.pos.y));
  }
  ImGui::EndFrame();
  ImGui::DestroyContext(context);
  return drawn;
}

InputOverlay one_raw_point(float x, float y) {
  InputOverlay overlay;
  overlay.visible = true;
  InputMarker marker;
  marker.label = "test 1 hand";
  marker.raw = {x, y};
  overlay.markers.push_back(marker);
  return overlay;
}

// Two outputs side by side, away from the screen's origin, the second one corner-pinned:
// a raw point's square is drawn, at any density, exactly where the mouse would touch that
// world point, in the one output showing it; a point no output shows is not drawn, and
// the line of text for no sources is drawn once however many outputs there are.
TEST(OutputsOverlay, ARawPointIsDrawnWhereTheMouseTouchesItsWorldPoint) {
  OutputDef pinned = output_showing({400, 0, 400, 300});
  pinned.corners = {20, 10, 390, 0, 400, 300, 0, 280};
  const Outputs outputs({output_showing({0, 0, 400, 300}), pinned},
                        {SDL_Rect{100, 50, 400, 300}, SDL_Rect{500, 50, 400, 300}}, 800.0f, 300.0f);
  for (const double ppp : {1.0, 2.0, 1.5}) {
    for (const auto& [x, y] :
         {std::pair{100.0f, 75.0f}, std::pair{350.0f, 260.0f}, std::pair{500.0f, 40.0f}, std::pair{720.0f, 250.0f}}) {
      const DrawnOverlay drawn = draw_overlay(outputs, one_raw_point(x, y), ppp);
      ASSERT_GT(drawn.mark_vertices, 0u) << x << ", " << y << " at " << ppp;
      // The square is 10 points a side (plus its 2-point outline) whatever the density.
      EXPECT_NEAR(drawn.max.x - drawn.min.x, 12.0f, 1.5f);
      EXPECT_NEAR(drawn.max.y - drawn.min.y, 12.0f, 1.5f);
      const Point2 centre = drawn.centre();
      const std::optional<Point2> touched = outputs.window_to_world(Point2{centre.x * ppp, centre.y * ppp}, ppp);
      ASSERT_TRUE(touched.has_value()) << x << ", " << y << " at " << ppp;
      EXPECT_NEAR(touched->x, x, 1e-2) << "at " << ppp << " px per point";
      EXPECT_NEAR(touched->y, y, 1e-2) << "at " << ppp << " px per point";
    }
    EXPECT_EQ(draw_overlay(outputs, one_raw_point(-50.0f, 100.0f), ppp).vertices, 0u) << "left of every output";
    EXPECT_EQ(draw_overlay(outputs, one_raw_point(300.0f, 400.0f), ppp).vertices, 0u) << "below every output";
  }
  InputOverlay silent;
  silent.visible = true;
  const Outputs one({output_showing({0, 0, 400, 300})}, {SDL_Rect{100, 50, 400, 300}}, 400.0f, 300.0f);
  const std::size_t once = draw_overlay(one, silent, 1.0).vertices;
  EXPECT_GT(once, 0u) << "no sources heard: said";
  EXPECT_EQ(draw_overlay(outputs, silent, 1.0).vertices, once) << "said once, not once per output";
  silent.visible = false;
  EXPECT_EQ(draw_overlay(outputs, silent, 1.0).vertices, 0u) << "the overlay off draws nothing";
}

SDL_Event key_down(SDL_Keycode code) {
  SDL_Event e{};
  e.type = SDL_KEYDOWN;
  e.key.keysym.sym = code;
  return e;
}

// Warp mode on one 400 x 300 output showing the whole 400 x 300 world: Tab selects the
// first corner, each arrow nudges it one pixel its way and sends the corners, and a key
// that is not an arrow is left to the curtain (so 's' still saves what was aimed).
TEST(OutputsWarpKeys, EachArrowNudgesTheSelectedCornerItsWayAndOtherKeysGoToTheCurtain) {
  Outputs outputs({output_showing({0, 0, 400, 300})}, {SDL_Rect{0, 0, 400, 300}}, 400.0f, 300.0f);
  outputs.toggle_warp_mode(Point2{10.0, 10.0}, 1.0);
  std::vector<WindowEvent> out;
  EXPECT_TRUE(outputs.handle(key_down(SDLK_TAB), 1.0, out));
  const std::vector<std::pair<SDL_Keycode, std::string>> nudges = {
      {SDLK_RIGHT, "[1.0, 0.0, 400.0, 0.0, 400.0, 300.0, 0.0, 300.0]"},
      {SDLK_DOWN, "[1.0, 1.0, 400.0, 0.0, 400.0, 300.0, 0.0, 300.0]"},
      {SDLK_RIGHT, "[2.0, 1.0, 400.0, 0.0, 400.0, 300.0, 0.0, 300.0]"},
      {SDLK_LEFT, "[1.0, 1.0, 400.0, 0.0, 400.0, 300.0, 0.0, 300.0]"},
      {SDLK_UP, "[1.0, 0.0, 400.0, 0.0, 400.0, 300.0, 0.0, 300.0]"},
  };
  for (const auto& [code, corners] : nudges) {
    out.clear();
    EXPECT_TRUE(outputs.handle(key_down(code), 1.0, out)) << SDL_GetKeyName(code);
    ASSERT_EQ(out.size(), 1u) << SDL_GetKeyName(code);
    EXPECT_EQ(out[0].kind, WindowEvent::Kind::set_value);
    EXPECT_EQ(out[0].key, "render.output.0.corners");
    EXPECT_EQ(out[0].value, corners) << "after " << SDL_GetKeyName(code);
  }
  for (const SDL_Keycode code : {SDLK_s, SDLK_w, SDLK_x}) {
    out.clear();
    EXPECT_FALSE(outputs.handle(key_down(code), 1.0, out)) << SDL_GetKeyName(code);
    EXPECT_TRUE(out.empty()) << SDL_GetKeyName(code);
  }
}

SDL_Event mouse(Uint32 type, int x, int y, Uint8 button = SDL_BUTTON_LEFT) {
  SDL_Event e{};
  e.type = type;
  if (type == SDL_MOUSEMOTION) {
    e.motion.x = x;
    e.motion.y = y;
  } else {
    e.button.button = button;
    e.button.x = x;
    e.button.y = y;
  }
  return e;
}

// A press takes the handle within 16 px (framebuffer px per point times that), a drag
// moves it, and its release sends the new corners once; a press beyond reach, or with
// another button, takes nothing. A press on another output aims at that one.
TEST(OutputsWarpMouse, APressWithinReachTakesTheHandleAndItsReleaseSendsWhereItWasDragged) {
  Outputs outputs({output_showing({0, 0, 400, 300}), output_showing({400, 0, 400, 300})},
                  {SDL_Rect{0, 0, 400, 300}, SDL_Rect{400, 0, 400, 300}}, 800.0f, 300.0f);
  outputs.toggle_warp_mode(Point2{10.0, 10.0}, 1.0);
  ASSERT_TRUE(outputs.warp_mode());
  std::vector<WindowEvent> out;
  for (const auto& [x, y, button] : {std::tuple{17, 0, SDL_BUTTON_LEFT}, std::tuple{3, 2, SDL_BUTTON_RIGHT}}) {
    EXPECT_TRUE(outputs.handle(mouse(SDL_MOUSEBUTTONDOWN, x, y, static_cast<Uint8>(button)), 1.0, out));
    EXPECT_TRUE(outputs.handle(mouse(SDL_MOUSEMOTION, 40, 40), 1.0, out));
    EXPECT_TRUE(outputs.handle(mouse(SDL_MOUSEBUTTONUP, 40, 40), 1.0, out));
    EXPECT_TRUE(out.empty()) << x << ", " << y << " took a handle";
  }
  // 16 px away is within reach; a press and release without a drag sends nothing.
  EXPECT_TRUE(outputs.handle(mouse(SDL_MOUSEBUTTONDOWN, 16, 0), 1.0, out));
  EXPECT_TRUE(outputs.handle(mouse(SDL_MOUSEBUTTONUP, 16, 0), 1.0, out));
  EXPECT_TRUE(out.empty());
  outputs.handle(mouse(SDL_MOUSEBUTTONDOWN, 16, 0), 1.0, out);
  outputs.handle(mouse(SDL_MOUSEMOTION, 16, 5), 1.0, out);
  outputs.handle(mouse(SDL_MOUSEBUTTONUP, 16, 5), 1.0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].key, "render.output.0.corners");
  EXPECT_EQ(out[0].value, "[0.0, 5.0, 400.0, 0.0, 400.0, 300.0, 0.0, 300.0]");
  // Grabbed 3 px left and 3 above it, dragged by (10, 10): the corner moves by that.
  out.clear();
  outputs.handle(mouse(SDL_MOUSEBUTTONDOWN, 3, 2), 1.0, out);
  outputs.handle(mouse(SDL_MOUSEMOTION, 8, 7), 1.0, out);
  outputs.handle(mouse(SDL_MOUSEMOTION, 13, 12), 1.0, out);
  EXPECT_TRUE(out.empty()) << "sent before the release";
  outputs.handle(mouse(SDL_MOUSEBUTTONUP, 13, 12), 1.0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].value, "[10.0, 15.0, 400.0, 0.0, 400.0, 300.0, 0.0, 300.0]");
  // The second output's top right corner, at 2 framebuffer px a point: 32 px of reach.
  out.clear();
  outputs.handle(mouse(SDL_MOUSEBUTTONDOWN, 790, 10), 2.0, out);
  outputs.handle(mouse(SDL_MOUSEMOTION, 780, 20), 2.0, out);
  outputs.handle(mouse(SDL_MOUSEBUTTONUP, 780, 20), 2.0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].key, "render.output.1.corners");
  EXPECT_EQ(out[0].value, "[0.0, 0.0, 390.0, 10.0, 400.0, 300.0, 0.0, 300.0]");
  // Out of warp mode the mouse is the curtain's.
  outputs.toggle_warp_mode(Point2{10.0, 10.0}, 1.0);
  EXPECT_FALSE(outputs.handle(mouse(SDL_MOUSEBUTTONDOWN, 3, 2), 1.0, out));
}

// Tab goes round the corners, then the grid points that are not corners; a grid point's
// nudge sends the grid alone, a corner's the corners and the grid (its points stay on the
// picture); Shift nudges 10 px.
TEST(OutputsWarpKeys, TabGoesRoundCornersThenGridPointsAndShiftNudgesTen) {
  OutputDef def = output_showing({0, 0, 400, 300});
  def.grid_size = {3, 2};
  def.grid = std::vector<double>(12, 0.0);
  Outputs outputs({def}, {SDL_Rect{0, 0, 400, 300}}, 400.0f, 300.0f);
  outputs.toggle_warp_mode(Point2{10.0, 10.0}, 1.0);
  std::vector<WindowEvent> out;
  EXPECT_TRUE(outputs.handle(key_down(SDLK_RIGHT), 1.0, out)) << "nothing selected yet";
  EXPECT_TRUE(out.empty());
  for (int k = 0; k < 5; ++k) outputs.handle(key_down(SDLK_TAB), 1.0, out);  // corners 0..3, then (1, 0)
  SDL_Event shift_down = key_down(SDLK_DOWN);
  shift_down.key.keysym.mod = KMOD_LSHIFT;
  EXPECT_TRUE(outputs.handle(shift_down, 1.0, out));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].key, "render.output.0.grid");
  EXPECT_EQ(out[0].value, "[0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]");
  out.clear();
  outputs.handle(key_down(SDLK_TAB), 1.0, out);  // (1, 1)
  outputs.handle(key_down(SDLK_UP), 1.0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].value, "[0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0]");
  out.clear();
  outputs.handle(key_down(SDLK_TAB), 1.0, out);  // round to corner 0
  outputs.handle(key_down(SDLK_RIGHT), 1.0, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].key, "render.output.0.corners");
  EXPECT_EQ(out[0].value, "[1.0, 0.0, 400.0, 0.0, 400.0, 300.0, 0.0, 300.0]");
  EXPECT_EQ(out[1].key, "render.output.0.grid");
}

// The passes sit where each output's rectangle is in the window (the union of them), in
// framebuffer px, and show the test pattern only in warp mode; a window point maps to an
// output only inside its rectangle, and a world point to a window point only inside the
// output's world rectangle.
TEST(OutputsMouse, EachOutputIsItsRectangleInTheWindowAndNoMore) {
  Outputs outputs({output_showing({0, 0, 400, 300}), output_showing({400, 0, 400, 300})},
                  {SDL_Rect{100, 50, 400, 300}, SDL_Rect{500, 70, 400, 300}}, 800.0f, 300.0f);
  const SDL_Rect u = outputs.bounds();
  EXPECT_EQ(std::tuple(u.x, u.y, u.w, u.h), std::tuple(100, 50, 800, 320));
  const std::vector<OutputPass> passes = outputs.passes(2.0);
  ASSERT_EQ(passes.size(), 2u);
  EXPECT_EQ(std::pair(passes[0].left, passes[0].top), std::pair(0, 0));
  EXPECT_EQ(std::pair(passes[1].left, passes[1].top), std::pair(800, 40));
  EXPECT_EQ(std::pair(passes[1].warp.width, passes[1].warp.height), std::pair(800, 600));
  EXPECT_FALSE(passes[1].test_pattern);
  outputs.toggle_warp_mode(Point2{0.0, 0.0}, 1.0);
  EXPECT_TRUE(outputs.passes(1.0)[0].test_pattern);
  outputs.toggle_warp_mode(Point2{0.0, 0.0}, 1.0);
  // Window px: output 1 spans x 400..800 and y 20..320.
  auto world_x = [&](double x, double y, double ppp = 1.0) {
    const std::optional<Point2> w = outputs.window_to_world(Point2{x, y}, ppp);
    return w ? w->x : -1.0;
  };
  EXPECT_NEAR(world_x(399.5, 10), 399.5, 1e-6);
  EXPECT_NEAR(world_x(400, 20), 400, 1e-6);
  EXPECT_EQ(world_x(400, 19.5), -1.0) << "above output 1";
  EXPECT_EQ(world_x(10, 300), -1.0) << "below output 0";
  EXPECT_NEAR(world_x(10, 299.5), 10, 1e-6);
  EXPECT_EQ(world_x(800, 100), -1.0);
  EXPECT_EQ(world_x(-0.5, 100), -1.0);
  EXPECT_NEAR(world_x(1599, 100, 2.0), 799.5, 1e-6) << "x / px_per_point";
  const std::optional<Point2> px = outputs.world_to_window(1, Point2{650.0, 120.0}, 1.0);
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x, 650.0, 1e-6);
  EXPECT_NEAR(px->y, 140.0, 1e-6);
  EXPECT_TRUE(outputs.world_to_window(1, Point2{800.0, 300.0}, 1.0).has_value()) << "its far corner";
  for (const Point2 outside : {Point2{399.0, 10.0}, Point2{800.5, 10.0}, Point2{500.0, -0.5}, Point2{500.0, 300.5}})
    EXPECT_FALSE(outputs.world_to_window(1, outside, 1.0).has_value()) << outside.x << ", " << outside.y;
}

// Each output's pixels cut from the frame: its rectangle's place in the window, at the
// framebuffer's density, and no more than the frame holds.
TEST(OutputsMouse, EachOutputsPixelsAreCutFromItsPlaceInTheFrame) {
  const Outputs outputs({output_showing({0, 0, 400, 300}), output_showing({400, 0, 400, 300})},
                        {SDL_Rect{10, 20, 3, 2}, SDL_Rect{13, 21, 2, 2}}, 800.0f, 300.0f);
  RgbImage frame;  // the window: 5 x 3 points, at 2 px a point 10 x 6
  frame.width = 10;
  frame.height = 6;
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 10; ++x)
      frame.pixels.insert(frame.pixels.end(), {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y), 9});
  const RgbImage first = outputs.crop(frame, 0, 2.0);
  EXPECT_EQ(std::pair(first.width, first.height), std::pair(6, 4));
  EXPECT_EQ(std::vector<int>(first.pixels.begin(), first.pixels.begin() + 3), (std::vector<int>{0, 0, 9}));
  const RgbImage second = outputs.crop(frame, 1, 2.0);
  EXPECT_EQ(std::pair(second.width, second.height), std::pair(4, 4));
  EXPECT_EQ(std::vector<int>(second.pixels.begin(), second.pixels.begin() + 3), (std::vector<int>{6, 2, 9}));
  const std::size_t last = second.pixels.size() - 3;
  EXPECT_EQ(std::vector<int>(second.pixels.begin() + static_cast<std::ptrdiff_t>(last), second.pixels.end()),
            (std::vector<int>{9, 5, 9}));
  // A frame smaller than the window (a resize under way): cut to what it holds.
  RgbImage small = frame;
  small.height = 4;
  small.pixels.resize(10 * 4 * 3);
  const RgbImage clipped = outputs.crop(small, 1, 2.0);
  EXPECT_EQ(std::pair(clipped.width, clipped.height), std::pair(4, 2));
}

// A table warp mode sent coming back unchanged keeps the selected handle, so the next
// nudge goes on from it; a changed one drops the selection.
TEST(OutputsWarpKeys, WhatWarpModeSentComingBackKeepsTheSelection) {
  const std::vector<SDL_Rect> rects = {SDL_Rect{0, 0, 400, 300}};
  Outputs outputs({output_showing({0, 0, 400, 300})}, rects, 400.0f, 300.0f);
  outputs.toggle_warp_mode(Point2{10.0, 10.0}, 1.0);
  std::vector<WindowEvent> out;
  outputs.handle(key_down(SDLK_TAB), 1.0, out);
  outputs.handle(key_down(SDLK_RIGHT), 1.0, out);
  ASSERT_EQ(out.size(), 1u);
  OutputDef sent = output_showing({0, 0, 400, 300});
  sent.corners = {1, 0, 400, 0, 400, 300, 0, 300};
  outputs.apply({sent}, rects);
  out.clear();
  outputs.handle(key_down(SDLK_RIGHT), 1.0, out);
  ASSERT_EQ(out.size(), 1u) << "still selected";
  EXPECT_EQ(out[0].value, "[2.0, 0.0, 400.0, 0.0, 400.0, 300.0, 0.0, 300.0]");
  sent.corners = {5, 0, 400, 0, 400, 300, 0, 300};  // edited elsewhere
  outputs.apply({sent}, rects);
  out.clear();
  outputs.handle(key_down(SDLK_RIGHT), 1.0, out);
  EXPECT_TRUE(out.empty()) << "the selection went with the change";
  outputs.handle(key_down(SDLK_TAB), 1.0, out);
  outputs.handle(key_down(SDLK_RIGHT), 1.0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].value, "[6.0, 0.0, 400.0, 0.0, 400.0, 300.0, 0.0, 300.0]");
  // Aimed at the second of two outputs, and the second goes: warp mode aims at the first.
  Outputs two({output_showing({0, 0, 400, 300}), output_showing({400, 0, 400, 300})},
              {SDL_Rect{0, 0, 400, 300}, SDL_Rect{400, 0, 400, 300}}, 800.0f, 300.0f);
  two.toggle_warp_mode(Point2{500.0, 10.0}, 1.0);
  two.apply({output_showing({0, 0, 400, 300})}, rects);
  out.clear();
  two.handle(key_down(SDLK_TAB), 1.0, out);
  two.handle(key_down(SDLK_DOWN), 1.0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].key, "render.output.0.corners");
}

// Each pass carries its own output's blend: two projectors overlapping by 100 world px
// fade toward each other, and an output whose warp does not resolve has no pass.
TEST(OutputsMouse, EachPassCarriesItsOutputsBlend) {
  Outputs outputs({output_showing({0, 0, 450, 300}), output_showing({350, 0, 450, 300})},
                  {SDL_Rect{0, 0, 400, 300}, SDL_Rect{400, 0, 400, 300}}, 800.0f, 300.0f);
  const std::vector<OutputPass> passes = outputs.passes(1.0);
  ASSERT_EQ(passes.size(), 2u);
  EXPECT_DOUBLE_EQ(passes[0].blend.band[2], 100.0 / 450);
  EXPECT_EQ(passes[0].blend.band[0], 0.0);
  EXPECT_DOUBLE_EQ(passes[1].blend.band[0], 100.0 / 450);
  EXPECT_EQ(passes[1].blend.band[2], 0.0);
  OutputDef folded = output_showing({0, 0, 400, 300});
  folded.corners = {0, 0, 400, 300, 400, 0, 0, 300};
  const Outputs one_folded({folded, output_showing({400, 0, 400, 300})},
                           {SDL_Rect{0, 0, 400, 300}, SDL_Rect{400, 0, 400, 300}}, 800.0f, 300.0f);
  const std::vector<OutputPass> left = one_folded.passes(1.0);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].left, 400);
}

// set_value's text: TOML floats, so a whole number gets its ".0".
TEST(TomlText, ANumberListIsBracketedCommaSeparatedFloats) {
  EXPECT_EQ(toml_number_list({}), "[]");
  EXPECT_EQ(toml_number_list({3}), "[3.0]");
  EXPECT_EQ(toml_number_list({-2, 0.25, 1e20}), "[-2.0, 0.25, 1e+20]");
}

// ---- KeyTrickle: one press and one release of a key a frame (ImGui 1.86) ----------------

SDL_Event key_event(Uint32 type, SDL_Scancode code) {
  SDL_Event e{};
  e.type = type;
  e.key.keysym.scancode = code;
  return e;
}

SDL_Event text_event(char c) {
  SDL_Event e{};
  e.type = SDL_TEXTINPUT;
  e.text.text[0] = c;
  return e;
}

std::string kinds(const std::vector<SDL_Event>& events) {
  std::string s;
  for (const SDL_Event& e : events) {
    if (e.type == SDL_KEYDOWN) s += "d" + std::to_string(static_cast<int>(e.key.keysym.scancode)) + " ";
    if (e.type == SDL_KEYUP) s += "u" + std::to_string(static_cast<int>(e.key.keysym.scancode)) + " ";
    if (e.type == SDL_TEXTINPUT) s += std::string("t") + e.text.text[0] + " ";
    if (e.type == SDL_MOUSEMOTION) s += "m ";
  }
  return s;
}

// Enter pressed and released between two frames (xdotool's `key Return`, or a person on a
// slow frame): the press this frame, the release the next, so ImGui sees Enter held once.
TEST(KeyTrickle, AReleaseInThePressesFrameWaitsForTheNext) {
  KeyTrickle trickle;
  const SDL_Scancode enter = SDL_SCANCODE_RETURN;
  EXPECT_EQ(kinds(trickle.frame({key_event(SDL_KEYDOWN, enter), key_event(SDL_KEYUP, enter)})), "d40 ");
  EXPECT_EQ(trickle.held(), 1u);
  EXPECT_EQ(kinds(trickle.frame({})), "u40 ");
  EXPECT_EQ(trickle.held(), 0u);
}

// "12" and Enter typed within one frame: one key's press and release a frame, in order,
// with each character where it was typed; the mouse is not held back.
TEST(KeyTrickle, KeysTypedWithinOneFrameComeOutInOrderOneTransitionAFrame) {
  KeyTrickle trickle;
  const SDL_Scancode one = SDL_SCANCODE_1, two = SDL_SCANCODE_2, enter = SDL_SCANCODE_RETURN;
  SDL_Event motion{};
  motion.type = SDL_MOUSEMOTION;
  std::string all;
  std::string first = kinds(trickle.frame({key_event(SDL_KEYDOWN, one), text_event('1'), key_event(SDL_KEYUP, one),
                                           key_event(SDL_KEYDOWN, two), text_event('2'), key_event(SDL_KEYUP, two),
                                           motion, key_event(SDL_KEYDOWN, enter), key_event(SDL_KEYUP, enter)}));
  EXPECT_EQ(first, "d30 t1 m ");
  all += first;
  for (int frame = 0; frame < 5 && trickle.held() > 0; ++frame) all += kinds(trickle.frame({}));
  EXPECT_EQ(all, "d30 t1 m u30 d31 t2 u31 d40 u40 ");
  EXPECT_EQ(trickle.held(), 0u);
}

// A key held across frames, as a person holds it, passes as it came.
// Only the keyboard is held back: the window's events, a quit and the mouse's buttons and
// wheel that come after a held release pass in their own frame, the release's text held.
TEST(KeyTrickle, WhatIsNotTheKeyboardIsNeverHeldBack) {
  KeyTrickle trickle;
  const SDL_Scancode a = SDL_SCANCODE_A;
  std::vector<SDL_Event> polled = {key_event(SDL_KEYDOWN, a), key_event(SDL_KEYUP, a), text_event('a')};
  for (const Uint32 type : {Uint32{SDL_WINDOWEVENT}, Uint32{SDL_QUIT}, Uint32{SDL_MOUSEBUTTONDOWN},
                            Uint32{SDL_MOUSEWHEEL}, Uint32{SDL_SYSWMEVENT}}) {
    SDL_Event other{};
    other.type = type;
    polled.push_back(other);
  }
  const std::vector<SDL_Event>& now = trickle.frame(polled);
  ASSERT_EQ(now.size(), 6u);
  EXPECT_EQ(now[0].type, static_cast<Uint32>(SDL_KEYDOWN));
  EXPECT_EQ(now[1].type, static_cast<Uint32>(SDL_WINDOWEVENT));
  EXPECT_EQ(now[5].type, static_cast<Uint32>(SDL_SYSWMEVENT));
  EXPECT_EQ(trickle.held(), 2u) << "the release and its text";
  EXPECT_EQ(kinds(trickle.frame({})), "u4 ta ");
}

TEST(KeyTrickle, APressAndAReleaseInDifferentFramesPassAtOnce) {
  KeyTrickle trickle;
  EXPECT_EQ(kinds(trickle.frame({key_event(SDL_KEYDOWN, SDL_SCANCODE_H)})), "d11 ");
  EXPECT_EQ(kinds(trickle.frame({key_event(SDL_KEYUP, SDL_SCANCODE_H), key_event(SDL_KEYDOWN, SDL_SCANCODE_G)})),
            "u11 d10 ");
  EXPECT_EQ(trickle.held(), 0u);
}

// A flood of key events is let through whole rather than held frame after frame.
TEST(KeyTrickle, MoreThanItHoldsPassesAtOnce) {
  KeyTrickle trickle;
  std::vector<SDL_Event> flood;
  for (std::size_t i = 0; i < KeyTrickle::kMaxHeld; ++i) {
    flood.push_back(key_event(SDL_KEYDOWN, SDL_SCANCODE_A));
    flood.push_back(key_event(SDL_KEYUP, SDL_SCANCODE_A));
  }
  EXPECT_EQ(trickle.frame(flood).size(), flood.size());
  EXPECT_EQ(trickle.held(), 0u);
}

// Up to kMaxHeld events a frame are trickled; one more and the frame passes whole. What
// is held includes text being composed (SDL_TEXTEDITING), but never the mouse.
TEST(KeyTrickle, ItHoldsBackUpToItsLimitAndTextEditingWithTheKeys) {
  auto batch = [](std::size_t size) {
    std::vector<SDL_Event> events = {key_event(SDL_KEYDOWN, SDL_SCANCODE_A), key_event(SDL_KEYUP, SDL_SCANCODE_A)};
    SDL_Event motion{};
    motion.type = SDL_MOUSEMOTION;
    while (events.size() < size) events.push_back(motion);
    return events;
  };
  KeyTrickle at_limit;
  EXPECT_EQ(at_limit.frame(batch(KeyTrickle::kMaxHeld)).size(), KeyTrickle::kMaxHeld - 1);
  EXPECT_EQ(at_limit.held(), 1u);
  KeyTrickle over;
  EXPECT_EQ(over.frame(batch(KeyTrickle::kMaxHeld + 1)).size(), KeyTrickle::kMaxHeld + 1);
  EXPECT_EQ(over.held(), 0u);
  KeyTrickle editing;
  SDL_Event composing{};
  composing.type = SDL_TEXTEDITING;
  SDL_Event motion{};
  motion.type = SDL_MOUSEMOTION;
  EXPECT_EQ(kinds(editing.frame(
                {key_event(SDL_KEYDOWN, SDL_SCANCODE_A), key_event(SDL_KEYUP, SDL_SCANCODE_A), composing, motion})),
            "d4 m ");
  EXPECT_EQ(editing.held(), 2u);
}

// --- write_png ----------------------------------------------------------------------

RgbImage counting_image(int w, int h) {
  RgbImage image;
  image.width = w;
  image.height = h;
  for (int i = 0; i < w * h * 3; ++i) image.pixels.push_back(static_cast<std::uint8_t>(17 * i + 3));
  return image;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Each pixel comes back where it was (rows top to bottom, a width that is not the height,
// so the stride shows), and the same pixels always give the same bytes.
TEST(PngFile, WritesEachPixelWhereItWasAndTheSameBytesEachTime) {
  for (const auto& [w, h] : {std::pair{1, 1}, std::pair{3, 2}, std::pair{2, 5}}) {
    const RgbImage image = counting_image(w, h);
    const std::string path = testing::output_path("png_" + std::to_string(w) + "x" + std::to_string(h));
    std::string error;
    ASSERT_TRUE(write_png(image, path, error)) << error;
    const std::optional<RgbImage> back = testing::load_png(path);
    ASSERT_TRUE(back.has_value()) << path;
    EXPECT_EQ(back->width, w);
    EXPECT_EQ(back->height, h);
    EXPECT_EQ(back->pixels, image.pixels) << w << " x " << h;
    const std::string first = file_bytes(path);
    ASSERT_TRUE(write_png(image, path, error)) << error;
    EXPECT_EQ(file_bytes(path), first);
  }
}

// An image with no pixels, a negative size or a pixel buffer that is not width × height × 3
// bytes is refused before the encoder sees it, with the path in the error, and no file is
// left; an unwritable path is refused naming it.
TEST(PngFile, RefusesAnEmptyOrInconsistentImageAndAnUnwritablePath) {
  const std::string path = testing::output_path("png_refused");
  auto refusal = [&](const RgbImage& image) {
    std::filesystem::remove(path);
    std::string error;
    const bool written = write_png(image, path, error);
    EXPECT_FALSE(std::filesystem::exists(path));
    return written ? std::string("written") : error;
  };
  const std::string inconsistent = "cannot write PNG " + path + ": empty or inconsistent image";
  EXPECT_EQ(refusal(RgbImage{}), inconsistent);
  EXPECT_EQ(refusal(counting_image(0, 4)), inconsistent);
  EXPECT_EQ(refusal(counting_image(4, 0)), inconsistent);
  RgbImage negative = counting_image(2, 3);
  negative.height = -3;
  EXPECT_EQ(refusal(negative), inconsistent);
  negative = counting_image(2, 3);
  negative.width = -2;
  EXPECT_EQ(refusal(negative), inconsistent);
  negative.height = -3;
  EXPECT_EQ(refusal(negative), inconsistent) << "both negative: width x height x 3 is the buffer's size";
  RgbImage short_one = counting_image(3, 2);
  short_one.pixels.pop_back();
  EXPECT_EQ(refusal(short_one), inconsistent);
  RgbImage long_one = counting_image(3, 2);
  long_one.pixels.push_back(0);
  EXPECT_EQ(refusal(long_one), inconsistent);

  std::string error;
  EXPECT_FALSE(write_png(counting_image(2, 2), "/nonexistent-dir/x.png", error));
  EXPECT_NE(error.find("/nonexistent-dir/x.png"), std::string::npos) << error;
}

}  // namespace
}  // namespace curtain::render
