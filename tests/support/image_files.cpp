#include "tests/support/image_files.hpp"

#include <stb_image_write.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

namespace curtain::testing {
namespace {

void put_be32(Bytes& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}
void put_be16(Bytes& out, int v) {
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

int channels_of(int color) { return color == 2 ? 3 : color == 4 ? 2 : color == 6 ? 4 : 1; }

// The rows of one image (or Adam7 pass) starting at (x0, y0) every (dx, dy): filter byte
// 0, then the samples packed MSB first (16-bit ones big-endian).
void append_rows(Bytes& raw, const PngSpec& s, const std::function<int(int, int, int)>& sample, int x0, int y0, int dx,
                 int dy) {
  const int n = channels_of(s.color);
  for (int y = y0; y < s.height; y += dy) {
    if (x0 >= s.width) return;
    raw.push_back(0);
    unsigned acc = 0;
    int bits = 0;
    for (int x = x0; x < s.width; x += dx) {
      for (int c = 0; c < n; ++c) {
        const auto v = static_cast<unsigned>(sample(x, y, c));
        if (s.depth == 16) {
          raw.push_back(static_cast<std::uint8_t>(v >> 8));
          raw.push_back(static_cast<std::uint8_t>(v));
          continue;
        }
        acc = acc << s.depth | (v & ((1u << s.depth) - 1));
        bits += s.depth;
        if (bits == 8) {
          raw.push_back(static_cast<std::uint8_t>(acc));
          acc = 0;
          bits = 0;
        }
      }
    }
    if (bits > 0) raw.push_back(static_cast<std::uint8_t>(acc << (8 - bits)));
  }
}

Bytes compress(const Bytes& raw) {
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  Bytes out(size);
  compress2(out.data(), &size, raw.data(), static_cast<uLong>(raw.size()), 1);
  out.resize(size);
  return out;
}

Bytes png_header(int width, int height, int depth, int color, bool interlaced) {
  Bytes out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  put_be32(ihdr, static_cast<std::uint32_t>(width));
  put_be32(ihdr, static_cast<std::uint32_t>(height));
  ihdr.insert(ihdr.end(), {static_cast<std::uint8_t>(depth), static_cast<std::uint8_t>(color), 0, 0,
                           static_cast<std::uint8_t>(interlaced ? 1 : 0)});
  const Bytes chunk = png_chunk("IHDR", ihdr);
  out.insert(out.end(), chunk.begin(), chunk.end());
  return out;
}

void append(Bytes& out, const Bytes& more) { out.insert(out.end(), more.begin(), more.end()); }

// ---- JPEG -----------------------------------------------------------------------------

class BitWriter {
 public:
  explicit BitWriter(Bytes& out) : out_(out) {}
  void put(unsigned code, int length) {
    for (int i = length - 1; i >= 0; --i) {
      acc_ = acc_ << 1 | ((code >> i) & 1);
      if (++bits_ == 8) emit();
    }
  }
  void flush() {
    while (bits_ != 0) put(1, 1);
  }

 private:
  void emit() {
    out_.push_back(static_cast<std::uint8_t>(acc_));
    if (acc_ == 0xff) out_.push_back(0);  // byte stuffing
    acc_ = 0;
    bits_ = 0;
  }
  Bytes& out_;
  unsigned acc_ = 0;
  int bits_ = 0;
};

int category(int v) {
  int n = 0;
  for (int a = std::abs(v); a != 0; a >>= 1) ++n;
  return n;
}

// The DC table: every category used, each a 3-bit code (its index); the AC table: only
// the end of block, code "0".
struct FlatTables {
  std::vector<int> dc_symbols;
  void put_dc(BitWriter& w, int diff) const {
    const int n = category(diff);
    const auto it = std::find(dc_symbols.begin(), dc_symbols.end(), n);
    w.put(static_cast<unsigned>(it - dc_symbols.begin()), 3);
    if (n > 0) w.put(static_cast<unsigned>(diff >= 0 ? diff : diff + (1 << n) - 1), n);
  }
  static void put_eob(BitWriter& w) { w.put(0, 1); }
  void append_to(Bytes& out) const {
    Bytes dht = {0x00};  // class 0 (DC), table 0
    for (int length = 1; length <= 16; ++length)
      dht.push_back(static_cast<std::uint8_t>(length == 3 ? dc_symbols.size() : 0));
    for (int s : dc_symbols) dht.push_back(static_cast<std::uint8_t>(s));
    dht.push_back(0x10);  // class 1 (AC), table 0: one code of length 1, for 0x00 (end of block)
    for (int length = 1; length <= 16; ++length) dht.push_back(length == 1 ? 1 : 0);
    dht.push_back(0x00);
    out.insert(out.end(), {0xff, 0xc4});
    put_be16(out, static_cast<int>(dht.size()) + 2);
    append(out, dht);
  }
};

void append_sos(Bytes& out, const std::vector<int>& components, int ss, int se) {
  out.insert(out.end(), {0xff, 0xda});
  put_be16(out, 6 + 2 * static_cast<int>(components.size()));
  out.push_back(static_cast<std::uint8_t>(components.size()));
  for (int c : components) out.insert(out.end(), {static_cast<std::uint8_t>(c + 1), 0x00});
  out.insert(out.end(), {static_cast<std::uint8_t>(ss), static_cast<std::uint8_t>(se), 0});
}

}  // namespace

Bytes png_chunk(const std::string& type, const Bytes& data) {
  Bytes out;
  put_be32(out, static_cast<std::uint32_t>(data.size()));
  for (const char c : type) out.push_back(static_cast<std::uint8_t>(c));
  append(out, data);
  uLong crc = crc32(0, reinterpret_cast<const Bytef*>(type.data()), 4);
  if (!data.empty()) crc = crc32(crc, data.data(), static_cast<uInt>(data.size()));  // a null buffer would reset it
  put_be32(out, static_cast<std::uint32_t>(crc));
  return out;
}

Bytes png_file(const PngSpec& s, const std::function<int(int, int, int)>& sample) {
  Bytes raw;
  if (s.interlaced) {
    static constexpr int kPass[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                                        {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
    for (const auto& p : kPass) append_rows(raw, s, sample, p[0], p[1], p[2], p[3]);
  } else {
    append_rows(raw, s, sample, 0, 0, 1, 1);
  }
  Bytes out = png_header(s.width, s.height, s.depth, s.color, s.interlaced);
  if (s.color == 3) {
    Bytes palette;
    for (int i = 0; i < 256; ++i) {
      palette.insert(palette.end(), {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(255 - i),
                                     static_cast<std::uint8_t>(7 * i)});
    }
    append(out, png_chunk("PLTE", palette));
  }
  append(out, png_chunk("IDAT", compress(raw)));
  append(out, png_chunk("IEND", {}));
  return out;
}

Bytes png_with_idat(int width, int height, const Bytes& zlib_stream) {
  Bytes out = png_header(width, height, 8, 2, false);
  append(out, png_chunk("IDAT", zlib_stream));
  append(out, png_chunk("IEND", {}));
  return out;
}

Bytes zlib_of_zeros(std::uint64_t rows, std::uint64_t row_bytes) {
  z_stream z{};
  deflateInit(&z, 1);
  const Bytes row(static_cast<std::size_t>(row_bytes), 0);
  Bytes out, buffer(1 << 16);
  for (std::uint64_t i = 0; i <= rows; ++i) {
    const bool last = i == rows;
    z.next_in = const_cast<Bytef*>(row.data());
    z.avail_in = last ? 0 : static_cast<uInt>(row.size());
    do {
      z.next_out = buffer.data();
      z.avail_out = static_cast<uInt>(buffer.size());
      deflate(&z, last ? Z_FINISH : Z_NO_FLUSH);
      out.insert(out.end(), buffer.begin(), buffer.end() - z.avail_out);
    } while (z.avail_out == 0);
  }
  deflateEnd(&z);
  return out;
}

Bytes flat_jpeg(int width, int height, Pixel color, bool progressive, bool grey) {
  const double r = color.r, g = color.g, b = color.b;
  std::vector<double> values = {0.299 * r + 0.587 * g + 0.114 * b};
  if (!grey) {
    values.push_back(-0.168736 * r - 0.331264 * g + 0.5 * b + 128);
    values.push_back(0.5 * r - 0.418688 * g - 0.081312 * b + 128);
  }
  // A flat block's DC coefficient is 8 (v - 128); the quantisation table is all ones.
  std::vector<int> dc;
  FlatTables tables{{0}};
  for (double v : values) {
    dc.push_back(static_cast<int>(std::lround(8 * (v - 128))));
    if (std::find(tables.dc_symbols.begin(), tables.dc_symbols.end(), category(dc.back())) == tables.dc_symbols.end()) {
      tables.dc_symbols.push_back(category(dc.back()));
    }
  }
  const int n = static_cast<int>(dc.size());
  // SOI, then DQT: table 0, all ones.
  Bytes out(7 + 64, 1);
  const std::uint8_t head[7] = {0xff, 0xd8, 0xff, 0xdb, 0x00, 0x43, 0x00};
  std::copy(std::begin(head), std::end(head), out.begin());
  out.insert(out.end(), {0xff, static_cast<std::uint8_t>(progressive ? 0xc2 : 0xc0)});
  put_be16(out, 8 + 3 * n);
  out.push_back(8);
  put_be16(out, height);
  put_be16(out, width);
  out.push_back(static_cast<std::uint8_t>(n));
  for (int c = 0; c < n; ++c) out.insert(out.end(), {static_cast<std::uint8_t>(c + 1), 0x11, 0x00});
  tables.append_to(out);
  const long blocks = static_cast<long>((width + 7) / 8) * ((height + 7) / 8);
  std::vector<int> all(static_cast<std::size_t>(n));
  for (int c = 0; c < n; ++c) all[static_cast<std::size_t>(c)] = c;
  append_sos(out, all, 0, progressive ? 0 : 63);
  {
    BitWriter w(out);
    for (long i = 0; i < blocks; ++i) {
      for (int c = 0; c < n; ++c) {
        tables.put_dc(w, i == 0 ? dc[static_cast<std::size_t>(c)] : 0);
        if (!progressive) FlatTables::put_eob(w);
      }
    }
    w.flush();
  }
  for (int c = 0; progressive && c < n; ++c) {
    append_sos(out, {c}, 1, 63);
    BitWriter w(out);
    for (long i = 0; i < blocks; ++i) FlatTables::put_eob(w);
    w.flush();
  }
  out.insert(out.end(), {0xff, 0xd9});
  return out;
}

Bytes photo_jpeg(int width, int height, const std::function<Pixel(int, int)>& rgb) {
  std::vector<std::uint8_t> pixels;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Pixel p = rgb(x, y);
      pixels.insert(pixels.end(), {p.r, p.g, p.b});
    }
  }
  Bytes out;
  stbi_write_jpg_to_func(
      [](void* context, void* data, int size) {
        auto* bytes = static_cast<Bytes*>(context);
        const auto* p = static_cast<const std::uint8_t*>(data);
        bytes->insert(bytes->end(), p, p + size);
      },
      &out, width, height, 3, pixels.data(), 90);
  return out;
}

std::size_t find_bytes(const Bytes& bytes, const std::string& what, std::size_t from) {
  const auto it =
      std::search(bytes.begin() + static_cast<std::ptrdiff_t>(std::min(from, bytes.size())), bytes.end(), what.begin(),
                  what.end(), [](std::uint8_t a, char b) { return a == static_cast<std::uint8_t>(b); });
  return static_cast<std::size_t>(it - bytes.begin());
}

Bytes cut(const Bytes& bytes, std::size_t end) {
  return Bytes(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(std::min(end, bytes.size())));
}

bool write_bytes(const std::string& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

}  // namespace curtain::testing
