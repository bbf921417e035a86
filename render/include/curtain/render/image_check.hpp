// The checks an image file passes before stb_image decodes it. stb_image checks no PNG
// CRC, inflates a PNG's data to whatever size it comes to, decodes the pixels a truncated
// file lacks as grey, and allocates for any size a header declares; so its header (format,
// size, the memory its decode needs) and its structure (a PNG's chunks, CRCs and inflated
// size; a JPEG's markers and scans up to its EOI) are checked here first. Every problem is
// a phrase that follows "cannot read image F: ".
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "curtain/render/render_def.hpp"

namespace curtain::render {

// What an image may cost.
struct ImageLimits {
  int max_side = RenderDef::kMaxImageSide;                 // px, of the width and of the height
  std::int64_t max_pixels = RenderDef{}.max_image_pixels;  // width × height
  // A decode may use kDecodeBytesPerPixel bytes per pixel of max_pixels. stb_image was
  // measured taking 6 (a baseline JPEG, a PNG that compresses well) to 12 (a progressive
  // JPEG, an 8-bit RGBA PNG of noise); what it may allocate at most (its PNG buffers grow
  // by doubling) is counted, 16 for that PNG, so 20 fits every JPEG and 8-bit PNG but an
  // interlaced one of noise at the budget. 16-bit PNGs can need more and are refused.
  static constexpr std::uint64_t kDecodeBytesPerPixel = 20;
  std::uint64_t max_decode_bytes() const { return static_cast<std::uint64_t>(max_pixels) * kDecodeBytesPerPixel; }

  static ImageLimits of(const RenderDef& def) { return ImageLimits{RenderDef::kMaxImageSide, def.max_image_pixels}; }
  bool operator==(const ImageLimits&) const = default;
};

enum class ImageFormat { png, jpeg };

// What a header says, read before any pixel is.
struct ImageHeader {
  ImageFormat format = ImageFormat::png;
  std::int64_t width = 0, height = 0;
  int png_depth = 0, png_color = 0;  // IHDR's bit depth and color type
  bool png_interlaced = false;
  bool jpeg_progressive = false;
  struct Sampling {
    int id = 0, h = 1, v = 1;  // a component's id and sampling factors
    int quant = 0;             // its quantisation table
  };
  std::vector<Sampling> jpeg_components;
};

// Copies `n` bytes from `offset` of the file into `out`; false when the file has fewer.
using ReadAt = std::function<bool(std::uint64_t offset, std::uint8_t* out, std::size_t n)>;

// Reads the header: "" and `header`, or what is wrong (not a PNG or JPEG, a truncated or
// invalid header, a format stb_image cannot read).
std::string read_image_header(const ReadAt& read, std::uint64_t file_size, ImageHeader& header);

// The most memory decoding the file to RGB takes: the file held in memory plus what
// stb_image 2.27 allocates at its peak for this format (a model of its buffers, checked
// against measurements; a PNG's tRNS is assumed, since only the chunks say).
std::uint64_t decode_bytes_needed(const ImageHeader& header, std::uint64_t file_size);

// "" when the image is within `limits` (its sides, its pixels, its decode's memory).
std::string image_limits_problem(const ImageHeader& header, std::uint64_t file_size, const ImageLimits& limits);

// Every byte of the file, without decoding its pixels: a PNG's chunks (lengths, CRCs,
// IEND, no critical chunk stb_image would refuse) and its zlib stream (intact, inflating
// to exactly the bytes its pixels need, never more); a JPEG's segments (Huffman and
// quantisation tables well formed, each defined before a scan uses it) and scans (each
// with at least the bits its blocks need, at most kMaxJpegScans of them, an EOI).
// "" when it is whole.
std::string image_structure_problem(std::span<const std::uint8_t> file, const ImageHeader& header);

// stb_image goes over every block once per scan, so scans bound a JPEG's decode time;
// encoders write about 10 (libjpeg's progressive script) and never near this.
inline constexpr int kMaxJpegScans = 100;

// "1,234,567": the figures of a refusal are read by people.
std::string grouped(std::uint64_t n);

}  // namespace curtain::render
