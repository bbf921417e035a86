// The sim plus everything that happens at substep boundaries, shared by the live server
// and the replayer so both reach the same state from the same timeline: pointer samples,
// control requests (/curtain/reset, gravity, set) and the auto-reset rules all take
// effect at the first boundary at or after their stamp.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include "curtain/app/runtime_hooks.hpp"
#include "curtain/config/config.hpp"
#include "curtain/input/osc_decoder.hpp"
#include "curtain/sim/executor.hpp"
#include "curtain/sim/simulation.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::app {

struct ControllerCounters {
  std::int64_t resets = 0;       // restarts of every kind
  std::int64_t auto_resets = 0;  // by reset.idle_s or reset.torn_fraction
  std::int64_t settings_applied = 0;
  std::int64_t settings_rejected = 0;
};

class SimController {
 public:
  // Calls status, config_changed and restarted; never saved.
  SimController(const config::Config& config, util::Logger& log, RuntimeHooks hooks);
  ~SimController();

  // Stamps are sim time (ns). Samples and requests may arrive in any order between
  // boundaries; each takes effect at the first boundary at or after its stamp.
  void push_sample(const sim::PointerSample& sample) { sim_.push(sample); }
  void push_control(const input::ControlRequest& request);
  // One substep: due controls, then the sim, then the auto-reset rules.
  void substep();

  // Validates one "key=value" like the file does and applies it. Returns "" or the error
  // ("key: problem"; the caller adds where it came from). `source` names who set it in
  // the log line of the change ("panel", "/curtain/set from 10.0.0.5:9000"); with
  // `log_change` false the caller logs it (the panel logs a drag once, at its end).
  std::string apply_setting(const std::string& key, const std::string& value, const std::string& source = "setting",
                            bool log_change = true);
  // Applies a whole new config (a reload). A changed grid rebuilds the cloth; nothing
  // restarts sim time. Every changed key is logged as "why: key: old → new" (unless not
  // `log_changes`).
  void apply_config(const config::Config& config, const std::string& why, bool log_changes = true);
  void restart(const char* reason);
  void set_gravity(bool on);
  // See sim::Simulation::set_abandon_flag.
  void set_abandon_flag(const std::atomic<bool>* flag) { sim_.set_abandon_flag(flag); }

  const sim::Simulation& sim() const { return sim_; }
  // For tools that set the cloth's state (curtain sweep --horizon restarts a run).
  sim::Simulation& mutable_sim() { return sim_; }
  const config::Config& config() const { return config_; }
  const ControllerCounters& counters() const { return counters_; }
  sim::TearTally take_tears() { return sim_.take_tears(); }

 private:
  void apply_control(const input::ControlRequest& request);
  void log_changes(const config::Config& from, const config::Config& to, const std::string& why);
  void check_auto_reset();
  void rebuild_executor();
  // One info line: the target the kernels run on, why, and what this CPU runs.
  void log_simd_target();

  config::Config config_;
  util::Logger& log_;
  RuntimeHooks hooks_;
  sim::Simulation sim_;
  std::unique_ptr<sim::Executor> executor_;
  std::deque<input::ControlRequest> controls_;  // sorted by time
  ControllerCounters counters_;
  std::int64_t idle_since_ns_ = 0;  // sim time since which no pointer was active
};

}  // namespace curtain::app
