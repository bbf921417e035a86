#include "curtain/input/osc_encode.hpp"

#include <bit>

namespace curtain::input {

namespace {

void append_string(Bytes& out, std::string_view text) {
  text = text.substr(0, text.find('\0'));
  out.insert(out.end(), text.begin(), text.end());
  out.resize(out.size() + osc_string_size(text.size()) - text.size(), 0);
}

template <class Unsigned>
void append_big_endian(Bytes& out, Unsigned value) {
  for (int shift = 8 * (static_cast<int>(sizeof value) - 1); shift >= 0; shift -= 8) {
    out.push_back(static_cast<std::uint8_t>(value >> shift));
  }
}

}  // namespace

OscMessage& OscMessage::int32(std::int32_t value) {
  tags_ += 'i';
  append_big_endian(arguments_, static_cast<std::uint32_t>(value));
  return *this;
}

OscMessage& OscMessage::int64(std::int64_t value) {
  tags_ += 'h';
  append_big_endian(arguments_, static_cast<std::uint64_t>(value));
  return *this;
}

OscMessage& OscMessage::float32(float value) {
  tags_ += 'f';
  append_big_endian(arguments_, std::bit_cast<std::uint32_t>(value));
  return *this;
}

OscMessage& OscMessage::string(std::string_view text) {
  tags_ += 's';
  append_string(arguments_, text);
  return *this;
}

Bytes OscMessage::bytes() const {
  Bytes out;
  out.reserve(osc_string_size(address_.size()) + osc_string_size(tags_.size()) + arguments_.size());
  append_string(out, address_);
  append_string(out, tags_);
  out.insert(out.end(), arguments_.begin(), arguments_.end());
  return out;
}

Bytes synapse_keepalive(std::string_view joint) {
  // Appended piece by piece: "/" + std::string(...) trips a GCC 12 -Wrestrict false positive.
  std::string address = "/";
  address += joint;
  address += "_trackjointpos";
  return OscMessage(address).int32(3).bytes();
}

Bytes status_reply(const StatusSummary& s) {
  return OscMessage("/curtain/status")
      .float32(static_cast<float>(s.sim_time_s))
      .float32(static_cast<float>(s.fps))
      .int32(s.active_sources)
      .int32(s.links_torn)
      .int32(s.links_total)
      .float32(static_cast<float>(s.dropped_time_s))
      .string(s.state_json)
      .bytes();
}

Bytes tear_event(std::int32_t count, float x, float y) {
  return OscMessage("/curtain/tear").int32(count).float32(x).float32(y).bytes();
}

Bytes pointer_event(bool entered, std::string_view id, std::string_view dialect) {
  return OscMessage(entered ? "/curtain/pointer/enter" : "/curtain/pointer/leave").string(id).string(dialect).bytes();
}

Bytes reset_event() { return OscMessage("/curtain/reset").bytes(); }

}  // namespace curtain::input
