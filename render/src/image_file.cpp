#include "curtain/render/image_file.hpp"

#include <fcntl.h>
#include <stb_image.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <functional>
#include <vector>

namespace curtain::render {
namespace {

// An open file descriptor, closed when it goes.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

FileIdentity identity_of(const struct stat& st) {
  return FileIdentity{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino),
                      static_cast<std::uint64_t>(st.st_size),
                      static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec,
                      static_cast<std::int64_t>(st.st_ctim.tv_sec) * 1'000'000'000 + st.st_ctim.tv_nsec};
}

// Opens `path` for reading: a regular file, or "" is returned with the reason in `error`.
// O_NONBLOCK: opening a FIFO would otherwise wait for a writer (a config naming one must
// not hang check-config or a reload); it is refused as not regular right after.
int open_regular(const std::string& path, struct stat& st, std::string& error) {
  if (path.empty()) {
    error = "no file named";
    return -1;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = errno == ENOENT ? "no such file" : std::strerror(errno);
    return -1;
  }
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    error = S_ISDIR(st.st_mode) ? "it is a directory" : "not a regular file";
    ::close(fd);
    return -1;
  }
  return fd;
}

ReadAt pread_from(int fd) {
  return [fd](std::uint64_t offset, std::uint8_t* out, std::size_t n) {
    while (n > 0) {
      const ssize_t got = ::pread(fd, out, n, static_cast<off_t>(offset));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return false;
      out += got;
      n -= static_cast<std::size_t>(got);
      offset += static_cast<std::uint64_t>(got);
    }
    return true;
  };
}

ReadAt memory_of(std::span<const std::uint8_t> bytes) {
  return [bytes](std::uint64_t offset, std::uint8_t* out, std::size_t n) {
    if (offset > bytes.size() || bytes.size() - offset < n) return false;
    std::memcpy(out, bytes.data() + offset, n);
    return true;
  };
}

// The header, checked against the limits: "" or the reason.
std::string checked_header(const ReadAt& read, std::uint64_t size, const ImageLimits& limits, ImageHeader& header) {
  if (std::string problem = read_image_header(read, size, header); !problem.empty()) return problem;
  if (std::string problem = image_limits_problem(header, size, limits); !problem.empty()) return problem;
  // stb_image takes the length as an int.
  return size > static_cast<std::uint64_t>(INT_MAX) ? "the file is larger than 2 GB" : "";
}

// Checks and decodes `bytes`; "" and `out`, or the reason. `release` runs once stb has
// the pixels, before they are copied, so the file's bytes and two copies of the pixels
// are never all held at once.
std::string check_and_decode(std::span<const std::uint8_t> bytes, const ImageLimits& limits, RgbImage& out,
                             const std::function<void()>& release) {
  ImageHeader header;
  if (std::string problem = checked_header(memory_of(bytes), bytes.size(), limits, header); !problem.empty()) {
    return problem;
  }
  if (std::string problem = image_structure_problem(bytes, header); !problem.empty()) return problem;
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &channels, 3);
  if (data == nullptr) return std::string("corrupt: ") + stbi_failure_reason();
  if (release) release();
  if (w != header.width || h != header.height) {
    stbi_image_free(data);
    return "corrupt: it decodes to a size other than its header's";
  }
  out.width = w;
  out.height = h;
  out.pixels.assign(data, data + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  stbi_image_free(data);
  return "";
}

}  // namespace

std::optional<FileIdentity> file_identity(const std::string& path) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return std::nullopt;
  return identity_of(st);
}

std::string image_header_problem(const std::string& path, const ImageLimits& limits) {
  const std::string what = "cannot read image " + path + ": ";
  struct stat st {};
  std::string problem;
  const Fd fd(open_regular(path, st, problem));
  if (fd.get() < 0) return path.empty() ? "cannot read image: " + problem : what + problem;
  ImageHeader header;
  problem = checked_header(pread_from(fd.get()), static_cast<std::uint64_t>(st.st_size), limits, header);
  return problem.empty() ? "" : what + problem;
}

bool load_image(const std::string& path, const ImageLimits& limits, DecodedImage& out, std::string& error) {
  const std::string what = "cannot read image " + path + ": ";
  struct stat st {};
  std::string problem;
  const Fd fd(open_regular(path, st, problem));
  if (fd.get() < 0) {
    error = path.empty() ? "cannot read image: " + problem : what + problem;
    return false;
  }
  // The header first, through a few reads: a bomb is refused before its bytes are read.
  ImageHeader header;
  if (problem = checked_header(pread_from(fd.get()), static_cast<std::uint64_t>(st.st_size), limits, header);
      !problem.empty()) {
    error = what + problem;
    return false;
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(fd.get(), bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  bytes.resize(got);  // a file cut short while it was read is checked as it is
  auto image = std::make_shared<RgbImage>();
  problem = check_and_decode(bytes, limits, *image, [&] { std::vector<std::uint8_t>().swap(bytes); });
  if (!problem.empty()) {
    error = what + problem;
    return false;
  }
  out = DecodedImage{path, identity_of(st), std::move(image)};
  return true;
}

std::string decode_image_bytes(std::span<const std::uint8_t> bytes, const ImageLimits& limits, RgbImage& out) {
  return check_and_decode(bytes, limits, out, {});
}

}  // namespace curtain::render
