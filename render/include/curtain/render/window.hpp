// The window: SDL2 platform + OpenGL 3.3 core renderer + Dear ImGui overlays.
// The app owns the frame loop; the window only turns SDL events into WindowEvents and
// draws a ClothView snapshot (it never touches the sim's live arrays).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "curtain/render/image_file.hpp"
#include "curtain/render/input_overlay.hpp"
#include "curtain/render/render_def.hpp"
#include "curtain/sim/cloth_view.hpp"
#include "curtain/sim/pointer.hpp"

namespace curtain::render {

// One kind of source and how many are active, e.g. {"tuio", 2}. The app names them, so
// render/ knows nothing of the input's dialects.
struct SourceCount {
  std::string kind;
  std::uint64_t active = 0;
};

// What the HUD shows. Filled by the app once per frame.
struct HudInfo {
  double fps = 0.0;
  double sim_ms_per_frame = 0.0;  // wall ms spent stepping the sim this frame
  double substeps_per_frame = 0.0;
  double dropped_s = 0.0;  // total dropped time
  // What the machine lacked when time was last dropped ("a frame took 140 ms drawing on
  // llvmpipe, a software renderer"), "" when unknown. Shown after the dropped time.
  std::string dropped_why;
  double sim_time_s = 0.0;
  std::vector<SourceCount> active_sources;  // in the order shown
  std::uint64_t links_torn = 0;
  std::uint64_t links_total = 0;
  std::uint64_t osc_datagrams = 0;
  std::uint64_t osc_malformed = 0;
  bool asleep = false;
  bool gravity = true;
  // sim.quality = "adaptive": the level of sim.ladder it runs at (0 the most accurate) and
  // how many there are; -1 in fixed mode, which shows no line.
  int quality_level = -1;
  int quality_levels = 0;
  // Latency over the run so far, ms, {p50, p99, max}: from a datagram's arrival at the
  // socket to the substep that applies it, and to the frame that first shows it
  // (docs/architecture.md, Time). Shown once something was measured.
  bool latency_measured = false;
  std::array<double, 3> latency_substep_ms{};
  std::array<double, 3> latency_frame_ms{};
  // Frame intervals over the run so far, ms {p50, p99, max}, once there are some.
  bool frame_ms_measured = false;
  std::array<double, 3> frame_ms{};
  // The raw-input overlay and the calibration screen (drawn whether or not the HUD is).
  InputOverlay input;
};

// The values the tuning panel shows and edits.
struct TuningValues {
  float force_scale = 1.0f;
  float influence_radius = 15.0f;
  float tear_radius = 8.0f;
  float tear_distance = 50.0f;
  int iterations = 3;
  float timestep_ms = 15.0f;
  float gravity = 196.0f;
};

struct WindowEvent {
  enum class Kind {
    quit,                // window closed, or the configured quit key
    restart,             // 'r'
    toggle_gravity,      // 'g'
    save_config,         // 's'
    toggle_raw_overlay,  // 'i': the raw-input overlay
    mouse,               // a button is held: position in world px, action by button
    mouse_up,            // every button released
    set_value,           // the panel changed a key: `key` is dotted, `value` is TOML text
    display_lost,        // the X server died or closed the connection: the window is gone for good
  };
  Kind kind = Kind::quit;
  float x = 0.0f, y = 0.0f;                                   // world px (mouse)
  sim::PointerAction action = sim::PointerAction::influence;  // left: influence, right/middle: tear
  std::string key, value;                                     // set_value
  // set_value: false while a slider is being dragged (each frame's value, applied at
  // once), true for the edit's last event (the slider released, a typed value entered),
  // which is where the change is logged, once.
  bool settled = true;
};

// How to open the window beyond RenderDef (which is what the config controls).
struct OpenOptions {
  // Ask for a debug GL context and collect KHR_debug messages into diagnostics().
  // For tests and bug hunts; off by default since debug contexts may run slower.
  bool gl_debug = false;
  // Images already decoded (by the config's check at start): the window shows these
  // instead of reading their files again, when they are still the same files.
  std::vector<DecodedImage> images{};
};

// What the window runs on, and what GL said about it. For the log and for tests.
struct WindowDiagnostics {
  std::string video_driver;        // SDL's: "x11", "wayland", "kmsdrm", "offscreen", ...
  std::string gl_renderer;         // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string gl_version;          // GL_VERSION
  bool debug_output = false;       // KHR_debug messages are being collected
  std::uint64_t debug_errors = 0;  // messages of type error or undefined behaviour
  std::string first_debug_error;   // the first such message, verbatim
  // Why the file render.texture or render.backdrop names could not be read (the last good
  // image stays on the cloth); "" when both are shown or still loading.
  std::string image_error;
  bool images_loading = false;  // a changed image is being read on the loader thread
};

class Window {
 public:
  // Opens the window (SDL2, OpenGL 3.3 core) sized and placed per `def`, framing the
  // world box `world_w` × `world_h` letterboxed. Returns nullptr with `error` set when
  // there is no display or no usable GL; the caller then carries on headless.
  static std::unique_ptr<Window> open(const RenderDef& def, float world_w, float world_h, std::string& error,
                                      const OpenOptions& options = {});
  virtual ~Window() = default;

  // Turns pending SDL events into `out` (appends). Keys handled inside the window itself:
  // 'h' HUD, 'f' fullscreen, 'p' panel. Mouse positions are mapped to world px.
  virtual void poll(std::vector<WindowEvent>& out) = 0;
  // Draws the snapshot, pointer markers, HUD and panel, then swaps buffers. Does nothing
  // while the window is not visible (minimised or hidden): nobody would see the frame.
  virtual void draw(const sim::ClothView& view, const HudInfo& hud, const TuningValues& tuning) = 0;
  // False while the window is minimised or hidden, as of the last poll.
  virtual bool visible() const = 0;
  // Frames draw() has drawn and swapped (not counting the calls it skipped).
  virtual std::uint64_t frames_drawn() const = 0;
  // Writes the last drawn frame as PNG.
  virtual bool screenshot(const std::string& png_path, std::string& error) = 0;
  // Applies changed settings (colors, line width, vsync, fullscreen, cursor, HUD). An
  // image that changed is read on a loader thread and shown from the poll() after it is
  // ready; until then, and for good if it cannot be read, the cloth keeps its last image.
  virtual void apply(const RenderDef& def) = 0;
  // Why images named by apply() could not be read, each once ("render.texture: cannot
  // read image F: ..."), since the last call.
  virtual std::vector<std::string> take_image_problems() = 0;
  // Why [[render.output]] tables applied by apply() (or the 'w' key) changed nothing: a
  // display that is not there, adding the first table or removing the last (the next
  // start), warp mode without tables. Each a whole log line, told once while it lasts.
  virtual std::vector<std::string> take_output_problems() = 0;
  // Count of glGetError() results other than GL_NO_ERROR seen so far (checked each frame).
  virtual std::uint64_t gl_errors() const = 0;
  // The window's framebuffer size in pixels.
  virtual std::array<int, 2> size() const = 0;
  virtual WindowDiagnostics diagnostics() const = 0;
};

// Draws the same picture as the window (the style's cloth, background, backdrop, markers;
// no HUD text) on the CPU, for `--headless --screenshot`, where there is no GL at all. The
// images are read now (those in `ready` that are still the same files are used as they
// are); one that cannot be read fails the screenshot, naming its key.
bool write_headless_png(const sim::ClothView& view, const RenderDef& def, int width, int height,
                        const std::string& png_path, std::string& error, std::span<const DecodedImage> ready = {});

}  // namespace curtain::render
