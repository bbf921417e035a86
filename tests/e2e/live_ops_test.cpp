// Running an installation: hot reload of the config file, events out to a sound patch
// (liblo's oscdump as the receiver), periodic status lines.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <regex>
#include <thread>

#include "tests/support/headless_run.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;

std::string unique(const std::string& name) { return unique_path("gallery", name); }

void write(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".new";
  std::ofstream(tmp) << text;
  std::rename(tmp.c_str(), path.c_str());  // as an editor saves: the file is replaced whole
}

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

TEST(HotReload, AValidChangeAppliesAndAnInvalidOneIsRejected) {
  const std::string cfg = unique("reload.toml"), state = unique("reload.json");
  const int port = free_udp_port();
  write(cfg, "[cloth]\ncolumns = 30\n[osc]\nports = [" + std::to_string(port) + "]\nsynapse_keepalive = \"\"\n");
  // The config file says everything (its reload is the test): no --set to pin a key.
  auto c =
      start_headless({curtain_bin(), "run", "--headless", "--config", cfg, "--duration", "5", "--state-out", state});
  std::this_thread::sleep_for(1500ms);
  write(cfg, "[cloth]\ncolumns = 40  # a wider curtain\n[osc]\nports = [" + std::to_string(port) +
                 "]\nsynapse_keepalive = \"\"\n[pointer]\nforce_scale = 0.5\n");
  std::this_thread::sleep_for(1600ms);
  write(cfg, "[cloth]\ncolumns = 1\n");  // out of range
  ProcessResult r;
  const Json s = state_at_end(*c, state, &r, 30s);
  EXPECT_NE(r.err.find("reloaded"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cloth rebuilt (reload of " + cfg + ": the grid changed)"), std::string::npos) << r.err;
  // Each changed key, old → new, and nothing that did not change.
  EXPECT_NE(r.err.find("reload of " + cfg + ": cloth.columns: 30 -> 40"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("reload of " + cfg + ": pointer.force_scale: 1.0 -> 0.5"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(": cloth.rows: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is invalid; keeping the running config"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cloth.columns: 1 is out of range"), std::string::npos) << r.err;
  EXPECT_EQ(s["particles"].number(), 40 * 57);
}

// Waits until `ready(text of path)` holds; every step below waits for the event it needs
// rather than sleeping a fixed time, so a loaded machine only makes the test slower.
template <class Ready>
bool wait_for_file(const std::string& path, Ready ready, std::chrono::milliseconds timeout = 20s) {
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < give_up) {
    if (ready(read_file(path))) return true;
    std::this_thread::sleep_for(20ms);
  }
  return ready(read_file(path));
}

std::size_t tear_sum(const std::string& text) {
  std::size_t torn = 0;
  for (std::size_t at = text.find("/curtain/tear iff "); at != std::string::npos;
       at = text.find("/curtain/tear iff ", at + 1)) {
    torn += std::stoul(text.substr(at + 18));
  }
  return torn;
}

TEST(Events, TearsPointersAndResetsReachOscdump) {
  const int dump_port = free_udp_port(), port = free_udp_port();
  const std::string dump_out = unique("events.txt"), state = unique("events.json");
  Background dump({"sh", "-c", "exec oscdump -L " + std::to_string(dump_port) + " > " + dump_out});
  // oscdump is listening once a probe shows up in its output.
  ASSERT_TRUE(wait_for_file(dump_out, [&](const std::string& text) {
    if (text.find("/probe") != std::string::npos) return true;
    run_process({"oscsend", "127.0.0.1", std::to_string(dump_port), "/probe"});
    return false;
  }));
  auto c = start_headless(
      headless_run_args(port_list(port), state, {},
                        {"events.targets=[\"127.0.0.1:" + std::to_string(dump_port) + "\"]", "pointer.timeout_ms=300",
                         // 30 px, not 50: under load the bridge's samples come in bursts, the
                         // filter lags, and the sweep may tear nothing at 50 (seen once in a
                         // loaded CI run).
                         "tear.distance=30"}));
  const ProcessResult b =
      run_process({"/usr/bin/python3", std::string(CURTAIN_SOURCE_DIR) + "/tools/synthetic_bridge.py", "--dialect",
                   "osceleton", "--port", std::to_string(port), "--duration", "1.5", "--speed", "3"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // The hands time out: as many leave events as enter events. A loaded machine may stall
  // the bridge past the timeout, which is a leave and a new enter, so count pairs.
  EXPECT_TRUE(wait_for_file(dump_out, [](const std::string& text) {
    const std::size_t enters = count(text, "/curtain/pointer/enter ss");
    return enters >= 2 && count(text, "/curtain/pointer/leave ss") == enters;
  })) << read_file(dump_out);
  EXPECT_EQ(run_process({"oscsend", "127.0.0.1", std::to_string(port), "/curtain/reset"}).exit_code, 0);
  EXPECT_TRUE(wait_for_file(dump_out, [](const std::string& text) { return count(text, "/curtain/reset") == 1; }));
  const Json s = state_after_sigterm(*c, state, nullptr, 30s);
  // The tear events add up to the tears, once oscdump has written the last of them.
  EXPECT_TRUE(wait_for_file(
      dump_out,
      [&](const std::string& text) { return static_cast<double>(tear_sum(text)) == s["tears_total"].number(); }, 5s))
      << "tears_total " << s["tears_total"].number() << ", events\n"
      << read_file(dump_out);
  dump.stop(SIGTERM);
  const std::string text = read_file(dump_out);
  EXPECT_GE(count(text, "/curtain/pointer/enter ss"), 2u) << text;
  EXPECT_EQ(count(text, "/curtain/pointer/enter ss"), count(text, "/curtain/pointer/leave ss")) << text;
  EXPECT_NE(text.find("\"osceleton\""), std::string::npos);
  EXPECT_GE(count(text, "/curtain/tear iff"), 1u);
  EXPECT_EQ(count(text, "/curtain/reset"), 1u);
}

TEST(StatusLog, OneLineEveryStatusInterval) {
  const ProcessResult r = run_process(
      {curtain_bin(), "run", "--headless", "--duration", "2.2", "--set", "osc.ports=[]", "--set", "log.status_s=0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(count(r.err, " status: sim "), 3u) << r.err;
  EXPECT_LE(count(r.err, " status: sim "), 5u) << r.err;
}

// Each status line says, in this order and these units, the sim time, the frame rate, the
// sources, the torn links of all of them, the resets and the time dropped; log.status_s = 0
// writes none.
TEST(StatusLog, TheLineSaysTheSimTimeSourcesTornLinksResetsAndDroppedTimeAndZeroMeansNone) {
  ProcessResult r = run_process(
      {curtain_bin(), "run", "--headless", "--duration", "0.7", "--set", "osc.ports=[]", "--set", "log.status_s=0.25"},
      30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::regex line(
      R"(info  curtain: status: sim [0-9]+\.[0-9] s, [0-9]+ fps, 0 active sources, 0/9096 links torn, 0 resets, )"
      R"(dropped [0-9]+\.[0-9]{3} s(, asleep)?\n)");
  const auto lines = std::distance(std::sregex_iterator(r.err.begin(), r.err.end(), line), std::sregex_iterator());
  EXPECT_GE(lines, 2) << r.err;
  EXPECT_EQ(static_cast<std::size_t>(lines), count(r.err, " status: sim ")) << r.err;
  r = run_process(
      {curtain_bin(), "run", "--headless", "--duration", "0.3", "--set", "osc.ports=[]", "--set", "log.status_s=0"},
      30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count(r.err, " status: sim "), 0u) << r.err;
}

}  // namespace
}  // namespace curtain::testing
