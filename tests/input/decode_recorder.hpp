// What the decode tests share: OSC bytes built with oscpack (a library we did not write),
// and a sink that records everything the decoder hands on.
#pragma once

#include <string>
#include <vector>

#include <oscpack/osc/OscOutboundPacketStream.h>

#include "curtain/input/osc_decoder.hpp"

namespace curtain::input {

// Builds OSC with oscpack: `write` receives the stream.
template <class Write>
std::vector<std::uint8_t> osc(Write&& write) {
  std::vector<char> buffer(16384);
  osc::OutboundPacketStream p(buffer.data(), buffer.size());
  write(p);
  return std::vector<std::uint8_t>(reinterpret_cast<const std::uint8_t*>(p.Data()),
                                   reinterpret_cast<const std::uint8_t*>(p.Data()) + p.Size());
}

struct DecodeRecorder final : SourceSink, ControlSink {
  std::vector<sim::PointerSample> samples;
  std::vector<SourceEvent> events;
  std::vector<ControlRequest> controls;
  // Each unrecognised message as "dialect address ,tags" ("-" for no dialect).
  std::vector<std::string> forms;
  bool sample(const sim::PointerSample& s) override {
    samples.push_back(s);
    return true;
  }
  void source_event(const SourceEvent& e) override { events.push_back(e); }
  void control(const ControlRequest& r) override { controls.push_back(r); }
  void unrecognised(const UnrecognisedMessage& m) override {
    forms.push_back((m.dialect ? std::string(dialect_name(*m.dialect)) : std::string("-")) + " " +
                    std::string(m.address) + " ," + std::string(m.tags));
  }
};

}  // namespace curtain::input
