#include "curtain/app/sweep_report.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "curtain/util/format.hpp"
#include "curtain/util/safe_write.hpp"

extern char** environ;

namespace curtain::app {

namespace {

double timestep_ms(const SweepSetting& s) { return static_cast<double>(s.timestep_ns) * 1e-6; }
double cost_ms_per_sim_s(const SweepResult& r) { return r.cost_ns_per_sim_s * 1e-6; }

// A stage field of the CSV: ns (or a fraction), or empty when it was not measured.
std::string measured(const std::optional<double>& value, bool fraction = false) {
  if (!value) return "";
  return fraction ? util::format_text("%.4g", *value) : util::format_text("%.0f", *value);
}

bool usable(const SweepResult& r) {
  return r.accuracy.finite && std::isfinite(r.accuracy.rms_error) && std::isfinite(r.cost_ns_per_sim_s);
}

// "h=5 ms K=3: 12.3 ms per sim s (0.205 ms per 60 fps frame), rms error 0.83 px, max 4.1 px".
std::string describe(const SweepResult& r) {
  std::string text =
      setting_label(r.setting) +
      util::format_text(": %.3g ms per sim s (%.3g ms per 60 fps frame), rms error %.3g px, max %.3g px",
                        cost_ms_per_sim_s(r), cost_ms_per_sim_s(r) / 60.0, r.accuracy.rms_error, r.accuracy.max_error);
  if (r.horizon_s > 0.0) {
    text += util::format_text(" (mean of %zu windows of %g s; worst window %.3g px)", r.windows, r.horizon_s,
                              r.accuracy.worst_rms_error);
  }
  if (r.accuracy.torn_mismatch > 0) {
    text += util::format_text(", %.3g links torn differently from the reference", r.accuracy.torn_mismatch);
  }
  return text;
}

// The executable `name` on PATH, or "" when there is none.
std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    // An empty PATH entry means the current directory.
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

// A gnuplot single-quoted string: only the quote itself needs escaping (doubled).
std::string gnuplot_quoted(const std::string& text) {
  std::string out = "'";
  for (char ch : text) {
    out += ch;
    if (ch == '\'') out += '\'';
  }
  return out + "'";
}

// Runs argv (no shell, so paths need no quoting) with stdout and stderr into `log_path`.
// Returns the exit status, or -1 when it could not be started or did not exit normally.
int run_program(const std::vector<std::string>& argv, const std::string& log_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A private directory for the data file and the script, removed when it goes.
class TempDirectory {
 public:
  TempDirectory() {
    std::error_code ec;
    std::string pattern = (std::filesystem::temp_directory_path(ec) / "curtain-sweep-XXXXXX").string();
    if (ec) pattern = "/tmp/curtain-sweep-XXXXXX";
    if (mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~TempDirectory() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDirectory(const TempDirectory&) = delete;
  TempDirectory& operator=(const TempDirectory&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The log axes' range: the data's, widened to take in a budget line that lies within
// kBudgetReach of it (one further away would squash the runs into a corner; the key says
// it is off the plot), then padded so no line or point sits on the frame.
struct PlotRange {
  double lo = 0.0, hi = 0.0;
  bool budget_shown = false;
};
constexpr double kBudgetReach = 1000.0;
constexpr double kPlotPad = 1.6;

PlotRange plot_range(double lo, double hi, double budget) {
  PlotRange r{lo, hi, false};
  if (!(lo > 0.0) || !(hi >= lo)) {  // no data: the budget alone
    r.lo = r.hi = budget;
  }
  if (budget > 0.0 && budget >= r.lo / kBudgetReach && budget <= r.hi * kBudgetReach) {
    r.lo = std::min(r.lo, budget);
    r.hi = std::max(r.hi, budget);
    r.budget_shown = true;
  }
  r.lo /= kPlotPad;
  r.hi *= kPlotPad;
  return r;
}

std::string tics_125(const char* axis, const PlotRange& r) {
  std::string tics;
  for (const double v : log_axis_labels(r.lo, r.hi)) tics += util::format_text("%s%.9g", tics.empty() ? "" : ", ", v);
  return tics.empty() ? "" : util::format_text("set %s add (%s)\n", axis, tics.c_str());
}

std::string plot_script(const std::string& png_path, const std::string& data_path, const std::string& title,
                        double cost_budget_ms_per_s, double error_budget_px, const PlotRange& cost_range,
                        const PlotRange& error_range) {
  std::string budgets = "budgets (60 fps frame, error)";
  if (!cost_range.budget_shown)
    budgets += util::format_text("; cost budget %g ms/s off the plot", cost_budget_ms_per_s);
  if (!error_range.budget_shown) budgets += util::format_text("; error budget %g px off the plot", error_budget_px);
  std::ostringstream s;
  s << "# written by curtain sweep\n"
       "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
       "  set terminal pngcairo size 1280,860 font ',10'\n"
       "} else {\n"
       "  set terminal png size 1280,860\n"
       "}\n"
    << "set output " << gnuplot_quoted(png_path) << "\n"
    << "set title " << gnuplot_quoted(title) << " noenhanced\n"
    << "set logscale xy\n"
       "set xlabel 'cost, ms of one core per simulated second'\n"
       "set ylabel 'RMS position error vs the reference, px'\n"
       "set grid xtics ytics mxtics mytics lc rgb '#dddddd'\n"
       "set key top right box opaque\n"
       "set datafile separator whitespace\n"
    << util::format_text("set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\n", cost_range.lo, cost_range.hi,
                         error_range.lo, error_range.hi)
    << tics_125("xtics", cost_range) << tics_125("ytics", error_range);
  if (cost_range.budget_shown) {
    s << util::format_text("set arrow from %.9g, graph 0 to %.9g, graph 1 nohead dt 2 lw 2 lc rgb '#888888'\n",
                           cost_budget_ms_per_s, cost_budget_ms_per_s);
  }
  if (error_range.budget_shown) {
    s << util::format_text(
        "set arrow from graph 0, first %.9g to graph 1, first %.9g nohead dt 2 lw 2 lc rgb '#888888'\n",
        error_budget_px, error_budget_px);
  }
  s << "plot " << gnuplot_quoted(data_path)
    << " index 0 using 1:2 with points pt 7 ps 1.0 lc rgb '#4477aa' title 'runs (h ms, K)', \\\n"
       "     '' index 0 using 1:2:3 with labels font ',8' offset 0.6,0.6 left noenhanced notitle, \\\n"
       "     '' index 1 using 1:2 with linespoints lw 2 pt 6 ps 2.0 lc rgb '#cc3311' title 'Pareto front', \\\n"
       "     NaN with lines dt 2 lw 2 lc rgb '#888888' title "
    << gnuplot_quoted(budgets) << "\n";
  return s.str();
}

}  // namespace

std::string setting_label(const SweepSetting& setting) {
  return util::format_text("h=%g ms K=%d%s", timestep_ms(setting), setting.iterations,
                           setting.link_solve == sim::LinkSolve::approximate ? " approx" : "");
}

bool write_sweep_csv(const std::string& path, const std::vector<SweepResult>& results, std::string& error) {
  std::ostringstream out;
  out << kSweepCsvHeader << "\n";
  for (const SweepResult& r : results) {
    const RunAccuracy& a = r.accuracy;
    const StageCosts& c = r.stages;
    out << util::format_text("%.9g,%d,%.9g,%.0f,%.6g,%.6g,%.6g,%.6g,%llu,%.6g,%s,%g,%zu,%.6g,%.6g,%llu,",
                             timestep_ms(r.setting), r.setting.iterations,
                             1e9 / static_cast<double>(r.setting.timestep_ns), r.cost_ns_per_sim_s, a.rms_error,
                             a.max_error, a.max_strain, a.rms_strain, static_cast<unsigned long long>(a.links_torn),
                             a.torn_mismatch, a.finite ? "true" : "false", r.horizon_s, r.windows, a.worst_rms_error,
                             a.worst_max_error, static_cast<unsigned long long>(a.worst_torn_mismatch))
        << util::format_text("%.0f,%.0f,%.0f,%.0f,", c.input, c.pointers, c.integrate, c.first_pass + c.other_passes)
        << measured(c.tear_test_estimate()) << util::format_text(",%.0f,", c.bounds)
        << measured(c.asleep_fraction, true) << ","
        << (r.setting.link_solve == sim::LinkSolve::approximate ? "approximate" : "exact") << "\n";
  }
  return util::write_file(path, out.str(), error);
}

std::vector<std::size_t> pareto_front(const std::vector<SweepResult>& results) {
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!usable(results[i])) continue;
    const double cost = results[i].cost_ns_per_sim_s, err = results[i].accuracy.rms_error;
    const bool dominated = std::any_of(results.begin(), results.end(), [&](const SweepResult& other) {
      if (!usable(other)) return false;
      const double c = other.cost_ns_per_sim_s, e = other.accuracy.rms_error;
      return c <= cost && e <= err && (c < cost || e < err);
    });
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(),
            [&](std::size_t a, std::size_t b) { return results[a].cost_ns_per_sim_s < results[b].cost_ns_per_sim_s; });
  return front;
}

std::vector<std::size_t> ladder_levels(const std::vector<SweepResult>& results, double budget_ms) {
  std::vector<std::size_t> front = pareto_front(results);  // by cost, cheapest first
  std::reverse(front.begin(), front.end());
  const double cost_budget_ns_per_s = budget_ms * 1e6 * 60.0;
  auto first = std::find_if(front.begin(), front.end(),
                            [&](std::size_t i) { return results[i].cost_ns_per_sim_s <= cost_budget_ns_per_s; });
  if (first == front.end() && !front.empty()) first = front.end() - 1;
  std::vector<std::size_t> levels;
  for (auto it = first; it != front.end(); ++it) {
    const bool saves = levels.empty() || results[*it].cost_ns_per_sim_s <=
                                             (1.0 - kLadderMinSaving) * results[levels.back()].cost_ns_per_sim_s;
    if (saves) levels.push_back(*it);
  }
  constexpr std::size_t kMost = config::QualityDef::kMaxLevels;
  if (levels.size() > kMost) {
    // The first kMost - 1 and the cheapest: the floor matters most when nothing else fits.
    const std::size_t cheapest = levels.back();
    levels.resize(kMost - 1);
    levels.push_back(cheapest);
  }
  return levels;
}

namespace {

std::string ladder_entry(const SweepSetting& s) {
  std::string entry =
      "[" + util::format_text("%g", static_cast<double>(s.timestep_ns) * 1e-6) + ", " + std::to_string(s.iterations);
  if (s.link_solve == sim::LinkSolve::approximate) entry += ", \"approximate\"";
  return entry + "]";
}

std::string tearing_text(const TearOutcome& t) {
  if (!t.finite) return "NOT FINITE";
  return util::format_text("peak strain %.3g, %llu links torn", t.max_strain,
                           static_cast<unsigned long long>(t.links_torn));
}

// The header: what was measured, on what, and how to read the levels.
std::string ladder_header(const SweepResult& top, const LadderCosts& costs, const std::string& measured_on) {
  const bool horizons = top.horizon_s > 0;
  std::string text = "# sim.ladder from `curtain sweep --ladder`: " + measured_on + ".\n";
  text += "# Levels: the Pareto front of cost against RMS error (" +
          (horizons ? util::format_text("%g s horizons, the mean of %zu windows", top.horizon_s, top.windows)
                    : std::string("whole runs")) +
          util::format_text(
              "), from the most accurate run within --budget-ms down, each level at least %g%% cheaper "
              "than the one above.\n",
              kLadderMinSaving * 100.0);
  text += "# Per level:\n#   cost: ms of one core of that machine per simulated second;\n";
  text +=
      "#   error: RMS against the reference, and against level 0: " +
      (horizons ? util::format_text("every %g s window restarted from level 0's state and compared with it at its end",
                                    top.horizon_s)
                : std::string("the whole run compared with level 0's")) +
      " (what a visitor loses when curtain steps down);\n";
  text += "#   tearing: peak strain and links torn on the tearing scene (" + costs.tearing_scene +
          "); there the reference, " + setting_label(costs.reference) + ", has " +
          tearing_text(costs.reference_tearing) + ".\n";
  text +=
      "# Paste it at the top of a config (before any [table]) with sim.quality = \"adaptive\", or load it as one "
      "(curtain run --config F).\n";
  return text;
}

}  // namespace

std::string ladder_fragment(const std::vector<SweepResult>& results, const std::vector<std::size_t>& levels,
                            const LadderCosts& costs, const std::string& measured_on) {
  if (levels.empty()) return "";
  const SweepResult& top = results[levels.front()];
  const TearOutcome top_tearing = costs.levels.empty() ? TearOutcome{} : costs.levels.front().tearing;
  std::string text = ladder_header(top, costs, measured_on);
  std::string tear_more;  // "1 and 2"
  for (std::size_t n = 0; n < levels.size(); ++n) {
    const SweepResult& r = results[levels[n]];
    const LevelCost cost = n < costs.levels.size() ? costs.levels[n] : LevelCost{};
    text += util::format_text(
        "#   level %zu, %s: %.3g ms per sim s; rms error %.3g px against the reference, %.3g px against level 0 "
        "(worst window %.3g px); tearing: %s",
        n, setting_label(r.setting).c_str(), r.cost_ns_per_sim_s * 1e-6, r.accuracy.rms_error,
        cost.against_level0.rms_error, cost.against_level0.worst_rms_error, tearing_text(cost.tearing).c_str());
    if (n > 0 && cost.tearing.links_torn > top_tearing.links_torn) {
      text += ": TEARS MORE than level 0";
      tear_more += (tear_more.empty() ? "" : ", ") + std::to_string(n);
    }
    text += "\n";
  }
  if (!tear_more.empty()) {
    const bool one = tear_more.find(',') == std::string::npos;
    text += "# Level" + std::string(one ? " " : "s ") + tear_more + (one ? " tears" : " tear") +
            " more easily than level 0: on the tearing scene, hands that level 0 holds break the cloth there.\n"
            "# Where visitors must not see the difference, leave such levels out (raising tear.distance changes level "
            "0 too).\n";
  }
  std::string left_out;
  const double floor_cost = results[levels.back()].cost_ns_per_sim_s;
  for (std::size_t i : pareto_front(results)) {
    const bool between =
        results[i].cost_ns_per_sim_s < top.cost_ns_per_sim_s && results[i].cost_ns_per_sim_s > floor_cost;
    if (between && std::find(levels.begin(), levels.end(), i) == levels.end()) {
      left_out += (left_out.empty() ? "" : ", ") + setting_label(results[i].setting);
    }
  }
  if (!left_out.empty()) {
    text += util::format_text("# Left out: %s (on the front, but less than %g%% cheaper than the level above).\n",
                              left_out.c_str(), kLadderMinSaving * 100.0);
  }
  text += "# sim.quality = \"adaptive\"\nsim.ladder = [";
  for (std::size_t n = 0; n < levels.size(); ++n) text += (n ? ", " : "") + ladder_entry(results[levels[n]].setting);
  return text + "]\n";
}

std::string config_lines(const SweepSetting& setting, const CatchUp& catch_up, const std::string& indent) {
  std::string text = indent + util::format_text("sim.timestep_ms = %g\n", timestep_ms(setting)) + indent +
                     util::format_text("sim.iterations = %d\n", setting.iterations);
  if (catch_up.max_substeps > 0 && catch_up.timestep_ns > 0) {
    const std::int64_t keep_ns = catch_up.max_substeps * catch_up.timestep_ns;
    const std::int64_t needed = (keep_ns + setting.timestep_ns - 1) / setting.timestep_ns;
    if (needed > catch_up.max_substeps) {
      text += indent + util::format_text(
                           "sim.max_substeps = %lld  # keeps %g ms of catch-up a frame, as now (%d x %g ms): a frame "
                           "longer than that drops time\n",
                           static_cast<long long>(needed), static_cast<double>(keep_ns) * 1e-6, catch_up.max_substeps,
                           static_cast<double>(catch_up.timestep_ns) * 1e-6);
    }
  }
  return text;
}

std::string recommendation(const std::vector<SweepResult>& results, double error_budget_px, double budget_ms,
                           const CatchUp& catch_up) {
  // budget_ms per frame at 60 frames per simulated second.
  const double cost_budget_ns_per_s = budget_ms * 1e6 * 60.0;
  const SweepResult* cheapest_accurate = nullptr;
  const SweepResult* most_accurate_affordable = nullptr;
  const SweepResult* most_accurate = nullptr;
  const SweepResult* cheapest = nullptr;
  for (const SweepResult& r : results) {
    if (!usable(r)) continue;
    if (!most_accurate || r.accuracy.rms_error < most_accurate->accuracy.rms_error) most_accurate = &r;
    if (!cheapest || r.cost_ns_per_sim_s < cheapest->cost_ns_per_sim_s) cheapest = &r;
    if (r.accuracy.rms_error < error_budget_px &&
        (!cheapest_accurate || r.cost_ns_per_sim_s < cheapest_accurate->cost_ns_per_sim_s)) {
      cheapest_accurate = &r;
    }
    if (r.cost_ns_per_sim_s <= cost_budget_ns_per_s &&
        (!most_accurate_affordable || r.accuracy.rms_error < most_accurate_affordable->accuracy.rms_error)) {
      most_accurate_affordable = &r;
    }
  }
  std::string text = util::format_text(
      "recommendation (error budget %g px RMS; cost budget %g ms per 60 fps frame = %g ms per simulated second):\n",
      error_budget_px, budget_ms, budget_ms * 60.0);
  if (!most_accurate) return text + "  no run stayed finite: nothing to recommend\n";
  // Each pick's keys, to paste at the top of the config (before any [table]) or to give
  // as --set.
  const std::string indent = "      ";
  text += "  cheapest within the error budget:     ";
  if (cheapest_accurate) {
    text += describe(*cheapest_accurate) + "\n" + config_lines(cheapest_accurate->setting, catch_up, indent);
  } else {
    const double best = most_accurate->accuracy.rms_error;
    text += util::format_text(
        "none: no run is under %g px; the most accurate, %s, has %.3g px. Raise --error-budget to "
        "at least %.3g, or sweep finer settings (smaller h, larger K)",
        error_budget_px, setting_label(most_accurate->setting).c_str(), best, best);
    // Hands on whole runs: the runs part for good whatever the setting (docs/performance.md).
    if (most_accurate->horizon_s == 0.0 && best > 10.0 * error_budget_px) {
      text +=
          "; an error this far above the budget on a scene with hands means the runs parted, which no setting "
          "fixes: measure short horizons (--horizon 0.5) and, for convergence, --set pointer.profile=smooth";
    }
    text += "\n";
  }
  text += "  most accurate within the cost budget: ";
  if (most_accurate_affordable) {
    text +=
        describe(*most_accurate_affordable) + "\n" + config_lines(most_accurate_affordable->setting, catch_up, indent);
  } else {
    text += util::format_text(
        "none: every run costs more than %g ms per frame; the cheapest, %s, costs %.3g. Raise "
        "--budget-ms, sweep larger h or fewer K, use a smaller cloth, or turn off what the scene does "
        "not need (tear.enabled, world.bounds: see the stage costs)",
        budget_ms, setting_label(cheapest->setting).c_str(), cost_ms_per_sim_s(*cheapest) / 60.0);
    text += "\n";
  }
  if (cheapest_accurate || most_accurate_affordable) {
    text += "  (the lines go at the top of the config file, before any [table], or each as --set KEY=VALUE)\n";
  }
  return text;
}

std::string stage_table(const std::vector<SweepResult>& results) {
  std::string text =
      "where the time goes (one run of each front setting timed part by part, ms per simulated second; the tear "
      "test is in relax, and would be saved by tear.enabled = false; bounds by world.bounds = false; asleep: the "
      "share of substeps a run with the config's sim.sleep slept through, which cost nothing):\n"
      "  timestep_ms  iterations     input  pointers  integrate     relax  tear_test    bounds     total  asleep\n";
  bool tear_untold = false, sleep_off = false;
  for (std::size_t i : pareto_front(results)) {
    const SweepResult& r = results[i];
    const StageCosts& c = r.stages;
    const std::optional<double> tear = c.tear_test_estimate();
    tear_untold = tear_untold || !tear;
    sleep_off = sleep_off || !c.asleep_fraction;
    const std::string tear_text = tear ? util::format_text("%.3f", *tear * 1e-6) : "-";
    const std::string asleep_text = c.asleep_fraction ? util::format_text("%.1f%%", *c.asleep_fraction * 100.0) : "off";
    text += util::format_text("  %11g  %10d  %8.3f  %8.3f  %9.3f  %8.3f  %9s  %8.3f  %8.3f  %6s\n",
                              timestep_ms(r.setting), r.setting.iterations, c.input * 1e-6, c.pointers * 1e-6,
                              c.integrate * 1e-6, (c.first_pass + c.other_passes) * 1e-6, tear_text.c_str(),
                              c.bounds * 1e-6, c.total() * 1e-6, asleep_text.c_str());
  }
  if (tear_untold) {
    text +=
        "  tear_test -: not measured. It is the first pass less one of the others, so K = 1 has nothing to compare "
        "with, and a difference at or below 0 is this machine's timing noise, not the test's cost\n";
  }
  if (sleep_off) text += "  asleep off: sim.sleep is off in the config, so there is no sleep to measure\n";
  return text;
}

PlotOutcome plot_sweep(const std::string& png_path, const std::vector<SweepResult>& results, const std::string& title,
                       double cost_budget_ms_per_s, double error_budget_px, util::Logger& log, std::string& error) {
  const std::string gnuplot = find_on_path("gnuplot");
  if (gnuplot.empty()) {
    error = "gnuplot is not installed (Debian: apt-get install gnuplot-nox, or tools/setup): no plot written";
    return PlotOutcome::no_gnuplot;
  }
  TempDirectory dir;
  if (dir.path().empty()) {
    error = "cannot create a temporary directory for the plot";
    return PlotOutcome::failed;
  }
  const std::string data_path = dir.path() + "/sweep.dat";
  const std::string script_path = dir.path() + "/sweep.gp";
  const std::string output_path = dir.path() + "/gnuplot.log";
  // gnuplot draws in the private directory; the picture then goes out through write_file.
  const std::string drawn_path = dir.path() + "/plot.png";
  {
    std::ofstream data(data_path);
    data << "# cost_ms_per_sim_s rms_error_px label\n";
    std::size_t skipped = 0;
    double cost_lo = 0.0, cost_hi = 0.0, error_lo = 0.0, error_hi = 0.0;
    for (const SweepResult& r : results) {
      // Log axes: a run with no error (the reference's own setting) or no finite error has
      // no place on them.
      if (!usable(r) || r.accuracy.rms_error <= 0.0 || r.cost_ns_per_sim_s <= 0.0) {
        ++skipped;
        continue;
      }
      data << util::format_text("%.9g %.9g \"(%g,%d)\"\n", cost_ms_per_sim_s(r), r.accuracy.rms_error,
                                timestep_ms(r.setting), r.setting.iterations);
      const bool first = cost_hi == 0.0;
      cost_lo = first ? cost_ms_per_sim_s(r) : std::min(cost_lo, cost_ms_per_sim_s(r));
      cost_hi = std::max(cost_hi, cost_ms_per_sim_s(r));
      error_lo = first ? r.accuracy.rms_error : std::min(error_lo, r.accuracy.rms_error);
      error_hi = std::max(error_hi, r.accuracy.rms_error);
    }
    data << "\n\n# Pareto front, by cost\n";
    for (std::size_t i : pareto_front(results)) {
      const SweepResult& r = results[i];
      if (r.accuracy.rms_error <= 0.0 || r.cost_ns_per_sim_s <= 0.0) continue;
      data << util::format_text("%.9g %.9g\n", cost_ms_per_sim_s(r), r.accuracy.rms_error);
    }
    if (skipped > 0)
      log.info(
          util::format_text("plot: %zu runs left out (not finite, or no error or cost to put on log axes)", skipped));
    std::ofstream script(script_path);
    script << plot_script(drawn_path, data_path, title, cost_budget_ms_per_s, error_budget_px,
                          plot_range(cost_lo, cost_hi, cost_budget_ms_per_s),
                          plot_range(error_lo, error_hi, error_budget_px));
    if (!data || !script) {
      error = "cannot write the plot's data or script in " + dir.path();
      return PlotOutcome::failed;
    }
  }
  const int status = run_program({gnuplot, script_path}, output_path);
  if (status != 0) {
    std::ifstream output(output_path);
    std::string said((std::istreambuf_iterator<char>(output)), std::istreambuf_iterator<char>());
    if (said.size() > 600) said.resize(600);
    error =
        util::format_text("gnuplot failed (status %d) writing ", status) + png_path + (said.empty() ? "" : ": " + said);
    return PlotOutcome::failed;
  }
  std::ifstream drawn(drawn_path, std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(drawn)), std::istreambuf_iterator<char>());
  if (png.empty()) {
    error = "gnuplot drew no picture for " + png_path;
    return PlotOutcome::failed;
  }
  return util::write_file(png_path, png, error) ? PlotOutcome::written : PlotOutcome::failed;
}

std::vector<double> log_axis_labels(double lo, double hi) {
  std::vector<double> out;
  if (!(lo > 0.0) || !(hi >= lo) || !std::isfinite(hi)) return out;
  for (double decade = std::pow(10.0, std::floor(std::log10(lo))); decade <= hi; decade *= 10.0) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * decade;
      if (v >= lo && v <= hi) out.push_back(v);
    }
  }
  return out;
}

}  // namespace curtain::app
