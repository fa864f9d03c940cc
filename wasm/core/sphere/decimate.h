// Child-to-parent decimation to the base shape (reference ch. 5.1, Alg. 3, Eq. 5.1).
//
// Half-edge collapses v1 -> v2 in the order of the Eq. 5.1 cost (Σ aspect ratios of the
// triangles around the merged vertex over the Gaussian curvature of v1: vertices at rich
// features go first). Parent-boundary and cap vertices never move and never receive a collapse;
// a child's representative copy may collapse into a segment vertex but not the reverse (so the
// segment's own representative is one of its vertices). Collapses that would flip a 3D triangle
// normal (foldover) wait until nothing else is possible; the link condition always holds.
// Base shape: the root down to a tetrahedron; a non-root segment down to one movable vertex, its
// representative vertex rv, fanned to the parent loop (the open pyramid, closed by the cap).
#pragma once

#include "sphere/progressive_mesh.h"
#include "sphere/sphere_param.h"

namespace sm {

struct DecimateOptions {
  double curvatureFloor = 1e-3;  // Eq. 5.1: |g(v1)| floored here (radians), > 0
};

/// Decimates `mesh` (sphere's local mesh) to the base shape; sets sphere.collapses,
/// sphere.collapseChanged, sphere.baseVertices and sphere.representative (-1 for the root).
/// Throws InvariantError if no collapse is possible before the base shape. Cost: O(V log V · d²)
/// for degree d.
void decimateToBaseShape(SegmentSphere& sphere, ProgressiveMesh& mesh, const DecimateOptions& options = {});

/// Eq. 5.1 for collapsing `from` into `to` in the current mesh with bind positions `position`,
/// and whether it would flip any 3D triangle normal. +inf if the collapse is not allowed.
double collapseCostOf(const ProgressiveMesh& mesh, const std::vector<Vec3>& position, int from, int to,
                      double curvatureFloor, bool* folds = nullptr);

}  // namespace sm
