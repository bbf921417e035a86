// Structural validation of OSC bytes before oscpack sees them. oscpack accepts messages
// without a type-tag string and addresses without a leading '/', its blob size check is
// missing its `throw`, and it ends a string at a NUL in the last byte of a 4-byte word
// rather than at the first NUL. A scan that read strings differently from oscpack would
// approve one layout while oscpack parsed another, and then one 16-byte datagram makes
// oscpack read far past its end (docs/security.md, "Malformed OSC: scan, then parse").
//
// So this scan is strict where oscpack is lenient: a string ends at its first NUL and
// every padding byte after it must be NUL too. For such a string both rules find the same
// end, so on every packet the scan approves, oscpack's layout is the scan's layout. A test
// and the decode fuzzer check that claim on every corpus input (tests/fuzz).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace curtain::input {

enum class ScanResult {
  ok,
  too_short,          // not even an address
  not_aligned,        // element sizes must be multiples of 4
  bad_address,        // does not start with '/', is not NUL-terminated, or has non-NUL padding
  no_type_tags,       // OSC 1.0 allows it, we do not: every bridge sends them
  bad_type_tags,      // unterminated, non-NUL padding, unknown tag, unbalanced [ ]
  arguments_overrun,  // arguments (or a blob's declared size) exceed the message, or a string's padding is not NUL
  bad_bundle,         // bad header or element sizes
  too_deep,           // bundles nested beyond kMaxBundleDepth
};

inline constexpr int kMaxBundleDepth = 8;

// Checks a whole packet: a message, or a bundle with everything nested in it.
ScanResult scan_packet(const std::uint8_t* data, std::size_t size);

// The layout the scan found: where each message and each argument lies. Offsets are from
// the start of the packet. Used to check that oscpack reads the same layout.
struct ScannedArgument {
  char tag = 0;
  std::size_t offset = 0;  // first byte of the argument's data (for a blob: its size word)
  std::size_t size = 0;    // bytes, padding included
};
struct ScannedMessage {
  std::size_t offset = 0;  // first byte of the message element
  std::size_t size = 0;
  std::string_view address;  // without its NUL padding
  std::string_view tags;     // without the leading ',' and the NUL padding
  std::vector<ScannedArgument> arguments;
};
// As scan_packet, and on ok fills `out` with every message in packet order.
ScanResult scan_layout(const std::uint8_t* data, std::size_t size, std::vector<ScannedMessage>& out);

}  // namespace curtain::input
