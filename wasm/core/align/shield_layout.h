// Laying out the children's shields on a major sphere before the exact alignment.
//
// Stage 2's distortion relaxation spreads area; nothing in it ties where a child's shield lands
// on its parent's sphere to the 3D geometry. Area-faithful maps are far from unique (any
// area-keeping twist of the sphere composes with one), so two characters of one rig get their
// legs' shields a radian and more apart after the rigid alignment (issue 5, measured on
// horse↔deer), the half-way loops cross, and no fold-free straight-path flow reaches them.
//
// This first shrinks each shield (its representative copy and its loop) about the copy, moved to
// the middle of its kernel, and then drags it, by the copy, toward a target: first, on each
// side, its geometric direction — the direction of the child's loop centroid from the sphere's
// own vertices' centroid, in the sphere frame, the way the root's base shape is projected by rays
// — and then, after the rigid alignment, the point half way between the two sides. A drag step
// rotates the shield about the axis to its target and carries the surrounding vertices along by a
// smooth fall-off (a grab brush whose weight goes from 1 at the shield to 0 at `reach` beyond it);
// the other shields, the parent loop and the cap stay where they are. A step is halved until the
// sphere is bijective, and every round of steps is followed by a few sweeps of the distortion
// relaxation (distortion_relax.h) with the representative copies held, so the loops and the rest
// of the mesh make room and shields slide around one another instead of crossing. Targets on a
// non-root sphere are kept `capClearance` beyond the parent loop's cap.
//
// The drag stops when every shield is within `tolerance` of its target, after maxRounds rounds,
// or when no shield moves; a shield that could not get all the way is left where it got to (the
// exact alignment then goes the rest of the way or refuses).
//
// Invariant (checked): the sphere is bijective after every accepted step.
#pragma once

#include <span>
#include <vector>

#include "sphere/distortion_relax.h"
#include "sphere/sphere_param.h"

namespace sm {

struct ShieldLayoutOptions {
  double maxStep = 0.05;        // rad: largest move of a shield per round, > 0
  double reach = 0.6;           // rad beyond the shield's radius where the fall-off reaches 0, > 0
  double tolerance = 1e-3;      // rad: a shield this near its target is done, > 0
  double capClearance = 0.15;   // rad between a target's shield and the parent loop, >= 0
  int maxRounds = 400;          // >= 0 (0: off)
  int halvings = 8;             // per step, >= 0
  /// Before the drag, every shield's loop is pulled radially towards its representative copy to
  /// within this arc (0: off), the relaxation between steps holding the loops shrunk so far; in
  /// the drag the loops are free, and relax.shieldArea keeps them small.
  double shrinkRadius = 0.2;
  DistortionRelaxOptions relax{.maxSweeps = 3, .settled = 0, .shieldArea = 0.05};
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

struct ShieldLayoutStats {
  double before = 0;  // rad: the farthest representative copy from its target, after the shrink
  double after = 0;   // … and after
  int rounds = 0;
};

/// Per shield of `sphere` (in sphere.shields order): the unit direction, in the sphere frame, of
/// the child's loop centroid seen from the centroid of the sphere's own vertices (bind positions).
std::vector<Vec3> shieldDirections(const SegmentSphere& sphere);

/// Drags every shield of `sphere` toward targets[k] (unit vectors, one per shield). The sphere
/// must be bijective on entry (InvariantError otherwise). Cost per round: O(S·F) for S shields.
ShieldLayoutStats layOutShields(SegmentSphere& sphere, std::span<const Vec3> targets,
                                const ShieldLayoutOptions& options = {});

}  // namespace sm
