#include "command_line.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <memory>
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

namespace curtain::app {

namespace {

struct Command {
  CLI::App* app = nullptr;  // its subcommand
  // Runs it after parsing; returns the exit code. `signals` is null for the commands that
  // end on SIGINT/SIGTERM by default (bench, sweep, config, check-config).
  std::function<int(util::Logger& log, util::SignalWatch* signals)> run;
  bool takes_signals = false;  // run it with a SignalWatch (made before any thread starts)
};

// A number of seconds: at least 0 (more than 0 when `positive`), at most util::kMaxSeconds,
// finite. The commands turn it into int64 ns, where 1e300 would wrap into a time in the
// past and NaN into "never".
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

// A finite number above 0 (CLI::PositiveNumber would print the largest double when it
// refuses one, and let NaN through).
CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        const bool number = end != text.c_str() && *end == '\0';
        if (number && std::isfinite(v) && v > 0.0) return "";
        return "expected a finite number above 0, got " + text;
      },
      "NUMBER>0");
}

// --config F and --set K=V (any number).
void add_config_options(CLI::App& cmd, std::string& config_path, std::vector<std::string>& sets) {
  cmd.add_option("--config", config_path, "TOML config file")->type_name("F");
  cmd.add_option("--set", sets, "override one key: section.key=value (value read as TOML)")
      ->type_name("K=V")
      ->allow_extra_args(false)
      ->take_all();
}

// "WxH" with 2..4096 each.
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

int print_effective(const std::string& path, const std::vector<std::string>& sets) {
  const config::LoadResult r = config::load(path, sets);
  for (const auto& e : r.errors) std::fprintf(stderr, "%s\n", e.str().c_str());
  if (!r.ok()) return 2;
  for (const auto& e : r.tuned_errors) std::fprintf(stderr, "%s (the tuned file is left out)\n", e.str().c_str());
  std::cout << config::print_effective(r, path);
  return 0;
}

Command add_check_config_command(CLI::App& cli) {
  struct Options {
    std::string path;
    std::vector<std::string> sets;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = cli.add_subcommand("check-config",
                                     "validate a config file and the tuned file it names: exit 0 when valid, 2 with "
                                     "F:LINE:COL: message when not");
  cmd->add_option("file", o->path, "config file")->required();
  cmd->add_option("--set", o->sets, "also apply overrides")->type_name("K=V");
  return Command{cmd, [o](util::Logger&, util::SignalWatch*) {
                   const config::LoadResult r = config::load(o->path, o->sets);
                   for (const auto& e : r.errors) std::fprintf(stderr, "%s\n", e.str().c_str());
                   for (const auto& e : r.tuned_errors) {
                     std::fprintf(stderr, "%s (the tuned file is left out when curtain starts)\n", e.str().c_str());
                   }
                   if (r.ok()) std::fprintf(stderr, "%s: ok\n", o->path.c_str());
                   return r.ok() && r.tuned_errors.empty() ? 0 : 2;
                 }};
}

Command add_config_command(CLI::App& cli) {
  struct Options {
    bool defaults = false, markdown = false, effective = false;
    std::string path;
    std::vector<std::string> sets;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = cli.add_subcommand("config", "print the configuration's documentation, or the one in effect");
  cmd->add_flag("--print-defaults", o->defaults, "print a fully commented default config file");
  cmd->add_flag("--markdown", o->markdown, "print every key as a Markdown table");
  cmd->add_flag("--print-effective", o->effective,
                "print every key as the run would have it (defaults, --config, its tuned file, --set) and where each "
                "was set");
  add_config_options(*cmd, o->path, o->sets);
  return Command{cmd, [o, cmd](util::Logger&, util::SignalWatch*) {
                   if (o->effective) return print_effective(o->path, o->sets);
                   if (!o->defaults && !o->markdown) {
                     std::fprintf(stderr, "%s", cmd->help("curtain").c_str());
                     return 2;
                   }
                   std::cout << (o->markdown ? config::print_markdown_table() : config::print_defaults());
                   return 0;
                 }};
}

// "any", or a comma-separated list of ports 1..65535; false with `error` otherwise.
bool parse_ports(const std::string& text, ReplayPorts& ports, std::string& error) {
  if (text == "any") {
    ports.any = true;
    return true;
  }
  ports.list = std::vector<int>{};
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    char* end = nullptr;
    const long port = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || port < 1 || port > 65535) {
      error = "'" + item + "' is not a port (1..65535); give \"any\" or a list like 12345,7110";
      return false;
    }
    ports.list->push_back(static_cast<int>(port));
    at = comma + 1;
  }
  return true;
}

Command add_run_command(CLI::App& cli) {
  auto o = std::make_shared<RunOptions>();
  auto stop_at = std::make_shared<double>(-1.0);
  CLI::App* cmd = cli.add_subcommand("run", "run the curtain (the default subcommand)");
  add_config_options(*cmd, o->config_path, o->sets);
  cmd->add_flag("--headless", o->headless, "no window, no GL: the server part only");
  cmd->add_option("--duration", o->duration_s, "stop after S wall-clock seconds (0: until signalled)")
      ->type_name("S")
      ->check(seconds(false));
  cmd->add_option("--stop-at", *stop_at, "stop at exactly sim time S (substep ceil(S/h))")
      ->type_name("S")
      ->check(seconds(false));
  cmd->add_option("--record", o->record_path, "record every datagram received to a pcap file")->type_name("F.pcap");
  cmd->add_option("--state-out", o->state_out, "write the state file at exit")->type_name("F.json");
  cmd->add_option("--screenshot", o->screenshot, "write the last frame as PNG")->type_name("F.png");
  return Command{cmd,
                 [o, stop_at](util::Logger& log, util::SignalWatch* signals) {
                   if (*stop_at >= 0) o->stop_at_s = *stop_at;
                   return run_live(*o, log, *signals);
                 },
                 true};
}

Command add_replay_command(CLI::App& cli) {
  auto o = std::make_shared<ReplayOptions>();
  auto stop_at = std::make_shared<double>(-1.0);
  CLI::App* cmd =
      cli.add_subcommand("replay", "replay a recorded session (pcap or pcapng) through the same decode and sim");
  cmd->add_option("file", o->capture_path, "capture file")->required();
  add_config_options(*cmd, o->config_path, o->sets);
  cmd->add_option("--state-out", o->state_out, "write the state file at the end")->type_name("F.json");
  cmd->add_flag("--realtime", o->realtime, "pace by the recorded times (default: as fast as possible)");
  cmd->add_flag("--window", o->window, "show it in a window (paced in real time)");
  cmd->add_option("--tail", o->tail_s, "run this long past the last packet, seconds")
      ->type_name("S")
      ->check(seconds(false));
  cmd->add_option("--stop-at", *stop_at, "stop at exactly sim time S")->type_name("S")->check(seconds(false));
  cmd->add_option("--screenshot", o->screenshot, "write the last frame as PNG")->type_name("F.png");
  cmd->add_option_function<std::string>(
         "--ports",
         [o](const std::string& text) {
           std::string error;
           if (!parse_ports(text, o->ports, error)) throw CLI::ValidationError("--ports", error);
         },
         "decode datagrams to these ports: any, or a list like 12345,7110 (default: the ports curtain recorded on, "
         "else osc.ports)")
      ->type_name("any|LIST");
  return Command{cmd,
                 [o, stop_at](util::Logger& log, util::SignalWatch* signals) {
                   if (*stop_at >= 0) o->stop_at_s = *stop_at;
                   return run_replay(*o, log, signals);
                 },
                 true};
}

Command add_sweep_command(CLI::App& cli) {
  auto o = std::make_shared<SweepOptions>();
  auto grid = std::make_shared<std::string>();
  CLI::App* cmd = cli.add_subcommand("sweep", "measure the speed/accuracy trade over timesteps and iterations");
  add_config_options(*cmd, o->config_path, o->sets);
  cmd->add_option("--session", o->session, "replay this recording as the input of every run")->type_name("F.pcap");
  cmd->add_option("--scene", o->scene,
                  "built-in scene without --session: settle (no hands), hands, or tear (hands that pull hard)")
      ->type_name("NAME");
  cmd->add_option("--timesteps-ms", o->timesteps_ms, "timesteps h to try, ms")->delimiter(',')->type_name("LIST");
  cmd->add_option("--iterations", o->iterations, "iteration counts K to try")->delimiter(',')->type_name("LIST");
  cmd->add_option("--seconds", o->seconds, "sim time of every run")->check(seconds(true));
  cmd->add_option("--link-solves", o->link_solves, "link solves to try: exact, approximate")
      ->delimiter(',')
      ->type_name("LIST");
  cmd->add_option("--csv", o->csv_path, "CSV output, one row per run")->required()->type_name("F");
  cmd->add_option("--ladder", o->ladder_path, "write the Pareto front as sim.ladder (a commented TOML fragment)")
      ->type_name("F.toml");
  cmd->add_option("--plot", o->plot_path, "error against cost, as PNG (gnuplot)")->type_name("F.png");
  cmd->add_option("--budget-ms", o->budget_ms, "cost budget per frame at 60 fps, ms")->check(positive_number());
  cmd->add_option("--error-budget", o->error_budget_px, "RMS error budget, px")->check(positive_number());
  cmd->add_option("--repeats", o->repeats, "timing repeats per run")->check(CLI::Range(1, 100));
  cmd->add_option("--horizon", o->horizon_s,
                  "restart every run from the reference every S s, compare at each window's end; 0: whole runs "
                  "(default: 0.5 s with hands, or the shortest whole number of every h's substeps above it; whole runs "
                  "without)")
      ->check(seconds(false))
      ->type_name("S");
  cmd->add_option("--grid", *grid, "particles, WxH (as --set cloth.columns=W --set cloth.rows=H)")->type_name("WxH");
  return Command{cmd, [o, grid, cmd](util::Logger& log, util::SignalWatch*) {
                   o->horizon_given = cmd->count("--horizon") > 0;
                   if (!grid->empty()) {
                     int columns = 0, rows = 0;
                     if (!parse_grid(*grid, columns, rows)) {
                       log.error("curtain sweep: --grid must be WxH with 2..4096 each, got '" + *grid + "'");
                       return 2;
                     }
                     // Before the user's --set, which may still override either.
                     o->sets.insert(o->sets.begin(),
                                    {"cloth.columns=" + std::to_string(columns), "cloth.rows=" + std::to_string(rows)});
                   }
                   return run_sweep(*o, log);
                 }};
}

Command add_bench_command(CLI::App& cli) {
  auto o = std::make_shared<BenchOptions>();
  struct Extra {
    std::string grid = "256x256";
    std::string simd = "auto";
    bool list_simd = false;
    std::string link_solve = "exact";
  };
  auto extra = std::make_shared<Extra>();
  CLI::App* cmd = cli.add_subcommand(
      "bench", "time full steps on the peers' schedule; prints curtain,W,H,K,N,ns_per_step,ns_per_link_iter");
  cmd->add_option("--grid", extra->grid, "particles, WxH")->type_name("WxH");
  cmd->add_option("--iterations", o->iterations, "K")->check(CLI::Range(1, 1000));
  cmd->add_option("--steps", o->steps, "steps per timed block (default max(10, 1300000/links))")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--threads", o->threads, "threads")->check(CLI::Range(1, 64));
  cmd->add_option("--pointers", o->pointers, "hands moving over the cloth on a fixed schedule (influence)")
      ->check(CLI::Range(0, 1024));
  std::vector<std::string> simd_names;
  for (const sim::SimdTargetName& n : sim::kSimdTargetNames) simd_names.emplace_back(n.name);
  cmd->add_option("--simd", extra->simd, "the kernels' vector instructions (auto: the best this CPU has)")
      ->check(CLI::IsMember(simd_names))
      ->type_name("TARGET");
  cmd->add_flag("--list-simd", extra->list_simd, "print the vector targets this CPU runs, best first, and exit");
  cmd->add_option("--link-solve", extra->link_solve, "how a pass solves a link: exact or approximate (sim.link_solve)")
      ->check(CLI::IsMember({"exact", "approximate"}))
      ->type_name("SOLVE");
  return Command{cmd, [o, extra](util::Logger& log, util::SignalWatch*) {
                   if (!parse_grid(extra->grid, o->width, o->height)) {
                     log.error("curtain bench: --grid must be WxH with 2..4096 each, got '" + extra->grid + "'");
                     return 2;
                   }
                   if (extra->list_simd) return list_simd_targets();
                   o->simd = *sim::parse_simd_target(extra->simd);
                   o->link_solve =
                       extra->link_solve == "approximate" ? sim::LinkSolve::approximate : sim::LinkSolve::exact;
                   return run_bench(*o);
                 }};
}

Command add_monitor_command(CLI::App& cli) {
  auto o = std::make_shared<MonitorOptions>();
  CLI::App* cmd = cli.add_subcommand(
      "monitor", "print what curtain makes of the OSC arriving, one JSON line per sample (no simulation)");
  add_config_options(*cmd, o->config_path, o->sets);
  cmd->add_option("--duration", o->duration_s, "stop after S seconds (0: until signalled)")
      ->type_name("S")
      ->check(seconds(false));
  cmd->add_option("--session", o->session, "read a recording instead of listening, as fast as it reads")
      ->type_name("F.pcap");
  return Command{cmd, [o](util::Logger& log, util::SignalWatch* signals) { return run_monitor(*o, log, *signals); },
                 true};
}

Command add_calibrate_command(CLI::App& cli) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = cli.add_subcommand(
      "calibrate", "fit mapping.<dialect>.transform from hands held on four targets, and write it into the config");
  cmd->add_option("--dialect", o->dialect, "the mapping to calibrate: a dialect, or custom.<name>")
      ->required()
      ->type_name("D");
  add_config_options(*cmd, o->config_path, o->sets);
  cmd->add_option("--out", o->out_path, "write the transform here (default: edit --config in place)")
      ->type_name("F.toml");
  cmd->add_flag("--headless", o->headless, "no window: the log says which target to hold");
  cmd->add_option("--session", o->session, "fit from a recording instead of live input")->type_name("F.pcap");
  cmd->add_option("--timeout-s", o->timeout_s, "give up after S seconds (exit 1)")
      ->type_name("S")
      ->check(seconds(true));
  cmd->add_option("--points", o->points, "4: the corners; 9: a 3 x 3 grid, fitted by least squares")
      ->check(CLI::IsMember({4, 9}));
  cmd->add_option("--still-px", o->still_px, "how far a held hand may wander, world px")->check(positive_number());
  cmd->add_option("--hold-s", o->hold_s, "how long a hand holds still on a target, s")->check(seconds(true));
  cmd->add_option("--screenshot", o->screenshot, "with a window: the last frame as PNG")->type_name("F.png");
  return Command{cmd, [o](util::Logger& log, util::SignalWatch* signals) { return run_calibrate(*o, log, *signals); },
                 true};
}

}  // namespace

int run_command_line(int argc, char** argv, const char* version_text) {
  util::Logger log(util::LogLevel::info, stderr, util::log_format_for(stderr));
  CLI::App cli{"curtain: an interactive Verlet-cloth curtain driven by tracked hands over OSC", "curtain"};
  cli.require_subcommand(0, 1);
  cli.set_version_flag("--version", version_text, "print the version and exit");
  const std::vector<Command> commands = {
      add_run_command(cli),     add_replay_command(cli),    add_sweep_command(cli),        add_bench_command(cli),
      add_monitor_command(cli), add_calibrate_command(cli), add_check_config_command(cli), add_config_command(cli)};

  // `run` is the default subcommand: anything that names none is run's options.
  std::vector<std::string> args(argv + 1, argv + argc);
  const bool named = !args.empty() && (args[0] == "-h" || args[0] == "--help" || args[0] == "--version" ||
                                       std::any_of(commands.begin(), commands.end(),
                                                   [&](const Command& c) { return c.app->get_name() == args[0]; }));
  if (!named) args.insert(args.begin(), "run");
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
  for (const Command& c : commands) {
    if (!*c.app) continue;
    if (!c.takes_signals) return c.run(log, nullptr);
    // Before any thread exists, so every thread inherits the blocked SIGINT/SIGTERM; only
    // the long-running commands take them over (bench and the rest die on a signal).
    util::SignalWatch signals;
    return c.run(log, &signals);
  }
  return 2;
}

}  // namespace curtain::app
