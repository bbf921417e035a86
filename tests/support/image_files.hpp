// Image files made byte by byte for the tests: PNGs of any color type, bit depth and
// interlace (through zlib), flat-color JPEGs (baseline or progressive, of any size in
// little time: every block is the same), a photographic JPEG through stb_image_write,
// and the cuts and flips that make them hostile.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace curtain::testing {

using Bytes = std::vector<std::uint8_t>;

struct PngSpec {
  int width = 1, height = 1;
  int color = 2;  // IHDR's color type: 0 grey, 2 RGB, 3 palette, 4 grey + alpha, 6 RGBA
  int depth = 8;
  bool interlaced = false;
};

// A PNG whose sample `c` of pixel (x, y) is sample(x, y, c): 0..2^depth - 1, a palette
// index for color type 3 (its PLTE has 256 entries, entry i = (i, 255 - i, 7i mod 256)).
Bytes png_file(const PngSpec& spec, const std::function<int(int x, int y, int c)>& sample);
// One chunk: length, type, data, CRC.
Bytes png_chunk(const std::string& type, const Bytes& data);
// An 8-bit RGB header of `width` × `height` and `zlib_stream` as its one IDAT.
Bytes png_with_idat(int width, int height, const Bytes& zlib_stream);
// The zlib stream (level 1) of `rows` rows of `row_bytes` zero bytes each, built in
// pieces (a stream for a huge image need not be held uncompressed).
Bytes zlib_of_zeros(std::uint64_t rows, std::uint64_t row_bytes);

// A pixel as an image file stores it: 8 bits a channel.
struct Pixel {
  std::uint8_t r = 0, g = 0, b = 0;
};
// A JPEG of one color: 4:4:4 YCbCr (or grey), baseline or progressive (a DC scan, then
// an AC scan per component), with one-symbol-per-category Huffman tables.
Bytes flat_jpeg(int width, int height, Pixel color, bool progressive, bool grey = false);
// A baseline JPEG of rgb(x, y), written by stb_image_write at quality 90.
Bytes photo_jpeg(int width, int height, const std::function<Pixel(int x, int y)>& rgb);

// Where `what` first occurs in `bytes` from `from`, or bytes.size().
std::size_t find_bytes(const Bytes& bytes, const std::string& what, std::size_t from = 0);
// The file's bytes up to, not including, `end`.
Bytes cut(const Bytes& bytes, std::size_t end);
// Writes `bytes` to `path`; false if it cannot.
bool write_bytes(const std::string& path, const Bytes& bytes);

}  // namespace curtain::testing
