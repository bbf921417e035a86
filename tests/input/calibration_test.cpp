// The homography behind mapping.<dialect>.transform, its fit, the calibrator's target
// sequence, and the tracker mapping through a transform.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <utility>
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

// Singular matrices with no zero entry, by dependent rows and by dependent columns, at
// any scale, are refused; a dense one just off singular is not: every entry counts in
// the determinant.
TEST(Homography, DenseSingularTransformsAreRefusedAndANearlySingularOneIsNot) {
  const std::vector<std::vector<double>> singular = {
      {1, 2, 3, 4, 5, 6, 7, 8, 9},
      {2, 3, 5, 7, 11, 13, 9, 14, 18},  // row 3 = row 1 + row 2
      {1, 2, 3, 4, 5, 9, 7, 11, 18},    // column 3 = column 1 + column 2
      {3, 1, 4, 1, 5, 9, 4, 6, 13},     // row 3 = row 1 + row 2
      {1e6, 2e6, 3e6, 4e6, 5e6, 6e6, 7e6, 8e6, 9e6},
      {1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3, 7e-3, 8e-3, 9e-3},
  };
  for (const auto& m : singular) {
    EXPECT_NE(transform_problem(m).find("not invertible"), std::string::npos) << m[0] << ", " << m[1] << ", " << m[2];
  }
  EXPECT_EQ(transform_problem({1, 2, 3, 4, 5, 6, 7, 8, 9.001}), "") << "determinant -0.003";
  EXPECT_EQ(transform_problem({2, 3, 5, 7, 11, 13, 9, 14, 18.5}), "") << "determinant 0.5";
  EXPECT_EQ(transform_problem({0, 1, 0, 1, 0, 0, 0, 0, 1}), "") << "a swap of x and y: determinant -1";
}

// Whether a map is invertible does not depend on the raw units or the matrix's scale:
// 200 raw units a pixel beside a shift of half the screen is a map, and so is its fit
// from four exact pairs spread over ±100,000 raw units; squashed onto a line at that
// scale, it is not.
TEST(Homography, InvertibilityDoesNotDependOnTheRawUnits) {
  EXPECT_EQ(transform_problem({0.005, 0, 320, 0, 0.005, 240, 0, 0, 1}), "");
  EXPECT_EQ(transform_problem({1e-9, 0, 320, 0, 1e-9, 240, 0, 0, 1}), "");
  EXPECT_EQ(transform_problem({5e3, 0, 3.2e6, 0, 5e3, 2.4e6, 0, 0, 1e4}), "") << "the first map times 10,000";
  EXPECT_EQ(transform_problem({1, 0, 1e4, 0, 1, 1e4, 0, 0, 1}), "") << "a shift of 10,000 px";
  EXPECT_NE(transform_problem({0.005, 0.01, 320, 0.0025, 0.005, 240, 0, 0, 1}).find("not invertible"),
            std::string::npos)
      << "the raw y column is twice the x column";
  const Homography truth{0.005, 0, 320, 0, 0.005, 240, 0, 0, 1};
  std::vector<PointPair> pairs;
  for (const auto& [x, y] : {std::pair{-1e5, -1e5}, std::pair{1e5, -1e5}, std::pair{1e5, 1e5}, std::pair{-1e5, 1e5}}) {
    const std::optional<PlanePoint> to = apply(truth, x, y);
    ASSERT_TRUE(to.has_value());
    pairs.push_back(PointPair{{x, y}, *to});
  }
  const std::optional<HomographyFit> fit = fit_homography(pairs);
  ASSERT_TRUE(fit.has_value()) << "four exact pairs over 200,000 raw units";
  const std::optional<PlanePoint> centre = apply(fit->h, 0.0, 0.0);
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->x, 320.0, 1e-6);
  EXPECT_NEAR(centre->y, 240.0, 1e-6);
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

// Three of four points on one line: no invertible map takes them onto four points in
// general position (a homography keeps lines straight), so there is no fit, whichever side
// of the pairs is degenerate and wherever on the line the odd one lies.
TEST(Homography, ThreeOfFourCollinearPointsGiveNoFit) {
  const std::vector<PlanePoint> square{{64, 48}, {576, 48}, {576, 432}, {64, 432}};
  const std::vector<std::vector<PlanePoint>> degenerate{
      {{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}, {0.0, 1.0}},   // three on y = 0
      {{0.0, 0.0}, {1.0, 1.0}, {0.3, 0.7}, {2.0, 2.0}},   // three on y = x, the odd one second
      {{-1.0, 0.5}, {0.0, 0.9}, {1.0, 0.5}, {0.0, 0.1}},  // a kite: only the diagonals' ends
      {{0.2, 0.2}, {0.8, 0.2}, {0.5, 0.2}, {0.5, 0.9}},   // the middle one taken between two corners
  };
  for (std::size_t k = 0; k < degenerate.size(); ++k) {
    const auto& raw = degenerate[k];
    const bool three_on_a_line = k != 2;
    std::vector<PointPair> forward, backward;
    for (std::size_t i = 0; i < 4; ++i) {
      forward.push_back({raw[i], square[i]});
      backward.push_back({square[i], raw[i]});
    }
    if (three_on_a_line) {
      EXPECT_FALSE(fit_homography(forward)) << "raw set " << k;
      EXPECT_FALSE(fit_homography(backward)) << "target set " << k;
    } else {
      // The control: four points in general position do fit, exactly.
      const auto fit = fit_homography(forward);
      ASSERT_TRUE(fit) << "raw set " << k;
      EXPECT_LT(fit->max_px, 1e-6);
    }
  }
}

// Raw points whose quadrilateral folds where the targets' does not (the second point
// just inside the line through its neighbours): the four fit exactly, but only through
// infinity, and the middle of the raw points maps far outside the picture. With the point
// on the other side of that line the quadrilateral is convex and the map is kept.
TEST(Homography, PointsOnBothSidesOfTheMapsHorizonGiveNoFit) {
  const std::vector<PlanePoint> square{{64, 48}, {576, 48}, {576, 432}, {64, 432}};
  auto pairs = [&](double bulge) {
    return std::vector<PointPair>{
        {{0.0, 0.0}, square[0]}, {{1.0, bulge}, square[1]}, {{2.0, 0.0}, square[2]}, {{0.0, 1.0}, square[3]}};
  };
  for (const double folded : {1e-4, 1e-2, 0.1, 0.3}) EXPECT_FALSE(fit_homography(pairs(folded))) << folded;
  for (const double convex : {-0.1, -0.3}) {
    const auto fit = fit_homography(pairs(convex));
    ASSERT_TRUE(fit) << convex;
    EXPECT_LT(fit->max_px, 1e-6);
    // Between the raw points, the picture between the targets.
    const auto middle = apply(fit->h, 0.5, 0.3);
    ASSERT_TRUE(middle);
    EXPECT_GT(middle->x, 64.0);
    EXPECT_LT(middle->x, 576.0);
    EXPECT_GT(middle->y, 48.0);
    EXPECT_LT(middle->y, 432.0);
  }
}

// Only a mix of sides is refused: raw points that all lie beyond the horizon, as seen
// from the raw origin (w < 0 for every one, some nearer it than w = -1, some farther),
// fit like any others.
TEST(Homography, PointsAllOnTheFarSideOfTheHorizonStillFit) {
  const Homography truth{1, 0, 0, 0, 1, 0, -0.2, 0, 1};  // w = 1 - x / 5: 0 at x = 5
  std::vector<PointPair> pairs;
  for (const PlanePoint raw :
       {PlanePoint{7.5, 0}, PlanePoint{12.5, 0}, PlanePoint{7.5, 5}, PlanePoint{12.5, 5}, PlanePoint{10, 2.5}}) {
    const auto target = apply(truth, raw.x, raw.y);
    ASSERT_TRUE(target);
    pairs.push_back({raw, *target});
  }
  const auto fit = fit_homography(pairs);
  ASSERT_TRUE(fit);
  EXPECT_LT(fit->max_px, 1e-6);
  EXPECT_LT(fit->rms_px, 1e-6);
  const auto between = apply(fit->h, 9.0, 1.0);
  const auto expected = apply(truth, 9.0, 1.0);
  ASSERT_TRUE(between);
  EXPECT_NEAR(between->x, expected->x, 1e-6);
  EXPECT_NEAR(between->y, expected->y, 1e-6);
}

// The errors a fit reports are those of the map it returns, pair by pair: max_px the
// largest distance of a mapped raw point from its target, rms_px their root mean square.
// One pair of nine is off by 30 px, so the worst is well above the mean.
TEST(Homography, TheReportedErrorsAreTheMapsWorstAndRmsResidual) {
  const Homography inverse_truth = testing::inverse(kTrueTransform);
  std::vector<PointPair> pairs;
  for (const PlanePoint& t : calibration_targets(640, 480, 3)) pairs.push_back({*apply(inverse_truth, t.x, t.y), t});
  pairs[5].to.x += 30.0;
  const auto fit = fit_homography(pairs);
  ASSERT_TRUE(fit);
  double worst = 0.0, squares = 0.0;
  std::size_t worst_at = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto mapped = apply(fit->h, pairs[i].from.x, pairs[i].from.y);
    ASSERT_TRUE(mapped);
    const double e = distance(*mapped, pairs[i].to);
    squares += e * e;
    if (e > worst) worst = e, worst_at = i;
  }
  EXPECT_EQ(worst_at, 5u) << "the pair that was moved";
  EXPECT_NEAR(fit->max_px, worst, 1e-9);
  EXPECT_NEAR(fit->rms_px, std::sqrt(squares / 9.0), 1e-9);
  EXPECT_GT(fit->max_px, 1.5 * fit->rms_px);
  EXPECT_GT(fit->max_px, 10.0);
  EXPECT_LT(fit->max_px, 30.0) << "least squares shares the 30 px among the pairs";
}

TEST(CalibrationTargets, AreTheCornersInsetByTenPercentInWalkingOrder) {
  const auto t = calibration_targets(640, 480);
  ASSERT_EQ(t.size(), 4u);
  const PlanePoint expected[4] = {{64, 48}, {576, 48}, {576, 432}, {64, 432}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(t[i].x, expected[i].x);
    EXPECT_DOUBLE_EQ(t[i].y, expected[i].y);
  }
}

// --points 9: a 3 x 3 grid over the same inset box, row by row from the top left, so a
// technician walks each row left to right.
TEST(CalibrationTargets, NinePointsAreAThreeByThreeGridRowByRow) {
  const auto t = calibration_targets(640, 480, 3);
  ASSERT_EQ(t.size(), 9u);
  const double xs[3] = {64, 320, 576}, ys[3] = {48, 240, 432};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_DOUBLE_EQ(t[static_cast<std::size_t>(r * 3 + c)].x, xs[c]) << r << "," << c;
      EXPECT_DOUBLE_EQ(t[static_cast<std::size_t>(r * 3 + c)].y, ys[r]) << r << "," << c;
    }
  }
  const auto wide = calibration_targets(800, 400, 3, 0.25);
  EXPECT_DOUBLE_EQ(wide[4].x, 400.0);
  EXPECT_DOUBLE_EQ(wide[4].y, 200.0);
  EXPECT_DOUBLE_EQ(wide[8].x, 600.0);
  EXPECT_DOUBLE_EQ(wide[8].y, 300.0);
}

// One hand holding still at each raw point in turn, at 30 frames a second, until the
// calibrator takes it (or 100 s pass).
void hold_at_each(Calibrator& c, const std::vector<PlanePoint>& raw) {
  std::int64_t t = 0;
  for (const PlanePoint& p : raw) {
    for (const std::size_t before = c.taken(); c.taken() == before && t < 100'000'000'000; t += 33'000'000) {
      c.observe("hand", p.x, p.y, t);
    }
  }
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

// The calibrator follows at most kMaxHolds (64) hands at once: the 64th is followed and
// can take a target, a 65th is ignored however still it holds, until a taken target
// clears the holds and every hand starts afresh.
TEST(Calibrator, FollowsSixtyFourHandsAndIgnoresAnotherUntilATargetIsTaken) {
  Calibrator c(calibration_targets(640, 480), CalibratorSettings{1'000'000'000, 0.02, 0.0});
  for (std::size_t k = 0; k < 64; ++k) EXPECT_FALSE(c.observe("h" + std::to_string(k), 0.9, 0.9, 0));
  std::int64_t t = 0;
  for (; t <= 1'500'000'000; t += 33'000'000) EXPECT_FALSE(c.observe("late", 0.5, 0.5, t));
  EXPECT_EQ(c.taken(), 0u);
  EXPECT_DOUBLE_EQ(c.progress(), 0.0) << "the 65th hand's hold is not followed";
  EXPECT_TRUE(c.observe("h63", 0.9, 0.9, t)) << "the 64th hand, still since 0, is followed";
  EXPECT_EQ(c.taken(), 1u);
  EXPECT_NEAR(c.pairs()[0].from.x, 0.9, 1e-9);
  const std::int64_t start = t;
  bool taken = false;
  for (; !taken && t < start + 2'000'000'000; t += 33'000'000) taken = c.observe("late", 0.5, 0.5, t);
  EXPECT_TRUE(taken) << "with the holds cleared, the late hand is followed";
  EXPECT_EQ(c.taken(), 2u);
}

// A second hand that has been still somewhere else for almost the whole hold when the
// first takes a target starts again from that moment: the next target takes a full hold
// of its own, not the rest of the one it was in.
TEST(Calibrator, AHandAlreadyStillWhenATargetIsTakenHoldsAFullHoldForTheNext) {
  constexpr std::int64_t kFrame = 10'000'000;
  Calibrator c(calibration_targets(640, 480), CalibratorSettings{1'000'000'000, 0.02, 0.0});
  std::int64_t t = 0, taken_at = -1;
  for (; c.taken() < 1; t += kFrame) {
    if (c.observe("a", 0.1, 0.1, t)) taken_at = t;
    if (t >= 100'000'000) c.observe("b", 0.9, 0.1, t);  // still since 0.1 s
  }
  ASSERT_EQ(taken_at, 1'000'000'000);
  EXPECT_NEAR(c.pairs()[0].from.x, 0.1, 1e-12) << "the first hand's";
  EXPECT_EQ(c.progress(), 0.0) << "every hold starts again";
  std::int64_t second_at = -1;
  for (; second_at < 0 && t < 5'000'000'000; t += kFrame) {
    if (c.observe("b", 0.9, 0.1, t)) second_at = t;
  }
  EXPECT_EQ(c.taken(), 2u);
  EXPECT_GE(second_at - taken_at, 1'000'000'000) << "b was 0.9 s into its hold when a took the first target";
  EXPECT_LE(second_at - taken_at, 1'000'000'000 + 2 * kFrame);
  EXPECT_NEAR(c.pairs()[1].from.x, 0.9, 1e-12);
}

// Four holds of which three are within the still radius of one line: the points fit
// exactly whatever they are, so the calibrator refuses a map that jitter would decide.
// The same three a little further from the line (still far inside the picture) fit.
TEST(Calibrator, FourPointsWithThreeWithinTheStillRadiusOfALineGiveNoFit) {
  auto calibrate = [](double off_line, bool middle_first = false) {
    Calibrator c(calibration_targets(640, 480), CalibratorSettings{1'000'000'000, 0.02, 0.0});
    const std::vector<PlanePoint> raw =
        middle_first ? std::vector<PlanePoint>{{1.0, -off_line}, {2.0, 0.0}, {1.0, 1.0}, {0.0, 0.0}}
                     : std::vector<PlanePoint>{{0.0, 0.0}, {1.0, -off_line}, {2.0, 0.0}, {0.0, 1.0}};
    hold_at_each(c, raw);
    EXPECT_TRUE(c.done()) << off_line;
    return c.fit();
  };
  EXPECT_FALSE(calibrate(0.0));
  EXPECT_FALSE(calibrate(0.005));
  EXPECT_FALSE(calibrate(0.019));
  const auto fit = calibrate(0.05);
  ASSERT_TRUE(fit);
  EXPECT_LT(fit->max_px, 1e-6);
  // The same with the point between the two others taken first (the line's ends then come
  // second and last), 0.015 from their line.
  EXPECT_FALSE(calibrate(0.015, true));
  EXPECT_TRUE(calibrate(0.05, true));
  // What fit_homography alone would take: exact, and so no check of its own.
  EXPECT_TRUE(fit_homography(
      {{{0.0, 0.0}, {64, 48}}, {{1.0, -0.005}, {576, 48}}, {{2.0, 0.0}, {576, 432}}, {{0.0, 1.0}, {64, 432}}}));
}

// Whichever three of the four holds lie within the still radius of a line (here 0.01
// from it), first three, last three or any other, the four give no fit, though an exact
// map through them exists.
TEST(Calibrator, AnyThreeOfFourHoldsNearALineGiveNoFit) {
  const std::vector<PlanePoint> quad = {{0.0, 0.0}, {1.0, -0.01}, {2.0, 0.0}, {0.0, 1.0}};
  const auto targets = calibration_targets(640, 480);
  for (std::size_t shift = 0; shift < 4; ++shift) {
    SCOPED_TRACE(shift);
    std::vector<PlanePoint> raw = quad;
    std::rotate(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(shift), raw.end());
    std::vector<PointPair> pairs;
    for (std::size_t k = 0; k < 4; ++k) pairs.push_back({raw[k], targets[k]});
    ASSERT_TRUE(fit_homography(pairs)) << "an exact map exists";
    Calibrator c(targets, CalibratorSettings{1'000'000'000, 0.02, 0.0});
    hold_at_each(c, raw);
    ASSERT_TRUE(c.done());
    EXPECT_FALSE(c.fit());
  }
}

// Three holds near one line are judged by the height of their triangle over its longest
// side: the middle one's distance from the line through the two ends. In a bridge's
// normalised units (TUIO's 0..1, not at the origin), with the ends 0.6 apart and a still
// radius of 0.02, the middle one 0.015 from that line gives no fit and 0.025 gives one,
// whichever two of the three holds (first and second, second and third, first and third)
// are the ends, in either walking direction.
TEST(Calibrator, ThreeHoldsAreNearALineByTheirDistanceFromTheLineThroughTheEnds) {
  const auto targets = calibration_targets(640, 480);
  auto fit_of = [&](const std::vector<PlanePoint>& raw) {
    Calibrator c(targets, CalibratorSettings{1'000'000'000, 0.02, 0.0});
    hold_at_each(c, raw);
    EXPECT_TRUE(c.done());
    return c.fit();
  };
  for (const double off_line : {0.015, 0.025}) {
    // The ends, the middle one off their line, and a fourth far from it, in walking order.
    const std::vector<PlanePoint> quad = {{0.2, 0.6}, {0.5, 0.6 + off_line}, {0.8, 0.6}, {0.5, 0.2}};
    for (const bool reversed : {false, true}) {
      for (std::size_t shift = 0; shift < 4; ++shift) {
        SCOPED_TRACE(::testing::Message() << off_line << (reversed ? " reversed" : "") << " shift " << shift);
        std::vector<PlanePoint> raw = quad;
        if (reversed) std::reverse(raw.begin(), raw.end());
        std::rotate(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(shift), raw.end());
        std::vector<PointPair> pairs;
        for (std::size_t k = 0; k < 4; ++k) pairs.push_back({raw[k], targets[k]});
        ASSERT_TRUE(fit_homography(pairs)) << "an exact map exists";
        EXPECT_EQ(fit_of(raw).has_value(), off_line > 0.02);
      }
    }
  }
}

// --points 9 with the real still hand's jitter: nine holds, each on its grid target in
// order, and a least-squares fit that reproduces the true transform over the image and
// reports a residual the jitter leaves.
TEST(Calibrator, NineTargetsWithRealJitterFitByLeastSquares) {
  const auto jitter =
      still_hand_jitter(std::string(CURTAIN_SOURCE_DIR) + "/tests/data/sessions/reenter.kinectv2osc.pcap");
  const auto targets = calibration_targets(640, 480, 3);
  const auto stream = testing::calibration_stream(jitter, kTrueTransform, targets);
  Calibrator c(targets, CalibratorSettings{1'000'000'000, 0.02, 0.0});
  for (const auto& s : stream) c.observe("hand", s.x, s.y, s.time_ns);
  ASSERT_TRUE(c.done());
  ASSERT_EQ(c.pairs().size(), 9u);
  const Homography to_raw = testing::inverse(kTrueTransform);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(c.pairs()[i].to.x, targets[i].x);
    EXPECT_EQ(c.pairs()[i].to.y, targets[i].y);
    EXPECT_LT(distance(c.pairs()[i].from, *apply(to_raw, targets[i].x, targets[i].y)), 0.02) << i;
  }
  const auto fit = c.fit();
  ASSERT_TRUE(fit);
  EXPECT_GT(fit->rms_px, 0.0);
  EXPECT_GE(fit->max_px, fit->rms_px);
  EXPECT_LT(fit->max_px, 5.0);
  EXPECT_LT(worst_gap_over_image(fit->h, kTrueTransform), 5.0);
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
