// Frame cost of the window (draw + swap, vsync off) and of the headless rasteriser, for
// the default 81 × 57 curtain and a 256 × 256 one. Needs a display; run it as
//   xvfb-run -a -s "-screen 0 1920x1080x24 -noreset" build/bin/curtain_render_bench
// (-noreset: each benchmark opens its own window, and a server resetting between two of
// them may refuse the next; see tests/render/CMakeLists.txt).
// Under Xvfb the numbers are Mesa llvmpipe's (CPU rendering), an upper bound for a GPU.
#include <benchmark/benchmark.h>

#include "render/software_raster.hpp"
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

void label(benchmark::State& state, const sim::ClothView& view, int w, int h) {
  state.SetLabel(std::to_string(view.columns) + "x" + std::to_string(view.rows) + " cloth, " +
                 std::to_string(view.links.size() / 2) + " live links, " + std::to_string(w) + "x" +
                 std::to_string(h) + " px");
}

// Arguments: scene, window width, window height, overlays (HUD + panel) on.
void BM_WindowFrame(benchmark::State& state) {
  const sim::ClothView& view = scene_view(static_cast<int>(state.range(0)));
  const int w = static_cast<int>(state.range(1)), h = static_cast<int>(state.range(2));
  RenderDef def = test_render_def(w, h);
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
  label(state, view, w, h);
}
BENCHMARK(BM_WindowFrame)
    ->ArgNames({"scene", "w", "h", "overlays"})
    ->Args({kDefaultCloth, 640, 480, 0})
    ->Args({kDefaultCloth, 640, 480, 1})
    ->Args({kDefaultCloth, 1280, 720, 0})
    ->Args({kBigCloth, 640, 480, 0})
    ->Args({kBigCloth, 1280, 720, 0})
    ->Args({kBigCloth, 1280, 720, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The CPU picture alone (no PNG encoding), as for `--headless --screenshot`.
void BM_HeadlessRasterise(benchmark::State& state) {
  const sim::ClothView& view = scene_view(static_cast<int>(state.range(0)));
  const int w = static_cast<int>(state.range(1)), h = static_cast<int>(state.range(2));
  const Style style = resolve_style(RenderDef{});
  for (auto _ : state) benchmark::DoNotOptimize(rasterise(view, style, w, h));
  label(state, view, w, h);
}
BENCHMARK(BM_HeadlessRasterise)
    ->ArgNames({"scene", "w", "h"})
    ->Args({kDefaultCloth, 640, 480})
    ->Args({kBigCloth, 1280, 720})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace curtain::render

BENCHMARK_MAIN();
