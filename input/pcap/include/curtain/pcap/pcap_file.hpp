// pcap recording and replay of UDP datagrams (docs/architecture.md, Recording and replay),
// through Debian's libpcap.
// Files written here are classic pcap with nanosecond timestamps, Ethernet link type and
// synthesised IPv4 + UDP headers carrying the real addresses and ports, so tcpdump,
// tshark and Wireshark read them as they are.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace curtain::pcap {

struct UdpDatagram {
  std::int64_t time_ns = 0;    // absolute: ns since the Unix epoch, as in the pcap record
  std::uint32_t src_addr = 0;  // IPv4, host order
  std::uint16_t src_port = 0;
  std::uint32_t dst_addr = 0;
  std::uint16_t dst_port = 0;
  std::vector<std::uint8_t> payload;
  bool operator==(const UdpDatagram&) const = default;
};

class PcapWriter {
 public:
  PcapWriter();
  ~PcapWriter();  // closes (and so flushes) the file
  PcapWriter(const PcapWriter&) = delete;
  PcapWriter& operator=(const PcapWriter&) = delete;

  // Creates (truncates) `path`: the caller decides whether an existing file may go
  // (curtain run rotates it first). False with `error` set when it cannot.
  bool open(const std::string& path, std::string& error);
  bool is_open() const;
  // Appends one record. Not thread-safe: one writer thread. Classic pcap stores unsigned
  // 32-bit seconds, so time_ns has to lie between 1970 and 2106.
  void write(const UdpDatagram& d);
  // Pushes buffered records to the file (the app calls it at least once a second and
  // on shutdown; the writer itself after every 4096 records), so a killed process
  // leaves a valid prefix.
  void flush();
  void close();
  // Records in the file. After a write error (disk full, a file-size limit) the writer
  // has cut the file back to its last whole record and closed it: failed() is true,
  // records() counts the records that are in it, and not_written() every record handed
  // to write() that is not (those cut off, and every later one).
  std::uint64_t records() const;
  bool failed() const;
  std::uint64_t not_written() const;
  // Size of the file once flushed, bytes: what --record's rotation by size counts.
  std::uint64_t bytes() const;
  // Datagrams not written because their payload (over 65507 bytes) cannot be one IPv4
  // UDP datagram.
  std::uint64_t skipped_oversize() const;
  // "" or one line saying why writing failed (disk full, ...).
  const std::string& error() const;

 private:
  void fail(int error_number);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct ReadStats {
  std::uint64_t records = 0;            // records read
  std::uint64_t udp = 0;                // UDP/IPv4 datagrams returned by next()
  std::uint64_t skipped_non_udp = 0;    // IPv4 but not UDP (TCP, ICMP, ...)
  std::uint64_t skipped_fragments = 0;  // fragmented IPv4
  std::uint64_t skipped_ipv6 = 0;
  std::uint64_t skipped_other = 0;  // other ethertypes, short or malformed headers
  bool truncated = false;           // the file ended inside a record or was corrupt
};

class PcapReader {
 public:
  PcapReader();
  ~PcapReader();
  PcapReader(const PcapReader&) = delete;
  PcapReader& operator=(const PcapReader&) = delete;

  // Opens a pcap or pcapng file with nanosecond timestamps. Link types: Ethernet, Linux
  // cooked (SLL and SLL2), BSD loopback/null, raw IPv4. False with a clear `error` when
  // the file does not exist, is not a capture, or has an unsupported link type.
  bool open(const std::string& path, std::string& error);
  // The same from bytes in memory (a copy is kept); `name` stands for the file in
  // messages. Used by the pcap fuzzer, which must not touch the disk per input.
  bool open_memory(const std::uint8_t* bytes, std::size_t size, const std::string& name, std::string& error);
  // The next UDP/IPv4 datagram in file order. False at the end of the file, or at a
  // truncated or corrupt tail (then stats().truncated is true and warning() says so).
  bool next(UdpDatagram& out);
  const ReadStats& stats() const;
  // "" or one line describing why reading stopped early.
  const std::string& warning() const;
  int link_type() const;  // DLT_* of the file

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The marker curtain writes as the first record of a recording: an ordinary UDP datagram
// to and from port 9 (discard) whose payload is the OSC message
// `/curtain/origin ,hs <origin_ns> <version text>`. Its value is the wall-clock instant
// (ns since the Unix epoch) of the live run's sim time 0, so a replay's sim time equals
// the live run's. Other tools show it as one more UDP packet.
inline constexpr std::uint16_t kMarkerPort = 9;
UdpDatagram make_origin_marker(std::int64_t origin_ns, std::uint32_t address);
// The same with a third argument, `,hss`: the settings the run listened with, as a config
// assignment ("osc.ports=[12345, 7110, 3333]"), so a replay listens on the same ports.
UdpDatagram make_origin_marker(std::int64_t origin_ns, std::uint32_t address, std::string_view listening);
struct OriginMarker {
  std::int64_t origin_ns = 0;
  std::string listening;  // "" in markers without it (curtain before 0.1.0's rotation)
};
// The marker's contents if `d` is such a marker (either form).
std::optional<OriginMarker> read_origin_marker(const UdpDatagram& d);
// The origin if `d` is such a marker.
std::optional<std::int64_t> parse_origin_marker(const UdpDatagram& d);

}  // namespace curtain::pcap
