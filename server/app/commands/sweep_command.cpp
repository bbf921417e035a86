// `curtain sweep`: the speed/accuracy trade of the fixed substep h against the relaxation
// passes K, measured on one scene: does the "small steps" claim hold, and by which metrics
// (docs/architecture.md, Measuring: bench and sweep; the results: docs/performance.md).
//
// For every (h, K) the same scene runs for --seconds of sim time: the config's cloth
// falling from rest with no hands (--scene settle, the default), driven by the scripted
// hands of sweep_scene.hpp (--scene hands; --scene tear: hands that pull hard), or by
// a recording (--session) replayed through ReplaySession exactly as `curtain replay`
// does. Sleeping, auto-reset and threads are off in every run (sweep_run_config says why).
//
// Cost: the CPU time of the substep loop alone, one thread, per simulated second; the
// median of --repeats fresh runs, timed in rounds of one run of every setting. Scene
// set-up is outside the clock. With --session the loop includes decoding the recording's
// datagrams, as live input handling would.
//
// Accuracy: against a reference run of the same scene at h_ref = min(h)/4 (not below
// 0.5 ms, never above min(h)) and K_ref = max(50, 4·max K) (at most 1000). Positions are
// compared every 100 ms of sim time and at the end, each run interpolated between the
// two substeps around the sample time (sweep_measure.hpp). Why 0.5 ms: the per-substep
// gravity gain g·h² is 4.9e-5 px at h = 0.5 ms, already close to a float's spacing at
// 300 px (3e-5 px); much smaller steps would measure rounding, not the method. Tearing is
// discontinuous, so its difference is its own column (torn_mismatch), not hidden in the
// error.
#include "sweep_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numeric>
#include <optional>
#include <thread>
#include <vector>

#include "curtain/app/output_files.hpp"
#include "curtain/app/sweep_measure.hpp"
#include "curtain/app/sweep_report.hpp"
#include "curtain/app/sweep_scene.hpp"
#include "curtain/config/load.hpp"
#include "curtain/sim/simd.hpp"
#include "curtain/util/format.hpp"
#include "curtain/util/safe_write.hpp"

namespace curtain::app {

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitUsage = 2;

constexpr std::int64_t kSampleEveryNs = 100'000'000;
// The config schema's range of sim.timestep_ms and sim.iterations.
constexpr double kMinTimestepMs = 0.1;
constexpr double kMaxTimestepMs = 100.0;
constexpr int kMaxIterations = 1000;
// The reference: a quarter of the smallest h, not below this, and this many passes at least.
constexpr std::int64_t kReferenceMinTimestepNs = 500'000;
constexpr int kReferenceMinIterations = 50;

// Checks the numbers a user can get wrong; returns "" or what is wrong.
std::string check_options(const SweepOptions& o) {
  if (o.csv_path.empty()) return "--csv F is required";
  if (std::string clash = clashing_files({{"--config", o.config_path},
                                          {"--session", o.session},
                                          {"--csv", o.csv_path, true},
                                          {"--plot", o.plot_path, true},
                                          {"--ladder", o.ladder_path, true}});
      !clash.empty()) {
    return clash;
  }
  if (o.scene != "settle" && o.scene != "hands" && o.scene != "tear")
    return "--scene must be settle, hands or tear, not \"" + o.scene + "\"";
  if (!o.session.empty() && o.scene != "settle") return "--scene and --session exclude each other";
  if (o.timesteps_ms.empty()) return "--timesteps-ms needs at least one value";
  if (o.iterations.empty()) return "--iterations needs at least one value";
  if (o.link_solves.empty()) return "--link-solves needs at least one value";
  for (const std::string& solve : o.link_solves) {
    if (solve != "exact" && solve != "approximate") {
      return "--link-solves: \"" + solve + "\" is not exact or approximate";
    }
  }
  for (double h : o.timesteps_ms) {
    if (!std::isfinite(h) || h < kMinTimestepMs || h > kMaxTimestepMs) {
      return util::format_text("--timesteps-ms: %g is outside [%g, %g] ms (sim.timestep_ms's range)", h, kMinTimestepMs,
                               kMaxTimestepMs);
    }
  }
  for (int k : o.iterations) {
    if (k < 1 || k > kMaxIterations) {
      return util::format_text("--iterations: %d is outside [1, %d] (sim.iterations's range)", k, kMaxIterations);
    }
  }
  if (!std::isfinite(o.seconds) || o.seconds <= 0.0) return "--seconds must be positive";
  if (o.seconds > 1e6) return "--seconds must be at most 1e6";
  if (o.repeats < 1) return "--repeats must be at least 1";
  if (!std::isfinite(o.budget_ms) || o.budget_ms <= 0.0) return "--budget-ms must be positive";
  if (!std::isfinite(o.error_budget_px) || o.error_budget_px <= 0.0) return "--error-budget must be positive";
  if (!std::isfinite(o.horizon_s) || o.horizon_s < 0.0) return "--horizon must be 0 (whole runs) or positive";
  if (o.horizon_s > o.seconds)
    return util::format_text("--horizon %g is longer than --seconds %g", o.horizon_s, o.seconds);
  return "";
}

// Window starts must be substep boundaries of every run and of the reference.
std::string check_horizon(std::int64_t horizon_ns, const std::vector<SweepSetting>& settings, SweepSetting reference) {
  std::vector<SweepSetting> all = settings;
  all.push_back(reference);
  for (const SweepSetting& s : all) {
    if (horizon_ns % s.timestep_ns != 0) {
      return util::format_text(
          "--horizon %g s is not a whole number of substeps of h = %g ms%s (every h and the "
          "reference's must divide it: e.g. 0.3 s for 2.5, 5, 10, 15, 20 and 30 ms)",
          static_cast<double>(horizon_ns) * 1e-9, static_cast<double>(s.timestep_ns) * 1e-6,
          &s == &all.back() ? ", the reference's" : "");
    }
  }
  return "";
}

// Why a scene with hands is compared over windows: the sentence the log and the report give.
constexpr const char* kWholeRunsWithHands =
    "whole runs with hands part for good whatever the setting (which particles a hand catches depends on h, and the "
    "crumple it gathers is chaotic), so their error measures the parting, not h and K (docs/performance.md, Speed "
    "against accuracy with hands)";
constexpr std::int64_t kHandsHorizonNs = 500'000'000;

// The windows a scene with hands is compared over when --horizon is not given: 0.5 s, or
// the shortest whole number of every h's substeps (the reference's too) above it; 0 when
// the h have no common multiple below 1000 s.
std::int64_t default_hands_horizon_ns(const std::vector<SweepSetting>& settings, SweepSetting reference) {
  std::int64_t common = reference.timestep_ns;
  for (const SweepSetting& s : settings) {
    common = std::lcm(common, s.timestep_ns);
    if (common > 1'000'000'000'000) return 0;
  }
  return (kHandsHorizonNs + common - 1) / common * common;
}

// The windows' length, ns (0: whole runs): --horizon, or with hands and no --horizon the
// default (default_hands_horizon_ns), said in the log with why. nullopt (logged) when a
// scene with hands has no window that fits --seconds.
std::optional<std::int64_t> choose_horizon(const SweepOptions& o, bool hands, const std::vector<SweepSetting>& settings,
                                           SweepSetting reference, std::int64_t duration_ns, util::Logger& log) {
  if (!hands || o.horizon_given) {
    const std::int64_t given = std::llround(o.horizon_s * 1e9);
    if (hands && given == 0) {
      log.warn(std::string("sweep: --horizon 0 compares whole runs, and ") + kWholeRunsWithHands +
               "; the report gives no recommendation");
    }
    return given;
  }
  const std::int64_t horizon_ns = default_hands_horizon_ns(settings, reference);
  if (horizon_ns == 0 || horizon_ns > duration_ns) {
    log.error(util::format_text(
        "curtain sweep: this scene has hands, and %s; the shortest window that is a whole number of every h's "
        "substeps%s is longer than --seconds %g: give --horizon S, or a longer --seconds",
        kWholeRunsWithHands,
        horizon_ns > 0 ? util::format_text(", %g s,", static_cast<double>(horizon_ns) * 1e-9).c_str() : "", o.seconds));
    return std::nullopt;
  }
  log.info(util::format_text("sweep: compared over %g s windows (the default with hands; --horizon S for others): ",
                             static_cast<double>(horizon_ns) * 1e-9) +
           kWholeRunsWithHands);
  return horizon_ns;
}

template <class T>
std::vector<T> sorted_unique(std::vector<T> values) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

// Every (h, K, link solve), h outer, h and K ascending, exact before approximate,
// duplicates dropped.
std::vector<SweepSetting> sweep_settings(const SweepOptions& o) {
  std::vector<std::int64_t> steps;
  for (double h : o.timesteps_ms) steps.push_back(std::llround(h * 1e6));
  std::vector<sim::LinkSolve> solves;
  for (const std::string& solve : sorted_unique(o.link_solves)) {
    solves.push_back(solve == "approximate" ? sim::LinkSolve::approximate : sim::LinkSolve::exact);
  }
  std::sort(solves.begin(), solves.end());
  std::vector<SweepSetting> settings;
  for (std::int64_t h : sorted_unique(steps)) {
    for (int k : sorted_unique(o.iterations)) {
      for (sim::LinkSolve solve : solves) settings.push_back(SweepSetting{h, k, solve});
    }
  }
  return settings;
}

SweepSetting reference_setting(const std::vector<SweepSetting>& settings) {
  std::int64_t min_h = settings.front().timestep_ns;
  int max_k = settings.front().iterations;
  for (const SweepSetting& s : settings) {
    min_h = std::min(min_h, s.timestep_ns);
    max_k = std::max(max_k, s.iterations);
  }
  const std::int64_t h = std::min(min_h, std::max(min_h / 4, kReferenceMinTimestepNs));
  const int k = std::min(kMaxIterations, std::max(kReferenceMinIterations, 4 * max_k));
  return SweepSetting{h, k};
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Builds a fresh scene for one run: the scripted hands or a new pass over the recording.
class SceneFactory {
 public:
  SceneFactory(const config::Config& base, const SweepOptions& o, std::int64_t duration_ns)
      : base_(base), session_(o.session), scene_(o.scene) {
    if (session_.empty() && scene_ == "hands") hands_ = scripted_hands(base.sim, duration_ns);
    if (session_.empty() && scene_ == "tear") hands_ = scripted_tearing_hands(base.sim, duration_ns);
  }
  // `log` is the user's logger for the first open (it reports the file once), and a quiet
  // one afterwards, so 36 runs do not repeat the same lines.
  // `sleeping`: with the config's sim.sleep settings instead of sleep off (the run that
  // measures how much of the scene the cloth would sleep through).
  std::unique_ptr<SweepScene> make(SweepSetting setting, util::Logger& log, std::string& error,
                                   bool sleeping = false) const {
    config::Config run = sweep_run_config(base_, setting);
    if (sleeping) run.sim.step.sleep = base_.sim.step.sleep;
    if (session_.empty()) return make_scripted_scene(run, hands_);
    return open_session_scene(session_, run, log, error);
  }
  std::string describe() const {
    if (!session_.empty()) return "the recording " + session_;
    if (scene_ == "settle") return "no hands: the cloth falls from rest and settles (scene settle)";
    if (scene_ == "tear")
      return util::format_text("the scripted tearing hands (%zu samples; design: sweep_scene.hpp)", hands_.size());
    return util::format_text("the scripted hands (%zu samples; design: sweep_scene.hpp)", hands_.size());
  }

 private:
  config::Config base_;
  std::string session_;
  std::string scene_;
  std::vector<sim::PointerSample> hands_;
};

// The Pareto front as a table for stdout.
std::string front_table(const std::vector<SweepResult>& results) {
  std::string text = "Pareto front (no other run is both cheaper and more accurate), by cost:\n";
  text +=
      "  timestep_ms  iterations  cost_ms_per_sim_s  ms_per_60fps_frame  rms_error_px  max_error_px  max_strain  "
      "torn_mismatch  worst_window_rms  worst_window_max  link_solve\n";
  for (std::size_t i : pareto_front(results)) {
    const SweepResult& r = results[i];
    const double cost_ms = r.cost_ns_per_sim_s * 1e-6;
    text += util::format_text("  %11g  %10d  %17.3f  %18.4f  %12.4g  %12.4g  %10.4g  %13.4g  %16.4g  %16.4g  %s\n",
                              static_cast<double>(r.setting.timestep_ns) * 1e-6, r.setting.iterations, cost_ms,
                              cost_ms / 60.0, r.accuracy.rms_error, r.accuracy.max_error, r.accuracy.max_strain,
                              r.accuracy.torn_mismatch, r.accuracy.worst_rms_error, r.accuracy.worst_max_error,
                              r.setting.link_solve == sim::LinkSolve::approximate ? "approximate" : "exact");
  }
  return text;
}

// What every run of one sweep shares: the config, the settings, the reference, the times
// compared and the scenes.
struct SweepPlan {
  config::Config base;
  std::vector<SweepSetting> settings;
  SweepSetting reference;
  bool hands = false;  // a session or the hands scene
  std::int64_t horizon_ns = 0;
  std::int64_t duration_ns = 0;
  std::vector<std::int64_t> times;
  std::size_t windows = 1;
  std::string reference_text;
};

// The options and the config checked, the settings and the reference chosen; the exit code
// when the sweep cannot start.
std::optional<int> plan_sweep(const SweepOptions& o, util::Logger& log, SweepPlan& plan) {
  if (const std::string problem = check_options(o); !problem.empty()) {
    log.error("curtain sweep: " + problem);
    return kExitUsage;
  }
  const config::LoadResult loaded = config::load(o.config_path, o.sets);
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors) log.error(e.str());
    return kExitUsage;
  }
  plan.base = loaded.config;
  log.set_level(util::parse_log_level(plan.base.log.level));
  if (plan.base.sim.step.threads > 1) log.info("sweep: timing one thread (sim.threads is ignored by the sweep)");
  // Fail now rather than after a minute of runs, without creating any of the files yet.
  for (const std::string& output : {o.csv_path, o.plot_path, o.ladder_path}) {
    if (const std::string problem = output.empty() ? "" : util::write_problem(output); !problem.empty()) {
      log.error("curtain sweep: " + problem);
      return kExitRuntime;
    }
  }
  plan.settings = sweep_settings(o);
  plan.reference = reference_setting(plan.settings);
  plan.hands = !o.session.empty() || o.scene != "settle";
  plan.duration_ns = std::llround(o.seconds * 1e9);
  const std::optional<std::int64_t> horizon =
      choose_horizon(o, plan.hands, plan.settings, plan.reference, plan.duration_ns, log);
  if (!horizon) return kExitUsage;
  plan.horizon_ns = *horizon;
  if (plan.horizon_ns > 0) {
    if (const std::string problem = check_horizon(plan.horizon_ns, plan.settings, plan.reference); !problem.empty()) {
      log.error("curtain sweep: " + problem);
      return kExitUsage;
    }
  }
  plan.times = sample_times(plan.duration_ns, kSampleEveryNs);
  plan.windows = plan.horizon_ns > 0 ? window_count(plan.duration_ns, plan.horizon_ns) : 1;
  const std::string label = setting_label(plan.reference);
  plan.reference_text =
      plan.horizon_ns > 0
          ? util::format_text(
                "reference: %s (h = min h / 4, at least 0.5 ms; K = max(50, 4 max K)); %zu windows of %g s: "
                "every run restarts from the reference's state at each window's start (positions, velocities, "
                "torn links) and is compared with it at the window's end",
                label.c_str(), plan.windows, static_cast<double>(plan.horizon_ns) * 1e-9)
          : util::format_text(
                "reference: %s (h = min h / 4, at least 0.5 ms; K = max(50, 4 max K)); positions compared "
                "every %.1f s of sim time and at the end, each run interpolated linearly between the substeps "
                "around the sample time",
                label.c_str(), static_cast<double>(kSampleEveryNs) * 1e-9);
  return std::nullopt;
}

// The reference run, recorded for every run to be compared with.
struct Reference {
  RunAccuracy accuracy;
  ReferenceTrajectory trajectory;    // whole runs
  WindowReference window_reference;  // with horizons
};

std::optional<int> run_reference(const SweepPlan& plan, const SceneFactory& scenes, util::Logger& log, Reference& ref) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  std::unique_ptr<SweepScene> scene = scenes.make(plan.reference, log, error);
  if (!scene) {
    log.error("curtain sweep: " + error);
    return kExitUsage;
  }
  if (plan.horizon_ns > 0) {
    ref.window_reference = record_window_reference(*scene, plan.horizon_ns, plan.duration_ns, ref.accuracy);
  } else {
    ref.trajectory = record_reference(*scene, plan.times, plan.duration_ns, ref.accuracy);
  }
  if (!ref.accuracy.finite) {
    log.error("curtain sweep: the reference run did not stay finite; nothing can be compared with it");
    return kExitRuntime;
  }
  log.info(util::format_text("sweep: reference done in %.1f s: max strain %.4g, %llu links torn",
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                             ref.accuracy.max_strain, static_cast<unsigned long long>(ref.accuracy.links_torn)));
  if (ref.accuracy.links_torn > 0) {
    log.warn(
        "sweep: the reference tore the cloth; runs that tear elsewhere differ discontinuously "
        "(see torn_mismatch) and their position error is dominated by it");
  }
  return std::nullopt;
}

// One setting: its accuracy against the reference, its stages and how much it sleeps (its
// cost is timed_costs'). False with `error` when a scene cannot be made.
bool measure_setting(const SweepPlan& plan, const SceneFactory& scenes, const Reference& ref, SweepResult& r,
                     std::string& error) {
  util::Logger quiet(util::LogLevel::error);
  auto scene = [&](bool sleeping = false) { return scenes.make(r.setting, quiet, error, sleeping); };
  std::unique_ptr<SweepScene> measured = scene();
  if (!measured) return false;
  r.horizon_s = static_cast<double>(plan.horizon_ns) * 1e-9;
  r.windows = plan.windows;
  r.accuracy = plan.horizon_ns > 0 ? measure_windows(*measured, ref.window_reference, plan.duration_ns)
                                   : measure_against(*measured, ref.trajectory, plan.times, plan.duration_ns);
  measured.reset();
  // Part by part in a run of its own: the clock reads between the parts stay out of the cost.
  std::unique_ptr<SweepScene> staged = scene();
  if (!staged) return false;
  r.stages = time_stages(*staged, plan.duration_ns);
  staged.reset();
  if (plan.base.sim.step.sleep) {
    std::unique_ptr<SweepScene> sleeping = scene(true);
    if (!sleeping) return false;
    r.stages.asleep_fraction = asleep_fraction(*sleeping, plan.duration_ns);
  }
  return true;
}

// Every setting's cost: the median of --repeats runs timed on their own (so no sampling
// lands inside the clock), in rounds of one run of each setting, so a burst of load from
// the rest of the machine falls on several settings' runs instead of on all of one's and
// cannot reorder two settings of nearly the same cost. False with `error` when a scene
// cannot be made.
bool time_costs(const SweepPlan& plan, const SceneFactory& scenes, const SweepOptions& o,
                std::vector<SweepResult>& results, util::Logger& log, std::string& error) {
  util::Logger quiet(util::LogLevel::error);
  std::vector<std::vector<double>> costs(results.size());
  for (int round = 0; round < o.repeats; ++round) {
    for (std::size_t i = 0; i < results.size(); ++i) {
      std::unique_ptr<SweepScene> timed = scenes.make(results[i].setting, quiet, error);
      if (!timed) return false;
      costs[i].push_back(time_stepping(*timed, plan.duration_ns));
    }
    log.info(util::format_text("sweep: timing round %d of %d done", round + 1, o.repeats));
  }
  for (std::size_t i = 0; i < results.size(); ++i) results[i].cost_ns_per_sim_s = median(costs[i]);
  return true;
}

void log_result(const SweepResult& r, std::size_t i, std::size_t n, util::Logger& log) {
  log.info(util::format_text(
      "sweep: run %zu of %zu, %s: cost %.2f ms per sim s, rms error %.4g px (max %.4g; worst window %.4g), max "
      "strain %.3g, torn %llu (mismatch %.3g)%s",
      i + 1, n, setting_label(r.setting).c_str(), r.cost_ns_per_sim_s * 1e-6, r.accuracy.rms_error,
      r.accuracy.max_error, r.accuracy.worst_rms_error, r.accuracy.max_strain,
      static_cast<unsigned long long>(r.accuracy.links_torn), r.accuracy.torn_mismatch,
      r.accuracy.finite ? "" : ", NOT FINITE"));
}

// The CPU's model name from /proc/cpuinfo: a ladder's costs hold on that machine only.
std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon != std::string::npos && colon + 2 <= line.size()) return line.substr(colon + 2);
  }
  return "an unnamed CPU";
}

// The load average over the last minute (/proc/loadavg): costs measured on a shared machine
// are only as good as its load lets them be.
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one_minute;
  return in >> one_minute ? "load average " + one_minute + " as it ended" : "load average unknown";
}

// "Intel(R) Xeon(R) Processor, 2 hardware threads, kernels avx512": what the costs hold on.
std::string machine(const config::Config& base) {
  const sim::SimdTarget simd = sim::resolve_simd_target(base.sim.step.simd);
  return cpu_name() + util::format_text(", %u hardware threads, kernels ", std::thread::hardware_concurrency()) +
         std::string(sim::simd_target_name(simd));
}

// A whole run of the tearing scene at `setting` on the config's cloth.
TearOutcome tear_run(const config::Config& base, SweepSetting setting, const std::vector<sim::PointerSample>& hands) {
  std::unique_ptr<SweepScene> scene = make_scripted_scene(sweep_run_config(base, setting), hands);
  return measure_tearing(*scene, kScriptCycleNs);
}

// What each level costs a visitor: its error against level 0 on the sweep's scene and
// horizons (level 0 recorded as the reference), and a whole run of the tearing scene.
// nullopt with `error` when a scene cannot be made.
std::optional<LadderCosts> measure_ladder(const SweepPlan& plan, const SceneFactory& scenes,
                                          const std::vector<SweepResult>& results,
                                          const std::vector<std::size_t>& levels, util::Logger& log,
                                          std::string& error) {
  util::Logger quiet(util::LogLevel::error);
  auto scene = [&](std::size_t level) { return scenes.make(results[levels[level]].setting, quiet, error); };
  std::unique_ptr<SweepScene> top = scene(0);
  if (!top) return std::nullopt;
  RunAccuracy self;
  WindowReference windows;
  ReferenceTrajectory trajectory;
  if (plan.horizon_ns > 0) {
    windows = record_window_reference(*top, plan.horizon_ns, plan.duration_ns, self);
  } else {
    trajectory = record_reference(*top, plan.times, plan.duration_ns, self);
  }
  const std::vector<sim::PointerSample> hands = scripted_tearing_hands(plan.base.sim, kScriptCycleNs);
  LadderCosts costs;
  costs.tearing_scene = util::format_text("--scene tear, %g s, whole runs", static_cast<double>(kScriptCycleNs) * 1e-9);
  costs.reference = plan.reference;
  costs.reference_tearing = tear_run(plan.base, plan.reference, hands);
  for (std::size_t n = 0; n < levels.size(); ++n) {
    LevelCost cost;
    if (n > 0) {
      std::unique_ptr<SweepScene> run = scene(n);
      if (!run) return std::nullopt;
      cost.against_level0 = plan.horizon_ns > 0 ? measure_windows(*run, windows, plan.duration_ns)
                                                : measure_against(*run, trajectory, plan.times, plan.duration_ns);
    }
    cost.tearing = tear_run(plan.base, results[levels[n]].setting, hands);
    log.info(
        util::format_text("sweep: ladder level %zu, %s: rms error %.4g px against level 0; tearing scene: max "
                          "strain %.3g, %llu links torn",
                          n, setting_label(results[levels[n]].setting).c_str(), cost.against_level0.rms_error,
                          cost.tearing.max_strain, static_cast<unsigned long long>(cost.tearing.links_torn)));
    costs.levels.push_back(cost);
  }
  return costs;
}

// --ladder: the front as sim.ladder, with what it was measured on and what each level costs.
bool write_ladder(const SweepPlan& plan, const SceneFactory& scenes, const std::vector<SweepResult>& results,
                  const SweepOptions& o, util::Logger& log) {
  const std::vector<std::size_t> levels = ladder_levels(results, o.budget_ms);
  if (levels.empty()) {
    log.error("curtain sweep: --ladder: no run stayed finite, so there is no front to make a ladder of");
    return false;
  }
  std::string error;
  const std::optional<LadderCosts> costs = measure_ladder(plan, scenes, results, levels, log, error);
  if (!costs) {
    log.error("curtain sweep: --ladder: cannot make a scene to measure the levels on: " + error);
    return false;
  }
  const config::Config& base = plan.base;
  const std::string measured_on = util::format_text("%dx%d cloth, %g s of ", base.sim.cloth.columns,
                                                    sim::cloth_rows(base.sim.cloth, base.sim.world), o.seconds) +
                                  scenes.describe() + ", on " + machine(base) + " (" + load_average() + ")";
  const std::string text = ladder_fragment(results, levels, *costs, measured_on);
  if (!util::write_file(o.ladder_path, text, error)) {
    log.error("curtain sweep: " + error);
    return false;
  }
  log.info("sweep: wrote the front as sim.ladder to " + o.ladder_path);
  return true;
}

// The CSV, the tables on stdout and the plot.
int report_sweep(const SweepPlan& plan, const SceneFactory& scenes, const std::vector<SweepResult>& results,
                 const SweepOptions& o, std::chrono::steady_clock::time_point start, util::Logger& log) {
  std::string error;
  if (!write_sweep_csv(o.csv_path, results, error)) {
    log.error("curtain sweep: " + error);
    return kExitRuntime;
  }
  log.info(util::format_text("sweep: %zu runs in %.1f s; wrote ", results.size(),
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()) +
           o.csv_path);
  const config::Config& base = plan.base;
  const std::string advice = plan.hands && plan.horizon_ns == 0
                                 ? "recommendation: none. These are whole runs with hands, and " +
                                       std::string(kWholeRunsWithHands) +
                                       ": leave --horizon out (0.5 s windows) or give one for a recommendation\n"
                                 : recommendation(results, o.error_budget_px, o.budget_ms,
                                                  CatchUp{base.sim.step.max_substeps, base.sim.step.timestep_ns});
  std::printf("curtain sweep: %g s of sim time, %s\n%s\n\n%s\n%s\n%s", o.seconds, scenes.describe().c_str(),
              plan.reference_text.c_str(), front_table(results).c_str(), stage_table(results).c_str(), advice.c_str());
  std::fflush(stdout);
  if (!o.ladder_path.empty() && !write_ladder(plan, scenes, results, o, log)) return kExitRuntime;
  if (o.plot_path.empty()) return kExitOk;
  const std::string title =
      util::format_text("curtain sweep: %dx%d cloth, %g s, ", base.sim.cloth.columns,
                        sim::cloth_rows(base.sim.cloth, base.sim.world), o.seconds) +
      (o.session.empty() ? "scene " + o.scene : o.session) + "; reference " + setting_label(plan.reference) +
      (plan.horizon_ns > 0
           ? util::format_text("; %g s horizons (mean window)", static_cast<double>(plan.horizon_ns) * 1e-9)
           : "") +
      (base.sim.pointer.profile == sim::InfluenceProfile::smooth ? "; smooth profile" : "");
  switch (plot_sweep(o.plot_path, results, title, o.budget_ms * 60.0, o.error_budget_px, log, error)) {
    case PlotOutcome::written:
      log.info("sweep: wrote " + o.plot_path);
      break;
    case PlotOutcome::no_gnuplot:
      log.warn("sweep: " + error + " (the CSV is written)");
      break;
    case PlotOutcome::failed:
      log.error("curtain sweep: " + error);
      return kExitRuntime;
  }
  return kExitOk;
}

int sweep(const SweepOptions& o, util::Logger& log) {
  SweepPlan plan;
  if (const std::optional<int> failed = plan_sweep(o, log, plan)) return *failed;
  const SceneFactory scenes(plan.base, o, plan.duration_ns);
  log.info(util::format_text("sweep: %zu runs of %g s of sim time on a %dx%d cloth, driven by ", plan.settings.size(),
                             o.seconds, plan.base.sim.cloth.columns,
                             sim::cloth_rows(plan.base.sim.cloth, plan.base.sim.world)) +
           scenes.describe());
  log.info("sweep: " + plan.reference_text);
  const auto start = std::chrono::steady_clock::now();
  Reference ref;
  if (const std::optional<int> failed = run_reference(plan, scenes, log, ref)) return *failed;
  std::vector<SweepResult> results;
  for (std::size_t i = 0; i < plan.settings.size(); ++i) {
    SweepResult r;
    r.setting = plan.settings[i];
    std::string error;
    if (!measure_setting(plan, scenes, ref, r, error)) {
      log.error("curtain sweep: " + error);
      return kExitRuntime;
    }
    results.push_back(r);
  }
  if (std::string error; !time_costs(plan, scenes, o, results, log, error)) {
    log.error("curtain sweep: " + error);
    return kExitRuntime;
  }
  for (std::size_t i = 0; i < results.size(); ++i) log_result(results[i], i, results.size(), log);
  return report_sweep(plan, scenes, results, o, start, log);
}

}  // namespace

int run_sweep(const SweepOptions& options, util::Logger& log) {
  try {
    return sweep(options, log);
  } catch (const std::exception& e) {
    log.error(std::string("curtain sweep: ") + e.what());
    return kExitRuntime;
  }
}

}  // namespace curtain::app
