#include "common/math.h"

#include <Eigen/SVD>

namespace sm {

Mat4 Transform::matrix() const {
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() = rotation.normalized().toRotationMatrix() * scale.asDiagonal();
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Transform Transform::fromMatrix(const Mat4& m) {
  Transform t;
  t.translation = m.topRightCorner<3, 1>();
  Mat3 a = m.topLeftCorner<3, 3>();
  Vec3 s(a.col(0).norm(), a.col(1).norm(), a.col(2).norm());
  if (a.determinant() < 0) s.x() = -s.x();
  Mat3 r = a;
  for (int c = 0; c < 3; ++c) r.col(c) /= (s[c] != 0 ? s[c] : 1.0);
  // Re-orthonormalize (the nearest rotation) so that tiny numeric shear does not leak in.
  Eigen::JacobiSVD<Mat3> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 rot = svd.matrixU() * svd.matrixV().transpose();
  if (rot.determinant() < 0) rot = -rot;
  t.rotation = Quat(rot).normalized();
  t.scale = s;
  return t;
}

Mat3 minimalRotation(const Vec3& from, const Vec3& to) {
  return Quat::FromTwoVectors(from, to).normalized().toRotationMatrix();
}

Mat3 orthonormalized(const Mat3& r) { return Quat(r).normalized().toRotationMatrix(); }

Mat3 chordRotation(std::span<const Vec3> a, std::span<const Vec3> b) {
  Mat3 h = Mat3::Zero();
  for (size_t j = 0; j < a.size(); ++j) h += b[j] * a[j].transpose();
  const Eigen::JacobiSVD<Mat3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 s = svd.singularValues();
  const Mat3& u = svd.matrixU();
  const Mat3& v = svd.matrixV();
  if (!(s[0] > 0)) return Mat3::Identity();  // pairs cancel out (e.g. b, a and b, −a)
  if (s[1] <= 1e-12 * s[0]) return minimalRotation(u.col(0), v.col(0));
  const Vec3 d(1, 1, (v * u.transpose()).determinant() < 0 ? -1 : 1);
  return orthonormalized(v * d.asDiagonal() * u.transpose());
}

}  // namespace sm
