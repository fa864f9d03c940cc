// The morph of one triangle between its two ends (reference §7.2.3): v(u) = u·v_A + (1 − u)·v_B
// (Eq. 8.1), B placed in A's frame (placement.h). remesh/morph_metrics.h measures the common mesh
// with these; the alignment samples a leaf's morph with them (align/tip_alignment.h).
//
// Eq. 7.3: ε(t, t̄) = 1 − size(t, t̄)·√shape(t, t̄), Knupp's relative size and shape of the
// triangle t̄ against the reference t: with T the 2×2 map between their edge matrices, each in
// its own plane (so ε does not see rigid motions), τ = det T, size = min(τ, 1/τ),
// shape = 2τ / |T|²_F (1 for a similarity). ε ∈ [0, 1): 0 where t̄ is t up to a similarity.
// A triangle is inverted at u when its normal turns against the blend of its two ends' unit
// normals.
#pragma once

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

}  // namespace sm
