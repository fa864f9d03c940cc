// Shield untwisting: each child loop turned about its shield to the twist its 3D loop has
// (stage 2, after the progressive embedding; METHOD.md §2).
//
// The progressive embedding fixes where a child's loop sits on its parent's sphere, but not how
// it is turned about its shield: the loop's vertices come back one by one at the best kernel
// samples, and the relaxation after them never turns a whole loop, because that is a shear spread
// over the band between the loop and the rest of the sphere, which no single vertex can undo.
// Measured on the built-in biped, a mirror-symmetric character: Thigh.L's shin loop turned by
// −158°, Thigh.R's by −80°; Shin.L's foot loop by −85°, Shin.R's by −130°. Such a turned loop is a
// spiral in the map (worse angles: Thigh.L's Eq. 7.1 mean 0.73 against 0.65 untwisted), and two
// characters' spheres turned differently make the alignment choose between twisting the limb and
// folding the band around the shield (issue 6, item 5).
//
// Twist of a shield: the circular mean, over its loop's vertices, of the vertex's polar angle
// about the shield's centre on the sphere minus the polar angle of its 3D position about the
// loop's centroid, the 3D loop carried onto the sphere by the smallest rotation that takes the
// loop's normal (in the sphere frame, oriented away from the segment) onto the shield's centre.
// 0 when the loop lies on the sphere as it lies around the limb. That angle is only known up to
// whole turns; on a sphere with a parent loop the turn that unwinds the segment is taken: the one
// nearest its winding, the twist about the axis from the cap to the shield counted continuously
// over the segment from the parent loop (so it may exceed π: the biped's Shin.R foot loop sits at
// −130° on its own, +232° by the winding, and turning it by +130° wound the shin a full turn).
//
// Untwisting: the shield's loop and its representative copy turn about the shield's centre by −twist,
// and every other movable vertex by the same angle times a harmonic weight (1 on this shield, 0
// on the parent loop, the cap and the other shields; a discrete Laplace solve over the mesh
// graph), so the turn is spread as evenly as the band allows. A turn is at most maxStep, halved
// until the sphere stays bijective (exact predicate; a needle that folds under the turn has its
// free corners moved into their kernels, untangle.h) and no triangle gets thinner than the
// thinnest before; between rounds the sphere is relaxed with the shields held, which opens room
// for the next turn. Shields whose weight has nothing to fall to (a root with one child) are left.
//
// Invariant: the sphere is bijective on exit, as on entry (InvariantError otherwise).
#pragma once

#include <vector>

#include "sphere/distortion_relax.h"
#include "sphere/sphere_param.h"

namespace sm {

struct ShieldUntwistOptions {
  bool enabled = true;
  double tolerance = 0.02;  // rad: a shield twisted less than this is left alone, > 0
  double maxStep = 0.8;     // rad: the largest turn of a shield per round, > 0
  int halvings = 6;         // of a turn that does not keep the sphere bijective, >= 0
  int maxRounds = 8;        // >= 1
  /// The root sphere's shields too. Off: a root's shields can sit far from their geometric
  /// directions (the biped's spine shield 118° away), where the carried 3D loop says little, and
  /// untwisting them made biped↔quadruped's morph worse (ε at u = ½ 0.788 → 0.876).
  bool root = false;
  /// Between rounds, the shields held (their sweeps; 0: none).
  DistortionRelaxOptions relax{.maxSweeps = 30};
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

struct ShieldUntwistStats {
  double before = 0;  // rad: the largest |twist| over the shields
  double after = 0;
  int rounds = 0;
};

/// The twist of each shield of `sphere` (rad; in (−π, π] on a root sphere, the unwinding turn's
/// branch elsewhere; see the top of this file), in `shields` order. Cost: O(V + F) per shield.
std::vector<double> shieldTwists(const SegmentSphere& sphere);

/// Turns the shields of `sphere` (bijective) to their loops' 3D twist; nothing for a root sphere
/// unless options.root. `before` and `after` are 0 where nothing is turned. Cost: per round and
/// shield, a Laplace solve and a few bijectivity checks, O(V·iterations + F); then the relaxation.
ShieldUntwistStats untwistShields(SegmentSphere& sphere, const ShieldUntwistOptions& options = {});

}  // namespace sm
