// Where the network thread hands over to the sim thread: the decode entry behind a mutex,
// and bounded queues of samples, control requests and source events. The live server
// and the replayer both feed datagrams through decode() here.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "curtain/app/refusal_log.hpp"
#include "curtain/config/config.hpp"
#include "curtain/input/osc_decoder.hpp"
#include "curtain/util/bounded_queue.hpp"

namespace curtain::app {

class InputHandoff final : public input::SourceSink, public input::ControlSink {
 public:
  explicit InputHandoff(const config::Config& config);

  // The one decode entry (any thread). `arrival_ns` is run time: ns since the run's origin,
  // the stamp every decision uses. `received_ns` is when the kernel received the datagram,
  // run time, which goes with its samples only to measure latency (Runtime); kNotReceived
  // for a datagram that did not come from a socket (a replay).
  static constexpr std::int64_t kNotReceived = -1;
  input::DatagramOutcome decode(const std::uint8_t* bytes, std::size_t size, const input::Sender& from,
                                std::int64_t arrival_ns, std::int64_t received_ns = kNotReceived);
  void expire(std::int64_t now_ns);
  void configure(const config::Config& config);
  // Tells `listener` about every observation from now on (nullptr: none, the default).
  void set_listener(input::ObservationListener* listener);

  // Sim thread: everything queued so far (appended to the vectors). With `received`, each
  // sample's datagram's receive time is appended there too, one per sample (kNotReceived
  // for the mouse and replayed datagrams).
  void drain(std::vector<sim::PointerSample>& samples, std::vector<input::ControlRequest>& controls,
             std::vector<std::int64_t>* received = nullptr);
  void drain_events(std::vector<input::SourceEvent>& events);
  // The mouse is one more source, pushed by the window through the same queue (a full
  // queue counts it in queue_dropped, as for every source).
  void push_mouse(const sim::PointerSample& s) {
    if (!samples_.push(Queued{s, kNotReceived})) ++mouse_dropped_;
  }
  // The mouse's slot: the one after the tracked sources' table, whatever its size now.
  std::uint32_t mouse_slot() const;

  input::OscCounters counters() const;
  input::SourceCounters source_counters() const;
  input::Dialect dialect_of_slot(std::uint32_t slot) const;
  std::vector<std::string> synapse_joints_in_use() const;
  std::uint64_t events_dropped() const { return events_dropped_.load(); }
  // Samples the decoder queued for the sim (positions, held repeats, ends; not the
  // mouse's): each is then applied, ended or rejected at its boundary (sim::SimCounters).
  std::uint64_t samples_queued() const;

  // SourceSink / ControlSink: called by the decoder, under the decode lock.
  bool sample(const sim::PointerSample& s) override {
    if (!samples_.push(Queued{s, received_ns_})) return false;
    ++samples_queued_;
    return true;
  }
  void source_event(const input::SourceEvent& e) override;
  void control(const input::ControlRequest& r) override;
  void control_rejected(const input::ControlRequest& r) override;
  void unrecognised(const input::UnrecognisedMessage& m) override;

  // Control requests rejected since the last call (senders outside control.allow), and
  // the newest of them, for a rate-limited log line.
  struct Rejections {
    std::uint64_t count = 0;
    input::ControlRequest last;
  };
  Rejections take_rejections();
  // The log lines of refused messages due at run time `now_ns` (RefusalLog: the first of
  // each form at once, then at most one a minute per sender; all counts when `flush`).
  std::vector<std::string> take_unrecognised(std::int64_t now_ns, bool flush = false);

 private:
  // A sample and its datagram's receive time (latency only).
  struct Queued {
    sim::PointerSample sample;
    std::int64_t received_ns;
  };
  mutable std::mutex decode_mutex_;
  input::OscDecoder input_;
  std::int64_t received_ns_ = kNotReceived;  // under decode_mutex_: the datagram in decode
  util::BoundedQueue<Queued> samples_;
  std::vector<Queued> drained_;  // the sim thread's, reused by drain()
  util::BoundedQueue<input::ControlRequest> controls_;
  util::BoundedQueue<input::SourceEvent> events_;
  std::atomic<std::uint64_t> controls_dropped_{0};
  std::atomic<std::uint64_t> events_dropped_{0};
  std::atomic<std::uint64_t> mouse_dropped_{0};
  std::uint64_t samples_queued_ = 0;  // under decode_mutex_
  Rejections rejections_;             // under decode_mutex_
  RefusalLog refusals_;               // under decode_mutex_
};

}  // namespace curtain::app
