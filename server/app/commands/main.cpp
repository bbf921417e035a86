// curtain: the command line. Subcommands: run (the default), replay, sweep, bench,
// monitor, calibrate, check-config, config. Exit codes: 0 ok, 2 bad usage / config /
// input file, 1 runtime failure.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench_command.hpp"
#include "calibrate_command.hpp"
#include "curtain/config/load.hpp"
#include "curtain/sim/simd.hpp"
#include "curtain/util/logger.hpp"
#include "curtain/util/seconds.hpp"
#include "curtain/util/signals.hpp"
#include "monitor_command.hpp"
#include "replay_command.hpp"
#include "run_command.hpp"
#include "sweep_command.hpp"

namespace {

using namespace curtain;

bool parse_grid(const std::string& text, int& w, int& h) {
  const auto x = text.find('x');
  if (x == std::string::npos) return false;
  try {
    std::size_t used = 0;
    w = std::stoi(text.substr(0, x), &used);
    if (used != x) return false;
    h = std::stoi(text.substr(x + 1), &used);
    if (used != text.size() - x - 1) return false;
  } catch (const std::exception&) {
    return false;
  }
  return w >= 2 && h >= 2 && w <= 4096 && h <= 4096;
}

// A number of seconds: at least 0 (more than 0 when `positive`), at most util::kMaxSeconds,
// finite. The commands turn it into int64 ns, where 1e300 used to wrap into a time in the
// past (give up at once, take a target on one sample) and NaN into "never".
CLI::Validator seconds(bool positive) {
  return CLI::Validator(
      [positive](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        const bool number = end != text.c_str() && *end == '\0';
        if (number && std::isfinite(v) && (positive ? v > 0.0 : v >= 0.0) && v <= util::kMaxSeconds) return "";
        return std::string("expected seconds in ") + (positive ? "(0" : "[0") + ", 1e9], got " + text;
      },
      positive ? "SECONDS>0" : "SECONDS");
}

void add_config_options(CLI::App& cmd, std::string& config_path, std::vector<std::string>& sets) {
  cmd.add_option("--config", config_path, "TOML config file")->type_name("F");
  cmd.add_option("--set", sets, "override one key: section.key=value (value read as TOML)")
      ->type_name("K=V")
      ->allow_extra_args(false)
      ->take_all();
}

}  // namespace

int main(int argc, char** argv) {
  util::Logger log;

  CLI::App cli{"curtain: an interactive Verlet-cloth curtain driven by tracked hands over OSC", "curtain"};
  cli.require_subcommand(0, 1);
  cli.set_version_flag("--version", CURTAIN_VERSION_TEXT, "print the version and exit");

  app::RunOptions run;
  CLI::App* run_cmd = cli.add_subcommand("run", "run the curtain (the default subcommand)");
  add_config_options(*run_cmd, run.config_path, run.sets);
  run_cmd->add_flag("--headless", run.headless, "no window, no GL: the server part only");
  run_cmd->add_option("--duration", run.duration_s, "stop after S wall-clock seconds (0: until signalled)")
      ->type_name("S")
      ->check(seconds(false));
  double stop_at = -1.0;
  run_cmd->add_option("--stop-at", stop_at, "stop at exactly sim time S (substep ceil(S/h))")
      ->type_name("S")
      ->check(seconds(false));
  run_cmd->add_option("--record", run.record_path, "record every datagram received to a pcap file")
      ->type_name("F.pcap");
  run_cmd->add_option("--state-out", run.state_out, "write the state file at exit")->type_name("F.json");
  run_cmd->add_option("--screenshot", run.screenshot, "write the last frame as PNG")->type_name("F.png");

  app::ReplayOptions replay;
  CLI::App* replay_cmd =
      cli.add_subcommand("replay", "replay a recorded session (pcap or pcapng) through the same decode and sim");
  replay_cmd->add_option("file", replay.capture_path, "capture file")->required();
  add_config_options(*replay_cmd, replay.config_path, replay.sets);
  replay_cmd->add_option("--state-out", replay.state_out, "write the state file at the end")->type_name("F.json");
  replay_cmd->add_flag("--realtime", replay.realtime, "pace by the recorded times (default: as fast as possible)");
  replay_cmd->add_flag("--window", replay.window, "show it in a window (paced in real time)");
  replay_cmd->add_option("--tail", replay.tail_s, "run this long past the last packet, seconds")
      ->type_name("S")
      ->check(seconds(false));
  double replay_stop_at = -1.0;
  replay_cmd->add_option("--stop-at", replay_stop_at, "stop at exactly sim time S")
      ->type_name("S")
      ->check(seconds(false));
  replay_cmd->add_option("--screenshot", replay.screenshot, "write the last frame as PNG")->type_name("F.png");
  replay_cmd
      ->add_option("--ports", replay.ports,
                   "decode datagrams to these ports: any, or a list like 12345,7110 (default: the ports curtain "
                   "recorded on, else osc.ports)")
      ->type_name("any|LIST");

  app::SweepOptions sweep;
  CLI::App* sweep_cmd = cli.add_subcommand("sweep", "measure the speed/accuracy trade over timesteps and iterations");
  add_config_options(*sweep_cmd, sweep.config_path, sweep.sets);
  sweep_cmd->add_option("--session", sweep.session, "replay this recording as the input of every run")
      ->type_name("F.pcap");
  sweep_cmd->add_option("--scene", sweep.scene, "built-in scene without --session: settle (no hands) or hands")
      ->type_name("NAME");
  sweep_cmd->add_option("--timesteps-ms", sweep.timesteps_ms, "timesteps h to try, ms")
      ->delimiter(',')
      ->type_name("LIST");
  sweep_cmd->add_option("--iterations", sweep.iterations, "iteration counts K to try")
      ->delimiter(',')
      ->type_name("LIST");
  sweep_cmd->add_option("--seconds", sweep.seconds, "sim time of every run")->check(seconds(true));
  sweep_cmd->add_option("--csv", sweep.csv_path, "CSV output, one row per run")->required()->type_name("F");
  sweep_cmd->add_option("--plot", sweep.plot_path, "error against cost, as PNG (gnuplot)")->type_name("F.png");
  sweep_cmd->add_option("--budget-ms", sweep.budget_ms, "cost budget per frame at 60 fps, ms")
      ->check(CLI::PositiveNumber);
  sweep_cmd->add_option("--error-budget", sweep.error_budget_px, "RMS error budget, px")->check(CLI::PositiveNumber);
  sweep_cmd->add_option("--repeats", sweep.repeats, "timing repeats per run")->check(CLI::Range(1, 100));
  sweep_cmd
      ->add_option("--horizon", sweep.horizon_s,
                   "restart every run from the reference every S s, compare at each window's end; 0: whole runs "
                   "(default: 0.3 s with hands, whole runs without)")
      ->check(seconds(false))
      ->type_name("S");
  std::string sweep_grid;
  sweep_cmd->add_option("--grid", sweep_grid, "particles, WxH (as --set cloth.columns=W --set cloth.rows=H)")
      ->type_name("WxH");

  app::BenchOptions bench;
  std::string grid = "256x256";
  CLI::App* bench_cmd = cli.add_subcommand(
      "bench", "time full steps on the peers' schedule; prints curtain,W,H,K,N,ns_per_step,ns_per_link_iter");
  bench_cmd->add_option("--grid", grid, "particles, WxH")->type_name("WxH");
  bench_cmd->add_option("--iterations", bench.iterations, "K")->check(CLI::Range(1, 1000));
  bench_cmd->add_option("--steps", bench.steps, "steps per timed block (default max(10, 1300000/links))")
      ->check(CLI::Range(1, 100000000));
  bench_cmd->add_option("--threads", bench.threads, "threads")->check(CLI::Range(1, 64));
  bench_cmd->add_option("--pointers", bench.pointers, "hands moving over the cloth on a fixed schedule (influence)")
      ->check(CLI::Range(0, 1024));
  std::string bench_simd = "auto";
  std::vector<std::string> simd_names;
  for (const sim::SimdTargetName& n : sim::kSimdTargetNames) simd_names.emplace_back(n.name);
  bench_cmd->add_option("--simd", bench_simd, "the kernels' vector instructions (auto: the best this CPU has)")
      ->check(CLI::IsMember(simd_names))
      ->type_name("TARGET");
  bool list_simd = false;
  bench_cmd->add_flag("--list-simd", list_simd, "print the vector targets this CPU runs, best first, and exit");

  app::MonitorOptions monitor;
  CLI::App* monitor_cmd = cli.add_subcommand(
      "monitor", "print what curtain makes of the OSC arriving, one JSON line per sample (no simulation)");
  add_config_options(*monitor_cmd, monitor.config_path, monitor.sets);
  monitor_cmd->add_option("--duration", monitor.duration_s, "stop after S seconds (0: until signalled)")
      ->type_name("S")
      ->check(seconds(false));

  app::CalibrateOptions calibrate;
  CLI::App* calibrate_cmd = cli.add_subcommand(
      "calibrate", "fit mapping.<dialect>.transform from hands held on four targets, and write it into the config");
  calibrate_cmd->add_option("--dialect", calibrate.dialect, "the mapping to calibrate: a dialect, or custom.<name>")
      ->required()
      ->type_name("D");
  add_config_options(*calibrate_cmd, calibrate.config_path, calibrate.sets);
  calibrate_cmd->add_option("--out", calibrate.out_path, "write the transform here (default: edit --config in place)")
      ->type_name("F.toml");
  calibrate_cmd->add_flag("--headless", calibrate.headless, "no window: the log says which target to hold");
  calibrate_cmd->add_option("--session", calibrate.session, "fit from a recording instead of live input")
      ->type_name("F.pcap");
  calibrate_cmd->add_option("--timeout-s", calibrate.timeout_s, "give up after S seconds (exit 1)")
      ->type_name("S")
      ->check(seconds(true));
  calibrate_cmd->add_option("--points", calibrate.points, "4: the corners; 9: a 3 x 3 grid, fitted by least squares")
      ->check(CLI::IsMember({4, 9}));
  calibrate_cmd->add_option("--still-px", calibrate.still_px, "how far a held hand may wander, world px")
      ->check(CLI::PositiveNumber);
  calibrate_cmd->add_option("--hold-s", calibrate.hold_s, "how long a hand holds still on a target, s")
      ->check(seconds(true));
  calibrate_cmd->add_option("--screenshot", calibrate.screenshot, "with a window: the last frame as PNG")
      ->type_name("F.png");

  std::string check_path;
  CLI::App* check_cmd = cli.add_subcommand(
      "check-config", "validate a config file: exit 0 when valid, 2 with F:LINE:COL: message when not");
  check_cmd->add_option("file", check_path, "config file")->required();
  std::vector<std::string> check_sets;
  check_cmd->add_option("--set", check_sets, "also apply overrides")->type_name("K=V");

  bool print_defaults = false, print_markdown = false;
  CLI::App* config_cmd = cli.add_subcommand("config", "print the configuration's documentation");
  config_cmd->add_flag("--print-defaults", print_defaults, "print a fully commented default config file");
  config_cmd->add_flag("--markdown", print_markdown, "print every key as a Markdown table");

  // `run` is the default subcommand.
  std::vector<std::string> args(argv + 1, argv + argc);
  const bool has_subcommand =
      !args.empty() && (args[0] == "run" || args[0] == "bench" || args[0] == "check-config" || args[0] == "config" ||
                        args[0] == "replay" || args[0] == "sweep" || args[0] == "monitor" || args[0] == "calibrate" ||
                        args[0] == "-h" || args[0] == "--help" || args[0] == "--version");
  if (!has_subcommand) args.insert(args.begin(), "run");
  std::reverse(args.begin(), args.end());  // CLI11 takes a reversed vector
  try {
    cli.parse(args);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    cli.exit(e);
    return 2;
  }
  if (stop_at >= 0) run.stop_at_s = stop_at;
  if (replay_stop_at >= 0) replay.stop_at_s = replay_stop_at;

  if (*bench_cmd) {
    if (!parse_grid(grid, bench.width, bench.height)) {
      std::fprintf(stderr, "curtain bench: --grid must be WxH with 2..4096 each, got '%s'\n", grid.c_str());
      return 2;
    }
    if (list_simd) return app::list_simd_targets();
    bench.simd = *sim::parse_simd_target(bench_simd);
    return app::run_bench(bench);
  }
  if (*sweep_cmd) {
    sweep.horizon_given = sweep_cmd->count("--horizon") > 0;
    if (!sweep_grid.empty()) {
      int columns = 0, rows = 0;
      if (!parse_grid(sweep_grid, columns, rows)) {
        std::fprintf(stderr, "curtain sweep: --grid must be WxH with 2..4096 each, got '%s'\n", sweep_grid.c_str());
        return 2;
      }
      // Before the user's --set, which may still override either.
      sweep.sets.insert(sweep.sets.begin(),
                        {"cloth.columns=" + std::to_string(columns), "cloth.rows=" + std::to_string(rows)});
    }
    return app::run_sweep(sweep, log);
  }
  if (*check_cmd) {
    const config::LoadResult r = config::load(check_path, check_sets);
    for (const auto& e : r.errors) std::fprintf(stderr, "%s\n", e.str().c_str());
    if (r.ok()) std::fprintf(stderr, "%s: ok\n", check_path.c_str());
    return r.ok() ? 0 : 2;
  }
  if (*config_cmd) {
    if (!print_defaults && !print_markdown) {
      std::fprintf(stderr, "%s", config_cmd->help("curtain").c_str());
      return 2;
    }
    if (print_markdown) {
      std::cout << config::print_markdown_table();
    } else {
      std::cout << config::print_defaults();
    }
    return 0;
  }
  // Before any thread exists, so every thread inherits the blocked SIGINT/SIGTERM; only
  // the long-running commands take them over (bench and the rest die on a signal).
  util::SignalWatch signals;
  if (*replay_cmd) return app::run_replay(replay, log, &signals);
  if (*monitor_cmd) return app::run_monitor(monitor, log, signals);
  if (*calibrate_cmd) return app::run_calibrate(calibrate, log, signals);
  return app::run_live(run, log, signals);
}
