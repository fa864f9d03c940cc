// Stage 1: segment a character by its skinning weights (reference ch. 4; METHOD.md §1).
//
// This is the reference's fuzzy decomposition adapted so that validity holds by construction:
// the crisp largest-compliance labelling (k = joints owning triangles) decides the tree and
// seeds the regions; the exact boundaries are level sets of the skinning weights, cut through
// triangles, inside a fuzzy region measured by Katz–Tal dual-graph distances. It is not Katz and
// Tal's graph minimum cut: a cut along mesh edges cannot pass where the weights cross.
//
// Pipeline (one algorithm per file):
//  1. compliance.h      per-triangle deforming compliance; the crisp largest-compliance labelling.
//  2. segment_tree.h    the segment tree from the rig and from which parts touch (contractions,
//                       several skeleton roots, IK-parented parts), listed as re-parentings.
//  3. relabel.h         Alg. 1 (ancestral relation) and Alg. 2 (inosculation) on the crisp
//                       labelling, with that tree: the seeds of the regions.
//  4. top-down over the tree, for each child c of p: the cut field f = W_c - w_p (the summed
//     weight of c's subtree minus the parent's own weight, zero exactly where they cross);
//     dual_graph.h       fuzzy region = triangles within `fuzzyRadius` (Katz–Tal geodesic +
//                        angular distance) of the crossing;
//     field_smoothing.h  inside the fuzzy region: crease snapping (the crossing slides towards
//                        concave crease vertices; on by default) and, optionally, crease-aware
//                        Laplacian smoothing (off by default: it moves the cut off the weight
//                        crossing; figures in field_smoothing.h);
//     level_set_cut.h    values within δ of 0 pushed away, triangles split along f = 0;
//     region_disk.h      the positive side inside p's region made a disk away from p's other
//                        loops (largest seeded component, holes filled, pinches peeled).
//     A child whose disk would have fewer than `minTriangles` triangles is merged into p.
//  5. segments left with fewer than `minTriangles` triangles merged into their parent;
//     boundary_loops.h loops; segment_metrics.h figures; checkSegmentation.
// Invariants by construction: every child region is a disk inside its parent's region touching
// no other loop, so each segment is a sphere with holes whose adjacency is the tree.
#pragma once

#include <string>
#include <vector>

#include "character/character.h"
#include "common/progress.h"
#include "segment/dual_graph.h"
#include "segment/field_smoothing.h"
#include "segment/segmentation.h"

namespace sm {

struct SegmentOptions {
  /// The cut field of child c under parent p, zero where the cut runs:
  ///  Dominant: max own weight over c's subtree segments - max over all other segments (the cut
  ///    runs where the dominant segment changes between inside and outside c's subtree; at a
  ///    parent-child cut that is exactly where w_p = w_c). Nested for nested subtrees, disjoint
  ///    for siblings.
  ///  SubtreeSum: W_c - w_p, the summed weight of c's subtree minus the parent's own weight.
  enum class CutField { Dominant, SubtreeSum };
  CutField cutField = CutField::Dominant;
  DualGraphOptions dualGraph;       // Katz–Tal distances (δ, η)
  FieldSmoothingOptions smoothing;  // crease-aware smoothing of the cut field (λ = smoothing.crease)
  double fuzzyRadius = 4.0;  // fuzzy region: combined dual distance (≈ arcs) from the crossing, >= 0
  double perturbation = 1e-3;  // δ: no vertex value within δ of the level (weight units), > 0
  int minTriangles = 4;        // smaller segments are merged into their parent, >= 1
  double keepShare = 0.05;     // segment_tree.h: keep the skeleton parent unless its contact is
                               // below this share of the longest other contact, in [0, 1]
                               // (0.5 re-hung torsos under legs on deer and alpaca, whose crisp
                               // labellings are noisy; 0.05 keeps every rig edge the parts touch
                               // along and re-hangs only real disagreements)

  /// Throws InputError naming the first option out of range.
  void validate() const;
};

/// Segments `character` (its mesh must be one closed, manifold, genus-0 surface with skin weights).
/// Throws InputError naming the reason and the place for input that cannot be segmented validly,
/// and InvariantError if the result fails checkSegmentation (a bug). Cost: O(k · F log F) for k
/// segments and F triangles.
Segmentation segmentCharacter(const Character& character, const SegmentOptions& options = {},
                              const ProgressFn& progress = {});

/// Every invariant violation of `seg` as a message (empty = valid): labels, tree, one connected
/// piece per segment, adjacency = tree (no sibling or skip-level contact, not even at a vertex),
/// one simple closed loop per parent-child pair, stored loops equal to the mesh's and oriented
/// with the segment on the left, loops of one segment sharing no vertex, Euler characteristic
/// 2 - loops per segment, types. Cost: O(F log F).
std::vector<std::string> checkSegmentation(const Segmentation& seg, const Skeleton& skeleton);

/// Throws InputError unless the mesh is one closed, manifold, genus-0 surface with skin weights.
void requireSegmentableSurface(const Character& character);

}  // namespace sm
