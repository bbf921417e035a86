// A plane projective map (homography) from a bridge's raw (x, y) to world px, and its fit
// from point pairs: what `mapping.<dialect>.transform` holds and `curtain calibrate`
// computes. A sensor beside or above a projector sees the image as a quadrilateral; a
// homography maps any four points onto any four, which per-axis ranges cannot.
//
// Row-major 3x3: world = (h0 x + h1 y + h2, h3 x + h4 y + h5) / (h6 x + h7 y + h8).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace curtain::input {

using Homography = std::array<double, 9>;

struct PlanePoint {
  double x = 0.0, y = 0.0;
};

// (x, y) through `h`; nullopt where the point maps to infinity (on the horizon line,
// h6 x + h7 y + h8 = 0) or the result is not finite.
std::optional<PlanePoint> apply(const Homography& h, double x, double y);

// "" when `values` is a usable transform: nine finite numbers whose matrix is invertible
// (its determinant is not negligible against the size of its entries). Else the problem,
// for the config's error message.
std::string transform_problem(const std::vector<double>& values);

struct PointPair {
  PlanePoint from;  // raw, in the bridge's units
  PlanePoint to;    // world px
};

struct HomographyFit {
  Homography h{};
  double rms_px = 0.0;  // of |h(from) - to| over the pairs
  double max_px = 0.0;
};

// The homography that maps each pair's `from` onto its `to`: exact for four pairs in
// general position, least squares (direct linear transform on Hartley-normalised points)
// for more. nullopt for fewer than four pairs, points too close to collinear for a
// unique map, or a map that puts some of the `from` points behind its horizon (it takes
// them onto their targets through infinity). h8 is scaled to 1 when it is not near zero.
std::optional<HomographyFit> fit_homography(const std::vector<PointPair>& pairs);

}  // namespace curtain::input
