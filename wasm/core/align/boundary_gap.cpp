#include "align/boundary_gap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sphere/spherical_geometry.h"

namespace sm {
namespace {

double distanceToPolyline(const Vec3& p, std::span<const Vec3> loop) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) best = std::min(best, arcToSegment(p, loop[i], loop[(i + 1) % n]));
  return best;
}

int nearestVertex(const Vec3& p, std::span<const Vec3> loop) {
  int best = 0;
  for (std::size_t i = 1; i < loop.size(); ++i)
    if ((loop[i] - p).squaredNorm() < (loop[best] - p).squaredNorm()) best = static_cast<int>(i);
  return best;
}

}  // namespace

double arcToSegment(const Vec3& p, const Vec3& u, const Vec3& v) {
  const Vec3 n = u.cross(v);
  const double len = n.norm();
  if (len > 1e-300) {
    const Vec3 m = n / len;
    const Vec3 q = p - p.dot(m) * m;  // p's foot on the great circle through u and v
    if (u.cross(q).dot(m) >= 0 && q.cross(v).dot(m) >= 0 && q.squaredNorm() > 0)
      return std::asin(std::min(1.0, std::abs(p.dot(m))));
  }
  return std::min(arcLength(p, u), arcLength(p, v));
}

BoundaryGap boundaryGap(std::span<const Vec3> a, std::span<const Vec3> b) {
  BoundaryGap out;
  if (a.empty() || b.empty()) return {std::numeric_limits<double>::infinity(), false};
  for (const Vec3& p : a) out.gap = std::max(out.gap, distanceToPolyline(p, b));
  for (const Vec3& p : b) out.gap = std::max(out.gap, distanceToPolyline(p, a));
  if (a.size() != b.size()) return {out.gap, false};
  const int n = static_cast<int>(a.size());
  const int shift = nearestVertex(a[0], b);
  for (int i = 0; i < n; ++i)
    if (nearestVertex(a[i], b) != (shift + i) % n) out.sameOrder = false;
  return out;
}

}  // namespace sm
