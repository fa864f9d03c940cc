// Distances between triangle surfaces: the exactness check of the compatible remesh (issue 6:
// the common mesh's A side against A, within 1e-5 of the bounding-box diagonal).
//
// The distance from a point to a surface is exact (the closest point of each nearby triangle,
// Ericson's region test); the triangles are bucketed in a uniform grid and searched in growing
// shells of cells until no nearer triangle can be left. The Hausdorff distance is sampled, as
// Metro does: every vertex, edge midpoint and triangle centroid of each surface against the other.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "common/math.h"

namespace sm {

/// The point of triangle (a, b, c) nearest to p. Cost: O(1).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Barycentric weights of the point of triangle (a, b, c) nearest to p's projection on its plane,
/// clamped to the triangle. Cost: O(1).
Vec3 planarBarycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// A triangle surface prepared for nearest-point queries.
class SurfaceDistance {
 public:
  SurfaceDistance(std::span<const Vec3> positions, std::span<const std::array<int, 3>> triangles);
  /// Distance from p to the surface. Cost: the triangles in the cells searched.
  double distance(const Vec3& p) const;
  /// The triangles with a point within `radius` of p, ascending, in `out`. Cost: the triangles
  /// in the cells about the ball.
  void trianglesNear(const Vec3& p, double radius, std::vector<int>& out) const;
  const std::vector<Vec3>& positions() const { return x_; }
  const std::vector<std::array<int, 3>>& triangles() const { return t_; }

 private:
  std::vector<Vec3> x_;
  std::vector<std::array<int, 3>> t_;
  Vec3 origin_ = Vec3::Zero();
  double cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<int> start_, items_;  // cell c's triangles: items_[start_[c] .. start_[c + 1])
  std::array<int, 3> cellOf(const Vec3& p) const;
};

/// The sampled symmetric Hausdorff distance between surfaces X and Y (see above).
/// Cost: O((V + F) · query) for each side.
double hausdorffDistance(std::span<const Vec3> xPositions, std::span<const std::array<int, 3>> xTriangles,
                         std::span<const Vec3> yPositions, std::span<const std::array<int, 3>> yTriangles);

}  // namespace sm
