// How each command puts itself on the command line: it adds its subcommand and options
// to the CLI11 app and returns what to run once they are parsed. main.cpp only collects
// them, picks `run` when no subcommand is named, and runs the one that was.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace curtain::util {
class Logger;
class SignalWatch;
}  // namespace curtain::util

namespace curtain::app {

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
CLI::Validator seconds(bool positive);

// --config F and --set K=V (any number).
void add_config_options(CLI::App& cmd, std::string& config_path, std::vector<std::string>& sets);

// "WxH" with 2..4096 each.
bool parse_grid(const std::string& text, int& w, int& h);

Command add_run_command(CLI::App& cli);
Command add_replay_command(CLI::App& cli);
Command add_sweep_command(CLI::App& cli);
Command add_bench_command(CLI::App& cli);
Command add_monitor_command(CLI::App& cli);
Command add_calibrate_command(CLI::App& cli);
Command add_check_config_command(CLI::App& cli);
Command add_config_command(CLI::App& cli);

}  // namespace curtain::app
