#include "curtain/input/calibrator.hpp"

#include <algorithm>
#include <cmath>

namespace curtain::input {

std::vector<PlanePoint> calibration_targets(double world_width, double world_height, int per_side, double inset) {
  const double x0 = inset * world_width, x1 = (1.0 - inset) * world_width;
  const double y0 = inset * world_height, y1 = (1.0 - inset) * world_height;
  if (per_side <= 2) return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  std::vector<PlanePoint> out;
  for (int r = 0; r < per_side; ++r) {
    for (int c = 0; c < per_side; ++c) {
      out.push_back({x0 + (x1 - x0) * c / (per_side - 1), y0 + (y1 - y0) * r / (per_side - 1)});
    }
  }
  return out;
}

Calibrator::Calibrator(std::vector<PlanePoint> targets, const CalibratorSettings& settings)
    : targets_(std::move(targets)), settings_(settings) {
  if (settings_.min_separation <= 0.0) settings_.min_separation = 3.0 * settings_.still_radius;
}

bool Calibrator::far_from_taken(double x, double y) const {
  return std::all_of(pairs_.begin(), pairs_.end(), [&](const PointPair& p) {
    return std::hypot(p.from.x - x, p.from.y - y) >= settings_.min_separation;
  });
}

bool Calibrator::observe(std::string_view source, double x, double y, std::int64_t time_ns) {
  if (done() || !std::isfinite(x) || !std::isfinite(y)) return false;
  auto it = std::find_if(holds_.begin(), holds_.end(), [&](const Hold& h) { return h.source == source; });
  if (it == holds_.end()) {
    if (holds_.size() >= kMaxHolds) return false;
    holds_.push_back(Hold{std::string(source)});
    it = holds_.end() - 1;
  }
  Hold& h = *it;
  const bool moved =
      h.count == 0 || std::hypot(x - h.mean_x(), y - h.mean_y()) > settings_.still_radius || time_ns < h.last_ns;
  if (moved) h = Hold{h.source, time_ns, time_ns, 0.0, 0.0, 0};
  h.sum_x += x;
  h.sum_y += y;
  ++h.count;
  h.last_ns = time_ns;
  if (h.last_ns - h.start_ns < settings_.hold_ns) return false;
  const double mx = h.mean_x(), my = h.mean_y();
  if (!far_from_taken(mx, my)) {
    // Still resting where the last target was taken: wait for it to move on.
    h = Hold{h.source, time_ns, time_ns, x, y, 1};
    return false;
  }
  pairs_.push_back(PointPair{{mx, my}, targets_[pairs_.size()]});
  holds_.clear();  // every hand starts afresh for the next target
  return true;
}

double Calibrator::progress() const {
  double best = 0.0;
  for (const Hold& h : holds_) {
    if (h.count == 0 || !far_from_taken(h.mean_x(), h.mean_y())) continue;
    best = std::max(best, static_cast<double>(h.last_ns - h.start_ns) / static_cast<double>(settings_.hold_ns));
  }
  return std::min(best, 1.0);
}

namespace {

// Whether some three of `pairs`' raw points lie within `tolerance` of one line: the
// smallest height of a triangle of them, twice its area over its longest side.
bool three_within_of_a_line(const std::vector<PointPair>& pairs, double tolerance) {
  const std::size_t n = pairs.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        const PlanePoint &a = pairs[i].from, &b = pairs[j].from, &c = pairs[k].from;
        const double twice_area = std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
        const double longest = std::max(
            {std::hypot(b.x - a.x, b.y - a.y), std::hypot(c.x - b.x, c.y - b.y), std::hypot(a.x - c.x, a.y - c.y)});
        if (!(twice_area > tolerance * longest)) return true;
      }
    }
  }
  return false;
}

}  // namespace

std::optional<HomographyFit> Calibrator::fit() const {
  if (!done()) return std::nullopt;
  // Four points fit exactly whatever they are: three of them within a still hand's wander
  // of one line are collinear as far as the holds can tell, and the exact map through them
  // is whatever the jitter made it. (More points are fitted by least squares, whose
  // residual says how well they agree; a grid's rows are meant to be on lines.)
  if (pairs_.size() == 4 && three_within_of_a_line(pairs_, settings_.still_radius)) return std::nullopt;
  return fit_homography(pairs_);
}

}  // namespace curtain::input
