#include "render/image_file.hpp"

#include <stb_image.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

namespace curtain::render {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// The two formats docs/configuration.md ("Styles") promises; stb reads more (BMP, GIF,
// ...) but an artist's file in one of those would work by accident and might not after an
// stb update.
bool is_png_or_jpeg(std::FILE* f) {
  unsigned char magic[8] = {};
  const std::size_t got = std::fread(magic, 1, sizeof magic, f);
  std::rewind(f);
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (got == 8 && std::memcmp(magic, kPng, 8) == 0) return true;
  return got >= 3 && magic[0] == 0xff && magic[1] == 0xd8 && magic[2] == 0xff;
}

}  // namespace

bool load_image(const std::string& path, int max_side, RgbImage& out, std::string& error) {
  const std::string what = "cannot read image " + path + ": ";
  std::error_code ec;
  if (path.empty()) {
    error = "cannot read image: no file named";
    return false;
  }
  if (!std::filesystem::exists(path, ec)) {
    error = what + "no such file";
    return false;
  }
  if (std::filesystem::is_directory(path, ec)) {
    error = what + "it is a directory";
    return false;
  }
  // A FIFO or device would block the read (a config naming one must not hang
  // check-config or a reload) or never end.
  if (!std::filesystem::is_regular_file(path, ec)) {
    error = what + "not a regular file";
    return false;
  }
  errno = 0;
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (file == nullptr) {
    error = what + (errno != 0 ? std::strerror(errno) : "cannot open it");
    return false;
  }
  if (!is_png_or_jpeg(file.get())) {
    error = what + "not a PNG or JPEG file";
    return false;
  }
  int w = 0, h = 0, channels = 0;
  if (stbi_info_from_file(file.get(), &w, &h, &channels) == 0) {
    error = what + stbi_failure_reason();
    return false;
  }
  if (w <= 0 || h <= 0 || w > max_side || h > max_side) {
    error = what + std::to_string(w) + "x" + std::to_string(h) + " px is larger than " + std::to_string(max_side) +
            " px on a side, the largest texture accepted";
    return false;
  }
  stbi_uc* data = stbi_load_from_file(file.get(), &w, &h, &channels, 3);
  if (data == nullptr) {
    error = what + stbi_failure_reason();
    return false;
  }
  out.width = w;
  out.height = h;
  out.pixels.assign(data, data + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  stbi_image_free(data);
  return true;
}

std::string image_file_problem(const std::string& path, int max_side) {
  RgbImage ignored;
  std::string error;
  return load_image(path, max_side, ignored, error) ? std::string() : error;
}

}  // namespace curtain::render
