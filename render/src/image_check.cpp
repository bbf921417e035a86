#include "curtain/render/image_check.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <optional>

namespace curtain::render {
namespace {

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::uint32_t be32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 |
         static_cast<std::uint32_t>(p[2]) << 8 | p[3];
}
int be16(const std::uint8_t* p) { return p[0] << 8 | p[1]; }

std::string at_byte(std::uint64_t pos) { return " at byte " + grouped(pos); }

// What a decode takes whatever the image's size: zlib's state and window, the 64 KiB the
// inflate check writes into, stb_image's tables, the allocator's own (0.6 MB measured).
constexpr std::uint64_t kFixedDecodeBytes = 1 << 20;

// ---- PNG --------------------------------------------------------------------------------

int png_channels(int color) { return color == 2 ? 3 : color == 4 ? 2 : color == 6 ? 4 : 1; }

bool png_depth_allowed(int color, int depth) {
  switch (color) {
    case 0:
      return depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16;
    case 3:
      return depth == 1 || depth == 2 || depth == 4 || depth == 8;
    case 2:
    case 4:
    case 6:
      return depth == 8 || depth == 16;
    default:
      return false;
  }
}

std::string read_png_header(const ReadAt& read, ImageHeader& h) {
  std::uint8_t ihdr[25];  // length, type, 13 bytes of data, CRC
  if (!read(8, ihdr, sizeof ihdr)) return "truncated: the file ends inside its header";
  if (be32(ihdr) != 13 || std::memcmp(ihdr + 4, "IHDR", 4) != 0)
    return "corrupt: its first chunk is not a 13-byte IHDR";
  if (crc32(0, ihdr + 4, 17) != be32(ihdr + 21)) return "corrupt: its IHDR chunk has a bad CRC";
  const std::uint8_t* d = ihdr + 8;
  h.format = ImageFormat::png;
  h.width = be32(d);
  h.height = be32(d + 4);
  h.png_depth = d[8];
  h.png_color = d[9];
  h.png_interlaced = d[12] == 1;
  if (h.width == 0 || h.height == 0 || h.width > 0x7fffffff || h.height > 0x7fffffff) {
    return "corrupt: its header says " + std::to_string(h.width) + "x" + std::to_string(h.height) + " px";
  }
  if (!png_depth_allowed(h.png_color, h.png_depth)) {
    return "corrupt: bit depth " + std::to_string(h.png_depth) + " with color type " + std::to_string(h.png_color);
  }
  if (d[10] != 0 || d[11] != 0 || d[12] > 1) return "corrupt: an unknown compression, filter or interlace method";
  return "";
}

// The bytes the zlib stream inflates to: each row's filter byte and packed samples, for
// the seven Adam7 passes when interlaced.
std::uint64_t png_raw_bytes(const ImageHeader& h) {
  const std::uint64_t bits = static_cast<std::uint64_t>(png_channels(h.png_color)) * h.png_depth;
  auto rows = [&](std::uint64_t w, std::uint64_t n) { return w == 0 || n == 0 ? 0 : n * ((w * bits + 7) / 8 + 1); };
  const auto w = static_cast<std::uint64_t>(h.width), ht = static_cast<std::uint64_t>(h.height);
  if (!h.png_interlaced) return rows(w, ht);
  static constexpr int kPass[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                                      {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
  std::uint64_t total = 0;
  for (const auto& p : kPass) total += rows((w - p[0] + p[2] - 1) / p[2], (ht - p[1] + p[3] - 1) / p[3]);
  return total;
}

std::uint64_t png_decode_bytes(const ImageHeader& h, std::uint64_t file) {
  const std::uint64_t px = static_cast<std::uint64_t>(h.width) * static_cast<std::uint64_t>(h.height);
  const bool palette = h.png_color == 3;
  const std::uint64_t sample = h.png_depth == 16 ? 2 : 1;
  // stb's output has the channels (one more for a tRNS, which is assumed) or, for a
  // palette, the index before it expands to RGB.
  const std::uint64_t out_n = palette ? 1 : std::min(png_channels(h.png_color) + 1, 4);
  const std::uint64_t out = px * out_n * sample;
  // Interlaced: stb's first guess is the non-interlaced size and it doubles its buffer.
  const std::uint64_t raw = h.png_interlaced ? 2 * png_raw_bytes(h) : png_raw_bytes(h);
  const std::uint64_t peaks[] = {
      2 * file + raw,                                // the IDAT copy (grown by doubling) and inflate
      raw + out + (h.png_interlaced ? out / 2 : 0),  // unfiltering, plus one Adam7 pass
      palette ? raw + out + 3 * px : 0,              // the palette expanded
      sample == 2 ? out + out / 2 : 0,               // 16 bits to 8
      out_n * px + 3 * px,                           // to RGB
      6 * px,  // stb's RGB and its copy (the file's memory may not be returned yet)
  };
  return kFixedDecodeBytes + file + *std::max_element(std::begin(peaks), std::end(peaks));
}

// A chunk type stb_image reads; any other critical one (a capital first letter: CgBI,
// a future one) is refused here rather than by stb's own message.
bool png_known_critical(const std::uint8_t* type) {
  for (const char* known : {"IHDR", "PLTE", "IDAT", "IEND"}) {
    if (std::memcmp(type, known, 4) == 0) return true;
  }
  return false;
}

std::string inflated_problem(const std::vector<std::span<const std::uint8_t>>& idat, const ImageHeader& h) {
  const std::uint64_t expected = png_raw_bytes(h);
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return "out of memory checking its image data";
  std::vector<Bytef> scratch(64 * 1024);
  std::uint64_t produced = 0;
  int r = Z_OK;
  std::string problem;
  for (std::size_t i = 0; i < idat.size() && r != Z_STREAM_END && problem.empty(); ++i) {
    z.next_in = const_cast<Bytef*>(idat[i].data());
    z.avail_in = static_cast<uInt>(idat[i].size());
    do {
      z.next_out = scratch.data();
      z.avail_out = static_cast<uInt>(scratch.size());
      r = inflate(&z, Z_NO_FLUSH);
      produced += scratch.size() - z.avail_out;
      if (produced > expected) {
        problem = "corrupt, or a decompression bomb: its image data inflates to more than the " + grouped(expected) +
                  " bytes its " + std::to_string(h.width) + "x" + std::to_string(h.height) + " px need";
      } else if (r == Z_NEED_DICT || r == Z_DATA_ERROR || r == Z_MEM_ERROR || r == Z_STREAM_ERROR) {
        problem = std::string("corrupt: its image data does not inflate (zlib: ") +
                  (z.msg != nullptr ? z.msg : "a preset dictionary") + ")";
      }
    } while (problem.empty() && r == Z_OK && z.avail_out == 0);
  }
  inflateEnd(&z);
  if (!problem.empty()) return problem;
  if (r != Z_STREAM_END) return "truncated: its image data ends before its zlib stream does";
  if (produced < expected) {
    return "truncated: its image data inflates to " + grouped(produced) + " bytes, fewer than the " +
           grouped(expected) + " its pixels need";
  }
  return "";
}

std::string png_structure_problem(std::span<const std::uint8_t> f, const ImageHeader& h) {
  std::vector<std::span<const std::uint8_t>> idat;
  bool palette_seen = false;
  for (std::uint64_t pos = 8;;) {
    if (f.size() - pos < 12) {
      return pos == f.size() ? "truncated: it ends without its IEND chunk"
                             : "truncated: it ends inside a chunk" + at_byte(pos);
    }
    const std::uint32_t length = be32(&f[pos]);
    const std::uint8_t* type = &f[pos + 4];
    const std::string name(reinterpret_cast<const char*>(type), 4);
    if (!std::all_of(type, type + 4, [](std::uint8_t c) { return (c | 0x20) >= 'a' && (c | 0x20) <= 'z'; })) {
      return "corrupt: no chunk type" + at_byte(pos + 4);
    }
    if (length > 0x7fffffff || f.size() - pos - 12 < length) {
      return "truncated: its " + name + " chunk" + at_byte(pos) + " runs past the end of the file";
    }
    if (crc32(0, type, length + 4) != be32(type + 4 + length)) {
      return "corrupt: its " + name + " chunk" + at_byte(pos) + " has a bad CRC";
    }
    if (pos > 8 && name == "IHDR") return "corrupt: a second IHDR chunk" + at_byte(pos);
    if (name == "IEND") break;
    if (name == "IDAT") idat.emplace_back(type + 4, length);
    if (name == "PLTE") palette_seen = true;
    if ((type[0] & 0x20) == 0 && !png_known_critical(type)) {
      return "it needs the chunk " + name + ", which curtain does not read (an Apple-optimised PNG is CgBI)";
    }
    pos += 12 + std::uint64_t{length};
  }
  if (idat.empty()) return "corrupt: it has no image data (IDAT chunk)";
  if (h.png_color == 3 && !palette_seen) return "corrupt: a palette image without its palette (PLTE chunk)";
  return inflated_problem(idat, h);
}

// ---- JPEG -------------------------------------------------------------------------------

enum class Marker { sof, unsupported_sof, sos, eoi, segment, other };

Marker classify(std::uint8_t m) {
  if (m == 0xc0 || m == 0xc1 || m == 0xc2) return Marker::sof;
  if (m == 0xc3 || (m >= 0xc5 && m <= 0xc7) || (m >= 0xc9 && m <= 0xcb) || (m >= 0xcd && m <= 0xcf)) {
    return Marker::unsupported_sof;
  }
  if (m == 0xda) return Marker::sos;
  if (m == 0xd9) return Marker::eoi;
  // DHT, DQT, DRI, DNL, APPn, COM: a length and what stb_image reads or skips.
  if (m == 0xc4 || m == 0xdb || m == 0xdd || m == 0xdc || (m >= 0xe0 && m <= 0xef) || m == 0xfe) return Marker::segment;
  return Marker::other;
}

std::string marker_problem(Marker kind, std::uint8_t m, std::uint64_t pos) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", m);
  if (kind == Marker::unsupported_sof) {
    return std::string("a lossless, hierarchical or arithmetic-coded JPEG (frame marker ") + hex +
           "), which curtain does not read";
  }
  return std::string("corrupt: an unexpected marker ") + hex + at_byte(pos);
}

std::string parse_sof(const std::uint8_t* payload, int length, std::uint8_t marker, ImageHeader& h) {
  if (length < 6) return "corrupt: a short frame header (SOF)";
  if (payload[0] != 8) return "a " + std::to_string(payload[0]) + "-bit JPEG; curtain reads 8-bit ones";
  h.format = ImageFormat::jpeg;
  h.height = be16(payload + 1);
  h.width = be16(payload + 3);
  h.jpeg_progressive = marker == 0xc2;
  const int n = payload[5];
  if (h.height == 0) return "a JPEG whose height comes after its data (DNL), which curtain does not read";
  if (h.width == 0) return "corrupt: its frame header says 0 px wide";
  if (n != 1 && n != 3 && n != 4) return "corrupt: " + std::to_string(n) + " color components";
  if (length != 6 + 3 * n) return "corrupt: its frame header's length does not fit its components";
  h.jpeg_components.clear();
  int h_max = 1, v_max = 1;
  for (int c = 0; c < n; ++c) {
    const std::uint8_t* p = payload + 6 + 3 * c;
    const ImageHeader::Sampling s{p[0], p[1] >> 4, p[1] & 15, p[2]};
    if (s.h < 1 || s.h > 4 || s.v < 1 || s.v > 4 || p[2] > 3) return "corrupt: a component's sampling or table";
    h_max = std::max(h_max, s.h);
    v_max = std::max(v_max, s.v);
    h.jpeg_components.push_back(s);
  }
  for (const auto& s : h.jpeg_components) {
    if (h_max % s.h != 0 || v_max % s.v != 0) return "corrupt: sampling factors that are not whole ratios";
  }
  return "";
}

// Reads a file through ReadAt a window at a time (the header walk skips from segment to
// segment, reading a few bytes at each).
class WindowReader {
 public:
  WindowReader(const ReadAt& read, std::uint64_t size) : read_(read), size_(size) {}
  std::optional<std::uint8_t> byte(std::uint64_t pos) {
    if (pos >= size_) return std::nullopt;
    if (pos < start_ || pos >= start_ + filled_) {
      filled_ = static_cast<std::size_t>(std::min<std::uint64_t>(buffer_.size(), size_ - pos));
      start_ = pos;
      if (!read_(pos, buffer_.data(), filled_)) {
        filled_ = 0;
        return std::nullopt;
      }
    }
    return buffer_[pos - start_];
  }
  bool bytes(std::uint64_t pos, std::uint8_t* out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto b = byte(pos + i);
      if (!b) return false;
      out[i] = *b;
    }
    return true;
  }

 private:
  const ReadAt& read_;
  std::uint64_t size_;
  std::array<std::uint8_t, 4096> buffer_{};
  std::uint64_t start_ = 0;
  std::size_t filled_ = 0;
};

// The marker at `pos` (after any 0xFF fill bytes), with `pos` moved to its code byte.
std::optional<std::uint8_t> next_marker(WindowReader& in, std::uint64_t& pos) {
  const auto first = in.byte(pos);
  if (!first || *first != 0xff) return std::nullopt;
  for (;;) {
    const auto b = in.byte(++pos);
    if (!b) return std::nullopt;
    if (*b != 0xff) return *b;
  }
}

std::string read_jpeg_header(const ReadAt& read, std::uint64_t file_size, ImageHeader& h) {
  WindowReader in(read, file_size);
  for (std::uint64_t pos = 2;;) {
    const std::uint64_t at = pos;
    const auto m = next_marker(in, pos);
    if (!m)
      return at >= file_size ? "truncated: it ends before its frame header (SOF)" : "corrupt: no marker" + at_byte(at);
    const Marker kind = classify(*m);
    if (kind == Marker::sos || kind == Marker::eoi)
      return "corrupt: its image data comes before its frame header (SOF)";
    if (kind != Marker::sof && kind != Marker::segment) return marker_problem(kind, *m, at);
    std::uint8_t len[2];
    if (!in.bytes(pos + 1, len, 2)) return "truncated: it ends inside its header";
    const int length = be16(len);
    if (length < 2) return "corrupt: a segment of length " + std::to_string(length) + at_byte(at);
    if (kind == Marker::sof) {
      std::vector<std::uint8_t> payload(static_cast<std::size_t>(length - 2));
      if (!in.bytes(pos + 3, payload.data(), payload.size())) return "truncated: it ends inside its frame header (SOF)";
      return parse_sof(payload.data(), length - 2, *m, h);
    }
    pos += 1 + static_cast<std::uint64_t>(length);
  }
}

std::uint64_t jpeg_decode_bytes(const ImageHeader& h, std::uint64_t file) {
  int h_max = 1, v_max = 1;
  for (const auto& c : h.jpeg_components) {
    h_max = std::max(h_max, c.h);
    v_max = std::max(v_max, c.v);
  }
  const auto mcu_x = static_cast<std::uint64_t>((h.width + 8 * h_max - 1) / (8 * h_max));
  const auto mcu_y = static_cast<std::uint64_t>((h.height + 8 * v_max - 1) / (8 * v_max));
  std::uint64_t planes = 0;
  for (const auto& c : h.jpeg_components) {
    // A plane of samples, and for a progressive JPEG its coefficients (2 bytes each).
    const std::uint64_t samples =
        mcu_x * static_cast<std::uint64_t>(c.h) * 8 * mcu_y * static_cast<std::uint64_t>(c.v) * 8;
    planes += samples * (h.jpeg_progressive ? 3 : 1);
  }
  const std::uint64_t px = static_cast<std::uint64_t>(h.width) * static_cast<std::uint64_t>(h.height);
  return kFixedDecodeBytes + file + std::max(planes + 3 * px, 6 * px);
}

// The tables a JPEG defined so far. stb_image allocates its decoder without clearing it,
// so a scan that uses a table never defined decodes with whatever memory held: each one a
// scan or a frame component names must have come first.
struct JpegTables {
  std::array<bool, 4> dc{}, ac{}, quant{};
};

struct JpegScan {
  int index = 0;  // from 1
  std::uint64_t blocks = 0;
  bool dc = false;  // Ss = 0: every block has at least one bit
};

// A DHT segment's tables: class 0 or 1, id 0 to 3, at most 256 codes whose lengths fit
// (stb_image 2.27 writes past its tables for more than 256).
std::string parse_dht(const std::uint8_t* p, int length, JpegTables& tables) {
  for (int at = 0; at < length;) {
    if (length - at < 17 || p[at] >> 4 > 1 || (p[at] & 15) > 3) return "corrupt: a Huffman table (DHT)";
    int codes = 0;
    unsigned next = 0;  // the next code of the current length
    for (int bits = 1; bits <= 16; ++bits) {
      codes += p[at + bits];
      next = (next << 1) + p[at + bits];
      if (next > (1u << bits)) return "corrupt: a Huffman table whose code lengths do not fit";
    }
    if (codes > 256 || length - at - 17 < codes)
      return "corrupt: a Huffman table (DHT) of " + std::to_string(codes) + " codes";
    (p[at] >> 4 == 0 ? tables.dc : tables.ac)[p[at] & 15] = true;
    at += 17 + codes;
  }
  return "";
}

std::string parse_dqt(const std::uint8_t* p, int length, JpegTables& tables) {
  for (int at = 0; at < length;) {
    const int precision = p[at] >> 4, size = precision == 0 ? 65 : 129;
    if (precision > 1 || (p[at] & 15) > 3 || length - at < size) return "corrupt: a quantisation table (DQT)";
    tables.quant[p[at] & 15] = true;
    at += size;
  }
  return "";
}

std::string parse_sos(const std::uint8_t* p, int length, const ImageHeader& h, const JpegTables& tables,
                      JpegScan& scan) {
  if (length < 4 || p[0] < 1 || p[0] > 4 || length != 4 + 2 * p[0]) return "corrupt: a scan header (SOS)";
  int h_max = 1, v_max = 1;
  for (const auto& c : h.jpeg_components) {
    h_max = std::max(h_max, c.h);
    v_max = std::max(v_max, c.v);
  }
  const std::uint64_t mcu_x = (h.width + 8 * h_max - 1) / (8 * h_max), mcu_y = (h.height + 8 * v_max - 1) / (8 * v_max);
  const int ss = p[1 + 2 * p[0]], se = p[2 + 2 * p[0]], ah = p[3 + 2 * p[0]] >> 4;
  // The tables this scan decodes with: DC for a first DC scan (a refinement is one raw
  // bit a block), AC for any coefficient past the first.
  const bool uses_dc = ss == 0 && (!h.jpeg_progressive || ah == 0), uses_ac = !h.jpeg_progressive || se > 0;
  scan.blocks = 0;
  for (int i = 0; i < p[0]; ++i) {
    const auto c = std::find_if(h.jpeg_components.begin(), h.jpeg_components.end(),
                                [&](const auto& s) { return s.id == p[1 + 2 * i]; });
    if (c == h.jpeg_components.end()) return "corrupt: a scan of a component the frame does not have";
    const int dc = p[2 + 2 * i] >> 4, ac = p[2 + 2 * i] & 15;
    if (dc > 3 || ac > 3 || (uses_dc && !tables.dc[static_cast<std::size_t>(dc)]) ||
        (uses_ac && !tables.ac[static_cast<std::size_t>(ac)]) || !tables.quant[static_cast<std::size_t>(c->quant)]) {
      return "corrupt: its scan " + std::to_string(scan.index) + " uses a table it never defined";
    }
    if (p[0] == 1) {
      const std::uint64_t w = (h.width * c->h + h_max - 1) / h_max, ht = (h.height * c->v + v_max - 1) / v_max;
      scan.blocks = ((w + 7) / 8) * ((ht + 7) / 8);
    } else {
      scan.blocks += mcu_x * mcu_y * static_cast<std::uint64_t>(c->h * c->v);
    }
  }
  scan.dc = ss == 0;
  return "";
}

// Walks a scan's entropy-coded data from `pos` to the marker after it; "" and `pos` at
// that marker's 0xFF, counting `data` bytes (stuffed 0xFF 0x00 as one, restarts not).
std::string walk_scan_data(std::span<const std::uint8_t> f, std::uint64_t& pos, std::uint64_t& data) {
  data = 0;
  while (pos < f.size()) {
    const auto* ff = static_cast<const std::uint8_t*>(std::memchr(&f[pos], 0xff, f.size() - pos));
    const std::uint64_t at = ff == nullptr ? f.size() : static_cast<std::uint64_t>(ff - f.data());
    data += at - pos;
    std::uint64_t next = at + 1;
    while (next < f.size() && f[next] == 0xff) ++next;
    if (next >= f.size()) break;
    if (f[next] == 0x00) {
      ++data;
    } else if (f[next] < 0xd0 || f[next] > 0xd7) {
      pos = next - 1;
      return "";
    }
    pos = next + 1;
  }
  pos = f.size();
  return "truncated: it ends inside its image data, before its end-of-image marker (EOI)";
}

std::string jpeg_scan_problem(std::span<const std::uint8_t> f, std::uint64_t& pos, const ImageHeader& h,
                              const JpegTables& tables, JpegScan& scan) {
  const int length = be16(&f[pos + 1]);
  if (scan.index > kMaxJpegScans)
    return "it has more than " + std::to_string(kMaxJpegScans) + " scans, more than curtain decodes";
  if (const std::string p = parse_sos(&f[pos + 3], length - 2, h, tables, scan); !p.empty()) return p;
  pos += 1 + static_cast<std::uint64_t>(length);
  std::uint64_t data = 0;
  if (std::string p = walk_scan_data(f, pos, data); !p.empty()) return p;
  // Each block's codes take a bit at least: a DC difference, and in a sequential JPEG
  // also its end of block (a progressive AC scan can code many blocks in one run).
  const std::uint64_t bits = scan.blocks * (h.jpeg_progressive ? (scan.dc ? 1 : 0) : 2);
  if (data * 8 < bits) {
    return "truncated: its scan " + std::to_string(scan.index) + " has " + grouped(data) + " bytes, fewer than its " +
           grouped(scan.blocks) + " blocks need";
  }
  return "";
}

// One segment with a length (all but the scans): "" or its problem. Its length is known
// to fit the file.
std::string jpeg_segment_problem(std::uint8_t marker, const std::uint8_t* payload, int length, bool& frame,
                                 JpegTables& tables) {
  if (classify(marker) == Marker::sof) {
    if (frame) return "corrupt: a second frame header (SOF)";
    frame = true;
  }
  if (marker == 0xc4) return parse_dht(payload, length, tables);
  if (marker == 0xdb) return parse_dqt(payload, length, tables);
  return "";
}

std::string jpeg_structure_problem(std::span<const std::uint8_t> f, const ImageHeader& h) {
  const ReadAt read = [&](std::uint64_t at, std::uint8_t* out, std::size_t n) {
    if (at > f.size() || f.size() - at < n) return false;
    std::memcpy(out, f.data() + at, n);
    return true;
  };
  WindowReader in(read, f.size());
  bool frame = false;
  JpegTables tables;
  JpegScan scan;
  for (std::uint64_t pos = 2;;) {
    const std::uint64_t at = pos;
    const auto m = next_marker(in, pos);
    if (!m) {
      return at >= f.size() ? "truncated: it ends before its end-of-image marker (EOI)"
                            : "corrupt: no marker" + at_byte(at);
    }
    const Marker kind = classify(*m);
    if (kind == Marker::eoi) return scan.index == 0 ? "corrupt: it has no image data (no scan before its EOI)" : "";
    if (kind == Marker::other || kind == Marker::unsupported_sof) return marker_problem(kind, *m, at);
    if (f.size() - pos < 3) return "truncated: it ends inside a segment" + at_byte(at);
    const int length = be16(&f[pos + 1]);
    if (length < 2 || f.size() - pos - 1 < static_cast<std::uint64_t>(length)) {
      return "truncated: its segment" + at_byte(at) + " runs past the end of the file";
    }
    if (kind == Marker::sos) {
      ++scan.index;
      if (std::string p = jpeg_scan_problem(f, pos, h, tables, scan); !p.empty()) return p;
      continue;
    }
    if (std::string p = jpeg_segment_problem(*m, &f[pos + 3], length - 2, frame, tables); !p.empty()) {
      return p + at_byte(at);
    }
    pos += 1 + static_cast<std::uint64_t>(length);
  }
}

}  // namespace

std::string grouped(std::uint64_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string read_image_header(const ReadAt& read, std::uint64_t file_size, ImageHeader& header) {
  std::uint8_t magic[8] = {};
  const bool eight = read(0, magic, 8);
  if (eight && std::memcmp(magic, kPngSignature, 8) == 0) return read_png_header(read, header);
  if ((eight || read(0, magic, 3)) && magic[0] == 0xff && magic[1] == 0xd8 && magic[2] == 0xff) {
    return read_jpeg_header(read, file_size, header);
  }
  return "not a PNG or JPEG file";
}

std::uint64_t decode_bytes_needed(const ImageHeader& header, std::uint64_t file_size) {
  return header.format == ImageFormat::png ? png_decode_bytes(header, file_size) : jpeg_decode_bytes(header, file_size);
}

std::string image_limits_problem(const ImageHeader& h, std::uint64_t file_size, const ImageLimits& limits) {
  const std::string size = std::to_string(h.width) + "x" + std::to_string(h.height) + " px";
  if (h.width > limits.max_side || h.height > limits.max_side) {
    return size + " is larger than " + std::to_string(limits.max_side) + " px on a side, the largest texture accepted";
  }
  const std::uint64_t pixels = static_cast<std::uint64_t>(h.width) * static_cast<std::uint64_t>(h.height);
  if (pixels > static_cast<std::uint64_t>(limits.max_pixels)) {
    return size + " is " + grouped(pixels) + " pixels, more than render.max_image_pixels (" +
           grouped(static_cast<std::uint64_t>(limits.max_pixels)) + ")";
  }
  const std::uint64_t needed = decode_bytes_needed(h, file_size);
  if (needed > limits.max_decode_bytes()) {
    constexpr std::uint64_t kMB = 1'000'000;
    return "decoding it takes up to " + grouped((needed + kMB - 1) / kMB) + " MB, more than the " +
           grouped(limits.max_decode_bytes() / kMB) + " MB render.max_image_pixels allows (" +
           std::to_string(ImageLimits::kDecodeBytesPerPixel) + " bytes per pixel of it)";
  }
  return "";
}

std::string image_structure_problem(std::span<const std::uint8_t> file, const ImageHeader& header) {
  return header.format == ImageFormat::png ? png_structure_problem(file, header) : jpeg_structure_problem(file, header);
}

}  // namespace curtain::render
