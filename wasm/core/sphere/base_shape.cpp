#include "sphere/base_shape.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/SVD>

#include "common/error.h"
#include "mesh/predicates.h"
#include "sphere/spherical_geometry.h"

namespace sm {

Mat3 dressOrientation(const Mat4& dressPose) {
  const Mat3 m = dressPose.topLeftCorner<3, 3>();
  Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 u = svd.matrixU();
  const Mat3 v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0) u.col(2) = -u.col(2);
  return u * v.transpose();
}

InscribedCone inscribedCone(const std::vector<Vec3>& loop) {
  const int n = static_cast<int>(loop.size());
  SM_ASSERT(n >= 3, "a loop has at least three vertices");
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : loop) c += p;
  c /= n;
  Eigen::MatrixXd d(n, 3);
  Vec3 area = Vec3::Zero();  // vector area: points along the axis the loop turns around
  for (int i = 0; i < n; ++i) {
    d.row(i) = (loop[i] - c).transpose();
    area += (loop[i] - c).cross(loop[(i + 1) % n] - c);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(d, Eigen::ComputeThinV);
  Vec3 axis = svd.matrixV().col(2);
  if (axis.dot(area) < 0) axis = -axis;
  // Azimuth origin: the first vertex's direction in the plane.
  Vec3 u = (loop[0] - c) - (loop[0] - c).dot(axis) * axis;
  if (u.norm() < 1e-12 * (1 + (loop[0] - c).norm())) u = axis.unitOrthogonal();
  u.normalize();
  const Vec3 w = axis.cross(u);
  // Spacing by 3D arc length, each edge given at least a tenth of the mean: cuts through
  // triangles can leave loop edges of almost zero length, whose ends would coincide on the circle.
  std::vector<double> edge(n);
  double mean = 0;
  for (int i = 0; i < n; ++i) mean += edge[i] = (loop[(i + 1) % n] - loop[i]).norm();
  mean /= n;
  std::vector<double> cumulative(n + 1, 0.0);
  for (int i = 0; i < n; ++i) cumulative[i + 1] = cumulative[i] + std::max(edge[i], 0.1 * mean) + 1e-300;
  const double total = cumulative[n];
  InscribedCone cone;
  cone.axis = axis;
  const double radius = std::sqrt(8.0) / 3.0;
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * std::numbers::pi * (total > 0 ? cumulative[i] / total : double(i) / n);
    cone.circle.push_back((-axis / 3.0 + radius * (std::cos(phi) * u + std::sin(phi) * w)).normalized());
  }
  return cone;
}

namespace {

constexpr double kMaxBaseAspect = 4;  // aspect ratio R/(2r) above which a projected tetrahedron is replaced

bool allPositive(const SegmentSphere& s, const ProgressiveMesh& mesh) {
  for (int t = 0; t < mesh.triangleSlots(); ++t) {
    if (!mesh.isTriangleActive(t)) continue;
    const auto& tri = mesh.triangle(t);
    if (orientSphere(s.sphere[tri[0]], s.sphere[tri[1]], s.sphere[tri[2]]) <= 0) return false;
  }
  return true;
}

}  // namespace

void projectBaseShape(SegmentSphere& sphere, const ProgressiveMesh& mesh, const Skeleton& skeleton) {
  sphere.frame = dressOrientation(skeleton.dressPose(sphere.joint));
  const Mat3 toSphere = sphere.frame.transpose();
  const std::vector<int>& base = sphere.baseVertices;
  if (sphere.cap < 0) {
    if (base.size() != 4 || mesh.activeTriangles() != 4)
      throw InvariantError("root base shape is not a tetrahedron");
    Vec3 c = Vec3::Zero();
    for (int v : base) c += sphere.position[v];
    c /= 4.0;
    for (int v : base) {
      Vec3 d = sphere.position[v] - c;
      sphere.sphere[v] = d.norm() > 0 ? (toSphere * d).normalized() : Vec3::UnitZ();
    }
    // A flat or inside-out tetrahedron (its vertices are whatever decimation left) projects to
    // slivers or inverted triangles that no insertion could work in: take a regular one.
    bool wellShaped = allPositive(sphere, mesh);
    for (int t = 0; t < mesh.triangleSlots() && wellShaped; ++t) {
      if (!mesh.isTriangleActive(t)) continue;
      const auto& tri = mesh.triangle(t);
      wellShaped = aspectRatio(sphere.sphere[tri[0]], sphere.sphere[tri[1]], sphere.sphere[tri[2]]) < kMaxBaseAspect;
    }
    if (!wellShaped) {
      const double s = 1 / std::sqrt(3.0);
      const Vec3 regular[4] = {Vec3(s, s, s), Vec3(s, -s, -s), Vec3(-s, s, -s), Vec3(-s, -s, s)};
      for (int i = 0; i < 4; ++i) sphere.sphere[base[i]] = regular[i];
      if (!allPositive(sphere, mesh)) std::swap(sphere.sphere[base[0]], sphere.sphere[base[1]]);
    }
  } else {
    const int rv = sphere.representative;
    if (rv < 0 || static_cast<int>(base.size()) != static_cast<int>(sphere.parentLoop.size()) + 2 ||
        mesh.degree(rv) != static_cast<int>(sphere.parentLoop.size()))
      throw InvariantError("base shape of segment " + std::to_string(sphere.segment) +
                           " is not a pyramid on its parent loop");
    std::vector<Vec3> loop;
    for (int l : sphere.parentLoop) loop.push_back(sphere.position[l]);
    const InscribedCone cone = inscribedCone(loop);
    for (std::size_t i = 0; i < sphere.parentLoop.size(); ++i)
      sphere.sphere[sphere.parentLoop[i]] = (toSphere * cone.circle[i]).normalized();
    sphere.sphere[rv] = (toSphere * cone.axis).normalized();
    sphere.sphere[sphere.cap] = -sphere.sphere[rv];
  }
  if (!allPositive(sphere, mesh))
    throw InvariantError("projected base shape of segment " + std::to_string(sphere.segment) + " is inverted");
}

}  // namespace sm
