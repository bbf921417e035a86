// `curtain replay F`: a recorded session through the same runtime as the live run (the
// same decode entry, the same substep boundaries), so the same config ends in the same
// state_hash.
//
// Sim time 0 is the live run's own origin when the file carries curtain's origin marker
// (docs/architecture.md, Recording and replay), else the first packet. Each datagram is decoded
// before the first substep boundary at or after its time, exactly where the live
// watermark puts it.
#include "replay_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <thread>

#include "curtain/app/frontend.hpp"
#include "curtain/app/output_files.hpp"
#include "curtain/app/replay_session.hpp"
#include "curtain/app/state_file.hpp"
#include "curtain/config/load.hpp"
#include "curtain/util/format.hpp"
#include "curtain/util/seconds.hpp"

namespace curtain::app {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kProgressEveryS = 2.0;
constexpr auto kLongestSleep = std::chrono::milliseconds(50);  // how late a stop request may be seen

std::int64_t since_ns(Clock::time_point start, Clock::time_point now) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(now - start).count();
}

// Sleeps until sim time `sim_ns` is due on the wall clock from `wall_start`, in slices, so
// a long recorded gap (up to replay.max_gap_s) cannot hold off SIGTERM.
void pace(Clock::time_point wall_start, std::int64_t sim_ns, const util::SignalWatch* signals) {
  const auto due = wall_start + std::chrono::nanoseconds(sim_ns);
  while (Clock::now() < due && !(signals && signals->stop_requested())) {
    std::this_thread::sleep_until(std::min(due, Clock::now() + kLongestSleep));
  }
}

// Substeps until `end_ns`, a stop or the window's quit; returns the wall time it took.
double replay_to(ReplaySession& session, std::int64_t end_ns, bool paced, util::SignalWatch* signals,
                 util::Logger& log) {
  Runtime& runtime = session.runtime();
  const bool with_window = runtime.frontend().has_window();
  const auto wall_start = Clock::now();
  auto next_progress = wall_start + std::chrono::duration<double>(kProgressEveryS);
  const double end_s = static_cast<double>(end_ns) * 1e-9;
  while (!runtime.reached(end_ns)) {
    const auto step_start = Clock::now();
    session.substep();
    runtime.controller().take_tears();
    const double step_ms = static_cast<double>(since_ns(step_start, Clock::now())) * 1e-6;
    if (paced) pace(wall_start, runtime.sim().time_ns(), signals);
    bool interrupted = false;
    if (with_window) {
      // One frame per substep, paced by the recorded times.
      if (!runtime.handle_frontend_events(runtime.sim().time_ns())) interrupted = true;
      runtime.end_frame(since_ns(wall_start, Clock::now()), step_ms, 1);
    }
    const auto now = Clock::now();
    if (now >= next_progress) {
      const double wall = std::chrono::duration<double>(now - wall_start).count();
      const double simulated = static_cast<double>(runtime.sim().time_ns()) * 1e-9;
      log.info(util::format_text("replay: %.0f%% (sim %.1f s of %.1f s, %.1fx real time)", 100.0 * simulated / end_s,
                                 simulated, end_s, simulated / wall));
      next_progress = now + std::chrono::duration<double>(kProgressEveryS);
    }
    if (signals && signals->stop_requested()) {
      log.info(std::string(signals->reason()) + " received: stopping the replay here");
      interrupted = true;
    }
    if (interrupted) break;
  }
  return std::chrono::duration<double>(Clock::now() - wall_start).count();
}

// The screenshot and the state file at the end; the exit code.
int finish_replay(const ReplayOptions& o, ReplaySession& session, double wall, util::Logger& log) {
  Runtime& runtime = session.runtime();
  runtime.handoff().expire(runtime.sim().time_ns());
  for (const std::string& line : runtime.handoff().take_unrecognised(runtime.sim().time_ns(), true)) log.warn(line);
  const double simulated = static_cast<double>(runtime.sim().time_ns()) * 1e-9;
  log.info(util::format_text("replayed %.2f s of sim time in %.3f s (%.1fx real time)", simulated, wall,
                             wall > 0 ? simulated / wall : 0.0));
  int exit_code = 0;
  std::string error;
  if (!o.screenshot.empty() && !runtime.screenshot(o.screenshot, error)) {
    log.error("screenshot failed: " + error);
    exit_code = 1;
  }
  if (!o.state_out.empty()) {
    RunState state = runtime.state("replay");
    state.wall_time_s = wall;
    state.timeline = session.timeline_counters();
    state.skips = session.skips();
    if (!write_state_file(o.state_out, state, error)) {
      log.error(error);
      return 1;
    }
  }
  return exit_code;
}

}  // namespace

int run_replay(const ReplayOptions& o, util::Logger& log, util::SignalWatch* signals) {
  config::LoadResult loaded = config::load(o.config_path, o.sets);
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors) log.error(e.str());
    return 2;
  }
  const config::Config cfg = loaded.config;
  log.set_level(util::parse_log_level(cfg.log.level));
  if (const std::string clash = clashing_files({{"the capture file", o.capture_path},
                                                {"--config", o.config_path},
                                                {"--state-out", o.state_out, true},
                                                {"--screenshot", o.screenshot, true}});
      !clash.empty()) {
    log.error("curtain replay: " + clash);
    return 2;
  }
  std::string error;
  std::unique_ptr<ReplaySession> session = ReplaySession::open(o.capture_path, cfg, log, error, o.ports);
  if (!session) {
    log.error(error);
    return 2;
  }
  Runtime& runtime = session->runtime();
  if (signals) runtime.controller().set_abandon_flag(&signals->stop_flag());
  const std::int64_t end_ns = o.stop_at_s
                                  ? util::seconds_to_ns(*o.stop_at_s)
                                  : util::saturating_add(session->last_packet_ns(), util::seconds_to_ns(o.tail_s));
  log.info("replaying " + o.capture_path + ": " + std::to_string(session->replayable()) + " datagrams over " +
           util::format_text("%.2f s of sim time", static_cast<double>(end_ns) * 1e-9));
  runtime.attach(open_frontend(cfg, o.window, "replaying headless", log, loaded.images));
  loaded.images.clear();
  const double wall = replay_to(*session, end_ns, o.realtime || o.window, signals, log);
  return finish_replay(o, *session, wall, log);
}

}  // namespace curtain::app
