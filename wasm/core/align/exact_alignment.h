// The exact alignment of one sphere (reference §6.2.2, Eq. 6.6, Fig. 6.3): its boundary vertices
// go to given points, every other vertex follows the RBF displacement field of those moves
// (rbf_displacement.h: CTPS C²_b of arc distance plus a linear polynomial, tangent to the
// sphere, re-normalized), and the embedding stays bijective.
//
// The field is smooth but it is not a homeomorphism by construction: near a boundary that moves
// far against its neighbours it overshoots, and a triangle can fold. The method says nothing
// about that; we prevent it rather than report it:
//  1. first, every edge between two boundary vertices that is not a loop edge is split
//     (edge_refinement.h), so that every triangle has a free corner;
//  2. the field's map (far targets: the fields of untangleSteps steps along the paths, composed)
//     is untangled with the boundary held at its targets (winslow_untangle.h, the rest shape
//     being the sphere before the move); where a few triangles stay folded next to the boundary,
//     their edges to it are split and it is untangled again;
//  3. if that fails, the flow that keeps the sphere bijective at every step, along the paths
//     (great arcs, or the caller's family of loops):
//  - first, the free vertices are relaxed with the boundary where it is, and the free corners of
//    the thinnest triangles go to their kernels' centres where that fattens them;
//  - a step fits the field anew to that step's boundary moves from where the boundary is and
//    moves the free vertices by it; the free corners of any triangle that still folds go to the
//    deepest point of their kernels; the step is halved until every triangle is strictly
//    counter-clockwise, and followed by a few relaxation sweeps;
//  - below localStep, the boundary vertices advance one by one instead, each as far along its
//    path as its own ring stays counter-clockwise, the relaxation making room after each round;
//  - when no boundary vertex can move, long edges that the flow stretched are split and the flow
//    goes on;
//  - when nothing is left to split (or after maxSteps tries), the rest of the way at once: the
//    boundary at its targets, the free vertices by the field from the last bijective state,
//    untangled as in 2 against that state's shapes.
// Whatever succeeds is relaxed (distortion_relax.h, the boundary held). The boundary ends exactly
// at its targets, or the function throws InvariantError naming the sphere: when nothing can move
// (target loops that cross one another) or after maxSteps tries of the flow, and the last
// untangling leaves folds.
//
// Invariant (checked): every triangle strictly counter-clockwise by the exact predicate at the end
// (and after every accepted step).
#pragma once

#include <functional>
#include <span>
#include <string>

#include "align/rbf_displacement.h"
#include "sphere/distortion_relax.h"
#include "sphere/winslow_untangle.h"
#include "sphere/sphere_param.h"

namespace sm {

struct ExactAlignmentOptions {
  RbfOptions rbf;
  /// Where the free vertices' field is singular, boundary vertices closer than this (rad, > 0)
  /// become one of its centres, their moves averaged (then 10 times as far, up to 1e-3 rad, while
  /// it is still singular): near-coincident centres leave the RBF system singular.
  double mergeCentres = 1e-7;
  DistortionRelaxOptions relax{.maxSweeps = 8, .tolerance = 0};  // after each accepted step of the fold prevention
  /// In (0, 1): a field step below this share of the path gives way to a round of boundary
  /// vertices advancing one by one, each by up to localReach (in (0, 1]).
  double localStep = 1e-3;
  double localReach = 0.02;
  /// When even that is blocked, edges longer than this (rad; 0: never) are split
  /// (edge_refinement.h), at most maxRefinements times.
  double refineArc = 0.2;
  int maxRefinements = 8;
  int maxSteps = 600;     // >= 1: tried steps (accepted or halved) before giving up
  /// Before the flow, the free corners of triangles thinner than this (triangleThinness,
  /// sphere_check.h) go to their kernels' centres where that fattens them (untangle.h), >= 0.
  double fattenBelow = 1e-4;
  /// Before the flow: the field's map with its folds untangled (winslow_untangle.h), the boundary
  /// held at its targets; far targets are reached by untangleSteps fields along the paths.
  bool untangle = true;
  int untangleSteps = 8;  // >= 1
  /// When at most this share of the triangles stays folded, their edges to the boundary are split
  /// and the untangling runs again (up to maxRefinements times).
  double refineFolded = 0.02;
  WinslowUntangleOptions winslow;
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

struct ExactAlignmentStats {
  double rbfMaxDisplacement = 0;  // rad: the field's largest move of a non-boundary vertex (the
                                  // flow's, when the field could not be used in one step)
  double rbfResidual = 0;         // max |f(c_k) − d_k| of the fit
  int steps = 1;                  // 1: the field alone kept the sphere bijective
  int inverted = 0;               // after (0 unless it threw)
  int refined = 0;                // edges split (the sphere grew by as many vertices)
  int foldedByField = 0;          // triangles the field's map folded (0: not needed)
  int untangleIterations = 0;     // of the Winslow untangling
};

/// Moves boundary[k] of `sphere` to targets[k] (unit vectors, not antipodal to where they are)
/// and every other vertex by the field (`vertexSegment`, if not null, grows with the vertices the
/// flow adds) — in one step when every target is within about 84° of
/// its vertex (the field's moves are gnomonic), else by the flow at once. `what` names the sphere in errors. The sphere must be
/// bijective on entry (InvariantError otherwise). Cost: O(B³) for B boundary vertices (the fit),
/// O(V·B) for the field, and, when folds are prevented, a few relaxation sweeps per step.
///
/// `path` (may be empty: great arcs) is where boundary[k] is at share s ∈ [0, 1] of the way in the
/// flow: path(k, 1) must be targets[k]. A family of simple loops keeps the flow's boundary free of
/// self-crossings that straight paths between two turned loops would have.
using BoundaryPath = std::function<Vec3(std::size_t k, double s)>;
ExactAlignmentStats alignExactly(SegmentSphere& sphere, std::span<const int> boundary, std::span<const Vec3> targets,
                                 const std::string& what, const ExactAlignmentOptions& options = {},
                                 const BoundaryPath& path = {}, std::vector<int>* vertexSegment = nullptr);

}  // namespace sm
