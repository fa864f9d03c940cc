#include "mesh/surface_distance.h"

#include <algorithm>
#include <cmath>

namespace sm {

Vec3 planarBarycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e0 = b - a, e1 = c - a, d = p - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = d.dot(e0), d21 = d.dot(e1);
  const double det = d00 * d11 - d01 * d01;
  if (!(det > 0)) return Vec3(1, 0, 0);
  const double v = (d11 * d20 - d01 * d21) / det, w = (d00 * d21 - d01 * d20) / det;
  Vec3 out(1 - v - w, v, w);
  out = out.cwiseMax(0.0);
  return out / out.sum();
}

// Ericson, Real-Time Collision Detection, §5.1.5: which Voronoi region of the triangle p is in.
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

SurfaceDistance::SurfaceDistance(std::span<const Vec3> positions, std::span<const std::array<int, 3>> triangles)
    : x_(positions.begin(), positions.end()), t_(triangles.begin(), triangles.end()) {
  if (t_.empty()) return;
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  double extent = 0;
  for (const auto& t : t_) {
    Vec3 tlo = x_[t[0]], thi = x_[t[0]];
    for (int k = 1; k < 3; ++k) tlo = tlo.cwiseMin(x_[t[k]]), thi = thi.cwiseMax(x_[t[k]]);
    lo = lo.cwiseMin(tlo), hi = hi.cwiseMax(thi);
    extent += (thi - tlo).maxCoeff();
  }
  // Cells about twice a triangle's size, and not more than about 8 per triangle.
  const Vec3 size = (hi - lo).cwiseMax(1e-12);
  cell_ = std::max(2 * extent / double(t_.size()), std::cbrt(size.prod() / (8.0 * double(t_.size()))));
  cell_ = std::max(cell_, 1e-12);
  origin_ = lo;
  for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, std::min(1024, int(std::ceil(size[k] / cell_))));
  const std::size_t cells = std::size_t(dims_[0]) * dims_[1] * dims_[2];
  start_.assign(cells + 1, 0);
  auto each = [&](const std::array<int, 3>& t, auto&& f) {
    Vec3 tlo = x_[t[0]], thi = x_[t[0]];
    for (int k = 1; k < 3; ++k) tlo = tlo.cwiseMin(x_[t[k]]), thi = thi.cwiseMax(x_[t[k]]);
    const auto a = cellOf(tlo), b = cellOf(thi);
    for (int i = a[0]; i <= b[0]; ++i)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int k = a[2]; k <= b[2]; ++k) f((std::size_t(i) * dims_[1] + j) * dims_[2] + k);
  };
  for (const auto& t : t_) each(t, [&](std::size_t c) { ++start_[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[cells]);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t f = 0; f < t_.size(); ++f) each(t_[f], [&](std::size_t c) { items_[fill[c]++] = int(f); });
}

std::array<int, 3> SurfaceDistance::cellOf(const Vec3& p) const {
  std::array<int, 3> c;
  for (int k = 0; k < 3; ++k) c[k] = std::clamp(int(std::floor((p[k] - origin_[k]) / cell_)), 0, dims_[k] - 1);
  return c;
}

double SurfaceDistance::distance(const Vec3& p) const {
  if (t_.empty()) return INFINITY;
  const auto c = cellOf(p);
  double best2 = INFINITY;
  const int most = std::max({dims_[0], dims_[1], dims_[2]});
  for (int r = 0; r <= most; ++r) {
    // The cells of shell r (Chebyshev distance r from c).
    for (int i = std::max(0, c[0] - r); i <= std::min(dims_[0] - 1, c[0] + r); ++i)
      for (int j = std::max(0, c[1] - r); j <= std::min(dims_[1] - 1, c[1] + r); ++j)
        for (int k = std::max(0, c[2] - r); k <= std::min(dims_[2] - 1, c[2] + r); ++k) {
          if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != r) continue;
          const std::size_t cell = (std::size_t(i) * dims_[1] + j) * dims_[2] + k;
          for (int q = start_[cell]; q < start_[cell + 1]; ++q) {
            const auto& t = t_[items_[q]];
            best2 = std::min(best2, (closestPointOnTriangle(p, x_[t[0]], x_[t[1]], x_[t[2]]) - p).squaredNorm());
          }
        }
    // Every cell further out is at least r cells away from p's projection onto the grid's box.
    if (std::sqrt(best2) <= r * cell_) break;
  }
  return std::sqrt(best2);
}

void SurfaceDistance::trianglesNear(const Vec3& p, double radius, std::vector<int>& out) const {
  out.clear();
  if (t_.empty()) return;
  const auto lo = cellOf(p - Vec3::Constant(radius)), hi = cellOf(p + Vec3::Constant(radius));
  for (int i = lo[0]; i <= hi[0]; ++i)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) {
        const std::size_t cell = (std::size_t(i) * dims_[1] + j) * dims_[2] + k;
        for (int q = start_[cell]; q < start_[cell + 1]; ++q) {
          const auto& t = t_[items_[q]];
          if ((closestPointOnTriangle(p, x_[t[0]], x_[t[1]], x_[t[2]]) - p).norm() <= radius) out.push_back(items_[q]);
        }
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

namespace {

double oneSided(std::span<const Vec3> x, std::span<const std::array<int, 3>> t, const SurfaceDistance& to) {
  double most = 0;
  for (const auto& [a, b, c] : t)
    for (const Vec3& p : {x[a], x[b], x[c], Vec3((x[a] + x[b]) / 2), Vec3((x[b] + x[c]) / 2), Vec3((x[c] + x[a]) / 2),
                          Vec3((x[a] + x[b] + x[c]) / 3)})
      most = std::max(most, to.distance(p));
  return most;
}

}  // namespace

double hausdorffDistance(std::span<const Vec3> xPositions, std::span<const std::array<int, 3>> xTriangles,
                         std::span<const Vec3> yPositions, std::span<const std::array<int, 3>> yTriangles) {
  const SurfaceDistance toX(xPositions, xTriangles), toY(yPositions, yTriangles);
  return std::max(oneSided(xPositions, xTriangles, toY), oneSided(yPositions, yTriangles, toX));
}

}  // namespace sm
