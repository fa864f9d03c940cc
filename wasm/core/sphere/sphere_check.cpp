#include "sphere/sphere_check.h"

#include <algorithm>

#include <cmath>
#include <numbers>

#include "common/error.h"
#include "mesh/predicates.h"
#include "sphere/spherical_geometry.h"

namespace sm {

namespace {
template <class F>
void forTriangles(const SegmentSphere& s, const ProgressiveMesh* mesh, F&& f) {
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    if (mesh && !mesh->isTriangleActive(static_cast<int>(t))) continue;
    const auto& tri = mesh ? mesh->triangle(static_cast<int>(t)) : s.triangles[t];
    f(s.sphere[tri[0]], s.sphere[tri[1]], s.sphere[tri[2]]);
  }
}
}  // namespace

int countInverted(const SegmentSphere& sphere, const ProgressiveMesh* mesh) {
  int n = 0;
  forTriangles(sphere, mesh, [&](const Vec3& a, const Vec3& b, const Vec3& c) { n += orientSphere(a, b, c) <= 0; });
  return n;
}

double coverage(const SegmentSphere& sphere, const ProgressiveMesh* mesh) {
  double area = 0;
  forTriangles(sphere, mesh, [&](const Vec3& a, const Vec3& b, const Vec3& c) { area += sphericalArea(a, b, c); });
  return area / (4 * std::numbers::pi);
}

bool isBijective(const SegmentSphere& sphere, const ProgressiveMesh* mesh) {
  return countInverted(sphere, mesh) == 0 && std::abs(coverage(sphere, mesh) - 1) <= 1e-6;
}

double triangleThinness(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double longest = std::max({(a - b).squaredNorm(), (b - c).squaredNorm(), (c - a).squaredNorm()});
  return a.dot(b.cross(c)) / longest;
}

double thinnestTriangle(const SegmentSphere& s) {
  double q = 1;
  for (const auto& t : s.triangles) q = std::min(q, triangleThinness(s.sphere[t[0]], s.sphere[t[1]], s.sphere[t[2]]));
  return q;
}

void requireBijective(const SegmentSphere& sphere, const ProgressiveMesh* mesh, const std::string& when) {
  const int inverted = countInverted(sphere, mesh);
  const double cover = coverage(sphere, mesh);
  if (inverted > 0 || std::abs(cover - 1) > 1e-6)
    throw InvariantError("sphere of segment " + std::to_string(sphere.segment) + " not bijective " + when + ": " +
                         std::to_string(inverted) + " inverted triangles, coverage " + std::to_string(cover));
}

}  // namespace sm
