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

}  // namespace sm
