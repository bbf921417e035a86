// The GL picture of a scripted, torn curtain, compared byte for byte with a committed PNG
// (Mesa llvmpipe is deterministic), plus statistics that a broken renderer cannot pass
// even when someone regenerates the golden without looking at it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "tests/render/render_test_support.hpp"

namespace curtain::render {
namespace {

using namespace testing;

constexpr const char* kGolden = "torn_curtain_640x480";

// Draws the torn curtain in a 640 × 480 window and returns its screenshot.
std::optional<RgbImage> torn_curtain_frame() {
  auto window = open_window(test_render_def(), 640.0f, 480.0f);
  if (window == nullptr) return std::nullopt;
  const sim::ClothView view = torn_curtain_view();
  auto image = draw_and_capture(*window, view, "golden_actual");
  EXPECT_EQ(window->gl_errors(), 0u);
  return image;
}

TEST(GoldenImage, MatchesCommittedPng) {
  const auto actual = torn_curtain_frame();
  ASSERT_TRUE(actual.has_value());
  const std::string golden_file = golden_path(kGolden);

  // Regenerating: CURTAIN_UPDATE_GOLDEN=1 ctest -R golden, then look at the image.
  if (const char* update = std::getenv("CURTAIN_UPDATE_GOLDEN"); update != nullptr && *update == '1') {
    std::string error;
    ASSERT_TRUE(write_png(*actual, golden_file, error)) << error;
    GTEST_SKIP() << "wrote " << golden_file;
  }

  const auto golden = load_png(golden_file);
  ASSERT_TRUE(golden.has_value()) << "missing golden " << golden_file
                                  << " (generate it with CURTAIN_UPDATE_GOLDEN=1, then look at it)";
  ASSERT_EQ(actual->width, golden->width);
  ASSERT_EQ(actual->height, golden->height);
  const std::size_t different = count_different(*actual, *golden);
  EXPECT_EQ(different, 0u) << different << " of " << actual->width * actual->height << " pixels differ from "
                           << golden_file << "; the actual frame is " << output_path("golden_actual");
}

TEST(GoldenImage, CurtainIsWhereTheSimPutsIt) {
  const auto image = torn_curtain_frame();
  ASSERT_TRUE(image.has_value());
  ASSERT_EQ(image->width, 640);
  ASSERT_EQ(image->height, 480);

  // The cloth: 400 × 280 px of 5 px squares from x 120 and y 25; it sags a little, most below the slit. Its
  // undamaged rows and columns alone darken tens of thousands of pixels.
  const std::size_t inside = count_dark(*image, 118, 23, 523, 345);
  const std::size_t total = count_dark(*image);
  EXPECT_GT(inside, 25'000u);
  EXPECT_LT(total - inside, 100u) << "line pixels outside the curtain's region";
  // The background really is the background: the corners are white.
  for (const auto& [x, y] : {std::pair{0, 0}, {639, 0}, {0, 479}, {639, 479}}) {
    const std::uint8_t* p = pixel(*image, x, y);
    EXPECT_EQ(p[0] + p[1] + p[2], 3 * 255) << "at " << x << "," << y;
  }
  // Above the cut, left of it: an intact grid, with lines every 5 px.
  EXPECT_GT(count_dark(*image, 130, 40, 180, 100), 50u * 60u * 3u / 10u);
  // Along the cut the links are gone: a band with almost no line pixels.
  const std::size_t in_cut = count_dark(*image, static_cast<int>(kSlitX) - 3, static_cast<int>(kSlitFromY) + 10,
                                        static_cast<int>(kSlitX) + 3, static_cast<int>(kSlitToY) - 10);
  EXPECT_LT(in_cut, 60u) << "the torn band should be a gap";
}

}  // namespace
}  // namespace curtain::render
