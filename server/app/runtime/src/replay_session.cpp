#include "curtain/app/replay_session.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "curtain/config/load.hpp"

namespace curtain::app {

namespace {

constexpr std::int64_t kExpireEveryNs = 100'000'000;  // as often as the live tick

}  // namespace

ReplaySession::ReplaySession(const std::string& path, const config::Config& config, util::Logger& log)
    : path_(path),
      log_(log),
      runtime_(config, log, Runtime::Hooks{}, std::string{}, Runtime::Mode::replay),
      ports_(config.input.osc.ports),
      max_gap_ns_(static_cast<std::int64_t>(std::llround(config.replay.max_gap_s * 1e9))) {}

bool ReplaySession::wanted(const pcap::UdpDatagram& d) const {
  return any_port_ || std::find(ports_.begin(), ports_.end(), static_cast<int>(d.dst_port)) != ports_.end();
}

namespace {

// The ports of a marker's "osc.ports=[...]", read as the config reads it.
std::optional<std::vector<int>> marker_ports(const std::string& listening, const config::Config& config) {
  config::Config c = config;
  std::vector<config::Diagnostic> errors;
  config::apply_assignment(listening, c, errors);
  if (!errors.empty()) return std::nullopt;
  return c.input.osc.ports;
}

std::string port_list(const std::vector<int>& ports) {
  std::string text = "[";
  for (const int p : ports) text += (text.size() > 1 ? ", " : "") + std::to_string(p);
  return text + "]";
}

}  // namespace

std::unique_ptr<ReplaySession> ReplaySession::open(const std::string& path, const config::Config& config,
                                                   util::Logger& log, std::string& error, const ReplayPorts& ports) {
  std::unique_ptr<ReplaySession> s(new ReplaySession(path, config, log));
  s->any_port_ = ports.any;
  if (ports.list) s->ports_ = *ports.list;
  const bool ports_given = ports.any || ports.list.has_value();
  if (!s->reader_.open(path, error)) return nullptr;
  // Pass 1: the origin (curtain's marker, else the first packet) and the last time, on
  // the same timeline pass 2 replays.
  std::optional<std::int64_t> origin;
  std::optional<RecordedTimeline> timeline;
  std::int64_t last = 0;
  std::uint64_t other_ports = 0;
  std::map<int, std::uint64_t> skipped_by_port;
  pcap::UdpDatagram d;
  while (s->reader_.next(d)) {
    if (!origin) {
      if (auto marker = pcap::read_origin_marker(d)) {
        origin = marker->origin_ns;
        s->has_marker_ = true;
        timeline.emplace(*origin, s->max_gap_ns_);
        if (!marker->listening.empty() && !ports_given) {
          if (auto recorded = marker_ports(marker->listening, config)) {
            s->ports_ = *recorded;
            if (s->ports_ != config.input.osc.ports) {
              log.info(path + " was recorded listening on " + port_list(s->ports_) +
                       ": replaying those ports (--ports overrides)");
            }
          } else {
            log.warn(path + ": its marker's listening settings do not read as a config (" + marker->listening +
                     "); using osc.ports");
          }
        }
        continue;
      }
      origin = d.time_ns;
      timeline.emplace(*origin, s->max_gap_ns_);
    }
    if (!s->wanted(d)) {
      ++other_ports;
      ++skipped_by_port[d.dst_port];
      continue;
    }
    ++s->replayable_;
    timeline->place(d.time_ns);
    last = timeline->latest_ns();
  }
  if (timeline) s->timeline_counters_ = timeline->counters();
  const TimelineCounters& jumps = s->timeline_counters_;
  if (jumps.gaps_shortened > 0) {
    log.warn(path + ": " + std::to_string(jumps.gaps_shortened) +
             " gap(s) between datagrams longer than replay.max_gap_s (" +
             std::to_string(static_cast<std::int64_t>(config.replay.max_gap_s)) + " s) shortened to it, skipping " +
             std::to_string(static_cast<double>(jumps.shortened_ns) * 1e-9) +
             " s of recorded time (a corrupt timestamp, or a long quiet spell; raise replay.max_gap_s to replay it in "
             "full)");
  }
  if (jumps.backward_held > 0) {
    log.warn(path + ": " + std::to_string(jumps.backward_held) +
             " timestamp(s) went back by more than 1 s; replay time was held there instead");
  }
  s->warning_ = s->reader_.warning();
  if (!s->warning_.empty()) log.warn(s->warning_ + "; replaying the valid prefix");
  const pcap::ReadStats stats = s->reader_.stats();
  s->skips_ = CaptureSkips{other_ports,
                           stats.skipped_fragments + stats.skipped_ipv6 + stats.skipped_non_udp + stats.skipped_other,
                           stats.truncated};
  if (s->skips_.packets + s->skips_.other_ports > 0) {
    log.info("skipped " + std::to_string(stats.skipped_fragments) + " fragments, " +
             std::to_string(stats.skipped_ipv6) + " IPv6, " + std::to_string(stats.skipped_non_udp) + " non-UDP, " +
             std::to_string(stats.skipped_other) + " other packets, and " + std::to_string(other_ports) +
             " datagrams to ports not in osc.ports");
  }
  if (other_ports > 0) {
    // The usual cause: a capture made on other ports than the config listens on.
    constexpr std::size_t kMostPortsNamed = 10;
    std::string where;
    std::vector<int> skipped;
    for (const auto& [port, count] : skipped_by_port) {
      if (skipped.size() < kMostPortsNamed) {
        where += (where.empty() ? "" : ", ") + std::to_string(port) + " (" + std::to_string(count) + ")";
      }
      skipped.push_back(port);
    }
    if (skipped.size() > kMostPortsNamed)
      where += ", and " + std::to_string(skipped.size() - kMostPortsNamed) + " more ports";
    log.warn(path + ": " + std::to_string(other_ports) + " datagrams to ports this replay does not listen on " +
             port_list(s->ports_) + " were skipped, by port: " + where +
             "; replay them with --ports any, or --set osc.ports=" + port_list(skipped));
  }
  s->origin_ns_ = origin.value_or(0);
  s->last_packet_ns_ = s->replayable_ == 0 ? 0 : last;
  // Pass 2 starts here.
  if (!s->rewind(0, error)) return nullptr;
  return s;
}

bool ReplaySession::rewind(std::int64_t offset_ns, std::string& error) {
  if (!reader_.open(path_, error)) return false;
  offset_ns_ = offset_ns;
  skip_marker_ = has_marker_;
  timeline_.emplace(origin_ns_, max_gap_ns_);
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
    pending_time_ns_ = timeline_->place(pending_.time_ns) + offset_ns_;
    have_pending_ = true;
    return;
  }
}

void ReplaySession::substep() {
  const std::int64_t boundary = runtime_.sim().time_ns();
  while (have_pending_ && pending_time_ns_ <= boundary) {
    const input::Sender from{pending_.src_addr, pending_.src_port, pending_.dst_port};
    runtime_.handoff().decode(pending_.payload.data(), pending_.payload.size(), from, pending_time_ns_);
    ++decoded_;
    fetch();
  }
  if (boundary >= next_expire_ns_) {
    runtime_.handoff().expire(boundary);
    next_expire_ns_ = boundary + kExpireEveryNs;
  }
  runtime_.substep();
}

}  // namespace curtain::app
