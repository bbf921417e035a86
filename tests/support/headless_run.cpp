#include "tests/support/headless_run.hpp"

#include <gtest/gtest.h>

#include <csignal>

namespace curtain::testing {

std::vector<std::string> headless_run_args(const std::string& osc_ports, const std::string& state,
                                           const std::vector<std::string>& end, const std::vector<std::string>& sets,
                                           const std::string& record) {
  std::vector<std::string> argv = {curtain_bin(), "run", "--headless"};
  argv.insert(argv.end(), end.begin(), end.end());
  const std::vector<std::string> common = {"--state-out", state,
                                           "--set",       "osc.ports=" + osc_ports,
                                           "--set",       "log.status_s=0",
                                           "--set",       "osc.synapse_keepalive=\"\""};
  argv.insert(argv.end(), common.begin(), common.end());
  for (const std::string& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  if (!record.empty()) {
    argv.push_back("--record");
    argv.push_back(record);
  }
  return argv;
}

std::string port_list(int port) { return "[" + std::to_string(port) + "]"; }

std::string shell_command(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& word : argv) {
    if (!line.empty()) line += ' ';
    line += '\'';
    for (const char c : word) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

std::unique_ptr<Background> start_headless(const std::vector<std::string>& argv) {
  auto p = std::make_unique<Background>(argv);
  EXPECT_TRUE(p->wait_for_stderr("curtain running: ")) << "curtain did not start";
  return p;
}

namespace {

Json state_of(const ProcessResult& r, const std::string& state, ProcessResult* result) {
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (result) *result = r;
  return Json::parse(read_file(state));
}

}  // namespace

Json state_at_end(Background& curtain, const std::string& state, ProcessResult* result,
                  std::chrono::milliseconds within) {
  return state_of(curtain.wait(within), state, result);
}

Json state_after_sigterm(Background& curtain, const std::string& state, ProcessResult* result,
                         std::chrono::milliseconds within) {
  return state_of(curtain.stop(SIGTERM, within), state, result);
}

}  // namespace curtain::testing
