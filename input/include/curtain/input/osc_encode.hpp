// OSC 1.0 encoding, in one place: the element sizes (padding to 4 bytes), the argument
// appenders and a message builder, and on them the messages curtain sends (Synapse
// keep-alives, status replies, events). The scan (osc_scan.cpp) takes its size rules from
// here and pcap's origin marker is built here too. No oscpack and no sockets: the
// curtain_osc_encode target depends on nothing, so curtain_pcap can use it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace curtain::input {

using Bytes = std::vector<std::uint8_t>;

// Every OSC element is padded with NULs to a multiple of 4 bytes.
constexpr std::size_t osc_padded_size(std::size_t size) { return (size + 3) & ~std::size_t{3}; }
// An OSC string of `length` characters: its NUL terminator, then the padding.
constexpr std::size_t osc_string_size(std::size_t length) { return osc_padded_size(length + 1); }
// An OSC blob of `length` bytes: its big-endian int32 size, the bytes, then the padding.
constexpr std::size_t osc_blob_size(std::size_t length) { return 4 + osc_padded_size(length); }

// One message: the address, the type tags ("," and one per argument) and the arguments,
// numbers big-endian. A string ends at its first NUL, as a C string does.
class OscMessage {
 public:
  explicit OscMessage(std::string_view address) : address_(address) {}
  OscMessage& int32(std::int32_t value);      // 'i'
  OscMessage& int64(std::int64_t value);      // 'h'
  OscMessage& float32(float value);           // 'f'
  OscMessage& string(std::string_view text);  // 's'
  Bytes bytes() const;

 private:
  std::string address_;
  std::string tags_ = ",";
  Bytes arguments_;
};

// "/<joint>_trackjointpos ,i 3": keeps Synapse streaming screen coordinates for 3.1 s.
Bytes synapse_keepalive(std::string_view joint);

struct StatusSummary {
  double sim_time_s = 0.0;
  double fps = 0.0;
  std::int32_t active_sources = 0;
  std::int32_t links_torn = 0;
  std::int32_t links_total = 0;
  double dropped_time_s = 0.0;
  std::string state_json;  // the state file's JSON, for tools that want everything
};
// "/curtain/status ,ffiiifs sim_time_s fps active_sources links_torn links_total dropped_s json"
Bytes status_reply(const StatusSummary& s);

// "/curtain/tear ,iff count x y": tears of one frame and their centroid in world px.
Bytes tear_event(std::int32_t count, float x, float y);
// "/curtain/pointer/enter ,ss id dialect" and ".../leave".
Bytes pointer_event(bool entered, std::string_view id, std::string_view dialect);
// "/curtain/reset" (no arguments): the cloth was restarted.
Bytes reset_event();

}  // namespace curtain::input
