// Linear-algebra vocabulary of the core (Eigen, double precision unless noted).
#pragma once

#include <cmath>
#include <numbers>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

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

/// An angle difference reduced to [−π, π]: the nearest multiple of 2π taken off (std::remainder).
inline double wrapSigned(double x) { return std::remainder(x, 2 * std::numbers::pi); }

/// [v]×, the matrix of the cross product with v: crossMatrix(v) · x = v × x.
inline Mat3 crossMatrix(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// The smallest rotation taking unit vector `from` onto unit vector `to` (a half turn about an
/// axis orthogonal to both when they are antipodal).
Mat3 minimalRotation(const Vec3& from, const Vec3& to);

/// The nearest proper rotation, through a unit quaternion (products of rotations drift off SO(3)).
Mat3 orthonormalized(const Mat3& r);

/// Wahba's problem (as Kabsch solves it): the proper rotation r minimizing Σ |a_j − r·b_j|², by
/// an SVD of H = Σ b aᵀ; when H has rank <= 1 (the pairs fix one direction), the minimal rotation
/// taking H's leading direction of B onto A's; the identity when H = 0. For unit vectors (Eq. 6.1's
/// first step, align/root_rotation.h) and for points about their centroids (pairing/placement.h).
/// No input checks. Cost: O(m).
Mat3 chordRotation(std::span<const Vec3> a, std::span<const Vec3> b);

}  // namespace sm
