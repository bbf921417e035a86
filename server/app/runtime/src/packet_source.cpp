#include "curtain/app/packet_source.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "curtain/config/load.hpp"
#include "curtain/input/net_address.hpp"
#include "curtain/util/format.hpp"

namespace curtain::app {

namespace {

constexpr std::int64_t kTickEveryNs = 100'000'000;  // as often as the live network thread's tick

std::string port_list(const std::vector<int>& ports) {
  std::string text = "[";
  for (const int p : ports) text += (text.size() > 1 ? ", " : "") + std::to_string(p);
  return text + "]";
}

// The ports of a marker's "osc.ports=[...]", read as the config reads it.
std::optional<std::vector<int>> marker_ports(const std::string& listening, const config::Config& config) {
  config::Config c = config;
  std::vector<config::Diagnostic> errors;
  config::apply_assignment(listening, c, errors);
  if (!errors.empty()) return std::nullopt;
  return c.input.osc.ports;
}

}  // namespace

// ---- live ---------------------------------------------------------------------------------

LivePackets::LivePackets(const input::OscDef& def, std::int64_t origin_steady_ns, util::Logger& log)
    : def_(def), origin_steady_ns_(origin_steady_ns), log_(log) {}

LivePackets::~LivePackets() { stop(); }

bool LivePackets::start(PacketSink& sink, std::string& error) {
  const std::int64_t origin = origin_steady_ns_;
  listener_ = std::make_unique<input::UdpListener>(
      def_, input::UdpListener::Callbacks{
                [&sink, origin](const std::uint8_t* data, std::size_t size, const input::Sender& from,
                                std::int64_t steady, std::int64_t received_steady) {
                  sink.packet(Packet{data, size, from, steady - origin, received_steady - origin});
                },
                [&sink, origin](std::int64_t steady) { sink.tick(steady - origin); },
                [this](util::LogLevel level, const std::string& line) { log_.write(level, line); }});
  listener_->start();
  if (!def_.ports.empty() && listener_->bound_ports().empty()) {
    error = "no OSC port could be bound (osc.ports " + port_list(def_.ports) + " on " + def_.bind + ")";
    return false;
  }
  return true;
}

void LivePackets::stop() {
  if (listener_) listener_->stop();
}

std::string LivePackets::describe() const {
  std::string ports;
  if (listener_) {
    for (const auto p : listener_->bound_ports()) ports += (ports.empty() ? "" : ", ") + std::to_string(p);
  }
  return def_.bind + " port(s) " + (ports.empty() ? "(none)" : ports);
}

// ---- recorded -----------------------------------------------------------------------------

RecordedPackets::RecordedPackets(const std::string& path, const config::Config& config)
    : path_(path),
      ports_(config.input.osc.ports),
      max_gap_ns_(static_cast<std::int64_t>(std::llround(config.replay.max_gap_s * 1e9))) {}

std::unique_ptr<RecordedPackets> RecordedPackets::open(const std::string& path, const config::Config& config,
                                                       util::Logger& log, std::string& error,
                                                       const ReplayPorts& ports) {
  std::unique_ptr<RecordedPackets> r(new RecordedPackets(path, config));
  r->any_port_ = ports.any;
  if (ports.list) r->ports_ = *ports.list;
  if (!r->first_pass(config, log, error, ports)) return nullptr;
  if (!r->rewind(0, error)) return nullptr;  // the second pass starts here
  return r;
}

bool RecordedPackets::first_pass(const config::Config& config, util::Logger& log, std::string& error,
                                 const ReplayPorts& ports) {
  if (!reader_.open(path_, error)) return false;
  const bool ports_given = ports.any || ports.list.has_value();
  std::optional<std::int64_t> origin;
  std::optional<pcap::RecordedTimeline> timeline;
  std::int64_t last = 0;
  std::map<int, std::uint64_t> skipped_by_port;
  pcap::UdpDatagram d;
  while (reader_.next(d)) {
    if (!origin) {
      if (auto marker = pcap::read_origin_marker(d)) {
        origin = marker->origin_ns;
        has_marker_ = true;
        timeline.emplace(*origin, max_gap_ns_);
        if (!marker->listening.empty() && !ports_given) {
          if (auto recorded = marker_ports(marker->listening, config)) {
            ports_ = *recorded;
            if (ports_ != config.input.osc.ports) {
              log.info(path_ + " was recorded listening on " + port_list(ports_) +
                       ": replaying those ports (--ports overrides)");
            }
          } else {
            log.warn(path_ + ": its marker's listening settings do not read as a config (" + marker->listening +
                     "); using osc.ports");
          }
        }
        continue;
      }
      origin = d.time_ns;
      timeline.emplace(*origin, max_gap_ns_);
    }
    if (!wanted(d)) {
      ++skipped_by_port[d.dst_port];
      continue;
    }
    ++replayable_;
    timeline->place(d.time_ns);
    last = timeline->latest_ns();
  }
  if (timeline) timeline_counters_ = timeline->counters();
  warning_ = reader_.warning();
  const pcap::ReadStats stats = reader_.stats();
  std::uint64_t other_ports = 0;
  for (const auto& [port, count] : skipped_by_port) other_ports += count;
  skips_ = pcap::CaptureSkips{
      other_ports, stats.skipped_fragments + stats.skipped_ipv6 + stats.skipped_non_udp + stats.skipped_other,
      stats.truncated};
  origin_ns_ = origin.value_or(0);
  last_packet_ns_ = replayable_ == 0 ? 0 : last;
  report_first_pass(config, log, {skipped_by_port.begin(), skipped_by_port.end()});
  return true;
}

void RecordedPackets::report_first_pass(const config::Config& config, util::Logger& log,
                                        const std::vector<std::pair<int, std::uint64_t>>& skipped_by_port) const {
  const pcap::TimelineCounters& jumps = timeline_counters_;
  if (jumps.gaps_shortened > 0) {
    log.warn(path_ + ": " + std::to_string(jumps.gaps_shortened) +
             " gap(s) between datagrams longer than replay.max_gap_s (" +
             std::to_string(static_cast<std::int64_t>(config.replay.max_gap_s)) + " s) shortened to it, skipping " +
             std::to_string(static_cast<double>(jumps.shortened_ns) * 1e-9) +
             " s of recorded time (a corrupt timestamp, or a long quiet spell; raise replay.max_gap_s to replay it in "
             "full)");
  }
  if (jumps.backward_held > 0) {
    log.warn(path_ + ": " + std::to_string(jumps.backward_held) +
             " timestamp(s) went back by more than 1 s; replay time was held there instead");
  }
  if (!warning_.empty()) log.warn(warning_ + "; replaying the valid prefix");
  const pcap::ReadStats stats = reader_.stats();
  if (skips_.packets + skips_.other_ports > 0) {
    log.info("skipped " + std::to_string(stats.skipped_fragments) + " fragments, " +
             std::to_string(stats.skipped_ipv6) + " IPv6, " + std::to_string(stats.skipped_non_udp) + " non-UDP, " +
             std::to_string(stats.skipped_other) + " other packets, and " + std::to_string(skips_.other_ports) +
             " datagrams to ports not in osc.ports");
  }
  if (skips_.other_ports == 0) return;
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
  if (skipped.size() > kMostPortsNamed) {
    where += ", and " + std::to_string(skipped.size() - kMostPortsNamed) + " more ports";
  }
  log.warn(path_ + ": " + std::to_string(skips_.other_ports) + " datagrams to ports this replay does not listen on " +
           port_list(ports_) + " were skipped, by port: " + where +
           "; replay them with --ports any, or --set osc.ports=" + port_list(skipped));
}

bool RecordedPackets::start(PacketSink& sink, std::string&) {
  sink_ = &sink;
  return true;
}

bool RecordedPackets::rewind(std::int64_t offset_ns, std::string& error) {
  if (!reader_.open(path_, error)) return false;
  offset_ns_ = offset_ns;
  skip_marker_ = has_marker_;
  timeline_.emplace(origin_ns_, max_gap_ns_);
  fetch();
  return true;
}

bool RecordedPackets::wanted(const pcap::UdpDatagram& d) const {
  return any_port_ || std::find(ports_.begin(), ports_.end(), static_cast<int>(d.dst_port)) != ports_.end();
}

void RecordedPackets::fetch() {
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

void RecordedPackets::deliver_until(std::int64_t t_ns) {
  if (!sink_) return;
  while (have_pending_ && pending_time_ns_ <= t_ns) {
    const input::Sender from{pending_.src_addr, pending_.src_port, pending_.dst_port};
    sink_->packet(Packet{pending_.payload.data(), pending_.payload.size(), from, pending_time_ns_});
    ++delivered_;
    fetch();
  }
  if (t_ns >= next_tick_ns_) {
    sink_->tick(t_ns);
    next_tick_ns_ = t_ns + kTickEveryNs;
  }
}

}  // namespace curtain::app
