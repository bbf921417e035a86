// The target sequence of `curtain calibrate`, fed raw hand positions: a target is taken
// when one hand holds still for `hold_ns` (its raw position stays within `still_radius`
// of the hold's mean), at the mean of that hold; then the next target is shown. After
// the last it fits the homography from raw to world px. No clock or socket: the caller
// passes each sample's time, so a live run and a recording calibrate alike.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "curtain/input/homography.hpp"

namespace curtain::input {

// The world box's corners inset by `inset` (0.1: 10 %), in the order a technician walks
// them: top left, top right, bottom right, bottom left (for 640 × 480: (64, 48),
// (576, 48), (576, 432), (64, 432)). With `per_side` 3, a 3 × 3 grid, row by row, for a
// least-squares fit.
std::vector<PlanePoint> calibration_targets(double world_width, double world_height, int per_side = 2,
                                            double inset = 0.1);

struct CalibratorSettings {
  // How long a hand must hold still, ns. Default 1 s.
  std::int64_t hold_ns = 1'000'000'000;
  // How far from its hold's mean a still hand may wander, in the bridge's raw units
  // (the calibrate command converts px through the mapping's ranges). Must be > 0.
  double still_radius = 0.01;
  // A hold nearer than this to a point already taken is the hand still resting on the
  // last target, not the next one; in raw units. Default 3 × still_radius when 0.
  double min_separation = 0.0;
};

class Calibrator {
 public:
  Calibrator(std::vector<PlanePoint> targets, const CalibratorSettings& settings);

  // One raw sample of the hand `source`. True when it completed the current target.
  bool observe(std::string_view source, double x, double y, std::int64_t time_ns);

  bool done() const { return pairs_.size() == targets_.size(); }
  std::size_t taken() const { return pairs_.size(); }
  const std::vector<PlanePoint>& targets() const { return targets_; }
  // The target being held for; the last one once done().
  std::size_t current() const { return done() ? targets_.size() - 1 : pairs_.size(); }
  // How far the best hold is, 0..1, as of its last sample (for the progress ring).
  double progress() const;
  // The raw points taken so far, each with its target.
  const std::vector<PointPair>& pairs() const { return pairs_; }
  // The fit once done(); nullopt before, when the points give no unique map, or, for four
  // points, when three of them lie within `still_radius` of one line.
  std::optional<HomographyFit> fit() const;

 private:
  struct Hold {
    std::string source;
    std::int64_t start_ns = 0, last_ns = 0;
    double sum_x = 0.0, sum_y = 0.0;
    std::int64_t count = 0;
    double mean_x() const { return sum_x / static_cast<double>(count); }
    double mean_y() const { return sum_y / static_cast<double>(count); }
  };
  static constexpr std::size_t kMaxHolds = 64;  // hands followed at once; more are ignored
  bool far_from_taken(double x, double y) const;

  std::vector<PlanePoint> targets_;
  CalibratorSettings settings_;
  std::vector<Hold> holds_;
  std::vector<PointPair> pairs_;
};

}  // namespace curtain::input
