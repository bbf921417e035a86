// pcap recording and replay (docs/architecture.md, Recording and replay): what curtain writes
// must read back exactly and
// open in tcpdump and tshark; what a venue capture holds (any common link type, pcapng,
// other traffic, a cut-off tail) must replay its UDP datagrams and nothing else.
#include <gtest/gtest.h>
#include <pcap/pcap.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include "curtain/pcap/pcap_file.hpp"
#include "tests/support/process.hpp"

namespace curtain::pcap {

// Readable failure messages for datagram comparisons.
void PrintTo(const UdpDatagram& d, std::ostream* os) {
  *os << "{t=" << d.time_ns << " " << (d.src_addr >> 24) << "." << ((d.src_addr >> 16) & 255) << "."
      << ((d.src_addr >> 8) & 255) << "." << (d.src_addr & 255) << ":" << d.src_port << " -> " << (d.dst_addr >> 24)
      << "." << ((d.dst_addr >> 16) & 255) << "." << ((d.dst_addr >> 8) & 255) << "." << (d.dst_addr & 255) << ":"
      << d.dst_port << ", " << d.payload.size() << " bytes}";
}

namespace {

namespace fs = std::filesystem;
using curtain::testing::run_process;
using Bytes = std::vector<std::uint8_t>;

constexpr std::int64_t kSessionEpochNs = 1767225600LL * 1'000'000'000;  // 2026-01-01T00:00:00Z

constexpr std::uint32_t ipv4(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  return (a << 24) | (b << 16) | (c << 8) | d;
}
constexpr std::uint32_t kLoopback = ipv4(127, 0, 0, 1);

// ---- Bytes, built independently of the code under test --------------------------------

void put16(Bytes& out, std::size_t at, std::uint32_t v) {
  out[at] = static_cast<std::uint8_t>(v >> 8);
  out[at + 1] = static_cast<std::uint8_t>(v);
}
void put32(Bytes& out, std::size_t at, std::uint32_t v) {
  put16(out, at, v >> 16);
  put16(out, at + 2, v & 0xFFFF);
}
std::uint32_t get16(const Bytes& in, std::size_t at) { return (std::uint32_t{in.at(at)} << 8) | in.at(at + 1); }
std::uint32_t get32(const Bytes& in, std::size_t at) { return (get16(in, at) << 16) | get16(in, at + 2); }
std::uint32_t get_le32(const Bytes& in, std::size_t at) {
  return std::uint32_t{in.at(at)} | (std::uint32_t{in.at(at + 1)} << 8) | (std::uint32_t{in.at(at + 2)} << 16) |
         (std::uint32_t{in.at(at + 3)} << 24);
}
Bytes concat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The ones' complement sum of 16-bit words; a correct checksum makes it 0xFFFF.
std::uint32_t ones_complement_sum(const Bytes& bytes, std::size_t begin, std::size_t end, std::uint32_t sum = 0) {
  for (std::size_t i = begin; i < end; i += 2) {
    sum += (std::uint32_t{bytes[i]} << 8) | (i + 1 < end ? bytes[i + 1] : 0u);
    sum = (sum & 0xFFFF) + (sum >> 16);
  }
  return sum;
}

// An OSC message with int32 arguments (OSC 1.0 encoding).
Bytes osc_message(const std::string& path, const std::vector<std::int32_t>& ints = {}) {
  Bytes out;
  auto add_string = [&out](const std::string& s) {
    out.insert(out.end(), s.begin(), s.end());
    out.insert(out.end(), 4 - s.size() % 4, 0);
  };
  add_string(path);
  std::string type_tags = ",";
  type_tags.append(ints.size(), 'i');
  add_string(type_tags);
  for (const std::int32_t v : ints) {
    const auto u = static_cast<std::uint32_t>(v);
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(u >> shift));
  }
  return out;
}

struct Ipv4Shape {
  std::uint8_t protocol = 17;
  std::uint16_t flags_and_offset = 0x4000;  // DF
  std::uint8_t header_words = 5;
  std::size_t udp_length_shortfall = 0;  // bytes after the UDP datagram inside the IP packet
};

// An IPv4 packet carrying `d` as UDP (checksums left 0: readers must not depend on them,
// since Linux leaves them unfinished on loopback).
Bytes ipv4_udp_packet(const UdpDatagram& d, const Ipv4Shape& shape = {}) {
  const std::size_t header = std::size_t{shape.header_words} * 4;
  const std::size_t udp_length = 8 + d.payload.size();
  const std::size_t options = header > 20 ? header - 20 : 0;
  Bytes p(20 + options + udp_length + shape.udp_length_shortfall, 0);
  p[0] = static_cast<std::uint8_t>(0x40 | shape.header_words);
  put16(p, 2, static_cast<std::uint32_t>(p.size()));
  put16(p, 4, 0x1234);
  put16(p, 6, shape.flags_and_offset);
  p[8] = 64;
  p[9] = shape.protocol;
  put32(p, 12, d.src_addr);
  put32(p, 16, d.dst_addr);
  const std::size_t udp = 20 + options;
  put16(p, udp, d.src_port);
  put16(p, udp + 2, d.dst_port);
  put16(p, udp + 4, static_cast<std::uint32_t>(udp_length));
  std::copy(d.payload.begin(), d.payload.end(), p.begin() + static_cast<std::ptrdiff_t>(udp + 8));
  return p;
}

Bytes ipv4_packet_with_protocol(std::uint8_t protocol, std::size_t body_bytes) {
  Bytes p(20 + body_bytes, 0);
  p[0] = 0x45;
  put16(p, 2, static_cast<std::uint32_t>(p.size()));
  p[8] = 64;
  p[9] = protocol;
  put32(p, 12, kLoopback);
  put32(p, 16, kLoopback);
  return p;
}

Bytes ipv6_udp_packet(std::size_t payload_bytes) {
  Bytes p(40 + 8 + payload_bytes, 0);
  p[0] = 0x60;
  put16(p, 4, static_cast<std::uint32_t>(8 + payload_bytes));
  p[6] = 17;  // next header: UDP
  p[7] = 64;
  p[23] = 1;  // src ::1
  p[39] = 1;  // dst ::1
  put16(p, 40, 40000);
  put16(p, 42, 12345);
  put16(p, 44, static_cast<std::uint32_t>(8 + payload_bytes));
  return p;
}

Bytes ethernet(std::uint32_t ethertype, const Bytes& packet) {
  Bytes f = {0x02, 0x00, 0x00, 0x00, 0x00, 0x01, 0x02, 0x00, 0x00, 0x00, 0x00, 0x02, 0, 0};
  put16(f, 12, ethertype);
  return concat(f, packet);
}

// ---- Files ------------------------------------------------------------------------------

struct Frame {
  std::int64_t time_ns = 0;
  Bytes bytes;
  std::uint32_t original_length = 0;  // 0: the captured length
};

// A nanosecond capture of link type `dlt`, written with libpcap directly.
void write_frames(const std::string& path, int dlt, const std::vector<Frame>& frames) {
  pcap_t* dead = pcap_open_dead_with_tstamp_precision(dlt, 65535, PCAP_TSTAMP_PRECISION_NANO);
  ASSERT_NE(dead, nullptr);
  pcap_dumper_t* dumper = pcap_dump_open(dead, path.c_str());
  ASSERT_NE(dumper, nullptr) << pcap_geterr(dead);
  for (const Frame& f : frames) {
    pcap_pkthdr h{};
    h.ts.tv_sec = static_cast<time_t>(f.time_ns / 1'000'000'000);
    h.ts.tv_usec = static_cast<suseconds_t>(f.time_ns % 1'000'000'000);
    h.caplen = static_cast<bpf_u_int32>(f.bytes.size());
    h.len = f.original_length != 0 ? f.original_length : h.caplen;
    pcap_dump(reinterpret_cast<u_char*>(dumper), &h, f.bytes.data());
  }
  pcap_dump_close(dumper);
  pcap_close(dead);
}

void write_capture(const std::string& path, const std::vector<UdpDatagram>& datagrams) {
  PcapWriter writer;
  std::string error;
  ASSERT_TRUE(writer.open(path, error)) << error;
  for (const UdpDatagram& d : datagrams) writer.write(d);
  writer.close();
  EXPECT_EQ(writer.records(), datagrams.size());
  EXPECT_EQ(writer.error(), "");
}

struct ReadResult {
  bool opened = false;
  std::string error;
  std::vector<UdpDatagram> datagrams;
  ReadStats stats;
  std::string warning;
  int link_type = -1;
};

ReadResult read_capture(const std::string& path) {
  ReadResult r;
  PcapReader reader;
  r.opened = reader.open(path, r.error);
  if (!r.opened) return r;
  r.link_type = reader.link_type();
  UdpDatagram d;
  while (reader.next(d)) r.datagrams.push_back(d);
  EXPECT_FALSE(reader.next(d)) << "the end stays the end";
  r.stats = reader.stats();
  r.warning = reader.warning();
  return r;
}

Bytes file_bytes(const std::string& path) {
  const std::string text = curtain::testing::read_file(path);
  return Bytes(text.begin(), text.end());
}

void write_bytes(const std::string& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

UdpDatagram datagram(std::int64_t time_ns, std::uint32_t src, std::uint16_t src_port, std::uint32_t dst,
                     std::uint16_t dst_port, Bytes payload) {
  UdpDatagram d;
  d.time_ns = time_ns;
  d.src_addr = src;
  d.src_port = src_port;
  d.dst_addr = dst;
  d.dst_port = dst_port;
  d.payload = std::move(payload);
  return d;
}

// A varied set: sub-microsecond times, several senders and dialect ports, odd payload
// sizes (the UDP checksum pads the last byte), an empty payload, and a large one.
std::vector<UdpDatagram> sample_datagrams() {
  Bytes large(9001);
  for (std::size_t i = 0; i < large.size(); ++i) large[i] = static_cast<std::uint8_t>(i * 7 + 3);
  return {
      make_origin_marker(kSessionEpochNs + 123'456'789, kLoopback),
      datagram(kSessionEpochNs + 500'000'001, kLoopback, 57055, kLoopback, 7110, osc_message("/new_user", {1})),
      datagram(kSessionEpochNs + 500'000'999, ipv4(192, 168, 1, 20), 40000, ipv4(192, 168, 1, 10), 12345,
               osc_message("/tracking_skeleton", {1})),
      datagram(kSessionEpochNs + 533'000'000, ipv4(10, 0, 0, 7), 65535, ipv4(10, 0, 0, 1), 3333,
               osc_message("/tuio/2Dcur", {3, -4})),
      datagram(kSessionEpochNs + 600'000'000, kLoopback, 1, kLoopback, 12345, Bytes{0xAB}),
      datagram(kSessionEpochNs + 600'000'001, kLoopback, 2, kLoopback, 12345, Bytes{}),
      datagram(kSessionEpochNs + 700'000'000, ipv4(255, 255, 255, 254), 50001, ipv4(1, 2, 3, 4), 7110, large),
  };
}

// Every test gets its own directory: ctest may run tests, and other build trees, at once.
class PcapFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name =
        std::string("pcap-") + std::to_string(getpid()) + "-" + info->test_suite_name() + "-" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = curtain::testing::temp_dir(name);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::string path(const std::string& file) const { return dir_ + "/" + file; }

 private:
  std::string dir_;
};

bool tool_available(const std::string& tool) { return run_process({"sh", "-c", "command -v " + tool}).exit_code == 0; }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string dotted(std::uint32_t a) {
  return std::to_string(a >> 24) + "." + std::to_string((a >> 16) & 255) + "." + std::to_string((a >> 8) & 255) + "." +
         std::to_string(a & 255);
}

// ---- Writing and reading back -----------------------------------------------------------

TEST_F(PcapFiles, RoundTripKeepsNanosecondTimesAddressesPortsAndPayloads) {
  const auto sent = sample_datagrams();
  write_capture(path("round.pcap"), sent);
  const ReadResult r = read_capture(path("round.pcap"));
  ASSERT_TRUE(r.opened) << r.error;
  EXPECT_EQ(r.link_type, DLT_EN10MB);
  EXPECT_EQ(r.datagrams, sent);
  EXPECT_EQ(r.stats.records, sent.size());
  EXPECT_EQ(r.stats.udp, sent.size());
  EXPECT_FALSE(r.stats.truncated);
  EXPECT_EQ(r.warning, "");
}

TEST_F(PcapFiles, WrittenFileIsClassicNanosecondPcapWithEthernetLinkType) {
  write_capture(path("header.pcap"), sample_datagrams());
  const Bytes file = file_bytes(path("header.pcap"));
  ASSERT_GE(file.size(), 24u);
  EXPECT_EQ(get_le32(file, 0), 0xA1B23C4Du) << "nanosecond magic, written little-endian";
  EXPECT_EQ(file[4] | (file[5] << 8), 2) << "version 2.4";
  EXPECT_EQ(file[6] | (file[7] << 8), 4);
  EXPECT_GE(get_le32(file, 16), 65535u + 14u) << "snaplen holds any IPv4 datagram";
  EXPECT_EQ(get_le32(file, 20), 1u) << "LINKTYPE_ETHERNET";
}

TEST_F(PcapFiles, WrittenFramesHaveValidIpv4AndUdpHeadersLikeALoopbackCapture) {
  const auto sent = sample_datagrams();
  write_capture(path("frames.pcap"), sent);
  const Bytes file = file_bytes(path("frames.pcap"));
  std::size_t at = 24;
  std::uint32_t previous_id = 0;
  for (std::size_t n = 0; n < sent.size(); ++n) {
    SCOPED_TRACE("record " + std::to_string(n));
    const UdpDatagram& d = sent[n];
    ASSERT_LE(at + 16, file.size());
    EXPECT_EQ(std::int64_t{get_le32(file, at)} * 1'000'000'000 + get_le32(file, at + 4), d.time_ns);
    const std::uint32_t caplen = get_le32(file, at + 8);
    EXPECT_EQ(caplen, get_le32(file, at + 12));
    ASSERT_EQ(caplen, 14 + 20 + 8 + d.payload.size());
    ASSERT_LE(at + 16 + caplen, file.size());
    const Bytes frame(file.begin() + static_cast<std::ptrdiff_t>(at + 16),
                      file.begin() + static_cast<std::ptrdiff_t>(at + 16 + caplen));
    at += 16 + caplen;

    EXPECT_TRUE(std::all_of(frame.begin(), frame.begin() + 12, [](auto b) { return b == 0; }))
        << "zero MACs, as on Linux lo";
    EXPECT_EQ(get16(frame, 12), 0x0800u);
    const std::size_t ip = 14;
    EXPECT_EQ(frame[ip], 0x45);
    EXPECT_EQ(get16(frame, ip + 2), 20 + 8 + d.payload.size()) << "IP total length";
    const std::uint32_t id = get16(frame, ip + 4);
    if (n > 0) {
      EXPECT_EQ(id, (previous_id + 1) & 0xFFFF) << "incrementing IP id";
    }
    previous_id = id;
    EXPECT_EQ(get16(frame, ip + 6), 0x4000u) << "DF, no fragment offset";
    EXPECT_EQ(frame[ip + 8], 64) << "TTL";
    EXPECT_EQ(frame[ip + 9], 17) << "UDP";
    EXPECT_EQ(ones_complement_sum(frame, ip, ip + 20), 0xFFFFu) << "IP header checksum";
    EXPECT_EQ(get32(frame, ip + 12), d.src_addr);
    EXPECT_EQ(get32(frame, ip + 16), d.dst_addr);

    const std::size_t udp = ip + 20;
    EXPECT_EQ(get16(frame, udp), d.src_port);
    EXPECT_EQ(get16(frame, udp + 2), d.dst_port);
    const std::uint32_t udp_length = get16(frame, udp + 4);
    EXPECT_EQ(udp_length, 8 + d.payload.size());
    EXPECT_NE(get16(frame, udp + 6), 0u) << "a checksum is present";
    Bytes pseudo(12, 0);
    put32(pseudo, 0, d.src_addr);
    put32(pseudo, 4, d.dst_addr);
    pseudo[9] = 17;
    put16(pseudo, 10, udp_length);
    const std::uint32_t pseudo_sum = ones_complement_sum(pseudo, 0, pseudo.size());
    EXPECT_EQ(ones_complement_sum(frame, udp, frame.size(), pseudo_sum), 0xFFFFu)
        << "UDP checksum over the pseudo-header";
    EXPECT_TRUE(std::equal(d.payload.begin(), d.payload.end(), frame.begin() + udp + 8));
  }
  EXPECT_EQ(at, file.size());
}

TEST_F(PcapFiles, TcpdumpReadsTheWrittenFileWithAddressesPortsLengthsAndValidChecksums) {
  if (!tool_available("tcpdump")) GTEST_SKIP() << "tcpdump is not installed";
  const auto sent = sample_datagrams();
  write_capture(path("tcpdump.pcap"), sent);
  const auto r =
      run_process({"tcpdump", "-nn", "-tt", "--time-stamp-precision=nano", "-vv", "-r", path("tcpdump.pcap")},
                  std::chrono::seconds(30));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("link-type EN10MB"), std::string::npos) << r.err;
  // With -vv each packet is two lines: the IP header, then the UDP endpoints.
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 2 * sent.size()) << r.out;
  for (std::size_t n = 0; n < sent.size(); ++n) {
    const UdpDatagram& d = sent[n];
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "%lld.%09lld", static_cast<long long>(d.time_ns / 1'000'000'000),
                  static_cast<long long>(d.time_ns % 1'000'000'000));
    const std::string& ip_line = lines[2 * n];
    const std::string& udp_line = lines[2 * n + 1];
    EXPECT_EQ(ip_line.rfind(std::string(stamp) + " IP ", 0), 0u) << ip_line;
    EXPECT_NE(ip_line.find("ttl 64"), std::string::npos) << ip_line;
    EXPECT_NE(ip_line.find("flags [DF], proto UDP (17), length " + std::to_string(20 + 8 + d.payload.size())),
              std::string::npos)
        << ip_line;
    EXPECT_EQ(ip_line.find("bad cksum"), std::string::npos) << ip_line;
    const std::string endpoints = dotted(d.src_addr) + "." + std::to_string(d.src_port) + " > " + dotted(d.dst_addr) +
                                  "." + std::to_string(d.dst_port) + ": ";
    EXPECT_NE(udp_line.find(endpoints + "[udp sum ok] UDP, length " + std::to_string(d.payload.size())),
              std::string::npos)
        << udp_line;
  }
}

TEST_F(PcapFiles, TsharkDecodesTheOscPathsOfTheWrittenFile) {
  if (!tool_available("tshark")) GTEST_SKIP() << "tshark is not installed";
  std::vector<UdpDatagram> sent = {
      make_origin_marker(kSessionEpochNs, kLoopback),
      datagram(kSessionEpochNs + 1, kLoopback, 40001, kLoopback, 7110, osc_message("/new_user", {1})),
      datagram(kSessionEpochNs + 2, kLoopback, 40002, kLoopback, 12345, osc_message("/tracking_skeleton", {1})),
      datagram(kSessionEpochNs + 3, kLoopback, 40003, kLoopback, 3333, osc_message("/tuio/2Dcur", {7})),
  };
  write_capture(path("tshark.pcap"), sent);
  const auto r = run_process({"tshark", "-r", path("tshark.pcap"), "--enable-heuristic", "osc_udp", "-o",
                              "ip.check_checksum:TRUE", "-o", "udp.check_checksum:TRUE", "-T", "fields", "-e",
                              "osc.message.header.path", "-e", "ip.checksum.status", "-e", "udp.checksum.status"},
                             std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> expected = {"/curtain/origin\t1\t1", "/new_user\t1\t1", "/tracking_skeleton\t1\t1",
                                             "/tuio/2Dcur\t1\t1"};
  EXPECT_EQ(lines_of(r.out), expected) << "path, IP checksum good (1), UDP checksum good (1)";
}

TEST_F(PcapFiles, WriterFailsClearlyWhenItCannotCreateTheFile) {
  PcapWriter writer;
  std::string error;
  const std::string missing = path("no-such-dir/out.pcap");
  EXPECT_FALSE(writer.open(missing, error));
  EXPECT_FALSE(writer.is_open());
  EXPECT_EQ(error.rfind(missing + ": ", 0), 0u) << error;
  EXPECT_NE(error.find("No such file or directory"), std::string::npos) << error;
  writer.write(sample_datagrams()[1]);  // harmless when not open
  EXPECT_EQ(writer.records(), 0u);
}

TEST_F(PcapFiles, PayloadsTooLargeForIpv4AreCountedNotWritten) {
  PcapWriter writer;
  std::string error;
  ASSERT_TRUE(writer.open(path("large.pcap"), error)) << error;
  const UdpDatagram largest = datagram(kSessionEpochNs, kLoopback, 1, kLoopback, 2, Bytes(65507, 0x5A));
  UdpDatagram too_large = largest;
  too_large.payload.push_back(0);
  writer.write(largest);
  writer.write(too_large);
  writer.close();
  EXPECT_EQ(writer.records(), 1u);
  EXPECT_EQ(writer.skipped_oversize(), 1u);
  const ReadResult r = read_capture(path("large.pcap"));
  ASSERT_TRUE(r.opened) << r.error;
  ASSERT_EQ(r.datagrams.size(), 1u);
  EXPECT_EQ(r.datagrams[0], largest) << "the largest IPv4 UDP datagram is kept whole";
}

// ---- Flushing ---------------------------------------------------------------------------

TEST_F(PcapFiles, FlushedRecordsReadBackFromACopyTakenMidWrite) {
  std::vector<UdpDatagram> sent;
  for (int i = 0; i < 1200; ++i) {
    sent.push_back(
        datagram(kSessionEpochNs + i * 33'333'333LL, kLoopback, 40000, kLoopback, 7110, osc_message("/joint", {i})));
  }
  PcapWriter writer;
  std::string error;
  ASSERT_TRUE(writer.open(path("live.pcap"), error)) << error;

  fs::copy_file(path("live.pcap"), path("fresh.pcap"));
  const ReadResult fresh = read_capture(path("fresh.pcap"));
  ASSERT_TRUE(fresh.opened) << "the header is on disk right after open(): " << fresh.error;
  EXPECT_TRUE(fresh.datagrams.empty());

  for (int i = 0; i < 50; ++i) writer.write(sent[static_cast<std::size_t>(i)]);
  writer.flush();
  fs::copy_file(path("live.pcap"), path("flushed.pcap"));
  const ReadResult flushed = read_capture(path("flushed.pcap"));
  ASSERT_TRUE(flushed.opened) << flushed.error;
  EXPECT_EQ(flushed.datagrams, std::vector<UdpDatagram>(sent.begin(), sent.begin() + 50));
  EXPECT_FALSE(flushed.stats.truncated);

  // Unflushed records may or may not be in the file yet, possibly the last one in part.
  for (std::size_t i = 50; i < sent.size(); ++i) writer.write(sent[i]);
  fs::copy_file(path("live.pcap"), path("unflushed.pcap"));
  const ReadResult unflushed = read_capture(path("unflushed.pcap"));
  ASSERT_TRUE(unflushed.opened) << unflushed.error;
  ASSERT_GE(unflushed.datagrams.size(), 50u);
  EXPECT_TRUE(std::equal(unflushed.datagrams.begin(), unflushed.datagrams.end(), sent.begin()));

  writer.close();
  EXPECT_EQ(read_capture(path("live.pcap")).datagrams, sent);
}

// --record rotates by bytes(): it must be the file's size once flushed, record by record.
TEST_F(PcapFiles, BytesIsTheSizeOfTheFlushedFile) {
  PcapWriter writer;
  std::string error;
  ASSERT_TRUE(writer.open(path("sized.pcap"), error)) << error;
  EXPECT_EQ(writer.bytes(), fs::file_size(path("sized.pcap")));
  for (int i = 0; i < 5; ++i) {
    const std::vector<std::int32_t> args(static_cast<std::size_t>(i) * 7, i);
    writer.write(
        datagram(kSessionEpochNs + i * 1'000'000LL, kLoopback, 40000, kLoopback, 7110, osc_message("/joint", args)));
    writer.flush();
    EXPECT_EQ(writer.bytes(), fs::file_size(path("sized.pcap"))) << "after record " << i;
  }
}

TEST_F(PcapFiles, AProcessKilledAfterFlushLeavesEveryFlushedRecord) {
  const std::string file = path("killed.pcap");
  std::vector<UdpDatagram> sent;
  for (int i = 0; i < 300; ++i) {
    sent.push_back(datagram(kSessionEpochNs + i * 1'000'003LL, kLoopback, 40000, kLoopback, 3333,
                            osc_message("/tuio/2Dcur", {i, i})));
  }
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    PcapWriter writer;
    std::string error;
    if (!writer.open(file, error)) _exit(3);
    for (std::size_t i = 0; i < 200; ++i) writer.write(sent[i]);
    writer.flush();
    for (std::size_t i = 200; i < sent.size(); ++i) writer.write(sent[i]);  // never flushed
    raise(SIGKILL);
    _exit(4);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;

  const ReadResult r = read_capture(file);
  ASSERT_TRUE(r.opened) << r.error;
  ASSERT_GE(r.datagrams.size(), 200u) << r.warning;
  ASSERT_LE(r.datagrams.size(), sent.size());
  EXPECT_TRUE(std::equal(r.datagrams.begin(), r.datagrams.end(), sent.begin()));
  if (r.stats.truncated) {
    EXPECT_NE(r.warning.find(file), std::string::npos) << "a cut-off tail is reported";
  }
}

// ---- Link types -------------------------------------------------------------------------

struct LinkCase {
  std::string name;
  int dlt;
  std::function<Bytes(const Bytes& ip_packet)> frame_ipv4;
  std::function<Bytes(const Bytes& ip_packet)> frame_ipv6;  // empty: the link has no IPv6
};

Bytes bsd_family_header(std::uint32_t family, bool network_order) {
  Bytes h(4, 0);
  if (network_order) {
    put32(h, 0, family);
  } else {
    std::memcpy(h.data(), &family, 4);  // the capturing host's order
  }
  return h;
}

Bytes linux_sll(std::uint32_t protocol, const Bytes& packet) {
  Bytes h(16, 0);
  put16(h, 0, 0);    // packet type: to us
  put16(h, 2, 772);  // ARPHRD_LOOPBACK
  put16(h, 4, 6);    // address length
  put16(h, 14, protocol);
  return concat(h, packet);
}

Bytes linux_sll2(std::uint32_t protocol, const Bytes& packet) {
  Bytes h(20, 0);
  put16(h, 0, protocol);
  put32(h, 4, 1);    // interface index
  put16(h, 8, 772);  // ARPHRD_LOOPBACK
  h[10] = 0;         // packet type: to us
  h[11] = 6;         // address length
  return concat(h, packet);
}

Bytes vlan_tagged(const std::vector<std::uint32_t>& tag_types, std::uint32_t ethertype, const Bytes& packet) {
  Bytes f(12, 0x11);
  for (const std::uint32_t tpid : tag_types) {
    const std::size_t at = f.size();
    f.resize(at + 4);
    put16(f, at, tpid);
    put16(f, at + 2, 42);  // VLAN id 42
  }
  const std::size_t at = f.size();
  f.resize(at + 2);
  put16(f, at, ethertype);
  return concat(f, packet);
}

Bytes padded_to_ethernet_minimum(Bytes frame) {
  if (frame.size() < 60) frame.resize(60, 0);
  return frame;
}

std::vector<LinkCase> link_cases() {
  auto same = [](const Bytes& p) { return p; };
  return {
      {"Ethernet", DLT_EN10MB, [](const Bytes& p) { return padded_to_ethernet_minimum(ethernet(0x0800, p)); },
       [](const Bytes& p) { return ethernet(0x86DD, p); }},
      {"Ethernet8021Q", DLT_EN10MB, [](const Bytes& p) { return vlan_tagged({0x8100}, 0x0800, p); },
       [](const Bytes& p) { return vlan_tagged({0x8100}, 0x86DD, p); }},
      {"EthernetQinQ", DLT_EN10MB,
       [](const Bytes& p) {
         return vlan_tagged({0x88A8, 0x8100}, 0x0800, p);
       },
       [](const Bytes& p) {
         return vlan_tagged({0x88A8, 0x8100}, 0x86DD, p);
       }},
      {"LinuxCookedV1", DLT_LINUX_SLL, [](const Bytes& p) { return linux_sll(0x0800, p); },
       [](const Bytes& p) { return linux_sll(0x86DD, p); }},
      {"LinuxCookedV2", DLT_LINUX_SLL2, [](const Bytes& p) { return linux_sll2(0x0800, p); },
       [](const Bytes& p) { return linux_sll2(0x86DD, p); }},
      {"NullHostOrder", DLT_NULL, [](const Bytes& p) { return concat(bsd_family_header(2, false), p); },
       [](const Bytes& p) { return concat(bsd_family_header(30, false), p); }},  // macOS AF_INET6
      {"NullNetworkOrder", DLT_NULL, [](const Bytes& p) { return concat(bsd_family_header(2, true), p); },
       [](const Bytes& p) { return concat(bsd_family_header(24, true), p); }},  // OpenBSD AF_INET6
      {"Loop", DLT_LOOP, [](const Bytes& p) { return concat(bsd_family_header(2, true), p); },
       [](const Bytes& p) { return concat(bsd_family_header(28, true), p); }},  // FreeBSD AF_INET6
      {"Raw", DLT_RAW, same, same},
      {"Ipv4", DLT_IPV4, same, nullptr},
  };
}

// Test names carry the case name; without this gtest would print the object's bytes.
void PrintTo(const LinkCase& link, std::ostream* os) { *os << link.name; }

class LinkTypes : public PcapFiles, public ::testing::WithParamInterface<LinkCase> {};

TEST_P(LinkTypes, ReadBackTheSameDatagrams) {
  const LinkCase& link = GetParam();
  const auto sent = sample_datagrams();
  std::vector<Frame> frames;
  for (const UdpDatagram& d : sent) frames.push_back({d.time_ns, link.frame_ipv4(ipv4_udp_packet(d)), 0});
  if (link.frame_ipv6) frames.push_back({kSessionEpochNs, link.frame_ipv6(ipv6_udp_packet(12)), 0});
  write_frames(path("link.pcap"), link.dlt, frames);

  const ReadResult r = read_capture(path("link.pcap"));
  ASSERT_TRUE(r.opened) << r.error;
  EXPECT_EQ(r.link_type, link.dlt);
  EXPECT_EQ(r.datagrams, sent);
  EXPECT_EQ(r.stats.records, frames.size());
  EXPECT_EQ(r.stats.udp, sent.size());
  EXPECT_EQ(r.stats.skipped_ipv6, link.frame_ipv6 ? 1u : 0u);
  EXPECT_EQ(r.stats.skipped_other + r.stats.skipped_non_udp + r.stats.skipped_fragments, 0u);
  EXPECT_FALSE(r.stats.truncated);
}

// Frames cut at every length and with bytes flipped in their headers: each is counted
// once, as a datagram or as skipped, and nothing is read past the captured bytes (the
// sanitizer build turns an over-read into a failure).
TEST_P(LinkTypes, DamagedFramesAreCountedAndNeverOverread) {
  const LinkCase& link = GetParam();
  std::mt19937 random(7);
  std::vector<Frame> frames;
  for (const UdpDatagram& d : sample_datagrams()) {
    const Bytes whole = link.frame_ipv4(ipv4_udp_packet(d));
    const std::size_t longest = std::min<std::size_t>(whole.size(), 80);
    for (std::size_t length = 0; length <= longest; ++length) {
      Bytes cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(length));
      frames.push_back({d.time_ns, cut, static_cast<std::uint32_t>(whole.size())});
      if (!cut.empty()) {
        for (int flips = 0; flips < 3; ++flips)
          cut[random() % cut.size()] ^= static_cast<std::uint8_t>(1 + random() % 255);
        frames.push_back({d.time_ns, cut, static_cast<std::uint32_t>(whole.size())});
      }
    }
  }
  write_frames(path("damaged.pcap"), link.dlt, frames);

  const ReadResult r = read_capture(path("damaged.pcap"));
  ASSERT_TRUE(r.opened) << r.error;
  EXPECT_EQ(r.stats.records, frames.size());
  EXPECT_EQ(
      r.stats.udp + r.stats.skipped_non_udp + r.stats.skipped_fragments + r.stats.skipped_ipv6 + r.stats.skipped_other,
      r.stats.records);
  EXPECT_EQ(r.stats.udp, r.datagrams.size());
  EXPECT_FALSE(r.stats.truncated);
  for (const UdpDatagram& d : r.datagrams) EXPECT_LE(d.payload.size(), 80u);
}

INSTANTIATE_TEST_SUITE_P(Pcap, LinkTypes, ::testing::ValuesIn(link_cases()),
                         [](const ::testing::TestParamInfo<LinkCase>& test) { return test.param.name; });

TEST_F(PcapFiles, RawIpFileStoresLinktypeRaw101AndReadsAsDltRaw) {
  const UdpDatagram d = sample_datagrams()[1];
  write_frames(path("raw.pcap"), DLT_RAW, {{d.time_ns, ipv4_udp_packet(d), 0}});
  EXPECT_EQ(get_le32(file_bytes(path("raw.pcap")), 20), 101u) << "LINKTYPE_RAW in the file header";
  const ReadResult r = read_capture(path("raw.pcap"));
  ASSERT_TRUE(r.opened) << r.error;
  EXPECT_EQ(r.link_type, DLT_RAW);
  EXPECT_EQ(r.datagrams, std::vector<UdpDatagram>{d});
}

TEST_F(PcapFiles, UnsupportedLinkTypeIsRefusedByName) {
  write_frames(path("wifi.pcap"), DLT_IEEE802_11, {{kSessionEpochNs, Bytes(40, 0), 0}});
  PcapReader reader;
  std::string error;
  EXPECT_FALSE(reader.open(path("wifi.pcap"), error));
  EXPECT_EQ(error.rfind(path("wifi.pcap") + ": ", 0), 0u) << error;
  EXPECT_NE(error.find("link type 105"), std::string::npos) << error;
  EXPECT_NE(error.find("IEEE802_11"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
  UdpDatagram d;
  EXPECT_FALSE(reader.next(d));
}

// ---- pcapng -----------------------------------------------------------------------------

TEST_F(PcapFiles, PcapngFromEditcapReadsBackWithNanosecondTimes) {
  if (!tool_available("editcap")) GTEST_SKIP() << "editcap (wireshark-common) is not installed";
  const auto sent = sample_datagrams();
  write_capture(path("ns.pcap"), sent);
  const auto r = run_process({"editcap", "-F", "pcapng", path("ns.pcap"), path("ns.pcapng")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(get32(file_bytes(path("ns.pcapng")), 0), 0x0A0D0D0Au) << "a pcapng section header";
  const ReadResult back = read_capture(path("ns.pcapng"));
  ASSERT_TRUE(back.opened) << back.error;
  EXPECT_EQ(back.link_type, DLT_EN10MB);
  EXPECT_EQ(back.datagrams, sent);
  EXPECT_FALSE(back.stats.truncated);
}

TEST_F(PcapFiles, PcapngFromTsharkOfAMicrosecondSessionMatchesThePcap) {
  if (!tool_available("tshark")) GTEST_SKIP() << "tshark is not installed";
  const std::string session = std::string(CURTAIN_SESSIONS_DIR) + "/armsup.tuio.pcap";
  const auto r =
      run_process({"tshark", "-r", session, "-w", path("tuio.pcapng"), "-F", "pcapng"}, std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ReadResult from_pcap = read_capture(session);
  const ReadResult from_pcapng = read_capture(path("tuio.pcapng"));
  ASSERT_TRUE(from_pcap.opened && from_pcapng.opened) << from_pcap.error << from_pcapng.error;
  ASSERT_FALSE(from_pcap.datagrams.empty());
  EXPECT_EQ(from_pcapng.datagrams, from_pcap.datagrams);
}

TEST_F(PcapFiles, TruncatedPcapngReplaysItsValidPrefix) {
  if (!tool_available("editcap")) GTEST_SKIP() << "editcap (wireshark-common) is not installed";
  const auto sent = sample_datagrams();
  write_capture(path("cut.pcap"), sent);
  ASSERT_EQ(run_process({"editcap", "-F", "pcapng", path("cut.pcap"), path("whole.pcapng")}).exit_code, 0);
  Bytes bytes = file_bytes(path("whole.pcapng"));
  bytes.resize(bytes.size() - 5);  // inside the last packet block
  write_bytes(path("cut.pcapng"), bytes);
  const ReadResult r = read_capture(path("cut.pcapng"));
  ASSERT_TRUE(r.opened) << r.error;
  EXPECT_EQ(r.datagrams, std::vector<UdpDatagram>(sent.begin(), sent.end() - 1));
  EXPECT_TRUE(r.stats.truncated);
  EXPECT_EQ(
      r.warning.rfind(
          path("cut.pcapng") + ": truncated or corrupt after record " + std::to_string(sent.size() - 1) + ": ", 0),
      0u)
      << r.warning;
}

// ---- Other traffic and malformed frames -------------------------------------------------

TEST_F(PcapFiles, OtherTrafficAndMalformedFramesAreSkippedAndCounted) {
  const UdpDatagram first =
      datagram(kSessionEpochNs + 1, kLoopback, 40000, kLoopback, 12345, osc_message("/first", {1}));
  const UdpDatagram last =
      datagram(kSessionEpochNs + 99, kLoopback, 40000, kLoopback, 12345, osc_message("/last", {2}));
  const UdpDatagram big = datagram(kSessionEpochNs + 50, kLoopback, 40000, kLoopback, 3333, Bytes(100, 0x33));

  Ipv4Shape tcp;
  tcp.protocol = 6;
  Ipv4Shape icmp;
  icmp.protocol = 1;
  Ipv4Shape first_fragment;
  first_fragment.flags_and_offset = 0x2000;  // MF
  Ipv4Shape last_fragment;
  last_fragment.flags_and_offset = 0x0010;  // offset 128 bytes, no MF
  Ipv4Shape with_options;
  with_options.header_words = 6;
  Ipv4Shape trailing_bytes;
  trailing_bytes.udp_length_shortfall = 4;
  Ipv4Shape bad_header_length;
  bad_header_length.header_words = 4;

  Bytes udp_length_too_small = ipv4_udp_packet(first);
  put16(udp_length_too_small, 24, 4);
  Bytes cut_ip_header = ipv4_udp_packet(first);
  cut_ip_header.resize(16);
  Bytes ip_total_below_header = ipv4_udp_packet(first);
  put16(ip_total_below_header, 2, 12);
  Bytes big_frame = ethernet(0x0800, ipv4_udp_packet(big));
  const auto big_length = static_cast<std::uint32_t>(big_frame.size());
  big_frame.resize(14 + 20 + 8 + 60);  // the snapshot length cut it after 60 payload bytes
  UdpDatagram big_as_captured = big;
  big_as_captured.payload.resize(60);
  UdpDatagram with_options_read = first;
  with_options_read.time_ns = kSessionEpochNs + 30;
  UdpDatagram trailing_read = first;
  trailing_read.time_ns = kSessionEpochNs + 40;

  const std::vector<Frame> frames = {
      {first.time_ns, ethernet(0x0800, ipv4_udp_packet(first)), 0},
      {kSessionEpochNs + 2, ethernet(0x86DD, ipv6_udp_packet(20)), 0},
      {kSessionEpochNs + 3, ethernet(0x0800, ipv4_udp_packet(first, tcp)), 0},
      {kSessionEpochNs + 4, ethernet(0x0800, ipv4_packet_with_protocol(1, 8)), 0},
      {kSessionEpochNs + 5, ethernet(0x0800, ipv4_udp_packet(first, icmp)), 0},
      {kSessionEpochNs + 6, ethernet(0x0800, ipv4_udp_packet(first, first_fragment)), 0},
      {kSessionEpochNs + 7, ethernet(0x0800, ipv4_udp_packet(first, last_fragment)), 0},
      {kSessionEpochNs + 8, ethernet(0x0806, Bytes(28, 0)), 0},  // ARP
      {kSessionEpochNs + 9, Bytes(10, 0), 0},                    // shorter than Ethernet
      {kSessionEpochNs + 10, ethernet(0x0800, ipv4_udp_packet(first, bad_header_length)), 0},
      {kSessionEpochNs + 11, ethernet(0x0800, udp_length_too_small), 0},
      {kSessionEpochNs + 12, ethernet(0x0800, cut_ip_header), 0},
      {kSessionEpochNs + 13, ethernet(0x0800, ip_total_below_header), 0},
      {kSessionEpochNs + 14, ethernet(0x0800, ipv6_udp_packet(4)), 0},  // says IPv4, is not
      {kSessionEpochNs + 15, vlan_tagged({0x8100}, 0x0800, Bytes{}), 0},
      {kSessionEpochNs + 16, Bytes(14, 0), 0},  // Ethernet header, no IP packet at all
      {with_options_read.time_ns, ethernet(0x0800, ipv4_udp_packet(first, with_options)), 0},
      {trailing_read.time_ns, ethernet(0x0800, ipv4_udp_packet(first, trailing_bytes)), 0},
      {big.time_ns, big_frame, big_length},
      {last.time_ns, ethernet(0x0800, ipv4_udp_packet(last)), 0},
  };
  write_frames(path("mixed.pcap"), DLT_EN10MB, frames);

  const ReadResult r = read_capture(path("mixed.pcap"));
  ASSERT_TRUE(r.opened) << r.error;
  const std::vector<UdpDatagram> expected = {first, with_options_read, trailing_read, big_as_captured, last};
  EXPECT_EQ(r.datagrams, expected);
  EXPECT_EQ(r.stats.records, frames.size());
  EXPECT_EQ(r.stats.udp, expected.size());
  EXPECT_EQ(r.stats.skipped_ipv6, 1u);
  EXPECT_EQ(r.stats.skipped_non_udp, 3u);    // TCP, ICMP, ICMP
  EXPECT_EQ(r.stats.skipped_fragments, 2u);  // first (MF) and last (offset) fragment
  EXPECT_EQ(r.stats.skipped_other, 9u);      // ARP, short frames, bad headers and lengths
  EXPECT_FALSE(r.stats.truncated);
  EXPECT_EQ(r.warning, "");
}

// ---- Damaged and wrong files ------------------------------------------------------------

TEST_F(PcapFiles, TruncatedFileReplaysItsValidPrefixAtEveryCutOffset) {
  const auto all = sample_datagrams();
  const std::vector<UdpDatagram> sent(all.begin(), all.begin() + 5);
  write_capture(path("whole.pcap"), sent);
  const Bytes whole = file_bytes(path("whole.pcap"));
  std::vector<std::size_t> record_ends;
  std::size_t end = 24;
  for (const UdpDatagram& d : sent) record_ends.push_back(end += 16 + 14 + 20 + 8 + d.payload.size());
  ASSERT_EQ(end, whole.size());

  const std::string cut_path = path("cut.pcap");
  for (std::size_t cut = 24; cut < whole.size(); ++cut) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut));
    write_bytes(cut_path, Bytes(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(cut)));
    const ReadResult r = read_capture(cut_path);
    ASSERT_TRUE(r.opened) << r.error;
    const auto complete = static_cast<std::size_t>(
        std::count_if(record_ends.begin(), record_ends.end(), [cut](std::size_t e) { return e <= cut; }));
    ASSERT_EQ(r.datagrams,
              std::vector<UdpDatagram>(sent.begin(), sent.begin() + static_cast<std::ptrdiff_t>(complete)));
    const bool at_boundary = cut == 24 || std::find(record_ends.begin(), record_ends.end(), cut) != record_ends.end();
    EXPECT_EQ(r.stats.truncated, !at_boundary);
    if (at_boundary) {
      EXPECT_EQ(r.warning, "");
    } else {
      EXPECT_EQ(r.warning.rfind(cut_path + ": truncated or corrupt after record " + std::to_string(complete) + ": ", 0),
                0u)
          << r.warning;
      EXPECT_EQ(r.warning.find('\n'), std::string::npos);
    }
  }
}

TEST_F(PcapFiles, FileCutInsideItsHeaderIsNotACapture) {
  write_capture(path("whole.pcap"), sample_datagrams());
  const Bytes whole = file_bytes(path("whole.pcap"));
  for (const std::size_t cut : {1u, 4u, 23u}) {
    write_bytes(path("cut.pcap"), Bytes(whole.begin(), whole.begin() + cut));
    const ReadResult r = read_capture(path("cut.pcap"));
    EXPECT_FALSE(r.opened);
    EXPECT_EQ(r.error.rfind(path("cut.pcap") + ": not a readable pcap or pcapng capture: ", 0), 0u) << r.error;
  }
}

TEST_F(PcapFiles, CorruptRecordLengthStopsReadingWithAWarning) {
  const auto sent = sample_datagrams();
  write_capture(path("whole.pcap"), sent);
  Bytes bytes = file_bytes(path("whole.pcap"));
  // The third record's captured length: far beyond any snapshot length.
  const std::size_t third = 24 + 2 * 16 + 2 * (14 + 20 + 8) + sent[0].payload.size() + sent[1].payload.size();
  ASSERT_EQ(get_le32(bytes, third + 8), 14 + 20 + 8 + sent[2].payload.size());
  put32(bytes, third + 8, 0x7FFFFFF0);
  write_bytes(path("corrupt.pcap"), bytes);

  const ReadResult r = read_capture(path("corrupt.pcap"));
  ASSERT_TRUE(r.opened) << r.error;
  EXPECT_EQ(r.datagrams, std::vector<UdpDatagram>(sent.begin(), sent.begin() + 2));
  EXPECT_TRUE(r.stats.truncated);
  EXPECT_EQ(r.warning.rfind(path("corrupt.pcap") + ": truncated or corrupt after record 2: ", 0), 0u) << r.warning;
}

TEST_F(PcapFiles, FilesThatAreNotCapturesFailToOpenWithAMessageNamingThem) {
  write_bytes(path("empty.pcap"), {});
  const std::string text = "# not a capture\nhello, world\n";
  write_bytes(path("text.pcap"), Bytes(text.begin(), text.end()));
  std::mt19937 random(20260101);
  Bytes noise(4096);
  for (auto& b : noise) b = static_cast<std::uint8_t>(random());
  write_bytes(path("random.pcap"), noise);
  fs::create_directory(path("directory.pcap"));

  const std::map<std::string, std::string> expected_reason = {
      {"missing.pcap", "No such file or directory"},
      {"empty.pcap", "empty file"},
      {"text.pcap", "not a readable pcap or pcapng capture"},
      {"random.pcap", "not a readable pcap or pcapng capture"},
      {"directory.pcap", "is a directory"},
  };
  for (const auto& [file, reason] : expected_reason) {
    SCOPED_TRACE(file);
    PcapReader reader;
    std::string error;
    EXPECT_FALSE(reader.open(path(file), error));
    EXPECT_EQ(error.rfind(path(file) + ": ", 0), 0u) << error;
    EXPECT_NE(error.find(reason), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    UdpDatagram d;
    EXPECT_FALSE(reader.next(d));
    EXPECT_EQ(reader.stats().records, 0u);
  }
}

TEST_F(PcapFiles, AReaderCanBeReopenedOnAnotherFile) {
  const auto sent = sample_datagrams();
  write_capture(path("a.pcap"), sent);
  write_capture(path("b.pcap"), {sent[2]});
  PcapReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(path("a.pcap"), error)) << error;
  UdpDatagram d;
  ASSERT_TRUE(reader.next(d));
  ASSERT_TRUE(reader.open(path("b.pcap"), error)) << error;
  EXPECT_EQ(reader.stats().records, 0u);
  ASSERT_TRUE(reader.next(d));
  EXPECT_EQ(d, sent[2]);
  EXPECT_FALSE(reader.next(d));
}

// ---- Origin marker ----------------------------------------------------------------------

TEST(OriginMarker, IsAnOscMessageToAndFromPortNine) {
  const std::int64_t origin = kSessionEpochNs + 987'654'321;
  const UdpDatagram m = make_origin_marker(origin, kLoopback);
  EXPECT_EQ(m.src_port, kMarkerPort);
  EXPECT_EQ(m.dst_port, 9);
  EXPECT_EQ(m.src_addr, kLoopback);
  EXPECT_EQ(m.dst_addr, kLoopback);
  EXPECT_EQ(m.time_ns, origin);
  const std::string head(m.payload.begin(), m.payload.begin() + 20);
  EXPECT_EQ(head, std::string("/curtain/origin\0,hs\0", 20));
  std::uint64_t encoded = 0;
  for (std::size_t i = 20; i < 28; ++i) encoded = (encoded << 8) | m.payload[i];
  EXPECT_EQ(static_cast<std::int64_t>(encoded), origin) << "int64, big-endian";
  const std::string version(reinterpret_cast<const char*>(m.payload.data() + 28));
  EXPECT_EQ(version.rfind("curtain ", 0), 0u) << version;
  EXPECT_EQ(m.payload.size(), 28 + (version.size() / 4 + 1) * 4) << "padded OSC string, nothing after";
  EXPECT_EQ(parse_origin_marker(m), origin);
}

TEST(OriginMarker, CarriesTheListeningSettingsAndStillReadsTheOlderForm) {
  const UdpDatagram m = make_origin_marker(kSessionEpochNs, kLoopback, "osc.ports=[9000, 7110]");
  const std::string head(m.payload.begin(), m.payload.begin() + 24);
  EXPECT_EQ(head, std::string("/curtain/origin\0,hss\0\0\0\0", 24));
  const auto read = read_origin_marker(m);
  ASSERT_TRUE(read);
  EXPECT_EQ(read->origin_ns, kSessionEpochNs);
  EXPECT_EQ(read->listening, "osc.ports=[9000, 7110]");
  EXPECT_EQ(parse_origin_marker(m), kSessionEpochNs);
  const auto older = read_origin_marker(make_origin_marker(kSessionEpochNs, kLoopback));
  ASSERT_TRUE(older);
  EXPECT_EQ(older->listening, "");
  UdpDatagram cut = m;
  cut.payload.resize(cut.payload.size() - 4);  // the listening string's end is gone
  EXPECT_FALSE(read_origin_marker(cut));
}

TEST(OriginMarker, RoundTripsAnyOrigin) {
  for (const std::int64_t origin : {std::int64_t{0}, std::int64_t{1}, kSessionEpochNs, std::int64_t{-5},
                                    std::numeric_limits<std::int64_t>::max()}) {
    EXPECT_EQ(parse_origin_marker(make_origin_marker(origin, ipv4(10, 1, 2, 3))), origin);
  }
}

TEST_F(PcapFiles, OriginMarkerSurvivesAFileRoundTrip) {
  const UdpDatagram marker = make_origin_marker(kSessionEpochNs + 42, kLoopback);
  write_capture(path("marker.pcap"), {marker, sample_datagrams()[1]});
  const ReadResult r = read_capture(path("marker.pcap"));
  ASSERT_EQ(r.datagrams.size(), 2u);
  EXPECT_EQ(parse_origin_marker(r.datagrams[0]), kSessionEpochNs + 42);
  EXPECT_EQ(parse_origin_marker(r.datagrams[1]), std::nullopt);
}

TEST(OriginMarker, RejectsLookAlikes) {
  const UdpDatagram good = make_origin_marker(kSessionEpochNs, kLoopback);
  ASSERT_TRUE(parse_origin_marker(good));
  const std::size_t version_at = 28;

  std::vector<std::pair<std::string, std::function<void(UdpDatagram&)>>> changes = {
      {"source port", [](UdpDatagram& d) { d.src_port = 10; }},
      {"destination port", [](UdpDatagram& d) { d.dst_port = 12345; }},
      {"addresses differ", [](UdpDatagram& d) { d.dst_addr = ipv4(127, 0, 0, 2); }},
      {"empty payload", [](UdpDatagram& d) { d.payload.clear(); }},
      {"other address pattern", [](UdpDatagram& d) { d.payload[9] = 'O'; }},
      {"address not terminated", [](UdpDatagram& d) { d.payload[15] = 'x'; }},
      {"type tags ,ht", [](UdpDatagram& d) { d.payload[18] = 't'; }},
      {"type tags ,hss", [](UdpDatagram& d) { d.payload[19] = 's'; }},
      {"type tags ,is", [](UdpDatagram& d) { d.payload[17] = 'i'; }},
      {"no version string", [=](UdpDatagram& d) { d.payload.resize(version_at); }},
      {"cut inside the int64", [](UdpDatagram& d) { d.payload.resize(24); }},
      {"version not terminated", [](UdpDatagram& d) { std::fill(d.payload.begin() + 28, d.payload.end(), 'v'); }},
      {"non-zero padding", [](UdpDatagram& d) { d.payload.back() = 1; }},
      {"bytes after the message", [](UdpDatagram& d) { d.payload.insert(d.payload.end(), 4, 0); }},
      {"an ordinary message to port 9",
       [](UdpDatagram& d) {
         d.payload = osc_message("/curtain/origin", {1, 2});
       }},
  };
  for (const auto& [what, change] : changes) {
    UdpDatagram d = good;
    change(d);
    EXPECT_EQ(parse_origin_marker(d), std::nullopt) << what;
  }
}

// ---- The shipped session recordings -----------------------------------------------------

struct SessionRow {
  std::string file;
  std::string dialect;
  std::size_t packets = 0;
  std::size_t bytes = 0;
  double first_s = 0, last_s = 0;
};

// The per-file tables of tests/data/sessions/README.md.
std::vector<SessionRow> session_rows() {
  const std::string readme = curtain::testing::read_file(std::string(CURTAIN_SESSIONS_DIR) + "/README.md");
  const std::regex row(R"(\| `([a-z0-9.]+\.pcap)` \| (\w+) \| (\d+) \| (\d+) \| ([\d.]+)-([\d.]+) )");
  std::vector<SessionRow> rows;
  for (auto it = std::sregex_iterator(readme.begin(), readme.end(), row); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    rows.push_back({m[1], m[2], std::stoul(m[3]), std::stoul(m[4]), std::stod(m[5]), std::stod(m[6])});
  }
  return rows;
}

TEST(Sessions, EveryShippedSessionYieldsThePacketCountOfItsReadmeAllToItsDialectPort) {
  const std::map<std::string, std::uint16_t> dialect_port = {
      {"synapse", 12345}, {"osceleton", 7110}, {"tuio", 3333}, {"kinectv2osc", 12345}};
  const auto rows = session_rows();
  ASSERT_EQ(rows.size(), 12u) << "three sequences in four dialects";

  std::size_t pcaps_on_disk = 0;
  for (const auto& entry : fs::directory_iterator(CURTAIN_SESSIONS_DIR)) {
    if (entry.path().extension() != ".pcap") continue;
    ++pcaps_on_disk;
    const auto name = entry.path().filename().string();
    EXPECT_TRUE(std::any_of(rows.begin(), rows.end(), [&](const SessionRow& r) { return r.file == name; }))
        << name << " is not described in README.md";
  }
  EXPECT_EQ(pcaps_on_disk, rows.size());

  for (const SessionRow& row : rows) {
    SCOPED_TRACE(row.file);
    const std::string file = std::string(CURTAIN_SESSIONS_DIR) + "/" + row.file;
    ASSERT_TRUE(dialect_port.count(row.dialect)) << row.dialect;
    EXPECT_EQ(fs::file_size(file), row.bytes);
    const ReadResult r = read_capture(file);
    ASSERT_TRUE(r.opened) << r.error;
    EXPECT_EQ(r.link_type, DLT_EN10MB);
    ASSERT_EQ(r.datagrams.size(), row.packets);
    EXPECT_EQ(r.stats.records, row.packets);
    EXPECT_FALSE(r.stats.truncated) << r.warning;
    std::int64_t previous = 0;
    for (const UdpDatagram& d : r.datagrams) {
      EXPECT_EQ(d.dst_port, dialect_port.at(row.dialect));
      EXPECT_EQ(d.src_addr, kLoopback);
      EXPECT_EQ(d.dst_addr, kLoopback);
      EXPECT_FALSE(d.payload.empty());
      EXPECT_GE(d.time_ns, previous) << "in time order";
      previous = d.time_ns;
    }
    // The README gives session times to the millisecond.
    const double first_s = static_cast<double>(r.datagrams.front().time_ns - kSessionEpochNs) * 1e-9;
    const double last_s = static_cast<double>(r.datagrams.back().time_ns - kSessionEpochNs) * 1e-9;
    EXPECT_NEAR(first_s, row.first_s, 0.0006);
    EXPECT_NEAR(last_s, row.last_s, 0.0006);
  }
}

}  // namespace
}  // namespace curtain::pcap
