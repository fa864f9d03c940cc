// A smooth organic body as an implicit surface: the polynomial smooth union of round cones
// (capsules whose radius varies linearly along the segment) and axis-aligned ellipsoids, each
// owned by one skeleton joint. Negative inside, positive outside, close to a signed distance
// near the surface (exact for a single round cone, a first-order bound for ellipsoids).
#pragma once

#include <vector>

#include "common/math.h"

namespace sm::builtin {

/// One solid of the body. Kind RoundCone uses a, b, ra, rb; kind Ellipsoid uses a (centre) and
/// radii (half-axes along x, y, z).
struct Primitive {
  enum class Kind { RoundCone, Ellipsoid };
  Kind kind = Kind::RoundCone;
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  double ra = 0, rb = 0;
  Vec3 radii = Vec3::Ones();
  int joint = -1;       // joint that owns (and skins) this solid
  double blend = 0.02;  // smooth-union radius k with the solids before it, metres
  Vec3 boundCentre = Vec3::Zero();  // bounding sphere, set by ImplicitSurface
  double boundRadius = 0;

  static Primitive cone(const Vec3& a, const Vec3& b, double ra, double rb, int joint,
                        double blend);
  static Primitive ellipsoid(const Vec3& centre, const Vec3& radii, int joint, double blend);

  /// Signed distance (approximate for ellipsoids) from p to this solid.
  double distance(const Vec3& p) const;
  /// Axis-aligned bounds of the solid.
  void bounds(Vec3& lo, Vec3& hi) const;
};

/// Polynomial smooth minimum (Quilez): min(a, b) minus a quadratic fillet of radius k >= 0.
double smoothMin(double a, double b, double k);

class ImplicitSurface {
 public:
  explicit ImplicitSurface(std::vector<Primitive> primitives);

  /// Field value at p: the smooth union of all primitives in order. Cost O(primitives).
  double value(const Vec3& p) const;
  /// Forward-difference gradient of value (step 1e-5 m) given fp = value(p): 3 evaluations.
  Vec3 gradient(const Vec3& p, double fp) const;
  Vec3 gradient(const Vec3& p) const { return gradient(p, value(p)); }
  /// Newton steps p <- p - f grad / |grad|^2 toward the zero set (at most 3, each 4 field
  /// evaluations). If `normal` is given it receives the unit gradient at (or, after the last
  /// step, just before) the result.
  Vec3 project(const Vec3& p, Vec3* normal = nullptr) const;
  /// Bounds of the union (without blending bulge).
  void bounds(Vec3& lo, Vec3& hi) const;

  const std::vector<Primitive>& primitives() const { return primitives_; }

 private:
  std::vector<Primitive> primitives_;
};

}  // namespace sm::builtin
