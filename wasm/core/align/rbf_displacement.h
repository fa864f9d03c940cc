// Eq. 6.6: the displacement field of the exact alignment (reference §6.2.2): boundary vertices
// move to given points, every other vertex of the sphere follows a radial basis function
// interpolant of arc distance,
//   f(v) = Σ_k φ(arc(v, c_k) / ρ) γ_k + P(v),   P linear,
// that takes the given displacement d_k at every centre c_k exactly. φ is the compactly
// supported thin-plate-spline-like function CTPS C²_b that the reference chooses (its [28]):
//   φ(r) = 1 − 20r² + 80r³ − 45r⁴ − 16r⁵ + 60r⁴ ln r  for 0 <= r < 1,  0 beyond,
// with φ(0) = 1, decreasing, C² at the centre (the r⁴ ln r and the r³ terms) and flat at the edge
// of its support ρ: φ(1 − h) = 4h⁵ + O(h⁶).
//
// The coefficients solve the saddle system [Φ Q; Qᵀ 0] [γ; c] = [d; 0] with Φ_jk = φ(arc/ρ), Q
// the polynomial basis at the centres: 1 and the coordinates (v − c̄)·e_i along the principal
// directions e_i of the centres about their mean c̄. A direction is kept only where the centres
// spread along it (RMS at least `minSpreadRatio` of the largest spread): centres on one loop, a
// circle, are (near) coplanar, and a linear term across their plane would be fitted to the
// noise of that plane and blow up away from it — so for them P is constant across the plane.
// With centres spread in all three directions P is any affine function of v, and a linear field
// is reproduced exactly everywhere.
//
// φ(|x − y|) is positive definite on R³ (its radial Fourier transform is positive: we checked it
// numerically for frequencies up to 100/ρ, where it decays as ω⁻⁶), hence so is φ of the chord
// distance on the sphere, and the saddle system is regular. For the arc distance, as Eq. 6.6 has
// it, no theorem says so; the fit is checked instead (`fitted()`, `residual()`), and
// RbfDistance::Chord is the fallback with the guarantee.
//
// Using the field: displace(v) = normalize(v + t), t the part of f(v) tangent to the sphere at v.
// To send a centre exactly to a point q, give d_k = tangentStepTo(c_k, q): f reproduces it, it
// is tangent, and normalize(c_k + d_k) = q. (For the halfway move of the reference, q =
// slerp(c_k, p_k, ½) with p_k the target of Eq. 6.3.)
#pragma once

#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "common/math.h"

namespace sm {

enum class RbfDistance : uint8_t { Arc, Chord };

struct RbfOptions {
  /// ρ (rad, in [0, π]): a centre moves nothing farther away than this; beyond every centre's
  /// reach the field is the polynomial alone. 0 (the default) sets ρ = supportSpacings · h, h the
  /// largest distance from a centre to its nearest other centre (on boundary loops: the widest
  /// edge of the sparsest loop), capped at π (and π for one centre). Every centre then reaches
  /// several of its neighbours, and the conditioning, which depends on ρ over the spacing rather
  /// than on m, stays bounded: on three loops of 100, 200 and 400 centres with random moves,
  /// ρ = 8h left residuals of 7e-15, 4e-14 and 9e-15, ρ = π/2 2e-14, 2e-12 and 7e-12.
  double supportRadius = 0;
  double supportSpacings = 8;   // > 0: ρ in units of h when supportRadius is 0
  double minSpreadRatio = 0.1;  // in [0, 1]: see the top of this file
  RbfDistance distance = RbfDistance::Arc;  // Arc as Eq. 6.6; Chord measures ρ along the chord 2 sin(ρ/2)
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

/// CTPS C²_b at r = distance / support (>= 0): see above; 0 for r >= 1.
double ctpsC2b(double r);

/// The tangent vector t at unit v with normalize(v + t) = q (gnomonic: t = q / (q·v) − v, so
/// t·v = 0); q must lie in v's open hemisphere (q·v > 0). No input checks.
Vec3 tangentStepTo(const Vec3& v, const Vec3& q);

/// Eq. 6.6 fitted once to (centre, displacement) pairs and evaluated at any unit vector.
class RbfDisplacement {
 public:
  /// centres: m >= 1 unit vectors; displacements: m vectors (any, tangent ones if they come from
  /// tangentStepTo). InputError otherwise. Two centres within 1e-9 rad make the system singular:
  /// the field is then not fitted (a flow whose boundary vertices meet). Cost: O(m²) to
  /// build Φ, O(m³) to factor it (full-pivot LU and two refinement steps: 20 to 90 ms for
  /// m = 300 on our shared test machine).
  RbfDisplacement(std::span<const Vec3> centres, std::span<const Vec3> displacements, const RbfOptions& options = {});

  /// false when the saddle system was numerically singular (then every evaluation is 0).
  bool fitted() const { return fitted_; }
  /// max_k |f(c_k) − d_k| after the solve.
  double residual() const { return residual_; }
  /// 1 + the number of linear directions kept in P (1 to 4).
  int polynomialTerms() const { return static_cast<int>(directions_.cols()) + 1; }
  /// ρ as used (rad): the option's, or the one chosen from the centres' spacing.
  double supportRadius() const { return support_; }

  /// f(v) of Eq. 6.6. Cost: O(m).
  Vec3 evaluate(const Vec3& v) const { return radialPart(v) + polynomialPart(v); }
  /// Σ_k φ(d(v, c_k) / ρ) γ_k alone: exactly 0 beyond ρ from every centre. Cost: O(m).
  Vec3 radialPart(const Vec3& v) const;
  /// P(v) alone. Cost: O(1).
  Vec3 polynomialPart(const Vec3& v) const;
  /// normalize(v + the tangent part of f(v)) for unit v. Cost: O(m).
  Vec3 displace(const Vec3& v) const;

 private:
  double basis(const Vec3& v, const Vec3& centre) const;

  RbfOptions options_;
  double support_ = 0;
  double chordSupport_ = 0;
  std::vector<Vec3> centres_;
  std::vector<Vec3> gamma_;
  Vec3 mean_ = Vec3::Zero();
  Eigen::Matrix<double, 3, Eigen::Dynamic> directions_;  // kept principal directions, columns
  Eigen::Matrix<double, Eigen::Dynamic, 3> poly_;         // rows: constant, then one per direction
  bool fitted_ = false;
  double residual_ = 0;
};

}  // namespace sm
