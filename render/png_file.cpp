#include "render/png_file.hpp"

#include <stb_image_write.h>

#include <cerrno>
#include <cstring>

namespace curtain::render {

bool write_png(const RgbImage& image, const std::string& path, std::string& error) {
  const std::size_t expected = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3;
  if (image.width <= 0 || image.height <= 0 || image.pixels.size() != expected) {
    error = "cannot write PNG " + path + ": empty or inconsistent image";
    return false;
  }
  errno = 0;
  const int stride = image.width * 3;
  if (stbi_write_png(path.c_str(), image.width, image.height, 3, image.pixels.data(), stride) == 0) {
    error = "cannot write PNG " + path + (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string());
    return false;
  }
  return true;
}

}  // namespace curtain::render
