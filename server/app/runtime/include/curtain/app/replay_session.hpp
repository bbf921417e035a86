// A recorded session being replayed, one substep at a time, through the same decode entry
// and the same boundaries as the live run. Used by `curtain replay`, `curtain sweep`
// (a session as the input of every run) and the tests.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "curtain/app/packet_source.hpp"
#include "curtain/app/runtime.hpp"
#include "curtain/config/config.hpp"
#include "curtain/pcap/recorded_timeline.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::app {

// A recording replayed: its datagrams (RecordedPackets) through the runtime's decode
// entry, each before the first substep whose boundary is at or after its replay time.
class ReplaySession final : public PacketSink {
 public:
  // Opens `path` (two passes: the first finds the origin and the end, so a session of
  // any length streams). Returns nullptr with `error` set for an unreadable file.
  static std::unique_ptr<ReplaySession> open(const std::string& path, const config::Config& config, util::Logger& log,
                                             std::string& error, const ReplayPorts& ports = {});

  // Sim time of the last replayable datagram (0 for an empty file).
  std::int64_t last_packet_ns() const { return packets_->last_packet_ns(); }
  // One substep: decodes every datagram stamped at or before the current boundary, then
  // steps the runtime (which hands the samples and control requests to the controller).
  void substep();
  // Rewinds to the start of the file for another pass of the same session (a loop, as in
  // the soak tests), shifting its stamps by `offset_ns`. The sim and the sources go on.
  bool rewind(std::int64_t offset_ns, std::string& error) { return packets_->rewind(offset_ns, error); }

  Runtime& runtime() { return runtime_; }
  SimController& controller() { return runtime_.controller(); }
  const SimController& controller() const { return runtime_.controller(); }
  InputHandoff& handoff() { return runtime_.handoff(); }
  const InputHandoff& handoff() const { return runtime_.handoff(); }
  const std::string& warning() const { return packets_->warning(); }
  std::uint64_t replayable() const { return packets_->replayable(); }
  std::uint64_t decoded() const { return packets_->delivered(); }
  bool has_origin_marker() const { return packets_->has_origin_marker(); }
  // The jumps in the file's stamps that replay shortened or held (recorded_timeline.hpp).
  const pcap::TimelineCounters& timeline_counters() const { return packets_->timeline_counters(); }
  const pcap::CaptureSkips& skips() const { return packets_->skips(); }

  // PacketSink: the recording's datagrams and ticks, on this thread.
  void packet(const Packet& p) override;
  void tick(std::int64_t now_ns) override;

 private:
  ReplaySession(const config::Config& config, util::Logger& log);

  Runtime runtime_;
  std::unique_ptr<RecordedPackets> packets_;
};

}  // namespace curtain::app
