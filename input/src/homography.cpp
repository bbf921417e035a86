#include "curtain/input/homography.hpp"

#include <algorithm>
#include <cmath>

namespace curtain::input {

namespace {

using Matrix9 = std::array<std::array<double, 9>, 9>;

double determinant(const Homography& h) {
  return h[0] * (h[4] * h[8] - h[5] * h[7]) - h[1] * (h[3] * h[8] - h[5] * h[6]) + h[2] * (h[3] * h[7] - h[4] * h[6]);
}

Homography multiply(const Homography& a, const Homography& b) {
  Homography out{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += a[r * 3 + k] * b[k * 3 + c];
      out[r * 3 + c] = s;
    }
  }
  return out;
}

// Hartley's normalisation: the centroid to the origin and the mean distance to sqrt(2),
// so the fit's equations are conditioned alike whether the raw units are metres or mm.
struct Normalisation {
  double cx = 0.0, cy = 0.0, scale = 1.0;
  Homography matrix() const { return {scale, 0.0, -scale * cx, 0.0, scale, -scale * cy, 0.0, 0.0, 1.0}; }
  Homography inverse() const { return {1.0 / scale, 0.0, cx, 0.0, 1.0 / scale, cy, 0.0, 0.0, 1.0}; }
  PlanePoint operator()(const PlanePoint& p) const { return {scale * (p.x - cx), scale * (p.y - cy)}; }
};

template <class Get>
std::optional<Normalisation> normalisation(const std::vector<PointPair>& pairs, Get get) {
  Normalisation n;
  for (const auto& p : pairs) {
    n.cx += get(p).x;
    n.cy += get(p).y;
  }
  n.cx /= static_cast<double>(pairs.size());
  n.cy /= static_cast<double>(pairs.size());
  double mean = 0.0;
  for (const auto& p : pairs) mean += std::hypot(get(p).x - n.cx, get(p).y - n.cy);
  mean /= static_cast<double>(pairs.size());
  if (!(mean > 0.0) || !std::isfinite(mean)) return std::nullopt;  // every point the same
  n.scale = std::sqrt(2.0) / mean;
  return n;
}

// Eigenvalues (ascending) and eigenvectors (columns of `vectors`) of a symmetric 9x9
// matrix by cyclic Jacobi rotations: small, exact enough, and free of a library.
void symmetric_eigen(Matrix9 a, std::array<double, 9>& values, Matrix9& vectors) {
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) vectors[i][j] = i == j ? 1.0 : 0.0;
  }
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0.0, total = 0.0;
    for (int i = 0; i < 9; ++i) {
      for (int j = 0; j < 9; ++j) {
        total += a[i][j] * a[i][j];
        if (i != j) off += a[i][j] * a[i][j];
      }
    }
    if (off <= 1e-30 * total) break;
    for (int p = 0; p < 8; ++p) {
      for (int q = p + 1; q < 9; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 9; ++k) {
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 9; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 9; ++k) {
          const double vkp = vectors[k][p], vkq = vectors[k][q];
          vectors[k][p] = c * vkp - s * vkq;
          vectors[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  std::array<int, 9> order{};
  for (int i = 0; i < 9; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int x, int y) { return a[x][x] < a[y][y]; });
  Matrix9 sorted{};
  for (int c = 0; c < 9; ++c) {
    values[c] = a[order[c]][order[c]];
    for (int r = 0; r < 9; ++r) sorted[r][c] = vectors[r][order[c]];
  }
  vectors = sorted;
}

// |det| ≤ 1e-12 · (the largest entry)³: zero up to rounding for the matrix's own scale.
bool squashes_the_plane(const Homography& h) {
  double largest = 0.0;
  for (const double v : h) largest = std::max(largest, std::abs(v));
  return largest == 0.0 || std::abs(determinant(h)) <= 1e-12 * largest * largest * largest;
}

}  // namespace

std::optional<PlanePoint> apply(const Homography& h, double x, double y) {
  const double w = h[6] * x + h[7] * y + h[8];
  if (w == 0.0) return std::nullopt;
  const PlanePoint p{(h[0] * x + h[1] * y + h[2]) / w, (h[3] * x + h[4] * y + h[5]) / w};
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
  return p;
}

std::string transform_problem(const std::vector<double>& values) {
  if (values.size() != 9) {
    return "a transform is nine numbers (a row-major 3x3 homography), got " + std::to_string(values.size());
  }
  for (const double v : values) {
    if (!std::isfinite(v)) return "a transform's numbers must be finite";
  }
  constexpr const char* kNotInvertible = "the transform is not invertible (it maps the plane onto a line or a point)";
  Homography h{};
  std::copy(values.begin(), values.end(), h.begin());
  // The same map in other raw units, or scaled as a whole, is h · diag(a, b, c): so each
  // column is scaled to length 1, and then |det| is at most 1 (Hadamard). A map that
  // squashes the plane onto a line has a determinant that is zero up to rounding then,
  // whatever its units: 200 raw units a pixel beside a shift of 320 px is still a map.
  for (int column = 0; column < 3; ++column) {
    const double length = std::hypot(h[column], h[3 + column], h[6 + column]);
    if (!(length > 0.0 && std::isfinite(length))) return kNotInvertible;
    for (int row = 0; row < 3; ++row) h[3 * row + column] /= length;
  }
  if (std::abs(determinant(h)) <= 1e-12) return kNotInvertible;
  return "";
}

std::optional<HomographyFit> fit_homography(const std::vector<PointPair>& pairs) {
  if (pairs.size() < 4) return std::nullopt;
  const auto from_n = normalisation(pairs, [](const PointPair& p) { return p.from; });
  const auto to_n = normalisation(pairs, [](const PointPair& p) { return p.to; });
  if (!from_n || !to_n) return std::nullopt;
  // A h = 0 with two rows per pair; h is the eigenvector of AᵀA with the least eigenvalue.
  Matrix9 ata{};
  for (const auto& p : pairs) {
    const PlanePoint a = (*from_n)(p.from), b = (*to_n)(p.to);
    const std::array<double, 9> rows[2] = {{a.x, a.y, 1.0, 0.0, 0.0, 0.0, -b.x * a.x, -b.x * a.y, -b.x},
                                           {0.0, 0.0, 0.0, a.x, a.y, 1.0, -b.y * a.x, -b.y * a.y, -b.y}};
    for (const auto& row : rows) {
      for (int i = 0; i < 9; ++i) {
        for (int j = 0; j < 9; ++j) ata[i][j] += row[i] * row[j];
      }
    }
  }
  std::array<double, 9> values{};
  Matrix9 vectors{};
  symmetric_eigen(ata, values, vectors);
  // A unique map leaves one direction free (the scale); a second near-free one means the
  // points do not pin the map down (three or more on a line).
  if (!(values[1] > 1e-10 * std::max(values[8], 1e-300))) return std::nullopt;
  Homography normalised{};
  for (int i = 0; i < 9; ++i) normalised[i] = vectors[i][0];
  // Judged where the points are centred and of unit spread, so the entries' size is the
  // map's: points that do not pin a map down (three on a line) give one that squashes
  // the plane, whose columns are rounding noise beside the largest entry.
  if (squashes_the_plane(normalised)) return std::nullopt;
  Homography h = multiply(to_n->inverse(), multiply(normalised, from_n->matrix()));
  if (std::abs(h[8]) > 1e-12) {
    const double s = h[8];
    for (double& v : h) v /= s;
  }
  if (!transform_problem(std::vector<double>(h.begin(), h.end())).empty()) return std::nullopt;
  HomographyFit fit;
  fit.h = h;
  double sum = 0.0;
  bool ahead = false, behind = false;
  for (const auto& p : pairs) {
    const double w = h[6] * p.from.x + h[7] * p.from.y + h[8];
    ahead |= w > 0.0;
    behind |= w < 0.0;
    const auto mapped = apply(h, p.from.x, p.from.y);
    if (!mapped) return std::nullopt;  // a point on the horizon: no usable fit
    const double e = std::hypot(mapped->x - p.to.x, mapped->y - p.to.y);
    sum += e * e;
    fit.max_px = std::max(fit.max_px, e);
  }
  // Points on both sides of the horizon (h6 x + h7 y + h8 = 0) reach their targets only
  // through infinity: what lies between them maps outside the picture. Four raw points
  // whose quadrilateral folds where the targets' does not (three nearly on a line, the
  // fourth on the wrong side of it) fit exactly like that.
  if (ahead && behind) return std::nullopt;
  fit.rms_px = std::sqrt(sum / static_cast<double>(pairs.size()));
  return fit;
}

}  // namespace curtain::input
