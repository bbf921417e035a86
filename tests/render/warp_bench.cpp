// What projection mapping costs per frame at 1920 x 1080 per output (bench/warp.sh runs it
// and says how): the window's frame (draw + swap, vsync off) with no [[render.output]]
// table (the letterboxed window), one output under a keystone pin, and two outputs side by
// side with a blended overlap; and on the CPU, the output's picture alone against the same
// picture resampled through the warp with the blend, and the mesh's construction.
// Under Xvfb the window's figures are Mesa llvmpipe's (CPU rendering).
#include <benchmark/benchmark.h>

#include "output_raster.hpp"
#include "software_raster.hpp"
#include "tests/render/render_test_support.hpp"

namespace curtain::render {
namespace {

using namespace testing;

const sim::ClothView& view() {
  static const sim::ClothView v = torn_curtain_view();
  return v;
}

OutputDef output(int index, bool overlap) {
  OutputDef def;
  def.display = 0;
  def.size = {1920, 1080};
  def.display_rect = {1920.0 * index, 0, 1920, 1080};
  if (overlap)
    def.world_rect = index == 0 ? std::vector<double>{0, 0, 400, 480} : std::vector<double>{240, 0, 400, 480};
  def.corners = {140, 60, 1800, 10, 1900, 1070, 40, 1000};
  return def;
}

// Argument: outputs (0 = the letterboxed window, 1920 x 1080).
void BM_WindowFrameWithOutputs(benchmark::State& state) {
  const int outputs = static_cast<int>(state.range(0));
  RenderDef def = test_render_def(1920, 1080);
  for (int i = 0; i < outputs; ++i) def.outputs.push_back(output(i, outputs == 2));
  std::string error;
  auto window = Window::open(def, view().world_width, view().world_height, error);
  if (window == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::vector<WindowEvent> events;
  for (int i = 0; i < 5; ++i) window->draw(view(), {}, {});
  for (auto _ : state) {
    window->poll(events);
    events.clear();
    window->draw(view(), {}, {});
  }
  if (window->gl_errors() != 0) state.SkipWithError("GL errors while drawing");
  const auto [w, h] = window->size();
  state.SetLabel(std::to_string(outputs) + " outputs, window " + std::to_string(w) + "x" + std::to_string(h));
}
// Process CPU time: llvmpipe draws on threads of its own, and on a shared host the CPU
// time per frame is steadier than the wall time.
BENCHMARK(BM_WindowFrameWithOutputs)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// Argument: 0 = the output's picture alone, 1 = the picture and its warp, 2 = with a blend band.
void BM_HeadlessOutput(benchmark::State& state) {
  const RenderDef def;
  const Style style = resolve_style(def);
  const OutputDef out = output(state.range(0) == 2 ? 1 : 0, state.range(0) == 2);
  std::vector<OutputDef> all = {output(0, state.range(0) == 2), out};
  std::string error;
  const std::optional<Warp> warp = resolve_warp(out, view().world_width, view().world_height, 1920, 1080, error);
  const WarpMesh mesh = build_warp_mesh(*warp);
  const EdgeBlend blend = edge_blends(all, view().world_width, view().world_height)[1];
  for (auto _ : state) {
    RgbImage picture = rasterise(output_view(view(), warp->world, 1920, 1080), style, 1920, 1080);
    if (state.range(0) > 0) picture = warp_picture(picture, *warp, mesh, blend);
    benchmark::DoNotOptimize(picture.pixels.data());
  }
  state.SetLabel(std::string(state.range(0) == 0 ? "picture only" : "picture + warp") +
                 (state.range(0) == 2 ? " + blend" : "") + ", mesh " + std::to_string(mesh.subdivisions) +
                 " subdivisions, " + std::to_string(mesh.vertices.size() / 12) + " triangles");
}
BENCHMARK(BM_HeadlessOutput)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_BuildMesh(benchmark::State& state) {
  OutputDef def = output(0, false);
  if (state.range(0) > 0) {
    def.grid_size = {8, 6};
    def.grid.assign(96, 0.0);
    def.grid[2 * 10] = 15;
  }
  std::string error;
  const std::optional<Warp> warp = resolve_warp(def, 640, 480, 1920, 1080, error);
  for (auto _ : state) benchmark::DoNotOptimize(build_warp_mesh(*warp).vertices.data());
  state.SetLabel(state.range(0) > 0 ? "keystone + 8x6 grid" : "keystone");
}
BENCHMARK(BM_BuildMesh)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace curtain::render

BENCHMARK_MAIN();
