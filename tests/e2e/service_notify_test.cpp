// curtain run as systemd's Type=notify service sees it: the test is the service manager,
// listening on the datagram socket NOTIFY_SOCKET names, with WATCHDOG_USEC set as systemd
// sets it for WatchdogSec=. READY=1 comes once curtain runs, WATCHDOG=1 while its main
// loop advances, none once the loop hangs (the CURTAIN_TEST_HANG_AFTER_S hook), and
// STOPPING=1 on SIGTERM.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <string>
#include <vector>

#include "tests/support/notify_socket.hpp"
#include "tests/support/process.hpp"

namespace curtain::testing {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// WatchdogSec=1 s: curtain pings every half of it, 500 ms.
constexpr const char* kWatchdogUsec = "WATCHDOG_USEC=1000000";

std::vector<std::string> curtain_run(const NotifySocket& socket, const std::string& hang_after_s) {
  std::vector<std::string> argv = {"env", "NOTIFY_SOCKET=" + socket.path(), kWatchdogUsec};
  if (!hang_after_s.empty()) argv.push_back("CURTAIN_TEST_HANG_AFTER_S=" + hang_after_s);
  argv.insert(argv.end(), {curtain_bin(), "run", "--headless", "--set", "osc.ports=[]"});
  return argv;
}

TEST(ServiceNotify, ReadyOnceRunningThenWatchdogPingsWhileTheLoopAdvancesAndStoppingOnSigterm) {
  NotifySocket socket;
  ASSERT_TRUE(socket.bound()) << socket.path();
  Background run(curtain_run(socket, ""));
  std::vector<std::string> seen;
  ASSERT_TRUE(socket.wait_for("READY=1", milliseconds(20000), seen)) << joined(seen);
  int pings = 0;
  const auto end = Clock::now() + milliseconds(2600);
  while (Clock::now() < end) {
    const std::string m = socket.receive(milliseconds(100));
    if (m == "WATCHDOG=1") ++pings;
  }
  // 500 ms apart for 2.6 s: 5, give or take a loaded CI machine.
  EXPECT_GE(pings, 3) << "the watchdog must be pinged every half of WatchdogSec";
  EXPECT_LE(pings, 7) << "pinged far more often than needed";
  const ProcessResult r = run.stop(SIGTERM);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  seen.clear();
  EXPECT_TRUE(socket.wait_for("STOPPING=1", milliseconds(2000), seen)) << joined(seen);
}

TEST(ServiceNotify, AHungMainLoopStopsPingingTheWatchdog) {
  NotifySocket socket;
  ASSERT_TRUE(socket.bound()) << socket.path();
  Background run(curtain_run(socket, "1.5"));
  std::vector<std::string> seen;
  ASSERT_TRUE(socket.wait_for("READY=1", milliseconds(20000), seen)) << joined(seen);
  ASSERT_TRUE(run.wait_for_stderr("the main loop stops advancing", milliseconds(20000)));
  // The pings from before the hang were sent before that line was written: read them off.
  int pings_before = 0;
  for (const std::string& m : socket.take_waiting()) pings_before += m == "WATCHDOG=1" ? 1 : 0;
  EXPECT_GE(pings_before, 1) << "it pinged while the loop ran";
  // Hung: three whole watchdog periods with no WATCHDOG=1, where systemd would have
  // killed it after one.
  std::vector<std::string> after_hang;
  const auto end = Clock::now() + milliseconds(3000);
  while (Clock::now() < end) {
    const std::string m = socket.receive(milliseconds(100));
    if (!m.empty()) after_hang.push_back(m);
  }
  EXPECT_EQ(joined(after_hang).find("WATCHDOG=1"), std::string::npos) << joined(after_hang);
  const ProcessResult r = run.stop(SIGTERM);
  EXPECT_FALSE(r.timed_out);
}

// Waiting for a display that is not there (render.window = "required"): not ready, the
// start extended for the wait, the watchdog pinged by the wait itself (systemd must not
// kill a curtain that waits as told), then exit 1 for systemd to start it again.
TEST(ServiceNotify, WaitingForTheDisplayExtendsTheStartAndKeepsTheWatchdogFed) {
  NotifySocket socket;
  ASSERT_TRUE(socket.bound()) << socket.path();
  Background run({"env", "-u", "DISPLAY", "-u", "WAYLAND_DISPLAY", "-u", "SDL_VIDEODRIVER",
                  "NOTIFY_SOCKET=" + socket.path(), kWatchdogUsec, curtain_bin(), "run", "--set", "osc.ports=[]",
                  "--set", "render.window=\"required\"", "--set", "render.display_wait_s=2"});
  ASSERT_TRUE(run.wait_for_stderr("exiting 1 after waiting", milliseconds(20000)));
  const std::vector<std::string> seen = socket.take_waiting();  // all sent before that line was written
  const ProcessResult r = run.wait(std::chrono::seconds(20));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string all = joined(seen);
  EXPECT_EQ(all.find("READY=1"), std::string::npos) << "no window, so never ready: " << all;
  EXPECT_NE(all.find("EXTEND_TIMEOUT_USEC=12000000"), std::string::npos) << "the wait plus 10 s: " << all;
  EXPECT_NE(all.find("STATUS=waiting for the display"), std::string::npos) << all;
  int pings = 0;
  for (const auto& m : seen) pings += m == "WATCHDOG=1" ? 1 : 0;
  EXPECT_GE(pings, 2) << "fed while it waits 2 s: " << all;
}

// What systemctl status shows: READY=1 with how it runs, each status line as STATUS=, and
// STOPPING=1 with "shutting down"; without WATCHDOG_USEC there is no watchdog to ping.
TEST(ServiceNotify, ReadyStatusAndStoppingSayWhatItDoesAndNoWatchdogMeansNoPings) {
  NotifySocket socket;
  ASSERT_TRUE(socket.bound()) << socket.path();
  Background run({"env", "-u", "WATCHDOG_USEC", "NOTIFY_SOCKET=" + socket.path(), curtain_bin(), "run", "--headless",
                  "--set", "osc.ports=[]", "--set", "log.status_s=0.2"});
  std::vector<std::string> seen;
  ASSERT_TRUE(socket.wait_for("READY=1", milliseconds(20000), seen)) << joined(seen);
  EXPECT_EQ(seen.back(), "READY=1\nSTATUS=running headless");
  ASSERT_TRUE(socket.wait_for("STATUS=status: sim ", milliseconds(5000), seen)) << joined(seen);
  EXPECT_EQ(seen.back().rfind("STATUS=status: sim ", 0), 0u) << seen.back();
  EXPECT_NE(seen.back().find(" active sources, 0/9096 links torn, 0 resets, dropped "), std::string::npos)
      << seen.back();
  const ProcessResult r = run.stop(SIGTERM);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(socket.wait_for("STOPPING=1", milliseconds(2000), seen)) << joined(seen);
  EXPECT_EQ(seen.back(), "STOPPING=1\nSTATUS=shutting down");
  for (const std::string& m : socket.take_waiting()) seen.push_back(m);
  int readies = 0;
  for (const std::string& m : seen) {
    EXPECT_NE(m, "WATCHDOG=1") << joined(seen);
    readies += m.rfind("READY=1", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(readies, 1) << "ready once: " << joined(seen);
}

// Outside systemd (no NOTIFY_SOCKET) nothing is sent and nothing changes: the checkout's
// `curtain run` as before.
TEST(ServiceNotify, WithoutNotifySocketTheRunIsAsBefore) {
  const ProcessResult r = run_process({"env", "-u", "NOTIFY_SOCKET", kWatchdogUsec, curtain_bin(), "run", "--headless",
                                       "--set", "osc.ports=[]", "--stop-at", "0.5"},
                                      std::chrono::seconds(30));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace curtain::testing
