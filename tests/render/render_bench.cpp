// Frame cost of the window (draw + swap, vsync off) and of the headless rasteriser, for
// the default 81 × 57 curtain and a 256 × 256 one. Needs a display; run it as
//   xvfb-run -a -s "-screen 0 1920x1080x24 -noreset" build/bin/curtain_render_bench
// (-noreset: each benchmark opens its own window, and a server resetting between two of
// them may refuse the next; see tests/render/CMakeLists.txt).
// Under Xvfb the numbers are Mesa llvmpipe's (CPU rendering), an upper bound for a GPU.
// Each benchmark takes a render.style: 0 lines, 1 shaded, 2 textured (config/textured.png),
// 3 textured with config/backdrop.png behind it.
#include <benchmark/benchmark.h>

#include "curtain/render/cloth_images.hpp"
#include "software_raster.hpp"
#include "tests/render/render_test_support.hpp"

namespace curtain::render {
namespace {

using namespace testing;

enum Scene { kDefaultCloth = 0, kBigCloth = 1 };

const sim::ClothView& scene_view(int scene) {
  // Built on first use; benchmark functions cannot take the views as arguments.
  static const sim::ClothView default_view = torn_curtain_view();
  static const sim::ClothView big_view = big_curtain_view(60);
  return scene == kBigCloth ? big_view : default_view;
}

constexpr const char* kStyleNames[] = {"lines", "shaded", "textured", "textured+backdrop"};

// The RenderDef of style argument `style` (see the top of this file).
RenderDef style_def(RenderDef def, std::int64_t style) {
  const std::string dir = CURTAIN_CONFIG_DIR;
  def.style = style == 0 ? "lines" : style == 1 ? "shaded" : "textured";
  if (style >= 2) def.texture = dir + "/textured.png";
  if (style == 3) def.backdrop = dir + "/backdrop.png";
  return def;
}

void label(benchmark::State& state, const sim::ClothView& view, int w, int h, std::int64_t style) {
  state.SetLabel(std::to_string(view.columns) + "x" + std::to_string(view.rows) + " cloth, " +
                 std::to_string(view.links.size() / 2) + " live links, " + std::to_string(w) + "x" + std::to_string(h) +
                 " px, " + kStyleNames[style]);
}

// Arguments: scene, window width, window height, overlays (HUD + panel) on, style.
void BM_WindowFrame(benchmark::State& state) {
  const sim::ClothView& view = scene_view(static_cast<int>(state.range(0)));
  const int w = static_cast<int>(state.range(1)), h = static_cast<int>(state.range(2));
  RenderDef def = style_def(test_render_def(w, h), state.range(4));
  def.hud = def.panel = state.range(3) != 0;
  std::string error;
  auto window = Window::open(def, view.world_width, view.world_height, error);
  if (window == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::vector<WindowEvent> events;
  HudInfo hud;
  hud.links_total = view.links_total;
  for (int i = 0; i < 5; ++i) window->draw(view, hud, {});  // warm up: buffers, glyph atlas
  for (auto _ : state) {
    window->poll(events);
    events.clear();
    window->draw(view, hud, {});
  }
  if (window->gl_errors() != 0) state.SkipWithError("GL errors while drawing");
  label(state, view, w, h, state.range(4));
}
BENCHMARK(BM_WindowFrame)
    ->ArgNames({"scene", "w", "h", "overlays", "style"})
    ->Args({kDefaultCloth, 640, 480, 0, 0})
    ->Args({kDefaultCloth, 640, 480, 1, 0})
    ->Args({kDefaultCloth, 1280, 720, 0, 0})
    ->Args({kDefaultCloth, 1280, 720, 0, 1})
    ->Args({kDefaultCloth, 1280, 720, 0, 2})
    ->Args({kDefaultCloth, 1280, 720, 0, 3})
    ->Args({kBigCloth, 640, 480, 0, 0})
    ->Args({kBigCloth, 1280, 720, 0, 0})
    ->Args({kBigCloth, 1280, 720, 1, 0})
    ->Args({kBigCloth, 1280, 720, 0, 1})
    ->Args({kBigCloth, 1280, 720, 0, 2})
    ->Args({kBigCloth, 1280, 720, 0, 3})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The CPU picture alone (no PNG encoding), as for `--headless --screenshot`; the images
// are read once, outside the loop.
void BM_HeadlessRasterise(benchmark::State& state) {
  const sim::ClothView& view = scene_view(static_cast<int>(state.range(0)));
  const int w = static_cast<int>(state.range(1)), h = static_cast<int>(state.range(2));
  const RenderDef def = style_def(RenderDef{}, state.range(3));
  ClothImages images;
  std::string error;
  if (!images.load(def, ImageLimits::of(def), error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  const Style style = resolve_style(def);
  for (auto _ : state) {
    benchmark::DoNotOptimize(rasterise(view, style, w, h, images.texture.image(), images.backdrop.image()));
  }
  label(state, view, w, h, state.range(3));
}
BENCHMARK(BM_HeadlessRasterise)
    ->ArgNames({"scene", "w", "h", "style"})
    ->Args({kDefaultCloth, 640, 480, 0})
    ->Args({kDefaultCloth, 1280, 720, 0})
    ->Args({kDefaultCloth, 1280, 720, 1})
    ->Args({kDefaultCloth, 1280, 720, 2})
    ->Args({kDefaultCloth, 1280, 720, 3})
    ->Args({kBigCloth, 1280, 720, 0})
    ->Args({kBigCloth, 1280, 720, 1})
    ->Args({kBigCloth, 1280, 720, 2})
    ->Args({kBigCloth, 1280, 720, 3})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace curtain::render

BENCHMARK_MAIN();
