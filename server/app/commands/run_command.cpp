// `curtain run`: the live server. The main thread runs the frames (the runtime: clock,
// substeps, frontend; plus events out, reloads and logs). The network thread receives,
// records and decodes datagrams, and owns what it reads (NetworkThreadState); the main thread
// changes it only by posting to that thread. docs/architecture.md, Threads.
#include "run_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <thread>

#include "curtain/app/config_watch.hpp"
#include "curtain/app/frontend.hpp"
#include "curtain/app/output_files.hpp"
#include "curtain/app/packet_source.hpp"
#include "curtain/app/recording.hpp"
#include "curtain/app/runtime.hpp"
#include "curtain/app/startup.hpp"
#include "curtain/app/state_file.hpp"
#include "curtain/config/load.hpp"
#include "curtain/input/net_address.hpp"
#include "curtain/input/osc_encode.hpp"
#include "curtain/pcap/pcap_file.hpp"
#include "curtain/util/format.hpp"
#include "curtain/util/rate_limiter.hpp"
#include "service_notify.hpp"

namespace curtain::app {

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

constexpr std::int64_t kSecond = 1'000'000'000;
// Synapse stops sending a joint 3 s after its last /<joint>_trackjointpos request
// (docs/bridges.md, The Synapse keep-alive); every 2 s keeps every joint in use alive.
constexpr std::int64_t kKeepaliveNs = 2 * kSecond;
constexpr std::int64_t kReloadCheckNs = kSecond;
constexpr std::int64_t kRejectionLogNs = 10 * kSecond;
constexpr std::int64_t kNetworkWaitNs = 5'000'000;  // longest wait for an in-flight datagram

bool is_loopback(const std::string& address) {
  const auto a = input::parse_ipv4(address);
  return a && (*a >> 24) == 127;
}

std::int64_t to_ns(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e9)); }

// The settings the network thread reads. It has its own copy; a change is posted to it.
struct NetworkSettings {
  std::uint32_t bind_address = 0x7f000001;   // osc.bind: the recorded datagrams' destination
  std::optional<input::Endpoint> keepalive;  // osc.synapse_keepalive
  RecordLimits record;                       // record.*

  static NetworkSettings of(const config::Config& c) {
    NetworkSettings s;
    s.bind_address = input::parse_ipv4(c.input.osc.bind).value_or(0x7f000001);
    if (!c.input.osc.synapse_keepalive.empty()) s.keepalive = input::parse_endpoint(c.input.osc.synapse_keepalive);
    s.record.keep = c.record.keep;
    s.record.rotate_bytes = static_cast<std::uint64_t>(std::llround(c.record.rotate_mb * 1e6));
    s.record.rotate_ns = to_ns(c.record.rotate_s);
    return s;
  }
};

// Everything the network thread touches besides the hub, which locks its own state.
// While the listener runs only the network thread uses it; after stop(), the main thread.
struct NetworkThreadState {
  explicit NetworkThreadState(util::Logger& log) : recording(log) {}
  void apply(const NetworkSettings& s) {
    settings = s;
    recording.set_limits(s.record);
  }
  NetworkSettings settings;
  Recording recording;
  std::int64_t next_keepalive_ns = 0;
};

class LiveServer final : public PacketSink {
 public:
  LiveServer(const config::Config& config, const RunOptions& options, util::Logger& log,
             std::vector<render::DecodedImage> images)
      : options_(options),
        images_(std::move(images)),
        log_(log),
        runtime_(config, log,
                 RuntimeHooks{[this](const input::ControlRequest& r) { reply_status(r); },
                              [this](const config::Config& c) { config_changed(c); },
                              [this](const char*) { send_event(input::reset_event()); },
                              [this](const std::string& path) { config_watch_.written(path); }},
                 options.config_path),
        net_(log),
        reply_limit_(config.input.control.max_replies_per_s),
        event_limit_(config.events.max_per_s),
        config_watch_(options.config_path, config.config.tuned_path) {
    net_.apply(NetworkSettings::of(config));
    event_targets_ = parse_targets(config);
  }

  int run(util::SignalWatch& signals);

 private:
  // The window, the recording and the sockets; the exit code when the run cannot go on.
  std::optional<int> start(util::SignalWatch& signals);
  // One frame: the substeps due, events out, the picture, reloads and logs, then the wait
  // for the next; false once the run should stop.
  bool frame(util::SignalWatch& signals);
  // The substeps a frame owes, dealt again when one of them changes h; how many ran.
  int run_substeps(int due, std::int64_t dealt_h, const util::SignalWatch& signals);
  // The screenshot, the recording closed, the state file; the exit code.
  int finish();
  static std::vector<input::Endpoint> parse_targets(const config::Config& c);
  void config_changed(const config::Config& c);
  bool start_recording();
  void start_listener();
  // PacketSink, on the network thread: each datagram is recorded, then decoded; the tick
  // expires sources, flushes and rotates the recording and sends keep-alives.
  void packet(const Packet& p) override;
  void tick(std::int64_t run_ns) override;
  // A level change adaptive quality made, into the recording (on the network thread) as
  // the /curtain/quality datagram a replay applies at the same boundary.
  void record_control(const input::ControlRequest& r);

  void reply_status(const input::ControlRequest& r);
  // What happens to an event over events.max_per_s: dropped and counted (enter, leave,
  // reset), or held by the caller for the next one (tears, so their count stays exact).
  enum class OverRate { drop, hold };
  // Sends to every events.target within events.max_per_s; false when over the rate.
  bool send_event(input::Bytes bytes, OverRate over = OverRate::drop);
  // A substep must not start while a datagram stamped before its boundary is in decode.
  void wait_for_network();
  void send_source_events();
  void check_reload(std::int64_t now);
  void log_status();
  // Control requests from outside control.allow: one warning per kRejectionLogNs at most,
  // with the count and the newest sender, so a flood cannot flood the log.
  void log_rejections(std::int64_t now, bool at_exit = false);
  void finish_recording();
  // The window as render.window says (auto, required, off), or headless for --headless.
  // False when a required display never came.
  bool attach_frontend(util::SignalWatch& signals);
  RunState state() const;
  // The window's display is gone: headless from now on, or (render.window = "required")
  // false, to exit 1.
  bool display_gone();
  // The test hook CURTAIN_TEST_HANG_AFTER_S: frames stop until a stop signal.
  void hang_if_asked(std::int64_t now, const util::SignalWatch& signals);
  // Sleeps until the next frame of the one that started at `frame_start` is due.
  void pace_frame(std::int64_t frame_start);

  RunOptions options_;
  std::vector<render::DecodedImage> images_;  // decoded by the start's config check, until the frontend has them
  util::Logger& log_;
  Runtime runtime_;
  NetworkThreadState net_;                      // the network thread's, while it runs
  std::unique_ptr<LivePackets> packets_;        // the sockets, from start_listener()
  std::vector<input::Endpoint> event_targets_;  // main thread
  util::RateLimiter reply_limit_;               // control.max_replies_per_s
  util::RateLimiter event_limit_;               // events.max_per_s
  OutboundCounters outbound_;
  sim::TearTally pending_tears_;  // tears not yet sent (held back by the event rate)
  std::vector<input::SourceEvent> events_;
  std::int64_t origin_steady_ = 0;
  std::int64_t origin_realtime_ = 0;
  ConfigWatch config_watch_;  // the config file and its tuned file, for reloads
  ServiceNotifier service_;   // systemd's readiness and watchdog (nothing outside systemd)
  int exit_code_ = 0;         // 1 once a required window's display is gone
  // CURTAIN_TEST_HANG_AFTER_S: from this run time on, the main loop stops advancing (a
  // hung driver or a deadlock, for the watchdog's test); only a stop signal ends it.
  std::optional<std::int64_t> hang_after_ns_;
  std::int64_t next_reload_check_ = 0;
  std::int64_t next_rejection_log_ = 0;
  std::optional<std::int64_t> stop_ns_;  // --stop-at, ns of sim time
  std::int64_t last_frame_ = 0;          // steady time of the last frame's start
  std::int64_t next_status_ = 0;         // steady time of the next status line
};

std::vector<input::Endpoint> LiveServer::parse_targets(const config::Config& c) {
  std::vector<input::Endpoint> targets;
  for (const auto& t : c.events.targets) {
    if (auto e = input::parse_endpoint(t)) targets.push_back(*e);
  }
  return targets;
}

void LiveServer::config_changed(const config::Config& c) {
  reply_limit_.set_rate(c.input.control.max_replies_per_s);
  event_limit_.set_rate(c.events.max_per_s);
  event_targets_ = parse_targets(c);
  if (packets_) {
    packets_->listener().post([this, settings = NetworkSettings::of(c)] { net_.apply(settings); });
  } else {
    net_.apply(NetworkSettings::of(c));
  }
}

void LiveServer::packet(const Packet& p) {
  if (net_.recording.is_open()) {
    pcap::UdpDatagram d;
    d.time_ns = origin_realtime_ + p.stamp_ns;  // replay recovers the stamp exactly from the marker
    d.src_addr = p.from.address;
    d.src_port = p.from.port;
    d.dst_addr = net_.settings.bind_address;
    d.dst_port = p.from.local_port;
    d.payload.assign(p.data, p.data + p.size);
    net_.recording.write(d);
  }
  // The stamp decides (and is what the recording stores); the kernel's receive time
  // only measures latency, so a replay, which has no such time, decides the same.
  runtime_.handoff().decode(p.data, p.size, p.from, p.stamp_ns, p.received_ns);
}

void LiveServer::record_control(const input::ControlRequest& r) {
  if (!packets_) return;
  // Stamped in run time at the boundary it takes effect at, like a datagram that arrived
  // just before it, so a replay decodes it in time for that boundary.
  const input::Bytes bytes = Runtime::quality_datagram(r);
  const std::int64_t stamp = r.time_ns + runtime_.clock().dropped_ns();
  const std::uint16_t port = static_cast<std::uint16_t>(runtime_.config().input.osc.ports.front());
  packets_->listener().post([this, bytes, stamp, port, sender = r.sender] {
    if (!net_.recording.is_open()) return;
    pcap::UdpDatagram d;
    d.time_ns = origin_realtime_ + stamp;
    d.src_addr = sender.address;
    d.src_port = sender.port;
    d.dst_addr = net_.settings.bind_address;
    d.dst_port = port;
    d.payload = bytes;
    net_.recording.write(d);
  });
}

void LiveServer::tick(std::int64_t run_ns) {
  runtime_.handoff().expire(run_ns);
  net_.recording.tick(origin_realtime_ + run_ns);
  if (net_.settings.keepalive && run_ns >= net_.next_keepalive_ns) {
    for (const std::string& joint : runtime_.handoff().synapse_joints_in_use()) {
      packets_->listener().send(*net_.settings.keepalive, input::synapse_keepalive(joint));
    }
    net_.next_keepalive_ns = run_ns + kKeepaliveNs;
  }
}

bool LiveServer::send_event(input::Bytes bytes, OverRate over) {
  if (!packets_ || event_targets_.empty()) return true;
  if (!event_limit_.allow(steady_ns())) {
    if (over == OverRate::drop) outbound_.events_dropped += event_targets_.size();
    return false;
  }
  for (const auto& target : event_targets_) packets_->listener().send(target, bytes);
  outbound_.events += event_targets_.size();
  return true;
}

RunState LiveServer::state() const {
  RunState s = runtime_.state("run");
  s.wall_time_s = static_cast<double>(steady_ns() - origin_steady_) * 1e-9;
  if (packets_) s.osc.kernel_dropped = packets_->listener().kernel_dropped();
  s.outbound = outbound_;
  s.latency_to_substep = runtime_.latency().to_substep().summary();
  s.latency_to_frame = runtime_.latency().to_frame().summary();
  return s;
}

void LiveServer::reply_status(const input::ControlRequest& r) {
  if (!packets_) return;
  // A reply is ~60x its request: without a limit, spoofed requests would make curtain an
  // amplifier aimed at whoever the forged source address names.
  if (!reply_limit_.allow(steady_ns())) {
    ++outbound_.replies_dropped;
    return;
  }
  ++outbound_.replies;
  const sim::Simulation& sim = runtime_.sim();
  input::StatusSummary summary;
  summary.sim_time_s = static_cast<double>(sim.time_ns()) * 1e-9;
  summary.fps = runtime_.fps();
  summary.active_sources = static_cast<std::int32_t>(sim.pointers().active_count());
  summary.links_torn = static_cast<std::int32_t>(sim.links_torn());
  summary.links_total = static_cast<std::int32_t>(sim.cloth().link_count());
  summary.dropped_time_s = static_cast<double>(runtime_.clock().dropped_ns()) * 1e-9;
  summary.state_json = app::state_json(state());
  // Always the request's own host; the port the request named, else control.reply_port,
  // else the one it came from.
  const int configured = runtime_.config().input.control.reply_port;
  const std::uint16_t port = r.reply_port != 0 ? r.reply_port
                             : configured != 0 ? static_cast<std::uint16_t>(configured)
                                               : r.sender.port;
  packets_->listener().send(input::Endpoint{r.sender.address, port}, input::status_reply(summary), r.sender.local_port);
}

void LiveServer::wait_for_network() {
  const std::int64_t give_up = steady_ns() + kNetworkWaitNs;
  while (packets_ && packets_->listener().busy() && steady_ns() < give_up) std::this_thread::yield();
}

void LiveServer::send_source_events() {
  events_.clear();
  runtime_.handoff().drain_events(events_);
  for (const auto& e : events_) {
    log_.debug(std::string(e.entered ? "source entered: " : "source left: ") + e.id);
    send_event(input::pointer_event(e.entered, e.id, input::dialect_name(e.dialect)));
  }
  pending_tears_.add(runtime_.controller().take_tears());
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
  const ConfigWatch::Check seen = config_watch_.check();
  for (const std::string& line : seen.warnings) log_.warn(line);
  for (const std::string& line : seen.notes) log_.info(line);
  if (!seen.reload) return;
  // Only the images' headers: a changed image is decoded by the window's loader thread,
  // never here on the frame loop's thread.
  config::LoadResult loaded = config::load(options_.config_path, options_.sets, config::ImageCheck::header);
  if (!loaded.ok()) {
    log_.warn("config " + options_.config_path +
              " changed but is invalid; keeping the running config: " + loaded.errors.front().str());
    return;
  }
  log_.info("config " + options_.config_path + " changed: reloaded");
  log_tuned_file(loaded, log_);
  config_watch_.set_tuned_path(loaded.config.config.tuned_path);
  const config::Config& running = runtime_.config();
  if (loaded.config.input.osc.ports != running.input.osc.ports ||
      loaded.config.input.osc.bind != running.input.osc.bind) {
    log_.warn("osc.bind and osc.ports take effect at the next start");
  }
  runtime_.reload(loaded.config, "reload of " + options_.config_path);
}

void LiveServer::log_status() {
  const sim::Simulation& s = runtime_.sim();
  const SimController& controller = runtime_.controller();
  const std::string quality = controller.adaptive()
                                  ? util::format_text(", quality level %d (%lld changes)", controller.quality_level(),
                                                      static_cast<long long>(controller.quality_counters().changes))
                                  : "";
  char line[320];
  std::snprintf(
      line, sizeof line,
      "status: sim %.1f s, %.0f fps, %zu active sources, %llu/%zu links torn, %lld resets, dropped %.3f s%s%s",
      static_cast<double>(s.time_ns()) * 1e-9, runtime_.fps(), s.pointers().active_count(),
      static_cast<unsigned long long>(s.links_torn()), s.cloth().link_count(),
      static_cast<long long>(controller.counters().resets), static_cast<double>(runtime_.clock().dropped_ns()) * 1e-9,
      quality.c_str(), s.asleep() ? ", asleep" : "");
  log_.info(line);
  service_.status(line);
}

void LiveServer::log_rejections(std::int64_t now, bool at_exit) {
  for (const std::string& line : runtime_.handoff().take_unrecognised(now - origin_steady_, at_exit)) log_.warn(line);
  if (now < next_rejection_log_ && !at_exit) return;
  const InputHandoff::Rejections r = runtime_.handoff().take_rejections();
  if (r.count == 0) return;
  const char* address = input::control_address(r.last.kind);
  log_.warn(std::to_string(r.count) + " control request(s) rejected: the sender is not in control.allow (the last: " +
            address + " from " + input::format_ipv4(r.last.sender.address) + ":" + std::to_string(r.last.sender.port) +
            "; at most one such line per 10 s)");
  next_rejection_log_ = now + kRejectionLogNs;
}

bool LiveServer::start_recording() {
  if (options_.record_path.empty()) return true;
  std::string error;
  std::string listening = "osc.ports=[";
  for (const int port : runtime_.config().input.osc.ports) {
    listening += (listening.back() == '[' ? "" : ", ") + std::to_string(port);
  }
  listening += "]";
  if (!net_.recording.open(options_.record_path, net_.settings.record, listening, origin_realtime_, error)) {
    log_.error("cannot record: " + error);
    return false;
  }
  log_.info("recording every datagram to " + options_.record_path);
  return true;
}

void LiveServer::start_listener() {
  const config::Config& cfg = runtime_.config();
  packets_ = std::make_unique<LivePackets>(cfg.input.osc, origin_steady_, log_);
  std::string error;
  if (!packets_->start(*this, error)) {  // from here on net_ is the network thread's
    log_.warn(error + ": only the mouse drives the curtain");
  }
}

void LiveServer::finish_recording() { net_.recording.close(); }

bool LiveServer::attach_frontend(util::SignalWatch& signals) {
  const config::Config& cfg = runtime_.config();
  if (options_.headless || cfg.render.window == "off") {
    runtime_.attach(headless_frontend(cfg));
    images_.clear();
    return true;
  }
  if (cfg.render.window == "auto") {
    runtime_.attach(open_frontend(cfg, true, "running headless; OSC, events and recording carry on", log_, images_));
    images_.clear();
    return true;
  }
  // required: a gallery's window must come back, so wait for the display (X may still be
  // starting after a reboot), then give up loudly and let the supervisor try again.
  constexpr auto kRetry = std::chrono::milliseconds(500);
  const auto give_up = Clock::now() + std::chrono::nanoseconds(to_ns(cfg.render.display_wait_s));
  std::string error;
  bool told = false;
  for (;;) {
    if (auto frontend = open_window_frontend(cfg, error, images_)) {
      if (told) log_.info("the display is there: window open");
      runtime_.attach(std::move(frontend));
      images_.clear();
      return true;
    }
    if (Clock::now() >= give_up || signals.stop_requested()) break;
    if (!told) {
      log_.warn("no window yet (" + error + "): render.window = \"required\", waiting up to " +
                util::format_text("%g", cfg.render.display_wait_s) + " s for the display");
      service_.status("waiting for the display (" + error + ")");
      service_.extend_start(to_ns(cfg.render.display_wait_s) + 10 * kSecond);
      told = true;
    }
    service_.alive();  // the wait is the loop's work now: the watchdog must not end it
    std::this_thread::sleep_for(kRetry);
  }
  if (signals.stop_requested()) {
    log_.info(std::string(signals.reason()) + " received while waiting for the display: shutting down");
    return false;
  }
  log_.error("no window (" + error + ") and render.window = \"required\": exiting 1 after waiting " +
             util::format_text("%g", cfg.render.display_wait_s) + " s, for the supervisor to start curtain again");
  return false;
}

void LiveServer::pace_frame(std::int64_t frame_start) {
  const Frontend& frontend = runtime_.frontend();
  const sim::FixedStepClock& clock = runtime_.clock();
  const std::int64_t h = clock.timestep_ns();
  // The frontend's interval (render.max_fps, or the slow rate of a hidden window) from
  // this frame's start: measured, so a vsync that was refused or ignored, whose swap
  // returns at once, cannot make the loop spin.
  std::int64_t wake = frame_start + frontend.frame_interval_ns();
  if (!frontend.paces_frames()) {
    // Wake when the next substep is due: its start boundary, h - leftover after the
    // instant the clock was advanced (the frame's start), not after this frame's work,
    // which would make every substep that much late. A sleeping cloth costs a wake-up per h.
    wake = std::max(wake, frame_start + std::clamp<std::int64_t>(h - clock.leftover_ns(), 200'000, 50'000'000));
  }
  // Never so late that the next frame owes more than sim.max_substeps substeps: those
  // would be dropped. A frame cap slows the picture, never the sim.
  wake = std::min(wake, frame_start + runtime_.config().sim.step.max_substeps * h - clock.leftover_ns());
  const std::int64_t asleep = steady_ns(), rest = wake - asleep;
  if (rest > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(rest));
  // What the OS gave back against what was asked: a wake far past it, on a busy machine,
  // is what drops time (FrameTimes says so).
  runtime_.frame_waited(std::max<std::int64_t>(rest, 0), steady_ns() - asleep);
}

std::optional<int> LiveServer::start(util::SignalWatch& signals) {
  const config::Config& cfg = runtime_.config();
  if (options_.stop_at_s) stop_ns_ = to_ns(*options_.stop_at_s);
  // SIGTERM and --duration cut even a single long substep short (sim::StepContext::abandon).
  runtime_.controller().set_abandon_flag(&signals.stop_flag());
  if (!attach_frontend(signals)) return signals.stop_requested() ? 0 : 1;
  if (!is_loopback(cfg.input.osc.bind)) {
    log_.warn("osc.bind is " + cfg.input.osc.bind +
              ", not loopback: anyone on that network can send input. "
              "Limit it with input.allow; control is limited to control.allow");
  }
  origin_steady_ = steady_ns();
  origin_realtime_ = realtime_ns();
  // --duration raises the stop flag from the signal watcher, so it cuts a long substep
  // short as SIGTERM does, and it is seen between substeps of a heavy frame.
  signals.stop_after(options_.duration_s);
  if (!start_recording()) return 1;
  start_listener();
  log_.info("curtain running: " + std::to_string(cfg.sim.cloth.columns) + "x" +
            std::to_string(sim::cloth_rows(cfg.sim.cloth, cfg.sim.world)) + " cloth, h = " +
            std::to_string(static_cast<double>(runtime_.sim().def().step.timestep_ns) * 1e-6).substr(0, 5) +
            " ms, K = " + std::to_string(runtime_.sim().def().step.iterations) +
            (runtime_.controller().adaptive() ? " (sim.quality = \"adaptive\", level 0 of sim.ladder)" : ""));
  last_frame_ = origin_steady_;
  next_status_ = origin_steady_ + to_ns(cfg.log.status_s);
  if (const char* hang = std::getenv("CURTAIN_TEST_HANG_AFTER_S")) hang_after_ns_ = to_ns(std::atof(hang));
  return std::nullopt;
}

int LiveServer::run_substeps(int due, std::int64_t dealt_h, const util::SignalWatch& signals) {
  int ran = 0;
  for (; ran < due; ++ran) {
    if (runtime_.reached(stop_ns_) || signals.stop_requested()) break;  // a heavy frame must not delay SIGTERM
    wait_for_network();
    const std::int64_t started = steady_ns();
    runtime_.substep();
    const std::int64_t ended = steady_ns();
    runtime_.substep_cost(ended - started);
    runtime_.substep_ended(ended - origin_steady_);
    // Asked after every substep: a frame whose substeps each cost more than h would drop
    // time before its end; a change applies to the next of them.
    if (const std::optional<input::ControlRequest> change = runtime_.adapt(due)) record_control(*change);
    if (runtime_.clock().timestep_ns() != dealt_h) {
      due = ran + 1 + runtime_.redeal(dealt_h, due - ran - 1, 1);
      dealt_h = runtime_.clock().timestep_ns();
    }
  }
  return ran;
}

bool LiveServer::frame(util::SignalWatch& signals) {
  const std::int64_t now = steady_ns();
  int due = runtime_.advance(now - last_frame_);
  std::int64_t dealt_h = runtime_.clock().timestep_ns();
  last_frame_ = now;
  bool stop = false;
  if (!runtime_.handle_frontend_events(now - origin_steady_)) {
    log_.info("quit from the window");
    stop = true;
  }
  if (runtime_.take_display_lost() && !display_gone()) stop = true;
  // A new h from the panel, or from a /curtain/set that a substep applies (and already
  // runs at), deals the rest of the frame's substeps again: dealt at the old h, a larger
  // h would start them before their boundaries, and a replay would part from this run.
  if (runtime_.clock().timestep_ns() != dealt_h) {
    due = runtime_.redeal(dealt_h, due, 0);
    dealt_h = runtime_.clock().timestep_ns();
  }
  const std::int64_t step_start = steady_ns();
  const int ran = stop ? 0 : run_substeps(due, dealt_h, signals);
  send_source_events();
  runtime_.end_frame(now, static_cast<double>(steady_ns() - step_start) * 1e-6, ran);
  runtime_.frame_done(steady_ns() - origin_steady_);
  check_reload(now);
  log_rejections(now);
  if (runtime_.reached(stop_ns_)) stop = true;
  if (options_.duration_s > 0 && static_cast<double>(now - origin_steady_) * 1e-9 >= options_.duration_s) stop = true;
  if (signals.stop_requested()) {
    if (!signals.deadline_passed()) log_.info(std::string(signals.reason()) + " received: shutting down");
    stop = true;
  }
  const double status_s = runtime_.config().log.status_s;
  if (status_s > 0 && now >= next_status_) {
    log_status();
    next_status_ = now + to_ns(status_s);
  }
  service_.ready(runtime_.frontend().has_window() ? "running, window up" : "running headless");  // after frame one
  service_.frame(now, runtime_.frames(), runtime_.sim().counters().substeps);
  if (stop) return false;
  hang_if_asked(now, signals);
  pace_frame(now);
  return true;
}

bool LiveServer::display_gone() {
  // The window never touches the dead server again (render: Platform::display_lost); the
  // cloth, OSC, events and recording go on without it.
  runtime_.attach(headless_frontend(runtime_.config()));
  if (runtime_.config().render.window == "required") {
    log_.error(
        "the display is gone (the X server died or closed the connection) and render.window = \"required\": "
        "exiting 1, for the supervisor to start curtain again");
    exit_code_ = 1;
    return false;
  }
  log_.warn(
      "the display is gone (the X server died or closed the connection): running headless; OSC, events and "
      "recording carry on");
  service_.status("running headless: the display is gone");
  return true;
}

void LiveServer::hang_if_asked(std::int64_t now, const util::SignalWatch& signals) {
  if (!hang_after_ns_ || now - origin_steady_ < *hang_after_ns_) return;
  log_.warn("CURTAIN_TEST_HANG_AFTER_S: the main loop stops advancing (a test of the watchdog)");
  while (!signals.stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

int LiveServer::finish() {
  service_.stopping();
  int exit_code = exit_code_;
  runtime_.log_dropped_since_last_line();
  if (!options_.screenshot.empty()) {
    std::string error;
    if (runtime_.screenshot(options_.screenshot, error)) {
      log_.info("screenshot written to " + options_.screenshot +
                (runtime_.frontend().has_window() ? "" : " (software renderer)"));
    } else {
      log_.error("screenshot failed: " + error);
      exit_code = 1;
    }
  }
  packets_->stop();  // the network thread is gone: net_ is ours now
  finish_recording();
  log_rejections(steady_ns(), true);
  if (!options_.state_out.empty()) {
    std::string error;
    if (!write_state_file(options_.state_out, state(), error)) {
      log_.error(error);
      exit_code = 1;
    }
  }
  return exit_code;
}

int LiveServer::run(util::SignalWatch& signals) {
  if (const std::optional<int> failed = start(signals)) return *failed;
  while (frame(signals)) {
  }
  return finish();
}

}  // namespace

int run_live(const RunOptions& o, util::Logger& log, util::SignalWatch& signals) {
  std::vector<render::DecodedImage> images;
  const std::optional<config::Config> loaded = load_config(o.config_path, o.sets, log, &images);
  if (!loaded) return 2;
  if (const std::string clash = clashing_files({{"--config", o.config_path},
                                                recording_file(o.record_path, loaded->record.keep),
                                                {"--state-out", o.state_out, true},
                                                {"--screenshot", o.screenshot, true}});
      !clash.empty()) {
    log.error("curtain run: " + clash);
    return 2;
  }
  LiveServer server(*loaded, o, log, std::move(images));
  return server.run(signals);
}

}  // namespace curtain::app
