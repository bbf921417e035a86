// curtain: the command line. Each command adds its own subcommand and options
// (command_line.hpp); `run` is the default. Exit codes: 0 ok, 2 bad usage / config /
// input file, 1 runtime failure.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "command_line.hpp"
#include "curtain/util/logger.hpp"
#include "curtain/util/signals.hpp"

int main(int argc, char** argv) {
  using namespace curtain;
  util::Logger log;
  CLI::App cli{"curtain: an interactive Verlet-cloth curtain driven by tracked hands over OSC", "curtain"};
  cli.require_subcommand(0, 1);
  cli.set_version_flag("--version", CURTAIN_VERSION_TEXT, "print the version and exit");
  const std::vector<app::Command> commands = {app::add_run_command(cli),          app::add_replay_command(cli),
                                              app::add_sweep_command(cli),        app::add_bench_command(cli),
                                              app::add_monitor_command(cli),      app::add_calibrate_command(cli),
                                              app::add_check_config_command(cli), app::add_config_command(cli)};

  // `run` is the default subcommand: anything that names none is run's options.
  std::vector<std::string> args(argv + 1, argv + argc);
  const bool named = !args.empty() && (args[0] == "-h" || args[0] == "--help" || args[0] == "--version" ||
                                       std::any_of(commands.begin(), commands.end(), [&](const app::Command& c) {
                                         return c.app->get_name() == args[0];
                                       }));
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
  for (const app::Command& c : commands) {
    if (!*c.app) continue;
    if (!c.takes_signals) return c.run(log, nullptr);
    // Before any thread exists, so every thread inherits the blocked SIGINT/SIGTERM; only
    // the long-running commands take them over (bench and the rest die on a signal).
    util::SignalWatch signals;
    return c.run(log, &signals);
  }
  return 2;
}
