// A recording's first pass (RecordedPackets::open), in process: what it replays, and what
// the default log says of datagrams to other ports, of timestamps that jump back and of
// gaps longer than replay.max_gap_s.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "curtain/app/packet_source.hpp"
#include "curtain/pcap/pcap_file.hpp"
#include "tests/support/config_with.hpp"
#include "tests/support/process.hpp"

namespace curtain::app {
namespace {

constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kT = 1'700'000'000 * kS;  // a recording's first stamp

pcap::UdpDatagram datagram(std::int64_t time_ns, std::uint16_t port) {
  pcap::UdpDatagram d;
  d.time_ns = time_ns;
  d.src_addr = 0x7f000001;
  d.src_port = 50000;
  d.dst_addr = 0x7f000001;
  d.dst_port = port;
  d.payload = {'/', 'x', 0, 0, ',', 0, 0, 0};
  return d;
}

// To 9000: at T, 2 s back (held), then 22 s on (over a 5 s max_gap). Between them 13 to
// ports 7001 .. 7012, two to 7001.
std::string write_capture() {
  const std::string path = testing::unique_path("recorded-packets", "capture.pcap");
  pcap::PcapWriter writer;
  std::string error;
  EXPECT_TRUE(writer.open(path, error)) << error;
  writer.write(datagram(kT, 9000));
  writer.write(datagram(kT + 1'000, 7001));
  for (std::uint16_t port = 7001; port <= 7012; ++port) writer.write(datagram(kT + 2'000, port));
  writer.write(datagram(kT - 2 * kS, 9000));
  writer.write(datagram(kT + 20 * kS, 9000));
  writer.close();
  return path;
}

struct Opened {
  std::unique_ptr<RecordedPackets> packets;
  std::string log;
};

Opened open(const std::string& path, const ReplayPorts& ports) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> captured(std::tmpfile(), &std::fclose);
  Opened out;
  {
    util::Logger log(util::LogLevel::info, captured.get());
    std::string error;
    out.packets = RecordedPackets::open(path, testing::config_with({"osc.ports=[9000]", "replay.max_gap_s=5"}), log,
                                        error, ports);
    EXPECT_NE(out.packets, nullptr) << error;
  }
  std::fflush(captured.get());
  std::rewind(captured.get());
  out.log.resize(16384);
  out.log.resize(std::fread(out.log.data(), 1, out.log.size(), captured.get()));
  return out;
}

bool says(const std::string& log, const std::string& text) { return log.find(text) != std::string::npos; }

TEST(RecordedPackets, OtherPortsAJumpBackAndALongGapAreCountedAndSaid) {
  const std::string path = write_capture();
  const Opened o = open(path, {});
  ASSERT_NE(o.packets, nullptr);
  EXPECT_EQ(o.packets->replayable(), 3u);
  EXPECT_EQ(o.packets->skips().other_ports, 13u);
  EXPECT_EQ(o.packets->timeline_counters().backward_held, 1u);
  EXPECT_EQ(o.packets->timeline_counters().gaps_shortened, 1u);
  EXPECT_EQ(o.packets->last_packet_ns(), 5 * kS) << "held at 0, then one max_gap on";
  EXPECT_FALSE(o.packets->has_origin_marker());
  EXPECT_TRUE(says(o.log, path + ": 1 gap(s) between datagrams longer than replay.max_gap_s (5 s) shortened to it, "
                                 "skipping 17.000000 s of recorded time"))
      << o.log;
  EXPECT_TRUE(says(o.log, path + ": 1 timestamp(s) went back by more than 1 s; replay time was held there instead"))
      << o.log;
  EXPECT_TRUE(says(
      o.log, "skipped 0 fragments, 0 IPv6, 0 non-UDP, 0 other packets, and 13 datagrams to ports not in osc.ports"))
      << o.log;
  EXPECT_TRUE(says(o.log, path + ": 13 datagrams to ports this replay does not listen on [9000] were skipped, by port: "
                                 "7001 (2), 7002 (1), 7003 (1), 7004 (1), 7005 (1), 7006 (1), 7007 (1), 7008 (1), "
                                 "7009 (1), 7010 (1), and 2 more ports; replay them with --ports any, or --set "
                                 "osc.ports=[7001, 7002, 7003, 7004, 7005, 7006, 7007, 7008, 7009, 7010, 7011, 7012]"))
      << o.log;
}

TEST(RecordedPackets, EveryPortOrTheGivenOnesReplayWithoutSkips) {
  const std::string path = write_capture();
  const Opened any = open(path, ReplayPorts{true, std::nullopt});
  ASSERT_NE(any.packets, nullptr);
  EXPECT_EQ(any.packets->replayable(), 16u);
  EXPECT_EQ(any.packets->skips().other_ports, 0u);
  EXPECT_FALSE(says(any.log, "were skipped")) << any.log;
  EXPECT_FALSE(says(any.log, "datagrams to ports not in osc.ports")) << any.log;
  const Opened given = open(path, ReplayPorts{false, std::vector<int>{7001, 7012}});
  ASSERT_NE(given.packets, nullptr);
  EXPECT_EQ(given.packets->replayable(), 3u);
  EXPECT_EQ(given.packets->skips().other_ports, 13u);
  EXPECT_TRUE(says(given.log, "this replay does not listen on [7001, 7012] were skipped, by port: 7002 (1), "))
      << given.log;
}

}  // namespace
}  // namespace curtain::app
