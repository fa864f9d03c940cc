// A leaf sphere's tip as one more feature point of the exact alignment.
//
// The exact alignment (§6.2.2) moves a sphere's boundary loops to their targets; on a leaf (a
// tail, a foot, a head with nothing major beyond it) that is only the loop to the parent, and the
// far end goes wherever the two embeddings put it. Where the two leaves curve differently (the
// built-in quadruped's tail bends back, the fox's down), their tips land apart on the aligned
// spheres: on quadruped↔fox, 0.50 rad for the tails, A's tip on B's tail half way down its length.
// The correspondence then turns about the misplaced tip, and the morph folds there (the top of one
// tail meets the bottom of the other). The reference's conclusion names surface feature points as
// the way to sharpen the alignment; a leaf's tip is one that needs no user: the own vertex farthest
// from its parent loop in the dress pose.
//
// Both tips move to the point half way between them, as the loops did, by the exact alignment
// with the parent loop held where it is (its RBF field is then 0 on the loop and the tip's move at
// the tip, with the same fold prevention).
//
// The farthest vertex is not always the same feature on both sides (a stubby tail has none, an
// antlered head's is an antler). So the move is kept only where it makes the leaf's morph better
// in both figures and worse in neither: each side's own triangles, their corners carried to the
// other side through the two spheres, B placed in A's frame, ε of Eq. 7.3 at u = ½ summed and the
// triangles that fold in the morph counted (mesh/morph_distortion.h). Measured on the test pairs'
// leaves, with the whole morph's per-pair sums (morph --simplify) beside the sampled ones:
//  - deer↔husky's front feet: sampled ε 1474 → 1418, folds 45 → 40; the morph's ε −75 (kept);
//  - its back feet: sampled ε 888 → 976; the morph's +105 and +189 (left);
//  - its tails (the deer's a stub, the tips 2.65 rad apart): the morph's ε +910 and folds
//    131 → 552 (left by the turn alone);
//  - fox↔husky's hind feet: folds 45 → 29 but ε 1193 → 1453; the morph's 19 folds → 0 but
//    ε +490 (left: worse in one figure).
//  - cesium_man↔biped's heads: sampled ε 2472.5 → 2472.3 with 1 fold either way; yet the
//    morph's most inverted went from 130 to 149 (left: a change that small is in the noise of
//    the remesh; with as many folds, ε must fall by minGain).
// Tips pointing more than maxTurn apart from their loops in the dress pose are not tried.
#pragma once

#include <string>
#include <vector>

#include "align/exact_alignment.h"
#include "pairing/placement.h"
#include "sphere/sphere_param.h"

namespace sm {

struct TipAlignmentOptions {
  double minArc = 0.02;        // rad: tips nearer than this on the spheres stay
  double maxTurn = 1.5708;     // rad (90°), in [0, π]: see above
  /// In [0, 1): with as many folds, the sampled Σ ε must fall by at least this share (see above).
  double minGain = 0.01;
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

struct TipAlignmentStats {
  double arcBefore = 0;  // rad: between the two tips, before
  double turn = 0;       // rad: between their directions from their loops in the dress pose
  int foldsBefore = 0, foldsAfter = 0;            // the leaf's morph as sampled (see above)
  double sizeShapeBefore = 0, sizeShapeAfter = 0;  // its Σ ε(½), as sampled
  bool aligned = false;  // whether the tips moved (not: near, turned apart, the sampled morph
                         // not better, or a fold on the way)
  int refinedA = 0, refinedB = 0;  // edges the move split on each side (if aligned)
};

/// The tip of a leaf's sphere: its own vertex (VertexRole::Own, off the parent loop) farthest in
/// the dress pose from the centroid of its parent loop; −1 if it has none.
int leafTip(const SegmentSphere& sphere);

/// Moves the tips of `a` and `b` (the two sides of one leaf pair, in the pair's frame, aligned at
/// their parent loops) to the point half way between them, the parent loops held, when they are
/// the same feature (see above; `placement` puts B's dress pose in A's frame); the vertex
/// segments grow with any vertices the fold prevention adds.
TipAlignmentStats alignTips(SegmentSphere& a, std::vector<int>& segmentA, SegmentSphere& b, std::vector<int>& segmentB,
                            const Similarity& placement, const std::string& what, const ExactAlignmentOptions& exact,
                            const TipAlignmentOptions& options = {});

}  // namespace sm
