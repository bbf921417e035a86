#include "server/app/sweep_report.hpp"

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

#include "server/app/text.hpp"

extern char** environ;

namespace curtain::app {

namespace {

double timestep_ms(const SweepSetting& s) { return static_cast<double>(s.timestep_ns) * 1e-6; }
double cost_ms_per_sim_s(const SweepResult& r) { return r.cost_ns_per_sim_s * 1e-6; }

bool usable(const SweepResult& r) {
  return r.accuracy.finite && std::isfinite(r.accuracy.rms_error) && std::isfinite(r.cost_ns_per_sim_s);
}

// "h=5 ms K=3: 12.3 ms per sim s (0.205 ms per 60 fps frame), rms error 0.83 px, max 4.1 px".
std::string describe(const SweepResult& r) {
  std::string text = setting_label(r.setting) +
                     format_text(": %.3g ms per sim s (%.3g ms per 60 fps frame), rms error %.3g px, max %.3g px",
                                 cost_ms_per_sim_s(r), cost_ms_per_sim_s(r) / 60.0, r.accuracy.rms_error,
                                 r.accuracy.max_error);
  if (r.accuracy.torn_mismatch > 0) {
    text += format_text(", %llu links torn differently from the reference",
                        static_cast<unsigned long long>(r.accuracy.torn_mismatch));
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

std::string plot_script(const std::string& png_path, const std::string& data_path, const std::string& title,
                        double cost_budget_ms_per_s, double error_budget_px) {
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
    << format_text("set arrow from %.9g, graph 0 to %.9g, graph 1 nohead dt 2 lc rgb '#888888'\n", cost_budget_ms_per_s,
                   cost_budget_ms_per_s)
    << format_text("set arrow from graph 0, first %.9g to graph 1, first %.9g nohead dt 2 lc rgb '#888888'\n",
                   error_budget_px, error_budget_px)
    << "plot " << gnuplot_quoted(data_path)
    << " index 0 using 1:2 with points pt 7 ps 1.0 lc rgb '#4477aa' title 'runs (h ms, K)', \\\n"
       "     '' index 0 using 1:2:3 with labels font ',8' offset 0.6,0.6 left noenhanced notitle, \\\n"
       "     '' index 1 using 1:2 with linespoints lw 2 pt 6 ps 2.0 lc rgb '#cc3311' title 'Pareto front', \\\n"
       "     '' index 2 using 1:2 with dots lc rgb '#ffffff' notitle, \\\n"
       "     NaN with lines dt 2 lc rgb '#888888' title 'budgets (60 fps frame, error)'\n";
  return s.str();
}

}  // namespace

std::string setting_label(const SweepSetting& setting) {
  return format_text("h=%g ms K=%d", timestep_ms(setting), setting.iterations);
}

bool write_sweep_csv(const std::string& path, const std::vector<SweepResult>& results, std::string& error) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) {
    error = "cannot write " + path;
    return false;
  }
  out << kSweepCsvHeader << "\n";
  for (const SweepResult& r : results) {
    const RunAccuracy& a = r.accuracy;
    out << format_text("%.9g,%d,%.9g,%.0f,%.6g,%.6g,%.6g,%.6g,%llu,%llu,%s\n", timestep_ms(r.setting),
                       r.setting.iterations, 1e9 / static_cast<double>(r.setting.timestep_ns), r.cost_ns_per_sim_s,
                       a.rms_error, a.max_error, a.max_strain, a.rms_strain,
                       static_cast<unsigned long long>(a.links_torn), static_cast<unsigned long long>(a.torn_mismatch),
                       a.finite ? "true" : "false");
  }
  out.flush();
  if (!out) {
    error = "error while writing " + path;
    return false;
  }
  return true;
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
  std::sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) {
    return results[a].cost_ns_per_sim_s < results[b].cost_ns_per_sim_s;
  });
  return front;
}

std::string recommendation(const std::vector<SweepResult>& results, double error_budget_px, double budget_ms) {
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
  std::string text = format_text(
      "recommendation (error budget %g px RMS; cost budget %g ms per 60 fps frame = %g ms per simulated second):\n",
      error_budget_px, budget_ms, budget_ms * 60.0);
  if (!most_accurate) return text + "  no run stayed finite: nothing to recommend\n";
  text += "  cheapest within the error budget:     ";
  text += cheapest_accurate ? describe(*cheapest_accurate)
                            : format_text("none (the most accurate run, %s, has %.3g px)",
                                          setting_label(most_accurate->setting).c_str(),
                                          most_accurate->accuracy.rms_error);
  text += "\n  most accurate within the cost budget: ";
  text += most_accurate_affordable
              ? describe(*most_accurate_affordable)
              : format_text("none (the cheapest run, %s, costs %.3g ms per frame)",
                            setting_label(cheapest->setting).c_str(), cost_ms_per_sim_s(*cheapest) / 60.0);
  return text + "\n";
}

PlotOutcome plot_sweep(const std::string& png_path, const std::vector<SweepResult>& results, const std::string& title,
                       double cost_budget_ms_per_s, double error_budget_px, Logger& log, std::string& error) {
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
  {
    std::ofstream data(data_path);
    data << "# cost_ms_per_sim_s rms_error_px label\n";
    std::size_t skipped = 0;
    for (const SweepResult& r : results) {
      // Log axes: a run with no error (the reference's own setting) or no finite error has
      // no place on them.
      if (!usable(r) || r.accuracy.rms_error <= 0.0 || r.cost_ns_per_sim_s <= 0.0) {
        ++skipped;
        continue;
      }
      data << format_text("%.9g %.9g \"(%g,%d)\"\n", cost_ms_per_sim_s(r), r.accuracy.rms_error, timestep_ms(r.setting),
                          r.setting.iterations);
    }
    data << "\n\n# Pareto front, by cost\n";
    for (std::size_t i : pareto_front(results)) {
      const SweepResult& r = results[i];
      if (r.accuracy.rms_error <= 0.0 || r.cost_ns_per_sim_s <= 0.0) continue;
      data << format_text("%.9g %.9g\n", cost_ms_per_sim_s(r), r.accuracy.rms_error);
    }
    // The budgets' crossing, drawn as nothing: it only widens the autoscaled axes so both
    // dashed budget lines are always on the plot.
    data << format_text("\n\n# budgets\n%.9g %.9g\n", cost_budget_ms_per_s, error_budget_px);
    if (skipped > 0) log.info(format_text("plot: %zu runs left out (not finite, or no error or cost to put on log axes)", skipped));
    std::ofstream script(script_path);
    script << plot_script(png_path, data_path, title, cost_budget_ms_per_s, error_budget_px);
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
    error = format_text("gnuplot failed (status %d) writing ", status) + png_path + (said.empty() ? "" : ": " + said);
    return PlotOutcome::failed;
  }
  return PlotOutcome::written;
}

}  // namespace curtain::app
