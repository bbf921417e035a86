#include "outputs.hpp"

#include <imgui.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

#include "imgui_color.hpp"
#include "input_overlay_draw.hpp"
#include "platform.hpp"

namespace curtain::render {
namespace {

constexpr float kGrabReachPx = 16.0f;  // a press this near a handle takes it
// Warp mode's drawing: the aimed output's outline, its handles, the help under them.
constexpr Color kOutlineColor = to_color({255, 200, 0});
constexpr Color kCornerColor = to_color({255, 60, 200});
constexpr Color kGridPointColor = to_color({0, 220, 255});
constexpr Color kBlack = to_color({0, 0, 0});
constexpr Color kWhite = to_color({255, 255, 255});

std::optional<int> find_display(const OutputDef& def) {
  const int count = SDL_GetNumVideoDisplays();
  if (def.display_name.empty()) return def.display < count ? std::optional<int>(def.display) : std::nullopt;
  for (int i = 0; i < count; ++i) {
    const char* name = SDL_GetDisplayName(i);
    if (name != nullptr && def.display_name == name) return i;
  }
  return std::nullopt;
}

double distance(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The corners of `def` in its `size` px (the letterboxed ones when it gives none).
std::vector<double> corners_in_size(const OutputDef& def, const Warp& warp) {
  if (def.corners.size() == 8) return def.corners;
  const double sx = warp.width / static_cast<double>(def.size[0]), sy = warp.height / static_cast<double>(def.size[1]);
  std::vector<double> out;
  for (const Point2& c : warp.corners) {
    out.push_back(c.x / sx);
    out.push_back(c.y / sy);
  }
  return out;
}

}  // namespace

bool place_outputs(const std::vector<OutputDef>& outputs, std::vector<SDL_Rect>& rects, std::string& error) {
  rects.clear();
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const OutputDef& def = outputs[i];
    const std::string key = "render.output." + std::to_string(i) + ".display";
    const std::optional<int> display = find_display(def);
    SDL_Rect bounds{};
    if (!display || SDL_GetDisplayBounds(*display, &bounds) != 0) {
      error = key + " = " + (def.display_name.empty() ? std::to_string(def.display) : "\"" + def.display_name + "\"") +
              " is not a display here; the displays are: " + list_displays();
      return false;
    }
    SDL_Rect r = bounds;
    if (def.display_rect.size() == 4) {
      r = SDL_Rect{bounds.x + static_cast<int>(std::lround(def.display_rect[0])),
                   bounds.y + static_cast<int>(std::lround(def.display_rect[1])),
                   static_cast<int>(std::lround(def.display_rect[2])),
                   static_cast<int>(std::lround(def.display_rect[3]))};
      if (r.x + r.w > bounds.x + bounds.w || r.y + r.h > bounds.y + bounds.h || r.w < 1 || r.h < 1) {
        error = "render.output." + std::to_string(i) + ".display_rect does not fit display " +
                std::to_string(*display) + " (" + std::to_string(bounds.w) + "x" + std::to_string(bounds.h) + ")";
        return false;
      }
    }
    rects.push_back(r);
  }
  return true;
}

std::string toml_number_list(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, values[i]).ptr;
    std::string number(text, end);
    if (number.find_first_of(".e") == std::string::npos) number += ".0";
    out += (i ? ", " : "") + number;
  }
  return out + "]";
}

Outputs::Outputs(const std::vector<OutputDef>& defs, std::vector<SDL_Rect> rects, float world_w, float world_h)
    : defs_(defs), rects_(std::move(rects)), world_w_(world_w), world_h_(world_h) {}

void Outputs::apply(const std::vector<OutputDef>& defs, std::vector<SDL_Rect> rects) {
  // What warp mode sent comes back unchanged: the handle stays selected for the next nudge.
  const bool same = defs == defs_ && rects.size() == rects_.size() &&
                    std::equal(rects.begin(), rects.end(), rects_.begin(), [](const SDL_Rect& a, const SDL_Rect& b) {
                      return a.x == b.x && a.y == b.y && a.w == b.w && a.h == b.h;
                    });
  if (same) return;
  defs_ = defs;
  rects_ = std::move(rects);
  if (active_ >= defs_.size()) active_ = 0;
  selected_.reset();
  dragging_ = false;
}

SDL_Rect Outputs::bounds() const {
  SDL_Rect u = rects_.empty() ? SDL_Rect{0, 0, 1, 1} : rects_[0];
  for (const SDL_Rect& r : rects_) SDL_UnionRect(&u, &r, &u);
  return u;
}

std::optional<Warp> Outputs::warp_of(std::size_t i, double ppp) const {
  const SDL_Rect& r = rects_[i];
  std::string error;
  return resolve_warp(defs_[i], world_w_, world_h_, static_cast<int>(std::lround(r.w * ppp)),
                      static_cast<int>(std::lround(r.h * ppp)), error);
}

std::vector<OutputPass> Outputs::passes(double ppp) const {
  const SDL_Rect u = bounds();
  const std::vector<EdgeBlend> blends = edge_blends(defs_, world_w_, world_h_);
  std::vector<OutputPass> out;
  for (std::size_t i = 0; i < defs_.size(); ++i) {
    std::optional<Warp> warp = warp_of(i, ppp);
    if (!warp) continue;  // the config refuses such a warp; nothing to draw
    OutputPass pass;
    pass.left = static_cast<int>(std::lround((rects_[i].x - u.x) * ppp));
    pass.top = static_cast<int>(std::lround((rects_[i].y - u.y) * ppp));
    pass.warp = std::move(*warp);
    pass.blend = blends[i];
    pass.test_pattern = warp_mode_;
    out.push_back(std::move(pass));
  }
  return out;
}

std::optional<Point2> Outputs::world_to_window(std::size_t i, Point2 world, double ppp) const {
  const std::optional<Warp> warp = warp_of(i, ppp);
  if (!warp) return std::nullopt;
  const Rect2& r = warp->world;
  if (world.x < r.x || world.y < r.y || world.x > r.right() || world.y > r.bottom()) return std::nullopt;
  const SDL_Rect u = bounds();
  const Point2 p = warp->world_to_output(world);
  return Point2{p.x + (rects_[i].x - u.x) * ppp, p.y + (rects_[i].y - u.y) * ppp};
}

std::optional<std::size_t> Outputs::output_at(Point2 px, double ppp) const {
  const SDL_Rect u = bounds();
  for (std::size_t i = 0; i < rects_.size(); ++i) {
    const double x = px.x / ppp + u.x, y = px.y / ppp + u.y;
    const SDL_Rect& r = rects_[i];
    if (x >= r.x && y >= r.y && x < r.x + r.w && y < r.y + r.h) return i;
  }
  return std::nullopt;
}

std::optional<Point2> Outputs::window_to_world(Point2 px, double ppp) const {
  const std::optional<std::size_t> i = output_at(px, ppp);
  if (!i) return std::nullopt;
  const std::optional<Warp> warp = warp_of(*i, ppp);
  if (!warp) return std::nullopt;
  const SDL_Rect u = bounds();
  const Point2 local{px.x - (rects_[*i].x - u.x) * ppp, px.y - (rects_[*i].y - u.y) * ppp};
  const std::optional<Point2> uv = warp->unmap(local);
  if (!uv) return std::nullopt;
  return Point2{warp->world.x + uv->x * warp->world.w, warp->world.y + uv->y * warp->world.h};
}

std::vector<std::pair<Outputs::Handle, Point2>> Outputs::handles(std::size_t i, double ppp) const {
  std::vector<std::pair<Handle, Point2>> out;
  const std::optional<Warp> warp = warp_of(i, ppp);
  if (!warp) return out;
  const SDL_Rect u = bounds();
  const Point2 origin{(rects_[i].x - u.x) * ppp, (rects_[i].y - u.y) * ppp};
  for (int k = 0; k < 4; ++k) {
    const Point2& c = warp->corners[static_cast<std::size_t>(k)];
    out.push_back({Handle{true, k}, Point2{c.x + origin.x, c.y + origin.y}});
  }
  if (defs_[i].grid_size.size() != 2) return out;
  for (int j = 0; j < warp->rows; ++j) {
    for (int g = 0; g < warp->columns; ++g) {
      const bool corner = (g == 0 || g == warp->columns - 1) && (j == 0 || j == warp->rows - 1);
      if (corner) continue;  // the pin's corners are the grid's
      const Point2 p = warp->grid_point(g, j);
      out.push_back({Handle{false, j * warp->columns + g}, Point2{p.x + origin.x, p.y + origin.y}});
    }
  }
  return out;
}

void Outputs::toggle_warp_mode(Point2 mouse_px, double ppp) {
  warp_mode_ = !warp_mode_;
  selected_.reset();
  dragging_ = false;
  if (warp_mode_) active_ = output_at(mouse_px, ppp).value_or(active_ < defs_.size() ? active_ : 0);
}

bool Outputs::move_handle(Point2 px, double ppp, std::vector<WindowEvent>& out, bool send_now) {
  if (!selected_ || active_ >= defs_.size()) return false;
  const std::optional<Warp> warp = warp_of(active_, ppp);
  if (!warp) return false;
  const SDL_Rect u = bounds();
  const Point2 local{px.x - (rects_[active_].x - u.x) * ppp, px.y - (rects_[active_].y - u.y) * ppp};
  OutputDef next = defs_[active_];
  const double sx = warp->width / static_cast<double>(next.size[0]),
               sy = warp->height / static_cast<double>(next.size[1]);
  const bool has_grid = next.grid_size.size() == 2;
  if (selected_->corner) {
    next.corners = corners_in_size(next, *warp);
    next.corners[static_cast<std::size_t>(2 * selected_->index)] = local.x / sx;
    next.corners[static_cast<std::size_t>(2 * selected_->index + 1)] = local.y / sy;
    if (has_grid) {
      // The grid's points stay where they are on the picture (in content space), as the
      // corners carry them along: their offsets from the new pin are written again.
      std::string error;
      OutputDef pin_only = next;
      pin_only.grid.clear();
      std::optional<Warp> moved = resolve_warp(pin_only, world_w_, world_h_, warp->width, warp->height, error);
      if (!moved) return false;
      moved->content = warp->content;
      next.grid = moved->grid_offsets(sx, sy);
    }
  } else {
    const std::optional<Homography> inverse = warp->pin.inverse();
    if (!inverse) return false;
    Warp moved = *warp;
    moved.content[static_cast<std::size_t>(selected_->index)] = inverse->apply(local);
    next.grid = moved.grid_offsets(sx, sy);
  }
  std::string key;
  if (!warp_problem(next, world_w_, world_h_, key).empty()) return false;
  defs_[active_] = std::move(next);
  if (send_now) send(out, selected_->corner);
  return true;
}

void Outputs::send(std::vector<WindowEvent>& out, bool corners) const {
  const OutputDef& def = defs_[active_];
  const std::string p = "render.output." + std::to_string(active_) + ".";
  auto set = [&](const std::string& leaf, const std::vector<double>& values) {
    WindowEvent e;
    e.kind = WindowEvent::Kind::set_value;
    e.key = p + leaf;
    e.value = toml_number_list(values);
    out.push_back(std::move(e));
  };
  if (corners) set("corners", def.corners);
  if (!def.grid.empty()) set("grid", def.grid);
}

bool Outputs::handle(const SDL_Event& event, double ppp, std::vector<WindowEvent>& out) {
  if (!warp_mode_) return false;
  switch (event.type) {
    case SDL_MOUSEBUTTONDOWN: {
      if (event.button.button != SDL_BUTTON_LEFT) return true;
      const Point2 px{event.button.x * ppp, event.button.y * ppp};
      if (const auto under = output_at(px, ppp); under && *under != active_) {
        active_ = *under;
        selected_.reset();
      }
      double best = kGrabReachPx * ppp;
      for (const auto& [handle, at] : handles(active_, ppp)) {
        if (const double d = distance(at, px); d <= best) {
          best = d;
          selected_ = handle;
          grab_ = Point2{at.x - px.x, at.y - px.y};
          dragging_ = true;
          dragged_ = false;
        }
      }
      return true;
    }
    case SDL_MOUSEMOTION:
      if (dragging_) {
        const Point2 px{event.motion.x * ppp + grab_.x, event.motion.y * ppp + grab_.y};
        dragged_ = move_handle(px, ppp, out, false) || dragged_;
      }
      return true;
    case SDL_MOUSEBUTTONUP:
      if (dragging_ && dragged_) send(out, selected_->corner);
      dragging_ = false;
      return true;
    case SDL_KEYDOWN: {
      const SDL_Keycode code = event.key.keysym.sym;
      if (code == SDLK_TAB) {
        const auto all = handles(active_, ppp);
        if (all.empty()) return true;
        std::size_t next = 0;
        for (std::size_t k = 0; k < all.size(); ++k) {
          if (selected_ && all[k].first.corner == selected_->corner && all[k].first.index == selected_->index) {
            next = (k + 1) % all.size();
          }
        }
        selected_ = all[next].first;
        return true;
      }
      int dx = 0, dy = 0;
      if (code == SDLK_LEFT) dx = -1;
      if (code == SDLK_RIGHT) dx = 1;
      if (code == SDLK_UP) dy = -1;
      if (code == SDLK_DOWN) dy = 1;
      if (dx == 0 && dy == 0) return false;
      if (!selected_) return true;
      const int step = (event.key.keysym.mod & KMOD_SHIFT) != 0 ? 10 : 1;
      for (const auto& [handle, at] : handles(active_, ppp)) {
        if (handle.corner == selected_->corner && handle.index == selected_->index) {
          move_handle(Point2{at.x + dx * step, at.y + dy * step}, ppp, out, true);
          break;
        }
      }
      return true;
    }
    default:
      return false;
  }
}

void Outputs::draw_handles(double ppp) const {
  if (!warp_mode_ || active_ >= defs_.size()) return;
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  const SDL_Rect u = bounds();
  const SDL_Rect& r = rects_[active_];
  const ImVec2 top_left(static_cast<float>(r.x - u.x), static_cast<float>(r.y - u.y));
  draw->AddRect(top_left, ImVec2(top_left.x + static_cast<float>(r.w), top_left.y + static_cast<float>(r.h)),
                to_imgui(kOutlineColor), 0, 0, 2);
  for (const auto& [handle, at] : handles(active_, ppp)) {
    const ImVec2 p(static_cast<float>(at.x / ppp), static_cast<float>(at.y / ppp));
    const bool chosen = selected_ && handle.corner == selected_->corner && handle.index == selected_->index;
    const float radius = handle.corner ? 10.0f : 6.0f;
    const ImU32 color = to_imgui(handle.corner ? kCornerColor : kGridPointColor);
    if (chosen) draw->AddCircleFilled(p, radius, color);
    draw->AddCircle(p, radius, color, 0, 2);
    draw->AddCircle(p, radius + 2, to_imgui(kBlack), 0, 1);
  }
  char help[160];
  std::snprintf(help, sizeof help,
                "warp mode: output %zu   drag a handle; arrows 1 px, Shift 10; Tab next; s saves; w leaves", active_);
  const ImVec2 at(top_left.x + 8, top_left.y + 8);
  const ImVec2 size = ImGui::CalcTextSize(help);
  draw->AddRectFilled(ImVec2(at.x - 3, at.y - 2), ImVec2(at.x + size.x + 3, at.y + size.y + 2),
                      to_imgui(kBlack, 200.0f / 255.0f));
  draw->AddText(at, to_imgui(kWhite), help);
}

void Outputs::draw_input_overlay(const InputOverlay& overlay, double ppp) const {
  for (std::size_t i = 0; i < defs_.size(); ++i) {
    const WorldToScreen to_screen = [this, i, ppp](const std::array<float, 2>& world) {
      const std::optional<Point2> p = world_to_window(i, Point2{world[0], world[1]}, ppp);
      if (!p) return ImVec2(NAN, NAN);
      return ImVec2(static_cast<float>(p->x / ppp), static_cast<float>(p->y / ppp));
    };
    render::draw_input_overlay(overlay, to_screen, i == 0);
  }
}

RgbImage Outputs::crop(const RgbImage& frame, std::size_t i, double ppp) const {
  const SDL_Rect u = bounds();
  const int left = static_cast<int>(std::lround((rects_[i].x - u.x) * ppp));
  const int top = static_cast<int>(std::lround((rects_[i].y - u.y) * ppp));
  RgbImage out;
  out.width = std::clamp(static_cast<int>(std::lround(rects_[i].w * ppp)), 0, std::max(frame.width - left, 0));
  out.height = std::clamp(static_cast<int>(std::lround(rects_[i].h * ppp)), 0, std::max(frame.height - top, 0));
  out.pixels.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3);
  const auto row = static_cast<std::size_t>(out.width) * 3;
  for (int y = 0; y < out.height; ++y) {
    std::memcpy(&out.pixels[static_cast<std::size_t>(y) * row],
                &frame.pixels[(static_cast<std::size_t>(top + y) * static_cast<std::size_t>(frame.width) +
                               static_cast<std::size_t>(left)) *
                              3],
                row);
  }
  return out;
}

}  // namespace curtain::render
