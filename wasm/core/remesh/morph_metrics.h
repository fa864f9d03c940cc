// The morph's figures (reference §7.2.3; issue 6, items 4–5), on the common mesh's bind pose:
// v(u) = u·v_A + (1 − u)·v_B (Eq. 8.1) with B placed in A's frame (placement.h).
//
// Eq. 7.3: ε(t, t̄) = 1 − size(t, t̄)·√shape(t, t̄), Knupp's relative size and shape of the
// triangle t̄ against the reference t: with T the 2×2 map between their edge matrices, each in
// its own plane (so ε does not see rigid motions), τ = det T, size = min(τ, 1/τ),
// shape = 2τ / |T|²_F (1 for a similarity). ε ∈ [0, 1): 0 where t̄ is t up to a similarity.
// Blended as the reference does: ε_u = u·ε(t_A, t(u)) + (1 − u)·ε(t_B, t(u)), 0 at both ends.
// A triangle is inverted at u when its normal turns against the blend of its two ends' unit
// normals. Triangles degenerate at either end (area under 1e-14 of the squared diagonal, the
// overlay's slivers at float precision) are left out of both.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "common/math.h"

namespace sm {

/// ε of Eq. 7.3 for t̄ = (a2, b2, c2) against t = (a, b, c); 1 if either is degenerate. Cost: O(1).
double sizeShapeDistortion(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& a2, const Vec3& b2, const Vec3& c2);

/// Whether the triangle (a0, a1, a2) on A and (b0, b1, b2) on B (placed) is inverted, as above, at
/// some u in (0, 1), not only at the measured steps: its normal along the morph is quadratic in u,
/// the blend of the unit normals linear, so their dot product is a cubic, positive at both ends,
/// whose minimum is at a root of its derivative. False if either end is degenerate. Cost: O(1).
bool foldsInMorph(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1, const Vec3& b2);

/// How far the same triangle is from folding in the morph: the least, over u in [0, 1], of the
/// cubic above divided by the blend of the two ends' doubled areas, (1 − u)·|n_B| + u·|n_A|; 1 at
/// both ends, negative exactly where foldsInMorph finds a fold (up to rounding). 1 if either end
/// is degenerate. The least is found to 1e-6 in u (the ratio's derivative has the sign of a
/// cubic, whose crossings are bisected). Cost: O(1).
double morphFoldMargin(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1, const Vec3& b2);

/// The same where it is below `floor`; `floor` where the ratio provably stays at or above it on
/// [0, 1] (the cubic less `floor` times the blend has no negative Bernstein coefficient), which
/// most triangles show at a glance, without the search. For callers that only care below a
/// threshold. Cost: O(1).
double morphFoldMargin(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1, const Vec3& b2,
                       double floor);

struct MorphFigures {
  std::vector<double> u;              // 0, 0.1, …, 1
  std::vector<double> sizeShapeMean;  // mean blended ε over the triangles, per u
  std::vector<int> inverted;          // per u
  double sizeShapeMeanU05 = 0;        // at u = 0.5
  double sizeShapeMax = 0;            // the largest mean over u = 0.1 … 0.9
  int invertedMorphedMax = 0;         // the most inverted triangles over u = 0 … 1
  int measuredTriangles = 0;          // the triangles not degenerate at either end
};

/// Figures of the morph between the two sides `a` and `b` (B placed) of one triangle mesh.
/// Cost: O(11 · F).
MorphFigures measureMorph(std::span<const Vec3> a, std::span<const Vec3> b, std::span<const std::array<int, 3>> triangles);

}  // namespace sm
