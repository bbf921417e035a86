// --record: every datagram into a pcap file, one file at a time, never overwriting. An
// existing file is rotated out of the way first (visit.pcap → visit.1.pcap → visit.2.pcap
// ..., keeping record.keep files), and a long run starts a new file by size
// (record.rotate_mb) or age (record.rotate_s). Every file starts with its own origin
// marker, so each one replays on its own from its first moment.
//
// Used by one thread at a time: the network thread while the listener runs.
#pragma once

#include <cstdint>
#include <string>

#include "input/pcap/pcap_file.hpp"
#include "server/app/logger.hpp"

namespace curtain::app {

// `path` with `index` before its extension: ("visit.pcap", 2) → "visit.2.pcap";
// ("visit", 2) → "visit.2". Index 0 is `path` itself.
std::string rotated_name(const std::string& path, int index);

// Makes room for a new `path`: deletes the file `keep` − 1 rotations back, moves the rest
// one place back (path → path.1 ...). Returns "" or what went wrong. Missing files are
// skipped, so gaps left by hand are fine; only regular files move (a device such as
// /dev/null or a FIFO is never renamed).
std::string rotate_files(const std::string& path, int keep);

struct RecordLimits {
  int keep = 10;                  // record.keep
  std::uint64_t rotate_bytes = 0;  // record.rotate_mb in bytes; 0 never
  std::int64_t rotate_ns = 0;      // record.rotate_s in ns; 0 never
};

class Recording {
 public:
  explicit Recording(Logger& log) : log_(log) {}

  // Rotates an existing `path`, then starts it with the origin marker of `start_realtime_ns`.
  // `listening` ("osc.ports=[12345, 7110, 3333]") goes into every file's marker, so each
  // one replays on the ports it was recorded on.
  bool open(const std::string& path, const RecordLimits& limits, const std::string& listening,
            std::int64_t start_realtime_ns, std::string& error);
  bool is_open() const { return writer_.is_open(); }
  void set_limits(const RecordLimits& limits) { limits_ = limits; }

  // Appends one datagram stamped `time_realtime_ns`; starts a new file first when the
  // current one is full.
  void write(const pcap::UdpDatagram& d);
  // About every 100 ms: flushes every 0.5 s (a crash loses at most that), and starts a
  // new file when the current one is older than rotate_s.
  void tick(std::int64_t now_realtime_ns);
  void close();

  // Records written to every file of this run, markers included.
  std::uint64_t records() const { return records_before_ + writer_.records(); }
  // Files this run started (1 + the rotations).
  int files() const { return files_; }

 private:
  bool start(std::int64_t start_realtime_ns);
  void check_error();

  Logger& log_;
  pcap::PcapWriter writer_;
  std::string path_;
  std::string listening_;
  RecordLimits limits_;
  std::int64_t file_start_ns_ = 0;  // realtime of the current file's marker
  std::int64_t next_flush_ns_ = 0;
  std::uint64_t records_before_ = 0;
  std::uint64_t oversize_before_ = 0;
  int files_ = 0;
  bool told_error_ = false;
};

}  // namespace curtain::app
