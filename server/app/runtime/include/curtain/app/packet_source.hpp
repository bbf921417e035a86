// Where a command's datagrams come from: the live sockets of osc.ports, or a recording.
// run, replay, monitor and calibrate all take their datagrams through this one interface,
// so a recording reaches the decoder exactly as the live sockets would have handed it over
// (docs/architecture.md, Recording and replay).
//
// Threads: a live source calls its sink on the network thread, as datagrams arrive; a
// recorded one calls it on the caller's thread, inside deliver_until. The sink must be
// ready before start() and outlive stop().
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "curtain/config/config.hpp"
#include "curtain/input/osc_decoder.hpp"
#include "curtain/input/udp_listener.hpp"
#include "curtain/pcap/pcap_file.hpp"
#include "curtain/pcap/recorded_timeline.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::app {

// One datagram as a source hands it over.
struct Packet {
  static constexpr std::int64_t kNotReceived = -1;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  input::Sender from;
  // What every decision uses: run time (ns since the source's origin) for a live datagram,
  // replay time for a recorded one.
  std::int64_t stamp_ns = 0;
  // When the kernel received it, in run time: latency only (kNotReceived for a recording).
  std::int64_t received_ns = kNotReceived;
};

class PacketSink {
 public:
  virtual void packet(const Packet& p) = 0;
  // About every 100 ms of the source's time: expiry, flushing, keep-alives.
  virtual void tick(std::int64_t now_ns) = 0;

 protected:
  ~PacketSink() = default;
};

class PacketSource {
 public:
  virtual ~PacketSource() = default;
  // Starts handing datagrams to `sink`. False, with `error`, when none can come (no port
  // could be bound, the file cannot be read).
  virtual bool start(PacketSink& sink, std::string& error) = 0;
  // A recording hands over every datagram stamped at or before `t_ns` not yet handed over,
  // in file order, with a tick every 100 ms of its time on the way. Live: nothing (the
  // network thread hands them over as they arrive).
  virtual void deliver_until(std::int64_t t_ns) = 0;
  // True once no datagram will come any more (the end of a recording; never live).
  virtual bool exhausted() const = 0;
  virtual void stop() = 0;
  // "127.0.0.1 ports 12345, 7110" or the recording's path, for log lines.
  virtual std::string describe() const = 0;
};

// The sockets of osc.ports on osc.bind, read on one network thread (input::UdpListener).
// Stamps are run time from `origin_steady_ns`.
class LivePackets final : public PacketSource {
 public:
  LivePackets(const input::OscDef& def, std::int64_t origin_steady_ns, util::Logger& log);
  ~LivePackets() override;
  bool start(PacketSink& sink, std::string& error) override;
  void deliver_until(std::int64_t) override {}
  bool exhausted() const override { return false; }
  void stop() override;
  std::string describe() const override;

  // What the live server does with the sockets besides receiving: sends, settings posted
  // to the network thread, the busy flag of the watermark, the kernel's drops. Valid after
  // start().
  input::UdpListener& listener() { return *listener_; }
  const input::UdpListener& listener() const { return *listener_; }

 private:
  input::OscDef def_;
  std::int64_t origin_steady_ns_;
  util::Logger& log_;
  std::unique_ptr<input::UdpListener> listener_;
};

// Which recorded datagrams a recording hands over, by their destination port.
struct ReplayPorts {
  // Every port (`--ports any`).
  bool any = false;
  // These ports (`--ports 9000,9001`). With neither: the ports in curtain's own origin
  // marker (what the live run listened on), else the config's osc.ports.
  std::optional<std::vector<int>> list;
};

// A pcap or pcapng file. open() reads it once to find its origin (curtain's marker, else
// the first packet), the ports to replay and its end, so a recording of any length
// streams on the second pass. A datagram's replay time is its recorded time minus the
// origin, placed on the recorded timeline (jumps shortened or held: recorded_timeline.hpp).
class RecordedPackets final : public PacketSource {
 public:
  static std::unique_ptr<RecordedPackets> open(const std::string& path, const config::Config& config, util::Logger& log,
                                               std::string& error, const ReplayPorts& ports = {});
  bool start(PacketSink& sink, std::string& error) override;
  void deliver_until(std::int64_t t_ns) override;
  bool exhausted() const override { return !have_pending_; }
  void stop() override { sink_ = nullptr; }
  std::string describe() const override { return path_; }

  // Starts the file again for another pass of the same session (a loop, as in the soak
  // tests), its stamps shifted by `offset_ns`.
  bool rewind(std::int64_t offset_ns, std::string& error);

  // Replay time of the last datagram handed over (0 for an empty file).
  std::int64_t last_packet_ns() const { return last_packet_ns_; }
  std::uint64_t replayable() const { return replayable_; }
  std::uint64_t delivered() const { return delivered_; }
  bool has_origin_marker() const { return has_marker_; }
  const std::string& warning() const { return warning_; }
  const pcap::TimelineCounters& timeline_counters() const { return timeline_counters_; }
  const pcap::CaptureSkips& skips() const { return skips_; }

 private:
  RecordedPackets(const std::string& path, const config::Config& config);
  bool first_pass(const config::Config& config, util::Logger& log, std::string& error, const ReplayPorts& ports);
  void report_first_pass(const config::Config& config, util::Logger& log,
                         const std::vector<std::pair<int, std::uint64_t>>& skipped_by_port) const;
  bool wanted(const pcap::UdpDatagram& d) const;
  void fetch();

  std::string path_;
  PacketSink* sink_ = nullptr;
  std::vector<int> ports_;
  bool any_port_ = false;
  pcap::PcapReader reader_;
  pcap::UdpDatagram pending_;
  bool have_pending_ = false;
  bool skip_marker_ = false;
  bool has_marker_ = false;
  std::int64_t origin_ns_ = 0;                      // absolute time of sim time 0
  std::int64_t max_gap_ns_ = 0;                     // replay.max_gap_s
  std::optional<pcap::RecordedTimeline> timeline_;  // of the current pass
  std::int64_t pending_time_ns_ = 0;                // replay time of pending_
  pcap::TimelineCounters timeline_counters_;        // of the first pass (every pass is the same)
  pcap::CaptureSkips skips_;
  std::int64_t offset_ns_ = 0;  // added to stamps on later passes
  std::int64_t last_packet_ns_ = 0;
  std::int64_t next_tick_ns_ = 0;
  std::uint64_t replayable_ = 0;
  std::uint64_t delivered_ = 0;
  std::string warning_;
};

}  // namespace curtain::app
