// The Window: SDL platform + GL cloth renderer + ImGui overlays, wired the way Dear
// ImGui's SDL2 + OpenGL3 example wires them. Each part lives in its own file; this one
// only sequences them per frame and turns key commands into events or local toggles.
#include "curtain/render/window.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "cloth_renderer.hpp"
#include "curtain/render/cloth_images.hpp"
#include "curtain/render/png_file.hpp"
#include "gl_api.hpp"
#include "key_trickle.hpp"
#include "output_raster.hpp"
#include "output_renderer.hpp"
#include "outputs.hpp"
#include "overlays.hpp"
#include "platform.hpp"
#include "style.hpp"

namespace curtain::render {
namespace {

// Where KHR_debug messages go; the window owns it and hands GL its address.
struct DebugLog {
  std::uint64_t errors = 0;
  std::string first_error;
};

void APIENTRY on_gl_debug_message(GLenum /*source*/, GLenum type, GLuint /*id*/, GLenum /*severity*/, GLsizei length,
                                  const GLchar* message, const void* user) {
  if (type != GL_DEBUG_TYPE_ERROR && type != GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR) return;
  // GL passes the user pointer back as const; it is the window's own mutable log.
  auto* log = static_cast<DebugLog*>(const_cast<void*>(user));
  if (log->errors++ == 0) {
    log->first_error = length >= 0 ? std::string(message, static_cast<std::size_t>(length)) : std::string(message);
  }
}

std::string gl_string(const GlApi& gl, GLenum name) {
  const auto* text = reinterpret_cast<const char*>(gl.GetString(name));
  return text != nullptr ? text : "";
}

class SdlGlWindow final : public Window {
 public:
  SdlGlWindow(const RenderDef& def, float world_w, float world_h, std::unique_ptr<Platform> platform)
      : def_(def),
        style_(resolve_style(def)),
        quit_key_(parse_quit_key(def.quit_key)),
        visible_{def.hud, def.panel},
        world_w_(world_w),
        world_h_(world_h),
        platform_(std::move(platform)) {}

  bool start(const OpenOptions& options, std::string& error) {
    if (!load_gl_api(&Platform::gl_proc, gl_, error)) return false;
    GLint major = 0, minor = 0;
    gl_.GetIntegerv(GL_MAJOR_VERSION, &major);
    gl_.GetIntegerv(GL_MINOR_VERSION, &minor);
    if (major * 10 + minor < 33) {
      error = "OpenGL 3.3 is needed, the context offers " + gl_string(gl_, GL_VERSION);
      return false;
    }
    if (options.gl_debug && gl_.DebugMessageCallback != nullptr) {
      gl_.Enable(GL_DEBUG_OUTPUT);
      gl_.Enable(GL_DEBUG_OUTPUT_SYNCHRONOUS);  // the callback runs on this thread, in order
      gl_.DebugMessageCallback(&on_gl_debug_message, &debug_log_);
      debug_output_ = true;
    }
    renderer_ = ClothRenderer::create(gl_, error);
    if (renderer_ == nullptr) return false;
    // The images are read before the first frame (or taken from the config's check,
    // which read them): a window never shows a curtain without the image its config names.
    if (!images_.load(def_, image_limits(def_), error, options.images)) return false;
    renderer_->set_images(images_);
    overlays_ = Overlays::create(platform_->window(), platform_->gl_context(), error);
    if (overlays_ == nullptr) return false;
    if (!def_.outputs.empty() && !start_outputs(error)) return false;
    collect_gl_errors();  // setup counts too: an error here is as real as one in a frame
    return true;
  }

  ~SdlGlWindow() override {
    if (!lost_) return;
    // Every part would call SDL or GL to free itself, and so write to a dead server.
    // Left to the process's exit, once: the window is never opened again after this.
    (void)renderer_.release();
    (void)overlays_.release();
    (void)platform_.release();
  }

  void poll(std::vector<WindowEvent>& out) override {
    if (lost_ || display_lost(out)) return;
    // Panel edits were made during the last draw, so they come first.
    out.insert(out.end(), panel_edits_.begin(), panel_edits_.end());
    panel_edits_.clear();

    bool quit = false;
    polled_.clear();
    SDL_Event next;
    while (SDL_PollEvent(&next) != 0) polled_.push_back(next);
    // ImGui gets at most one press and one release of a key a frame (key_trickle.hpp); the
    // app's own keys and the mouse are read as they came.
    for (const SDL_Event& event : key_trickle_.frame(polled_)) overlays_->process_event(event);
    for (const SDL_Event& event : polled_) {
      if (outputs_ && !overlays_own(event) && outputs_->handle(event, platform_->px_per_point(), out)) continue;
      switch (event.type) {
        case SDL_QUIT:
          quit = true;
          break;
        case SDL_WINDOWEVENT:
          if (event.window.event == SDL_WINDOWEVENT_CLOSE) quit = true;
          if (event.window.event == SDL_WINDOWEVENT_FOCUS_LOST) mouse_.cancel();
          break;
        case SDL_KEYDOWN:
          if (!overlays_->wants_keyboard()) on_key(key_command(event.key, quit_key_), quit, out);
          break;
        case SDL_MOUSEBUTTONDOWN:
          // A press on the panel belongs to it, and so does the drag it starts.
          mouse_.handle(event, overlays_->owns_press(event.button.x, event.button.y));
          break;
        case SDL_MOUSEMOTION:
        case SDL_MOUSEBUTTONUP:
          mouse_.handle(event, false);
          break;
        default:
          break;
      }
    }
    // SDL keeps the flags up to date from SDL_WINDOWEVENT_HIDDEN, SHOWN, MINIMIZED and
    // RESTORED (EXPOSED follows SHOWN); the flags are the one place to read them from.
    shown_ = platform_->visible();
    if (outputs_) {
      mouse_.finish_poll(output_mouse(), platform_->px_per_point(), out);
    } else {
      mouse_.finish_poll(letterbox(), platform_->px_per_point(), out);
    }
    if (images_.collect(image_problems_)) renderer_->set_images(images_);
    if (quit) out.push_back(WindowEvent{});  // Kind::quit, once however many asked
    display_lost(out);                       // the events were read from a connection that may have died since
  }

  void draw(const sim::ClothView& view, const HudInfo& hud, const TuningValues& tuning) override {
    if (!shown_ || lost_) return;
    // The drawable's size is read every frame (SDL_GL_GetDrawableSize): fullscreen, a
    // window manager or the user may have resized it since the last one.
    const Letterbox box = outputs_ ? Letterbox{} : letterbox();  // outputs draw markers and overlays warped
    renderer_->upload(view, style_);
    if (outputs_) keep_markers(view);
    overlays_->build(view, hud, tuning, box, style_, visible_, panel_edits_, [&] {
      if (!outputs_) return;
      outputs_->draw_input_overlay(hud.input, platform_->px_per_point());
      outputs_->draw_handles(platform_->px_per_point());
    });
    render_frame(box);
    collect_gl_errors();
    if (platform_->display_lost()) return;  // the next poll says so
    platform_->swap();
    has_frame_ = true;
    ++frames_drawn_;
  }

  bool visible() const override { return shown_; }
  std::uint64_t frames_drawn() const override { return frames_drawn_; }

  bool screenshot(const std::string& png_path, std::string& error) override {
    if (lost_) {
      error = "the display is gone";
      return false;
    }
    if (!has_frame_) {
      error = "no frame has been drawn yet";
      return false;
    }
    // After a swap the back buffer's contents are undefined, so draw the last frame again
    // (same VBO, same ImGui draw data) and read it before any swap. This costs nothing in
    // frames without a screenshot, unlike rendering every frame into a texture.
    const Letterbox box = outputs_ ? Letterbox{} : letterbox();
    render_frame(box);
    const auto [w, h] = platform_->framebuffer_size();
    RgbImage image;
    image.width = w;
    image.height = h;
    image.pixels.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
    std::vector<std::uint8_t> bottom_up(image.pixels.size());
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);  // RGB rows are not 4-byte multiples
    gl_.ReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data());
    collect_gl_errors();
    // GL's rows go bottom to top, PNG's top to bottom.
    const std::size_t row = static_cast<std::size_t>(w) * 3;
    for (int y = 0; y < h; ++y) {
      std::memcpy(&image.pixels[static_cast<std::size_t>(y) * row],
                  &bottom_up[static_cast<std::size_t>(h - 1 - y) * row], row);
    }
    if (!outputs_) return write_png(image, png_path, error);
    for (std::size_t i = 0; i < outputs_->count(); ++i) {
      const RgbImage output = outputs_->crop(image, i, platform_->px_per_point());
      if (!write_png(output, output_png_path(png_path, i, outputs_->count()), error)) return false;
    }
    return true;
  }

  void apply(const RenderDef& def) override {
    if (lost_) return;
    platform_->apply(def, def_);
    // Only a changed setting overrides what the keys toggled since.
    if (def.hud != def_.hud) visible_.hud = def.hud;
    if (def.panel != def_.panel) visible_.panel = def.panel;
    style_ = resolve_style(def);
    quit_key_ = parse_quit_key(def.quit_key);
    def_ = def;
    // A changed image is read on the loader thread; the cloth keeps the last good one
    // until it is ready, and for good when it cannot be read.
    images_.request(def, image_limits(def));
    apply_outputs(def);
  }

  std::vector<std::string> take_image_problems() override {
    std::vector<std::string> out;
    out.swap(image_problems_);
    return out;
  }

  std::vector<std::string> take_output_problems() override {
    std::vector<std::string> out;
    out.swap(output_problems_);
    return out;
  }

  std::uint64_t gl_errors() const override { return gl_errors_; }
  std::array<int, 2> size() const override { return lost_ ? std::array<int, 2>{0, 0} : platform_->framebuffer_size(); }

  WindowDiagnostics diagnostics() const override {
    WindowDiagnostics d;
    d.video_driver = platform_->video_driver();
    d.gl_renderer = gl_string(gl_, GL_RENDERER);
    d.gl_version = gl_string(gl_, GL_VERSION);
    d.debug_output = debug_output_;
    d.debug_errors = debug_log_.errors;
    d.first_debug_error = debug_log_.first_error;
    d.image_error = images_.problem();
    d.images_loading = images_.loading();
    return d;
  }

 private:
  // Once the display is gone: one display_lost event, and no SDL or GL call ever after.
  bool display_lost(std::vector<WindowEvent>& out) {
    if (lost_ || !platform_->display_lost()) return lost_;
    lost_ = true;
    shown_ = false;
    WindowEvent e;
    e.kind = WindowEvent::Kind::display_lost;
    out.push_back(e);
    return true;
  }

  Letterbox letterbox() const {
    const auto [w, h] = platform_->framebuffer_size();
    return Letterbox::fit(world_w_, world_h_, w, h);
  }

  void render_frame(const Letterbox& box) {
    const auto [w, h] = platform_->framebuffer_size();
    if (outputs_) {
      output_renderer_->set_outputs(outputs_->passes(platform_->px_per_point()));
      output_renderer_->draw(*renderer_, markers_, style_, w, h, platform_->px_per_point());
    } else {
      renderer_->draw(box, w, h, style_, platform_->px_per_point());
    }
    overlays_->render();
  }

  // A press on the panel and keys typed into it are the panel's, not warp mode's.
  bool overlays_own(const SDL_Event& event) const {
    if (event.type == SDL_MOUSEBUTTONDOWN) return overlays_->owns_press(event.button.x, event.button.y);
    return event.type == SDL_KEYDOWN && overlays_->wants_keyboard();
  }

  // [[render.output]] tables (outputs.hpp): one borderless window over their displays.
  bool start_outputs(std::string& error) {
    std::vector<SDL_Rect> rects;
    if (!place_outputs(def_.outputs, rects, error)) return false;
    outputs_ = std::make_unique<Outputs>(def_.outputs, std::move(rects), world_w_, world_h_);
    output_renderer_ = OutputRenderer::create(gl_, error);
    if (output_renderer_ == nullptr) return false;
    platform_->cover(outputs_->bounds());
    return true;
  }

  // A table's keys take effect at once. The window is made letterboxed or with outputs, so
  // adding the first table or removing the last waits for the next start; that, a display
  // that is not there and a table that does not fit its display leave the outputs as they
  // were, and each is told once while it lasts.
  void apply_outputs(const RenderDef& def) {
    if (def.outputs.empty() != (outputs_ == nullptr)) {
      tell_output_problem(outputs_ ? "render.output: the last [[render.output]] table was removed; the outputs stay "
                                     "until the next start"
                                   : "render.output: [[render.output]] tables take effect at the next start; this "
                                     "run keeps its letterboxed window");
      return;
    }
    told_output_problem_.clear();
    if (!outputs_) return;
    std::vector<SDL_Rect> rects;
    std::string error;
    if (!place_outputs(def.outputs, rects, error)) {
      tell_output_problem(error + "; the outputs stay as they were");
      return;
    }
    outputs_->apply(def.outputs, std::move(rects));
    platform_->cover(outputs_->bounds());
  }

  void tell_output_problem(const std::string& problem) {
    if (problem == told_output_problem_) return;
    told_output_problem_ = problem;
    output_problems_.push_back(problem);
  }

  std::function<WorldPoint(float, float)> output_mouse() const {
    return [this](float x, float y) {
      const std::optional<Point2> world = outputs_->window_to_world(Point2{x, y}, platform_->px_per_point());
      // Off every output's picture: far outside the world, so the pointer touches nothing.
      if (!world) return WorldPoint{-1e4f, -1e4f};
      return WorldPoint{static_cast<float>(world->x), static_cast<float>(world->y)};
    };
  }

  // What the outputs' pass needs of a frame again for a screenshot: the markers.
  void keep_markers(const sim::ClothView& view) {
    markers_.world_width = view.world_width;
    markers_.world_height = view.world_height;
    markers_.pointers = view.pointers;
    markers_.influence_radius = view.influence_radius;
    markers_.tear_radius = view.tear_radius;
  }

  // The config's limits, with no side larger than this GPU takes as a texture.
  ImageLimits image_limits(const RenderDef& def) const {
    ImageLimits limits = ImageLimits::of(def);
    limits.max_side = std::min(limits.max_side, renderer_->max_texture_size());
    return limits;
  }

  void collect_gl_errors() {
    // Bounded: a lost context may report errors indefinitely.
    for (int i = 0; i < 32 && gl_.GetError() != GL_NO_ERROR; ++i) ++gl_errors_;
  }

  void on_key(KeyCommand command, bool& quit, std::vector<WindowEvent>& out) {
    WindowEvent event;
    switch (command) {
      case KeyCommand::none:
        return;
      case KeyCommand::quit:
        quit = true;
        return;
      case KeyCommand::restart:
        event.kind = WindowEvent::Kind::restart;
        break;
      case KeyCommand::toggle_gravity:
        event.kind = WindowEvent::Kind::toggle_gravity;
        break;
      case KeyCommand::save_config:
        event.kind = WindowEvent::Kind::save_config;
        break;
      case KeyCommand::toggle_raw_overlay:
        event.kind = WindowEvent::Kind::toggle_raw_overlay;
        break;
      case KeyCommand::toggle_hud:
        visible_.hud = !visible_.hud;
        return;
      case KeyCommand::toggle_panel:
        visible_.panel = !visible_.panel;
        return;
      case KeyCommand::toggle_fullscreen:
        if (!outputs_) platform_->set_fullscreen(!platform_->fullscreen());  // outputs always cover their displays
        return;
      case KeyCommand::toggle_warp_mode:
        if (outputs_) {
          const auto [x, y] = mouse_.position();
          const float ppp = platform_->px_per_point();
          outputs_->toggle_warp_mode(Point2{static_cast<double>(x) * ppp, static_cast<double>(y) * ppp}, ppp);
          mouse_.cancel();
        } else {
          tell_output_problem(
              "warp mode ('w') aims [[render.output]] tables and this run has none "
              "(docs/projection.md)");
        }
        return;
    }
    out.push_back(event);
  }

  RenderDef def_;
  Style style_;
  QuitKey quit_key_;
  OverlayVisibility visible_;
  float world_w_, world_h_;
  MouseGesture mouse_;
  std::vector<WindowEvent> panel_edits_;
  std::vector<SDL_Event> polled_;  // this frame's events, before key_trickle_
  KeyTrickle key_trickle_;
  std::uint64_t gl_errors_ = 0;
  DebugLog debug_log_;
  bool debug_output_ = false;
  bool has_frame_ = false;
  bool shown_ = true;  // not minimised or hidden, as of the last poll
  std::uint64_t frames_drawn_ = 0;
  ClothImages images_;
  std::vector<std::string> image_problems_;   // not yet taken by take_image_problems()
  std::vector<std::string> output_problems_;  // not yet taken by take_output_problems()
  std::string told_output_problem_;           // the last one told: not again while it lasts
  // Destroyed bottom-up: the overlays and renderer free GL objects while the platform's
  // context still exists; the renderer refers to gl_.
  std::unique_ptr<Platform> platform_;
  bool lost_ = false;  // the X server is gone (display_lost)
  GlApi gl_;
  std::unique_ptr<ClothRenderer> renderer_;
  std::unique_ptr<Overlays> overlays_;
  std::unique_ptr<Outputs> outputs_;  // null without [[render.output]] tables
  std::unique_ptr<OutputRenderer> output_renderer_;
  sim::ClothView markers_;
};

}  // namespace

std::unique_ptr<Window> Window::open(const RenderDef& def, float world_w, float world_h, std::string& error,
                                     const OpenOptions& options) {
  if (!(world_w > 0.0f && world_h > 0.0f && std::isfinite(world_w) && std::isfinite(world_h))) {
    error = "the world box must have a positive, finite size";
    return nullptr;
  }
  std::unique_ptr<Platform> platform = Platform::open(def, options.gl_debug, error);
  if (platform == nullptr) return nullptr;
  auto window = std::make_unique<SdlGlWindow>(def, world_w, world_h, std::move(platform));
  if (!window->start(options, error)) return nullptr;
  return window;
}

}  // namespace curtain::render
