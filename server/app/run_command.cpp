#include "app/run_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "app/state_file.hpp"
#include "app/thread_pool.hpp"
#include "config/load.hpp"
#include "sim/fixed_step.hpp"
#include "sim/simulation.hpp"

namespace curtain::app {

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t to_ns(Clock::duration d) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(d).count();
}

std::unique_ptr<sim::Executor> make_executor(int threads) {
  if (threads > 1) return std::make_unique<ThreadPool>(threads);
  return std::make_unique<sim::InlineExecutor>();
}

std::string status_line(const sim::Simulation& s, double fps, std::int64_t dropped_ns) {
  char buf[256];
  const auto& c = s.cloth();
  std::snprintf(buf, sizeof buf,
                "status: sim %.1f s, %.0f fps, %zu active sources, %zu/%zu links torn, dropped %.3f s%s",
                static_cast<double>(s.time_ns()) * 1e-9, fps, s.pointers().active_count(),
                c.link_count() - c.links_alive(), c.link_count(), static_cast<double>(dropped_ns) * 1e-9,
                s.asleep() ? ", asleep" : "");
  return buf;
}

}  // namespace

int run_live(const RunOptions& o, Logger& log, SignalWatch& signals) {
  config::LoadResult loaded = config::load(o.config_path, o.sets);
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors) log.error(e.str());
    return 2;
  }
  const config::Config& cfg = loaded.config;
  log.set_level(parse_log_level(cfg.log.level));

  const std::int64_t h = cfg.sim.step.timestep_ns;
  std::optional<std::int64_t> stop_substeps;
  if (o.stop_at_s) {
    const auto stop_ns = static_cast<std::int64_t>(std::llround(*o.stop_at_s * 1e9));
    stop_substeps = (stop_ns + h - 1) / h;  // substep ceil(S/h)
  }

  sim::Simulation simulation(cfg.sim, static_cast<std::size_t>(cfg.input.max_sources) + 1);
  std::unique_ptr<sim::Executor> executor = make_executor(cfg.run.threads);
  sim::FixedStepClock clock(h, cfg.run.max_substeps);

  if (!o.headless) log.info("no window in this build yet: running headless");
  log.info("curtain running: " + std::to_string(cfg.sim.cloth.columns) + "x" +
           std::to_string(cfg.sim.cloth.rows) + " cloth, h = " + std::to_string(h / 1000) +
           " us, K = " + std::to_string(cfg.sim.step.iterations));

  const Clock::time_point start = Clock::now();
  Clock::time_point last = start;
  Clock::time_point next_status = start + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(cfg.log.status_s));
  std::int64_t frames = 0;
  std::int64_t frames_since_status = 0;
  bool stop = false;
  while (!stop) {
    const Clock::time_point now = Clock::now();
    const int due = clock.advance(to_ns(now - last));
    last = now;
    for (int i = 0; i < due; ++i) {
      if (stop_substeps && simulation.counters().substeps >= *stop_substeps) break;
      simulation.substep(*executor);
    }
    ++frames;
    ++frames_since_status;

    if (stop_substeps && simulation.counters().substeps >= *stop_substeps) stop = true;
    if (o.duration_s > 0 && now - start >= std::chrono::duration<double>(o.duration_s)) stop = true;
    if (signals.stop_requested()) {
      log.info("signal " + std::to_string(signals.signal()) + " received: shutting down");
      stop = true;
    }
    if (cfg.log.status_s > 0 && now >= next_status) {
      const double span = cfg.log.status_s;
      log.info(status_line(simulation, static_cast<double>(frames_since_status) / span, clock.dropped_ns()));
      frames_since_status = 0;
      next_status += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(span));
    }
    if (stop) break;
    // Sleep until the next substep is due: a headless run wakes once per substep.
    const std::int64_t wait_ns = std::clamp<std::int64_t>(h - clock.leftover_ns(), 200'000, 50'000'000);
    std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
  }

  RunState state;
  state.sim = &simulation;
  state.dropped_ns = clock.dropped_ns();
  state.resets = simulation.counters().restarts;
  state.mode = "run";
  state.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  state.frames = frames;
  if (!o.state_out.empty()) {
    std::string error;
    if (!write_state_file(o.state_out, state, error)) {
      log.error(error);
      return 1;
    }
  }
  log.info(status_line(simulation, 0.0, clock.dropped_ns()) + " (final)");
  return 0;
}

}  // namespace curtain::app
