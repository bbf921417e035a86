// pcap recording and replay of UDP datagrams through libpcap (docs/architecture.md,
// Recording and replay).
//
// The writer frames each datagram the way a Linux `tcpdump -i lo` capture does (Ethernet
// with zero MACs, then IPv4 and UDP with valid checksums), so every capture tool reads the
// file. The reader undoes any of the link layers a venue capture may carry and keeps only
// whole UDP/IPv4 datagrams; everything else is counted, never fatal.
#include "curtain/pcap/pcap_file.hpp"

#include <pcap/pcap.h>
#include <sys/stat.h>

#include <stdio_ext.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <span>
#include <string_view>

#include "curtain/input/osc_encode.hpp"

#ifndef CURTAIN_VERSION_TEXT
#define CURTAIN_VERSION_TEXT "curtain"
#endif

namespace curtain::pcap {
namespace {

using Bytes = std::span<const std::uint8_t>;

constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

// Header sizes and fields of the encapsulations read and written here.
constexpr std::size_t kEthernetHeaderBytes = 14;  // dst MAC, src MAC, EtherType
constexpr std::size_t kEthernetTypeOffset = 12;
constexpr std::size_t kVlanTagBytes = 4;          // TCI + inner EtherType
constexpr std::size_t kMaxVlanTags = 2;           // 802.1ad outer + 802.1Q inner
constexpr std::size_t kLinuxSllHeaderBytes = 16;  // cooked v1; protocol at 14
constexpr std::size_t kLinuxSllProtocolOffset = 14;
constexpr std::size_t kLinuxSll2HeaderBytes = 20;  // cooked v2; protocol at 0
constexpr std::size_t kLinuxSll2ProtocolOffset = 0;
constexpr std::size_t kBsdLoopbackHeaderBytes = 4;  // address family, 32 bits
constexpr std::size_t kIpv4MinHeaderBytes = 20;
constexpr std::size_t kUdpHeaderBytes = 8;
constexpr std::size_t kMaxIpv4PacketBytes = 65535;  // the 16-bit total length
constexpr std::size_t kMaxUdpPayloadBytes = kMaxIpv4PacketBytes - kIpv4MinHeaderBytes - kUdpHeaderBytes;  // 65507

constexpr std::uint16_t kEtherTypeIpv4 = 0x0800;
constexpr std::uint16_t kEtherTypeIpv6 = 0x86DD;
constexpr std::uint16_t kEtherTypeVlan = 0x8100;         // 802.1Q
constexpr std::uint16_t kEtherTypeServiceVlan = 0x88A8;  // 802.1ad (QinQ outer tag)
constexpr std::uint16_t kEtherTypeLegacyQinQ = 0x9100;   // pre-802.1ad QinQ

constexpr std::uint8_t kIpv4VersionAndMinHeader = 0x45;  // version 4, IHL 5 words
constexpr std::uint8_t kIpv4DefaultTtl = 64;
constexpr std::uint16_t kIpv4DontFragment = 0x4000;
constexpr std::uint16_t kIpv4MoreFragments = 0x2000;
constexpr std::uint16_t kIpv4FragmentOffsetMask = 0x1FFF;
constexpr std::uint8_t kIpProtocolUdp = 17;

// BSD loopback address families. AF_INET is 2 everywhere; AF_INET6 differs per OS
// (Linux 10, NetBSD/OpenBSD 24, FreeBSD 28, macOS 30).
constexpr std::uint32_t kBsdFamilyInet = 2;
constexpr std::array<std::uint32_t, 4> kBsdFamiliesInet6 = {10, 24, 28, 30};

// LINKTYPE_RAW as stored in the file. libpcap maps it to DLT_RAW (12 on Linux) when
// reading, so this only matters if a libpcap build hands the file value through.
constexpr int kLinkTypeRawInFile = 101;

// tcpdump's default snapshot length (libpcap's MAXIMUM_SNAPLEN). 65535 would not hold the
// largest IPv4 datagram plus its Ethernet header, and a capture tool truncates records
// longer than the file's snapshot length.
constexpr int kWriteSnapshotLength = 262144;

// The origin marker's OSC message (parse_origin_marker checks each part).
constexpr std::string_view kOriginOscAddress = "/curtain/origin";
constexpr std::string_view kOriginOscTypeTags = ",hs";
constexpr std::string_view kOriginOscTypeTagsWithListening = ",hss";
constexpr std::string_view kOriginVersionText = CURTAIN_VERSION_TEXT;

// Big-endian loads. Every caller has checked that the field lies inside `bytes`.
std::uint16_t load_be16(Bytes bytes, std::size_t offset) {
  return static_cast<std::uint16_t>((bytes[offset] << 8) | bytes[offset + 1]);
}

std::uint32_t load_be32(Bytes bytes, std::size_t offset) {
  return (std::uint32_t{bytes[offset]} << 24) | (std::uint32_t{bytes[offset + 1]} << 16) |
         (std::uint32_t{bytes[offset + 2]} << 8) | std::uint32_t{bytes[offset + 3]};
}

std::uint32_t load_le32(Bytes bytes, std::size_t offset) {
  return std::uint32_t{bytes[offset]} | (std::uint32_t{bytes[offset + 1]} << 8) |
         (std::uint32_t{bytes[offset + 2]} << 16) | (std::uint32_t{bytes[offset + 3]} << 24);
}

// Big-endian stores into a buffer the caller has sized.
void store_be16(std::uint8_t* at, std::uint16_t value) {
  at[0] = static_cast<std::uint8_t>(value >> 8);
  at[1] = static_cast<std::uint8_t>(value);
}

void store_be32(std::uint8_t* at, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) at[i] = static_cast<std::uint8_t>(value >> (24 - 8 * i));
}

// The Internet checksum (RFC 1071): the ones' complement of the ones' complement sum of
// 16-bit big-endian words. Only the last block added may have an odd length.
class InternetChecksum {
 public:
  void add(Bytes bytes) {
    std::size_t i = 0;
    for (; i + 1 < bytes.size(); i += 2) sum_ += load_be16(bytes, i);
    if (i < bytes.size()) sum_ += std::uint64_t{bytes[i]} << 8;  // zero-padded last byte
  }
  std::uint16_t result() const {
    std::uint64_t folded = sum_;
    while (folded >> 16) folded = (folded & 0xFFFF) + (folded >> 16);
    return static_cast<std::uint16_t>(~folded & 0xFFFF);
  }

 private:
  std::uint64_t sum_ = 0;
};

// Frames `d` as Ethernet (zero MACs) + IPv4 + UDP into `frame`.
void build_ethernet_frame(const UdpDatagram& d, std::uint16_t ip_id, std::vector<std::uint8_t>& frame) {
  constexpr std::size_t ip_at = kEthernetHeaderBytes;
  constexpr std::size_t udp_at = ip_at + kIpv4MinHeaderBytes;
  constexpr std::size_t payload_at = udp_at + kUdpHeaderBytes;
  const std::size_t udp_length = kUdpHeaderBytes + d.payload.size();
  const std::size_t ip_length = kIpv4MinHeaderBytes + udp_length;

  frame.assign(payload_at, 0);  // zero MACs, zero checksums until computed
  frame.insert(frame.end(), d.payload.begin(), d.payload.end());
  std::uint8_t* bytes = frame.data();

  store_be16(bytes + kEthernetTypeOffset, kEtherTypeIpv4);

  std::uint8_t* ip = bytes + ip_at;
  ip[0] = kIpv4VersionAndMinHeader;
  ip[1] = 0;  // DSCP/ECN
  store_be16(ip + 2, static_cast<std::uint16_t>(ip_length));
  store_be16(ip + 4, ip_id);
  store_be16(ip + 6, kIpv4DontFragment);  // as Linux sends UDP: DF, never fragmented here
  ip[8] = kIpv4DefaultTtl;
  ip[9] = kIpProtocolUdp;
  store_be32(ip + 12, d.src_addr);
  store_be32(ip + 16, d.dst_addr);
  InternetChecksum ip_sum;
  ip_sum.add(Bytes(ip, kIpv4MinHeaderBytes));
  store_be16(ip + 10, ip_sum.result());

  std::uint8_t* udp = bytes + udp_at;
  store_be16(udp + 0, d.src_port);
  store_be16(udp + 2, d.dst_port);
  store_be16(udp + 4, static_cast<std::uint16_t>(udp_length));
  // UDP checksum over the pseudo-header (addresses, protocol, UDP length), the header
  // with a zero checksum field, and the payload (RFC 768).
  std::array<std::uint8_t, 12> pseudo_header{};
  store_be32(pseudo_header.data(), d.src_addr);
  store_be32(pseudo_header.data() + 4, d.dst_addr);
  pseudo_header[9] = kIpProtocolUdp;
  store_be16(pseudo_header.data() + 10, static_cast<std::uint16_t>(udp_length));
  InternetChecksum udp_sum;
  udp_sum.add(pseudo_header);
  udp_sum.add(Bytes(udp, udp_length));
  const std::uint16_t udp_checksum = udp_sum.result();
  // A computed 0 goes on the wire as 0xFFFF: 0 would mean "no checksum".
  store_be16(udp + 6, udp_checksum == 0 ? std::uint16_t{0xFFFF} : udp_checksum);
}

// libpcap reads "-" as stdin and writes it as stdout; here it is an ordinary file name.
std::string libpcap_path(const std::string& path) { return path == "-" ? "./-" : path; }

// libpcap prefixes some messages with the file name; ours already start with it.
std::string without_path_prefix(std::string message, const std::string& path) {
  const std::string prefix = path + ": ";
  if (message.starts_with(prefix)) message.erase(0, prefix.size());
  return message;
}

struct PcapHandleCloser {
  void operator()(pcap_t* handle) const { pcap_close(handle); }
};
struct PcapDumperCloser {
  void operator()(pcap_dumper_t* dumper) const { pcap_dump_close(dumper); }
};
using PcapHandle = std::unique_ptr<pcap_t, PcapHandleCloser>;
using PcapDumper = std::unique_ptr<pcap_dumper_t, PcapDumperCloser>;

// What one captured frame turned out to be.
enum class FrameKind { udp, non_udp, fragment, ipv6, other };

// The link layers the reader understands, each mapped from one or more DLT_ values.
enum class LinkLayer { ethernet, linux_sll, linux_sll2, bsd_loopback, raw_ip, raw_ipv4 };

std::optional<LinkLayer> link_layer_of(int dlt) {
  switch (dlt) {
    case DLT_EN10MB:
      return LinkLayer::ethernet;
    case DLT_LINUX_SLL:
      return LinkLayer::linux_sll;
#ifdef DLT_LINUX_SLL2
    case DLT_LINUX_SLL2:
      return LinkLayer::linux_sll2;
#endif
    case DLT_NULL:
    case DLT_LOOP:
      return LinkLayer::bsd_loopback;
    case DLT_RAW:
    case kLinkTypeRawInFile:
      return LinkLayer::raw_ip;
#ifdef DLT_IPV4
    case DLT_IPV4:
      return LinkLayer::raw_ipv4;
#endif
    default:
      return std::nullopt;
  }
}

// An IPv4 packet (starting at its header; `packet` may carry link padding after it).
FrameKind decode_ipv4(Bytes packet, UdpDatagram& out) {
  if (packet.size() < kIpv4MinHeaderBytes || (packet[0] >> 4) != 4) return FrameKind::other;
  const std::size_t header_bytes = std::size_t{packet[0] & 0x0Fu} * 4;
  const std::size_t total_length = load_be16(packet, 2);
  if (header_bytes < kIpv4MinHeaderBytes || header_bytes > packet.size() || total_length < header_bytes) {
    return FrameKind::other;
  }
  const std::uint16_t flags_and_offset = load_be16(packet, 6);
  if ((flags_and_offset & kIpv4MoreFragments) != 0 || (flags_and_offset & kIpv4FragmentOffsetMask) != 0) {
    return FrameKind::fragment;  // a piece of a datagram: never a whole OSC packet
  }
  if (packet[9] != kIpProtocolUdp) return FrameKind::non_udp;

  // Bytes past total_length are link padding (Ethernet pads short frames to 60 bytes);
  // a total_length past the captured bytes means the snapshot length cut the packet.
  const std::size_t packet_end = std::min(total_length, packet.size());
  const Bytes udp = packet.subspan(header_bytes, packet_end - header_bytes);
  if (udp.size() < kUdpHeaderBytes) return FrameKind::other;
  const std::size_t udp_length = load_be16(udp, 4);
  if (udp_length < kUdpHeaderBytes) return FrameKind::other;
  const std::size_t udp_end = std::min(udp_length, udp.size());

  out.src_addr = load_be32(packet, 12);
  out.dst_addr = load_be32(packet, 16);
  out.src_port = load_be16(udp, 0);
  out.dst_port = load_be16(udp, 2);
  out.payload.assign(udp.begin() + kUdpHeaderBytes, udp.begin() + udp_end);
  return FrameKind::udp;
}

FrameKind decode_by_ethertype(std::uint16_t ethertype, Bytes network_packet, UdpDatagram& out) {
  if (ethertype == kEtherTypeIpv4) return decode_ipv4(network_packet, out);
  if (ethertype == kEtherTypeIpv6) return FrameKind::ipv6;
  return FrameKind::other;
}

FrameKind decode_ethernet(Bytes frame, UdpDatagram& out) {
  if (frame.size() < kEthernetHeaderBytes) return FrameKind::other;
  std::size_t type_at = kEthernetTypeOffset;
  std::uint16_t ethertype = load_be16(frame, type_at);
  for (std::size_t tags = 0;
       tags < kMaxVlanTags &&
       (ethertype == kEtherTypeVlan || ethertype == kEtherTypeServiceVlan || ethertype == kEtherTypeLegacyQinQ);
       ++tags) {
    type_at += kVlanTagBytes;
    if (frame.size() < type_at + 2) return FrameKind::other;
    ethertype = load_be16(frame, type_at);
  }
  return decode_by_ethertype(ethertype, frame.subspan(type_at + 2), out);
}

FrameKind decode_raw_ip(Bytes packet, UdpDatagram& out) {
  if (packet.empty()) return FrameKind::other;
  switch (packet[0] >> 4) {
    case 4:
      return decode_ipv4(packet, out);
    case 6:
      return FrameKind::ipv6;
    default:
      return FrameKind::other;
  }
}

FrameKind decode_bsd_loopback(Bytes frame, UdpDatagram& out) {
  if (frame.size() < kBsdLoopbackHeaderBytes) return FrameKind::other;
  // DLT_NULL stores the family in the byte order of the capturing host and DLT_LOOP in
  // network order. The families are small numbers, so either order is unambiguous.
  const std::uint32_t big = load_be32(frame, 0);
  const std::uint32_t little = load_le32(frame, 0);
  const Bytes packet = frame.subspan(kBsdLoopbackHeaderBytes);
  if (big == kBsdFamilyInet || little == kBsdFamilyInet) return decode_ipv4(packet, out);
  for (const std::uint32_t family : kBsdFamiliesInet6) {
    if (big == family || little == family) return FrameKind::ipv6;
  }
  return FrameKind::other;
}

FrameKind decode_frame(LinkLayer link, Bytes frame, UdpDatagram& out) {
  switch (link) {
    case LinkLayer::ethernet:
      return decode_ethernet(frame, out);
    case LinkLayer::linux_sll:
      if (frame.size() < kLinuxSllHeaderBytes) return FrameKind::other;
      return decode_by_ethertype(load_be16(frame, kLinuxSllProtocolOffset), frame.subspan(kLinuxSllHeaderBytes), out);
    case LinkLayer::linux_sll2:
      if (frame.size() < kLinuxSll2HeaderBytes) return FrameKind::other;
      return decode_by_ethertype(load_be16(frame, kLinuxSll2ProtocolOffset), frame.subspan(kLinuxSll2HeaderBytes), out);
    case LinkLayer::bsd_loopback:
      return decode_bsd_loopback(frame, out);
    case LinkLayer::raw_ip:
      return decode_raw_ip(frame, out);
    case LinkLayer::raw_ipv4:
      return decode_ipv4(frame, out);
  }
  return FrameKind::other;
}

std::string link_type_text(int dlt) {
  const char* name = pcap_datalink_val_to_name(dlt);
  const char* description = pcap_datalink_val_to_description(dlt);
  std::string text = "link type " + std::to_string(dlt);
  if (name != nullptr) text += std::string(" (DLT_") + name;
  if (name != nullptr && description != nullptr) text += std::string(", ") + description;
  if (name != nullptr) text += ")";
  return text;
}

// An OSC string at `offset`: NUL-terminated and NUL-padded to a multiple of 4 bytes.
// Advances `offset` past it; nullopt when the bytes do not form one.
std::optional<std::string_view> read_osc_string(Bytes bytes, std::size_t& offset) {
  if (offset >= bytes.size()) return std::nullopt;
  const auto terminator = std::find(bytes.begin() + static_cast<std::ptrdiff_t>(offset), bytes.end(), std::uint8_t{0});
  if (terminator == bytes.end()) return std::nullopt;
  const std::size_t length = static_cast<std::size_t>(terminator - bytes.begin()) - offset;
  const std::size_t padded = input::osc_string_size(length);
  if (offset + padded > bytes.size()) return std::nullopt;
  for (std::size_t i = offset + length; i < offset + padded; ++i) {
    if (bytes[i] != 0) return std::nullopt;
  }
  const std::string_view text(reinterpret_cast<const char*>(bytes.data() + offset), length);
  offset += padded;
  return text;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// PcapWriter

// Classic pcap: a 24-byte file header, then a 16-byte header per record.
constexpr std::uint64_t kPcapFileHeaderBytes = 24;
constexpr std::uint64_t kPcapRecordHeaderBytes = 16;

// Records between two flushes at most: a flush is where the writer knows what reached the
// file, so this bounds the record ends it keeps to find the whole records after a failure.
constexpr std::size_t kMaxUnflushedRecords = 4096;

struct PcapWriter::Impl {
  PcapHandle dead;    // pcap_open_dead: carries link type, snapshot length, ns precision
  PcapDumper dumper;  // the open file
  std::string path;
  std::vector<std::uint8_t> frame;  // reused so a steady stream does not allocate
  std::uint16_t next_ip_id = 0;     // wraps, as a sender's IP id does
  std::uint64_t records = 0;
  std::uint64_t bytes = 0;
  std::uint64_t skipped_oversize = 0;
  std::string error;
  // What the last successful flush handed to the kernel, and where each record written
  // since then ends in the file.
  std::uint64_t flushed_records = 0;
  std::uint64_t flushed_bytes = 0;
  std::vector<std::uint64_t> unflushed_ends;
  bool failed = false;
  std::uint64_t not_written = 0;
};

PcapWriter::PcapWriter() : impl_(std::make_unique<Impl>()) {}
PcapWriter::~PcapWriter() { close(); }

bool PcapWriter::open(const std::string& path, std::string& error) {
  close();
  Impl& w = *impl_;
  w = Impl{};
  w.path = path;
  w.dead.reset(pcap_open_dead_with_tstamp_precision(DLT_EN10MB, kWriteSnapshotLength, PCAP_TSTAMP_PRECISION_NANO));
  if (!w.dead) {
    error = path + ": cannot create a capture: libpcap has no nanosecond Ethernet writer";
    return false;
  }
  w.dumper.reset(pcap_dump_open(w.dead.get(), libpcap_path(path).c_str()));
  if (!w.dumper) {
    error =
        path + ": cannot create capture file: " + without_path_prefix(pcap_geterr(w.dead.get()), libpcap_path(path));
    w.dead.reset();
    return false;
  }
  // Push the file header out now, so a process killed before its first flush() still
  // leaves a capture that opens (with no records).
  w.bytes = kPcapFileHeaderBytes;
  flush();
  if (!w.error.empty()) {
    error = w.error;
    close();
    return false;
  }
  return true;
}

bool PcapWriter::is_open() const { return impl_->dumper != nullptr; }

void PcapWriter::write(const UdpDatagram& d) {
  Impl& w = *impl_;
  if (w.failed) {
    ++w.not_written;
    return;
  }
  if (!w.dumper) return;
  if (d.payload.size() > kMaxUdpPayloadBytes) {
    ++w.skipped_oversize;  // cannot be one IPv4 datagram, so no socket delivered it
    return;
  }
  build_ethernet_frame(d, w.next_ip_id++, w.frame);

  pcap_pkthdr header{};
  // Floor division, so the sub-second part is in [0, 1e9) for any time_ns.
  std::int64_t seconds = d.time_ns / kNanosPerSecond;
  std::int64_t nanos = d.time_ns % kNanosPerSecond;
  if (nanos < 0) {
    nanos += kNanosPerSecond;
    --seconds;
  }
  header.ts.tv_sec = static_cast<decltype(header.ts.tv_sec)>(seconds);
  header.ts.tv_usec = static_cast<decltype(header.ts.tv_usec)>(nanos);  // ns: NANO handle
  header.caplen = static_cast<bpf_u_int32>(w.frame.size());
  header.len = header.caplen;
  errno = 0;
  pcap_dump(reinterpret_cast<u_char*>(w.dumper.get()), &header, w.frame.data());
  ++w.records;
  w.bytes += kPcapRecordHeaderBytes + w.frame.size();
  w.unflushed_ends.push_back(w.bytes);
  // stdio writes a full buffer on its own: an error there shows at once.
  if (std::ferror(pcap_dump_file(w.dumper.get())) != 0) {
    fail(errno);
  } else if (w.unflushed_ends.size() >= kMaxUnflushedRecords) {
    flush();
  }
}

void PcapWriter::flush() {
  Impl& w = *impl_;
  if (!w.dumper) return;
  // fflush hands the records to the kernel, which keeps them when the process dies. No
  // fsync: it can stall for long on a busy disk, and the caller may be the network thread.
  errno = 0;
  const bool flushed = pcap_dump_flush(w.dumper.get()) == 0;
  const int flush_errno = errno;
  if (!flushed || std::ferror(pcap_dump_file(w.dumper.get())) != 0) {
    fail(flush_errno);
    return;
  }
  w.flushed_records = w.records;
  w.flushed_bytes = w.bytes;
  w.unflushed_ends.clear();
}

void PcapWriter::fail(int error_number) {
  Impl& w = *impl_;
  if (w.error.empty()) {
    w.error =
        w.path + ": writing the capture failed: " + (error_number != 0 ? std::strerror(error_number) : "write error");
  }
  // What reached the file: every record flushed before, and of the later ones those that
  // end within the file's size (a write cut by a full disk or a size limit leaves part of
  // a record). The file is cut back to the last whole record, so it reads to its end.
  std::FILE* file = pcap_dump_file(w.dumper.get());
  const int fd = fileno(file);
  std::uint64_t kept_records = w.flushed_records, kept_bytes = w.flushed_bytes;
  struct stat st {};
  const bool regular = fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  if (regular) {
    const auto size = static_cast<std::uint64_t>(st.st_size);
    const auto whole = std::upper_bound(w.unflushed_ends.begin(), w.unflushed_ends.end(), size);
    kept_records += static_cast<std::uint64_t>(whole - w.unflushed_ends.begin());
    if (whole != w.unflushed_ends.begin()) kept_bytes = *(whole - 1);
  }
  // Nothing more may reach the file: what stdio still holds is dropped, not written on close.
  __fpurge(file);
  if (regular && ftruncate(fd, static_cast<off_t>(kept_bytes)) != 0) {
    kept_records = w.flushed_records;  // the tail stays as it is; the flushed part is whole
  }
  w.not_written += w.records - kept_records;
  w.records = kept_records;
  w.bytes = kept_bytes;
  w.unflushed_ends.clear();
  w.failed = true;
  w.dumper.reset();
  w.dead.reset();
}

void PcapWriter::close() {
  Impl& w = *impl_;
  if (w.dumper) flush();
  w.dumper.reset();  // pcap_dump_close: flushes and closes the file
  w.dead.reset();
}

std::uint64_t PcapWriter::records() const { return impl_->records; }
std::uint64_t PcapWriter::bytes() const { return impl_->bytes; }
std::uint64_t PcapWriter::skipped_oversize() const { return impl_->skipped_oversize; }
const std::string& PcapWriter::error() const { return impl_->error; }
bool PcapWriter::failed() const { return impl_->failed; }
std::uint64_t PcapWriter::not_written() const { return impl_->not_written; }

// ---------------------------------------------------------------------------------------
// PcapReader

struct PcapReader::Impl {
  PcapHandle handle;
  std::string path;
  LinkLayer link = LinkLayer::ethernet;
  int dlt = -1;
  ReadStats stats;
  std::string warning;
  bool finished = false;
  std::vector<std::uint8_t> memory;  // the bytes open_memory reads from

  // Shared by open() and open_memory(): the handle is open, check its link layer.
  bool accept_link(const std::string& name, std::string& error) {
    dlt = pcap_datalink(handle.get());
    const std::optional<LinkLayer> found = link_layer_of(dlt);
    if (!found) {
      error = name + ": unsupported " + link_type_text(dlt) +
              "; replay reads Ethernet, Linux cooked (SLL, SLL2), BSD loopback and raw IP";
      handle.reset();
      return false;
    }
    link = *found;
    return true;
  }
};

PcapReader::PcapReader() : impl_(std::make_unique<Impl>()) {}
PcapReader::~PcapReader() = default;

bool PcapReader::open(const std::string& path, std::string& error) {
  Impl& r = *impl_;
  r = Impl{};
  r.path = path;

  // Plain checks first, for messages that say what is wrong rather than what libpcap
  // tried to read.
  struct stat file_status {};
  if (::stat(path.c_str(), &file_status) != 0) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  if (S_ISDIR(file_status.st_mode)) {
    error = path + ": is a directory, not a pcap or pcapng capture";
    return false;
  }
  if (S_ISREG(file_status.st_mode) && file_status.st_size == 0) {
    error = path + ": empty file, not a pcap or pcapng capture";
    return false;
  }

  std::array<char, PCAP_ERRBUF_SIZE> errbuf{};
  // Nanosecond precision: libpcap scales microsecond files up, and nanosecond files
  // would otherwise be cut to microseconds.
  r.handle.reset(
      pcap_open_offline_with_tstamp_precision(libpcap_path(path).c_str(), PCAP_TSTAMP_PRECISION_NANO, errbuf.data()));
  if (!r.handle) {
    error = path + ": not a readable pcap or pcapng capture: " + without_path_prefix(errbuf.data(), libpcap_path(path));
    return false;
  }
  return r.accept_link(path, error);
}

bool PcapReader::open_memory(const std::uint8_t* bytes, std::size_t size, const std::string& name, std::string& error) {
  Impl& r = *impl_;
  r = Impl{};
  r.path = name;
  if (size == 0) {
    error = name + ": empty, not a pcap or pcapng capture";
    return false;
  }
  r.memory.assign(bytes, bytes + size);
  FILE* file = fmemopen(r.memory.data(), r.memory.size(), "rb");
  if (file == nullptr) {
    error = name + ": cannot read from memory: " + std::strerror(errno);
    return false;
  }
  std::array<char, PCAP_ERRBUF_SIZE> errbuf{};
  r.handle.reset(pcap_fopen_offline_with_tstamp_precision(file, PCAP_TSTAMP_PRECISION_NANO, errbuf.data()));
  if (!r.handle) {
    std::fclose(file);  // libpcap closes it only when it opened
    error = name + ": not a readable pcap or pcapng capture: " + errbuf.data();
    return false;
  }
  return r.accept_link(name, error);
}

bool PcapReader::next(UdpDatagram& out) {
  Impl& r = *impl_;
  while (r.handle && !r.finished) {
    pcap_pkthdr* header = nullptr;
    const u_char* data = nullptr;
    const int status = pcap_next_ex(r.handle.get(), &header, &data);
    if (status == 1) {
      ++r.stats.records;
      switch (decode_frame(r.link, Bytes(data, header->caplen), out)) {
        case FrameKind::udp:
          ++r.stats.udp;
          out.time_ns = static_cast<std::int64_t>(header->ts.tv_sec) * kNanosPerSecond +
                        static_cast<std::int64_t>(header->ts.tv_usec);  // ns: NANO handle
          return true;
        case FrameKind::non_udp:
          ++r.stats.skipped_non_udp;
          break;
        case FrameKind::fragment:
          ++r.stats.skipped_fragments;
          break;
        case FrameKind::ipv6:
          ++r.stats.skipped_ipv6;
          break;
        case FrameKind::other:
          ++r.stats.skipped_other;
          break;
      }
      continue;
    }
    r.finished = true;
    if (status != PCAP_ERROR_BREAK) {  // PCAP_ERROR_BREAK: a clean end of the file
      // libpcap found a partial record (a recording cut short) or an impossible one.
      r.stats.truncated = true;
      r.warning = r.path + ": truncated or corrupt after record " + std::to_string(r.stats.records) + ": " +
                  pcap_geterr(r.handle.get());
    }
  }
  return false;
}

const ReadStats& PcapReader::stats() const { return impl_->stats; }
const std::string& PcapReader::warning() const { return impl_->warning; }
int PcapReader::link_type() const { return impl_->dlt; }

// ---------------------------------------------------------------------------------------
// Origin marker

UdpDatagram make_origin_marker(std::int64_t origin_ns, std::uint32_t address) {
  UdpDatagram marker;
  marker.time_ns = origin_ns;
  marker.src_addr = address;
  marker.dst_addr = address;
  marker.src_port = kMarkerPort;
  marker.dst_port = kMarkerPort;
  marker.payload = input::OscMessage(kOriginOscAddress).int64(origin_ns).string(kOriginVersionText).bytes();
  return marker;
}

UdpDatagram make_origin_marker(std::int64_t origin_ns, std::uint32_t address, std::string_view listening) {
  UdpDatagram marker = make_origin_marker(origin_ns, address);
  if (!listening.empty()) {
    marker.payload =
        input::OscMessage(kOriginOscAddress).int64(origin_ns).string(kOriginVersionText).string(listening).bytes();
  }
  return marker;
}

std::optional<OriginMarker> read_origin_marker(const UdpDatagram& d) {
  // Port 9 alone proves nothing (anything may be sent to discard): every part of the
  // message has to match what make_origin_marker writes.
  if (d.src_port != kMarkerPort || d.dst_port != kMarkerPort || d.src_addr != d.dst_addr) {
    return std::nullopt;
  }
  const Bytes payload(d.payload);
  std::size_t offset = 0;
  if (read_osc_string(payload, offset) != kOriginOscAddress) return std::nullopt;
  const auto tags = read_osc_string(payload, offset);
  const bool with_listening = tags == kOriginOscTypeTagsWithListening;
  if (tags != kOriginOscTypeTags && !with_listening) return std::nullopt;
  if (offset + 8 > payload.size()) return std::nullopt;
  OriginMarker marker;
  marker.origin_ns =
      static_cast<std::int64_t>((std::uint64_t{load_be32(payload, offset)} << 32) | load_be32(payload, offset + 4));
  offset += 8;
  if (!read_osc_string(payload, offset)) return std::nullopt;
  if (with_listening) {
    const auto listening = read_osc_string(payload, offset);
    if (!listening) return std::nullopt;
    marker.listening = std::string(*listening);
  }
  if (offset != payload.size()) return std::nullopt;
  return marker;
}

std::optional<std::int64_t> parse_origin_marker(const UdpDatagram& d) {
  if (auto m = read_origin_marker(d)) return m->origin_ns;
  return std::nullopt;
}

}  // namespace curtain::pcap
