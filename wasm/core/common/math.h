// Linear-algebra vocabulary of the core (Eigen, double precision unless noted).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sm {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Quat = Eigen::Quaterniond;
using Vec2f = Eigen::Vector2f;
using Vec3f = Eigen::Vector3f;
using Vec4f = Eigen::Vector4f;

/// A node's local transform as glTF stores it: T * R * S.
struct Transform {
  Vec3 translation = Vec3::Zero();
  Quat rotation = Quat::Identity();
  Vec3 scale = Vec3::Ones();

  Mat4 matrix() const;
  /// Decomposes an affine matrix without shear (polar decomposition of its 3x3 part; a negative
  /// determinant goes into the x scale).
  static Transform fromMatrix(const Mat4& m);
};

/// Applies an affine 4x4 matrix to a point.
inline Vec3 transformPoint(const Mat4& m, const Vec3& p) {
  return m.topLeftCorner<3, 3>() * p + m.topRightCorner<3, 1>();
}

}  // namespace sm
