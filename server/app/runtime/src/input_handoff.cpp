#include "curtain/app/input_handoff.hpp"

#include <utility>

#include "curtain/app/startup.hpp"

namespace curtain::app {

namespace {
constexpr std::size_t kControlQueue = 1024;
constexpr std::size_t kEventQueue = 4096;
}  // namespace

InputHandoff::InputHandoff(const config::Config& config)
    : input_(config.input, tracker_context(config), *this, *this),
      samples_(static_cast<std::size_t>(config.input.queue_capacity)),
      controls_(kControlQueue),
      events_(kEventQueue) {}

input::DatagramOutcome InputHandoff::decode(const std::uint8_t* bytes, std::size_t size, const input::Sender& from,
                                            std::int64_t arrival_ns, std::int64_t received_ns) {
  std::lock_guard lock(decode_mutex_);
  received_ns_ = received_ns;
  const input::DatagramOutcome outcome = input_.decode(bytes, size, from, arrival_ns);
  received_ns_ = kNotReceived;  // a source's expiry (leave samples) comes from no datagram
  return outcome;
}

void InputHandoff::expire(std::int64_t now_ns) {
  std::lock_guard lock(decode_mutex_);
  input_.expire(now_ns);
}

void InputHandoff::configure(const config::Config& config) {
  std::lock_guard lock(decode_mutex_);
  input_.configure(config.input, tracker_context(config));
}

void InputHandoff::set_listener(input::ObservationListener* listener) {
  std::lock_guard lock(decode_mutex_);
  input_.set_listener(listener);
}

std::uint32_t InputHandoff::mouse_slot() const {
  std::lock_guard lock(decode_mutex_);
  return input_.tracker().mouse_slot();
}

void InputHandoff::drain(std::vector<sim::PointerSample>& samples, std::vector<input::ControlRequest>& controls,
                         std::vector<std::int64_t>* received) {
  drained_.clear();
  samples_.drain(drained_);
  for (const Queued& q : drained_) {
    samples.push_back(q.sample);
    if (received) received->push_back(q.received_ns);
  }
  controls_.drain(controls);
}

void InputHandoff::drain_events(std::vector<input::SourceEvent>& events) { events_.drain(events); }

void InputHandoff::source_event(const input::SourceEvent& e) {
  if (!events_.push(e)) ++events_dropped_;
}

void InputHandoff::control(const input::ControlRequest& r) {
  if (!controls_.push(r)) ++controls_dropped_;
}

void InputHandoff::control_rejected(const input::ControlRequest& r) {
  ++rejections_.count;  // called by the decoder, under the decode lock
  rejections_.last = r;
}

void InputHandoff::unrecognised(const input::UnrecognisedMessage& m) {
  refusals_.refused(m);  // called by the decoder, under the decode lock
}

std::vector<std::string> InputHandoff::take_unrecognised(std::int64_t now_ns, bool flush) {
  std::lock_guard lock(decode_mutex_);
  return refusals_.take(now_ns, flush);
}

InputHandoff::Rejections InputHandoff::take_rejections() {
  std::lock_guard lock(decode_mutex_);
  return std::exchange(rejections_, Rejections{});
}

input::OscCounters InputHandoff::counters() const {
  std::lock_guard lock(decode_mutex_);
  input::OscCounters c = input_.counters();
  c.queue_dropped += controls_dropped_.load() + mouse_dropped_.load();
  return c;
}

std::uint64_t InputHandoff::samples_queued() const {
  std::lock_guard lock(decode_mutex_);
  return samples_queued_;
}

input::SourceCounters InputHandoff::source_counters() const {
  std::lock_guard lock(decode_mutex_);
  return input_.source_counters();
}

input::Dialect InputHandoff::dialect_of_slot(std::uint32_t slot) const {
  std::lock_guard lock(decode_mutex_);
  return input_.tracker().dialect_of_slot(slot);
}

std::vector<std::string> InputHandoff::synapse_joints_in_use() const {
  std::lock_guard lock(decode_mutex_);
  return input_.synapse_joints_in_use();
}

}  // namespace curtain::app
