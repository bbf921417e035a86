// What `curtain run` and `curtain replay` share: the input hub, the sim driver, the mouse,
// the fixed-step clock (the time base), and the frontend (window or headless), with one
// way of handling the frontend's events, filling the HUD and the panel, and filling the
// state file. A command adds only where its datagrams come from and where its time goes:
// the live server a socket and the wall clock, the replayer a recording and sim time.
// docs/architecture.md shows how the parts fit.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "curtain/app/frame_times.hpp"
#include "curtain/app/frontend.hpp"
#include "curtain/app/input_handoff.hpp"
#include "curtain/app/latency.hpp"
#include "curtain/app/mouse_source.hpp"
#include "curtain/app/quality_controller.hpp"
#include "curtain/app/runtime_hooks.hpp"
#include "curtain/app/sim_controller.hpp"
#include "curtain/app/source_inspector.hpp"
#include "curtain/app/state_file.hpp"
#include "curtain/config/config.hpp"
#include "curtain/input/osc_encode.hpp"
#include "curtain/sim/cloth_view.hpp"
#include "curtain/sim/fixed_step.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::app {

class Runtime {
 public:
  // Where the time comes from.
  //  * live: the wall clock through the fixed-step clock; input is stamped in run time,
  //    which the sim lags by the dropped time; the picture interpolates the leftover.
  //  * replay: the recording; input is stamped in sim time already, nothing is dropped,
  //    and each frame shows a whole substep. The window only shows the recording (quit
  //    still works): a key, the mouse or the panel would change the result.
  enum class Mode { live, replay };

  Runtime(const config::Config& config, util::Logger& log, RuntimeHooks hooks, std::string config_path = {},
          Mode mode = Mode::live);

  InputHandoff& handoff() { return handoff_; }
  const InputHandoff& handoff() const { return handoff_; }
  SimController& controller() { return controller_; }
  const SimController& controller() const { return controller_; }
  const sim::Simulation& sim() const { return controller_.sim(); }
  const config::Config& config() const { return controller_.config(); }
  const sim::FixedStepClock& clock() const { return clock_; }

  // Time base. Adds `elapsed_ns` of wall time to the clock (the interval since the last
  // frame started); returns the substeps due now. Time dropped here (the frame took more
  // than sim.max_substeps substeps) is logged with what the frame spent it on.
  int advance(std::int64_t elapsed_ns);
  // h changed under the substeps advance() dealt at `dealt_ns` (sim::FixedStepClock::redeal):
  // returns how many are due now at the current h.
  int redeal(std::int64_t dealt_ns, int not_started, int ran_at_new_h) {
    return clock_.redeal(dealt_ns, not_started, ran_at_new_h);
  }
  // Hands the driver everything the hub queued, then runs one substep. Live, the stamps
  // move from run time to sim time (the sim falls behind the wall by the time dropped
  // beyond sim.max_substeps); a replay's are sim time already.
  void substep();
  // Live: the substep just run ended at run time `run_ns`, and a frame drawn by end_frame
  // was done at `run_ns` (the latency's two ends; a replay measures none).
  void substep_ended(std::int64_t run_ns) { latency_.substep_ended(run_ns); }
  void frame_done(std::int64_t run_ns);
  const LatencyTracker& latency() const { return latency_; }
  // Live adaptive quality: the substep just run took `cost_ns` of wall time.
  void substep_cost(std::int64_t cost_ns) { quality_.substep_ran(cost_ns); }
  // Live adaptive quality, after a substep of a frame that owed `due`: a level
  // change the rules call for, as the control request it is. It is already queued for
  // the next substep boundary; the caller records it (the request's time is sim time,
  // its datagram goes into the recording at run time) so a replay makes it there too.
  std::optional<input::ControlRequest> adapt(int due);
  // The datagram of a quality request, as a replay reads it.
  static input::Bytes quality_datagram(const input::ControlRequest& request);
  // The frame's wait before the next one: `asked_ns` asked of the OS, `slept_ns` taken.
  void frame_waited(std::int64_t asked_ns, std::int64_t slept_ns) { frame_times_.waited(asked_ns, slept_ns); }
  const FrameTimes& frame_times() const { return frame_times_; }
  // At the end of a run: the dropped time the rate-limited log has not told of yet.
  void log_dropped_since_last_line() { log_dropped(true); }
  // True once sim time reached `stop_ns` (a --stop-at S: the boundary ceil(S/h)·h with
  // constant h, and the right one when h changes on the way).
  bool reached(std::optional<std::int64_t> stop_ns) const { return stop_ns && controller_.sim().time_ns() >= *stop_ns; }

  // The frontend. The runtime starts headless (headless_frontend); attach replaces it.
  void attach(std::unique_ptr<Frontend> frontend);
  // True once, after the window reported that its display is gone (the X server died);
  // the window then does nothing. A replay quits; the live server decides.
  bool take_display_lost() { return std::exchange(display_lost_, false); }
  Frontend& frontend() { return *frontend_; }
  // The frontend's events of this frame at run time `run_ns`: keys, mouse, panel edits.
  // Returns false once the window asked to quit.
  bool handle_frontend_events(std::int64_t run_ns);
  // Closes a frame that ran `substeps` substeps in `step_ms` of wall time at steady time
  // `now_ns`: the fps and per-frame averages over one-second windows, then the picture.
  void end_frame(std::int64_t now_ns, double step_ms, int substeps);
  // The picture of the cloth as it is now, as PNG.
  bool screenshot(const std::string& png_path, std::string& error);

  // A new config loaded from the file (a reload): applied, and the new baseline that 's'
  // saves changes against.
  void reload(const config::Config& loaded, const std::string& why);

  // The state file's common part: sim, input, sources with the mouse, resets, frames.
  RunState state(const char* mode) const;
  double fps() const { return fps_; }
  std::int64_t frames() const { return frames_; }

 private:
  void config_changed(const config::Config& c);
  void handle(const render::WindowEvent& e, std::int64_t run_ns);
  void save_config();
  void draw();
  // A panel edit: applied at once, logged once per edit (render::WindowEvent::settled).
  void apply_panel_value(const render::WindowEvent& e);

  util::Logger& log_;
  RuntimeHooks hooks_;
  std::string config_path_;
  // What the run loaded (the file and its --set overrides, or the last reload): 's' saves
  // only what changed since, so a --set for one run never ends up in the file.
  config::Config baseline_;
  Mode mode_;
  InputHandoff handoff_;
  SimController controller_;
  MouseSource mouse_;
  sim::FixedStepClock clock_;
  config::QualityDef quality_def_;  // what quality_ was made from
  QualityController quality_;
  std::unique_ptr<Frontend> frontend_;
  bool quit_ = false;
  bool display_lost_ = false;
  bool told_view_only_ = false;
  std::vector<render::WindowEvent> window_events_;
  std::map<std::string, std::string> panel_drag_from_;  // a dragged key's value when its drag began
  std::vector<sim::PointerSample> samples_;
  std::vector<std::int64_t> received_;  // samples_' datagrams' receive times
  std::vector<input::ControlRequest> controls_;
  LatencyTracker latency_;
  FrameTimes frame_times_;
  std::int64_t run_ns_ = 0;             // wall time advanced so far
  std::int64_t next_drop_log_ns_ = 0;   // the drop log's rate limit
  std::int64_t dropped_logged_ns_ = 0;  // dropped time the log has told of
  // Live: the sim time the last sample and the last control request drained were given.
  // What arrives later never goes before them, though a drop between the two drains maps
  // it back by more (Runtime::substep).
  std::int64_t last_sample_sim_ns_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t last_control_sim_ns_ = std::numeric_limits<std::int64_t>::min();
  std::uint64_t drops_logged_ = 0;
  void log_dropped(bool at_end = false);
  LatencySummary hud_to_substep_;  // what the HUD shows, read once a second
  LatencySummary hud_to_frame_;
  // The raw-input overlay ('i', render.raw_overlay): the inspector listens only while it is up.
  SourceInspector inspector_;
  bool raw_overlay_ = false;
  bool raw_overlay_setting_ = false;  // render.raw_overlay as last loaded
  void show_raw_overlay(bool on);
  sim::ClothView view_;
  // Frames and their one-second window. At 200 fps most frames run no substep, so the
  // last frame's own numbers would flicker between 0 and 1: the HUD shows the averages.
  std::int64_t frames_ = 0;
  std::int64_t window_start_ns_ = -1;
  std::int64_t window_frames_ = 0;
  std::int64_t window_substeps_ = 0;
  double window_step_ms_ = 0.0;
  double fps_ = 0.0;
  double average_step_ms_ = 0.0;
  double average_substeps_ = 0.0;
};

}  // namespace curtain::app
