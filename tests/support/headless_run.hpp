#pragma once
// How the end-to-end tests start `curtain run --headless` and end it: one way to build
// its command line, to wait until its sockets are bound, and to read the state file it
// writes on the way out, whether it ends by itself (--stop-at, --duration) or by SIGTERM.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "tests/support/json.hpp"
#include "tests/support/process.hpp"

namespace curtain::testing {

// `curtain run --headless END... --state-out STATE --set osc.ports=PORTS`, no status lines
// and no Synapse keep-alive (a test sends what it means to), then each of `sets` as
// --set (a later --set of the same key wins), then --record RECORD when given. `end` is
// how the run ends by itself, e.g. {"--stop-at", "3"} or {"--duration", "4"} ({} for
// SIGTERM), with any other option that goes before the --set values ({"--config", file}).
std::vector<std::string> headless_run_args(const std::string& osc_ports, const std::string& state,
                                           const std::vector<std::string>& end, const std::vector<std::string>& sets,
                                           const std::string& record = "");
// "[port]" for osc.ports.
std::string port_list(int port);
// `argv` as one line of sh, each word single-quoted: for a script that starts curtain in
// a namespace of its own (unshare), with the same command line.
std::string shell_command(const std::vector<std::string>& argv);

// Starts it and waits until it says "curtain running: " (its sockets are bound by then:
// an event, not a fixed sleep, so a loaded machine or a sanitizer build only makes it later).
std::unique_ptr<Background> start_headless(const std::vector<std::string>& argv);

// Waits for the run to end by itself, expects exit 0, and returns its state file. The
// process's result (its log on stderr) goes to `result` when given.
Json state_at_end(Background& curtain, const std::string& state, ProcessResult* result = nullptr,
                  std::chrono::milliseconds within = std::chrono::seconds(60));
// The same, ending it with SIGTERM first.
Json state_after_sigterm(Background& curtain, const std::string& state, ProcessResult* result = nullptr,
                         std::chrono::milliseconds within = std::chrono::seconds(60));

}  // namespace curtain::testing
