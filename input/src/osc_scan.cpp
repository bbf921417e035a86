#include "curtain/input/osc_scan.hpp"

#include <cstring>

#include "curtain/input/osc_encode.hpp"

namespace curtain::input {

namespace {

// Length of the padded OSC string at `p` within `avail` bytes, or 0 if it is not a
// strict OSC string there: NUL-terminated, and NUL in every padding byte up to the next
// multiple of 4. (oscpack looks for the NUL only in the last byte of each word; for a
// strict string that is the same place, for any other it is not.)
std::size_t padded_string(const std::uint8_t* p, std::size_t avail) {
  const void* nul = std::memchr(p, 0, avail);
  if (!nul) return 0;
  const std::size_t len = static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - p);
  const std::size_t padded = osc_string_size(len);
  if (padded > avail) return 0;
  for (std::size_t i = len + 1; i < padded; ++i) {
    if (p[i] != 0) return 0;
  }
  return padded;
}

std::uint32_t big_endian32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

// Walks one message; `out` (may be null) receives its layout.
ScanResult walk_message(const std::uint8_t* data, std::size_t size, std::size_t base, ScannedMessage* out) {
  if (size < 4) return ScanResult::too_short;
  if (size % 4 != 0) return ScanResult::not_aligned;
  if (data[0] != '/') return ScanResult::bad_address;
  const std::size_t address = padded_string(data, size);
  if (address == 0) return ScanResult::bad_address;
  std::size_t at = address;
  if (at >= size || data[at] != ',') return ScanResult::no_type_tags;
  const std::size_t tags_len = padded_string(data + at, size - at);
  if (tags_len == 0) return ScanResult::bad_type_tags;
  const char* tags = reinterpret_cast<const char*>(data + at + 1);
  const char* tag = tags;
  at += tags_len;
  if (out) {
    out->offset = base;
    out->size = size;
    out->address = std::string_view(reinterpret_cast<const char*>(data));
    out->tags = std::string_view(tags);
    out->arguments.clear();
  }
  int array_depth = 0;
  for (; *tag != '\0'; ++tag) {
    const std::size_t avail = size - at;
    std::size_t need = 0;
    switch (*tag) {
      case 'i':
      case 'f':
      case 'c':
      case 'r':
      case 'm':
        need = 4;
        break;
      case 'h':
      case 'd':
      case 't':
        need = 8;
        break;
      case 's':
      case 'S':
        need = padded_string(data + at, avail);
        if (need == 0) return ScanResult::arguments_overrun;
        break;
      case 'b': {
        if (avail < 4) return ScanResult::arguments_overrun;
        const std::uint32_t declared = big_endian32(data + at);
        // The check oscpack builds but never throws: the blob must fit in what is left.
        if (declared > avail - 4) return ScanResult::arguments_overrun;
        need = osc_blob_size(declared);
        break;
      }
      case 'T':
      case 'F':
      case 'N':
      case 'I':
        break;
      case '[':
        ++array_depth;
        break;
      case ']':
        if (--array_depth < 0) return ScanResult::bad_type_tags;
        break;
      default:
        return ScanResult::bad_type_tags;
    }
    if (need > avail) return ScanResult::arguments_overrun;
    if (out) out->arguments.push_back(ScannedArgument{*tag, base + at, need});
    at += need;
  }
  if (array_depth != 0) return ScanResult::bad_type_tags;
  return ScanResult::ok;
}

ScanResult walk_packet(const std::uint8_t* data, std::size_t size, std::size_t base, int depth,
                       std::vector<ScannedMessage>* out) {
  if (size < 4) return ScanResult::too_short;
  if (size % 4 != 0) return ScanResult::not_aligned;
  if (data[0] != '#') {
    if (!out) return walk_message(data, size, base, nullptr);
    ScannedMessage m;
    const ScanResult r = walk_message(data, size, base, &m);
    if (r == ScanResult::ok) out->push_back(std::move(m));
    return r;
  }
  if (size < 16 || std::memcmp(data, "#bundle\0", 8) != 0) return ScanResult::bad_bundle;
  if (depth >= kMaxBundleDepth) return ScanResult::too_deep;
  std::size_t at = 16;  // "#bundle\0" and the 8-byte time tag
  while (at < size) {
    if (size - at < 4) return ScanResult::bad_bundle;
    const std::uint32_t element = big_endian32(data + at);
    at += 4;
    if (element == 0 || element % 4 != 0 || element > size - at) return ScanResult::bad_bundle;
    const ScanResult inner = walk_packet(data + at, element, base + at, depth + 1, out);
    if (inner != ScanResult::ok) return inner;
    at += element;
  }
  return ScanResult::ok;
}

}  // namespace

ScanResult scan_packet(const std::uint8_t* data, std::size_t size) { return walk_packet(data, size, 0, 0, nullptr); }

ScanResult scan_layout(const std::uint8_t* data, std::size_t size, std::vector<ScannedMessage>& out) {
  out.clear();
  const ScanResult r = walk_packet(data, size, 0, 0, &out);
  if (r != ScanResult::ok) out.clear();
  return r;
}

}  // namespace curtain::input
