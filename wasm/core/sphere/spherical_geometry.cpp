#include "sphere/spherical_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sm {

double arcLength(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

Vec3 sphereBarycentric(const Vec3& x, const Vec3& p, const Vec3& q, const Vec3& r) {
  Vec3 w(x.dot(q.cross(r)), p.dot(x.cross(r)), p.dot(q.cross(x)));
  w = w.cwiseMax(0.0);
  const double sum = w.sum();
  return sum > 0 ? Vec3(w / sum) : Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3);
}

double sphericalArea(const Vec3& a, const Vec3& b, const Vec3& c) {
  return sphericalAreaOf(a.dot(b.cross(c)), 1 + a.dot(b) + b.dot(c) + c.dot(a));
}

double sphericalAreaOf(double det, double den) { return 2 * std::atan2(std::abs(det), den); }

double sphericalCornerAngle(const Vec3& at, const Vec3& b, const Vec3& c) {
  // Tangent directions of the two arcs at `at`: the components of b and c orthogonal to it.
  const Vec3 tb = b - b.dot(at) * at, tc = c - c.dot(at) * at;
  return std::atan2(tb.cross(tc).norm(), tb.dot(tc));
}

double planarArea(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * (b - a).cross(c - a).norm(); }

Eigen::Matrix2d planarEdges(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a;
  const double l1 = e1.norm();
  Eigen::Matrix2d E = Eigen::Matrix2d::Zero();
  if (!(l1 > 0)) return E;
  const Vec3 u = e1 / l1;
  const Vec3 n = e1.cross(e2);
  const Vec3 w = n.norm() > 0 ? Vec3(n.normalized().cross(u)) : u.unitOrthogonal();
  E << l1, e2.dot(u), 0, e2.dot(w);
  return E;
}

double longestChordSquared(const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::max({(a - b).squaredNorm(), (a - c).squaredNorm(), (b - c).squaredNorm()});
}

double shapeMargin(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double l2 = longestChordSquared(a, b, c);
  return l2 > 0 ? a.dot(b.cross(c)) / l2 : 0.0;
}

double planarCornerAngle(const Vec3& at, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - at, w = c - at;
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

double aspectRatio(const Vec3& a, const Vec3& b, const Vec3& c) {
  // R = abc / (4 area), r = area / s, so R / (2r) = abc·s / (8 area²), with 16 area² =
  // (a+b+c)(−a+b+c)(a−b+c)(a+b−c) (Heron) — written without the area to stay exact at equality.
  return aspectRatioOfSides((b - c).norm(), (c - a).norm(), (a - b).norm());
}

double aspectRatioOfSides(double x, double y, double z) {
  const double p = (y + z - x) * (z + x - y) * (x + y - z);
  if (!(p > 0)) return std::numeric_limits<double>::infinity();
  return x * y * z / p;
}

double insertionDistortion(const double* area3d, const double* areaSphere, const double* aspect,
                           int n, double theta1, double theta2, double areaFloor, double kGiven) {
  double sum3d = 0, sumS = 0;
  for (int i = 0; i < n; ++i) {
    sum3d += std::max(area3d[i], areaFloor);
    sumS += std::max(areaSphere[i], areaFloor);
  }
  const double k = kGiven > 0 ? kGiven : sum3d / sumS;
  double d = 0;
  for (int i = 0; i < n; ++i) {
    const double r = k * std::max(areaSphere[i], areaFloor) / std::max(area3d[i], areaFloor);
    const double balance = r + 1 / r;
    d += (theta1 == 1 ? balance : std::pow(balance, theta1)) *
         (theta2 == 4 ? (aspect[i] * aspect[i]) * (aspect[i] * aspect[i]) : std::pow(aspect[i], theta2));
  }
  return d;
}

double arcMeanSquaredError(const double* arcDisplacements, int n) {
  if (n == 0) return 0;
  double s = 0;
  for (int i = 0; i < n; ++i) s += arcDisplacements[i] * arcDisplacements[i];
  return s / n;
}

double angleDistortion(double sphereAngle, double angle3d) { return std::log(sphereAngle / angle3d); }

double areaDistortion(double areaSphere, double totalAreaSphere, double area3d, double totalArea3d) {
  return std::log((areaSphere / totalAreaSphere) / (area3d / totalArea3d));
}

}  // namespace sm
