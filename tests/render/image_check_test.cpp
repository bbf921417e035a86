// The checks an image passes before stb_image decodes it (render/include/curtain/render/image_check.hpp) and
// the file reading around them (render/include/curtain/render/image_file.hpp): every kind of valid image still
// decodes, and truncated, corrupt and oversized ones (decompression bombs) are refused
// with a reason, from the header where the header tells.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <climits>
#include <filesystem>
#include <thread>

#include "curtain/render/image_file.hpp"
#include "tests/render/stb_peak.hpp"
#include "tests/support/image_files.hpp"
#include "tests/support/process.hpp"

namespace curtain::render {
namespace {

using testing::Bytes;
using testing::Pixel;

// What the checks and decode say of `bytes`: "" when they decode.
std::string problem_of(const Bytes& bytes, const ImageLimits& limits = {}) {
  RgbImage image;
  return decode_image_bytes(bytes, limits, image);
}

RgbImage decoded(const Bytes& bytes) {
  RgbImage image;
  const std::string problem = decode_image_bytes(bytes, ImageLimits{}, image);
  EXPECT_EQ(problem, "");
  return image;
}

// A pixel's RGB.
std::array<int, 3> at(const RgbImage& image, int x, int y) {
  const std::size_t i =
      (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) * 3;
  return {image.pixels[i], image.pixels[i + 1], image.pixels[i + 2]};
}

Bytes rgb_png(int w = 64, int h = 48) {
  return testing::png_file({w, h, 2, 8, false}, [](int x, int y, int c) {
    return c == 0 ? 4 * x : c == 1 ? 5 * y : 77;
  });
}

// The byte offset of chunk `type`'s length field.
std::size_t chunk_at(const Bytes& png, const std::string& type) { return testing::find_bytes(png, type) - 4; }

std::uint32_t be32(const Bytes& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) << 24 | static_cast<std::uint32_t>(b[at + 1]) << 16 |
         static_cast<std::uint32_t>(b[at + 2]) << 8 | b[at + 3];
}

// ---- Valid images still decode ---------------------------------------------------------

TEST(ImageCheck, EveryKindOfPngDecodes) {
  const RgbImage rgb = decoded(rgb_png());
  EXPECT_EQ(rgb.width, 64);
  EXPECT_EQ(rgb.height, 48);
  EXPECT_EQ(at(rgb, 10, 20), (std::array<int, 3>{40, 100, 77}));
  // RGBA (the alpha dropped), 16-bit interlaced, a 4-bit palette, 1-bit grey.
  const RgbImage rgba =
      decoded(testing::png_file({33, 17, 6, 8, false}, [](int x, int, int c) { return c == 3 ? 9 : 7 * x; }));
  EXPECT_EQ(at(rgba, 5, 5), (std::array<int, 3>{35, 35, 35}));
  const RgbImage deep = decoded(testing::png_file({37, 29, 2, 16, true}, [](int x, int y, int c) {
    return c == 0 ? 256 * x : c == 1 ? 256 * y : 65535;
  }));
  EXPECT_EQ(at(deep, 36, 28), (std::array<int, 3>{36, 28, 255}));
  const RgbImage palette = decoded(testing::png_file({9, 9, 3, 4, false}, [](int x, int, int) { return x; }));
  EXPECT_EQ(at(palette, 3, 0), (std::array<int, 3>{3, 252, 21}));
  const RgbImage bits = decoded(testing::png_file({13, 3, 0, 1, false}, [](int x, int, int) { return x % 2; }));
  EXPECT_EQ(at(bits, 0, 0)[0], 0);
  EXPECT_EQ(at(bits, 1, 0)[0], 255);
}

TEST(ImageCheck, EveryKindOfJpegDecodes) {
  for (const bool progressive : {false, true}) {
    const RgbImage flat = decoded(testing::flat_jpeg(100, 60, Pixel{200, 120, 40}, progressive));
    ASSERT_EQ(flat.width, 100);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(at(flat, 99, 59)[i], (std::array<int, 3>{200, 120, 40})[i], 3) << progressive;
    const RgbImage grey = decoded(testing::flat_jpeg(17, 9, Pixel{90, 90, 90}, progressive, true));
    EXPECT_NEAR(at(grey, 16, 8)[0], 90, 2);
  }
  const RgbImage photo = decoded(testing::photo_jpeg(120, 80, [](int x, int y) {
    return Pixel{static_cast<std::uint8_t>(2 * x), static_cast<std::uint8_t>(3 * y), 128};
  }));
  EXPECT_EQ(photo.height, 80);
  EXPECT_NEAR(at(photo, 60, 40)[0], 120, 8);
}

// ---- PNG ----------------------------------------------------------------------------------

TEST(ImageCheck, ATruncatedPngIsRefused) {
  const Bytes png = rgb_png();
  EXPECT_EQ(problem_of(testing::cut(png, png.size() / 2)),
            "truncated: its IDAT chunk at byte 33 runs past the end of the file");
  EXPECT_EQ(problem_of(testing::cut(png, 20)), "truncated: the file ends inside its header");
  EXPECT_EQ(problem_of(testing::cut(png, chunk_at(png, "IEND") + 5)),
            "truncated: it ends inside a chunk at byte " + grouped(chunk_at(png, "IEND")));
}

TEST(ImageCheck, APngWithoutIendIsRefusedWithAReason) {
  // stb_image fails it with an empty reason.
  const Bytes png = rgb_png();
  EXPECT_EQ(problem_of(testing::cut(png, chunk_at(png, "IEND"))), "truncated: it ends without its IEND chunk");
}

TEST(ImageCheck, ABadCrcIsRefusedWhereverItIs) {
  Bytes png = rgb_png();
  const std::size_t idat = chunk_at(png, "IDAT");
  png[idat + 8 + be32(png, idat)] ^= 0x01;  // the IDAT's CRC: stb_image would decode it
  EXPECT_EQ(problem_of(png), "corrupt: its IDAT chunk at byte 33 has a bad CRC");
  // In a chunk stb_image skips, too.
  Bytes text = rgb_png();
  const Bytes chunk = testing::png_chunk("tEXt", Bytes{'a', 0, 'b'});
  text.insert(text.begin() + 33, chunk.begin(), chunk.end());
  EXPECT_EQ(problem_of(text), "");
  text[33 + 9] ^= 0x40;  // a text byte
  EXPECT_EQ(problem_of(text), "corrupt: its tEXt chunk at byte 33 has a bad CRC");
  Bytes header = rgb_png();
  header[16] ^= 0x01;  // the width, under IHDR's CRC
  EXPECT_EQ(problem_of(header), "corrupt: its IHDR chunk has a bad CRC");
}

TEST(ImageCheck, APngWhoseDataInflatesToMoreThanItsPixelsIsABomb) {
  // 64 × 64 RGB needs 64 × 193 bytes; this stream holds 1,000 rows of them: stb_image
  // would inflate all of it (1 MB of zeros here becomes 1 GB that way).
  const Bytes bomb = testing::png_with_idat(64, 64, testing::zlib_of_zeros(1000, 193));
  EXPECT_EQ(
      problem_of(bomb),
      "corrupt, or a decompression bomb: its image data inflates to more than the 12,352 bytes its 64x64 px need");
  // Fewer bytes than the pixels need.
  EXPECT_EQ(problem_of(testing::png_with_idat(64, 64, testing::zlib_of_zeros(10, 193))),
            "truncated: its image data inflates to 1,930 bytes, fewer than the 12,352 its pixels need");
  // A stream cut short, and one that is not zlib at all.
  Bytes stream = testing::zlib_of_zeros(64, 193);
  EXPECT_EQ(problem_of(testing::png_with_idat(64, 64, testing::cut(stream, stream.size() - 6))),
            "truncated: its image data ends before its zlib stream does");
  EXPECT_EQ(problem_of(testing::png_with_idat(64, 64, Bytes(40, 0x55)))
                .rfind("corrupt: its image data does not inflate (zlib: ", 0),
            0u);
  stream[stream.size() - 1] ^= 0xff;  // the Adler-32, which stb_image does not check
  EXPECT_EQ(problem_of(testing::png_with_idat(64, 64, stream)),
            "corrupt: its image data does not inflate (zlib: incorrect data check)");
}

TEST(ImageCheck, AChunkStbImageWouldRefuseIsRefusedWithItsName) {
  Bytes png = rgb_png();
  const Bytes cgbi = testing::png_chunk("CgBI", Bytes{0x50, 0x00, 0x20, 0x06});
  png.insert(png.begin() + 33, cgbi.begin(), cgbi.end());
  EXPECT_EQ(problem_of(png), "it needs the chunk CgBI, which curtain does not read (an Apple-optimised PNG is CgBI)");
}

// ---- JPEG ---------------------------------------------------------------------------------

TEST(ImageCheck, AJpegEndingBeforeItsEoiIsRefused) {
  const Bytes photo = testing::photo_jpeg(64, 64, [](int x, int y) {
    return Pixel{static_cast<std::uint8_t>(x * y), 9, 9};
  });
  const std::string missing_eoi = "truncated: it ends inside its image data, before its end-of-image marker (EOI)";
  EXPECT_EQ(problem_of(testing::cut(photo, photo.size() - 2)), missing_eoi);
  EXPECT_EQ(problem_of(testing::cut(photo, photo.size() * 2 / 3)), missing_eoi);
  // Ending right after its headers (its first scan's header).
  const std::size_t sos = testing::find_bytes(photo, "\xff\xda");
  const std::size_t data = sos + 2 + (photo[sos + 2] << 8 | photo[sos + 3]);
  EXPECT_EQ(problem_of(testing::cut(photo, data)), missing_eoi);
  EXPECT_EQ(problem_of(testing::cut(photo, sos)), "truncated: it ends before its end-of-image marker (EOI)");
  EXPECT_EQ(problem_of(testing::cut(photo, 100)), "truncated: it ends before its frame header (SOF)");
}

TEST(ImageCheck, AJpegWhoseScansAreTooShortForItsBlocksIsRefused) {
  // The headers of a 4096 × 4096 JPEG, then its EOI at once: stb_image decodes 16.8 M
  // pixels of grey from nothing and calls it valid. Each block needs a bit at least.
  for (const bool progressive : {false, true}) {
    const Bytes real = testing::flat_jpeg(4096, 4096, Pixel{1, 2, 3}, progressive);
    const std::size_t sos = testing::find_bytes(real, "\xff\xda");
    Bytes empty = testing::cut(real, sos + 2 + (real[sos + 2] << 8 | real[sos + 3]));
    empty.insert(empty.end(), {0xff, 0xd9});
    EXPECT_EQ(problem_of(empty), "truncated: its scan 1 has 0 bytes, fewer than its 786,432 blocks need")
        << progressive;
    EXPECT_EQ(problem_of(real), "") << progressive;
  }
}

// The fewest bits a baseline scan can take, two a block: a flat mid-grey JPEG whose DC
// difference (0) and end of block each have a one-bit code. It decodes; a byte less of it
// is refused, naming its blocks (64 at 64 x 64 px: 8 across, exactly its width).
TEST(ImageCheck, AGreyJpegOfTwoBitsABlockDecodesAndAByteLessIsRefused) {
  Bytes jpeg = testing::flat_jpeg(64, 64, Pixel{128, 128, 128}, false, true);
  const std::size_t dht = testing::find_bytes(jpeg, "\xff\xc4");
  ASSERT_EQ(jpeg[dht + 4], 0x00) << "the DC table first";
  ASSERT_EQ(jpeg[dht + 7], 1) << "its one code, of 3 bits";
  jpeg[dht + 5] = 1;  // now of 1 bit
  jpeg[dht + 7] = 0;
  const std::size_t sos = testing::find_bytes(jpeg, "\xff\xda");
  Bytes shortest = testing::cut(jpeg, sos + 2 + (jpeg[sos + 2] << 8 | jpeg[sos + 3]));
  shortest.insert(shortest.end(), 16, 0x00);  // 64 blocks of a 0 for the DC and a 0 for the end
  shortest.insert(shortest.end(), {0xff, 0xd9});
  const RgbImage grey = decoded(shortest);
  EXPECT_EQ(grey.width, 64);
  EXPECT_NEAR(at(grey, 63, 63)[0], 128, 1);
  Bytes less = shortest;
  less.erase(less.end() - 3);
  EXPECT_EQ(problem_of(less), "truncated: its scan 1 has 15 bytes, fewer than its 64 blocks need");
}

TEST(ImageCheck, AJpegWithMoreScansThanCurtainDecodesIsRefused) {
  // stb_image goes over every block once per scan: 100,000 tiny scans would take minutes.
  Bytes jpeg = testing::flat_jpeg(64, 64, Pixel{9, 9, 9}, true, true);
  const std::size_t last_scan = testing::find_bytes(jpeg, "\xff\xda", testing::find_bytes(jpeg, "\xff\xda") + 2);
  const Bytes scan(jpeg.begin() + static_cast<std::ptrdiff_t>(last_scan), jpeg.end() - 2);
  EXPECT_EQ(problem_of(jpeg), "");
  for (int i = 0; i < kMaxJpegScans; ++i) jpeg.insert(jpeg.end() - 2, scan.begin(), scan.end());
  EXPECT_EQ(problem_of(jpeg), "it has more than 100 scans, more than curtain decodes");
}

TEST(ImageCheck, AJpegWhoseTablesStbImageWouldOverrunOrNeverHadIsRefused) {
  // stb_image 2.27 writes past its tables for a Huffman table of more than 256 codes (the
  // image fuzzer's first finding), and decodes a scan whose table was never defined with
  // whatever its memory held.
  const Bytes jpeg = testing::flat_jpeg(16, 16, Pixel{50, 60, 70}, false);
  const std::size_t sos = testing::find_bytes(jpeg, "\xff\xda");
  Bytes dht = {0xff, 0xc4, 0x01, 0x14, 0x11};  // 276 bytes: AC table 1
  for (int bits = 1; bits <= 16; ++bits) dht.push_back(bits == 15 ? 2 : bits == 16 ? 255 : 0);
  dht.resize(dht.size() + 257, 0x01);
  Bytes overrun = jpeg;
  overrun.insert(overrun.begin() + static_cast<std::ptrdiff_t>(sos), dht.begin(), dht.end());
  EXPECT_EQ(problem_of(overrun), "corrupt: a Huffman table (DHT) of 257 codes at byte " + grouped(sos));
  Bytes undefined = jpeg;
  undefined[sos + 6] = 0x11;  // the first component's DC and AC tables: 1, never defined
  EXPECT_EQ(problem_of(undefined), "corrupt: its scan 1 uses a table it never defined");
}

// A quantisation table is its precision and id and 64 values of 8 bits (precision 0) or
// 16 (precision 1); one segment may hold several. Any other precision, an id past 3 or a
// segment too short for its table is refused where it is.
TEST(ImageCheck, EachQuantisationTableIsItsPrecisionsSize) {
  const Bytes jpeg = testing::flat_jpeg(16, 16, Pixel{50, 60, 70}, false);
  const std::size_t sos = testing::find_bytes(jpeg, "\xff\xda");
  auto with_dqt = [&](std::vector<std::pair<std::uint8_t, int>> tables, int length_change = 0) {
    Bytes dqt = {0xff, 0xdb, 0, 0};
    for (const auto& [id, values] : tables) {
      dqt.push_back(id);
      dqt.resize(dqt.size() + static_cast<std::size_t>(values), 1);
    }
    const int length = static_cast<int>(dqt.size()) - 2 + length_change;
    dqt[2] = static_cast<std::uint8_t>(length >> 8);
    dqt[3] = static_cast<std::uint8_t>(length);
    Bytes b = jpeg;
    b.insert(b.begin() + static_cast<std::ptrdiff_t>(sos), dqt.begin(), dqt.end());
    return problem_of(b);
  };
  EXPECT_EQ(with_dqt({{0x03, 64}}), "");
  EXPECT_EQ(with_dqt({{0x12, 128}}), "");
  EXPECT_EQ(with_dqt({{0x02, 64}, {0x13, 128}}), "");
  const std::string refused = "corrupt: a quantisation table (DQT) at byte " + grouped(sos);
  EXPECT_EQ(with_dqt({{0x23, 64}}), refused);
  EXPECT_EQ(with_dqt({{0x04, 64}}), refused);
  EXPECT_EQ(with_dqt({{0x13, 64}}), refused) << "16-bit values need 128 bytes";
  EXPECT_EQ(with_dqt({{0x03, 64}, {0x02, 63}}), refused) << "the second table is short";
}

// A Huffman table's code lengths must fit (no more codes of a length than its bits
// leave room for); a scan header names 1 to 4 of the frame's components, its length
// fitting them.
TEST(ImageCheck, HuffmanCodeLengthsMustFitAndAScanNamesTheFramesComponents) {
  const Bytes jpeg = testing::flat_jpeg(16, 16, Pixel{50, 60, 70}, false);
  const std::size_t sos = testing::find_bytes(jpeg, "\xff\xda");
  auto with_dht = [&](int one_bit_codes) {
    Bytes dht = {0xff, 0xc4, 0x00, static_cast<std::uint8_t>(19 + one_bit_codes), 0x13};  // AC table 3
    for (int bits = 1; bits <= 16; ++bits) dht.push_back(bits == 1 ? static_cast<std::uint8_t>(one_bit_codes) : 0);
    dht.resize(dht.size() + static_cast<std::size_t>(one_bit_codes), 0x01);
    Bytes b = jpeg;
    b.insert(b.begin() + static_cast<std::ptrdiff_t>(sos), dht.begin(), dht.end());
    return problem_of(b);
  };
  EXPECT_EQ(with_dht(2), "");
  EXPECT_EQ(with_dht(3), "corrupt: a Huffman table whose code lengths do not fit at byte " + grouped(sos));
  ASSERT_EQ(jpeg[sos + 4], 3) << "a scan of three components";
  for (const std::uint8_t count : {std::uint8_t{0}, std::uint8_t{5}, std::uint8_t{2}}) {
    Bytes b = jpeg;
    b[sos + 4] = count;
    EXPECT_EQ(problem_of(b), "corrupt: a scan header (SOS)") << int{count};
  }
  Bytes stranger = jpeg;
  stranger[sos + 5] = 9;
  EXPECT_EQ(problem_of(stranger), "corrupt: a scan of a component the frame does not have");
}

// A Huffman table is its class and id, 16 counts and that many codes: one of no codes (17
// bytes) that ends its DHT segment is a table; a byte less is not.
TEST(ImageCheck, AHuffmanTableOfNoCodesEndingItsSegmentIsATable) {
  const Bytes jpeg = testing::flat_jpeg(16, 16, Pixel{50, 60, 70}, false);
  const std::size_t sos = testing::find_bytes(jpeg, "\xff\xda");
  Bytes empty_table = {0xff, 0xc4, 0x00, 0x13, 0x13};  // 17 bytes: AC table 3, no codes
  empty_table.resize(empty_table.size() + 16, 0x00);
  Bytes with_it = jpeg;
  with_it.insert(with_it.begin() + static_cast<std::ptrdiff_t>(sos), empty_table.begin(), empty_table.end());
  EXPECT_EQ(problem_of(with_it), "");
  Bytes short_table = {0xff, 0xc4, 0x00, 0x12, 0x13};  // 16 bytes: a count missing
  short_table.resize(short_table.size() + 15, 0x00);
  Bytes with_short = jpeg;
  with_short.insert(with_short.begin() + static_cast<std::ptrdiff_t>(sos), short_table.begin(), short_table.end());
  EXPECT_EQ(problem_of(with_short), "corrupt: a Huffman table (DHT) at byte " + grouped(sos));
}

// A progressive JPEG's first DC scan decodes no AC coefficient, so the AC table it names
// need not exist (an encoder may define the AC tables only before the AC scans); a
// baseline scan decodes both, so it must.
TEST(ImageCheck, AProgressiveDcScanNeedsNoAcTable) {
  for (const bool progressive : {true, false}) {
    Bytes jpeg = testing::flat_jpeg(16, 16, Pixel{50, 60, 70}, progressive);
    const std::size_t sos = testing::find_bytes(jpeg, "\xff\xda");
    const int components = jpeg[sos + 4];
    ASSERT_EQ(jpeg[sos + 5 + 2 * components], 0) << "the first scan starts at the DC coefficient";
    if (progressive) {
      ASSERT_EQ(jpeg[sos + 6 + 2 * components], 0) << "and ends there";
    }
    for (int i = 0; i < components; ++i) {
      jpeg[sos + 6 + 2 * i] = static_cast<std::uint8_t>((jpeg[sos + 6 + 2 * i] & 0xf0) | 3);  // AC table 3
    }
    EXPECT_EQ(problem_of(jpeg), progressive ? "" : "corrupt: its scan 1 uses a table it never defined");
  }
}

TEST(ImageCheck, JpegsCurtainCannotReadSayWhy) {
  Bytes twelve_bit = testing::flat_jpeg(8, 8, Pixel{}, false, true);
  twelve_bit[testing::find_bytes(twelve_bit, "\xff\xc0") + 4] = 12;
  EXPECT_EQ(problem_of(twelve_bit), "a 12-bit JPEG; curtain reads 8-bit ones");
  Bytes arithmetic = testing::flat_jpeg(8, 8, Pixel{}, false, true);
  arithmetic[testing::find_bytes(arithmetic, "\xff\xc0") + 1] = 0xc9;
  EXPECT_EQ(problem_of(arithmetic),
            "a lossless, hierarchical or arithmetic-coded JPEG (frame marker 0xC9), which curtain does not read");
  EXPECT_EQ(problem_of(Bytes{'G', 'I', 'F', '8', '9', 'a', 0, 0, 0, 0}), "not a PNG or JPEG file");
}

// ---- Budgets, from the header -------------------------------------------------------------

// A header alone (the file ends after it): the limits refuse it before anything else.
ImageHeader header_of(const Bytes& bytes) {
  ImageHeader header;
  const ReadAt read = [&](std::uint64_t at, std::uint8_t* out, std::size_t n) {
    if (at > bytes.size() || bytes.size() - at < n) return false;
    std::copy_n(bytes.begin() + static_cast<std::ptrdiff_t>(at), n, out);
    return true;
  };
  EXPECT_EQ(read_image_header(read, bytes.size(), header), "");
  return header;
}

Bytes jpeg_header(int w, int h, bool progressive) {
  const Bytes real = testing::flat_jpeg(w, h, Pixel{}, progressive);
  return testing::cut(real, testing::find_bytes(real, "\xff\xda"));
}

// A JPEG's frame header names 1 (grey), 3 (YCbCr) or 4 (CMYK, YCCK) components; any other
// count is corrupt, said before its length is looked at.
TEST(ImageCheck, AJpegFrameHasOneThreeOrFourComponents) {
  const Bytes color = jpeg_header(16, 16, false);
  const std::size_t sof = testing::find_bytes(color, "\xff\xc0");
  ASSERT_EQ(color[sof + 9], 3) << "a YCbCr frame";
  EXPECT_EQ(header_of(color).jpeg_components.size(), 3u);
  // A fourth component: its id, 1 x 1 sampling, table 0, and a length three bytes longer.
  Bytes cmyk = color;
  cmyk[sof + 3] = static_cast<std::uint8_t>(cmyk[sof + 3] + 3);
  cmyk[sof + 9] = 4;
  const std::uint8_t fourth[3] = {4, 0x11, 0};
  cmyk.insert(cmyk.begin() + static_cast<std::ptrdiff_t>(sof + 10 + 9), fourth, fourth + 3);
  EXPECT_EQ(header_of(cmyk).jpeg_components.size(), 4u);
  for (const std::uint8_t n : {std::uint8_t{0}, std::uint8_t{2}, std::uint8_t{5}}) {
    Bytes odd = color;
    odd[sof + 9] = n;
    EXPECT_EQ(problem_of(odd), "corrupt: " + std::to_string(n) + " color components") << int{n};
  }
}

// What read_image_header says of `bytes`: "" or the problem.
std::string header_problem(const Bytes& bytes, ImageHeader& header) {
  const ReadAt read = [&](std::uint64_t at, std::uint8_t* out, std::size_t n) {
    if (at > bytes.size() || bytes.size() - at < n) return false;
    std::copy_n(bytes.begin() + static_cast<std::ptrdiff_t>(at), n, out);
    return true;
  };
  return read_image_header(read, bytes.size(), header);
}

std::string header_problem(const Bytes& bytes) {
  ImageHeader header;
  return header_problem(bytes, header);
}

// Each frame marker: SOF0 and SOF1 are sequential, SOF2 progressive; the lossless,
// hierarchical and arithmetic ones are named as such; 0xC8 and 0xCC (no frames) are
// unexpected where a frame header should be.
TEST(ImageCheck, EachJpegFrameMarkerIsReadOrNamed) {
  const Bytes jpeg = jpeg_header(16, 16, false);
  const std::size_t sof = testing::find_bytes(jpeg, "\xff\xc0");
  for (const std::uint8_t marker : std::initializer_list<std::uint8_t>{0xc0, 0xc1, 0xc2}) {
    Bytes b = jpeg;
    b[sof + 1] = marker;
    ImageHeader header;
    EXPECT_EQ(header_problem(b, header), "") << int{marker};
    EXPECT_EQ(header.format, ImageFormat::jpeg);
    EXPECT_EQ(header.jpeg_progressive, marker == 0xc2) << int{marker};
  }
  for (const std::uint8_t marker :
       std::initializer_list<std::uint8_t>{0xc3, 0xc5, 0xc6, 0xc7, 0xc9, 0xca, 0xcb, 0xcd, 0xce, 0xcf}) {
    Bytes b = jpeg;
    b[sof + 1] = marker;
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", marker);
    EXPECT_EQ(header_problem(b), std::string("a lossless, hierarchical or arithmetic-coded JPEG (frame marker ") + hex +
                                     "), which curtain does not read");
  }
  for (const std::uint8_t marker : std::initializer_list<std::uint8_t>{0xc8, 0xcc, 0x01}) {
    Bytes b = jpeg;
    b[sof + 1] = marker;
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", marker);
    EXPECT_EQ(header_problem(b),
              std::string("corrupt: an unexpected marker ") + hex + " at byte " + std::to_string(sof));
  }
  for (const std::uint8_t marker : std::initializer_list<std::uint8_t>{0xda, 0xd9}) {
    Bytes b = jpeg;
    b[sof + 1] = marker;
    EXPECT_EQ(header_problem(b), "corrupt: its image data comes before its frame header (SOF)");
  }
  // Fill bytes before a marker are skipped.
  Bytes filled = jpeg;
  filled.insert(filled.begin() + static_cast<std::ptrdiff_t>(sof), {0xff, 0xff});
  EXPECT_EQ(header_problem(filled), "");
  // An APP0 of no content, then the end, or a byte that is no marker.
  EXPECT_EQ(header_problem(Bytes{0xff, 0xd8, 0xff, 0xe0, 0x00, 0x02}),
            "truncated: it ends before its frame header (SOF)");
  EXPECT_EQ(header_problem(Bytes{0xff, 0xd8, 0xff, 0xe0, 0x00, 0x02, 0x00}), "corrupt: no marker at byte 6");
  EXPECT_EQ(header_problem(Bytes{0xff, 0xd8, 0xff}), "corrupt: no marker at byte 2") << "fill bytes to the end";
  EXPECT_EQ(header_problem(testing::cut(jpeg, sof + 3)), "truncated: it ends inside its header");
  EXPECT_EQ(header_problem(testing::cut(jpeg, sof + 12)), "truncated: it ends inside its frame header (SOF)");
}

// The frame header's fields, each refused with its own reason; sampling factors 1 to 4,
// each a whole fraction of the largest.
TEST(ImageCheck, EachFieldOfAJpegFrameHeaderIsChecked) {
  const Bytes jpeg = jpeg_header(16, 16, false);
  const std::size_t sof = testing::find_bytes(jpeg, "\xff\xc0");
  ASSERT_EQ(jpeg[sof + 9], 3);
  auto with = [&](std::initializer_list<std::pair<std::size_t, std::uint8_t>> edits) {
    Bytes b = jpeg;
    for (const auto& [at, value] : edits) b[sof + at] = value;
    return header_problem(b);
  };
  EXPECT_EQ(with({{5, 0}, {6, 0}}), "a JPEG whose height comes after its data (DNL), which curtain does not read");
  EXPECT_EQ(with({{7, 0}, {8, 0}}), "corrupt: its frame header says 0 px wide");
  EXPECT_EQ(with({{3, 17 + 3}}), "corrupt: its frame header's length does not fit its components");
  EXPECT_EQ(with({{3, 7}}), "corrupt: a short frame header (SOF)");
  EXPECT_EQ(with({{3, 1}}), "corrupt: a segment of length 1 at byte " + std::to_string(sof));
  for (const int sampling : {0x01, 0x51, 0x10, 0x15}) {
    EXPECT_EQ(with({{11, static_cast<std::uint8_t>(sampling)}}), "corrupt: a component's sampling or table")
        << sampling;
  }
  EXPECT_EQ(with({{12, 4}}), "corrupt: a component's sampling or table");
  EXPECT_EQ(with({{11, 0x21}, {14, 0x31}}), "corrupt: sampling factors that are not whole ratios");
  EXPECT_EQ(with({{11, 0x12}, {14, 0x13}}), "corrupt: sampling factors that are not whole ratios");
  Bytes fine = jpeg;
  fine[sof + 11] = 0x42;
  fine[sof + 14] = 0x21;
  fine[sof + 15] = 3;
  ImageHeader header;
  ASSERT_EQ(header_problem(fine, header), "");
  ASSERT_EQ(header.jpeg_components.size(), 3u);
  EXPECT_EQ(header.jpeg_components[0].h, 4);
  EXPECT_EQ(header.jpeg_components[0].v, 2);
  EXPECT_EQ(header.jpeg_components[1].h, 2);
  EXPECT_EQ(header.jpeg_components[1].v, 1);
  EXPECT_EQ(header.jpeg_components[1].quant, 3);
  EXPECT_EQ(std::pair(header.width, header.height), std::pair(std::int64_t{16}, std::int64_t{16}));
}

// A PNG of an IHDR with these fields (CRC correct), a zero IDAT and IEND.
Bytes png_with_ihdr(std::uint32_t w, std::uint32_t h, int depth, int color, int compression = 0, int filter = 0,
                    int interlace = 0) {
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  for (const std::uint32_t side : {w, h})
    for (int shift = 24; shift >= 0; shift -= 8) ihdr.push_back(static_cast<std::uint8_t>(side >> shift));
  for (const int field : {depth, color, compression, filter, interlace})
    ihdr.push_back(static_cast<std::uint8_t>(field));
  for (const Bytes& chunk : {testing::png_chunk("IHDR", ihdr), testing::png_chunk("IDAT", testing::zlib_of_zeros(1, 1)),
                             testing::png_chunk("IEND", {})})
    png.insert(png.end(), chunk.begin(), chunk.end());
  return png;
}

// The bit depths each color type allows (the PNG spec's table), and the IHDR's other
// fields, each refused with its reason.
TEST(ImageCheck, EachPngColorTypeTakesItsBitDepthsAndTheHeaderItsFields) {
  const std::vector<int> allowed[] = {{1, 2, 4, 8, 16}, {}, {8, 16}, {1, 2, 4, 8}, {8, 16}, {}, {8, 16}, {}};
  for (int color = 0; color < 8; ++color) {
    for (const int depth : {0, 1, 2, 3, 4, 5, 8, 12, 16, 32}) {
      const bool ok = std::find(allowed[color].begin(), allowed[color].end(), depth) != allowed[color].end();
      EXPECT_EQ(header_problem(png_with_ihdr(4, 4, depth, color)),
                ok ? "" : "corrupt: bit depth " + std::to_string(depth) + " with color type " + std::to_string(color))
          << "color " << color << " depth " << depth;
    }
  }
  ImageHeader header;
  ASSERT_EQ(header_problem(png_with_ihdr(300, 200, 16, 6, 0, 0, 1), header), "");
  EXPECT_EQ(std::tuple(header.width, header.height, header.png_depth, header.png_color, header.png_interlaced),
            std::tuple(std::int64_t{300}, std::int64_t{200}, 16, 6, true));
  ASSERT_EQ(header_problem(png_with_ihdr(0x7fffffff, 1, 8, 2), header), "");
  EXPECT_EQ(header.width, 0x7fffffff);
  EXPECT_EQ(header_problem(png_with_ihdr(0, 5, 8, 2)), "corrupt: its header says 0x5 px");
  EXPECT_EQ(header_problem(png_with_ihdr(5, 0, 8, 2)), "corrupt: its header says 5x0 px");
  EXPECT_EQ(header_problem(png_with_ihdr(0x80000000u, 5, 8, 2)), "corrupt: its header says 2147483648x5 px");
  EXPECT_EQ(header_problem(png_with_ihdr(5, 0x80000000u, 8, 2)), "corrupt: its header says 5x2147483648 px");
  for (const auto& [compression, filter, interlace] : {std::tuple{1, 0, 0}, std::tuple{0, 1, 0}, std::tuple{0, 0, 2}})
    EXPECT_EQ(header_problem(png_with_ihdr(4, 4, 8, 2, compression, filter, interlace)),
              "corrupt: an unknown compression, filter or interlace method");
  Bytes bad_crc = png_with_ihdr(4, 4, 8, 2);
  bad_crc[29] ^= 1;
  EXPECT_EQ(header_problem(bad_crc), "corrupt: its IHDR chunk has a bad CRC");
  Bytes not_ihdr = png_with_ihdr(4, 4, 8, 2);
  not_ihdr[12] = 'i';
  EXPECT_EQ(header_problem(not_ihdr), "corrupt: its first chunk is not a 13-byte IHDR");
  Bytes long_ihdr = png_with_ihdr(4, 4, 8, 2);
  long_ihdr[11] = 14;
  EXPECT_EQ(header_problem(long_ihdr), "corrupt: its first chunk is not a 13-byte IHDR");
  EXPECT_EQ(header_problem(testing::cut(png_with_ihdr(4, 4, 8, 2), 32)), "truncated: the file ends inside its header");
}

ImageHeader jpeg_of(int w, int h, bool progressive, std::vector<ImageHeader::Sampling> components) {
  ImageHeader header;
  header.format = ImageFormat::jpeg;
  header.width = w;
  header.height = h;
  header.jpeg_progressive = progressive;
  header.jpeg_components = std::move(components);
  return header;
}

// The JPEG model: 1 MiB fixed, the file, and the larger of stb's planes (whole MCUs of
// 8 x 8 blocks per sampling factor, three times that for a progressive one's
// coefficients) plus RGB, or stb's RGB and its copy (6 bytes a pixel).
TEST(ImageCheck, TheJpegDecodeModelCountsWholeMcusOfEachComponent) {
  constexpr std::uint64_t kFixed = 1 << 20, px = 100 * 60, file = 5000;
  const ImageHeader::Sampling y11{1, 1, 1, 0}, y22{1, 2, 2, 0}, y21{1, 2, 1, 0}, c11{2, 1, 1, 1}, c11b{3, 1, 1, 1};
  EXPECT_EQ(decode_bytes_needed(jpeg_of(100, 60, false, {y11}), file), kFixed + file + 6 * px);
  EXPECT_EQ(decode_bytes_needed(jpeg_of(100, 60, false, {y22, c11, c11b}), file), kFixed + file + 6 * px);
  // 4:2:0 over 100 x 60: 7 x 4 MCUs of 16 x 16; Y 7168 samples, Cb and Cr 1792 each.
  EXPECT_EQ(decode_bytes_needed(jpeg_of(100, 60, true, {y22, c11, c11b}), file),
            kFixed + file + 3 * (7168 + 2 * 1792) + 3 * px);
  // 4:2:2: 7 x 8 MCUs of 16 x 8; Y 7168, Cb and Cr 3584 each.
  EXPECT_EQ(decode_bytes_needed(jpeg_of(100, 60, true, {y21, c11, c11b}), file),
            kFixed + file + 3 * (7168 + 2 * 3584) + 3 * px);
  // Grey, progressive: 13 x 8 blocks; over 1001 x 9, 126 x 2 blocks (the partial ones whole).
  EXPECT_EQ(decode_bytes_needed(jpeg_of(100, 60, true, {y11}), file), kFixed + file + 3 * 6656 + 3 * px);
  EXPECT_EQ(decode_bytes_needed(jpeg_of(1001, 9, true, {y11}), 0), kFixed + 3 * 126 * 2 * 64 + 3 * 1001 * 9);
}

// The limits, each at its edge: a side of max_side px is accepted and one more refused;
// a decode of exactly the budget fits and a byte more is refused, in MB rounded up.
TEST(ImageCheck, EachLimitHoldsAtItsEdgeAndSaysItsFigures) {
  const ImageHeader::Sampling grey{1, 1, 1, 0};
  const ImageLimits limits{16384, 100'000};  // 2,000,000 bytes to decode
  EXPECT_EQ(image_limits_problem(jpeg_of(16384, 1, false, {grey}), 0, ImageLimits{}), "");
  EXPECT_EQ(image_limits_problem(jpeg_of(1, 16385, false, {grey}), 0, ImageLimits{}),
            "1x16385 px is larger than 16384 px on a side, the largest texture accepted");
  EXPECT_EQ(image_limits_problem(jpeg_of(1000, 100, false, {grey}), 0, limits), "") << "exactly max_pixels";
  EXPECT_EQ(image_limits_problem(jpeg_of(1001, 100, false, {grey}), 0, limits),
            "1001x100 px is 100,100 pixels, more than render.max_image_pixels (100,000)");
  const ImageHeader small = jpeg_of(100, 60, false, {grey});  // needs 1 MiB + the file + 36,000
  const std::uint64_t fits = 2'000'000 - (1 << 20) - 36'000;
  EXPECT_EQ(image_limits_problem(small, fits, limits), "");
  EXPECT_EQ(
      image_limits_problem(small, fits + 1, limits),
      "decoding it takes up to 3 MB, more than the 2 MB render.max_image_pixels allows (20 bytes per pixel of it)");
}

// The figures people read: a comma every three digits from the right, none before the first.
TEST(ImageCheck, FiguresAreGroupedInThreesFromTheRight) {
  EXPECT_EQ(grouped(0), "0");
  EXPECT_EQ(grouped(999), "999");
  EXPECT_EQ(grouped(1000), "1,000");
  EXPECT_EQ(grouped(12345), "12,345");
  EXPECT_EQ(grouped(123456), "123,456");
  EXPECT_EQ(grouped(1234567), "1,234,567");
  EXPECT_EQ(grouped(18446744073709551615ull), "18,446,744,073,709,551,615");
}

TEST(ImageCheck, TheHeaderRefusesMorePixelsThanTheBudget) {
  // The 16384² JPEG that ended after its headers once took 5.6 s and 1.6 GB to be called
  // valid (progressive: 14 s and 3.2 GB).
  EXPECT_EQ(problem_of(jpeg_header(16384, 16384, true)),
            "16384x16384 px is 268,435,456 pixels, more than render.max_image_pixels (16,777,216)");
  EXPECT_EQ(problem_of(testing::png_with_idat(5000, 4000, {})),
            "5000x4000 px is 20,000,000 pixels, more than render.max_image_pixels (16,777,216)");
  EXPECT_EQ(problem_of(testing::png_with_idat(20000, 10, {})),
            "20000x10 px is larger than 16384 px on a side, the largest texture accepted");
  EXPECT_EQ(problem_of(jpeg_header(300, 300, false), ImageLimits{16384, 89'999}),
            "300x300 px is 90,000 pixels, more than render.max_image_pixels (89,999)");
}

TEST(ImageCheck, TheBudgetFitsJpegsAndEightBitPngsButNotSixteenBitNoise) {
  const ImageLimits limits;  // 4096 × 4096
  // At the budget: a progressive color JPEG (12 bytes a pixel) and an 8-bit RGBA PNG of
  // noise (its file as big as its pixels: 16 bytes a pixel at most) fit.
  const std::uint64_t px = 4096ull * 4096ull;
  EXPECT_EQ(image_limits_problem(header_of(jpeg_header(4096, 4096, true)), 300'000, limits), "");
  const ImageHeader rgba = header_of(testing::png_with_idat(4096, 4096, {}));
  ImageHeader rgba8 = rgba;
  rgba8.png_color = 6;
  EXPECT_EQ(image_limits_problem(rgba8, 4 * px, limits), "");
  // A 16-bit RGBA one of noise does not.
  ImageHeader rgba16 = rgba8;
  rgba16.png_depth = 16;
  EXPECT_EQ(
      image_limits_problem(rgba16, 8 * px, limits).rfind("decoding it takes up to 538 MB, more than the 335 MB", 0), 0u)
      << image_limits_problem(rgba16, 8 * px, limits);
  // What the model says stb_image takes is what it was measured to take, or more.
  EXPECT_GE(decode_bytes_needed(header_of(jpeg_header(2048, 2048, true)), 0), 12 * 2048ull * 2048);
  EXPECT_GE(decode_bytes_needed(header_of(jpeg_header(2048, 2048, false)), 0), 6 * 2048ull * 2048);
}

// A PNG of `spec` whose every sample is 0 (index 0 of a palette of 256), with a tRNS chunk
// when asked, made from the size of its raw rows: a big one costs next to nothing to make.
// Its data inflates to `extra_bytes` more than its rows need.
Bytes zero_png(const testing::PngSpec& spec, bool transparent_color, std::uint64_t extra_bytes = 0) {
  const int channels = spec.color == 2 ? 3 : spec.color == 4 ? 2 : spec.color == 6 ? 4 : 1;
  const std::uint64_t bits = static_cast<std::uint64_t>(channels * spec.depth);
  auto rows = [&](std::uint64_t w, std::uint64_t n) { return w == 0 || n == 0 ? 0 : n * ((w * bits + 7) / 8 + 1); };
  const auto w = static_cast<std::uint64_t>(spec.width), h = static_cast<std::uint64_t>(spec.height);
  std::uint64_t raw = rows(w, h);
  if (spec.interlaced) {  // Adam7: each pass's x, y, and steps across and down
    static constexpr int kPass[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                                        {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
    raw = 0;
    for (const auto& p : kPass) raw += rows((w - p[0] + p[2] - 1) / p[2], (h - p[1] + p[3] - 1) / p[3]);
  }
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  for (const std::uint64_t side : {w, h})
    for (int shift = 24; shift >= 0; shift -= 8) ihdr.push_back(static_cast<std::uint8_t>(side >> shift));
  ihdr.insert(ihdr.end(), {static_cast<std::uint8_t>(spec.depth), static_cast<std::uint8_t>(spec.color), 0, 0,
                           static_cast<std::uint8_t>(spec.interlaced ? 1 : 0)});
  for (const Bytes& chunk :
       {testing::png_chunk("IHDR", ihdr), spec.color == 3 ? testing::png_chunk("PLTE", Bytes(3 * 256, 0)) : Bytes{},
        transparent_color ? testing::png_chunk("tRNS", Bytes(2 * channels, 0)) : Bytes{},
        testing::png_chunk("IDAT", testing::zlib_of_zeros(1, raw + extra_bytes)), testing::png_chunk("IEND", {})})
    png.insert(png.end(), chunk.begin(), chunk.end());
  return png;
}

// The model of stb_image's buffers covers what stb_image takes, counted (stb_peak.hpp), for
// every kind of PNG: the file and stb's peak while it decodes, then stb's RGB and curtain's
// copy. At 2 M pixels, where a byte a pixel is more than the fixed allowance, and from files
// that compress well, where the model has the least room beyond the file.
TEST(ImageCheck, ThePngBudgetCoversWhatStbImageTakesForEveryKind) {
  struct Kind {
    const char* name;
    testing::PngSpec spec;
    bool transparent_color = false;  // a tRNS chunk: stb adds an alpha channel
  };
  const Kind kinds[] = {
      {"grey", {2048, 1024, 0, 8, false}},
      {"grey and alpha", {2048, 1024, 4, 8, false}},
      {"RGB", {2048, 1024, 2, 8, false}},
      {"RGB with a tRNS", {2048, 1024, 2, 8, false}, true},
      {"palette", {2048, 1024, 3, 8, false}},
      {"RGBA", {2048, 1024, 6, 8, false}},
      {"RGBA interlaced", {2048, 1024, 6, 8, true}},
      {"16-bit RGB", {2048, 1024, 2, 16, false}},
  };
  const std::uint64_t px = 2048ull * 1024ull;
  for (const Kind& kind : kinds) {
    const Bytes png = zero_png(kind.spec, kind.transparent_color);
    const testing::StbPeak stb = testing::stb_peak_decoding(png);
    ASSERT_GT(stb.peak_bytes, 0u) << kind.name << ": stb_image refused it";
    const std::uint64_t taken = std::max<std::uint64_t>(png.size() + stb.peak_bytes, stb.result_bytes + 3 * px);
    EXPECT_GE(decode_bytes_needed(header_of(png), png.size()), taken)
        << kind.name << ": stb_image took " << grouped(stb.peak_bytes) << " bytes beside the file's "
        << grouped(png.size());
  }
}

// A PNG's chunks after its header: each fault said with where it is.
TEST(ImageCheck, EachFaultInAPngsChunksIsSaidWithItsPlace) {
  const Bytes png = zero_png({4, 4, 0, 8, false}, false);
  const std::size_t idat = chunk_at(png, "IDAT");
  auto with_chunk_before_idat = [&](const Bytes& chunk) {
    Bytes b = png;
    b.insert(b.begin() + static_cast<std::ptrdiff_t>(idat), chunk.begin(), chunk.end());
    return problem_of(b);
  };
  EXPECT_EQ(with_chunk_before_idat(testing::png_chunk("tEXt", Bytes{'a', 0, 'b'})), "") << "an ancillary chunk";
  EXPECT_EQ(with_chunk_before_idat(testing::png_chunk("IHDR", Bytes(13, 0))),
            "corrupt: a second IHDR chunk at byte " + std::to_string(idat));
  EXPECT_EQ(with_chunk_before_idat(testing::png_chunk("tE1t", Bytes{})),
            "corrupt: no chunk type at byte " + std::to_string(idat + 4));
  EXPECT_EQ(with_chunk_before_idat(testing::png_chunk("tE[t", Bytes{})),
            "corrupt: no chunk type at byte " + std::to_string(idat + 4));
  EXPECT_EQ(with_chunk_before_idat(testing::png_chunk("tE@t", Bytes{})),
            "corrupt: no chunk type at byte " + std::to_string(idat + 4));
  Bytes no_idat = png;
  no_idat.erase(no_idat.begin() + static_cast<std::ptrdiff_t>(idat),
                no_idat.begin() + static_cast<std::ptrdiff_t>(chunk_at(png, "IEND")));
  EXPECT_EQ(problem_of(no_idat), "corrupt: it has no image data (IDAT chunk)");
  EXPECT_EQ(problem_of(zero_png({4, 4, 3, 8, false}, false)), "");
  Bytes no_palette = zero_png({4, 4, 3, 8, false}, false);
  const std::size_t plte = chunk_at(no_palette, "PLTE");
  no_palette.erase(no_palette.begin() + static_cast<std::ptrdiff_t>(plte),
                   no_palette.begin() + static_cast<std::ptrdiff_t>(chunk_at(no_palette, "IDAT")));
  EXPECT_EQ(problem_of(no_palette), "corrupt: a palette image without its palette (PLTE chunk)");
  // The file ends 5 bytes into IEND: inside a chunk.
  EXPECT_EQ(problem_of(testing::cut(png, png.size() - 7)),
            "truncated: it ends inside a chunk at byte " + std::to_string(png.size() - 12));
}

// The bytes a PNG's data must inflate to, as the bomb check names them: per row a filter
// byte and the packed samples (channels x depth bits, rounded up to bytes), and for an
// interlaced one the rows of the seven Adam7 passes. Worked by hand from the PNG spec.
TEST(ImageCheck, ThePngBombCheckCountsTheRowsEachKindNeeds) {
  struct Kind {
    testing::PngSpec spec;
    std::uint64_t raw_bytes;
  };
  const Kind kinds[] = {
      {{5, 3, 0, 1, false}, 3 * (1 + 1)},    // grey, 1 bit: 5 bits round up to a byte
      {{5, 3, 0, 16, false}, 3 * (10 + 1)},  // grey, 16 bits
      {{5, 3, 4, 16, false}, 3 * (20 + 1)},  // grey and alpha: 2 channels
      {{5, 3, 3, 4, false}, 3 * (3 + 1)},    // palette, 4 bits: 20 bits are 3 bytes
      {{5, 3, 2, 8, false}, 3 * (15 + 1)},   // RGB: 3 channels
      {{5, 3, 6, 16, false}, 3 * (40 + 1)},  // RGBA: 4 channels
      // Adam7 over 9 x 9: passes of 2x2, 1x2, 3x1, 2x3, 5x2, 4x5 and 9x4 pixels.
      {{9, 9, 0, 8, true}, 2 * 3 + 2 * 2 + 1 * 4 + 3 * 3 + 2 * 6 + 5 * 5 + 4 * 10},
      // Over 5 x 3 the third pass is empty: 1x1, 1x1, -, 1x1, 3x1, 2x2 and 5x1 pixels.
      {{5, 3, 2, 8, true}, 4 + 4 + 0 + 4 + 10 + 2 * 7 + 16},
  };
  for (const Kind& kind : kinds) {
    const std::string size = std::to_string(kind.spec.width) + "x" + std::to_string(kind.spec.height);
    EXPECT_EQ(problem_of(zero_png(kind.spec, false)), "") << size << " color " << kind.spec.color;
    EXPECT_EQ(problem_of(zero_png(kind.spec, false, 1)),
              "corrupt, or a decompression bomb: its image data inflates to more than the " +
                  std::to_string(kind.raw_bytes) + " bytes its " + size + " px need")
        << "color " << kind.spec.color << " depth " << kind.spec.depth;
  }
}

// The model's figure for each kind of PNG: 1 MiB fixed, the file, and the largest of stb's
// peaks (the IDAT copy and inflate; unfiltering, plus a pass when interlaced; a palette
// expanded; 16 bits to 8; to RGB; stb's RGB and its copy), each kind making a different
// peak the largest.
TEST(ImageCheck, ThePngDecodeModelGivesEachKindItsPeak) {
  struct Kind {
    testing::PngSpec spec;
    std::uint64_t file, bytes;
  };
  constexpr std::uint64_t kFixed = 1 << 20, px = 1000 * 1000;
  const Kind kinds[] = {
      {{1000, 1000, 0, 8, false}, 0, kFixed + 6 * px},                         // grey: stb's RGB and its copy
      {{1000, 1000, 2, 8, false}, 0, kFixed + 1000 * 3001 + 4 * px},           // RGB: rows and RGBA out
      {{1000, 1000, 2, 8, false}, 5 * px, kFixed + 2 * 5 * px + 1000 * 3001},  // a big file: copied twice
      {{1000, 1000, 2, 16, false}, 0, kFixed + 1000 * 6001 + 8 * px},          // 16-bit RGB
      {{1000, 1000, 6, 8, true}, 0, kFixed + 2 * 4'001'875 + 6 * px},          // RGBA, interlaced
      {{1000, 1000, 3, 8, true}, 0, kFixed + 2 * 1'001'875 + px + 3 * px},     // palette, interlaced
  };
  for (const Kind& kind : kinds) {
    ImageHeader header = header_of(testing::png_with_idat(kind.spec.width, kind.spec.height, {}));
    header.png_color = kind.spec.color;
    header.png_depth = kind.spec.depth;
    header.png_interlaced = kind.spec.interlaced;
    EXPECT_EQ(decode_bytes_needed(header, kind.file), kind.bytes + kind.file)
        << "color " << kind.spec.color << " depth " << kind.spec.depth << " interlaced " << kind.spec.interlaced;
  }
}

// ---- Files --------------------------------------------------------------------------------

class ImageFile : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const Bytes& bytes) {
    const std::string path = testing::unique_path("image_file", name);
    EXPECT_TRUE(testing::write_bytes(path, bytes));
    return path;
  }
};

TEST_F(ImageFile, TheHeaderCheckAndTheFullOneAgree) {
  const Bytes png = rgb_png();
  const std::string good = write("good.png", png), cut = write("cut.png", testing::cut(png, png.size() / 2));
  const std::string bomb = write("bomb.jpg", jpeg_header(16384, 16384, false));
  DecodedImage image;
  std::string error;
  EXPECT_EQ(image_header_problem(good, {}), "");
  ASSERT_TRUE(load_image(good, {}, image, error)) << error;
  EXPECT_EQ(image.path, good);
  EXPECT_EQ(image.image->width, 64);
  // The header check reads no further than the header: a cut body passes it, not the full one.
  EXPECT_EQ(image_header_problem(cut, {}), "");
  EXPECT_FALSE(load_image(cut, {}, image, error));
  EXPECT_EQ(error, "cannot read image " + cut + ": truncated: its IDAT chunk at byte 33 runs past the end of the file");
  const std::string over = "cannot read image " + bomb +
                           ": 16384x16384 px is 268,435,456 pixels, more than render.max_image_pixels (16,777,216)";
  EXPECT_EQ(image_header_problem(bomb, {}), over);
  EXPECT_FALSE(load_image(bomb, {}, image, error));
  EXPECT_EQ(error, over);
}

TEST_F(ImageFile, WhatIsNoImageFileIsRefusedWithoutBlocking) {
  EXPECT_EQ(image_header_problem("/nonexistent/x.png", {}), "cannot read image /nonexistent/x.png: no such file");
  EXPECT_EQ(image_header_problem("", {}), "cannot read image: no file named");
  const std::string dir = testing::temp_dir("image_file");
  EXPECT_EQ(image_header_problem(dir, {}), "cannot read image " + dir + ": it is a directory");
  // A FIFO with no writer: opening it to read would wait for one.
  const std::string fifo = testing::unique_path("image_file", "fifo.png");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(image_header_problem(fifo, {}), "cannot read image " + fifo + ": not a regular file");
  DecodedImage image;
  std::string error;
  EXPECT_FALSE(load_image(fifo, {}, image, error));
  EXPECT_EQ(error, "cannot read image " + fifo + ": not a regular file");
  unlink(fifo.c_str());
}

// What a load returns is the file's: its path, its identity, and the pixels its bytes
// decode to; and neither a load nor a refusal leaves a descriptor open (a season of
// reloads would run out of them).
TEST_F(ImageFile, ALoadKeepsTheFilesIdentityAndPixelsAndLeavesNoDescriptorOpen) {
  const Bytes png = rgb_png(7, 5);
  const std::string path = write("seven.png", png);
  DecodedImage image;
  std::string error;
  ASSERT_TRUE(load_image(path, {}, image, error)) << error;
  EXPECT_EQ(image.identity, file_identity(path));
  ASSERT_NE(image.image, nullptr);
  EXPECT_EQ(image.image->height, 5);
  EXPECT_EQ(image.image->pixels, decoded(png).pixels);
  EXPECT_EQ(at(*image.image, 6, 4), (std::array<int, 3>{24, 20, 77}));
  // A path through a file: the system's reason.
  EXPECT_EQ(image_header_problem(path + "/x.png", {}), "cannot read image " + path + "/x.png: Not a directory");
  auto open_fds = [] {
    return std::distance(std::filesystem::directory_iterator("/proc/self/fd"), std::filesystem::directory_iterator{});
  };
  const std::string dir = testing::temp_dir("image_file");
  const std::string fifo = testing::unique_path("image_file", "fifo.png");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const auto before = open_fds();
  for (int i = 0; i < 20; ++i) {
    EXPECT_TRUE(load_image(path, {}, image, error));
    EXPECT_EQ(image_header_problem(path, {}), "");
    EXPECT_FALSE(load_image(dir, {}, image, error));
    EXPECT_NE(image_header_problem(fifo, {}), "");
  }
  EXPECT_EQ(open_fds(), before);
  unlink(fifo.c_str());
}

// stb_image takes a file's length as an int: a JPEG of INT_MAX bytes passes the header
// check (within limits that allow its decode) and one byte more is refused. Sparse files,
// so nothing is written.
TEST_F(ImageFile, AFileOfMoreThanIntMaxBytesIsRefusedAndOneOfIntMaxIsNot) {
  const ImageLimits roomy{16384, 200'000'000};  // 4 GB to decode
  for (const std::uint64_t size : {std::uint64_t{INT_MAX}, std::uint64_t{INT_MAX} + 1}) {
    const std::string path = write("big.jpg", jpeg_header(16, 16, false));
    ASSERT_EQ(truncate(path.c_str(), static_cast<off_t>(size)), 0);
    EXPECT_EQ(image_header_problem(path, roomy),
              size > INT_MAX ? "cannot read image " + path + ": the file is larger than 2 GB" : "")
        << size;
    unlink(path.c_str());
  }
}

TEST_F(ImageFile, AnyRewriteIsANewIdentityEvenWithItsOldTimeAndSize) {
  const std::string path = write("same.png", rgb_png());
  const std::optional<FileIdentity> first = file_identity(path);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(file_identity(path), first);
  // Rewritten in place, the same size, its old mtime put back (as rsync -t or touch -d
  // do): the ctime still tells, once the kernel's clock (a few ms a tick) has moved on.
  std::optional<FileIdentity> second = first;
  for (int i = 0; i < 200 && second == first; ++i) {
    ASSERT_TRUE(testing::write_bytes(path, rgb_png()));
    const timespec times[2] = {{0, UTIME_OMIT},
                               {static_cast<time_t>(first->mtime_ns / 1'000'000'000), first->mtime_ns % 1'000'000'000}};
    ASSERT_EQ(utimensat(AT_FDCWD, path.c_str(), times, 0), 0);
    second = file_identity(path);
    if (second == first) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->mtime_ns, first->mtime_ns);
  EXPECT_EQ(second->size, first->size);
  EXPECT_NE(second->ctime_ns, first->ctime_ns);
  // Replaced by rename, as editors save: another inode.
  const std::string other = write("other.png", rgb_png());
  std::filesystem::rename(other, path);
  EXPECT_NE(file_identity(path)->inode, second->inode);
  EXPECT_EQ(file_identity("/nonexistent/x.png"), std::nullopt);
}

}  // namespace
}  // namespace curtain::render
