// `curtain replay F`: a recorded session through the same decode entry and the same
// substep boundaries as the live run, so the same config ends in the same state_hash.
//
// Sim time 0 is the live run's own origin when the file carries curtain's origin marker
// (design.md §6), else the first packet. Each datagram is decoded before the first
// substep boundary at or after its time, exactly where the live watermark puts it.
#include "server/app/replay_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "server/app/replay_session.hpp"
#include "server/app/state_file.hpp"
#include "server/app/text.hpp"
#include "config/load.hpp"
#include "input/pcap/pcap_file.hpp"
#include "server/sim/cloth_view.hpp"
#ifdef CURTAIN_HAS_WINDOW
#include "render/window.hpp"
#endif

namespace curtain::app {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kProgressEveryS = 2.0;

}  // namespace

int run_replay(const ReplayOptions& o, Logger& log, SignalWatch* signals) {
  config::LoadResult loaded = config::load(o.config_path, o.sets);
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors) log.error(e.str());
    return 2;
  }
  const config::Config cfg = loaded.config;
  log.set_level(parse_log_level(cfg.log.level));

  std::string error;
  std::unique_ptr<ReplaySession> session = ReplaySession::open(o.capture_path, cfg, log, error);
  if (!session) {
    log.error(error);
    return 2;
  }
  SimDriver& driver = session->driver();
  if (signals) driver.set_abandon_flag(&signals->stop_flag());
  InputHub& hub = session->hub();
  const std::int64_t h = cfg.sim.step.timestep_ns;
  const std::int64_t end_ns = o.stop_at_s ? static_cast<std::int64_t>(std::llround(*o.stop_at_s * 1e9))
                                          : session->last_packet_ns() + static_cast<std::int64_t>(std::llround(o.tail_s * 1e9));
  const std::int64_t target = std::max<std::int64_t>(0, (end_ns + h - 1) / h);
  log.info("replaying " + o.capture_path + ": " + std::to_string(session->replayable()) + " datagrams over " +
           format_text("%.2f s of sim time", static_cast<double>(end_ns) * 1e-9));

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
  bool interrupted = false;
  while (driver.sim().counters().substeps < target) {
    session->substep();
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
      // The replay window draws once per substep, paced by the recorded times.
      hud.fps = 1e9 / static_cast<double>(cfg.sim.step.timestep_ns);
      hud.substeps_per_frame = 1.0;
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
      log.info(format_text("replay: %.0f%% (sim %.1f s of %.1f s, %.1fx real time)", 100.0 * simulated / (static_cast<double>(end_ns) * 1e-9),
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
  log.info(format_text("replayed %.2f s of sim time in %.3f s (%.1fx real time)", simulated, wall,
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
    state.timeline = session->timeline_counters();
    state.skips = session->skips();
    if (!write_state_file(o.state_out, state, error)) {
      log.error(error);
      return 1;
    }
  }
  return exit_code;
}

}  // namespace curtain::app
