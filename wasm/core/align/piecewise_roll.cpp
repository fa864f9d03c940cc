#include "align/piecewise_roll.h"

#include <cmath>

#include "common/error.h"

namespace sm {

Mat3 surfaceOverSphere(const SegmentSphere& s, const Mat3& bind) {
  Vec3 c = Vec3::Zero(), p = Vec3::Zero();  // Σ w x, Σ w p
  Mat3 xp = Mat3::Zero();                   // Σ w x pᵀ
  double total = 0;
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    if (s.triangleRole[t] != SegmentSphere::TriangleRole::Own) continue;
    const auto& [i, j, k] = s.triangles[t];
    const double w = 0.5 * (s.position[j] - s.position[i]).cross(s.position[k] - s.position[i]).norm();
    const Vec3 q = s.sphere[i] + s.sphere[j] + s.sphere[k];
    if (!(w > 0) || !(q.norm() > 0)) continue;
    const Vec3 x = bind * ((s.position[i] + s.position[j] + s.position[k]) / 3), u = q.normalized();
    xp += w * x * u.transpose();
    p += w * u;
    c += w * x;
    total += w;
  }
  if (!(total > 0)) return Mat3::Zero();
  return xp - (c / total) * p.transpose();  // Σ w (x − c) pᵀ
}

Vec2 surfaceFit(const Mat3& surfaceA, const Mat3& surfaceB, const Mat3& r0, const Vec3& axis) {
  // ⟨G_A, K·R_a(φ)ᵀ⟩ with K = G_B·R0ᵀ and R_a(φ)ᵀ = cos φ (I − a aᵀ) − sin φ [a]× + a aᵀ.
  const Mat3 k = surfaceB * r0.transpose();
  const double largest = surfaceA.norm() * k.norm();
  if (!(largest > 0)) return Vec2::Zero();
  return Vec2((surfaceA.array() * (k * (Mat3::Identity() - axis * axis.transpose())).array()).sum() / largest,
              -(surfaceA.array() * (k * crossMatrix(axis)).array()).sum() / largest);
}

PiecewiseRoll piecewiseRoll(const Mat3& surfaceA, const Mat3& surfaceB, const Mat3& r0, const Vec3& axis,
                            std::span<const Vec3> childA, std::span<const Vec3> childB) {
  if (childA.size() != childB.size()) throw InputError("piece-wise roll: the two sides have different numbers of children");
  PiecewiseRoll out;
  const Vec2 fit = surfaceFit(surfaceA, surfaceB, r0, axis);
  double c = fit.x(), s = fit.y();
  if (c != 0 || s != 0) out.surfaceStrength = std::hypot(c, s), out.surfaceAngle = std::atan2(s, c);
  // The children: |a − R b|² = const − 2·|a⊥|·|b⊥|·cos(φ − φ_k), φ_k turning b⊥ onto a⊥.
  for (std::size_t j = 0; j < childA.size(); ++j) {
    const Vec3 turned = r0 * childB[j];
    const Vec3 pa = childA[j] - childA[j].dot(axis) * axis, pb = turned - turned.dot(axis) * axis;
    const double w = pa.norm() * pb.norm();
    if (!(w > 0)) continue;
    const double angle = std::atan2(pb.cross(pa).dot(axis), pb.dot(pa));
    c += w * std::cos(angle), s += w * std::sin(angle);
  }
  out.angle = (c != 0 || s != 0) ? std::atan2(s, c) : 0;
  out.rotation = Eigen::AngleAxisd(out.angle, axis).toRotationMatrix() * r0;
  return out;
}

}  // namespace sm
