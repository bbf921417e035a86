// --record's file rotation and its write failures, on real files in a temporary
// directory (and a small tmpfs for a full disk).
#include <gtest/gtest.h>

#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

#include "curtain/app/recording.hpp"
#include "curtain/pcap/pcap_file.hpp"
#include "tests/support/process.hpp"

namespace curtain::app {
namespace {

std::string temp_path(const std::string& name) { return curtain::testing::temp_dir("recording") + "/" + name; }

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string read(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool exists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

TEST(Recording, RotatedNamesPutTheIndexBeforeTheExtension) {
  EXPECT_EQ(rotated_name("visit.pcap", 0), "visit.pcap");
  EXPECT_EQ(rotated_name("visit.pcap", 1), "visit.1.pcap");
  EXPECT_EQ(rotated_name("/var/lib/curtain/visit.pcap", 12), "/var/lib/curtain/visit.12.pcap");
  EXPECT_EQ(rotated_name("visit", 2), "visit.2");
  EXPECT_EQ(rotated_name("/srv/rec.d/visit", 1), "/srv/rec.d/visit.1") << "a dot in a folder is not an extension";
  EXPECT_EQ(rotated_name("/srv/.hidden", 1), "/srv/.hidden.1");
}

TEST(Recording, RotationKeepsKeepFilesAndDropsTheOldest) {
  const std::string path = temp_path("visit.pcap");
  for (int i = 0; i < 5; ++i) std::remove(rotated_name(path, i).c_str());
  // Four runs of a keep = 3 recording: each rotation moves every file one place back.
  for (const char* run : {"first", "second", "third", "fourth"}) {
    ASSERT_EQ(rotate_files(path, 3), "");
    EXPECT_FALSE(exists(path)) << "the new file's name is free";
    write(path, run);
  }
  EXPECT_EQ(read(path), "fourth");
  EXPECT_EQ(read(rotated_name(path, 1)), "third");
  EXPECT_EQ(read(rotated_name(path, 2)), "second");
  EXPECT_FALSE(exists(rotated_name(path, 3))) << "'first' was the oldest beyond keep = 3";
}

// A file deleted by hand leaves a gap that the next rotation fills before it deletes
// anything: with keep = 3, visit.pcap and visit.2.pcap (visit.1 gone) both stay. Behind the
// gap nothing moves, and a file beyond keep (left by a run that kept more) is not touched.
TEST(Recording, AGapLeftByHandIsFilledBeforeAnythingIsDeleted) {
  const std::string path = temp_path("gap.pcap");
  for (int i = 0; i < 8; ++i) std::remove(rotated_name(path, i).c_str());
  write(path, "now");
  write(rotated_name(path, 2), "older");  // visit.1 was deleted by hand
  write(rotated_name(path, 6), "stray");  // beyond keep
  ASSERT_EQ(rotate_files(path, 3), "");
  EXPECT_FALSE(exists(path));
  EXPECT_EQ(read(rotated_name(path, 1)), "now");
  EXPECT_EQ(read(rotated_name(path, 2)), "older") << "kept: there was room for it";
  EXPECT_FALSE(exists(rotated_name(path, 3)));
  // No gap left: the oldest within keep makes room.
  write(path, "newer");
  ASSERT_EQ(rotate_files(path, 3), "");
  EXPECT_EQ(read(rotated_name(path, 1)), "newer");
  EXPECT_EQ(read(rotated_name(path, 2)), "now");
  EXPECT_FALSE(exists(rotated_name(path, 3))) << "'older' was the oldest of keep = 3";
  EXPECT_EQ(read(rotated_name(path, 6)), "stray");
  // Without a file at the name itself, nothing moves.
  ASSERT_EQ(rotate_files(path, 3), "");
  EXPECT_EQ(read(rotated_name(path, 1)), "newer");
  EXPECT_EQ(read(rotated_name(path, 2)), "now");
}

// record.keep is at least 2 (the schema refuses 1): the new file and the one before it. The
// functions take a smaller keep as 2, so an existing recording is never deleted to make
// room for the new one.
TEST(Recording, KeepTwoOrLessKeepsTheNewFileAndTheOneBeforeIt) {
  for (const int keep : {2, 1, 0}) {
    const std::string path = temp_path("keep" + std::to_string(keep) + ".pcap");
    for (int i = 0; i < 4; ++i) std::remove(rotated_name(path, i).c_str());
    for (const char* run : {"first", "second", "third"}) {
      ASSERT_EQ(rotate_files(path, keep), "");
      write(path, run);
    }
    EXPECT_EQ(read(path), "third") << keep;
    EXPECT_EQ(read(rotated_name(path, 1)), "second") << keep;
    EXPECT_FALSE(exists(rotated_name(path, 2))) << keep;
    const std::string from = rotating_name(path);
    write(from, "staged");
    ASSERT_EQ(shift_into_first(path, keep, from), "");
    EXPECT_EQ(read(rotated_name(path, 1)), "staged") << keep;
    EXPECT_FALSE(exists(rotated_name(path, 2))) << keep;
    EXPECT_EQ(read(path), "third") << keep;
  }
}

TEST(Recording, ADeviceIsWrittenInPlaceAndNeverRenamed) {
  ASSERT_EQ(rotate_files("/dev/null", 3), "");
  struct stat st {};
  ASSERT_EQ(stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_FALSE(exists("/dev/null.1"));
}

TEST(Recording, AShiftFillsTheFirstGapAndDeletesTheOldestOnlyWhenThereIsNone) {
  const std::string path = temp_path("shift.pcap");
  const std::string from = rotating_name(path);
  EXPECT_EQ(from, temp_path("shift.rotating.pcap"));
  for (int i = 0; i < 6; ++i) std::remove(rotated_name(path, i).c_str());
  write(rotated_name(path, 1), "one");
  write(rotated_name(path, 3), "three");  // a gap at 2
  write(from, "new");
  ASSERT_EQ(shift_into_first(path, 4, from), "");
  EXPECT_FALSE(exists(from));
  EXPECT_EQ(read(rotated_name(path, 1)), "new");
  EXPECT_EQ(read(rotated_name(path, 2)), "one") << "moved into the gap";
  EXPECT_EQ(read(rotated_name(path, 3)), "three") << "behind the gap nothing moves";
  write(from, "newer");
  ASSERT_EQ(shift_into_first(path, 4, from), "");  // no gap left within keep = 4
  EXPECT_EQ(read(rotated_name(path, 1)), "newer");
  EXPECT_EQ(read(rotated_name(path, 2)), "new");
  EXPECT_EQ(read(rotated_name(path, 3)), "one");
  EXPECT_FALSE(exists(rotated_name(path, 4))) << "'three', the oldest, made room";
}

constexpr std::int64_t kStart = 1'800'000'000'000'000'000;  // realtime ns
constexpr std::int64_t kMs = 1'000'000;

pcap::UdpDatagram datagram(std::int64_t time_ns, std::size_t bytes) {
  pcap::UdpDatagram d;
  d.time_ns = time_ns;
  d.src_addr = d.dst_addr = 0x7f000001;
  d.src_port = 40000;
  d.dst_port = 3333;
  d.payload.assign(bytes, 0x2a);
  return d;
}

struct FileCount {
  std::uint64_t records = 0, markers = 0;
  bool truncated = false;
};

FileCount count(const std::string& path) {
  FileCount c;
  pcap::PcapReader reader;
  std::string error;
  if (!reader.open(path, error)) return c;
  pcap::UdpDatagram d;
  while (reader.next(d)) {
    ++c.records;
    if (pcap::parse_origin_marker(d)) ++c.markers;
  }
  c.truncated = reader.stats().truncated;
  return c;
}

// A log in memory, to count what the recording said.
class MemoryLog {
 public:
  MemoryLog() : file_(open_memstream(&buffer_, &size_)), log_(util::LogLevel::info, file_) {}
  ~MemoryLog() {
    std::fclose(file_);
    std::free(buffer_);
  }
  util::Logger& log() { return log_; }
  std::string text() {
    std::fflush(file_);
    return std::string(buffer_, size_);
  }
  std::size_t count(const std::string& needle) {
    const std::string t = text();
    std::size_t n = 0;
    for (std::size_t at = t.find(needle); at != std::string::npos; at = t.find(needle, at + 1)) ++n;
    return n;
  }

 private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  std::FILE* file_;
  util::Logger log_;
};

// A file a stopped rotation left is put back as F.1 before the run starts; when that
// cannot be done (here F.2, the oldest kept with keep = 3, is a directory), the run does
// not start, says why, and the left file stays where it is.
TEST(Recording, AStoppedRotationsFileThatCannotBePutBackStopsTheRunAndSaysWhy) {
  const std::string path = temp_path("put-back.pcap");
  const std::string staged = rotating_name(path), oldest = rotated_name(path, 2);
  write(staged, "left by a stopped rotation");
  write(rotated_name(path, 1), "one");
  ASSERT_EQ(mkdir(oldest.c_str(), 0700), 0);
  MemoryLog log;
  Recording r(log.log());
  std::string error;
  EXPECT_FALSE(r.open(path, RecordLimits{3, 0, 0}, "osc.ports=[3333]", kStart, error));
  EXPECT_EQ(error, "cannot delete " + oldest + ": not a regular file (putting back a file a stopped rotation left)");
  EXPECT_EQ(read(staged), "left by a stopped rotation");
  EXPECT_EQ(read(rotated_name(path, 1)), "one");
  EXPECT_FALSE(exists(path));
  rmdir(oldest.c_str());
}

// A rotation waits for the last one's files to have moved (on the shifter's thread). These
// tests feed seconds of datagrams in milliseconds, so after a rotation (the file count
// went up from `before`) they let the shifter finish, as the seconds between two rotations
// would: otherwise a loaded machine would postpone rotations the test counts.
void wait_for_the_shifter(const Recording& r, int before, const std::string& path) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (r.files() != before && exists(rotating_name(path)) && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::yield();
  }
}

// record.rotate_mb's floor and a flood: 6 MB a second into 1 MB files would have started
// a file every 170 datagrams; a file is at least a second old when it rotates, so 5 s of
// it make 5 files, and keep = 10000 costs the network thread nothing more.
TEST(Recording, AFloodRotatesAtMostOnceASecondWhateverTheSize) {
  const std::string dir = curtain::testing::temp_dir("recording-flood");
  const std::string path = dir + "/flood.pcap";
  MemoryLog log;
  std::uint64_t written = 0;
  {
    Recording r(log.log());
    std::string error;
    ASSERT_TRUE(r.open(path, RecordLimits{10000, 1'000'000, 0}, "osc.ports=[3333]", kStart, error)) << error;
    for (std::int64_t t = 0; t < 5000 * kMs; t += kMs / 5) {  // 5,000 datagrams a second
      const int before = r.files();
      r.write(datagram(kStart + t, 1200));
      ++written;
      if (t % (100 * kMs) == 0) r.tick(kStart + t);
      wait_for_the_shifter(r, before, path);
    }
    r.close();
    EXPECT_EQ(r.files(), 5);
    EXPECT_EQ(r.not_recorded(), 0u);
  }
  std::uint64_t records = 0, markers = 0;
  int files = 0;
  for (; exists(rotated_name(path, files)); ++files) {
    const FileCount c = count(rotated_name(path, files));
    EXPECT_EQ(c.markers, 1u) << rotated_name(path, files) << " starts with its own marker";
    EXPECT_FALSE(c.truncated);
    records += c.records;
    markers += c.markers;
  }
  EXPECT_EQ(files, 5) << "visit.pcap and visit.1 .. visit.4: the names the README promises";
  EXPECT_FALSE(exists(rotating_name(path)));
  EXPECT_EQ(records - markers, written) << "no datagram lost between files";
  EXPECT_EQ(log.count("recording: started a new"), 4u);
}

// The closing line names the records, the files and the newest, and the datagrams too
// large for a pcap record that were left out.
TEST(Recording, TheClosingLineCountsTheFilesAndTheDatagramsTooLargeToWrite) {
  const std::string path = curtain::testing::temp_dir("recording-closing") + "/close.pcap";
  MemoryLog log;
  {
    Recording r(log.log());
    std::string error;
    ASSERT_TRUE(r.open(path, RecordLimits{10, 0, 1000 * kMs}, "osc.ports=[3333]", kStart, error)) << error;
    for (std::int64_t t = 0; t <= 2500 * kMs; t += 100 * kMs) {
      const int before = r.files();
      r.write(datagram(kStart + t, 100));
      r.tick(kStart + t);
      wait_for_the_shifter(r, before, path);
    }
    r.write(datagram(kStart + 2500 * kMs, 70'000));
    r.close();
    EXPECT_EQ(r.files(), 3);
    EXPECT_EQ(log.count("recording closed: " + std::to_string(r.records()) + " records in 3 files, the newest " + path +
                        " (1 datagrams over 65507 bytes not written)"),
              1u)
        << log.text();
  }
}

// A file where the rotation stages the current one stops the rotations for the run, says
// so, and the recording goes on in the one file.
TEST(Recording, AFileInTheRotationsWayStopsTheRotationsAndSaysSo) {
  const std::string path = curtain::testing::temp_dir("recording-in-the-way") + "/way.pcap";
  MemoryLog log;
  Recording r(log.log());
  std::string error;
  ASSERT_TRUE(r.open(path, RecordLimits{10, 0, 1000 * kMs}, "osc.ports=[3333]", kStart, error)) << error;
  std::FILE* blocker = std::fopen(rotating_name(path).c_str(), "w");
  ASSERT_NE(blocker, nullptr);
  std::fclose(blocker);
  for (std::int64_t t = 0; t <= 2500 * kMs; t += 100 * kMs) {
    r.write(datagram(kStart + t, 100));
    r.tick(kStart + t);
  }
  r.close();
  EXPECT_EQ(r.files(), 1);
  EXPECT_EQ(log.count("recording: " + rotating_name(path) + " is in the way; no more new files this run, " + path +
                      " goes on growing"),
            1u)
      << log.text();
  EXPECT_EQ(log.count("recording closed: " + std::to_string(r.records()) + " records in " + path), 1u) << log.text();
  std::remove(rotating_name(path).c_str());
}

// Files of a recording fed `datagram_every` apart (0: none) and ticked every 100 ms, as the
// network thread does, for `run_ns`: how many files it made, and the start of each.
struct AgeRun {
  int files = 0;
  std::vector<std::int64_t> starts;
};
AgeRun run_by_age(const std::string& name, std::int64_t rotate_ns, std::int64_t datagram_every, std::int64_t run_ns) {
  const std::string path = curtain::testing::temp_dir("recording-age-" + name) + "/age.pcap";
  MemoryLog log;
  AgeRun out;
  {
    Recording r(log.log());
    std::string error;
    EXPECT_TRUE(r.open(path, RecordLimits{100, 0, rotate_ns}, "osc.ports=[3333]", kStart, error)) << error;
    for (std::int64_t t = 0; t <= run_ns; t += 10 * kMs) {
      const int before = r.files();
      if (datagram_every > 0 && t % datagram_every == 0) r.write(datagram(kStart + t, 100));
      if (t % (100 * kMs) == 0) r.tick(kStart + t);
      wait_for_the_shifter(r, before, path);
    }
    r.close();
    out.files = r.files();
  }
  for (int i = out.files - 1; i >= 0; --i) {
    pcap::PcapReader reader;
    std::string error;
    pcap::UdpDatagram d;
    if (reader.open(rotated_name(path, i), error) && reader.next(d)) {
      const auto marker = pcap::parse_origin_marker(d);
      out.starts.push_back(marker ? *marker - kStart : -1);
    }
  }
  return out;
}

// record.rotate_s: a new file every rotate_s exactly, from the ticks alone when nothing
// arrives; and however small rotate_ns is (the schema's floor is 1 s, a caller's need not
// be), at most one a second: 5 s make 5 files, not 25.
TEST(Recording, ARotationByAgeComesEveryRotateSAndAtMostOnceASecond) {
  const AgeRun every_2s = run_by_age("2s", 2'000 * kMs, 10 * kMs, 9'500 * kMs);
  EXPECT_EQ(every_2s.files, 5);
  EXPECT_EQ(every_2s.starts, (std::vector<std::int64_t>{0, 2'000 * kMs, 4'000 * kMs, 6'000 * kMs, 8'000 * kMs}));
  const AgeRun quiet = run_by_age("quiet", 1'000 * kMs, 0, 3'050 * kMs);
  EXPECT_EQ(quiet.files, 4) << "the tick rotates a file nobody writes to";
  const AgeRun tiny = run_by_age("tiny", 200 * kMs, 10 * kMs, 4'990 * kMs);
  EXPECT_EQ(tiny.files, 5);
  ASSERT_EQ(tiny.starts.size(), 5u);
  for (std::size_t i = 1; i < tiny.starts.size(); ++i) {
    EXPECT_GE(tiny.starts[i] - tiny.starts[i - 1], kMinFileAgeNs) << i;
  }
}

// A small file system of our own, mounted for one test: a full disk for real (ENOSPC).
class SmallDisk {
 public:
  explicit SmallDisk(const std::string& name, const char* size) : dir_(curtain::testing::temp_dir(name)) {
    mounted_ = mount("tmpfs", dir_.c_str(), "tmpfs", 0, (std::string("size=") + size).c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& dir() const { return dir_; }
  // Takes every free byte but `leave` with one file.
  void fill(const std::string& name, std::size_t leave = 0) {
    std::FILE* f = std::fopen((dir_ + "/" + name).c_str(), "w");
    const std::string block(4096, 'f');
    while (std::fwrite(block.data(), 1, block.size(), f) == block.size() && std::fflush(f) == 0) {
    }
    std::fclose(f);
    if (leave > 0) truncate((dir_ + "/" + name).c_str(), static_cast<off_t>(file_size(name) - leave));
  }
  std::size_t file_size(const std::string& name) const {
    struct stat st {};
    return stat((dir_ + "/" + name).c_str(), &st) == 0 ? static_cast<std::size_t>(st.st_size) : 0;
  }

 private:
  std::string dir_;
  bool mounted_ = false;
};

// The disk fills mid-file, is cleared, fills again at the next file: the first failure
// is logged once, each file is cut at its last whole record (it reads to its end), the
// recording starts again when a rotation by age finds room, and the closing line counts
// exactly the records that are in the files.
TEST(Recording, AFullDiskIsLoggedOnceAndOnlyRecordsInTheFilesAreCounted) {
  SmallDisk disk("recording-full", "2m");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root or CAP_SYS_ADMIN)";
  const std::string path = disk.dir() + "/visit.pcap";
  MemoryLog log;
  disk.fill("filler", 300'000);
  Recording r(log.log());
  std::string error;
  ASSERT_TRUE(r.open(path, RecordLimits{10, 0, 2'000 * kMs}, "osc.ports=[3333]", kStart, error)) << error;
  std::uint64_t handed = 0;
  auto stream = [&](std::int64_t from, std::int64_t to) {
    for (std::int64_t t = from; t < to; t += kMs) {
      r.write(datagram(kStart + t, 700));
      ++handed;
      if (t % (100 * kMs) == 0) r.tick(kStart + t);
    }
  };
  stream(0, 1'000 * kMs);  // 700 kB into 300 kB of room
  EXPECT_GT(r.not_recorded(), 0u) << "the disk filled";
  std::remove((disk.dir() + "/filler").c_str());
  disk.fill("filler2", 1'200'000);   // room again, for a while
  stream(1'000 * kMs, 6'000 * kMs);  // rotations at 2 s and 4 s; the second file fills too
  r.close();
  EXPECT_EQ(log.count(" error "), 1u) << "one error line for both failures: " << log.text();
  EXPECT_NE(log.text().find("No space left on device"), std::string::npos) << log.text();
  std::uint64_t in_files = 0, markers = 0;
  for (int i = 0; exists(rotated_name(path, i)); ++i) {
    const FileCount c = count(rotated_name(path, i));
    EXPECT_FALSE(c.truncated) << rotated_name(path, i) << " ends on a whole record";
    in_files += c.records;
    markers += c.markers;
  }
  EXPECT_GE(r.files(), 2) << "it started again once there was room: " << log.text();
  EXPECT_EQ(markers, static_cast<std::uint64_t>(r.files()));
  EXPECT_EQ(r.records(), in_files);
  EXPECT_EQ(in_files - markers + r.not_recorded(), handed) << "every datagram is in a file or counted";
  EXPECT_NE(log.text().find("recording closed: " + std::to_string(in_files) + " records"), std::string::npos)
      << log.text();
  EXPECT_NE(log.text().find(std::to_string(r.not_recorded()) + " datagrams not recorded"), std::string::npos);
}

}  // namespace
}  // namespace curtain::app
