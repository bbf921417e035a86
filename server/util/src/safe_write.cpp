#include "curtain/util/safe_write.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

namespace curtain::util {

namespace {

namespace fs = std::filesystem;

constexpr int kMaxLinkHops = 40;           // as the kernel's ELOOP limit
constexpr std::size_t kMaxTempStem = 200;  // keeps ".<stem>.XXXXXXXXXX.tmp" under NAME_MAX
constexpr int kTempAttempts = 100;

bool write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

std::string failure(const std::string& path, const std::string& target, const std::string& why) {
  std::error_code ec;
  const bool as_named = target.empty() || fs::path(target) == fs::absolute(path, ec).lexically_normal();
  const std::string where = as_named ? path : path + " (" + target + ")";
  return "cannot write " + where + ": " + why;
}

std::string random_suffix() {
  static constexpr char kChars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  std::random_device random;
  std::uniform_int_distribution<std::size_t> pick(0, sizeof kChars - 2);
  std::string s(10, 'x');
  for (char& c : s) c = kChars[pick(random)];
  return s;
}

// A new, empty file beside `target` that no one else has opened: O_EXCL refuses a name
// that exists (a planted link included), O_NOFOLLOW any link. 0666 less the umask, as a
// file fopen creates.
int create_temporary(const std::string& target, std::string& temp_path) {
  const fs::path t(target);
  const std::string stem = t.filename().string().substr(0, kMaxTempStem);
  for (int attempt = 0; attempt < kTempAttempts; ++attempt) {
    temp_path = (t.parent_path() / ("." + stem + "." + random_suffix() + ".tmp")).string();
    const int fd = ::open(temp_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

// A device, FIFO or socket: there is nothing to rename over, so the bytes go in as to a
// terminal. Non-blocking open, so a FIFO nobody reads is an error instead of a hang.
bool write_in_place(const std::string& path, const std::string& target, std::string_view bytes, std::string& error) {
  const int fd = ::open(target.c_str(), O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    error = failure(path, target, errno == ENXIO ? "a FIFO that nobody reads" : std::strerror(errno));
    return false;
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  const bool ok = write_all(fd, bytes);
  const int saved = errno;
  if (::close(fd) != 0 && ok) {
    error = failure(path, target, std::strerror(errno));
    return false;
  }
  if (!ok) error = failure(path, target, std::strerror(saved));
  return ok;
}

}  // namespace

std::string write_target(const std::string& path) {
  if (path.empty()) return "";
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) return "";
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) break;
    if (hops == kMaxLinkHops) return "";
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) return "";
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  const fs::path normal = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal().string() : normal.string();
}

namespace {

// Where a write to `path` lands and what is there, or why it may not start.
struct Destination {
  std::string target;
  bool exists = false;
  struct stat original {};
  std::string problem;
};

Destination destination(const std::string& path) {
  Destination d;
  d.target = write_target(path);
  if (d.target.empty()) {
    d.problem = failure(path, "", path.empty() ? "no file name" : "its symbolic links loop or cannot be read");
    return d;
  }
  d.exists = ::stat(d.target.c_str(), &d.original) == 0;
  if (!d.exists && errno != ENOENT) {
    d.problem = failure(path, d.target, std::strerror(errno));
  } else if (d.exists && S_ISDIR(d.original.st_mode)) {
    d.problem = failure(path, d.target, "it is a directory");
  } else if (d.exists && S_ISREG(d.original.st_mode) &&
             ((d.original.st_mode & S_IWUSR) == 0 || ::access(d.target.c_str(), W_OK) != 0)) {
    // access() says yes to root for any file; a file its owner may not write is
    // read-only on purpose, so root leaves it alone too.
    d.problem = failure(path, d.target, "it is read-only");
  }
  return d;
}

}  // namespace

std::string write_problem(const std::string& path) {
  const Destination d = destination(path);
  if (!d.problem.empty() || (d.exists && !S_ISREG(d.original.st_mode))) return d.problem;
  if (::access(fs::path(d.target).parent_path().c_str(), W_OK) != 0) {
    return failure(path, d.target, std::string("cannot create a temporary file beside it: ") + std::strerror(errno));
  }
  return "";
}

bool write_file(const std::string& path, std::string_view bytes, std::string& error) {
  const Destination d = destination(path);
  if (!d.problem.empty()) {
    error = d.problem;
    return false;
  }
  const std::string& target = d.target;
  const struct stat& original = d.original;
  const bool exists = d.exists;
  if (exists && !S_ISREG(original.st_mode)) return write_in_place(path, target, bytes, error);

  std::string temp;
  const int fd = create_temporary(target, temp);
  if (fd < 0) {
    error = failure(path, target, std::string("cannot create a temporary file beside it: ") + std::strerror(errno));
    return false;
  }
  int err = write_all(fd, bytes) ? 0 : errno;
  if (err == 0 && exists) {
    // Owner first: a chown clears the set-id bits the chmod then restores. Only root
    // may give a file away; for anyone else the chown fails and the file is theirs.
    [[maybe_unused]] const int owner = ::fchown(fd, original.st_uid, original.st_gid);
    if (::fchmod(fd, original.st_mode & 07777) != 0) err = errno;
  }
  // On disk before the rename, so a power cut leaves the old file or the whole new one.
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && ::rename(temp.c_str(), target.c_str()) != 0) err = errno;
  if (err == 0) return true;
  error = failure(path, target, std::strerror(err));
  ::unlink(temp.c_str());
  return false;
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) {
    // A character device (/dev/null, a terminal) keeps nothing that a second write loses.
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino && !S_ISCHR(sa.st_mode);
  }
  const std::string ta = write_target(a), tb = write_target(b);
  return !ta.empty() && ta == tb;
}

}  // namespace curtain::util
