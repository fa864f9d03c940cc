// The optional simplification of the common mesh (issue 6, item 2; reference §6.3: "we
// incorporate simplification techniques post-intersection").
//
// The overlay is many times its inputs: the aligned spheres are refined to short edges, and two
// meshes cut each other into small pieces. Most of its vertices lie inside one triangle of A and
// one of B, where removing them changes neither surface. Half-edge collapses u → v (Garland and
// Heckbert's quadrics, one per side, from the common triangles' planes on that side, unweighted:
// the sum of squared distances to the planes merged into a vertex, so at least the largest) remove
// them, cheapest first, while on both sides that sum stays within (`maxError` · the side's
// bounding-box diagonal)². A collapse keeps v where it is on both sides, so every vertex left is
// still a point of both characters.
//
// Kept: every vertex on a seam of either side (its corners differ in material, UVs or normal) —
// seams stay exactly as they were; the link condition (the mesh stays closed, manifold, genus 0);
// no triangle turns by more than `maxNormalTurn` or degenerates on either side.
#pragma once

#include "remesh/common_mesh.h"

namespace sm {

struct SimplifyOptions {
  double maxError = 0.002;     // of each side's bounding-box diagonal, > 0
  double maxNormalTurn = 1.0;  // rad, in (0, π): how far a triangle's normal may turn per collapse
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

struct SimplifyStats {
  int trianglesBefore = 0, trianglesAfter = 0;
  int verticesBefore = 0, verticesAfter = 0;
  int seamVertices = 0;  // kept because they lie on a seam
  double seconds = 0;
};

/// Simplifies `mesh` in place (see above); `pa`, `pb` carry the sides' attributes.
/// Cost: O(F log F).
SimplifyStats simplifyCommonMesh(CommonMesh& mesh, const SphereParameterization& pa, const SphereParameterization& pb,
                                 const SimplifyOptions& options = {});

}  // namespace sm
