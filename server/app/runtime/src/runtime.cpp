#include "curtain/app/runtime.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "curtain/app/startup.hpp"
#include "curtain/config/save.hpp"
#include "curtain/config/schema.hpp"
#include "curtain/input/input_def.hpp"
#include "curtain/input/osc_encode.hpp"
#include "curtain/util/format.hpp"

namespace curtain::app {

namespace {

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr const char* kSavedWithoutConfig = "curtain-saved.toml";  // in the working directory

// The HUD's source line: the dialects with an active source, by name, and the mouse last
// (fourteen dialects side by side would not fit a window).
std::vector<render::SourceCount> active_sources(const input::SourceCounters& counters, bool mouse_active) {
  std::vector<render::SourceCount> out;
  for (std::size_t d = 0; d < static_cast<std::size_t>(input::Dialect::mouse); ++d) {
    const std::uint64_t active = counters.active_by_dialect[d];
    if (active > 0) out.push_back({input::dialect_name(static_cast<input::Dialect>(d)), active});
  }
  out.push_back({input::dialect_name(input::Dialect::mouse), mouse_active ? 1u : 0u});
  return out;
}

// What the raw-input overlay says while nothing is heard: where curtain listens.
std::string no_sources_text(const config::Config& c) {
  if (c.input.osc.ports.empty()) return "raw input: no sources heard (osc.ports is [], nothing listens)";
  std::string ports;
  for (const auto port : c.input.osc.ports) ports += (ports.empty() ? "" : ", ") + std::to_string(port);
  return "raw input: no sources heard in the last " + std::to_string(SourceInspector::kShownNs / kSecond) +
         " s on UDP " + ports;
}

render::TuningValues tuning_values(const config::Config& c) {
  render::TuningValues t;
  t.force_scale = c.sim.pointer.force_scale;
  t.influence_radius = c.sim.pointer.influence_radius;
  t.tear_radius = c.sim.pointer.tear_radius;
  t.tear_distance = c.sim.tear.distance;
  t.iterations = c.sim.step.iterations;
  t.timestep_ms = static_cast<float>(c.sim.step.timestep_ns) * 1e-6f;
  t.gravity = c.sim.step.gravity;
  return t;
}

}  // namespace

Runtime::Runtime(const config::Config& config, util::Logger& log, RuntimeHooks hooks, std::string config_path,
                 Mode mode)
    : log_(log),
      hooks_(std::move(hooks)),
      config_path_(std::move(config_path)),
      baseline_(config),
      mode_(mode),
      handoff_(config),
      controller_(config, log,
                  RuntimeHooks{[this](const input::ControlRequest& r) {
                                 if (hooks_.status) hooks_.status(r);
                               },
                               [this](const config::Config& c) { config_changed(c); },
                               [this](const char* reason) {
                                 if (hooks_.restarted) hooks_.restarted(reason);
                               },
                               {}}),
      // Live, a substep runs as soon as the wall reaches its start boundary (the latency
      // from a datagram to its substep is at most h plus the loop's delay, not up to 2h);
      // a replay steps by sim time and only paces by this clock.
      clock_(controller_.sim().def().step.timestep_ns, config.sim.step.max_substeps,
             mode == Mode::live ? sim::FixedStepClock::Start::at_boundary : sim::FixedStepClock::Start::after_substep),
      quality_def_(config.quality),
      quality_(config.quality.ladder, config.quality.budget, config.quality.dwell_s, config.sim.step.max_substeps),
      frontend_(headless_frontend(config)),
      inspector_(config) {
  raw_overlay_setting_ = config.render.raw_overlay;
  show_raw_overlay(config.render.raw_overlay);
}

void Runtime::show_raw_overlay(bool on) {
  raw_overlay_ = on;
  handoff_.set_listener(on ? &inspector_ : nullptr);
}

void Runtime::config_changed(const config::Config& c) {
  handoff_.configure(c);
  // The sim's h: a level of sim.ladder in adaptive mode.
  clock_.set_timestep(controller_.sim().def().step.timestep_ns);
  clock_.set_max_substeps(c.sim.step.max_substeps);
  // New rules start afresh; any other change keeps what they measured.
  if (c.quality.ladder != quality_def_.ladder || c.quality.budget != quality_def_.budget ||
      c.quality.dwell_s != quality_def_.dwell_s || c.quality.mode != quality_def_.mode) {
    quality_def_ = c.quality;
    quality_ = QualityController(c.quality.ladder, c.quality.budget, c.quality.dwell_s, c.sim.step.max_substeps);
  }
  quality_.set_max_substeps(c.sim.step.max_substeps);
  quality_.changed(controller_.quality_level());
  frontend_->apply(c.render);
  inspector_.configure(c);
  if (c.render.raw_overlay != raw_overlay_setting_) {
    raw_overlay_setting_ = c.render.raw_overlay;
    show_raw_overlay(c.render.raw_overlay);
  }
  if (hooks_.config_changed) hooks_.config_changed(c);
}

int Runtime::advance(std::int64_t elapsed_ns) {
  const std::int64_t before = clock_.dropped_ns();
  const int due = clock_.advance(elapsed_ns);
  run_ns_ += std::max<std::int64_t>(elapsed_ns, 0);
  const sim::StepDef& step = controller_.config().sim.step;
  frame_times_.next_frame(elapsed_ns, clock_.dropped_ns() - before, step.timestep_ns, step.max_substeps);
  if (clock_.dropped_ns() > before) log_dropped();
  return due;
}

void Runtime::log_dropped(bool at_end) {
  // The first drop at once, then at most one line every 10 s with what was dropped since,
  // and at the end what no line told of yet.
  if (at_end ? frame_times_.drops() == drops_logged_ : drops_logged_ > 0 && run_ns_ < next_drop_log_ns_) return;
  const std::int64_t total = clock_.dropped_ns();
  const std::uint64_t frames = frame_times_.drops() - drops_logged_;
  log_.warn(util::format_text("dropped %.3f s of sim time in %llu frame%s (%.3f s in all; a replay of this run will "
                              "not match it). The last: ",
                              static_cast<double>(total - dropped_logged_ns_) * 1e-9,
                              static_cast<unsigned long long>(frames), frames == 1 ? "" : "s",
                              static_cast<double>(total) * 1e-9) +
            frame_times_.why_dropped());
  dropped_logged_ns_ = total;
  drops_logged_ = frame_times_.drops();
  next_drop_log_ns_ = run_ns_ + 10 * kSecond;
}

void Runtime::substep() {
  samples_.clear();
  received_.clear();
  controls_.clear();
  handoff_.drain(samples_, controls_, &received_);
  // Live, run time maps to sim time by the time dropped so far; a drop between two drains
  // maps the later arrival back by more, which alone could put it before an earlier one
  // still waiting for its boundary (a later /curtain/set undone by the one it replaced).
  // Arrival order is kept instead. A replay's stamps are its recording's, as they are.
  const bool live = mode_ == Mode::live;
  const std::int64_t dropped = live ? clock_.dropped_ns() : 0;
  const auto in_arrival_order = [live](std::int64_t t, std::int64_t& last) {
    if (!live) return t;
    last = std::max(last, t);
    return last;
  };
  for (auto& s : samples_) {
    s.time_ns = in_arrival_order(s.time_ns - dropped, last_sample_sim_ns_);
    controller_.push_sample(s);
  }
  for (auto& c : controls_) {
    c.time_ns = in_arrival_order(c.time_ns - dropped, last_control_sim_ns_);
    controller_.push_control(c);
  }
  latency_.handed(samples_, received_);
  latency_.substep_starts(controller_.sim().time_ns());
  controller_.substep();
  // A quality level applied at this boundary: the clock deals the next substeps at its h
  // (the caller's redeal), and the rules go on from the new level.
  if (controller_.quality_level() != quality_.level()) quality_.changed(controller_.quality_level());
  const std::int64_t h = controller_.sim().def().step.timestep_ns;
  if (clock_.timestep_ns() != h) clock_.set_timestep(h);
}

std::optional<input::ControlRequest> Runtime::adapt(int due) {
  if (mode_ != Mode::live || !controller_.adaptive()) return std::nullopt;
  const std::optional<QualityChange> change = quality_.frame(due);
  if (!change) return std::nullopt;
  input::ControlRequest r;
  r.kind = input::ControlRequest::Kind::quality;
  r.value = change->to;
  r.sender = {0x7f000001, 0, 0};
  r.time_ns = controller_.sim().time_ns();
  const std::int64_t window_ms = QualityController::kWindowNs / 1'000'000;
  switch (change->why) {
    case QualityChange::Why::backlog:
      r.text = util::format_text("a frame owed %d substeps, half of sim.max_substeps or more, taking %.2f of the wall",
                                 due, change->load);
      break;
    case QualityChange::Why::over_budget:
      r.text = util::format_text("the substeps took %.2f of the wall over %lld ms, over sim.quality_budget %.2f",
                                 change->load, static_cast<long long>(window_ms), controller_.config().quality.budget);
      break;
    case QualityChange::Why::fits:
      r.text = util::format_text("the substeps took %.2f of the wall over %lld ms: the level above fits", change->load,
                                 static_cast<long long>(window_ms));
      break;
  }
  controller_.push_control(r);
  // Decided once: the rules wait for the level to be applied at the boundary.
  quality_.changed(change->to);
  return r;
}

input::Bytes Runtime::quality_datagram(const input::ControlRequest& request) {
  return input::OscMessage("/curtain/quality").int32(request.value).string(request.text).bytes();
}

void Runtime::frame_done(std::int64_t run_ns) {
  if (frontend_->has_window()) latency_.frame_drawn(run_ns);
}

void Runtime::attach(std::unique_ptr<Frontend> frontend) {
  frontend_ = std::move(frontend);
  latency_.track_frames(frontend_->has_window());
  const std::string renderer = frontend_->renderer();
  frame_times_.set_renderer(renderer);
  if (!renderer.empty()) {
    log_.info("window: OpenGL on " + renderer +
              (FrameTimes::software(renderer) ? " (a software renderer: the CPU draws every frame)" : ""));
  }
}

bool Runtime::handle_frontend_events(std::int64_t run_ns) {
  window_events_.clear();
  frontend_->poll(window_events_);
  // Known once the window's loader has read the file: each told once.
  for (const std::string& problem : frontend_->take_image_problems()) {
    log_.warn(problem + "; the cloth keeps its last good image");
  }
  for (const std::string& problem : frontend_->take_output_problems()) log_.warn(problem);
  for (const auto& e : window_events_) handle(e, run_ns);
  return !quit_;
}

void Runtime::handle(const render::WindowEvent& e, std::int64_t run_ns) {
  using Kind = render::WindowEvent::Kind;
  if (e.kind == Kind::quit) {
    quit_ = true;
    return;
  }
  if (e.kind == Kind::display_lost) {
    display_lost_ = true;
    if (mode_ == Mode::replay) {
      log_.warn("the display is gone: the replay stops here");
      quit_ = true;
    }
    return;
  }
  if (mode_ == Mode::replay) {
    if (!told_view_only_ && e.kind != Kind::mouse_up) {
      log_.info("the replay window only shows the recording: keys, mouse and panel do not change it");
      told_view_only_ = true;
    }
    return;
  }
  switch (e.kind) {
    case Kind::quit:
    case Kind::display_lost:
      break;
    case Kind::restart:
      controller_.restart("'r' key");
      break;
    case Kind::toggle_gravity: {
      const bool on = !controller_.config().sim.step.gravity_enabled;
      controller_.set_gravity(on);
      log_.info(std::string("gravity ") + (on ? "on" : "off") + " ('g' key)");
      break;
    }
    case Kind::save_config:
      save_config();
      break;
    case Kind::toggle_raw_overlay:
      show_raw_overlay(!raw_overlay_);
      log_.info(std::string("raw-input overlay ") + (raw_overlay_ ? "on" : "off") + " ('i' key)");
      break;
    case Kind::mouse:
      if (!mouse_.active()) log_.debug("source entered: mouse");
      mouse_.press(e.x, e.y, e.action, run_ns, controller_.config(), handoff_);
      break;
    case Kind::mouse_up:
      if (mouse_.active()) log_.debug("source left: mouse");
      mouse_.release(run_ns, handoff_);
      break;
    case Kind::set_value:
      apply_panel_value(e);
      break;
  }
}

namespace {

// The key named `name`: the schema's, or one of a [[render.output]] table's (warp mode's).
std::optional<config::Key> key_named(const std::string& name) {
  if (const config::Key* key = config::find_key(name)) return *key;
  if (const std::optional<std::size_t> index = config::output_index(name)) {
    for (config::Key& key : config::output_keys(*index)) {
      if (key.name == name) return key;
    }
  }
  return std::nullopt;
}

}  // namespace

void Runtime::apply_panel_value(const render::WindowEvent& e) {
  const std::optional<config::Key> key = key_named(e.key);
  const auto shown = [&] { return key ? config::shown_value(key->get(controller_.config())) : std::string(); };
  const std::string before = shown();
  const std::string error = controller_.apply_setting(e.key, e.value, "panel", false);
  if (!error.empty()) {
    log_.warn("panel setting rejected: " + error);
    return;
  }
  // A drag applies every frame's value and is logged once, from where it began to where
  // it was let go; a click or a typed value is an edit of its own.
  if (!e.settled) {
    panel_drag_from_.try_emplace(e.key, before);
    return;
  }
  std::string from = before;
  if (const auto it = panel_drag_from_.find(e.key); it != panel_drag_from_.end()) {
    from = it->second;
    panel_drag_from_.erase(it);
  }
  const std::string to = shown();
  if (from != to) log_.info("panel: " + e.key + ": " + from + " -> " + to);
}

void Runtime::reload(const config::Config& loaded, const std::string& why) {
  baseline_ = loaded;
  controller_.apply_config(loaded, why);
}

void Runtime::save_config() {
  // With config.tuned_path (as the file or --set named it, never the panel or OSC) the
  // changes go there and the config file is never written. Without --config there is no
  // file the next start reads: write a file of the changes and say how to use it.
  const std::string& tuned = baseline_.config.tuned_path;
  std::string path = tuned.empty() ? config_path_ : tuned;
  if (path.empty()) {
    std::error_code ignored;
    path = (std::filesystem::current_path(ignored) / kSavedWithoutConfig).string();
  }
  const config::SaveResult r = config::save_config(path, baseline_, controller_.config());
  if (!r.ok) {
    log_.error("config not saved: " + r.error);
    return;
  }
  std::string line = (tuned.empty() ? "config saved to " : "tuned values saved to ") + r.path + " (" +
                     std::to_string(r.changed) + " keys changed in this run)";
  if (!tuned.empty()) {
    line += config_path_.empty() ? "" : "; " + config_path_ + " is not written";
  } else if (config_path_.empty()) {
    line += "; this run had no --config, so start with --config " + r.path + " to use it";
  } else if (r.path != config_path_) {
    line += "; " + config_path_ + " is read-only, so it was left alone";
  }
  log_.info(line);
  if (hooks_.saved) hooks_.saved(r.path);
}

void Runtime::end_frame(std::int64_t now_ns, double step_ms, int substeps) {
  ++frames_;
  if (window_start_ns_ < 0) window_start_ns_ = now_ns;
  ++window_frames_;
  window_step_ms_ += step_ms;
  window_substeps_ += substeps;
  if (now_ns - window_start_ns_ >= kSecond) {
    fps_ = static_cast<double>(window_frames_) * 1e9 / static_cast<double>(now_ns - window_start_ns_);
    average_step_ms_ = window_step_ms_ / static_cast<double>(window_frames_);
    average_substeps_ = static_cast<double>(window_substeps_) / static_cast<double>(window_frames_);
    window_start_ns_ = now_ns;
    window_frames_ = 0;
    window_substeps_ = 0;
    window_step_ms_ = 0.0;
    hud_to_substep_ = latency_.to_substep().summary();
    hud_to_frame_ = latency_.to_frame().summary();
  }
  frame_times_.stepped(std::llround(step_ms * 1e6));
  if (frontend_->has_window()) {
    const std::int64_t started = steady_ns();
    draw();
    frame_times_.drew(steady_ns() - started);
  }
}

void Runtime::draw() {
  const config::Config& c = controller_.config();
  const sim::Simulation& s = controller_.sim();
  // A replay frame shows a whole substep; live, the leftover of the clock is the fraction
  // of the next substep the wall is already into.
  const bool interpolate = c.render.interpolate && mode_ == Mode::live;
  sim::capture(s, view_, interpolate);
  view_.alpha =
      interpolate ? static_cast<float>(clock_.leftover_ns()) / static_cast<float>(clock_.timestep_ns()) : 1.0f;
  render::HudInfo hud;
  hud.fps = fps_;
  hud.sim_ms_per_frame = average_step_ms_;
  hud.substeps_per_frame = average_substeps_;
  hud.dropped_s = static_cast<double>(clock_.dropped_ns()) * 1e-9;
  hud.quality_level = controller_.adaptive() ? controller_.quality_level() : -1;
  hud.quality_levels = static_cast<int>(c.quality.ladder.size());
  hud.dropped_why = frame_times_.why_dropped_short();
  if (const LatencySummary f = frame_times_.intervals().summary(); f.count > 0) {
    hud.frame_ms_measured = true;
    hud.frame_ms = {f.p50_ms, f.p99_ms, f.max_ms};
  }
  hud.sim_time_s = static_cast<double>(s.time_ns()) * 1e-9;
  hud.active_sources = active_sources(handoff_.source_counters(), mouse_.active());
  hud.links_torn = s.links_torn();
  hud.links_total = s.cloth().link_count();
  const input::OscCounters osc = handoff_.counters();
  hud.osc_datagrams = osc.datagrams;
  hud.osc_malformed = osc.malformed;
  hud.asleep = s.asleep();
  hud.gravity = c.sim.step.gravity_enabled;
  hud.latency_measured = hud_to_substep_.count > 0;
  hud.latency_substep_ms = {hud_to_substep_.p50_ms, hud_to_substep_.p99_ms, hud_to_substep_.max_ms};
  hud.latency_frame_ms = {hud_to_frame_.p50_ms, hud_to_frame_.p99_ms, hud_to_frame_.max_ms};
  hud.input.visible = raw_overlay_;
  if (raw_overlay_) {
    hud.input.markers = inspector_.markers(s.time_ns());
    if (hud.input.markers.empty()) hud.input.no_sources = no_sources_text(c);
  }
  frontend_->draw(view_, hud, tuning_values(c));
}

bool Runtime::screenshot(const std::string& png_path, std::string& error) {
  sim::capture(controller_.sim(), view_);
  return frontend_->screenshot(view_, png_path, error);
}

RunState Runtime::state(const char* mode) const {
  RunState s;
  s.sim = &controller_.sim();
  s.dropped_ns = clock_.dropped_ns();
  s.osc = handoff_.counters();
  s.sources = handoff_.source_counters();
  mouse_.add_to(s.sources);
  s.resets = controller_.counters().resets;
  if (controller_.adaptive()) {
    QualityState& q = s.quality.emplace();
    q.level = controller_.quality_level();
    q.changes = controller_.quality_counters().changes;
    for (const std::int64_t ns : controller_.quality_counters().ns_at_level) {
      q.seconds_at_level.push_back(static_cast<double>(ns) * 1e-9);
    }
  }
  s.mode = mode;
  s.frames = frames_;
  s.frame_interval = frame_times_.intervals().summary();
  s.frame_draw = frame_times_.draws().summary();
  s.dropped_why = frame_times_.why_dropped();
  return s;
}

}  // namespace curtain::app
