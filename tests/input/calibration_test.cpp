// The homography behind mapping.<dialect>.transform, its fit, the calibrator's target
// sequence, and the tracker mapping through a transform.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "curtain/input/calibrator.hpp"
#include "curtain/input/homography.hpp"
#include "curtain/input/osc_decoder.hpp"
#include "curtain/pcap/pcap_file.hpp"
#include "tests/input/calibration_streams.hpp"

namespace curtain::input {
namespace {

using testing::kTrueTransform;
using testing::still_hand_jitter;

double distance(const PlanePoint& a, const PlanePoint& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The largest gap between two maps over a grid across the whole 640 x 480 image, px.
double worst_gap_over_image(const Homography& fitted, const Homography& truth) {
  const Homography inverse_truth = testing::inverse(truth);
  double worst = 0.0;
  for (double wy = 0.0; wy <= 480.0; wy += 20.0) {
    for (double wx = 0.0; wx <= 640.0; wx += 20.0) {
      const auto raw = apply(inverse_truth, wx, wy);
      EXPECT_TRUE(raw);
      const auto mapped = apply(fitted, raw->x, raw->y);
      EXPECT_TRUE(mapped);
      worst = std::max(worst, distance(*mapped, PlanePoint{wx, wy}));
    }
  }
  return worst;
}

TEST(Homography, AppliesARowMajorMatrixWithItsPerspectiveDivide) {
  const Homography h{2, 0, 10, 0, 3, 20, 0.5, 0, 1};
  const auto p = apply(h, 2.0, 4.0);
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->x, (2 * 2 + 10) / 2.0);
  EXPECT_DOUBLE_EQ(p->y, (3 * 4 + 20) / 2.0);
  EXPECT_FALSE(apply(h, -2.0, 0.0)) << "on the horizon line the map has no image";
}

TEST(Homography, TransformProblemsNameWhatIsWrong) {
  EXPECT_EQ(transform_problem({1, 0, 0, 0, 1, 0, 0, 0, 1}), "");
  EXPECT_EQ(transform_problem({1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4}), "") << "a small scale is still invertible";
  EXPECT_NE(transform_problem({1, 0, 0}).find("nine numbers"), std::string::npos);
  EXPECT_NE(transform_problem({1, 2, 3, 2, 4, 6, 0, 0, 1}).find("not invertible"), std::string::npos);
  EXPECT_NE(transform_problem({1, 0, 0, 0, 1, 0, 0, 0, NAN}).find("finite"), std::string::npos);
  EXPECT_NE(transform_problem({0, 0, 0, 0, 0, 0, 0, 0, 0}).find("not invertible"), std::string::npos);
}

TEST(Homography, FourPairsGiveTheExactMap) {
  const Homography truth = kTrueTransform;
  const Homography inverse_truth = testing::inverse(truth);
  std::vector<PointPair> pairs;
  for (const PlanePoint& t : calibration_targets(640, 480)) pairs.push_back({*apply(inverse_truth, t.x, t.y), t});
  const auto fit = fit_homography(pairs);
  ASSERT_TRUE(fit);
  EXPECT_LT(fit->rms_px, 1e-6);
  EXPECT_LT(worst_gap_over_image(fit->h, truth), 1e-6);
  EXPECT_DOUBLE_EQ(fit->h[8], 1.0);
}

TEST(Homography, NoisyPairsFitByLeastSquares) {
  const Homography truth = kTrueTransform;
  const Homography inverse_truth = testing::inverse(truth);
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 0.003);  // 3 mm of Kinect jitter
  std::vector<PointPair> pairs;
  for (const PlanePoint& t : calibration_targets(640, 480, 3)) {
    PlanePoint raw = *apply(inverse_truth, t.x, t.y);
    raw.x += noise(random);
    raw.y += noise(random);
    pairs.push_back({raw, t});
  }
  const auto fit = fit_homography(pairs);
  ASSERT_TRUE(fit);
  EXPECT_GT(fit->rms_px, 0.0) << "nine noisy points cannot all fit";
  EXPECT_LT(fit->rms_px, 3.0);
  EXPECT_LT(worst_gap_over_image(fit->h, truth), 4.0);
}

TEST(Homography, TooFewOrCollinearPointsGiveNoFit) {
  EXPECT_FALSE(fit_homography({{{0, 0}, {0, 0}}, {{1, 0}, {10, 0}}, {{0, 1}, {0, 10}}}));
  EXPECT_FALSE(fit_homography({{{0, 0}, {0, 0}}, {{1, 0}, {10, 0}}, {{2, 0}, {20, 0}}, {{3, 0}, {30, 0}}}));
  EXPECT_FALSE(fit_homography({{{1, 1}, {0, 0}}, {{1, 1}, {10, 0}}, {{1, 1}, {0, 10}}, {{1, 1}, {10, 10}}}));
}

TEST(CalibrationTargets, AreTheCornersInsetByTenPercentInWalkingOrder) {
  const auto t = calibration_targets(640, 480);
  ASSERT_EQ(t.size(), 4u);
  const PlanePoint expected[4] = {{64, 48}, {576, 48}, {576, 432}, {64, 432}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(t[i].x, expected[i].x);
    EXPECT_DOUBLE_EQ(t[i].y, expected[i].y);
  }
  EXPECT_EQ(calibration_targets(640, 480, 3).size(), 9u);
}

TEST(Calibrator, TakesATargetOnlyAfterASecondStillAndNotTwiceAtOnePlace) {
  Calibrator c(calibration_targets(640, 480), CalibratorSettings{1'000'000'000, 0.02, 0.0});
  std::int64_t t = 0;
  for (; t < 900'000'000; t += 33'000'000) EXPECT_FALSE(c.observe("a", 0.5, 0.5, t));
  EXPECT_NEAR(c.progress(), 0.87, 0.05);
  // A jump restarts the hold.
  EXPECT_FALSE(c.observe("a", 0.8, 0.5, t));
  EXPECT_LT(c.progress(), 0.01);
  bool taken = false;
  const std::int64_t start = t;
  for (; !taken && t < start + 2'000'000'000; t += 33'000'000) taken = c.observe("a", 0.8, 0.5, t);
  EXPECT_TRUE(taken);
  EXPECT_GE(t - start, 1'000'000'000);
  EXPECT_EQ(c.taken(), 1u);
  // Resting on the same spot for seconds does not take the next target.
  for (const std::int64_t end = t + 3'000'000'000; t < end; t += 33'000'000) EXPECT_FALSE(c.observe("a", 0.8, 0.5, t));
  EXPECT_EQ(c.taken(), 1u);
  EXPECT_EQ(c.current(), 1u);
}

TEST(Calibrator, AnotherHandCanTakeTheNextTarget) {
  Calibrator c(calibration_targets(640, 480), CalibratorSettings{1'000'000'000, 0.02, 0.0});
  std::int64_t t = 0;
  for (; c.taken() < 1; t += 33'000'000) c.observe("a", 0.1, 0.1, t);
  for (; c.taken() < 2; t += 33'000'000) {
    c.observe("a", 0.1, 0.1, t);  // still resting where it was
    c.observe("b", 0.9, 0.1, t);
  }
  EXPECT_NEAR(c.pairs()[1].from.x, 0.9, 1e-9);
}

// A synthetic visitor: the hand walks the four targets through the true transform's
// inverse, with the jitter of a real still hand from a shipped session added.
TEST(Calibrator, ASessionsRealJitterStillReproducesTheTrueTransformOverTheImage) {
  const auto jitter =
      still_hand_jitter(std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/reenter.kinectv2osc.pcap");
  ASSERT_GT(jitter.size(), 20u);
  double spread = 0.0;
  for (const auto& j : jitter) spread = std::max(spread, std::hypot(j.x, j.y));
  EXPECT_GT(spread, 0.0) << "a real hand is never perfectly still";
  const auto stream = testing::calibration_stream(jitter, kTrueTransform, calibration_targets(640, 480));
  Calibrator c(calibration_targets(640, 480), CalibratorSettings{1'000'000'000, 0.02, 0.0});
  for (const auto& s : stream) c.observe("hand", s.x, s.y, s.time_ns);
  ASSERT_TRUE(c.done());
  const auto fit = c.fit();
  ASSERT_TRUE(fit);
  EXPECT_LT(worst_gap_over_image(fit->h, kTrueTransform), 5.0);
}

TEST(MapToWorld, ATransformReplacesTheRangesAndMirror) {
  MappingDef m;
  m.x_min = 0, m.x_max = 1, m.y_min = 0, m.y_max = 1;
  m.mirror = true;
  const TrackerContext context;
  const auto by_ranges = map_to_world(m, context, 0.25f, 0.5f);
  ASSERT_TRUE(by_ranges);
  EXPECT_FLOAT_EQ(by_ranges->x, 640.0f - 160.0f);
  m.transform = std::vector<double>(kTrueTransform.begin(), kTrueTransform.end());
  const auto by_transform = map_to_world(m, context, 0.25f, 0.5f);
  const auto expected = apply(kTrueTransform, 0.25f, 0.5f);
  ASSERT_TRUE(by_transform && expected);
  EXPECT_FLOAT_EQ(by_transform->x, static_cast<float>(expected->x));
  EXPECT_FLOAT_EQ(by_transform->y, static_cast<float>(expected->y));
}

}  // namespace
}  // namespace curtain::input
