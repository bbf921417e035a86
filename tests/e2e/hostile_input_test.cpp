// A hostile neighbour on the LAN, end to end (docs/security.md, What is defended): the
// real curtain executable, real UDP sockets on loopback, real capture files. Each input
// here could crash, hang or silently disable a server that trusted it; each test shows it
// is counted and dropped while the server goes on answering.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstring>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "curtain/pcap/pcap_file.hpp"
#include "tests/support/headless_run.hpp"
#include "tests/support/json.hpp"
#include "tests/support/process.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;
using Arg = std::variant<std::int32_t, float, std::string>;

void put_string(Bytes& out, const std::string& s) {
  out.insert(out.end(), s.begin(), s.end());
  out.insert(out.end(), 4 - s.size() % 4, 0);
}

void put_be32(Bytes& out, std::uint32_t v) {
  for (int i = 3; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// An OSC message built here byte by byte (the point is to send what no client would).
Bytes message(const std::string& address, const std::vector<Arg>& args = {}) {
  Bytes out;
  put_string(out, address);
  std::string tags = ",";
  for (const Arg& a : args)
    tags += std::holds_alternative<std::int32_t>(a) ? 'i' : std::holds_alternative<float>(a) ? 'f' : 's';
  put_string(out, tags);
  for (const Arg& a : args) {
    if (auto i = std::get_if<std::int32_t>(&a)) put_be32(out, static_cast<std::uint32_t>(*i));
    if (auto f = std::get_if<float>(&a)) {
      std::uint32_t bits = 0;
      std::memcpy(&bits, f, sizeof bits);
      put_be32(out, bits);
    }
    if (auto s = std::get_if<std::string>(&a)) put_string(out, *s);
  }
  return out;
}

// A plain UDP socket on 127.0.0.1 (an ephemeral port unless one is given).
class UdpSocket {
 public:
  explicit UdpSocket(int port = 0) : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    const int big = 8 << 20;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
  }
  ~UdpSocket() { close(fd_); }
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  int port() const {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    return ntohs(a.sin_port);
  }
  // Datagrams sent so far (the kernel took them; whether they arrive is another matter).
  int sent() const { return sent_; }
  bool send_to(int port, const Bytes& bytes) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    const bool ok = sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a) ==
                    static_cast<ssize_t>(bytes.size());
    sent_ += ok ? 1 : 0;
    return ok;
  }
  // One datagram, or nothing within `timeout`.
  std::optional<Bytes> receive(std::chrono::milliseconds timeout) const {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return std::nullopt;
    Bytes b(65536);
    const ssize_t n = recv(fd_, b.data(), b.size(), 0);
    if (n < 0) return std::nullopt;
    b.resize(static_cast<std::size_t>(n));
    return b;
  }
  // Datagrams arriving until none has for `quiet` (at most 100,000, so a sender that
  // never stops cannot hang the test).
  std::vector<Bytes> drain(std::chrono::milliseconds quiet) const {
    std::vector<Bytes> out;
    while (out.size() < 100000) {
      auto b = receive(quiet);
      if (!b) break;
      out.push_back(std::move(*b));
    }
    return out;
  }

 private:
  int fd_;
  int sent_ = 0;
};

std::string unique(const std::string& name) { return unique_path("hostile", name); }

std::vector<std::string> run_args(int port, const std::string& state, double duration_s,
                                  const std::vector<std::string>& sets) {
  return headless_run_args(port_list(port), state, {"--duration", std::to_string(duration_s)}, sets);
}

// Asks for the status until curtain answers: the server is up (or still up).
bool answers_status(UdpSocket& s, int port, std::chrono::milliseconds within = 20s) {
  const auto give_up = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < give_up) {
    s.send_to(port, message("/curtain/status"));
    if (auto reply = s.receive(200ms)) return true;
  }
  return false;
}

// The state curtain puts in its status reply (the reply's last argument), or nothing if
// no reply came within `within`.
std::optional<Json> status_state(UdpSocket& s, int port, std::chrono::milliseconds within = 1s) {
  s.send_to(port, message("/curtain/status"));
  const auto reply = s.receive(within);
  if (!reply) return std::nullopt;
  // Walk the OSC message: address, type tags, then the arguments before the string (each
  // four bytes: the floats' bytes may hold anything, a '{' too).
  const std::string bytes(reply->begin(), reply->end());
  auto padded_end = [&](std::size_t at) { return (bytes.find('\0', at) / 4 + 1) * 4; };
  const std::size_t tags_at = padded_end(0);
  if (tags_at >= bytes.size()) return std::nullopt;
  const std::string tags = bytes.substr(tags_at, bytes.find('\0', tags_at) - tags_at);
  std::size_t at = padded_end(tags_at);
  for (std::size_t i = 1; i < tags.size() && tags[i] != 's'; ++i) at += 4;
  if (tags.find('s') == std::string::npos || at >= bytes.size()) return std::nullopt;
  return Json::parse(bytes.substr(at, bytes.find('\0', at) - at));
}

// Asks for the status until `done` holds for the state it carries (or `within` passes),
// then stops curtain with SIGTERM and returns the state file it wrote on the way out.
// Waiting on what curtain reports, not on a fixed --duration, keeps a slow build (TSan on
// a loaded machine) from ending the run before the datagrams are in.
template <typename Done>
Json stop_when(Background& curtain, UdpSocket& s, int port, const std::string& state, Done done,
               std::chrono::milliseconds within = 30s) {
  const auto give_up = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < give_up) {
    s.drain(0ms);
    if (auto j = status_state(s, port); j && done(*j)) break;
    std::this_thread::sleep_for(50ms);
  }
  const std::string sockets = udp_port_report({port});
  ProcessResult r;
  Json j = state_after_sigterm(curtain, state, &r, 60s);
  // What a failure needs to be understood: whether the kernel dropped anything, and the log.
  EXPECT_EQ(j["osc.kernel_dropped"].number(), 0) << sockets << r.err;
  return j;
}

// ---- Live datagrams -------------------------------------------------------------------

TEST(HostileDatagrams, TheSixteenBytesThatKilledTheServerAreCountedAndItAnswersOn) {
  const int port = free_udp_port();
  const std::string state = unique("killer.json");
  // input.allow excludes the sender: the crash happened before that check, in parsing.
  auto curtain = start_headless(run_args(port, state, 600.0, {"input.allow=[\"10.9.9.9\"]"}));
  UdpSocket s;
  ASSERT_TRUE(answers_status(s, port)) << "curtain never answered";
  const Bytes killer = {'/', 'a', 0, 'X', ',', 'i', 0, 0, ',', 'b', 'b', 0, 0, 0, 0, 0x40};
  const Bytes gigabyte_blob = {'/', 'a', 0, 'X', ',', 'i', 0, 0, ',', 'b', 'b', 0, 0x40, 0, 0, 0};
  // In rounds, each ended by a status round trip: the server answers between them, and
  // no round can overflow the socket's buffer however slowly curtain reads.
  for (int round = 0; round < 10; ++round) {
    for (int i = 0; i < 10; ++i) {
      ASSERT_TRUE(s.send_to(port, killer));
      ASSERT_TRUE(s.send_to(port, gigabyte_blob));
    }
    ASSERT_TRUE(answers_status(s, port, 10s)) << "the server stopped answering after round " << round;
  }
  const Json j =
      stop_when(*curtain, s, port, state, [](const Json& now) { return now["osc.malformed"].number() >= 200; });
  EXPECT_EQ(j["osc.malformed"].number(), 200);
}

TEST(HostileDatagrams, OneForgedHugeSampleDoesNotSilenceAStreamingHand) {
  const int port = free_udp_port();
  const std::string state = unique("forged.json");
  auto curtain = start_headless(run_args(port, state, 600.0, {"sim.gravity_enabled=false"}));
  UdpSocket s;
  ASSERT_TRUE(answers_status(s, port)) << "curtain never answered";
  // A real hand streaming at 30 Hz with one forged sample (x = 1e38) in the middle.
  for (int i = 0; i < 60; ++i) {
    const float x = i == 20 ? 1e38f : 200.0f + 4.0f * static_cast<float>(i);
    ASSERT_TRUE(s.send_to(port, message("/righthand_pos_screen", {x, 240.0f, 1500.0f})));
    std::this_thread::sleep_for(33ms);
  }
  const Json j = stop_when(*curtain, s, port, state, [](const Json& now) {
    return now["samples_applied"].number() + now["samples_rejected"].number() >= 59;
  });
  EXPECT_EQ(j["osc.out_of_range"].number(), 1);
  EXPECT_EQ(j["osc.invalid_coordinates"].number(), 0);
  EXPECT_EQ(j["samples_rejected"].number(), 0) << "real samples after the forged one were rejected";
  EXPECT_EQ(j["samples_applied"].number(), 59);
  EXPECT_EQ(j["sources.appearances"].number(), 1) << "the hand never dropped out";
  EXPECT_GT(j["mean_displacement"].number(), 0.0) << "the hand moved the cloth (gravity is off)";
}

TEST(HostileDatagrams, AFloodOfLongTuioAliveListsLeavesStatusAnsweredAndEveryDatagramAccounted) {
  const int port = free_udp_port();
  const std::string state = unique("alive.json");
  // Stopped by SIGTERM below, not by --duration: a slow build (TSan) must not end the run
  // before the last status request.
  auto curtain = start_headless(run_args(port, state, 120.0, {}));  // the port is bound by then
  UdpSocket s, status;
  std::vector<Arg> alive = {std::string("alive")};
  for (int id = 0; id < 1023; ++id) alive.emplace_back(id);
  const Bytes flood = message("/tuio/2Dcur", alive);
  int answered = 0, asked = 0;
  const auto end = std::chrono::steady_clock::now() + 1500ms;
  while (std::chrono::steady_clock::now() < end) {
    for (int i = 0; i < 200; ++i) s.send_to(port, flood);
    ++asked;
    status.send_to(port, message("/curtain/status"));
    answered += status.receive(100ms) ? 1 : 0;
  }
  // A reply that a loaded machine (or the tsan build) sends after the 100 ms still
  // counts: the claim is that requests are not lost in the flood, not how fast.
  while (answered < asked && status.receive(2s)) ++answered;
  ASSERT_TRUE(answers_status(status, port, 5s));  // also makes curtain read its drop count
  const std::string sockets = udp_port_report({port});
  ProcessResult r;
  const Json j = state_after_sigterm(*curtain, state, &r, 60s);
  const std::string& err = r.err;
  EXPECT_GE(answered, asked / 2) << "status went unanswered during the flood";
  // What the kernel dropped is counted, so nothing goes missing unseen.
  EXPECT_EQ(j["osc.datagrams"].number() + j["osc.kernel_dropped"].number(), s.sent() + status.sent()) << sockets << err;
}

// A stopped server cannot read; the kernel drops what does not fit its buffer. Those
// drops must show in the state file.
TEST(HostileDatagrams, DatagramsTheKernelDroppedAreCounted) {
  const int port = free_udp_port();
  const std::string state = unique("dropped.json");
  auto curtain = start_headless(run_args(port, state, 4.0, {"osc.receive_buffer=65536"}));  // the port is bound by then
  UdpSocket s;
  ASSERT_EQ(kill(curtain->pid(), SIGSTOP), 0);
  const Bytes datagram = message("/curtain/pointer", {std::string("p"), 0.5f, 0.5f});
  constexpr int kSent = 3000;
  for (int i = 0; i < kSent; ++i) s.send_to(port, datagram);
  ASSERT_EQ(kill(curtain->pid(), SIGCONT), 0);
  ASSERT_TRUE(answers_status(s, port, 10s));
  const Json j = state_at_end(*curtain, state);
  EXPECT_GT(j["osc.kernel_dropped"].number(), 0);
  EXPECT_LT(j["osc.kernel_dropped"].number(), kSent);
  // Exactly accounted: every datagram sent was decoded or counted as dropped by the kernel.
  EXPECT_EQ(j["osc.datagrams"].number() + j["osc.kernel_dropped"].number(), s.sent());
}

// ---- Amplification --------------------------------------------------------------------

TEST(Amplification, StatusRepliesAreRateLimitedAndTheRestCounted) {
  const int port = free_udp_port();
  const std::string state = unique("replies.json");
  auto curtain = start_headless(run_args(port, state, 3.0, {"control.max_replies_per_s=10"}));
  UdpSocket s;
  std::this_thread::sleep_for(1100ms);  // the bucket refills
  s.drain(100ms);
  for (int i = 0; i < 200; ++i) s.send_to(port, message("/curtain/status"));
  const std::size_t replies = s.drain(500ms).size();
  const Json j = state_at_end(*curtain, state);
  EXPECT_GE(replies, 5u);
  EXPECT_LE(replies, 20u) << "a 20-byte request must not buy more than the rate's worth of 1.2 kB replies";
  EXPECT_GE(j["control.replies_dropped"].number(), 180);
  EXPECT_EQ(j["control.replies"].number() + j["control.replies_dropped"].number(), j["osc.control"].number());
}

// A port the request names changes where its reply goes (the request's own host), not how
// many go out nor who may ask: the same rate limit, and nothing for a sender outside
// control.allow.
TEST(Amplification, RepliesAtANamedPortAreRateLimitedLikeEveryReply) {
  const int port = free_udp_port();
  const std::string state = unique("named-replies.json");
  auto curtain = start_headless(run_args(port, state, 3.0, {"control.max_replies_per_s=10"}));
  UdpSocket s, listener;
  std::this_thread::sleep_for(1100ms);  // the bucket refills
  const Bytes request = message("/curtain/status", {static_cast<std::int32_t>(listener.port())});
  for (int i = 0; i < 200; ++i) s.send_to(port, request);
  const std::size_t replies = listener.drain(500ms).size();
  EXPECT_EQ(s.drain(0ms).size(), 0u) << "a reply went to the request's source port, not the one it named";
  const Json j = state_at_end(*curtain, state);
  EXPECT_GE(replies, 5u);
  EXPECT_LE(replies, 20u) << "naming a port must not buy more replies than the rate";
  EXPECT_GE(j["control.replies_dropped"].number(), 180);
  EXPECT_EQ(j["control.replies"].number(), static_cast<double>(replies));
}

TEST(Amplification, ASenderOutsideControlAllowGetsNoReplyAtTheNamedPort) {
  const int port = free_udp_port();
  const std::string state = unique("named-rejected.json");
  auto curtain = start_headless(run_args(port, state, 2.0, {"control.allow=[\"10.1.2.3\"]"}));
  UdpSocket s, listener;
  const Bytes request = message("/curtain/status", {static_cast<std::int32_t>(listener.port())});
  for (int i = 0; i < 3; ++i) s.send_to(port, request);
  EXPECT_EQ(listener.drain(300ms).size(), 0u);
  const Json j = state_at_end(*curtain, state);
  EXPECT_EQ(j["osc.rejected"].number(), 3);
  EXPECT_EQ(j["control.replies"].number(), 0);
}

TEST(Amplification, ForgedSourcesCannotFloodTheEventTargets) {
  const int port = free_udp_port();
  UdpSocket target;
  const std::string state = unique("events.json");
  auto curtain = start_headless(run_args(port, state, 600.0,
                                         {"events.targets=[\"127.0.0.1:" + std::to_string(target.port()) + "\"]",
                                          "events.max_per_s=50", "tear.enabled=false", "input.max_sources=4096"}));
  UdpSocket s;
  ASSERT_TRUE(answers_status(s, port)) << "curtain never answered";
  target.drain(200ms);
  for (int i = 0; i < 1000; ++i)
    s.send_to(port, message("/curtain/pointer", {"forged" + std::to_string(i), 0.5f, 0.5f}));
  // Until every forged source has entered and timed out (each an event sent or dropped),
  // however slowly a loaded machine gets there.
  std::size_t received = 0;
  const Json j = stop_when(*curtain, s, port, state, [&](const Json& now) {
    received += target.drain(0ms).size();
    return now["sources.seen"].number() >= 1000 && now["events.sent"].number() + now["events.dropped"].number() >= 2000;
  });
  received += target.drain(300ms).size();
  // 1,000 forged sources made 2,000 enter/leave events within about a second; at 50/s with
  // one second of burst at most ~50 + 50 per second of the run can go out (the run ends
  // once they are all counted: a few seconds even on a loaded machine).
  EXPECT_EQ(j["sources.seen"].number(), 1000);
  EXPECT_LE(received, 220u);
  EXPECT_EQ(static_cast<double>(received), j["events.sent"].number());
  EXPECT_EQ(j["events.sent"].number() + j["events.dropped"].number(), 2000);
}

// /proc/net/udp lists every UDP socket with its local address and inode; the process's
// fds name the inodes it owns.
std::vector<std::string> local_addresses_of(int pid) {
  std::vector<std::string> inodes;
  const std::string fd_dir = "/proc/" + std::to_string(pid) + "/fd";
  if (DIR* d = opendir(fd_dir.c_str())) {
    while (dirent* e = readdir(d)) {
      char target[256] = {};
      const std::string link = fd_dir + "/" + e->d_name;
      const ssize_t n = readlink(link.c_str(), target, sizeof target - 1);
      const std::string t(target, n > 0 ? static_cast<std::size_t>(n) : 0);
      if (t.rfind("socket:[", 0) == 0) inodes.push_back(t.substr(8, t.size() - 9));
    }
    closedir(d);
  }
  std::vector<std::string> addresses;
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    std::istringstream in(line);
    std::string slot, local, remote, st, queues, tr, retrnsmt, uid, timeout, inode;
    in >> slot >> local >> remote >> st >> queues >> tr >> retrnsmt >> uid >> timeout >> inode;
    if (std::find(inodes.begin(), inodes.end(), inode) != inodes.end()) addresses.push_back(local.substr(0, 8));
  }
  return addresses;
}

TEST(Amplification, EverySocketIncludingTheSenderIsBoundToLoopback) {
  const int port = free_udp_port();
  UdpSocket target;
  const std::string state = unique("bind.json");
  auto curtain =
      start_headless(run_args(port, state, 2.0,
                              {"events.targets=[\"127.0.0.1:" + std::to_string(target.port()) + "\"]",
                               "osc.synapse_keepalive=\"127.0.0.1:" + std::to_string(target.port()) + "\""}));
  // A keep-alive has arrived, so the sending socket has sent: an unbound one would now be
  // bound to 0.0.0.0 by the kernel.
  ASSERT_TRUE(target.receive(5000ms)) << "no keep-alive";
  const std::vector<std::string> addresses = local_addresses_of(curtain->pid());
  state_at_end(*curtain, state);
  ASSERT_GE(addresses.size(), 2u) << "the listener and the sending socket";
  for (const auto& a : addresses) EXPECT_EQ(a, "0100007F") << "a socket bound beyond loopback";
}

// ---- Shutdown -------------------------------------------------------------------------

// User plus system CPU time of process `pid` so far, seconds (/proc/PID/stat fields 14, 15).
double cpu_seconds(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::size_t close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  double ticks = 0.0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i >= 14) ticks += std::stod(field);
  }
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

TEST(Shutdown, SigtermCutsALongSubstepShort) {
  // One substep of this cloth takes seconds; the stop request is read between passes.
  const std::string state = unique("sigterm.json");
  auto curtain = start_headless(
      headless_run_args("[]", state, {}, {"cloth.columns=2048", "cloth.rows=2048", "sim.iterations=1000"}));
  // Inside the first substep, which takes seconds of CPU: wait until the process has
  // spent 0.3 s of CPU after "running" (progress, not a fixed sleep, so a loaded machine
  // that starves it only makes the test longer).
  const double at_start = cpu_seconds(curtain->pid());
  const auto give_up = std::chrono::steady_clock::now() + 60s;
  while (cpu_seconds(curtain->pid()) < at_start + 0.3 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(20ms);
  }
  ProcessResult r;
  const Json j = state_after_sigterm(*curtain, state, &r, 60s);
  EXPECT_EQ(j["abandoned_substeps"].number(), 1) << "the substep ran to its end before the signal was seen";
  EXPECT_TRUE(j["finite"].boolean());
  EXPECT_NE(r.err.find("signal 15"), std::string::npos);
}

// ---- Captures -------------------------------------------------------------------------

std::string session(const std::string& name) {
  return std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/" + name + ".pcap";
}

std::vector<pcap::UdpDatagram> read_all(const std::string& path) {
  pcap::PcapReader reader;
  std::string error;
  EXPECT_TRUE(reader.open(path, error)) << error;
  std::vector<pcap::UdpDatagram> out;
  pcap::UdpDatagram d;
  while (reader.next(d)) out.push_back(d);
  return out;
}

std::string write_all(const std::string& name, const std::vector<pcap::UdpDatagram>& datagrams) {
  const std::string path = unique(name);
  pcap::PcapWriter writer;
  std::string error;
  EXPECT_TRUE(writer.open(path, error)) << error;
  for (const auto& d : datagrams) writer.write(d);
  writer.close();
  return path;
}

struct Replayed {
  ProcessResult result;
  Json state;
};

Replayed replay(const std::string& file) {
  const std::string state = unique("replay.json");
  Replayed r;
  r.result = run_process({curtain_bin(), "replay", file, "--state-out", state}, 120s);
  EXPECT_EQ(r.result.exit_code, 0) << r.result.err;
  EXPECT_FALSE(r.result.timed_out);
  r.state = Json::parse(read_file(state));
  return r;
}

std::size_t count(const std::string& text, const std::string& word) {
  std::size_t n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

TEST(ReplayJumps, AFlippedSecondsBitCostsOneGapNotNinetySevenDays) {
  auto datagrams = read_all(session("armsup.tuio"));
  ASSERT_GT(datagrams.size(), 100u);
  const Replayed clean = replay(session("armsup.tuio"));
  datagrams[50].time_ns += (std::int64_t{1} << 23) * 1'000'000'000;  // bit 23 of the seconds
  const Replayed flipped = replay(write_all("flipped.pcap", datagrams));
  EXPECT_EQ(flipped.state["replay.gaps_shortened"].number(), 1);
  EXPECT_EQ(flipped.state["replay.backward_held"].number(), 1);
  EXPECT_NEAR(flipped.state["sim_time_s"].number(), clean.state["sim_time_s"].number() + 600.0, 1.0);
  EXPECT_EQ(count(flipped.result.err, "longer than replay.max_gap_s"), 1u) << "one warning:\n" << flipped.result.err;
  EXPECT_EQ(clean.state["replay.gaps_shortened"].number(), 0);
  EXPECT_EQ(count(clean.result.err, "longer than replay.max_gap_s"), 0u);
}

TEST(ReplayJumps, ACorruptOriginInCurtainsOwnMarkerCostsOneGap) {
  auto datagrams = read_all(session("armsup.tuio"));
  const Replayed clean = replay(session("armsup.tuio"));
  datagrams.insert(datagrams.begin(), pcap::make_origin_marker(0, 0x7f000001));  // 1970
  const Replayed corrupt = replay(write_all("origin.pcap", datagrams));
  EXPECT_EQ(corrupt.state["replay.gaps_shortened"].number(), 1);
  EXPECT_NEAR(corrupt.state["sim_time_s"].number(), clean.state["sim_time_s"].number() + 600.0, 1.0);
}

TEST(ReplayJumps, ALastStampFarInThePastStillReplaysTheWholeSession) {
  auto datagrams = read_all(session("armsup.tuio"));
  const Replayed clean = replay(session("armsup.tuio"));
  datagrams.back().time_ns = 1'000'000'000;  // 1970
  const Replayed odd = replay(write_all("backwards.pcap", datagrams));
  EXPECT_EQ(odd.state["replay.backward_held"].number(), 1);
  EXPECT_NEAR(odd.state["sim_time_s"].number(), clean.state["sim_time_s"].number(), 0.1)
      << "used to replay 0 s and exit 0";
  EXPECT_EQ(odd.state["osc.datagrams"].number(), clean.state["osc.datagrams"].number());
}

TEST(ReplayJumps, WhatReplaySkipsIsCountedInTheStateFile) {
  auto datagrams = read_all(session("armsup.tuio"));
  const std::size_t n = datagrams.size();
  for (std::size_t i = 0; i < n; i += 10) datagrams[i].dst_port = 9999;  // not in osc.ports
  const Replayed r = replay(write_all("ports.pcap", datagrams));
  const double skipped = static_cast<double>((n + 9) / 10);
  EXPECT_EQ(r.state["replay.skipped_other_ports"].number(), skipped);
  EXPECT_EQ(r.state["osc.datagrams"].number(), static_cast<double>(n) - skipped);
  EXPECT_EQ(r.state["replay.skipped_packets"].number(), 0);
  EXPECT_FALSE(r.state["replay.truncated"].boolean());
}

// ---- Limits: work per datagram, per setting, per second ---------------------------------

// The sanitizer builds run several times slower; a bound on "stops" must hold there too.
const double kSlowBuild = slowdown();

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::vector<std::string> with(std::vector<std::string> argv, const std::vector<std::string>& more) {
  argv.insert(argv.end(), more.begin(), more.end());
  return argv;
}

// record.rotate_mb at its 1 MB floor with record.keep = 10000, under a flood of 1.2 kB
// datagrams: a rotation used to stat and rename all 10,000 names on the network thread,
// per file, so the flood made one file after another and the server stopped answering,
// stopping, and writing its state. Now a file rotates at most once a second, the older
// files move on another thread, and a /curtain/set below the floor is refused.
TEST(Limits, AFloodIntoTheSmallestRotationWithTheLargestKeepCannotHangTheServer) {
  const int port = free_udp_port();
  const std::string state = unique("rotation.json"), dir = temp_dir("hostile-rotation");
  const std::string pcap = dir + "/flood.pcap";
  auto curtain = start_headless(with(run_args(port, state, 3.0,
                                              {"record.rotate_mb=1", "record.keep=10000",
                                               "control.max_replies_per_s=1000", "osc.receive_buffer=65536"}),
                                     {"--record", pcap}));
  const auto running = std::chrono::steady_clock::now();
  UdpSocket flood, status;
  status.send_to(port, message("/curtain/set", {std::string("record.rotate_mb"), std::string("0.001")}));
  const Bytes bulk = message("/bulk", {std::string(1200, 'b')});
  int asked = 0, answered = 0;
  while (seconds_since(running) < 2.0) {
    for (int i = 0; i < 300; ++i) flood.send_to(port, bulk);
    ++asked;
    status.send_to(port, message("/curtain/status"));
    answered += status.receive(100ms) ? 1 : 0;
  }
  while (answered < asked && status.receive(1s)) ++answered;
  const ProcessResult r = curtain->wait(60s);
  const double took = seconds_since(running);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LE(took, 3.0 + 2.0 * kSlowBuild) << "--duration 3 must end the run within about a second";
  EXPECT_GE(answered, asked / 2) << "status went unanswered during the flood";
  const Json j = Json::parse(read_file(state));
  EXPECT_GT(j["osc.datagrams"].number(), 1000);
  int files = 0;
  while (!read_file(files == 0 ? pcap : dir + "/flood." + std::to_string(files) + ".pcap").empty()) ++files;
  EXPECT_GE(files, 2) << r.err;
  EXPECT_LE(files, 5) << "at most one new file a second in a 3 s run";
  EXPECT_NE(r.err.find("record.rotate_mb: 0.001 is below the floor of 1 MB"), std::string::npos) << r.err;
}

// Kinect2OSC's /count ends the blobs above it. It used to try every index up to
// input.max_sources, each a scan of every slot: at 4096 sources 300 pairs of 36-byte
// datagrams cost 0.3 s of CPU (16 million comparisons), these 3,000 about 3 s. Now a
// /count costs the blobs it ends.
TEST(Limits, Kinect2OscCountsCostWhatTheyEndNotTheSourceTable) {
  const int port = free_udp_port();
  const std::string state = unique("count.json");
  auto curtain = start_headless(run_args(port, state, 600.0, {"input.max_sources=4096"}));
  UdpSocket s;
  ASSERT_TRUE(answers_status(s, port));
  const double cpu_before = cpu_seconds(curtain->pid());
  for (int round = 0; round < 10; ++round) {
    for (int i = 0; i < 300; ++i) {
      s.send_to(port, message("/count", {std::int32_t{0}}));  // a new sender's first /count
      s.send_to(port, message("/centroid/4095", {0.5f, 0.5f}));
    }
    ASSERT_TRUE(answers_status(s, port, 30s));
  }
  const double spent = cpu_seconds(curtain->pid()) - cpu_before;
  const Json j =
      stop_when(*curtain, s, port, state, [](const Json& now) { return now["osc.messages"].number() >= 6000; });
  EXPECT_GE(j["osc.messages"].number(), 6000);
  EXPECT_EQ(j["sources.appearances_by_dialect"]["kinect2osc"].number(), 3000) << "each /count ended the blob";
  EXPECT_LT(spent, 1.0 * kSlowBuild) << "3,000 pairs used to cost about 3 s of CPU";
}

// The number just before `words` in `text` (e.g. "12 datagrams dropped"), or -1.
long long number_before(const std::string& text, const std::string& words) {
  const std::size_t at = text.find(" " + words);
  if (at == std::string::npos || at == 0) return -1;
  const std::size_t from = text.rfind(' ', at - 1) + 1;
  return std::stoll(text.substr(from, at - from));
}

// monitor under a flood it cannot keep up with (here: stopped while 3,000 datagrams
// arrive at a 64 KiB socket buffer) used to lose datagrams and say nothing. It counts
// what the kernel dropped, in its closing line and in a `dropped` JSON line.
TEST(Limits, MonitorCountsTheDatagramsTheKernelDropped) {
  const int port = free_udp_port();
  Background monitor({curtain_bin(), "monitor", "--set", "osc.ports=[" + std::to_string(port) + "]", "--set",
                      "osc.receive_buffer=65536"});
  ASSERT_TRUE(monitor.wait_for_stderr("monitor listening"));
  UdpSocket s;
  ASSERT_EQ(kill(monitor.pid(), SIGSTOP), 0);
  for (int i = 0; i < 3000; ++i) s.send_to(port, message("/curtain/pointer", {std::string("p"), 0.5f, 0.5f}));
  ASSERT_EQ(kill(monitor.pid(), SIGCONT), 0);
  // Until it has printed what it read. The kernel's count comes with the next datagram
  // it queues (one is sent each round, once the buffer has room), and a `dropped` line
  // with the first tick after that.
  const auto give_up = std::chrono::steady_clock::now() + 30s;
  std::size_t printed = 0;
  bool reported = false;
  while (std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(300ms);
    if (!reported) s.send_to(port, message("/curtain/pointer", {std::string("p"), 0.5f, 0.5f}));
    std::this_thread::sleep_for(200ms);
    const std::string out = monitor.out_so_far();
    if (reported && out.size() == printed) break;
    reported = out.find("\"kind\": \"dropped\"") != std::string::npos;
    printed = out.size();
  }
  const ProcessResult r = monitor.stop(SIGTERM, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const long long datagrams = number_before(r.err, "datagrams, "),
                  kernel = number_before(r.err, "datagrams dropped by the kernel");
  EXPECT_GT(kernel, 0) << r.err;
  EXPECT_EQ(datagrams + kernel, s.sent()) << "every datagram printed or counted: " << r.err;
  const std::size_t at = r.out.rfind("\"kind\": \"dropped\"");
  ASSERT_NE(at, std::string::npos) << "a dropped line on stdout";
  const std::size_t line = r.out.rfind('\n', at) + 1;
  const Json last = Json::parse(r.out.substr(line, r.out.find('\n', at) - line));
  EXPECT_EQ(last["kernel_dropped"].number(), static_cast<double>(kernel));
  EXPECT_EQ(last["lines_dropped"].number(), 0);
}

// The last `dropped` line of a monitor run on stdout, parsed; null when there is none.
Json last_dropped_line(const std::string& out) {
  const std::size_t at = out.rfind("\"kind\": \"dropped\"");
  if (at == std::string::npos) return Json();
  const std::size_t line = out.rfind('\n', at) + 1;
  return Json::parse(out.substr(line, out.find('\n', at) - line));
}

// Monitor stopped (SIGSTOP) while `flood` datagrams arrive, then sent `marker` until it
// prints it: the kernel's count of what it dropped comes with the marker.
bool overflow_then_mark(Background& monitor, UdpSocket& s, int port, const std::string& marker) {
  if (kill(monitor.pid(), SIGSTOP) != 0) return false;
  for (int i = 0; i < 1500; ++i) s.send_to(port, message("/curtain/pointer", {std::string("p"), 0.5f, 0.5f}));
  if (kill(monitor.pid(), SIGCONT) != 0) return false;
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < give_up) {
    s.send_to(port, message("/curtain/pointer", {marker, 0.5f, 0.5f}));
    std::this_thread::sleep_for(20ms);
    if (monitor.out_so_far().find("\"" + marker + "\"") != std::string::npos) return true;
  }
  return false;
}

// A `dropped` line at most once a second while it runs, but the count at the end always
// gets one: drops within a second of the last line are not left out of stdout.
TEST(Limits, MonitorsLastDroppedLineHoldsTheFinalCountEvenWithinASecondOfThePrevious) {
  const int port = free_udp_port();
  Background monitor({curtain_bin(), "monitor", "--set", "osc.ports=[" + std::to_string(port) + "]", "--set",
                      "osc.receive_buffer=65536"});
  ASSERT_TRUE(monitor.wait_for_stderr("monitor listening"));
  UdpSocket s;
  ASSERT_TRUE(overflow_then_mark(monitor, s, port, "first"));
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (last_dropped_line(monitor.out_so_far()).is_null() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(10ms);
  }
  const Json first = last_dropped_line(monitor.out_so_far());
  ASSERT_FALSE(first.is_null()) << "a dropped line within a tick of the first drops";
  // At once a second overflow, and the stop: well within the second the next line waits.
  ASSERT_TRUE(overflow_then_mark(monitor, s, port, "second"));
  const ProcessResult r = monitor.stop(SIGTERM, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const long long datagrams = number_before(r.err, "datagrams, "),
                  kernel = number_before(r.err, "datagrams dropped by the kernel");
  EXPECT_GT(kernel, first["kernel_dropped"].number()) << "the second overflow dropped more: " << r.err;
  EXPECT_EQ(datagrams + kernel, s.sent()) << r.err;
  const Json last = last_dropped_line(r.out);
  ASSERT_FALSE(last.is_null());
  EXPECT_EQ(last["kernel_dropped"].number(), static_cast<double>(kernel)) << "the final count on stdout too";
  // Each line says a count grew, and all but the last come at least a second apart.
  std::vector<Json> lines;
  for (std::size_t at = r.out.find("\"kind\": \"dropped\""); at != std::string::npos;
       at = r.out.find("\"kind\": \"dropped\"", at + 1)) {
    lines.push_back(last_dropped_line(r.out.substr(0, r.out.find('\n', at))));
  }
  ASSERT_GE(lines.size(), 2u) << r.out;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_GT(lines[i]["kernel_dropped"].number(), lines[i - 1]["kernel_dropped"].number()) << "line " << i;
    if (i + 1 < lines.size()) {
      EXPECT_GE(lines[i]["t"].number() - lines[i - 1]["t"].number(), 1.0) << "line " << i;
    }
  }
}

// ---- Stopping: every command, with stdout a full pipe nobody reads ----------------------

char process_state(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::size_t close = text.rfind(')');
  return close == std::string::npos || close + 2 >= text.size() ? '?' : text[close + 2];
}

// A capture of two datagrams an hour apart: `replay --realtime` waits (sleeps) between them.
std::string capture_with_a_long_gap() {
  static const std::string path = [] {
    std::vector<pcap::UdpDatagram> d(2);
    for (std::size_t i = 0; i < 2; ++i) {
      d[i].time_ns = 1'700'000'000'000'000'000 + static_cast<std::int64_t>(i) * 3600'000'000'000;
      d[i].src_addr = d[i].dst_addr = 0x7f000001;
      d[i].src_port = 40000;
      d[i].dst_port = 3333;
      d[i].payload = message("/curtain/pointer", {std::string("a"), 0.5f, 0.5f});
    }
    return write_all("gap.pcap", d);
  }();
  return path;
}

struct StopCase {
  std::string name;
  std::function<std::vector<std::string>(int port, const std::string& state)> argv;
  std::string ready_text;         // on stderr once it runs; "" for none
  double cpu_before_stop = 0;     // CPU seconds it must have spent after that before the stop
  bool sleeps_on_stdout = false;  // ready once it sleeps (blocked on the full pipe)
  double duration_s = 0;          // > 0: it stops on its own after this, no signal sent
  int exit_code = 0;              // -1: ended by SIGTERM itself (nothing of its own to save)
  bool writes_state = false;
  bool datagrams = false;  // keep datagrams coming (so it has lines to print)
};

std::ostream& operator<<(std::ostream& out, const StopCase& c) { return out << c.name; }

class EveryCommandStops : public ::testing::TestWithParam<StopCase> {};

// SIGTERM (or --duration, or --timeout-s) ends every command within 2 s, even with its
// stdout a full pipe nobody reads and inside a substep that takes seconds; run and replay
// still write their state file, and monitor counts the lines it could not print.
TEST_P(EveryCommandStops, WithinTwoSecondsWhileItsStdoutIsBlocked) {
  const StopCase& c = GetParam();
  const int port = free_udp_port();
  const std::string state = unique(c.name + ".json");
  BlockedPipe out;
  Background curtain(c.argv(port, state), out.write_end());
  out.close_write_end();
  std::atomic<bool> sending{c.datagrams};
  std::thread sender([&] {
    UdpSocket s;
    while (sending) {
      for (int i = 0; i < 20; ++i) s.send_to(port, message("/curtain/pointer", {std::string("p"), 0.5f, 0.5f}));
      std::this_thread::sleep_for(10ms);
    }
  });
  struct Join {
    std::atomic<bool>& flag;
    std::thread& t;
    ~Join() {
      flag = false;
      t.join();
    }
  } join{sending, sender};
  if (!c.ready_text.empty()) {
    ASSERT_TRUE(curtain.wait_for_stderr(c.ready_text, 120s)) << c.name;
  }
  const double cpu_at_ready = cpu_seconds(curtain.pid());
  const auto give_up = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < give_up &&
         ((c.cpu_before_stop > 0 && cpu_seconds(curtain.pid()) < cpu_at_ready + c.cpu_before_stop) ||
          (c.sleeps_on_stdout && process_state(curtain.pid()) != 'S'))) {
    std::this_thread::sleep_for(10ms);
  }
  const auto stop = std::chrono::steady_clock::now();
  if (c.duration_s <= 0) kill(curtain.pid(), SIGTERM);
  const ProcessResult r = curtain.wait(60s);
  const double took = seconds_since(stop) - c.duration_s;
  ASSERT_FALSE(r.timed_out) << c.name << " never stopped: " << r.err;
  EXPECT_LE(took, 2.0 * kSlowBuild) << c.name << ": " << r.err;
  if (c.exit_code < 0) {
    EXPECT_EQ(r.term_signal, SIGTERM) << r.err;
  } else {
    EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  }
  if (c.writes_state) {
    EXPECT_TRUE(Json::parse(read_file(state))["finite"].boolean()) << "the state file: " << r.err;
  }
  if (c.datagrams) {
    const std::size_t at = r.err.find(" lines not printed (stdout did not keep up)");
    ASSERT_NE(at, std::string::npos) << r.err;
    const std::size_t from = r.err.rfind(' ', at - 1) + 1;
    EXPECT_GT(std::stoll(r.err.substr(from, at - from)), 0) << "lines it could not print are counted: " << r.err;
  }
}

std::vector<std::string> run_command(int port, const std::string& state, const std::vector<std::string>& end,
                                     const std::vector<std::string>& sets = {}) {
  return headless_run_args(port_list(port), state, end, sets);
}

// A cloth one substep of which takes seconds.
const std::vector<std::string> kHeavy = {"cloth.columns=2048", "cloth.rows=2048", "sim.iterations=1000"};

INSTANTIATE_TEST_SUITE_P(
    Commands, EveryCommandStops,
    ::testing::Values(
        StopCase{"run_sigterm", [](int p, const std::string& s) { return run_command(p, s, {}); }, "curtain running",
                 0, false, 0, 0, true},
        StopCase{"run_duration", [](int p, const std::string& s) { return run_command(p, s, {"--duration", "1"}); },
                 "curtain running", 0, false, 1.0, 0, true},
        StopCase{"run_long_substep_sigterm", [](int p, const std::string& s) { return run_command(p, s, {}, kHeavy); },
                 "curtain running", 0.3, false, 0, 0, true},
        StopCase{"run_long_substep_duration",
                 [](int p, const std::string& s) { return run_command(p, s, {"--duration", "1"}, kHeavy); },
                 "curtain running", 0, false, 1.0, 0, true},
        StopCase{"replay_realtime_long_gap_sigterm",
                 [](int, const std::string& s) {
                   return std::vector<std::string>{curtain_bin(), "replay", capture_with_a_long_gap(), "--realtime",
                                                   "--state-out", s, "--ports", "any"};
                 },
                 "replaying", 0, false, 0, 0, true},
        StopCase{"monitor_sigterm",
                 [](int p, const std::string&) {
                   return std::vector<std::string>{curtain_bin(), "monitor", "--set", "osc.ports=[" + std::to_string(p) + "]"};
                 },
                 // the datagrams' CPU after it listens: it has read some before the stop
                 "monitor listening", 0.005, false, 0, 0, false, true},
        StopCase{"monitor_duration",
                 [](int p, const std::string&) {
                   return std::vector<std::string>{curtain_bin(), "monitor", "--duration", "1", "--set",
                                                   "osc.ports=[" + std::to_string(p) + "]"};
                 },
                 "monitor listening", 0, false, 1.0, 0, false, true},
        StopCase{"calibrate_sigterm",
                 [](int p, const std::string& s) {
                   return std::vector<std::string>{curtain_bin(), "calibrate", "--dialect", "pointer", "--headless",
                                                   "--out", s + ".toml", "--set", "osc.ports=[" + std::to_string(p) + "]"};
                 },
                 "target 1 of 4", 0, false, 0, 1},
        StopCase{"calibrate_timeout",
                 [](int p, const std::string& s) {
                   return std::vector<std::string>{curtain_bin(), "calibrate", "--dialect", "pointer", "--headless",
                                                   "--timeout-s", "1", "--out", s + ".toml", "--set",
                                                   "osc.ports=[" + std::to_string(p) + "]"};
                 },
                 "target 1 of 4", 0, false, 1.0, 1},
        StopCase{"sweep_sigterm",
                 [](int, const std::string& s) {
                   return std::vector<std::string>{curtain_bin(), "sweep", "--csv", s + ".csv", "--grid", "512x512",
                                                   "--seconds", "60", "--repeats", "1"};
                 },
                 "sweep: ", 0.2, false, 0, -1},
        StopCase{"bench_sigterm",
                 [](int, const std::string&) {
                   return std::vector<std::string>{curtain_bin(), "bench", "--grid", "1024x1024", "--iterations", "100",
                                                   "--steps", "10000"};
                 },
                 "", 0.3, false, 0, -1},
        StopCase{"config_print_defaults_sigterm",
                 [](int, const std::string&) {
                   return std::vector<std::string>{curtain_bin(), "config", "--print-defaults"};
                 },
                 "", 0, true, 0, -1},
        StopCase{"check_config_finishes",
                 [](int, const std::string&) {
                   return std::vector<std::string>{curtain_bin(), "check-config",
                                                   std::string(CURTAIN_SOURCE_DIR) + "/config/default.toml"};
                 },
                 "", 0, false, 0.0001, 0}),
    [](const ::testing::TestParamInfo<StopCase>& param) { return param.param.name; });

// ---- Text from outside in the log ------------------------------------------------------

// The first line of `log` with a byte outside printable ASCII (the log's newlines apart),
// or "" when there is none.
std::string first_unprintable_line(const std::string& log) {
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    for (const char ch : line) {
      if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) > 0x7e) return line;
    }
  }
  return "";
}

// ESC's "clear the screen", BEL, a newline and a carriage return that would forge a log
// line of their own, DEL, and the C1 CSI that some terminals take from UTF-8; as the log
// writes them.
const std::string kHostile = "\x1b[2J\x07id\n2026-01-01T00:00:00.000Z error curtain: forged\r\x7f\xc2\x9b";
const std::string kHostileEscaped =
    "\\x1b[2J\\x07id\\n2026-01-01T00:00:00.000Z error curtain: forged\\r\\x7f\\xc2\\x9b";

TEST(HostileText, APointerIdAndATuioSourceNameEachReachTheDebugLogAsOnePrintableLine) {
  const int port = free_udp_port();
  const std::string state = unique("text.json");
  auto curtain = start_headless(run_args(port, state, 600.0, {"log.level=\"debug\""}));
  UdpSocket s;
  ASSERT_TRUE(answers_status(s, port)) << "curtain never answered";
  ASSERT_TRUE(s.send_to(port, message("/curtain/pointer", {kHostile, 0.5f, 0.5f})));
  // A TUIO 1.1 frame, one message a datagram: the source name is part of the cursor's id.
  ASSERT_TRUE(s.send_to(port, message("/tuio/2Dcur", {"source", kHostile})));
  ASSERT_TRUE(s.send_to(port, message("/tuio/2Dcur", {"alive", 1})));
  ASSERT_TRUE(s.send_to(port, message("/tuio/2Dcur", {"set", 1, 0.5f, 0.5f, 0.0f, 0.0f, 0.0f})));
  ASSERT_TRUE(s.send_to(port, message("/tuio/2Dcur", {"fseq", 1})));
  ASSERT_TRUE(curtain->wait_for_stderr("source entered: tuio:"));
  ASSERT_TRUE(curtain->wait_for_stderr("source entered: pointer:"));
  const ProcessResult r = curtain->stop(SIGTERM, 60s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(first_unprintable_line(r.err), "") << r.err;
  const std::string from = "127.0.0.1:" + std::to_string(s.port()) + ":";
  EXPECT_EQ(count(r.err, "source entered: pointer:" + from + kHostileEscaped + "\n"), 1u) << r.err;
  EXPECT_EQ(count(r.err, "source entered: tuio:" + from + kHostileEscaped + "#1:2Dcur\n"), 1u) << r.err;
  EXPECT_EQ(count("\n" + r.err, "\n2026-01-01T00:00:00.000Z"), 0u) << "a forged line of its own:\n" << r.err;
}

TEST(HostileText, ACapturesMarkerAndItsFileNameReachTheWarningAsOnePrintableLine) {
  auto datagrams = read_all(session("armsup.tuio"));
  datagrams.insert(datagrams.begin(), pcap::make_origin_marker(datagrams.front().time_ns - 1'000'000'000, 0x7f000001,
                                                               "osc.ports=[" + kHostile + "]"));
  const std::string path = write_all("marker\x1b[1m.pcap", datagrams);
  const Replayed r = replay(path);  // shown by default: a warning
  EXPECT_EQ(first_unprintable_line(r.result.err), "") << r.result.err;
  const std::string shown_path = path.substr(0, path.find('\x1b')) + "\\x1b" + path.substr(path.find('\x1b') + 1);
  EXPECT_EQ(count(r.result.err, shown_path + ": its marker's listening settings do not read as a config (osc.ports=[" +
                                    kHostileEscaped + "]); using osc.ports\n"),
            1u)
      << r.result.err;
  EXPECT_EQ(r.state["osc.datagrams"].number(), replay(session("armsup.tuio")).state["osc.datagrams"].number())
      << "the session replays as it would without the marker";
}

TEST(HostileText, ControlCharactersInPointNamesAreRefusedAtTheirPositionOnOnePrintableLine) {
  const std::string dir = temp_dir("hostile");
  const std::string path = dir + "/names\x1b[31m.toml";
  std::ofstream(path) << "[custom.evil]\naddress = \"/evil/{id}\"\npoints = 3\nstride = 2\n"
                         "point_names = [\"a\\u0000b\", \"\\u001b[2J\\u0007\", \"x\\ny\"]\n";
  const std::string shown = dir +
                            "/names\\x1b[31m.toml:5:15: custom.evil.point_names: a name has no control "
                            "characters (NUL, ESC, newline, DEL), got \"a\\u0000b\"";
  const ProcessResult check = run_process({curtain_bin(), "check-config", path});
  EXPECT_EQ(check.exit_code, 2);
  EXPECT_EQ(check.err, shown + "\n");
  // The same config at start: one log line (the util::Logger escapes what it is given).
  const ProcessResult run = run_process({curtain_bin(), "run", "--headless", "--duration", "1", "--config", path}, 30s);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(first_unprintable_line(run.err), "") << run.err;
  EXPECT_EQ(count(run.err, shown + "\n"), 1u) << run.err;
}

}  // namespace
}  // namespace curtain::testing
