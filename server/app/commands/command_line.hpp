// The command line: every subcommand and option of `curtain`, in one place. Each command's
// own file holds its options struct and run function (run_command.hpp and the others);
// command_line.cpp puts them on the command line with CLI11, the only file that includes
// CLI11 (its header alone takes seconds to compile). `run` is the default subcommand.
// Exit codes: 0 ok, 2 bad usage / config / input file, 1 runtime failure.
#pragma once

namespace curtain::app {

// Parses argv, runs the command it names and returns the exit code. `version_text` is
// what --version prints.
int run_command_line(int argc, char** argv, const char* version_text);

}  // namespace curtain::app
