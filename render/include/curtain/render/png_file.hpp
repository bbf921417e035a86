// PNG output for screenshots (GL) and headless frames (CPU), via stb_image_write.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace curtain::render {

// An 8-bit RGB image, rows top to bottom.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // 3 bytes per pixel, width * height * 3
};

// Writes `image` as a PNG, through util::write_file. stb's encoder has no time stamps
// or other varying chunks, so the same pixels always give the same file.
bool write_png(const RgbImage& image, const std::string& path, std::string& error);

}  // namespace curtain::render
