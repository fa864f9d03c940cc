// The exact alignment of one sphere (reference §6.2.2, Eq. 6.6, Fig. 6.3): its boundary vertices
// go to given points, every other vertex follows the RBF displacement field of those moves
// (rbf_displacement.h: CTPS C²_b of arc distance plus a linear polynomial, tangent to the
// sphere, re-normalized), and the embedding stays bijective.
//
// The field is smooth but it is not a homeomorphism by construction: near a boundary that moves
// far against its neighbours it overshoots, and a triangle can fold. The method says nothing
// about that; we prevent it rather than report it. When the field's result is not bijective, the
// free vertices are first relaxed (distortion_relax.h, which never leaves the kernel) with the
// boundary held, and the boundary then moves along its great arcs in steps, as a flow: each step
// fits the field anew to that step's boundary moves from where the boundary is, moves the free
// vertices by it, is halved until every triangle stays strictly counter-clockwise, and is
// followed by a few relaxation sweeps. The boundary ends exactly at its targets, or the function
// throws InvariantError naming the sphere: that happens when the straight paths of the boundary
// cannot be followed without a fold (target loops that cross one another, or a step below
// minStep, or more than maxSteps tries).
//
// Invariant (checked): every triangle strictly counter-clockwise by the exact predicate at the end
// (and after every accepted step).
#pragma once

#include <span>
#include <string>

#include "align/rbf_displacement.h"
#include "sphere/distortion_relax.h"
#include "sphere/sphere_param.h"

namespace sm {

struct ExactAlignmentOptions {
  RbfOptions rbf;
  DistortionRelaxOptions relax{.maxSweeps = 8};  // after each accepted step of the fold prevention
  double minStep = 1e-7;  // in (0, 1): smallest share of the path a step may take before giving up
  int maxSteps = 600;     // >= 1: tried steps (accepted or halved) before giving up
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

struct ExactAlignmentStats {
  double rbfMaxDisplacement = 0;  // rad: the field's largest move of a non-boundary vertex (the
                                  // flow's, when the field could not be used in one step)
  double rbfResidual = 0;         // max |f(c_k) − d_k| of the fit
  int steps = 1;                  // 1: the field alone kept the sphere bijective
  int inverted = 0;               // after (0 unless it threw)
};

/// Moves boundary[k] of `sphere` to targets[k] (unit vectors, not antipodal to where they are)
/// and every other vertex by the field — in one step when every target is within about 84° of
/// its vertex (the field's moves are gnomonic), else by the flow at once. `what` names the sphere in errors. The sphere must be
/// bijective on entry (InvariantError otherwise). Cost: O(B³) for B boundary vertices (the fit),
/// O(V·B) for the field, and, when folds are prevented, a few relaxation sweeps per step.
ExactAlignmentStats alignExactly(SegmentSphere& sphere, std::span<const int> boundary, std::span<const Vec3> targets,
                                 const std::string& what, const ExactAlignmentOptions& options = {});

}  // namespace sm
