#include "mesh/morph_distortion.h"

#include <algorithm>
#include <cmath>

#include "sphere/spherical_geometry.h"

namespace sm {

double sizeShapeDistortion(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& a2, const Vec3& b2, const Vec3& c2) {
  const Eigen::Matrix2d w = planarEdges(a, b, c), m = planarEdges(a2, b2, c2);
  const double dw = w.determinant();
  if (!(std::abs(dw) > 0)) return 1;
  const Eigen::Matrix2d t = m * w.inverse();
  const double tau = t.determinant(), frob = t.squaredNorm();
  if (!(tau > 0) || !(frob > 0)) return 1;
  const double size = std::min(tau, 1 / tau), shape = 2 * tau / frob;
  return 1 - size * std::sqrt(std::min(shape, 1.0));
}

namespace {

// The morph's normal against the blend of the end normals, n(u)·(n̂_B + (n̂_A − n̂_B)·u), as the
// cubic's coefficients f (f[0] + f[1]·u + …), with the ends' doubled areas; false if either end
// is degenerate.
struct NormalCubic {
  double f[4];
  double areaA, areaB;
};
bool normalCubic(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1, const Vec3& b2,
                 NormalCubic& out) {
  const Vec3 e1 = b1 - b0, e2 = b2 - b0, d1 = (a1 - a0) - e1, d2 = (a2 - a0) - e2;
  const Vec3 c0 = e1.cross(e2), c1 = d1.cross(e2) + e1.cross(d2), c2 = d1.cross(d2);  // n(u) = c0 + c1·u + c2·u²
  const Vec3 na = (a1 - a0).cross(a2 - a0);
  out.areaA = na.norm(), out.areaB = c0.norm();
  if (!(out.areaA > 0) || !(out.areaB > 0)) return false;
  const Vec3 nb = c0 / out.areaB, dn = na / out.areaA - nb;  // blend: nb + dn·u
  out.f[0] = c0.dot(nb), out.f[1] = c1.dot(nb) + c0.dot(dn), out.f[2] = c2.dot(nb) + c1.dot(dn), out.f[3] = c2.dot(dn);
  return true;
}

// The real roots of qa·u² + qb·u + qc (the linear one where qa is negligible), in `roots`;
// returns how many.
int quadraticRoots(double qa, double qb, double qc, double roots[2]) {
  int n = 0;
  if (std::abs(qa) <= 1e-12 * (std::abs(qb) + std::abs(qc))) {
    if (qb != 0) roots[n++] = -qc / qb;
  } else if (const double disc = qb * qb - 4 * qa * qc; disc >= 0) {
    const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
    roots[n++] = q / qa;
    if (q != 0) roots[n++] = qc / q;
  }
  return n;
}

}  // namespace

bool foldsInMorph(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1, const Vec3& b2) {
  NormalCubic cubic;
  if (!normalCubic(a0, a1, a2, b0, b1, b2, cubic)) return false;
  const double* f = cubic.f;
  auto value = [&](double u) { return f[0] + u * (f[1] + u * (f[2] + u * f[3])); };
  // The critical points: roots of f1 + 2·f2·u + 3·f3·u².
  double roots[2];
  const int n = quadraticRoots(3 * f[3], 2 * f[2], f[1], roots);
  for (int i = 0; i < n; ++i)
    if (roots[i] > 0 && roots[i] < 1 && value(roots[i]) < 0) return true;
  for (int step = 1; step < 10; ++step)  // the measured steps, whatever the rounding of the roots
    if (value(step / 10.0) < 0) return true;
  return false;
}

namespace {

double foldMargin(const NormalCubic& cubic) {
  const double* f = cubic.f;
  const double lb = cubic.areaB, d = cubic.areaA - cubic.areaB;  // the blend: lb + d·u > 0
  auto ratio = [&](double u) { return (f[0] + u * (f[1] + u * (f[2] + u * f[3]))) / (lb + d * u); };
  // The ratio's derivative has the sign of h = f'·blend − f·d, a cubic: the ratio's minima in
  // (0, 1) are where h goes from − to +. Between the roots of h' (and 0, 1), h is monotone, so
  // each such crossing is found by Newton's steps kept inside a bisection's bracket, to 1e-6 in u.
  const double h[4] = {f[1] * lb - d * f[0], 2 * f[2] * lb, 3 * f[3] * lb + f[2] * d, 2 * f[3] * d};
  auto hAt = [&](double u) { return h[0] + u * (h[1] + u * (h[2] + u * h[3])); };
  auto slopeAt = [&](double u) { return h[1] + u * (2 * h[2] + u * 3 * h[3]); };
  double cut[4] = {0, 0, 0, 1};
  int n = 1 + quadraticRoots(3 * h[3], 2 * h[2], h[1], cut + 1);  // the roots of h'
  for (int i = 1; i < n; ++i) cut[i] = std::clamp(cut[i], 0.0, 1.0);
  cut[n++] = 1;
  std::sort(cut, cut + n);
  double best = 1;
  for (int i = 0; i + 1 < n; ++i) {
    double lo = cut[i], hi = cut[i + 1];
    if (!(hAt(lo) < 0 && hAt(hi) > 0)) continue;
    double u = 0.5 * (lo + hi);
    for (int step = 0; step < 40 && hi - lo > 1e-6; ++step) {
      const double value = hAt(u), slope = slopeAt(u);
      if (value == 0) break;
      (value < 0 ? lo : hi) = u;
      const double newton = slope > 0 ? u - value / slope : NAN;
      const double next = newton > lo && newton < hi ? newton : 0.5 * (lo + hi);
      const bool converged = std::abs(next - u) <= 1e-7;
      u = next;
      if (converged) break;
    }
    best = std::min(best, ratio(u));
  }
  return best;
}

}  // namespace

double morphFoldMargin(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1, const Vec3& b2) {
  NormalCubic cubic;
  return normalCubic(a0, a1, a2, b0, b1, b2, cubic) ? foldMargin(cubic) : 1;
}

double morphFoldMargin(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1, const Vec3& b2,
                       double floor) {
  NormalCubic cubic;
  if (!normalCubic(a0, a1, a2, b0, b1, b2, cubic)) return 1;
  // g(u) = cubic − floor · blend, in the Bernstein basis on [0, 1]: no coefficient below 0, no
  // value below 0.
  const double* f = cubic.f;
  const double g0 = f[0] - floor * cubic.areaB, g1 = f[1] - floor * (cubic.areaA - cubic.areaB);
  if (g0 >= 0 && g0 + g1 / 3 >= 0 && g0 + (2 * g1 + f[2]) / 3 >= 0 && g0 + g1 + f[2] + f[3] >= 0) return floor;
  return foldMargin(cubic);
}

}  // namespace sm
