// The piece-wise baseline's turn about the bone axis (issue 5, item 5): from the pair's own two
// segments — their children's representative vertices and their 3D surfaces seen through their
// spheres — with no parent-space term and no Eq. 6.5.
//
// The reference's piece-wise comparison (§7.2.3, after Chen et al.) aligns each pair of segments
// by "the local geometry features of the corresponding segments", each pair on its own. The bone
// axes go onto each other (R0); what is left is the turn φ about them. The children's
// representative vertices fix it only where they lie off the axis: a leaf has none, and a limb's
// one child lies near it. Eq. 6.1 over those alone left the turn there to the two rigs' sphere
// frames (their bones' rolls): on fox↔husky the spine's and the tail's came out 2.87 and 2.50 rad
// from what Eq. 6.5 chooses, and the root's exact alignment then had to turn those loops by half
// a turn about their own centres, which no displacement field does without a fold.
//
// So the surface is a feature too. On each side, the moment of the bind position over the sphere,
// G = Σ_t w_t (x_t − c) p_tᵀ over the segment's own triangles (w_t their 3D areas, x_t their
// centroids, c the mean of those, p_t their spherical centroids), is the linear fit
// x(p) ≈ c + G·p up to the spread of the p_t, which covers the sphere: it says which way on the
// sphere leads which way on the surface — on a round limb too, where no shape feature would: there
// G's part across the axis is a turn by the roll itself. With S the placement's rotation (B's bind
// space in A's) and R = R_a(φ)·R0 taking B's sphere into A's frame, S·x_B(Rᵀ p) ≈ x_A(p) asks for
// S·G_B·Rᵀ ≈ G_A.
//
// φ minimizes the sum of the two, both without units:
//   Σ_k |a_k − R b_k|²  +  |G_A − S·G_B·Rᵀ|²_F / (|G_A|_F·|G_B|_F),
// Eq. 6.1's chord form (the root rotation's first step) over the children, and the surfaces'
// relative misfit. Each is k − c·cos φ − s·sin φ in φ: a child counts with the product of its
// distances from the axis on the two sides (on the axis, nothing), the surfaces with at most the
// share of their fits that lies across the axis (`surfaceStrength`; a long limb's fit is mostly
// along it). So φ = atan2 of the sum of those (c, s) vectors, in closed form.
#pragma once

#include <span>

#include "common/math.h"
#include "sphere/sphere_param.h"

namespace sm {

struct PiecewiseRoll {
  Mat3 rotation = Mat3::Identity();  // R_a(φ)·R0: B's sphere into A's frame
  double angle = 0;                  // φ (rad, in [−π, π]), right-handed about the axis
  /// How firmly the surfaces alone fix φ: √(c² + s²) of their term over |G_A|·|G_B|, in [0, 1]
  /// (for matching fits, the share of them across the axis); 0 when a side has no own triangle.
  double surfaceStrength = 0;
  double surfaceAngle = 0;  // the φ the surfaces alone choose
};

/// The moment G of `s` (sphere coordinates to its bind space) over its own triangles, as above;
/// `bind` turns bind positions first (B's placement rotation). Cost: O(F).
Mat3 surfaceOverSphere(const SegmentSphere& s, const Mat3& bind = Mat3::Identity());

/// The surfaces' fit ⟨G_A, G_B·(R_a(φ)·r0)ᵀ⟩ / (|G_A|·|G_B|) = c·cos φ + s·sin φ + const, as
/// (c, s), for the moments `surfaceA` = G_A and `surfaceB` = G_B of surfaceOverSphere (B's taken
/// with the placement's rotation): their term of the piece-wise roll, and of Eq. 6.5 in the
/// hierarchical alignment (BoneAxisInput::surface). (0, 0) when either moment is 0 (a side
/// without own triangles). Cost: O(1).
Vec2 surfaceFit(const Mat3& surfaceA, const Mat3& surfaceB, const Mat3& r0, const Vec3& axis);

/// The turn about `axis` (a unit vector in A's sphere frame) after `r0` (which takes B's bone axis
/// onto it) that best matches B's pair features to A's, as above: `childA[k]` and `childB[k]` the
/// k-th paired child's representative vertex on A's and on B's sphere (B's before r0); the
/// surfaces by their moments, as surfaceFit takes them. Cost: O(m).
PiecewiseRoll piecewiseRoll(const Mat3& surfaceA, const Mat3& surfaceB, const Mat3& r0, const Vec3& axis,
                            std::span<const Vec3> childA, std::span<const Vec3> childB);

}  // namespace sm
