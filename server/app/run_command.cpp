// `curtain run`: the live server. One main thread runs the frames (clock, substeps,
// window, events, logs); one network thread receives, records and decodes datagrams.
#include "server/app/run_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <sys/stat.h>
#include <thread>

#include "server/app/input_hub.hpp"
#include "server/app/mouse_source.hpp"
#include "server/app/rate_limiter.hpp"
#include "server/app/sim_driver.hpp"
#include "server/app/state_file.hpp"
#include "config/load.hpp"
#include "config/save.hpp"
#include "input/net_address.hpp"
#include "input/osc_encode.hpp"
#include "input/pcap/pcap_file.hpp"
#include "input/udp_listener.hpp"
#include "server/sim/cloth_view.hpp"
#include "server/sim/fixed_step.hpp"
#ifdef CURTAIN_HAS_WINDOW
#include "render/window.hpp"
#endif

namespace curtain::app {

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}
std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kKeepaliveNs = 2 * kSecond;        // Synapse forgets after 3.1 s
constexpr std::int64_t kRecorderFlushNs = kSecond / 2;    // a crash loses at most this
constexpr std::int64_t kReloadCheckNs = kSecond;
constexpr std::int64_t kNetworkWaitNs = 5'000'000;        // longest wait for an in-flight datagram

input::TrackerContext tracker_context(const config::Config& c) {
  return input::TrackerContext{c.sim.world.width, c.sim.world.height, c.sim.pointer.force_scale,
                               c.sim.pointer.timeout_ns};
}

bool is_loopback(const std::string& address) {
  const auto a = input::parse_ipv4(address);
  return a && (*a >> 24) == 127;
}

std::int64_t file_mtime_ns(const std::string& path) {
  struct stat st {};
  if (path.empty() || stat(path.c_str(), &st) != 0) return 0;
  return static_cast<std::int64_t>(st.st_mtim.tv_sec) * kSecond + st.st_mtim.tv_nsec;
}

class LiveServer {
 public:
  LiveServer(const config::Config& config, const RunOptions& options, Logger& log)
      : options_(options),
        log_(log),
        hub_(config.input, tracker_context(config)),
        driver_(config, log, SimDriver::Hooks{[this](const input::ControlRequest& r) { reply_status(r); },
                                             [this](const config::Config& c) { config_changed(c); },
                                             [this](const char*) { send_event(input::reset_event()); }}),
        mouse_(static_cast<std::uint32_t>(config.input.max_sources)),
        clock_(config.sim.step.timestep_ns, config.sim.step.max_substeps),
        reply_limit_(config.input.control.max_replies_per_s),
        event_limit_(config.events.max_per_s) {
    parse_targets(config);
  }

  int run(SignalWatch& signals);

 private:
  void parse_targets(const config::Config& c);
  void config_changed(const config::Config& c);
  void on_datagram(const std::uint8_t* data, std::size_t size, const input::Sender& from, std::int64_t steady);
  void on_tick(std::int64_t steady);
  void reply_status(const input::ControlRequest& r);
  // What happens to an event over events.max_per_s: dropped and counted (enter, leave,
  // reset), or held by the caller for the next one (tears, so their count stays exact).
  enum class OverRate { drop, hold };
  // Sends to every events.target within events.max_per_s; false when over the rate.
  bool send_event(input::Bytes bytes, OverRate over = OverRate::drop);
  void wait_for_network();
  void feed_driver();
  void handle_source_events();
  void check_reload(std::int64_t now);
  RunState state() const;
#ifdef CURTAIN_HAS_WINDOW
  void handle_window(std::int64_t now);
  void draw_window(double frame_ms, double substeps);
#endif

  RunOptions options_;
  Logger& log_;
  InputHub hub_;
  SimDriver driver_;
  MouseSource mouse_;
  sim::FixedStepClock clock_;
  std::unique_ptr<input::UdpListener> listener_;
  pcap::PcapWriter recorder_;  // used by the network thread only, until it stops
  std::vector<input::Endpoint> event_targets_;
  RateLimiter reply_limit_;  // control.max_replies_per_s
  RateLimiter event_limit_;  // events.max_per_s
  OutboundCounters outbound_;
  sim::TearTally pending_tears_;  // tears not yet sent (held back by the event rate)
  std::optional<input::Endpoint> keepalive_;
  std::int64_t origin_steady_ = 0;
  std::int64_t origin_realtime_ = 0;
  std::int64_t next_keepalive_ = 0;
  std::int64_t next_flush_ = 0;
  std::int64_t config_mtime_ = 0;
  std::int64_t next_reload_check_ = 0;
  std::int64_t frames_ = 0;
  double fps_ = 0.0;
  // Per-frame averages over the same one-second window as fps_: at 200 fps most frames run
  // no substep, so the last frame's own numbers would flicker between 0 and 1.
  double average_sim_ms_ = 0.0;
  double average_substeps_ = 0.0;
  std::vector<sim::PointerSample> samples_;
  std::vector<input::ControlRequest> controls_;
  std::vector<input::SourceEvent> events_;
#ifdef CURTAIN_HAS_WINDOW
  std::unique_ptr<render::Window> window_;
  std::vector<render::WindowEvent> window_events_;
  sim::ClothView view_;
  bool quit_ = false;
#endif
};

void LiveServer::parse_targets(const config::Config& c) {
  event_targets_.clear();
  for (const auto& t : c.events.targets) {
    if (auto e = input::parse_endpoint(t)) event_targets_.push_back(*e);
  }
  keepalive_.reset();
  if (!c.input.osc.synapse_keepalive.empty()) keepalive_ = input::parse_endpoint(c.input.osc.synapse_keepalive);
}

void LiveServer::config_changed(const config::Config& c) {
  hub_.configure(c.input, tracker_context(c));
  clock_.set_timestep(c.sim.step.timestep_ns);
  clock_.set_max_substeps(c.sim.step.max_substeps);
  reply_limit_.set_rate(c.input.control.max_replies_per_s);
  event_limit_.set_rate(c.events.max_per_s);
  parse_targets(c);
#ifdef CURTAIN_HAS_WINDOW
  if (window_) window_->apply(c.render);
#endif
}

void LiveServer::on_datagram(const std::uint8_t* data, std::size_t size, const input::Sender& from,
                             std::int64_t steady) {
  const std::int64_t run_ns = steady - origin_steady_;
  if (recorder_.is_open()) {
    pcap::UdpDatagram d;
    d.time_ns = origin_realtime_ + run_ns;  // replay recovers run_ns exactly from the marker
    d.src_addr = from.address;
    d.src_port = from.port;
    d.dst_addr = input::parse_ipv4(driver_.config().input.osc.bind).value_or(0x7f000001);
    d.dst_port = from.local_port;
    d.payload.assign(data, data + size);
    recorder_.write(d);
  }
  hub_.decode(data, size, from, run_ns);
}

void LiveServer::on_tick(std::int64_t steady) {
  const std::int64_t run_ns = steady - origin_steady_;
  hub_.expire(run_ns);
  if (recorder_.is_open() && steady >= next_flush_) {
    recorder_.flush();
    next_flush_ = steady + kRecorderFlushNs;
  }
  if (keepalive_ && steady >= next_keepalive_) {
    for (const std::string& joint : hub_.synapse_joints_in_use()) {
      listener_->send(*keepalive_, input::synapse_keepalive(joint));
    }
    next_keepalive_ = steady + kKeepaliveNs;
  }
}

bool LiveServer::send_event(input::Bytes bytes, OverRate over) {
  if (!listener_ || event_targets_.empty()) return true;
  if (!event_limit_.allow(steady_ns())) {
    if (over == OverRate::drop) outbound_.events_dropped += event_targets_.size();
    return false;
  }
  for (const auto& target : event_targets_) listener_->send(target, bytes);
  outbound_.events += event_targets_.size();
  return true;
}

RunState LiveServer::state() const {
  RunState s;
  s.sim = &driver_.sim();
  s.dropped_ns = clock_.dropped_ns();
  s.osc = hub_.counters();
  s.sources = hub_.source_counters();
  mouse_.add_to(s.sources);
  s.resets = driver_.counters().resets;
  s.mode = "run";
  s.wall_time_s = static_cast<double>(steady_ns() - origin_steady_) * 1e-9;
  s.frames = frames_;
  if (listener_) s.osc.kernel_dropped = listener_->kernel_dropped();
  s.outbound = outbound_;
  return s;
}

void LiveServer::reply_status(const input::ControlRequest& r) {
  if (!listener_) return;
  // A reply is ~60x its request: without a limit, spoofed requests would make curtain an
  // amplifier aimed at whoever the forged source address names.
  if (!reply_limit_.allow(steady_ns())) {
    ++outbound_.replies_dropped;
    return;
  }
  ++outbound_.replies;
  const RunState s = state();
  const sim::Cloth& c = driver_.sim().cloth();
  input::StatusSummary summary;
  summary.sim_time_s = static_cast<double>(driver_.sim().time_ns()) * 1e-9;
  summary.fps = fps_;
  summary.active_sources = static_cast<std::int32_t>(driver_.sim().pointers().active_count());
  summary.links_torn = static_cast<std::int32_t>(driver_.sim().links_torn());
  summary.links_total = static_cast<std::int32_t>(c.link_count());
  summary.dropped_time_s = static_cast<double>(clock_.dropped_ns()) * 1e-9;
  summary.state_json = app::state_json(s);
  listener_->send(input::Endpoint{r.sender.address, r.sender.port}, input::status_reply(summary), r.sender.local_port);
}

void LiveServer::wait_for_network() {
  // design.md §3: a datagram stamped before this boundary may still be in decode.
  const std::int64_t give_up = steady_ns() + kNetworkWaitNs;
  while (listener_ && listener_->busy() && steady_ns() < give_up) std::this_thread::yield();
}

void LiveServer::feed_driver() {
  samples_.clear();
  controls_.clear();
  hub_.drain(samples_, controls_);
  // Run time to sim time: the sim falls behind the wall clock by the dropped time.
  const std::int64_t dropped = clock_.dropped_ns();
  for (auto& s : samples_) {
    s.time_ns -= dropped;
    driver_.push_sample(s);
  }
  for (auto& c : controls_) {
    c.time_ns -= dropped;
    driver_.push_control(c);
  }
}

void LiveServer::handle_source_events() {
  events_.clear();
  hub_.drain_events(events_);
  for (const auto& e : events_) {
    log_.debug(std::string(e.entered ? "source entered: " : "source left: ") + e.id);
    send_event(input::pointer_event(e.entered, e.id, input::dialect_name(e.dialect)));
  }
  const sim::TearTally tears = driver_.take_tears();
  pending_tears_.count += tears.count;
  pending_tears_.sum_x += tears.sum_x;
  pending_tears_.sum_y += tears.sum_y;
  if (pending_tears_.count > 0) {
    // Over the event rate the tears wait for the next event that goes out, so the count
    // a sound patch adds up stays exact.
    const double n = static_cast<double>(pending_tears_.count);
    const bool sent = send_event(
        input::tear_event(static_cast<std::int32_t>(std::min<std::uint64_t>(pending_tears_.count, 0x7fffffff)),
                          static_cast<float>(pending_tears_.sum_x / n), static_cast<float>(pending_tears_.sum_y / n)),
        OverRate::hold);
    if (sent) pending_tears_ = sim::TearTally{};
  }
}

void LiveServer::check_reload(std::int64_t now) {
  if (options_.config_path.empty() || now < next_reload_check_) return;
  next_reload_check_ = now + kReloadCheckNs;
  const std::int64_t mtime = file_mtime_ns(options_.config_path);
  if (mtime == 0 || mtime == config_mtime_) return;
  config_mtime_ = mtime;
  config::LoadResult loaded = config::load(options_.config_path, options_.sets);
  if (!loaded.ok()) {
    log_.warn("config " + options_.config_path + " changed but is invalid; keeping the running config: " +
              loaded.errors.front().str());
    return;
  }
  log_.info("config " + options_.config_path + " changed: reloaded");
  if (loaded.config.input.osc.ports != driver_.config().input.osc.ports ||
      loaded.config.input.osc.bind != driver_.config().input.osc.bind) {
    log_.warn("osc.bind and osc.ports take effect at the next start");
  }
  driver_.apply_config(loaded.config, "reload");
}

#ifdef CURTAIN_HAS_WINDOW
void LiveServer::handle_window(std::int64_t now) {
  window_events_.clear();
  window_->poll(window_events_);
  const std::int64_t run_ns = now - origin_steady_;
  for (const auto& e : window_events_) {
    using Kind = render::WindowEvent::Kind;
    switch (e.kind) {
      case Kind::quit: quit_ = true; break;
      case Kind::restart: driver_.restart("'r' key"); break;
      case Kind::toggle_gravity: driver_.set_gravity(!driver_.config().sim.step.gravity_enabled); break;
      case Kind::save_config: {
        const std::string path = options_.config_path.empty() ? "curtain.toml" : options_.config_path;
        const config::SaveResult r = config::save_config(path, driver_.config());
        if (r.ok) {
          log_.info("config saved to " + r.path + " (" + std::to_string(r.changed) + " keys changed)");
          if (r.path == options_.config_path) config_mtime_ = file_mtime_ns(r.path);  // not a reload
        } else {
          log_.error("config not saved: " + r.error);
        }
        break;
      }
      case Kind::mouse:
        mouse_.press(e.x, e.y, e.action, run_ns, driver_.config(), hub_);
        break;
      case Kind::mouse_up:
        mouse_.release(run_ns, hub_);
        break;
      case Kind::set_value: {
        const std::string error = driver_.apply_setting(e.key, e.value);
        if (!error.empty()) log_.warn("panel setting rejected: " + error);
        break;
      }
    }
  }
}

void LiveServer::draw_window(double frame_ms, double substeps) {
  const config::Config& c = driver_.config();
  const bool interpolate = c.render.interpolate;
  sim::capture(driver_.sim(), view_, interpolate);
  view_.alpha = interpolate ? static_cast<float>(clock_.leftover_ns()) / static_cast<float>(clock_.timestep_ns()) : 1.0f;
  render::HudInfo hud;
  hud.fps = fps_;
  hud.sim_ms_per_frame = frame_ms;
  hud.substeps_per_frame = substeps;
  hud.dropped_s = static_cast<double>(clock_.dropped_ns()) * 1e-9;
  hud.sim_time_s = static_cast<double>(driver_.sim().time_ns()) * 1e-9;
  const input::SourceCounters sources = hub_.source_counters();
  for (std::size_t d = 0; d < hud.active_by_dialect.size(); ++d) hud.active_by_dialect[d] = sources.active_by_dialect[d];
  hud.active_by_dialect[static_cast<std::size_t>(input::Dialect::mouse)] = mouse_.active() ? 1 : 0;
  hud.links_torn = driver_.sim().links_torn();
  hud.links_total = driver_.sim().cloth().link_count();
  const input::OscCounters osc = hub_.counters();
  hud.osc_datagrams = osc.datagrams;
  hud.osc_malformed = osc.malformed;
  hud.asleep = driver_.sim().asleep();
  hud.gravity = c.sim.step.gravity_enabled;
  render::TuningValues tuning;
  tuning.force_scale = c.sim.pointer.force_scale;
  tuning.influence_radius = c.sim.pointer.influence_radius;
  tuning.tear_radius = c.sim.pointer.tear_radius;
  tuning.tear_distance = c.sim.tear.distance;
  tuning.iterations = c.sim.step.iterations;
  tuning.timestep_ms = static_cast<float>(c.sim.step.timestep_ns) * 1e-6f;
  tuning.gravity = c.sim.step.gravity;
  window_->draw(view_, hud, tuning);
}
#endif

int LiveServer::run(SignalWatch& signals) {
  const config::Config& cfg = driver_.config();
  const std::int64_t h = cfg.sim.step.timestep_ns;
  std::optional<std::int64_t> stop_substeps;
  if (options_.stop_at_s) {
    const auto stop_ns = static_cast<std::int64_t>(std::llround(*options_.stop_at_s * 1e9));
    stop_substeps = (stop_ns + h - 1) / h;  // substep ceil(S/h)
  }
  config_mtime_ = file_mtime_ns(options_.config_path);
  // SIGTERM cuts even a single long substep short (sim::StepContext::abandon).
  driver_.set_abandon_flag(&signals.stop_flag());

#ifdef CURTAIN_HAS_WINDOW
  if (!options_.headless) {
    std::string error;
    window_ = render::Window::open(cfg.render, cfg.sim.world.width, cfg.sim.world.height, error);
    if (!window_) log_.warn("no window (" + error + "): running headless; OSC, events and recording carry on");
  }
#else
  if (!options_.headless) log_.warn("built without the window (CURTAIN_WITH_RENDER=OFF): running headless");
#endif
  if (!is_loopback(cfg.input.osc.bind)) {
    log_.warn("osc.bind is " + cfg.input.osc.bind + ", not loopback: anyone on that network can send input. "
              "Limit it with input.allow; control is limited to control.allow");
  }

  origin_steady_ = steady_ns();
  origin_realtime_ = realtime_ns();
  if (!options_.record_path.empty()) {
    std::string error;
    if (!recorder_.open(options_.record_path, error)) {
      log_.error("cannot record: " + error);
      return 1;
    }
    recorder_.write(pcap::make_origin_marker(origin_realtime_, 0x7f000001));
    recorder_.flush();
    log_.info("recording every datagram to " + options_.record_path);
  }
  listener_ = std::make_unique<input::UdpListener>(
      cfg.input.osc,
      input::UdpListener::Callbacks{
          [this](const std::uint8_t* d, std::size_t n, const input::Sender& f, std::int64_t t) { on_datagram(d, n, f, t); },
          [this](std::int64_t t) { on_tick(t); },
          [this](int level, const std::string& line) { log_.write(level == 0 ? LogLevel::info : level == 1 ? LogLevel::warn : LogLevel::error, line); }});
  listener_->start();
  if (!cfg.input.osc.ports.empty() && listener_->bound_ports().empty()) {
    log_.warn("no OSC port could be bound: only the mouse drives the curtain");
  }

  log_.info("curtain running: " + std::to_string(cfg.sim.cloth.columns) + "x" + std::to_string(cfg.sim.cloth.rows) +
            " cloth, h = " + std::to_string(static_cast<double>(h) * 1e-6).substr(0, 5) + " ms, K = " +
            std::to_string(cfg.sim.step.iterations));

  std::int64_t last = origin_steady_;
  std::int64_t next_status = origin_steady_ + static_cast<std::int64_t>(cfg.log.status_s * 1e9);
  std::int64_t status_frames = 0;
  std::int64_t fps_window_start = origin_steady_, fps_frames = 0, fps_window_substeps = 0;
  double fps_window_sim_ms = 0.0;
  bool stop = false;
  while (!stop) {
    const std::int64_t now = steady_ns();
    const int due = clock_.advance(now - last);
    last = now;
#ifdef CURTAIN_HAS_WINDOW
    if (window_) handle_window(now);
#endif
    const std::int64_t step_start = steady_ns();
    int ran = 0;
    for (int i = 0; i < due; ++i) {
      if (stop_substeps && driver_.sim().counters().substeps >= *stop_substeps) break;
      if (signals.stop_requested()) break;  // a heavy cloth's frame must not delay SIGTERM
      wait_for_network();
      feed_driver();
      driver_.substep();
      ++ran;
    }
    const double step_ms = static_cast<double>(steady_ns() - step_start) * 1e-6;
    handle_source_events();
    ++frames_;
    ++status_frames;
    ++fps_frames;
    fps_window_sim_ms += step_ms;
    fps_window_substeps += ran;
    if (now - fps_window_start >= kSecond) {
      fps_ = static_cast<double>(fps_frames) * 1e9 / static_cast<double>(now - fps_window_start);
      average_sim_ms_ = fps_window_sim_ms / static_cast<double>(fps_frames);
      average_substeps_ = static_cast<double>(fps_window_substeps) / static_cast<double>(fps_frames);
      fps_window_start = now;
      fps_frames = 0;
      fps_window_substeps = 0;
      fps_window_sim_ms = 0.0;
    }
#ifdef CURTAIN_HAS_WINDOW
    if (window_) draw_window(average_sim_ms_, average_substeps_);
    if (quit_) {
      log_.info("quit from the window");
      stop = true;
    }
#else
    (void)step_ms;
#endif
    check_reload(now);
    if (stop_substeps && driver_.sim().counters().substeps >= *stop_substeps) stop = true;
    if (options_.duration_s > 0 && now - origin_steady_ >= static_cast<std::int64_t>(options_.duration_s * 1e9)) stop = true;
    if (signals.stop_requested()) {
      log_.info("signal " + std::to_string(signals.signal()) + " received: shutting down");
      stop = true;
    }
    if (cfg.log.status_s > 0 && now >= next_status) {
      const sim::Simulation& s = driver_.sim();
      char line[256];
      std::snprintf(line, sizeof line,
                    "status: sim %.1f s, %.0f fps, %zu active sources, %llu/%zu links torn, %lld resets, dropped %.3f s%s",
                    static_cast<double>(s.time_ns()) * 1e-9, fps_, s.pointers().active_count(),
                    static_cast<unsigned long long>(s.links_torn()), s.cloth().link_count(),
                    static_cast<long long>(driver_.counters().resets), static_cast<double>(clock_.dropped_ns()) * 1e-9,
                    s.asleep() ? ", asleep" : "");
      log_.info(line);
      status_frames = 0;
      next_status = now + static_cast<std::int64_t>(cfg.log.status_s * 1e9);
    }
    if (stop) break;
    bool paced_by_window = false;
#ifdef CURTAIN_HAS_WINDOW
    paced_by_window = window_ && driver_.config().render.vsync;
#endif
    if (!paced_by_window) {
      // Headless: wake once per substep; a sleeping cloth costs a wake-up per h.
      const std::int64_t wait = std::clamp<std::int64_t>(clock_.timestep_ns() - clock_.leftover_ns(), 200'000, 50'000'000);
      std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
    }
  }

#ifdef CURTAIN_HAS_WINDOW
  if (window_ && !options_.screenshot.empty()) {
    std::string error;
    if (window_->screenshot(options_.screenshot, error)) {
      log_.info("screenshot written to " + options_.screenshot);
    } else {
      log_.error("screenshot failed: " + error);
    }
  }
#endif
  listener_->stop();  // the network thread is gone: the recorder is ours now
  if (recorder_.is_open()) {
    recorder_.flush();
    log_.info("recording closed: " + std::to_string(recorder_.records()) + " records in " + options_.record_path);
    recorder_.close();
  }
  int exit_code = 0;
#ifdef CURTAIN_HAS_WINDOW
  const bool need_headless_shot = !window_ && !options_.screenshot.empty();
#else
  const bool need_headless_shot = !options_.screenshot.empty();
#endif
  if (need_headless_shot) {
#ifdef CURTAIN_HAS_WINDOW
    sim::capture(driver_.sim(), view_);
    std::string error;
    const auto& r = driver_.config().render;
    if (render::write_headless_png(view_, r, r.window_width, r.window_height, options_.screenshot, error)) {
      log_.info("screenshot written to " + options_.screenshot + " (software renderer)");
    } else {
      log_.error("screenshot failed: " + error);
      exit_code = 1;
    }
#else
    log_.error("screenshot needs the render module (CURTAIN_WITH_RENDER=ON)");
    exit_code = 1;
#endif
  }
  if (!options_.state_out.empty()) {
    std::string error;
    if (!write_state_file(options_.state_out, state(), error)) {
      log_.error(error);
      exit_code = 1;
    }
  }
  return exit_code;
}

}  // namespace

int run_live(const RunOptions& o, Logger& log, SignalWatch& signals) {
  config::LoadResult loaded = config::load(o.config_path, o.sets);
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors) log.error(e.str());
    return 2;
  }
  log.set_level(parse_log_level(loaded.config.log.level));
  LiveServer server(loaded.config, o, log);
  return server.run(signals);
}

}  // namespace curtain::app
