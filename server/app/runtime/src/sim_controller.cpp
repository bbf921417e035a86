#include "curtain/app/sim_controller.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "curtain/app/thread_pool.hpp"
#include "curtain/config/load.hpp"
#include "curtain/config/schema.hpp"
#include "curtain/input/net_address.hpp"
#include "curtain/sim/simd.hpp"
#include "curtain/sim/time_ordered.hpp"
#include "curtain/util/format.hpp"
#include "curtain/util/printable.hpp"

namespace curtain::app {

namespace {
// The tracked sources' table, plus the mouse's slot after it (SourceTracker::mouse_slot).
std::size_t pointer_slots(const config::Config& c) { return static_cast<std::size_t>(c.input.max_sources) + 1; }

// Level 0's step in adaptive mode: where it starts.
sim::SimDef starting_def(const config::Config& c) {
  sim::SimDef def = c.sim;
  if (c.quality.mode == config::QualityDef::Mode::adaptive) {
    const config::QualityLevel& first = c.quality.ladder.front();
    def.step.timestep_ns = first.timestep_ns;
    def.step.iterations = first.iterations;
    def.step.link_solve = first.link_solve;
  }
  return def;
}

// "level 1 (h 20 ms, K 2)", with ", approximate" for that link solve.
std::string level_text(const config::QualityDef& q, int level) {
  const config::QualityLevel& l = q.ladder[static_cast<std::size_t>(level)];
  return util::format_text("level %d (h %g ms, K %d%s)", level, static_cast<double>(l.timestep_ns) * 1e-6, l.iterations,
                           l.link_solve == sim::LinkSolve::approximate ? ", approximate" : "");
}
}  // namespace

SimController::SimController(const config::Config& config, util::Logger& log, RuntimeHooks hooks)
    : config_(config), log_(log), hooks_(std::move(hooks)), sim_(starting_def(config), pointer_slots(config)) {
  quality_.ns_at_level.assign(config_.quality.ladder.size(), 0);
  rebuild_executor();
  log_simd_target();
}

void SimController::log_simd_target() {
  std::string have;
  for (const sim::SimdTarget t : sim::available_simd_targets()) {
    have += (have.empty() ? "" : ", ") + std::string(sim::simd_target_name(t));
  }
  const bool forced = config_.sim.step.simd != sim::SimdTarget::automatic;
  log_.info("sim: kernels on " + std::string(sim::simd_target_name(sim_.simd_target())) +
            (forced ? " (forced by sim.simd)" : " (sim.simd = \"auto\")") + "; this CPU runs " + have);
}

SimController::~SimController() = default;

void SimController::rebuild_executor() {
  // "auto" follows the cloth's size, so a grid change may change the count.
  const int threads = sim::auto_threads(config_.sim, static_cast<int>(std::thread::hardware_concurrency()));
  if (threads > 1) {
    if (!executor_ || executor_->concurrency() != threads) {
      executor_ = std::make_unique<ThreadPool>(threads);
    }
  } else if (!executor_ || executor_->concurrency() != 1) {
    executor_ = std::make_unique<sim::InlineExecutor>();
  }
}

void SimController::push_control(const input::ControlRequest& request) { sim::insert_by_time(controls_, request); }

void SimController::substep() {
  while (!controls_.empty() && controls_.front().time_ns <= sim_.time_ns()) {
    apply_control(controls_.front());
    controls_.pop_front();
  }
  if (adaptive()) quality_.ns_at_level[static_cast<std::size_t>(quality_level_)] += sim_.def().step.timestep_ns;
  sim_.substep(*executor_);
  check_auto_reset();
}

sim::SimDef SimController::running_def() const {
  sim::SimDef def = config_.sim;
  if (adaptive()) {
    const config::QualityLevel& l = config_.quality.ladder[static_cast<std::size_t>(quality_level_)];
    def.step.timestep_ns = l.timestep_ns;
    def.step.iterations = l.iterations;
    def.step.link_solve = l.link_solve;
  }
  return def;
}

void SimController::set_quality_level(int level, const std::string& why) {
  if (!adaptive()) {
    log_.warn("quality level " + std::to_string(level) + " (" + why + ") ignored: sim.quality is \"fixed\"");
    return;
  }
  const int levels = static_cast<int>(config_.quality.ladder.size());
  if (level < 0 || level >= levels) {
    log_.warn("quality level " + std::to_string(level) + " (" + why + ") ignored: sim.ladder has levels 0.." +
              std::to_string(levels - 1));
    return;
  }
  if (level == quality_level_) return;
  log_.info("quality: " + level_text(config_.quality, quality_level_) + " -> " + level_text(config_.quality, level) +
            " (" + why + ")");
  quality_level_ = level;
  ++quality_.changes;
  const config::QualityLevel& l = config_.quality.ladder[static_cast<std::size_t>(level)];
  sim_.set_step(l.timestep_ns, l.iterations, l.link_solve);
}

void SimController::apply_control(const input::ControlRequest& r) {
  using Kind = input::ControlRequest::Kind;
  const std::string from = " from " + input::format_ipv4(r.sender.address) + ":" + std::to_string(r.sender.port);
  switch (r.kind) {
    case Kind::reset:
      restart(("/curtain/reset" + from).c_str());
      break;
    case Kind::gravity:
      set_gravity(r.value != 0);
      log_.info(std::string("gravity ") + (r.value != 0 ? "on" : "off") + " (/curtain/gravity" + from + ")");
      break;
    case Kind::status:
      if (hooks_.status) hooks_.status(r);
      break;
    case Kind::quality:
      set_quality_level(r.value, r.text.empty() ? "/curtain/quality" + from : util::printable(r.text));
      break;
    case Kind::set: {
      if (r.too_long) {
        ++counters_.settings_rejected;
        log_.warn("/curtain/set" + from + " rejected: " + config::echo(r.key) +
                  util::format_text(": a key over %zu bytes or a value over %zu bytes is not read",
                                    input::ControlRequest::kMaxSetKeyBytes, input::ControlRequest::kMaxSetValueBytes));
        break;
      }
      const std::string error = apply_setting(r.key, r.text, "/curtain/set" + from);
      if (!error.empty()) log_.warn("/curtain/set" + from + " rejected: " + error);
      break;
    }
  }
}

void SimController::restart(const char* reason) {
  sim_.restart();
  ++counters_.resets;
  idle_since_ns_ = sim_.time_ns();
  log_.info(std::string("cloth restarted (") + reason + ")");
  if (hooks_.restarted) hooks_.restarted(reason);
}

void SimController::set_gravity(bool on) {
  config_.sim.step.gravity_enabled = on;
  sim_.set_gravity_enabled(on);
}

std::string SimController::apply_setting(const std::string& key, const std::string& value, const std::string& source,
                                         bool log_change) {
  // Where `s` writes is the administrator's to say: a sender allowed to tune the cloth
  // must not point the service's writes at another file.
  if (key.rfind("config.", 0) == 0) {
    ++counters_.settings_rejected;
    return key + " is set in the config file or by --set only";
  }
  config::Config next = config_;
  std::vector<config::Diagnostic> errors;
  config::apply_assignment(key + "=" + value, next, errors);
  if (errors.empty()) config::validate(next, errors);
  if (!errors.empty()) {
    ++counters_.settings_rejected;
    // The message names the key; the caller says where the setting came from (the panel,
    // /curtain/set and its sender), so no "--set:" or "config:" prefix.
    return errors.front().message;
  }
  ++counters_.settings_applied;
  apply_config(next, source, log_change);
  return "";
}

void SimController::log_changes(const config::Config& from, const config::Config& to, const std::string& why) {
  constexpr int kMostLines = 40;  // a whole new file stays readable in the log
  int lines = 0, more = 0;
  auto log_key = [&](const config::Key& key) {
    const config::Value before = key.get(from), after = key.get(to);
    if (before == after) return;
    if (lines++ < kMostLines) {
      log_.info(why + ": " + key.name + ": " + config::shown_value(before) + " -> " + config::shown_value(after));
    } else {
      ++more;
    }
  };
  for (const config::Key& key : config::schema()) log_key(key);
  // The [[render.output]] tables' keys (warp mode's corners and grid among them).
  for (std::size_t i = 0; i < std::max(from.render.outputs.size(), to.render.outputs.size()); ++i) {
    for (const config::Key& key : config::output_keys(i)) log_key(key);
  }
  if (more > 0) log_.info(why + ": " + std::to_string(more) + " more keys changed");
}

void SimController::apply_config(const config::Config& config, const std::string& why, bool log_changes_now) {
  const bool capacity_changed = config.input.max_sources != config_.input.max_sources;
  // A new ladder or mode starts again at level 0 (the old index may mean another level).
  const bool quality_changed =
      config.quality.mode != config_.quality.mode || config.quality.ladder != config_.quality.ladder;
  if (log_changes_now) log_changes(config_, config, why);
  config_ = config;
  if (quality_changed) {
    quality_level_ = 0;
    quality_.ns_at_level.resize(config_.quality.ladder.size(), 0);
  }
  const sim::SimdTarget simd_before = sim_.simd_target();
  if (sim_.set_def(running_def())) log_.info("cloth rebuilt (" + why + ": the grid changed)");
  if (sim_.simd_target() != simd_before) log_simd_target();
  if (capacity_changed) {
    // Sim time goes on: only the pointer table follows input.max_sources (every pointer
    // ends and re-enters at its next sample, as the tracker's sources do).
    sim_.set_pointer_capacity(pointer_slots(config_));
    log_.info("pointer table resized (" + why + ": input.max_sources = " + std::to_string(config_.input.max_sources) +
              ")");
  }
  rebuild_executor();
  if (hooks_.config_changed) hooks_.config_changed(config_);
}

void SimController::check_auto_reset() {
  const sim::Cloth& cloth = sim_.cloth();
  if (sim_.pointers().active_count() > 0) idle_since_ns_ = sim_.time_ns();
  const double total = static_cast<double>(cloth.link_count());
  const std::uint64_t torn = sim_.links_torn();
  if (torn == 0) return;
  const double fraction = static_cast<double>(torn) / total;
  const bool too_torn = config_.reset.torn_fraction > 0 && fraction > config_.reset.torn_fraction;
  const auto idle_ns = static_cast<std::int64_t>(std::llround(config_.reset.idle_s * 1e9));
  const bool idle = config_.reset.idle_s > 0 && sim_.time_ns() - idle_since_ns_ >= idle_ns;
  if (too_torn || idle) {
    ++counters_.auto_resets;
    restart(too_torn ? "reset.torn_fraction" : "reset.idle_s");
  }
}

}  // namespace curtain::app
