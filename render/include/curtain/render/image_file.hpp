// Reading the images of the "textured" style and the backdrop (PNG or JPEG, through
// stb_image, after render/include/curtain/render/image_check.hpp's checks). Its own small target,
// curtain_render_image, so the config can check an image file where the key was set
// without linking SDL or GL.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "curtain/render/image_check.hpp"
#include "curtain/render/png_file.hpp"

namespace curtain::render {

// A file as fstat() sees it. A change in any field is a new file: a rewrite changes the
// size or mtime, a replacement by rename the inode, and even a rewrite that restores the
// mtime (touch -d, rsync -t) changes the ctime, which no user can set.
struct FileIdentity {
  std::uint64_t device = 0, inode = 0, size = 0;
  std::int64_t mtime_ns = 0, ctime_ns = 0;
  bool operator==(const FileIdentity&) const = default;
};

// The identity of the file at `path`, or nothing when it cannot be stat'ed.
std::optional<FileIdentity> file_identity(const std::string& path);

// An image, shared (the pixels are never changed once read), and the file it came from.
struct DecodedImage {
  std::string path;
  FileIdentity identity;  // of the bytes that were decoded
  std::shared_ptr<const RgbImage> image;
};

// The cheap check, for every setting and reload: opens `path` (a missing file, a
// directory, a FIFO or device are refused; a FIFO without blocking), reads its header and
// checks it against `limits` (image_check.hpp). A few reads, no decode. "" or the reason,
// "cannot read image F: ...".
std::string image_header_problem(const std::string& path, const ImageLimits& limits);

// Reads the whole file, checks its header, limits and structure, and decodes it into
// 8-bit RGB (an alpha channel is dropped: the cloth is opaque). On failure false with the
// reason in `error` ("cannot read image F: ...").
bool load_image(const std::string& path, const ImageLimits& limits, DecodedImage& out, std::string& error);

// load_image's checks and decode for bytes already in memory (the fuzz target): "" and
// the pixels in `out`, or the reason (without the "cannot read image F: " a file gets).
std::string decode_image_bytes(std::span<const std::uint8_t> bytes, const ImageLimits& limits, RgbImage& out);

}  // namespace curtain::render
