#include "week_soak.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <random>

#include <malloc.h>

#include "curtain/app/config_watch.hpp"
#include "curtain/app/packet_source.hpp"
#include "curtain/app/recording.hpp"
#include "curtain/app/runtime.hpp"
#include "curtain/config/load.hpp"
#include "curtain/sim/metrics.hpp"
#include "curtain/util/format.hpp"
#include "curtain/util/safe_write.hpp"

namespace curtain::soak {

namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kTickNs = 100'000'000;       // the network thread's tick
constexpr std::int64_t kReloadCheckNs = kSecondNs;  // as `curtain run` looks at its config
constexpr std::int64_t kMinuteNs = 60 * kSecondNs;
// The run's origin on the wall: Monday 2026-01-05 00:00 UTC (the recordings' timestamps).
constexpr std::int64_t kOriginRealtimeNs = 1'767'571'200 * kSecondNs;
constexpr std::uint32_t kLoopback = 0x7f000001;
constexpr std::uint64_t kPcapRecordOverhead = 16 + 14 + 20 + 8;  // record header, Ethernet, IPv4, UDP

long proc_status_kib(const char* field) {
  std::ifstream status("/proc/self/status");
  const std::string key = std::string(field) + ":";
  for (std::string line; std::getline(status, line);) {
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(key.size()));
  }
  return -1;
}

// The config file's edition `edition` (0 at the start, d + 1 from the morning of day d):
// hands tear (TUIO and KinectV2-OSC), auto-reset mends the cloth, the recording rotates by
// size. Each edition changes the idle reset and the influence radius; `broken` writes a
// value of the wrong type, which a reload refuses.
std::string config_text(std::int64_t edition, bool broken, int keep) {
  const int radius = 12 + static_cast<int>(edition % 3) * 3;
  return util::format_text(
      "# curtain, the week soak: edition %lld\n"
      "[reset]\nidle_s = %d\ntorn_fraction = 0.2\n"
      "[record]\nkeep = %d\nrotate_mb = 1\n"
      "[pointer]\ninfluence_radius = %s\n"
      "[mapping.tuio]\naction = \"tear\"\n"
      "[mapping.kinectv2]\naction = \"tear\"\n",
      static_cast<long long>(edition), edition % 2 == 0 ? 60 : 90, keep,
      broken ? "\"wide\"" : std::to_string(radius).c_str());
}

app::RecordLimits limits_of(const config::Config& c) {
  app::RecordLimits l;
  l.keep = c.record.keep;
  l.rotate_bytes = static_cast<std::uint64_t>(std::llround(c.record.rotate_mb * 1e6));
  l.rotate_ns = static_cast<std::int64_t>(std::llround(c.record.rotate_s * 1e9));
  return l;
}

struct Visit {
  std::int64_t start_ns = 0;
  std::size_t session = 0;
};

// Opening hours of every day: a visitor, then nobody for minutes (mostly), tens of minutes
// or hours; one visitor in five has a second one joining a few seconds later. The shipped
// sessions come in turn. Times are of the day's clock from midnight of day one; the run
// covers [start_ns, end_ns).
std::vector<Visit> schedule(std::int64_t start_ns, std::int64_t end_ns, const std::vector<std::int64_t>& lengths,
                            std::uint64_t seed) {
  std::mt19937_64 random(seed);
  const auto between = [&](std::int64_t lo, std::int64_t hi) {
    return lo + static_cast<std::int64_t>(random() % static_cast<std::uint64_t>(hi - lo));
  };
  const std::int64_t longest = *std::max_element(lengths.begin(), lengths.end()) + 8 * kSecondNs;
  std::vector<Visit> visits;
  std::size_t next = 0;
  for (std::int64_t day = 0; day * kDayNs < end_ns; ++day) {
    std::int64_t t = day * kDayNs + kOpenNs;
    for (;;) {
      const std::uint64_t kind = random() % 25;
      t += kind < 20   ? between(kMinuteNs / 2, 3 * kMinuteNs)
           : kind < 24 ? between(3 * kMinuteNs, 30 * kMinuteNs)
                       : between(kHourNs, 3 * kHourNs);
      // The last visitors leave a minute before the end, so the run ends with nobody.
      if (t >= day * kDayNs + kCloseNs || t + 2 * longest + kMinuteNs >= end_ns) break;
      if (t < start_ns) continue;
      visits.push_back({t, next++ % lengths.size()});
      std::int64_t end = t + lengths[visits.back().session];
      if (random() % 5 == 0) {
        const std::int64_t joins = t + between(2 * kSecondNs, 8 * kSecondNs);
        visits.push_back({joins, next++ % lengths.size()});
        end = std::max(end, joins + lengths[visits.back().session]);
      }
      t = end;
    }
  }
  return visits;
}

// The driver: what `curtain run` does in its frame loop and on its network thread
// (server/app/commands/run_command.cpp), with the wall clock replaced by `now_`.
class Soak final : public app::PacketSink {
 public:
  Soak(const SoakOptions& options, util::Logger& log, const config::Config& config, std::string config_path)
      : options_(options),
        log_(log),
        config_path_(std::move(config_path)),
        recording_(log),
        watch_(config_path_, config.config.tuned_path),
        // A config change reaches the recording as `curtain run` posts it to its network thread.
        runtime_(config, log,
                 app::RuntimeHooks{{},
                                   [this](const config::Config& c) { recording_.set_limits(limits_of(c)); },
                                   {},
                                   [this](const std::string& path) { watch_.written(path); }},
                 config_path_, app::Runtime::Mode::live) {}

  bool start(const std::vector<std::string>& sessions, std::string& error);
  void run(SoakReport& report);
  void report_into(SoakReport& report) const;

  // The network thread's part: each datagram recorded, then decoded.
  void packet(const app::Packet& p) override;
  // Its ticks are the driver's own, every 100 ms whether or not a session plays.
  void tick(std::int64_t) override {}

 private:
  void frame();
  // What reaches the network thread up to run time `until`: visitors' datagrams in time
  // order with the 100 ms ticks between them.
  void network_until(std::int64_t until);
  void deliver(std::int64_t t);
  // The config file's next edition, every fourth day first broken (then fixed by repair()).
  void morning(std::int64_t day_start);
  void repair();
  void check_reload();
  void sample(SoakReport& report, std::chrono::steady_clock::time_point wall_start);

  const SoakOptions& options_;
  util::Logger& log_;
  std::string config_path_;
  app::Recording recording_;
  app::ConfigWatch watch_;
  app::Runtime runtime_;
  std::vector<std::unique_ptr<app::RecordedPackets>> sessions_;
  std::vector<Visit> visits_;
  std::size_t next_visit_ = 0;
  std::vector<std::size_t> playing_;
  std::vector<input::SourceEvent> events_;
  std::int64_t now_ = 0, last_frame_ = 0, next_tick_ = 0, next_reload_check_ = 0;
  const std::int64_t origin_realtime_ = kOriginRealtimeNs + options_.start_ns;  // run time 0 on the wall
  // The day's clock (from midnight of day one) of the next morning's config edition, and
  // of the broken edition's repair.
  std::int64_t next_morning_ = kReloadAtNs;
  std::optional<std::int64_t> fix_at_;
  std::uint64_t datagrams_ = 0, largest_record_ = 0, reloads_ = 0, refused_ = 0;
  std::uint64_t editions_ = 0, broken_editions_ = 0;  // written after the start
  std::vector<std::uint64_t> last_totals_;
  std::vector<std::string> went_down_;
};

bool Soak::start(const std::vector<std::string>& sessions, std::string& error) {
  std::vector<std::int64_t> lengths;
  for (const std::string& path : sessions) {
    auto s = app::RecordedPackets::open(path, runtime_.config(), log_, error);
    if (!s) return false;
    s->start(*this, error);
    lengths.push_back(s->last_packet_ns() + kSecondNs);
    sessions_.push_back(std::move(s));
  }
  const std::int64_t start = options_.start_ns;
  visits_ = schedule(start, start + options_.duration_ns, lengths, options_.seed);
  for (Visit& v : visits_) v.start_ns -= start;  // the day's clock to run time
  while (next_morning_ < start) next_morning_ += kDayNs;
  const std::string recording = (fs::path(options_.work_dir) / "visit.pcap").string();
  const config::Config& c = runtime_.config();
  std::string listening;  // as `curtain run` writes it into the marker
  for (const int port : c.input.osc.ports) listening += (listening.empty() ? "" : ", ") + std::to_string(port);
  return recording_.open(recording, limits_of(c), "osc.ports=[" + listening + "]", origin_realtime_, error);
}

void Soak::packet(const app::Packet& p) {
  pcap::UdpDatagram d;
  d.time_ns = origin_realtime_ + p.stamp_ns;
  d.src_addr = p.from.address;
  d.src_port = p.from.port;
  d.dst_addr = kLoopback;
  d.dst_port = p.from.local_port;
  d.payload.assign(p.data, p.data + p.size);
  recording_.write(d);
  largest_record_ = std::max<std::uint64_t>(largest_record_, p.size + kPcapRecordOverhead);
  ++datagrams_;
  runtime_.handoff().decode(p.data, p.size, p.from, p.stamp_ns, p.stamp_ns);
}

void Soak::deliver(std::int64_t t) {
  std::string error;
  while (next_visit_ < visits_.size() && visits_[next_visit_].start_ns <= t) {
    const Visit& v = visits_[next_visit_++];
    if (sessions_[v.session]->rewind(v.start_ns, error)) {
      playing_.push_back(v.session);
    } else {
      log_.error("soak: " + error);
    }
  }
  for (const std::size_t s : playing_) sessions_[s]->deliver_until(t);
  std::erase_if(playing_, [this](std::size_t s) { return sessions_[s]->exhausted(); });
}

void Soak::network_until(std::int64_t until) {
  for (; next_tick_ <= until; next_tick_ += kTickNs) {
    deliver(next_tick_);
    runtime_.handoff().expire(next_tick_);
    recording_.tick(origin_realtime_ + next_tick_);
  }
  deliver(until);
}

void Soak::morning(std::int64_t day_start) {
  const std::int64_t day = day_start / kDayNs;
  const bool broken = day % 4 == 0;
  std::string error;
  if (!util::write_file(config_path_, config_text(day + 1, broken, options_.record_keep), error))
    log_.error("soak: " + error);
  ++(broken ? broken_editions_ : editions_);
  if (broken) fix_at_ = day_start + kFixedAtNs;
}

void Soak::repair() {
  const std::int64_t day = *fix_at_ / kDayNs;
  fix_at_.reset();
  std::string error;
  if (!util::write_file(config_path_, config_text(day + 1, false, options_.record_keep), error))
    log_.error("soak: " + error);
  ++editions_;
}

// As `curtain run` reloads (LiveServer::check_reload).
void Soak::check_reload() {
  const app::ConfigWatch::Check seen = watch_.check();
  for (const std::string& line : seen.warnings) log_.warn(line);
  for (const std::string& line : seen.notes) log_.info(line);
  if (!seen.reload) return;
  config::LoadResult loaded = config::load(config_path_, {}, config::ImageCheck::header);
  if (!loaded.ok()) {
    log_.warn("config " + config_path_ +
              " changed but is invalid; keeping the running config: " + loaded.errors.front().str());
    ++refused_;
    return;
  }
  log_.info("config " + config_path_ + " changed: reloaded");
  watch_.set_tuned_path(loaded.config.config.tuned_path);
  runtime_.reload(loaded.config, "reload of " + config_path_);
  ++reloads_;
}

// One frame of a headless `curtain run` (LiveServer::frame and pace_frame): the substeps
// due, the frame's events taken, reload and refusal logs, then the wait for the next
// substep's boundary, during which the network side hands over what arrived.
void Soak::frame() {
  const int due = runtime_.advance(now_ - last_frame_);
  last_frame_ = now_;
  runtime_.handle_frontend_events(now_);
  // No edition changes sim.timestep_ms, so the frame's substeps are never dealt again.
  for (int i = 0; i < due; ++i) {
    runtime_.substep();
    runtime_.substep_ended(now_);
  }
  events_.clear();
  runtime_.handoff().drain_events(events_);
  runtime_.controller().take_tears();
  runtime_.end_frame(now_, 0.0, due);
  runtime_.frame_done(now_);
  if (now_ >= next_reload_check_) {
    check_reload();
    next_reload_check_ = now_ + kReloadCheckNs;
  }
  for (const std::string& line : runtime_.handoff().take_unrecognised(now_)) log_.warn(line);
  if (const app::InputHandoff::Rejections r = runtime_.handoff().take_rejections(); r.count > 0) {
    log_.warn(std::to_string(r.count) + " control request(s) rejected");
  }
  const sim::FixedStepClock& clock = runtime_.clock();
  const std::int64_t h = clock.timestep_ns();
  std::int64_t wake = now_ + std::clamp<std::int64_t>(h - clock.leftover_ns(), 200'000, 50'000'000);
  wake = std::min(wake, now_ + runtime_.config().sim.step.max_substeps * h - clock.leftover_ns());
  network_until(wake);
  now_ = wake;
}

}  // namespace

void Soak::run(SoakReport& report) {
  const auto wall_start = std::chrono::steady_clock::now();
  // Room for every sample first: a list growing by doubling would be the heap growth measured.
  report.samples.reserve(static_cast<std::size_t>(options_.duration_ns / options_.sample_every_ns) + 3);
  sample(report, wall_start);
  std::int64_t next_sample = options_.sample_every_ns;
  while (runtime_.sim().time_ns() < options_.duration_ns) {
    const std::int64_t clock = options_.start_ns + now_;  // the day's clock
    if (clock >= next_morning_) {
      morning(next_morning_ - kReloadAtNs);
      next_morning_ += kDayNs;
    }
    if (fix_at_ && clock >= *fix_at_) repair();
    frame();
    if (runtime_.sim().time_ns() >= next_sample) {
      sample(report, wall_start);
      next_sample += options_.sample_every_ns;
    }
  }
  recording_.close();  // flushed, the last rotation's files moved
  sample(report, wall_start);
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

namespace {

// Every running total, in one list, to be compared from sample to sample.
std::vector<std::pair<std::string, std::int64_t>> totals(const app::Runtime& runtime, std::uint64_t datagrams,
                                                         std::uint64_t records) {
  const input::OscCounters o = runtime.handoff().counters();
  const input::SourceCounters src = runtime.handoff().source_counters();
  const sim::SimCounters& sim = runtime.sim().counters();
  const app::ControllerCounters& ctl = runtime.controller().counters();
  const auto u = [](std::uint64_t v) { return static_cast<std::int64_t>(v); };
  return {{"datagrams sent", u(datagrams)},
          {"osc.datagrams", u(o.datagrams)},
          {"osc.messages", u(o.messages)},
          {"osc.bundles", u(o.bundles)},
          {"osc.malformed", u(o.malformed)},
          {"osc.unknown", u(o.unknown)},
          {"osc.rejected", u(o.rejected)},
          {"osc.oversized", u(o.oversized)},
          {"osc.invalid_coordinates", u(o.invalid_coordinates)},
          {"osc.out_of_range", u(o.out_of_range)},
          {"osc.late_frames", u(o.late_frames)},
          {"osc.orphaned", u(o.orphaned)},
          {"osc.frame_overflow", u(o.frame_overflow)},
          {"osc.queue_dropped", u(o.queue_dropped)},
          {"osc.control", u(o.control)},
          {"sources.seen", u(src.seen)},
          {"sources.appearances", u(src.appearances)},
          {"sources.evicted", u(src.evicted)},
          {"samples queued", u(runtime.handoff().samples_queued())},
          {"samples_applied", u(sim.samples_applied)},
          {"samples_ended", u(sim.samples_ended)},
          {"samples_rejected", u(sim.samples_rejected)},
          {"substeps", sim.substeps},
          {"sleeping_substeps", sim.sleeping_substeps},
          {"tears_total", u(sim.tears_total)},
          {"resets", ctl.resets},
          {"auto_resets", ctl.auto_resets},
          {"frames", runtime.frames()},
          {"dropped_time_ns", runtime.clock().dropped_ns()},
          {"latency samples", u(runtime.latency().to_substep().summary().count)},
          {"records", u(records)}};
}

struct OnDisk {
  std::uint64_t files = 0, bytes = 0, largest = 0;
  std::vector<std::string> paths;
};

OnDisk recordings_in(const std::string& dir) {
  OnDisk d;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("visit", 0) != 0 || !name.ends_with(".pcap")) continue;
    const std::uint64_t size = entry.file_size(ec);
    ++d.files;
    d.bytes += size;
    d.largest = std::max(d.largest, size);
    d.paths.push_back(entry.path().string());
  }
  return d;
}

// Each file left replays on its own: it opens as `curtain replay` opens it, starts with
// curtain's origin marker and is whole. Returns the datagrams in those that do. (Replay's
// own notes, such as a night's silence shortened to replay.max_gap_s, are not the run's.)
std::uint64_t replayable_in(const OnDisk& disk, const config::Config& config, std::uint64_t& files_ok) {
  util::Logger log(util::LogLevel::error);
  std::uint64_t datagrams = 0;
  files_ok = 0;
  for (const std::string& path : disk.paths) {
    std::string error;
    const auto file = app::RecordedPackets::open(path, config, log, error);
    if (!file || !file->has_origin_marker() || !file->warning().empty() || file->skips().truncated) continue;
    ++files_ok;
    datagrams += file->replayable();
  }
  return datagrams;
}

}  // namespace

void Soak::sample(SoakReport& report, std::chrono::steady_clock::time_point wall_start) {
  Sample s;
  s.sim_ns = runtime_.sim().time_ns();
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  s.rss_kib = proc_status_kib("VmRSS");
  const struct mallinfo2 heap = mallinfo2();
  s.heap_kib = static_cast<long>((heap.uordblks + heap.hblkhd) / 1024);
  s.arena_kib = static_cast<long>(heap.arena / 1024);
  s.visits = next_visit_;
  const OnDisk disk = recordings_in(options_.work_dir);
  s.files = disk.files;
  s.bytes = disk.bytes;
  report.samples.push_back(s);
  const auto now = totals(runtime_, datagrams_, recording_.records());
  for (std::size_t i = 0; i < now.size(); ++i) {
    const bool down = i < last_totals_.size() && static_cast<std::uint64_t>(now[i].second) < last_totals_[i];
    if (now[i].second < 0 || down) {
      went_down_.push_back(now[i].first + " at " + std::to_string(s.sim_ns / kSecondNs) + " s");
    }
  }
  last_totals_.clear();
  for (const auto& [name, value] : now) last_totals_.push_back(static_cast<std::uint64_t>(value));
  if (options_.sampled) options_.sampled(s);
}

void Soak::report_into(SoakReport& r) const {
  const sim::Simulation& sim = runtime_.sim();
  const input::OscCounters o = runtime_.handoff().counters();
  r.sim_ns = sim.time_ns();
  r.rss_peak_kib = proc_status_kib("VmHWM");
  r.rss_final_kib = proc_status_kib("VmRSS");
  for (const auto& [name, value] : totals(runtime_, datagrams_, recording_.records())) {
    r.counters.push_back({name, static_cast<std::uint64_t>(value)});
  }
  r.went_down = went_down_;
  r.visits = visits_.size();
  r.sessions = sessions_.size();
  r.datagrams_sent = datagrams_;
  r.samples_queued = runtime_.handoff().samples_queued();
  r.reloads = reloads_;
  r.reloads_refused = refused_;
  r.editions = editions_;
  r.broken_editions = broken_editions_;
  r.frames = runtime_.frames();
  r.substeps = sim.counters().substeps;
  r.sleeping_substeps = sim.counters().sleeping_substeps;
  r.dropped_ns = runtime_.clock().dropped_ns();
  r.timestep_ns = sim.def().step.timestep_ns;
  r.resets = runtime_.controller().counters().resets;
  r.auto_resets = runtime_.controller().counters().auto_resets;
  r.samples_applied = sim.counters().samples_applied;
  r.samples_ended = sim.counters().samples_ended;
  r.samples_rejected = sim.counters().samples_rejected;
  r.tears = sim.counters().tears_total;
  r.osc_datagrams = o.datagrams;
  r.malformed = o.malformed;
  r.queue_dropped = o.queue_dropped;
  r.kernel_dropped = o.kernel_dropped;
  r.appearances = runtime_.handoff().source_counters().appearances;
  r.finite = sim::measure(sim.cloth()).finite;
  const config::Config& c = runtime_.config();
  r.keep = c.record.keep;
  r.rotate_bytes = limits_of(c).rotate_bytes;
  r.largest_record = largest_record_;
  r.records = recording_.records();
  r.not_recorded = recording_.not_recorded();
  r.files_started = recording_.files();
  const OnDisk disk = recordings_in(options_.work_dir);
  r.files_on_disk = disk.files;
  r.bytes_on_disk = disk.bytes;
  r.largest_file = disk.largest;
  r.recorded_on_disk = replayable_in(disk, c, r.files_replayable);
}

namespace {

void read_log(const std::string& path, SoakReport& r) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const bool warn = line.find(" warn  curtain: ") != std::string::npos;
    const bool error = line.find(" error curtain: ") != std::string::npos;
    r.log_warnings += warn;
    r.log_errors += error;
    if ((warn || error) && r.first_problems.size() < 5) r.first_problems.push_back(line);
  }
}

std::vector<std::string> sessions_in(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".pcap") out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

bool run_soak(const SoakOptions& options, SoakReport& report, std::string& error) {
  const std::vector<std::string> sessions = sessions_in(options.sessions_dir);
  if (sessions.empty()) {
    error = "no .pcap sessions in " + options.sessions_dir;
    return false;
  }
  const std::string config_path = (fs::path(options.work_dir) / "curtain.toml").string();
  if (!util::write_file(config_path, config_text(0, false, options.record_keep), error)) return false;
  const std::string log_path = (fs::path(options.work_dir) / "curtain.log").string();
  std::FILE* log_file = std::fopen(log_path.c_str(), "w");
  if (log_file == nullptr) {
    error = "cannot write " + log_path;
    return false;
  }
  bool ok = false;
  {
    util::Logger log(util::LogLevel::info, log_file);
    const config::LoadResult loaded = config::load(config_path, {}, config::ImageCheck::header);
    if (!loaded.ok()) {
      error = loaded.errors.front().str();
    } else {
      auto soak = std::make_unique<Soak>(options, log, loaded.config, config_path);
      ok = soak->start(sessions, error);
      if (ok) {
        soak->run(report);
        soak->report_into(report);
      }
    }
  }
  std::fclose(log_file);
  if (ok) read_log(log_path, report);
  return ok;
}

// Memory is measured against the sample after every session played once: the decoder's
// sources, the sessions' readers and the allocator's pools have then all grown.
std::size_t memory_baseline(const SoakReport& r) {
  const std::int64_t settle = r.sim_ns > kDayNs ? kDayNs : 0;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    if (r.samples[i].sim_ns >= settle && r.samples[i].visits >= r.sessions) return i;
  }
  return r.samples.empty() ? 0 : r.samples.size() - 1;
}

namespace {

std::string n(std::uint64_t v) { return std::to_string(v); }

}  // namespace

std::vector<std::string> broken_promises(const SoakReport& r, long rss_slack_kib, long heap_slack_kib) {
  std::vector<std::string> out;
  const auto expect = [&out](bool holds, const std::string& what) {
    if (!holds) out.push_back(what);
  };
  for (const std::string& down : r.went_down) out.push_back("counter went down or negative (a wrap): " + down);
  expect(r.finite, "the cloth is not finite");
  expect(r.osc_datagrams == r.datagrams_sent,
         "osc.datagrams " + n(r.osc_datagrams) + " != datagrams sent " + n(r.datagrams_sent));
  expect(r.samples_queued == r.samples_applied + r.samples_ended + r.samples_rejected,
         "samples queued " + n(r.samples_queued) + " != applied " + n(r.samples_applied) + " + ended " +
             n(r.samples_ended) + " + rejected " + n(r.samples_rejected));
  expect(r.malformed == 0 && r.queue_dropped == 0,
         "malformed " + n(r.malformed) + ", queue_dropped " + n(r.queue_dropped) + " (both should be 0)");
  expect(r.resets == r.auto_resets, "resets " + std::to_string(r.resets) + " != auto-resets " +
                                        std::to_string(r.auto_resets) + " (nothing else restarts the cloth)");
  expect(r.dropped_ns == 0 && r.substeps * r.timestep_ns == r.sim_ns,
         "substeps " + std::to_string(r.substeps) + " x h != sim time, or time dropped");
  expect(r.reloads == r.editions && r.reloads_refused == r.broken_editions,
         "reloads " + n(r.reloads) + " (refused " + n(r.reloads_refused) + ") for " + n(r.editions) + " valid and " +
             n(r.broken_editions) + " broken config files written");
  expect(r.records == r.datagrams_sent + static_cast<std::uint64_t>(r.files_started) && r.not_recorded == 0,
         "records " + n(r.records) + " != datagrams " + n(r.datagrams_sent) + " + one marker in each of " +
             std::to_string(r.files_started) + " files, or " + n(r.not_recorded) + " not recorded");
  const std::uint64_t file_bound = r.rotate_bytes + r.largest_record;
  expect(r.files_on_disk <= static_cast<std::uint64_t>(r.keep) && r.largest_file <= file_bound &&
             r.bytes_on_disk <= static_cast<std::uint64_t>(r.keep) * file_bound,
         n(r.files_on_disk) + " recordings of " + n(r.bytes_on_disk) + " bytes (largest " + n(r.largest_file) +
             ") against record.keep " + std::to_string(r.keep) + " x (rotate_mb + one record) " + n(file_bound));
  for (const Sample& s : r.samples) {
    expect(s.files <= static_cast<std::uint64_t>(r.keep) + 1,
           n(s.files) + " recordings at " + std::to_string(s.sim_ns / kSecondNs) + " s (keep + the one rotating)");
  }
  const std::size_t base = memory_baseline(r);
  for (std::size_t i = base; i < r.samples.size(); ++i) {
    expect(r.samples[i].rss_kib <= r.samples[base].rss_kib + rss_slack_kib,
           "RSS " + std::to_string(r.samples[i].rss_kib) + " KiB at " +
               std::to_string(r.samples[i].sim_ns / kSecondNs) + " s, over " + std::to_string(r.samples[base].rss_kib) +
               " + " + std::to_string(rss_slack_kib) + " KiB at " + std::to_string(r.samples[base].sim_ns / kSecondNs) +
               " s");
  }
  expect(r.files_replayable == r.files_on_disk && r.recorded_on_disk <= r.datagrams_sent,
         n(r.files_replayable) + " of " + n(r.files_on_disk) + " recordings replay on their own (marker, whole), " +
             n(r.recorded_on_disk) + " datagrams in them of " + n(r.datagrams_sent) + " sent");
  for (std::size_t i = base; i < r.samples.size(); ++i) {
    expect(r.samples[i].heap_kib <= r.samples[base].heap_kib + heap_slack_kib,
           "heap in use " + std::to_string(r.samples[i].heap_kib) + " KiB at " +
               std::to_string(r.samples[i].sim_ns / kSecondNs) + " s, over " +
               std::to_string(r.samples[base].heap_kib) + " + " + std::to_string(heap_slack_kib) + " KiB");
  }
  expect(r.log_errors == 0, std::to_string(r.log_errors) + " errors in the log");
  return out;
}

std::string describe(const SoakReport& r) {
  const double sim_s = static_cast<double>(r.sim_ns) * 1e-9;
  std::string out = util::format_text(
      "sim time %.2f days (%.0f s) in %.1f s of wall time: %.0fx real time\n"
      "traffic: %llu visits, %llu datagrams, %llu source appearances, %llu tears, %lld auto-resets, %llu reloads "
      "(%llu refused)\n",
      sim_s / 86400.0, sim_s, r.wall_s, sim_s / std::max(r.wall_s, 1e-9), static_cast<unsigned long long>(r.visits),
      static_cast<unsigned long long>(r.datagrams_sent), static_cast<unsigned long long>(r.appearances),
      static_cast<unsigned long long>(r.tears), static_cast<long long>(r.auto_resets),
      static_cast<unsigned long long>(r.reloads), static_cast<unsigned long long>(r.reloads_refused));
  const std::size_t base = memory_baseline(r);
  out += util::format_text(
      "memory: RSS %ld KiB at %.0f h, %ld KiB at the end, peak (VmHWM) %ld KiB; at the start, each day's end and the "
      "end:",
      r.samples.empty() ? 0L : r.samples[base].rss_kib,
      r.samples.empty() ? 0.0 : static_cast<double>(r.samples[base].sim_ns) / 3.6e12, r.rss_final_kib, r.rss_peak_kib);
  long heap_max = 0;
  for (const Sample& s : r.samples) {
    if (s.sim_ns % kDayNs == 0 || &s == &r.samples.back()) out += " " + std::to_string(s.rss_kib);
    if (&s >= &r.samples[base]) heap_max = std::max(heap_max, s.heap_kib);
  }
  if (!r.samples.empty()) {
    out += util::format_text(
        "\nheap in use (malloc): %ld KiB then, %ld KiB at the end, at most %ld KiB in between; the main arena %ld KiB "
        "then, %ld KiB at the end",
        r.samples[base].heap_kib, r.samples.back().heap_kib, heap_max, r.samples[base].arena_kib,
        r.samples.back().arena_kib);
  }
  out += util::format_text(
      "\nrecordings: %llu files, %llu bytes on disk (record.keep %d x rotate_mb %.0f MB = %llu), largest %llu; %d "
      "files started; %llu of the files left replay on their own, %llu datagrams\n",
      static_cast<unsigned long long>(r.files_on_disk), static_cast<unsigned long long>(r.bytes_on_disk), r.keep,
      static_cast<double>(r.rotate_bytes) * 1e-6,
      static_cast<unsigned long long>(static_cast<std::uint64_t>(r.keep) * r.rotate_bytes),
      static_cast<unsigned long long>(r.largest_file), r.files_started,
      static_cast<unsigned long long>(r.files_replayable), static_cast<unsigned long long>(r.recorded_on_disk));
  out += "counters:";
  for (const Counter& c : r.counters) out += " " + c.name + " " + std::to_string(c.value) + ";";
  out += util::format_text("\nlog: %d warnings, %d errors\n", r.log_warnings, r.log_errors);
  for (const std::string& line : r.first_problems) out += "  " + line + "\n";
  return out;
}

}  // namespace curtain::soak
