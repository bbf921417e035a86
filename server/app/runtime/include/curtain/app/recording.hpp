// --record: every datagram into a pcap file, one file at a time, never overwriting. An
// existing file is rotated out of the way first (visit.pcap → visit.1.pcap → visit.2.pcap
// ..., keeping record.keep files), and a long run starts a new file by size
// (record.rotate_mb) or age (record.rotate_s). Every file starts with its own origin
// marker, so each one replays on its own from its first moment.
//
// The network thread writes; what a rotation costs there does not grow with record.keep:
// it renames the current file once (to visit.rotating.pcap) and opens a new one, and a
// worker thread moves the older files one place back and the renamed one to visit.1.pcap.
// A file is at least kMinFileAgeNs old before it rotates, so rotations are bounded per
// second whatever the settings and the traffic.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "curtain/pcap/pcap_file.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::app {

// `path` with `index` before its extension: ("visit.pcap", 2) → "visit.2.pcap";
// ("visit", 2) → "visit.2". Index 0 is `path` itself.
std::string rotated_name(const std::string& path, int index);
// Where the file that was `path` waits during a rotation: "visit.rotating.pcap". One
// left behind by a run stopped mid-rotation is put back in order at the next start.
std::string rotating_name(const std::string& path);

// Makes room for a new `path`: shift_into_first(path, keep, path), so an existing file
// becomes path.1 and a gap in the numbering (a file deleted by hand) is filled before the
// oldest is deleted. Returns "" or what went wrong. Only a regular file moves (a device
// such as /dev/null or a FIFO is written in place, never renamed); without one at `path`
// nothing moves.
std::string rotate_files(const std::string& path, int keep);
// Moves `from` to path.1, first moving path.1, path.2 ... one place back up to the first
// free index; only when none of them is free is the oldest (path.(keep − 1)) deleted, so
// a job cut short and run again loses nothing, and files behind the gap, or beyond keep,
// stay as they are. A keep below 2 acts as 2 (path.1 is the only place to fill): an
// existing file is never deleted to make room for the new one. Returns "" or what went wrong.
std::string shift_into_first(const std::string& path, int keep, const std::string& from);

struct RecordLimits {
  int keep = 10;                   // record.keep
  std::uint64_t rotate_bytes = 0;  // record.rotate_mb in bytes; 0 never
  std::int64_t rotate_ns = 0;      // record.rotate_s in ns; 0 never
};

// The youngest a file may be when it rotates: one rotation a second at most, even when a
// flood fills record.rotate_mb faster (the file then holds more until it is this old).
constexpr std::int64_t kMinFileAgeNs = 1'000'000'000;

// Runs shift_into_first on its own thread, one job at a time.
class FileShifter {
 public:
  FileShifter() = default;
  ~FileShifter();  // finishes the job under way
  FileShifter(const FileShifter&) = delete;
  FileShifter& operator=(const FileShifter&) = delete;

  // False while a job is under way (the caller tries again later).
  bool idle() const;
  void start(const std::string& path, int keep, const std::string& from);
  // Waits for the job under way, if any.
  void wait();
  // "" or what the last finished job reported, once.
  std::string take_error();

 private:
  void run();

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;
  bool busy_ = false, quit_ = false;
  std::string path_, from_, error_;
  int keep_ = 0;
};

class Recording {
 public:
  explicit Recording(util::Logger& log) : log_(log) {}

  // Rotates an existing `path`, then starts it with the origin marker of `start_realtime_ns`.
  // `listening` ("osc.ports=[12345, 7110, 3333]") goes into every file's marker, so each
  // one replays on the ports it was recorded on.
  bool open(const std::string& path, const RecordLimits& limits, const std::string& listening,
            std::int64_t start_realtime_ns, std::string& error);
  bool is_open() const { return opened_; }
  void set_limits(const RecordLimits& limits) { limits_ = limits; }

  // Appends one datagram stamped `time_realtime_ns`; starts a new file first when the
  // current one is full.
  void write(const pcap::UdpDatagram& d);
  // About every 100 ms: flushes every 0.5 s (a crash loses at most that), and starts a
  // new file when the current one is older than rotate_s.
  void tick(std::int64_t now_realtime_ns);
  // Flushes, waits for a rotation under way and says what was recorded in one line.
  void close();

  // Records in every file of this run, markers included: only those that are in a file.
  std::uint64_t records() const { return records_before_ + (writer_live_ ? writer_.records() : 0); }
  // Datagrams handed to the recording that are in no file (writing failed).
  std::uint64_t not_recorded() const {
    return lost_before_ + (writer_live_ ? writer_.not_written() : 0) + paused_datagrams_;
  }
  // Files this run started (1 + the rotations).
  int files() const { return files_; }

 private:
  bool rotation_due(std::int64_t now_realtime_ns) const;
  bool rotate(std::int64_t now_realtime_ns);
  bool start_file(std::int64_t start_realtime_ns);
  void retire_writer();
  void check_failure();
  void stop_rotating(const std::string& why);

  util::Logger& log_;
  pcap::PcapWriter writer_;
  FileShifter shifter_;
  std::string path_;
  std::string listening_;
  RecordLimits limits_;
  std::int64_t file_start_ns_ = 0;  // realtime of the current file's marker
  std::int64_t next_flush_ns_ = 0;
  std::uint64_t records_before_ = 0;  // in the files of this run before the current one
  std::uint64_t oversize_before_ = 0;
  std::uint64_t lost_before_ = 0;
  std::uint64_t paused_datagrams_ = 0;  // arrived while no file could be written
  int files_ = 0;
  bool opened_ = false;
  bool writer_live_ = false;   // writer_'s counts are not yet in the *_before_ ones
  bool regular_ = true;        // a device or FIFO is written in place, never rotated
  bool paused_ = false;        // writing failed; waits for the next rotation by age
  bool rotation_off_ = false;  // a rename failed: the current file grows from here on
  bool told_failure_ = false;  // a failure is logged once a run
};

}  // namespace curtain::app
