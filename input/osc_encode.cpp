#include "input/osc_encode.hpp"

#include <oscpack/osc/OscOutboundPacketStream.h>

namespace curtain::input {

namespace {

// Runs `write` on a stream over a buffer of `capacity` bytes and returns the bytes.
template <class Write>
Bytes build(std::size_t capacity, Write&& write) {
  std::vector<char> buffer(capacity);
  osc::OutboundPacketStream p(buffer.data(), buffer.size());
  write(p);
  const auto* data = reinterpret_cast<const std::uint8_t*>(p.Data());
  return Bytes(data, data + p.Size());
}

}  // namespace

Bytes synapse_keepalive(std::string_view joint) {
  // Appended piece by piece: "/" + std::string(...) trips a GCC 12 -Wrestrict false positive.
  std::string address = "/";
  address += joint;
  address += "_trackjointpos";
  return build(64 + address.size(), [&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage(address.c_str()) << osc::int32{3} << osc::EndMessage;
  });
}

Bytes status_reply(const StatusSummary& s) {
  return build(256 + s.state_json.size(), [&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage("/curtain/status") << static_cast<float>(s.sim_time_s) << static_cast<float>(s.fps)
      << osc::int32{s.active_sources} << osc::int32{s.links_torn} << osc::int32{s.links_total}
      << static_cast<float>(s.dropped_time_s) << s.state_json.c_str() << osc::EndMessage;
  });
}

Bytes tear_event(std::int32_t count, float x, float y) {
  return build(64, [&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage("/curtain/tear") << osc::int32{count} << x << y << osc::EndMessage;
  });
}

Bytes pointer_event(bool entered, std::string_view id, std::string_view dialect) {
  const std::string i(id), d(dialect);
  return build(96 + i.size() + d.size(), [&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage(entered ? "/curtain/pointer/enter" : "/curtain/pointer/leave") << i.c_str() << d.c_str()
      << osc::EndMessage;
  });
}

Bytes reset_event() {
  return build(32, [&](osc::OutboundPacketStream& p) { p << osc::BeginMessage("/curtain/reset") << osc::EndMessage; });
}

}  // namespace curtain::input
