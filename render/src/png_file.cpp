#include "curtain/render/png_file.hpp"

#include <stb_image_write.h>

#include "curtain/util/safe_write.hpp"

namespace curtain::render {

namespace {

void append_bytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}

}  // namespace

bool write_png(const RgbImage& image, const std::string& path, std::string& error) {
  const std::size_t expected = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3;
  if (image.width <= 0 || image.height <= 0 || image.pixels.size() != expected) {
    error = "cannot write PNG " + path + ": empty or inconsistent image";
    return false;
  }
  // Encoded in memory, then written as every file curtain writes (util::write_file).
  std::string png;
  const int stride = image.width * 3;
  if (stbi_write_png_to_func(append_bytes, &png, image.width, image.height, 3, image.pixels.data(), stride) == 0) {
    error = "cannot write PNG " + path + ": the encoder failed";
    return false;
  }
  return util::write_file(path, png, error);
}

}  // namespace curtain::render
