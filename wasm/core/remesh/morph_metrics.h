// The morph's figures (reference §7.2.3; issue 6, items 4–5), on the common mesh's bind pose:
// v(u) = u·v_A + (1 − u)·v_B (Eq. 8.1) with B placed in A's frame (placement.h), per triangle as
// mesh/morph_distortion.h measures it: ε of Eq. 7.3 blended as the reference does,
// ε_u = u·ε(t_A, t(u)) + (1 − u)·ε(t_B, t(u)), 0 at both ends, and the triangles inverted at u.
// Triangles degenerate at either end (area under 1e-14 of the squared diagonal, the overlay's
// slivers at float precision) are left out of both.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "common/math.h"
#include "mesh/morph_distortion.h"

namespace sm {

struct MorphFigures {
  std::vector<double> u;              // 0, 0.1, …, 1
  std::vector<double> sizeShapeMean;  // mean blended ε over the triangles, per u
  std::vector<int> inverted;          // per u
  double sizeShapeMeanU05 = 0;        // at u = 0.5
  double sizeShapeMax = 0;            // the largest mean over u = 0.1 … 0.9
  int invertedMorphedMax = 0;         // the most inverted triangles over u = 0 … 1
  int measuredTriangles = 0;          // the triangles not degenerate at either end
  /// Per triangle: whether it is inverted at some u, and its blended ε at u = ½ (both 0 for a
  /// triangle not measured), to see where the morph folds and stretches.
  std::vector<uint8_t> invertedAtSomeU;
  std::vector<double> sizeShapeU05;
  /// The triangles inverted at some u, and of them those whose two ends face away from each other
  /// (n_A · n_B < 0: a part that turns by more than a right angle between the characters, such as
  /// the horse's tail, which hangs, against the deer's, which stands up). Such a triangle's normal
  /// passes through 0 on the way, where its areas at the ends put it, and the blend of its ends'
  /// normals at u = ½ (unit normals): it is counted inverted between the two, whatever the
  /// correspondence inside the part.
  int invertedAnyU = 0, invertedAnyUOpposite = 0;
  /// Per u, the triangles turned against the surface about them at that u (the area-weighted
  /// normals of the triangles at their corners, their own left out): where the morph visibly
  /// creases back on itself, whatever its ends; the largest over u. A part that turns as a whole
  /// keeps its triangles with the surface about them. At u = 0 and 1 these are the characters'
  /// own creases sharper than a right angle.
  std::vector<int> folded;
  int foldedMorphedMax = 0;
};

/// Figures of the morph between the two sides `a` and `b` (B placed) of one triangle mesh.
/// Cost: O(11 · F).
MorphFigures measureMorph(std::span<const Vec3> a, std::span<const Vec3> b, std::span<const std::array<int, 3>> triangles);

}  // namespace sm
