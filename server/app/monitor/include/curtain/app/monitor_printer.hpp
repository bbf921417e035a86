// The lines of `curtain monitor`: one JSON object per line, written as the decoder reports
// what became of each datagram. Line kinds (docs/calibration.md, "curtain monitor", has
// every field):
//
//   sample       a decoded hand, cursor or pointer: raw [x, y, z] as sent and their units,
//                world [x, y] after the mapping (transform or ranges), accepted, the
//                reason when it is not, and the gate's mode, limits and reading
//   unknown      a well-formed message no dialect uses (address, tags, sender)
//   not_allowed  a message from a sender outside input.allow
//   malformed    a datagram that is not valid OSC; oversized: over osc.max_datagram
//   evicted      a source that lost its slot (input.max_sources was full)
//   control      a /curtain/* request (monitor answers none)
//   dropped      what monitor could not show: datagrams the kernel dropped, lines it
//                could not print (written by the command, at most once a second)
//
// Kept apart from the sockets and threads (monitor_command.cpp), so a test, a recording or
// the `monitor` fuzz target can drive it through decode() and read what it prints.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>

#include "curtain/config/config.hpp"
#include "curtain/input/osc_decoder.hpp"

namespace curtain::app {

// Writes the lines: the decoder's sinks and the tracker's listener.
class MonitorPrinter final : public input::SourceSink, public input::ControlSink, public input::ObservationListener {
 public:
  // Where each line goes, without its newline.
  using LineOut = std::function<void(std::string_view line)>;
  MonitorPrinter(const config::Config& config, LineOut out);
  // Into a FILE*, flushed after every line.
  MonitorPrinter(const config::Config& config, std::FILE* out);

  // Decodes one datagram and prints what became of it. `time_ns` is run time.
  void datagram(input::OscDecoder& decoder, const std::uint8_t* bytes, std::size_t size, const input::Sender& from,
                std::int64_t time_ns);
  std::uint64_t lines() const { return lines_; }
  // One `dropped` line: totals since the start, at run time `time_ns`.
  void dropped(std::int64_t time_ns, std::uint64_t kernel_dropped, std::uint64_t lines_dropped);

  bool sample(const sim::PointerSample&) override { return true; }
  void source_event(const input::SourceEvent&) override {}
  void control(const input::ControlRequest& request) override;
  void control_rejected(const input::ControlRequest& request) override;
  void unrecognised(const input::UnrecognisedMessage& message) override;
  void not_allowed(const input::UnrecognisedMessage& message) override;
  void observed(const input::ObservationReport& report) override;
  void evicted(std::string_view source) override;

 private:
  void message_line(const char* kind, const input::UnrecognisedMessage& message);
  const input::MappingDef& mapping_of(const input::Observation& o) const;
  void emit(const std::string& line);

  const config::Config& config_;
  LineOut out_;
  std::int64_t time_ns_ = 0;  // of the datagram being decoded
  std::uint64_t lines_ = 0;
};

}  // namespace curtain::app
