// A season in minutes: days of visitor traffic through the live server's path on a virtual
// clock. The shipped sessions come in turn with gaps of minutes to hours between visitors,
// each through the decode entry the network thread uses (InputHandoff) and into a
// recording that rotates by size (record.rotate_mb, record.keep); the Runtime runs in live
// mode, a frame per substep as a headless server paces them; the config file is rewritten
// every simulated morning and reloaded as `curtain run` reloads it; auto-reset mends what
// the hands tore. Nothing sleeps: the clock advances as fast as the CPU runs the frames.
// Used by gallery.Soak.* (a short run) and bench/week_soak.sh (the week).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace curtain::soak {

constexpr std::int64_t kSecondNs = 1'000'000'000;
constexpr std::int64_t kHourNs = 3600 * kSecondNs;
constexpr std::int64_t kDayNs = 24 * kHourNs;

struct Sample {
  std::int64_t sim_ns = 0;
  double wall_s = 0.0;
  long rss_kib = 0;
  // Bytes malloc hands out now (mallinfo2: in use, mapped blocks included), KiB: a leak
  // grows it; RSS also grows with the heap's fragmentation, which glibc keeps.
  long heap_kib = 0;
  long arena_kib = 0;       // what malloc's main arena holds from the system (mallinfo2's arena)
  std::uint64_t files = 0;  // recordings on disk
  std::uint64_t bytes = 0;
  std::uint64_t visits = 0;  // visitors so far
};

struct SoakOptions {
  std::int64_t duration_ns = 7 * kDayNs;   // sim time to run
  std::int64_t start_ns = 0;               // the time of day the run starts at (0: midnight of day one)
  int record_keep = 4;                     // record.keep (record.rotate_mb is 1)
  std::string sessions_dir;                // the shipped sessions (tests/data/sessions)
  std::string work_dir;                    // an empty folder: the config file, the recordings, the log
  std::uint64_t seed = 1;                  // the visitors' schedule
  std::int64_t sample_every_ns = kHourNs;  // RSS, files and counters are sampled this often
  // Told after each sample (progress for a person watching a long run); may be empty.
  std::function<void(const Sample&)> sampled;
};

// The schedule of one simulated day: closed until 10:00 and from 18:00, the config file
// rewritten at 09:00 (on day one and every fourth day after it first with an error, fixed
// at 09:30), visitors in between.
constexpr std::int64_t kReloadAtNs = 9 * kHourNs;
constexpr std::int64_t kFixedAtNs = kReloadAtNs + kHourNs / 2;
constexpr std::int64_t kOpenNs = 10 * kHourNs;
constexpr std::int64_t kCloseNs = 18 * kHourNs;

// One running total at the end (none may ever go down: a wrap would).
struct Counter {
  std::string name;
  std::uint64_t value = 0;
};

struct SoakReport {
  double wall_s = 0.0;
  std::int64_t sim_ns = 0;
  long rss_peak_kib = 0;  // VmHWM: the most the process ever held
  long rss_final_kib = 0;
  std::vector<Sample> samples;
  std::vector<Counter> counters;
  std::vector<std::string> went_down;  // counters smaller at a sample than at the one before
  std::uint64_t visits = 0;
  std::uint64_t sessions = 0;        // shipped sessions found
  std::uint64_t datagrams_sent = 0;  // handed to the decode entry
  std::uint64_t samples_queued = 0;  // samples the decoder queued for the sim
  std::uint64_t reloads = 0, reloads_refused = 0;
  std::uint64_t editions = 0, broken_editions = 0;  // config files written: valid, and with an error
  std::int64_t frames = 0, substeps = 0, sleeping_substeps = 0, dropped_ns = 0, timestep_ns = 0;
  std::int64_t resets = 0, auto_resets = 0;
  std::uint64_t samples_applied = 0, samples_ended = 0, samples_rejected = 0, tears = 0;
  std::uint64_t osc_datagrams = 0, malformed = 0, queue_dropped = 0, kernel_dropped = 0;
  std::uint64_t appearances = 0;
  bool finite = false;
  // The recording.
  int keep = 0;
  std::uint64_t rotate_bytes = 0;
  std::uint64_t largest_record = 0;  // bytes of the largest datagram's pcap record
  std::uint64_t records = 0, not_recorded = 0;
  int files_started = 0;
  std::uint64_t files_on_disk = 0, bytes_on_disk = 0, largest_file = 0;
  std::uint64_t files_replayable = 0;  // of those, the ones `curtain replay` reads whole, marker first
  std::uint64_t recorded_on_disk = 0;  // the datagrams in them
  // The log (info and above): warnings and errors, and the first of them.
  int log_warnings = 0, log_errors = 0;
  std::vector<std::string> first_problems;
};

// Runs it; false with `error` only when it cannot start (no sessions, no folder).
bool run_soak(const SoakOptions& options, SoakReport& report, std::string& error);

// What must hold after a run, each a line saying what was compared; empty when all do.
// Memory: no sample's RSS more than `rss_slack_kib`, and no sample's heap in use more than
// `heap_slack_kib`, above the first sample's taken once every session has played (and, in
// a run of more than a day, the first day is over).
std::vector<std::string> broken_promises(const SoakReport& report, long rss_slack_kib, long heap_slack_kib);

// The sample memory is measured against: the first once every session has played (and,
// in a run of more than a day, the first day is over).
std::size_t memory_baseline(const SoakReport& report);

// The short report bench/week_soak.sh prints.
std::string describe(const SoakReport& report);

}  // namespace curtain::soak
