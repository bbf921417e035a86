#include "app/replay_session.hpp"

#include <algorithm>

namespace curtain::app {

namespace {

constexpr std::int64_t kExpireEveryNs = 100'000'000;  // as often as the live tick

input::TrackerContext tracker_context(const config::Config& c) {
  return input::TrackerContext{c.sim.world.width, c.sim.world.height, c.sim.pointer.force_scale,
                               c.sim.pointer.timeout_ns};
}

}  // namespace

ReplaySession::ReplaySession(const std::string& path, const config::Config& config, Logger& log)
    : path_(path),
      log_(log),
      hub_(config.input, tracker_context(config)),
      driver_(config, log,
              SimDriver::Hooks{{}, [this](const config::Config& c) { hub_.configure(c.input, tracker_context(c)); }, {}}),
      ports_(config.input.osc.ports) {}

bool ReplaySession::wanted(const capture::UdpDatagram& d) const {
  return std::find(ports_.begin(), ports_.end(), static_cast<int>(d.dst_port)) != ports_.end();
}

std::unique_ptr<ReplaySession> ReplaySession::open(const std::string& path, const config::Config& config, Logger& log,
                                                   std::string& error) {
  std::unique_ptr<ReplaySession> s(new ReplaySession(path, config, log));
  if (!s->reader_.open(path, error)) return nullptr;
  // Pass 1: the origin (curtain's marker, else the first packet) and the last time.
  std::optional<std::int64_t> origin;
  std::int64_t last = 0;
  std::uint64_t other_ports = 0;
  capture::UdpDatagram d;
  while (s->reader_.next(d)) {
    if (!origin) {
      if (auto marker = capture::parse_origin_marker(d)) {
        origin = *marker;
        s->has_marker_ = true;
        continue;
      }
      origin = d.time_ns;
    }
    if (!s->wanted(d)) {
      ++other_ports;
      continue;
    }
    ++s->replayable_;
    last = d.time_ns;
  }
  s->warning_ = s->reader_.warning();
  if (!s->warning_.empty()) log.warn(s->warning_ + "; replaying the valid prefix");
  const capture::ReadStats stats = s->reader_.stats();
  if (stats.skipped_fragments + stats.skipped_ipv6 + stats.skipped_non_udp + stats.skipped_other + other_ports > 0) {
    log.info("skipped " + std::to_string(stats.skipped_fragments) + " fragments, " +
             std::to_string(stats.skipped_ipv6) + " IPv6, " + std::to_string(stats.skipped_non_udp) + " non-UDP, " +
             std::to_string(stats.skipped_other) + " other packets, and " + std::to_string(other_ports) +
             " datagrams to ports not in osc.ports");
  }
  s->origin_ns_ = origin.value_or(0);
  s->last_packet_ns_ = s->replayable_ == 0 ? 0 : last - s->origin_ns_;
  // Pass 2 starts here.
  if (!s->rewind(0, error)) return nullptr;
  return s;
}

bool ReplaySession::rewind(std::int64_t offset_ns, std::string& error) {
  if (!reader_.open(path_, error)) return false;
  offset_ns_ = offset_ns;
  skip_marker_ = has_marker_;
  fetch();
  return true;
}

void ReplaySession::fetch() {
  have_pending_ = false;
  while (reader_.next(pending_)) {
    if (skip_marker_) {
      skip_marker_ = false;
      continue;
    }
    if (!wanted(pending_)) continue;
    have_pending_ = true;
    return;
  }
}

void ReplaySession::substep() {
  const std::int64_t boundary = driver_.sim().time_ns();
  while (have_pending_ && pending_.time_ns - origin_ns_ + offset_ns_ <= boundary) {
    const input::Sender from{pending_.src_addr, pending_.src_port, pending_.dst_port};
    hub_.decode(pending_.payload.data(), pending_.payload.size(), from, pending_.time_ns - origin_ns_ + offset_ns_);
    ++decoded_;
    fetch();
  }
  if (boundary >= next_expire_ns_) {
    hub_.expire(boundary);
    next_expire_ns_ = boundary + kExpireEveryNs;
  }
  samples_.clear();
  controls_.clear();
  hub_.drain(samples_, controls_);
  for (const auto& s : samples_) driver_.push_sample(s);
  for (const auto& c : controls_) driver_.push_control(c);
  driver_.substep();
}

}  // namespace curtain::app
