// Robust orientation predicates: the exact sign of small determinants of double coordinates, as
// the spherical parameterization needs them (a triangle on the sphere is flipped or degenerate
// exactly when orientSphere says so, whatever rounding the coordinates went through).
//
// Method (J. R. Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast Robust
// Geometric Predicates", Discrete Comput. Geom. 18, 1997): the determinant is first evaluated
// in plain double arithmetic together with a rigorous bound on its rounding error (derived in
// predicates.cpp); when |value| exceeds the bound its sign is certain. Otherwise the determinant
// is evaluated exactly as a floating-point expansion (a sum of non-overlapping doubles built
// with error-free two-sum and two-product, §2 of the paper) and the sign of its largest
// component is returned. Nothing is allocated; all scratch lives in fixed-size stack arrays.
//
// Precondition, for all three predicates: every coordinate is finite and either 0 or of
// magnitude in [2^-200, 2^200] (about [6e-61, 1.6e60]). Within it no intermediate underflows or
// overflows and every answer is exact; outside it the answer may be wrong (as with Shewchuk's
// code). The inputs are not checked: these functions sit in the innermost loops.
//
// Cost (x86-64, GCC -O3, on a loaded machine): the filtered path about 10-15 ns per call, the
// exact path, taken only for exactly or nearly degenerate input, about 70-250 ns (orient2d,
// orientSphere) and 0.8 us (orient3d with points far apart; nearby points take orientSphere's
// cost); under WebAssembly, whose fma is done in software, the exact path is 1.5-3 times slower.
// exactPredicateCount() tells a benchmark how often the exact path ran.
#pragma once

#include <cstdint>

#include "common/math.h"

namespace sm {

/// Exact sign of det[a b c] = a · (b × c): +1 if a, b, c (points on or near the unit sphere) run
/// counter-clockwise seen from outside, -1 clockwise, 0 if exactly coplanar with the origin.
/// Antisymmetric under any swap of two arguments, invariant under cyclic permutation.
int orientSphere(const Vec3& a, const Vec3& b, const Vec3& c);

/// orientSphere(a, b, c) for many a against one (b, c), as a kernel search asks it: b × c and
/// the filter's permanent terms are computed once. orientSphere is this for one query, so the
/// answers are the same.
class OrientSphereEdge {
 public:
  OrientSphereEdge() = default;
  OrientSphereEdge(const Vec3& b, const Vec3& c);
  int orient(const Vec3& a) const;
  /// b × c, computed as Vec3::cross does: a · cross() is the float det(a, b, c).
  const Vec3& cross() const { return cross_; }

 private:
  Vec3 b_ = Vec3::Zero(), c_ = Vec3::Zero(), cross_ = Vec3::Zero(), permanent_ = Vec3::Zero();
};

/// Exact sign of det[a-d, b-d, c-d] (rows a-d, b-d, c-d): +1 if a, b, c run counter-clockwise
/// seen from the side of their plane opposite to d, i.e. d lies below the plane of the
/// counter-clockwise triangle a, b, c; -1 for the other side; 0 if the four points are exactly
/// coplanar. (Shewchuk's orient3d has the opposite sign.)
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Exact sign of the 2D orientation (b-a) x (c-a) = (bx-ax)(cy-ay) - (by-ay)(cx-ax): +1 if
/// a, b, c run counter-clockwise (y up), -1 clockwise, 0 if exactly collinear.
int orient2d(const Vec2& a, const Vec2& b, const Vec2& c);

/// The exact expansion evaluation alone, skipping the filter: the same answers as the functions
/// above, always at the slow cost. For tests and benchmarks; it does not bump the counter.
int orientSphereExact(const Vec3& a, const Vec3& b, const Vec3& c);
int orient3dExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
int orient2dExact(const Vec2& a, const Vec2& b, const Vec2& c);

/// How many calls of orientSphere, orient3d and orient2d on this thread the filter could not
/// decide, so that they ran the exact expansion arithmetic (since the thread started or since
/// the last resetExactPredicateCount). Inputs whose determinant is trivially zero (every term
/// of its expansion is zero, e.g. a repeated point) are answered by the filter and not counted.
std::uint64_t exactPredicateCount();
void resetExactPredicateCount();

}  // namespace sm
