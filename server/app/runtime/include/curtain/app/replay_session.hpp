// A recorded session being replayed, one substep at a time, through the same decode entry
// and the same boundaries as the live run. Used by `curtain replay`, `curtain sweep`
// (a session as the input of every run) and the tests.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "curtain/app/recorded_timeline.hpp"
#include "curtain/app/runtime.hpp"
#include "curtain/config/config.hpp"
#include "curtain/pcap/pcap_file.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::app {

// Which recorded datagrams a replay decodes, by their destination port.
struct ReplayPorts {
  // Every port (`curtain replay --ports any`).
  bool any = false;
  // These ports (`--ports 9000,9001`). With neither: the ports in curtain's own origin
  // marker (what the live run listened on), else the config's osc.ports.
  std::optional<std::vector<int>> list;
};

class ReplaySession {
 public:
  // Opens `path` (two passes: the first finds the origin and the end, so a session of
  // any length streams). Returns nullptr with `error` set for an unreadable file.
  static std::unique_ptr<ReplaySession> open(const std::string& path, const config::Config& config, util::Logger& log,
                                             std::string& error, const ReplayPorts& ports = {});

  // Sim time of the last replayable datagram (0 for an empty file).
  std::int64_t last_packet_ns() const { return last_packet_ns_; }
  // One substep: decodes every datagram stamped at or before the current boundary, then
  // steps the runtime (which hands the samples and control requests to the driver).
  void substep();
  // Rewinds to the start of the file for another pass of the same session (a loop, as in
  // the soak tests), shifting its stamps by `offset_ns`. The sim and the sources go on.
  bool rewind(std::int64_t offset_ns, std::string& error);

  Runtime& runtime() { return runtime_; }
  SimController& controller() { return runtime_.controller(); }
  const SimController& controller() const { return runtime_.controller(); }
  InputHandoff& handoff() { return runtime_.handoff(); }
  const InputHandoff& handoff() const { return runtime_.handoff(); }
  const std::string& warning() const { return warning_; }
  std::uint64_t replayable() const { return replayable_; }
  std::uint64_t decoded() const { return decoded_; }
  bool has_origin_marker() const { return has_marker_; }
  // The jumps in the file's stamps that replay shortened or held (recorded_timeline.hpp).
  const TimelineCounters& timeline_counters() const { return timeline_counters_; }
  const CaptureSkips& skips() const { return skips_; }

 private:
  ReplaySession(const std::string& path, const config::Config& config, util::Logger& log);
  bool wanted(const pcap::UdpDatagram& d) const;
  void fetch();

  std::string path_;
  util::Logger& log_;
  Runtime runtime_;
  std::vector<int> ports_;
  bool any_port_ = false;
  pcap::PcapReader reader_;
  pcap::UdpDatagram pending_;
  bool have_pending_ = false;
  bool skip_marker_ = false;
  bool has_marker_ = false;
  std::int64_t origin_ns_ = 0;                // absolute time of sim time 0
  std::int64_t max_gap_ns_ = 0;               // replay.max_gap_s
  std::optional<RecordedTimeline> timeline_;  // of the current pass
  std::int64_t pending_time_ns_ = 0;          // replay time of pending_
  TimelineCounters timeline_counters_;        // of the first pass (every pass is the same)
  CaptureSkips skips_;
  std::int64_t offset_ns_ = 0;  // added to stamps on later passes
  std::int64_t last_packet_ns_ = 0;
  std::int64_t next_expire_ns_ = 0;
  std::uint64_t replayable_ = 0;
  std::uint64_t decoded_ = 0;
  std::string warning_;
};

}  // namespace curtain::app
