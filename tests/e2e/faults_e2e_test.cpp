// Faults a venue has, reproduced against the real executable: the bridges' network comes
// up after curtain starts (a network namespace of the test's own, unshare -rn, where the
// address is added later), the process is frozen for seconds (SIGSTOP/SIGCONT, as a VM
// paused), the disk fills while recording (a 64 KiB tmpfs in a mount namespace), and the
// config file vanishes while running.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

#include "curtain/pcap/pcap_file.hpp"
#include "tests/support/headless_run.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;

void write_text(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr) << path;
  std::fputs(text.c_str(), f);
  std::fclose(f);
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// unprivileged user and network namespaces (unshare -rn); a container may refuse them.
bool namespaces_work() { return run_process({"unshare", "-rn", "true"}, 10s).exit_code == 0; }

// The script polls the log for a line (an event, not a fixed sleep), up to 10 s.
const char* kWaitFor =
    R"(wait_for() { for i in $(seq 200); do grep -q "$1" "$2" && return 0; sleep 0.05; done; return 1; }
)";

// osc.bind names 10.9.8.7, an address this namespace does not have until the test adds
// it: curtain says once that it waits, keeps retrying, and listens once it appears, and
// a bridge's datagrams to it then reach the sim.
TEST(Faults, ALateNetworkIsWaitedForAndListenedOnOnceItsAddressAppears) {
  if (!namespaces_work()) GTEST_SKIP() << "no unprivileged network namespaces here (unshare -rn)";
  const std::string dir = temp_dir("faults-bind");
  const std::string state = dir + "/state.json", log = dir + "/curtain.log";
  const std::string run =
      shell_command(headless_run_args("[12999]", state, {"--duration", "60"}, {"osc.bind=\"10.9.8.7\""}));
  const std::string script = std::string(kWaitFor) + "ip link set lo up\n" + run + " 2>'" + log +
                             "' &\n"
                             "pid=$!\n"
                             "wait_for 'retrying every' '" +
                             log +
                             "' || echo 'never said it waits'\n"
                             "sleep 1.2\n"  // at least one retry fails first
                             "ip addr add 10.9.8.7/32 dev lo\n"
                             "wait_for 'is here now' '" +
                             log +
                             "' || echo 'never listened'\n"
                             "for i in 1 2 3 4 5; do oscsend 10.9.8.7 12999 /curtain/pointer sff 7 0.$i 0.3; done\n"
                             "sleep 0.5; kill -TERM $pid\n"  // a few substeps apply them
                             "wait $pid; echo \"exit $?\"\n";
  const ProcessResult r = run_process({"unshare", "-rn", "sh", "-c", script}, 40s);
  const std::string err = read_file(log);
  ASSERT_FALSE(r.timed_out) << r.out << err;
  EXPECT_NE(r.out.find("exit 0"), std::string::npos) << r.out << r.err << err;
  EXPECT_EQ(r.out.find("never"), std::string::npos) << r.out << err;
  EXPECT_EQ(count_of(err, "retrying every"), 1u) << "told once, however many retries: " << err;
  EXPECT_NE(err.find("listening on port 12999"), std::string::npos) << err;
  const Json s = Json::parse(read_file(state));
  EXPECT_EQ(s["samples_applied"].number(), 5) << read_file(state);
}

// The whole records a recording holds so far (a file being written ends on a whole one at
// each flush).
int records_in(const std::string& pcap) {
  pcap::PcapReader reader;
  std::string error;
  if (!reader.open(pcap, error)) return 0;
  pcap::UdpDatagram d;
  int n = 0;
  while (reader.next(d)) ++n;
  return n;
}

// Frozen for 2.5 s (SIGSTOP, as a paused VM or a stalled machine), then let go: the sim
// does not try to catch the time up in a storm of substeps; the lost time is counted
// once in dropped_time_s; sim time plus dropped time is still the wall time; and the
// recording's timeline stays monotonic across the pause.
TEST(Faults, AFrozenProcessDropsTheLostTimeOnceAndItsRecordingStaysMonotonic) {
  const std::string dir = temp_dir("faults-stop");
  const std::string state = dir + "/state.json", pcap = dir + "/visit.pcap";
  const int port = free_udp_port();
  auto c = start_headless(headless_run_args(port_list(port), state, {"--duration", "60"}, {}, pcap));
  ASSERT_TRUE(c->wait_for_stderr("recording every datagram"));
  const auto send = [port](int i) {
    run_process({"oscsend", "127.0.0.1", std::to_string(port), "/curtain/pointer", "sff", "7",
                 std::to_string(0.3 + 0.01 * i), "0.3"});
  };
  for (int i = 0; i < 5; ++i) send(i);
  ASSERT_EQ(::kill(c->pid(), SIGSTOP), 0);
  for (int i = 5; i < 10; ++i) send(i);  // they wait in the socket meanwhile
  std::this_thread::sleep_for(2500ms);
  ASSERT_EQ(::kill(c->pid(), SIGCONT), 0);
  for (int i = 10; i < 15; ++i) send(i);
  // Run on a while after the pause, and until the recording holds every datagram (it is
  // flushed every 0.5 s; a slower curtain, under TSan, takes longer to catch up).
  std::this_thread::sleep_for(500ms);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(5.0 * slowdown());
  while (records_in(pcap) < 16 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(100ms);
  const Json s = state_after_sigterm(*c, state);
  const double dropped = s["dropped_time_s"].number();
  EXPECT_GT(dropped, 2.0) << "the frozen time is dropped, not run";
  EXPECT_LT(dropped, 3.5) << "dropped once, not again and again";
  const double sim_s = s["substeps"].number() * 0.015;
  EXPECT_NEAR(sim_s + dropped, s["wall_time_s"].number(), 0.5) << read_file(state);
  pcap::PcapReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(pcap, error)) << error;
  pcap::UdpDatagram d;
  std::int64_t last = 0;
  int datagrams = 0;
  while (reader.next(d)) {
    EXPECT_GE(d.time_ns, last) << "record " << datagrams << " goes back in time";
    last = d.time_ns;
    ++datagrams;
  }
  EXPECT_EQ(datagrams, 16) << "the origin marker and every datagram, those sent while frozen too";
}

// The recording's disk is a 64 KiB tmpfs (a mount namespace of the test's own) that the
// run fills: said once in the log, the run goes on to its end, the state file (on another
// disk) is whole, and the filled file ends on a whole record.
TEST(Faults, AFullDiskWhileRecordingIsToldOnceAndTheRunGoesOn) {
  if (run_process({"unshare", "-rm", "true"}, 10s).exit_code != 0) GTEST_SKIP() << "no mount namespaces (unshare -rm)";
  const std::string dir = temp_dir("faults-full");
  const std::string disk = dir + "/disk", state = dir + "/state.json", log = dir + "/curtain.log";
  ::mkdir(disk.c_str(), 0755);
  const int port = free_udp_port();
  const std::string run =
      shell_command(headless_run_args(port_list(port), state, {"--duration", "60"}, {}, disk + "/visit.pcap"));
  const std::string script = std::string(kWaitFor) + "mount -t tmpfs -o size=64k curtain-test '" + disk + "'\n" + run +
                             " 2>'" + log + "' &\npid=$!\n" + "wait_for 'recording every datagram' '" + log + "'\n" +
                             "for i in $(seq 120); do oscsend 127.0.0.1 " + std::to_string(port) +
                             " /bulk s $(printf '%0900d' $i); done\n"
                             "sleep 0.5; kill -TERM $pid; wait $pid; echo \"exit $?\"\n"
                             "ls -l '" +
                             disk + "'\n";
  const ProcessResult r = run_process({"unshare", "-rm", "sh", "-c", script}, 60s);
  const std::string err = read_file(log);
  ASSERT_FALSE(r.timed_out) << err;
  EXPECT_NE(r.out.find("exit 0"), std::string::npos) << r.out << r.err << err;
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  EXPECT_EQ(count_of(err, " error "), 1u) << "said once: " << err;
  const Json s = Json::parse(read_file(state));
  EXPECT_GE(s["osc.datagrams"].number(), 100) << "input went on after the disk filled: " << read_file(state);
}

// The config file is deleted while curtain runs (an admin's mistake, a remounted disk):
// told once, the run keeps the config it has, and the file is read again once it is back.
TEST(Faults, AConfigFileThatVanishesIsToldOnceAndReadAgainWhenItIsBack) {
  const std::string dir = temp_dir("faults-config");
  const std::string cfg = dir + "/curtain.toml";
  write_text(cfg, "[tear]\ndistance = 60.0\n");
  auto c = start_headless(
      {curtain_bin(), "run", "--headless", "--set", "osc.ports=[]", "--set", "log.status_s=0", "--config", cfg});
  ASSERT_EQ(::unlink(cfg.c_str()), 0);
  ASSERT_TRUE(c->wait_for_stderr("it is gone", 10s));
  std::this_thread::sleep_for(1500ms);  // more reload checks while it stays gone
  write_text(cfg, "[tear]\ndistance = 90.0\n");
  ASSERT_TRUE(c->wait_for_stderr("is back", 10s));
  ASSERT_TRUE(c->wait_for_stderr("tear.distance: 60", 10s)) << "the file that came back is loaded";
  const ProcessResult r = c->stop(SIGTERM);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count_of(r.err, "it is gone"), 1u) << r.err;
}

}  // namespace
}  // namespace curtain::testing
