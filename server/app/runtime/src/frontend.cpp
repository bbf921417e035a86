#include "curtain/app/frontend.hpp"

namespace curtain::app {

namespace {

// No window: nothing to poll or draw. A screenshot uses the CPU rasteriser when the
// render module is built.
class HeadlessFrontend final : public Frontend {
 public:
  explicit HeadlessFrontend(const config::Config& config) : def_(config.render) {}
  bool has_window() const override { return false; }
  void poll(std::vector<render::WindowEvent>&) override {}
  void draw(const sim::ClothView&, const render::HudInfo&, const render::TuningValues&) override {}
  void apply(const render::RenderDef& def) override { def_ = def; }
  bool paces_frames() const override { return false; }
  bool screenshot(const sim::ClothView& view, const std::string& png_path, std::string& error) override {
#ifdef CURTAIN_HAS_WINDOW
    return render::write_headless_png(view, def_, def_.window_width, def_.window_height, png_path, error);
#else
    (void)view;
    (void)png_path;
    error = "the screenshot needs the render module (built with CURTAIN_WITH_RENDER=OFF)";
    return false;
#endif
  }

 private:
  render::RenderDef def_;
};

#ifdef CURTAIN_HAS_WINDOW
class WindowFrontend final : public Frontend {
 public:
  explicit WindowFrontend(std::unique_ptr<render::Window> window, const config::Config& config)
      : window_(std::move(window)), vsync_(config.render.vsync), max_fps_(config.render.max_fps) {}
  bool has_window() const override { return true; }
  void poll(std::vector<render::WindowEvent>& out) override { window_->poll(out); }
  void draw(const sim::ClothView& view, const render::HudInfo& hud, const render::TuningValues& tuning) override {
    window_->draw(view, hud, tuning);
  }
  void apply(const render::RenderDef& def) override {
    vsync_ = def.vsync;
    max_fps_ = def.max_fps;
    window_->apply(def);
  }
  bool paces_frames() const override { return vsync_; }
  std::string renderer() const override { return window_->diagnostics().gl_renderer; }
  std::vector<std::string> take_image_problems() override { return window_->take_image_problems(); }
  std::vector<std::string> take_output_problems() override { return window_->take_output_problems(); }
  std::int64_t frame_interval_ns() const override {
    if (!window_->visible()) return kHiddenFrameNs;
    return max_fps_ > 0 ? 1'000'000'000 / max_fps_ : 0;
  }
  bool screenshot(const sim::ClothView&, const std::string& png_path, std::string& error) override {
    return window_->screenshot(png_path, error);
  }

 private:
  std::unique_ptr<render::Window> window_;
  bool vsync_;
  int max_fps_;
};
#endif

}  // namespace

std::unique_ptr<Frontend> open_window_frontend(const config::Config& config, std::string& error,
                                               const std::vector<render::DecodedImage>& images) {
#ifdef CURTAIN_HAS_WINDOW
  render::OpenOptions options;
  options.images = images;
  if (auto window =
          render::Window::open(config.render, config.sim.world.width, config.sim.world.height, error, options)) {
    return std::make_unique<WindowFrontend>(std::move(window), config);
  }
#else
  (void)config;
  (void)images;
  error = "built without the window (CURTAIN_WITH_RENDER=OFF)";
#endif
  return nullptr;
}

std::unique_ptr<Frontend> headless_frontend(const config::Config& config) {
  return std::make_unique<HeadlessFrontend>(config);
}

std::unique_ptr<Frontend> open_frontend(const config::Config& config, bool want_window, const char* headless_note,
                                        util::Logger& log, const std::vector<render::DecodedImage>& images) {
  if (!want_window) return headless_frontend(config);
  std::string error;
  if (auto frontend = open_window_frontend(config, error, images)) return frontend;
  log.warn("no window (" + error + "): " + headless_note);
  return headless_frontend(config);
}

}  // namespace curtain::app
