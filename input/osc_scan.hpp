// Structural validation of OSC bytes before oscpack sees them. oscpack accepts messages
// without a type-tag string and addresses without a leading '/', and its blob size check
// is missing its `throw` (reference/protocols.md §5.7), so a lying blob size would let it
// read past the datagram. This scanner walks every element and argument against the
// bytes actually present and rejects anything that does not fit.
#pragma once

#include <cstddef>
#include <cstdint>

namespace curtain::input {

enum class ScanResult {
  ok,
  too_short,          // not even an address
  not_aligned,        // element sizes must be multiples of 4
  bad_address,        // does not start with '/' or is not NUL-terminated
  no_type_tags,       // OSC 1.0 allows it, we do not: every bridge sends them
  bad_type_tags,      // unterminated, unknown tag, unbalanced [ ]
  arguments_overrun,  // arguments (or a blob's declared size) exceed the message
  bad_bundle,         // bad header or element sizes
  too_deep,           // bundles nested beyond kMaxBundleDepth
};

inline constexpr int kMaxBundleDepth = 8;

const char* scan_result_name(ScanResult r);

// Checks one message element of `size` bytes.
ScanResult scan_message(const std::uint8_t* data, std::size_t size);
// Checks a whole packet: a message, or a bundle with everything nested in it.
ScanResult scan_packet(const std::uint8_t* data, std::size_t size, int depth = 0);

}  // namespace curtain::input
