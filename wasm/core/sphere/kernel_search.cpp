#include "sphere/kernel_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "mesh/predicates.h"
#include "sphere/spherical_geometry.h"

namespace sm {

namespace {
// 3D areas are floored at this share of the 1-ring mean in Eq. 5.2: a (nearly) degenerate 3D
// triangle would otherwise pull its spherical triangle, and the vertex with it, towards a point.
constexpr double kAreaFloor = 1e-2;
}  // namespace

KernelSearch::KernelSearch(const ProgressiveMesh& mesh, const std::vector<Vec3>& position,
                           std::vector<Vec3>& sphere, const KernelSearchOptions& options)
    : mesh_(mesh), position_(position), sphere_(sphere), options_(options), margin_(options.margin),
      floor_(options.margin) {}

void KernelSearch::setVertex(int v, bool placed) {
  vertex_ = v;
  corners_.clear();
  area3d_.clear();
  inverseEdges_.clear();
  double sum = 0;
  for (const int* t = mesh_.vertexTrianglesBegin(v); t != mesh_.vertexTrianglesEnd(v); ++t) {
    const auto [p, q] = mesh_.oppositeEdge(*t, v);
    const Vec3 &P = sphere_[p], &Q = sphere_[q];
    corners_.push_back({.p = p, .q = q, .edge = OrientSphereEdge(P, Q), .pDotQ = P.dot(Q), .pqChord2 = (P - Q).squaredNorm()});
    area3d_.push_back(planarArea(position_[v], position_[p], position_[q]));
    // 3D triangle (v, p, q) in a frame of its plane: columns (p − v, q − v) as 2D vectors.
    const Eigen::Matrix2d E = planarEdges(position_[v], position_[p], position_[q]);
    inverseEdges_.push_back(std::abs(E.determinant()) > 0 ? Eigen::Matrix2d(E.inverse()) : Eigen::Matrix2d::Identity());
    sum += area3d_.back();
  }
  // A 3D triangle of zero area (possible in real meshes) must not make Eq. 5.2 infinite.
  areaFloor3d_ = kAreaFloor * sum / std::max<std::size_t>(1, corners_.size()) + 1e-300;
  for (double& a : area3d_) a = std::max(a, areaFloor3d_);
  areaS_.resize(corners_.size());
  aspect_.resize(corners_.size());
  floor_ = margin_;
  if (placed && margin_ > 0) {
    const Vec3& x = sphere_[v];
    for (const Corner& c : corners_) {
      floor_ = std::min(floor_, shapeMargin(x, sphere_[c.p], sphere_[c.q]));
    }
    floor_ = std::max(floor_, 0.0);
  }
}

double KernelSearch::distortion(const Vec3& x) {
  const int n = static_cast<int>(corners_.size());
  // Each term from the corner's cached parts, combined as spherical_geometry.h combines them
  // (longestChordSquared, sphericalArea, aspectRatio): the same values.
  for (int i = 0; i < n; ++i) {
    const Corner& corner = corners_[i];
    const Vec3& p = sphere_[corner.p];
    const Vec3& q = sphere_[corner.q];
    if (corner.edge.orient(x) <= 0) return std::numeric_limits<double>::infinity();
    const double det = x.dot(corner.edge.cross());
    const double xp2 = (x - p).squaredNorm(), xq2 = (x - q).squaredNorm();
    if (floor_ > 0) {  // keep triangles away from degenerate: det >= margin · (longest chord)²
      const double l2 = std::max({xp2, xq2, corner.pqChord2});
      if (det < floor_ * l2) return std::numeric_limits<double>::infinity();
    }
    const double den = 1 + x.dot(p) + corner.pDotQ + q.dot(x);
    areaS_[i] = std::max(sphericalAreaOf(det, den), 1e-300);
    if (options_.shape == KernelSearchOptions::Shape::SphereAspect) {
      aspect_[i] = std::min(aspectRatioOfSides(std::sqrt(corner.pqChord2), std::sqrt(xq2), std::sqrt(xp2)), 1e12);
    } else {
      // The chord triangle (x, p, q) in a frame of its plane, mapped from the 3D one.
      const Eigen::Matrix2d J = planarEdges(x, p, q) * inverseEdges_[i];
      const double det = std::abs(J.determinant());
      aspect_[i] = det > 0 ? std::min(J.squaredNorm() / (2 * det), 1e12) : 1e12;
    }
  }
  return insertionDistortion(area3d_.data(), areaS_.data(), aspect_.data(), n, options_.theta1,
                             options_.theta2, 0.0, areaScale_);
}

bool KernelSearch::best(const std::vector<std::array<Vec3, 3>>& triangles, const Vec3* current, Vec3& out,
                        double& cost) {
  const int n = options_.sampleDivisions;
  cost = std::numeric_limits<double>::infinity();
  if (current) {
    cost = distortion(*current);
    out = *current;
  }
  double spacing = 0;
  for (const auto& tri : triangles) {
    spacing += arcLength(tri[0], tri[1]) + arcLength(tri[1], tri[2]) + arcLength(tri[2], tri[0]);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const int k = n - i - j;
        if (i == 0 || j == 0 || k == 0) continue;  // interior samples only: an edge is a kernel border
        const Vec3 x = (i * tri[0] + j * tri[1] + k * tri[2]).normalized();
        const double c = distortion(x);
        if (c < cost) cost = c, out = x;
      }
  }
  if (!(cost < std::numeric_limits<double>::infinity())) return false;
  // Pattern search in the tangent plane around the best point, steps halving.
  double h = spacing / (3.0 * std::max<std::size_t>(1, triangles.size()) * n);
  for (int step = 0; step < options_.refineSteps; ++step, h *= 0.5) {
    bool improved = true;
    for (int guard = 0; improved && guard < 8; ++guard) {
      improved = false;
      const Vec3 e1 = out.unitOrthogonal(), e2 = out.cross(e1);
      for (int d = 0; d < 6; ++d) {
        const double a = d * (std::numbers::pi / 3);
        const Vec3 x = (out + h * (std::cos(a) * e1 + std::sin(a) * e2)).normalized();
        const double c = distortion(x);
        if (c < cost) {
          cost = c;
          out = x;
          improved = true;
        }
      }
    }
  }
  return true;
}

}  // namespace sm
