// `curtain replay F`: a recorded session through the same decode entry and the same
// substep boundaries as the live run, so the same config ends in the same state_hash.
//
// Sim time 0 is the live run's own origin when the file carries curtain's origin marker
// (design.md §6), else the first packet. Each datagram is decoded before the first
// substep boundary at or after its time, exactly where the live watermark puts it.
#include "app/replay_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "app/input_hub.hpp"
#include "app/sim_driver.hpp"
#include "app/state_file.hpp"
#include "config/load.hpp"
#include "input/pcap/pcap_file.hpp"
#include "sim/cloth_view.hpp"
#ifdef CURTAIN_HAS_WINDOW
#include "render/window.hpp"
#endif

namespace curtain::app {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::int64_t kExpireEveryNs = 100'000'000;  // as often as the live tick
constexpr double kProgressEveryS = 2.0;

std::string fmt(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c, d);
  return buf;
}

}  // namespace

int run_replay(const ReplayOptions& o, Logger& log, SignalWatch* signals) {
  config::LoadResult loaded = config::load(o.config_path, o.sets);
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors) log.error(e.str());
    return 2;
  }
  const config::Config cfg = loaded.config;
  log.set_level(parse_log_level(cfg.log.level));

  // Two passes over the file: the first finds the origin and the last packet's time (so
  // a session of any length streams instead of sitting in memory), the second replays.
  const auto& ports = cfg.input.osc.ports;
  auto wanted = [&](const capture::UdpDatagram& d) {
    return std::find(ports.begin(), ports.end(), static_cast<int>(d.dst_port)) != ports.end();
  };
  capture::PcapReader reader;
  std::string error;
  if (!reader.open(o.capture_path, error)) {
    log.error(error);
    return 2;
  }
  std::optional<std::int64_t> origin;
  std::int64_t last_time = 0;
  std::uint64_t replayable = 0, other_ports = 0;
  bool has_marker = false;
  {
    capture::UdpDatagram d;
    while (reader.next(d)) {
      if (!origin) {
        if (auto marker = capture::parse_origin_marker(d)) {
          origin = *marker;
          has_marker = true;
          continue;
        }
        origin = d.time_ns;
      }
      if (!wanted(d)) {
        ++other_ports;
        continue;
      }
      ++replayable;
      last_time = d.time_ns;
    }
  }
  if (!reader.warning().empty()) log.warn(reader.warning() + "; replaying the valid prefix");
  const capture::ReadStats stats = reader.stats();
  if (stats.skipped_fragments + stats.skipped_ipv6 + stats.skipped_non_udp + stats.skipped_other + other_ports > 0) {
    log.info("skipped " + std::to_string(stats.skipped_fragments) + " fragments, " + std::to_string(stats.skipped_ipv6) +
             " IPv6, " + std::to_string(stats.skipped_non_udp) + " non-UDP, " + std::to_string(stats.skipped_other) +
             " other packets, and " + std::to_string(other_ports) + " datagrams to ports not in osc.ports");
  }
  if (!origin) origin = 0;
  if (!reader.open(o.capture_path, error)) {
    log.error(error);
    return 2;
  }
  capture::UdpDatagram pending;
  bool have_pending = false;
  bool marker_skipped = !has_marker;
  // The next datagram to replay, in file order.
  auto fetch = [&]() {
    have_pending = false;
    while (reader.next(pending)) {
      if (!marker_skipped) {
        marker_skipped = true;
        continue;
      }
      if (!wanted(pending)) continue;
      have_pending = true;
      return;
    }
  };
  fetch();

  InputHub hub(cfg.input, input::TrackerContext{cfg.sim.world.width, cfg.sim.world.height,
                                                cfg.sim.pointer.force_scale, cfg.sim.pointer.timeout_ns});
  SimDriver driver(cfg, log, SimDriver::Hooks{
                                 {},
                                 [&hub](const config::Config& c) {
                                   hub.configure(c.input, input::TrackerContext{c.sim.world.width, c.sim.world.height,
                                                                                c.sim.pointer.force_scale,
                                                                                c.sim.pointer.timeout_ns});
                                 },
                                 {}});

  const std::int64_t h = cfg.sim.step.timestep_ns;
  const std::int64_t last_ns = replayable == 0 ? 0 : last_time - *origin;
  const std::int64_t end_ns = o.stop_at_s ? static_cast<std::int64_t>(std::llround(*o.stop_at_s * 1e9))
                                          : last_ns + static_cast<std::int64_t>(std::llround(o.tail_s * 1e9));
  const std::int64_t target = std::max<std::int64_t>(0, (end_ns + h - 1) / h);
  log.info("replaying " + o.capture_path + ": " + std::to_string(replayable) + " datagrams over " +
           fmt("%.2f s of sim time", static_cast<double>(end_ns) * 1e-9));

#ifdef CURTAIN_HAS_WINDOW
  std::unique_ptr<render::Window> window;
  sim::ClothView view;
  if (o.window) {
    window = render::Window::open(cfg.render, cfg.sim.world.width, cfg.sim.world.height, error);
    if (!window) log.warn("no window (" + error + "): replaying headless");
  }
#else
  if (o.window) log.warn("built without the window: replaying headless");
#endif
  const bool paced = o.realtime || o.window;

  const auto wall_start = Clock::now();
  auto next_progress = wall_start + std::chrono::duration<double>(kProgressEveryS);
  std::vector<sim::PointerSample> samples;
  std::vector<input::ControlRequest> controls;
  std::int64_t next_expire = 0;
  bool interrupted = false;
  while (driver.sim().counters().substeps < target) {
    const std::int64_t boundary = driver.sim().time_ns();
    // Everything stamped at or before this boundary is decoded before the substep.
    while (have_pending && pending.time_ns - *origin <= boundary) {
      const input::Sender from{pending.src_addr, pending.src_port, pending.dst_port};
      hub.decode(pending.payload.data(), pending.payload.size(), from, pending.time_ns - *origin);
      fetch();
    }
    if (boundary >= next_expire) {
      hub.expire(boundary);
      next_expire = boundary + kExpireEveryNs;
    }
    samples.clear();
    controls.clear();
    hub.drain(samples, controls);
    for (const auto& s : samples) driver.push_sample(s);
    for (const auto& c : controls) driver.push_control(c);
    driver.substep();
    driver.take_tears();

    if (paced) {
      const auto due = wall_start + std::chrono::nanoseconds(driver.sim().time_ns());
      std::this_thread::sleep_until(due);
    }
#ifdef CURTAIN_HAS_WINDOW
    if (window) {
      std::vector<render::WindowEvent> events;
      window->poll(events);
      for (const auto& e : events) {
        if (e.kind == render::WindowEvent::Kind::quit) interrupted = true;
      }
      sim::capture(driver.sim(), view);
      render::HudInfo hud;
      hud.sim_time_s = static_cast<double>(driver.sim().time_ns()) * 1e-9;
      hud.links_torn = driver.sim().links_torn();
      hud.links_total = driver.sim().cloth().link_count();
      const input::SourceCounters sc = hub.source_counters();
      for (std::size_t k = 0; k < hud.active_by_dialect.size(); ++k) hud.active_by_dialect[k] = sc.active_by_dialect[k];
      window->draw(view, hud, render::TuningValues{});
    }
#endif
    const auto now = Clock::now();
    if (now >= next_progress) {
      const double wall = std::chrono::duration<double>(now - wall_start).count();
      const double simulated = static_cast<double>(driver.sim().time_ns()) * 1e-9;
      log.info(fmt("replay: %.0f%% (sim %.1f s of %.1f s, %.1fx real time)", 100.0 * simulated / (static_cast<double>(end_ns) * 1e-9),
                   simulated, static_cast<double>(end_ns) * 1e-9, simulated / wall));
      next_progress = now + std::chrono::duration<double>(kProgressEveryS);
    }
    if (signals && signals->stop_requested()) {
      log.info("signal received: stopping the replay here");
      interrupted = true;
    }
    if (interrupted) break;
  }
  hub.expire(driver.sim().time_ns());

  const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
  const double simulated = static_cast<double>(driver.sim().time_ns()) * 1e-9;
  log.info(fmt("replayed %.2f s of sim time in %.3f s (%.1fx real time)", simulated, wall,
               wall > 0 ? simulated / wall : 0.0));

  int exit_code = 0;
  if (!o.screenshot.empty()) {
#ifdef CURTAIN_HAS_WINDOW
    sim::capture(driver.sim(), view);
    bool ok = false;
    if (window) {
      ok = window->screenshot(o.screenshot, error);
    } else {
      ok = render::write_headless_png(view, cfg.render, cfg.render.window_width, cfg.render.window_height,
                                      o.screenshot, error);
    }
    if (!ok) {
      log.error("screenshot failed: " + error);
      exit_code = 1;
    }
#else
    log.error("screenshot needs the render module (CURTAIN_WITH_RENDER=ON)");
    exit_code = 1;
#endif
  }
  if (!o.state_out.empty()) {
    RunState state;
    state.sim = &driver.sim();
    state.osc = hub.counters();
    state.sources = hub.source_counters();
    state.resets = driver.counters().resets;
    state.mode = "replay";
    state.wall_time_s = wall;
    if (!write_state_file(o.state_out, state, error)) {
      log.error(error);
      return 1;
    }
  }
  return exit_code;
}

}  // namespace curtain::app
