// Stages 3–4: sphere merging by the major joint pairs and the hierarchical alignment (reference
// §6.1–6.2, Alg. 6; METHOD.md §3–4).
//
// For both characters, every segment whose joint is not paired is merged into its nearest paired
// ancestor's sphere (merge/sphere_merge.h); both then have one sphere per pair, in the same tree
// (pairing/major_pairs.h). Each pair's spheres are then brought into one frame, A's sphere frame
// of that pair (B's sphere is rotated; A's stays), parent before child (Alg. 6):
//  - the root pair by Eq. 6.1 over the representative vertices of its paired children
//    (root_rotation.h);
//  - every other pair by R_pat = R_A,j,d · R_B,j,d⁻¹: each sphere is in its joint's dress-pose
//    frame (a bind direction d is the sphere point frameᵀ·d), so a point x of B's sphere is, in A's
//    sphere frame, frame_Aᵀ · R · frame_B · x, R taking B's bind space to A's (the placement's
//    rotation, pairing/placement.h: the two characters need not face the same way, nor be rigged
//    with the same bone rolls); then the smallest rotation that takes B's bone axis (the axis of
//    its parent loop's circle, the inscribed cone's) so turned onto A's, so that both parent loops
//    lie on one circle as the text assumes; then R⊥ about that axis minimizing Eq. 6.5
//    (bone_axis_rotation.h) against the parent spheres as already aligned, within
//    BoneAxisOptions::window of R_pat.
//  - Piece-wise baseline (the reference's comparison, after Chen et al.): every pair on its own,
//    B's bone axis onto A's, turned about it by its own features — its paired children's
//    representative vertices and the two segments' surfaces (piecewise_roll.h) — with no R⊥ and
//    no parent-space term.
// Before the rigid alignment, each side's shields are
// laid out on its major spheres
// (shield_layout.h): shrunk about their representative copies and dragged to the geometric
// directions of the children, so that where a child sits on its parent's sphere is tied to the
// shape and not to what stage 2's area spreading did with it. Once a pair's rotation is known,
// B's sphere goes into the pair's frame and both sides' shields of its children are dragged half
// way between their two places, before the children's R⊥ are chosen against them.
// Then the exact alignment (§6.2.2) per boundary: one common loop by polar angle (boundary_merge.h),
// the other side's vertices inserted on each side's boundary edges on both the child sphere and
// the parent sphere, common vertices added where a common edge is longer than maxEdgeArc on any
// of the four spheres, and every common vertex's target half way between its two sides (the
// targets of Eq. 6.3; on the parent sphere by a polar blend about the shields' representative
// copies, see HalfwayLoop in the .cpp, which keeps every intermediate loop simple; the copies go
// to the blend's centre); then long edges are refined (edge_refinement.h) and every other vertex
// follows the RBF field (exact_alignment.h), folds prevented, the boundary following the blend.
// When one side of a sphere cannot reach its children's half-way loops without a fold, a point
// nearer to that side is tried (the weight is reported); if none works, InvariantError names the
// spheres. All this is first run with R⊥ near R_pat on the spheres as merged; when that fails,
// the same with the shields laid out and turned to their 3D twist (AlignOptions::untwist), then
// with R⊥ anywhere, then with R⊥ anywhere and the layout (AlignOptions::layout; alignCharacters).
//
// Known limit (issue 5): on the full hand-made pairings of tests/pairs some spheres still cannot
// be aligned and this throws (see the issue notes for which and why).
//
// Invariants (checked): after merging and after alignment, every sphere bijective; corresponding
// boundaries coincide (boundary_gap.h) within 1e-9 rad in the same cyclic order, on the parent
// sphere and on the child sphere.
#pragma once

#include <numbers>
#include <string>
#include <vector>

#include "align/bone_axis_rotation.h"
#include "align/boundary_merge.h"
#include "align/exact_alignment.h"
#include "align/root_rotation.h"
#include "align/shield_layout.h"
#include "align/tip_alignment.h"
#include "common/progress.h"
#include "pairing/placement.h"
#include "merge/sphere_merge.h"
#include "pairing/major_pairs.h"
#include "sphere/shield_untwist.h"
#include "sphere/sphere_param.h"

namespace sm {

struct AlignOptions {
  /// α, β of Eq. 6.5 (defaults 0.8, 0.2) and the angle search, within π/4 of R_pat: wide enough
  /// for the twists Eq. 6.5 settles where it has a clear minimum (within 25° of R_pat on
  /// cesium_man↔biped), narrow enough that no limb turns inside out. With the two segments'
  /// surfaces as a third term, γ = 0.5 (bone_axis_rotation.h): the piece-wise baseline turns each
  /// pair by its surfaces, and Eq. 6.5 without them lost to it on ε at u = ½ on 4 of the 8 test
  /// pairs (morph --simplify; with them, 2: quadruped↔fox 0.3544 against 0.3531, fox↔cesium_man
  /// 0.5309 against 0.4993 before its first attempt had the child twist). γ = 1 measured the same
  /// count; 0.2 half the gain on cesium_man↔biped.
  BoneAxisOptions boneAxis{.gamma = 0.5, .window = std::numbers::pi / 4};
  RootRotationOptions rootRotation;
  bool piecewise = false;    // the piece-wise baseline instead of Alg. 6
  EmbedOptions merge = mergeEmbedOptions();  // the progressive embedding that merges spheres (stage 3)
  DistortionRelaxOptions mergedRelax = mergedSphereRelax();  // each merged sphere as a whole afterwards
  BoundaryMergeOptions boundary;
  ExactAlignmentOptions exact;
  /// Edges longer than this (rad) are split before the exact alignment (edge_refinement.h); 0: off.
  double maxEdgeArc = 0.2;
  /// Weights tried per sphere for its children's loops (half way first, then bisection), >= 1.
  int weightTries = 3;
  /// When no weight's target loops get both sides through, the children's loops on the parent
  /// sphere may shrink about their shields' centres, each to no less than this share of its
  /// blended radii, in (0, 1] (1: never).
  double loopShrinkFloor = 0.3;
  /// Lay the shields out before the exact alignment (shield_layout.h): each side's to its
  /// geometric directions before the rigid alignment, both half way after it — when the
  /// alignment without it fails (Alignment::layout says which went through).
  bool layout = true;
  ShieldLayoutOptions shieldLayout;
  /// With the layout, each side's shields then turned to their loops' 3D twist
  /// (sphere/shield_untwist.h), the root's too: once laid out, a root's shields sit at their
  /// geometric directions, where the 3D loop carried onto the sphere is meaningful.
  bool untwist = true;
  ShieldUntwistOptions shieldUntwist{.root = true};
  /// Each boundary's common loop follows the parent sphere — A's and B's loops there matched by
  /// the turn that Eq. 6.5's loop term alone chooses, over the whole circle — and the child
  /// sphere takes the twist between that and its own turn (AlignedPair::childTwist) — when the
  /// alignment without it fails (Alignment::childTwist says which went through). Without it, the
  /// parent sphere's loops must turn by that twist about their own centres, between shields that
  /// can lie a hair apart. Both modes try it (alignCharacters lists the attempts).
  bool childTwist = true;
  /// Each leaf pair's tips, half way between them after its loop is aligned (tip_alignment.h).
  bool alignTips = true;
  TipAlignmentOptions tips;
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

/// One character's sphere of one pair.
struct AlignedSphere {
  MergedSphere merged;  // after merging, in its own sphere frame: the "before" of the alignment
  std::vector<int> mergedJoints;     // the joints of merged.mergedSegments
  Mat3 rotation = Mat3::Identity();  // rigid alignment: frame point = rotation · merged point (A: identity)
  /// After the exact alignment, in the pair's frame: merged's mesh with the other side's boundary
  /// vertices inserted on its boundary edges (vertices from merged.sphere.vertexSource.size() on,
  /// vertexSource −1, described by `inserted`).
  SegmentSphere aligned;
  std::vector<int> vertexSegment;  // per vertex of `aligned`, as MergedSphere::vertexSegment
  std::vector<BoundaryPoint> inserted;
  ExactAlignmentStats exact;
  ShieldLayoutStats layoutOwn;      // its shields to their geometric directions (own frame)
  ShieldLayoutStats layoutHalfway;  // … then half way to the other side's (pair's frame)
  ShieldUntwistStats untwist;       // its shields turned to their 3D twist after the first layout
  int refined = 0;  // edges split: before the exact alignment, by it, and by the tips' move
};

struct AlignedPair {
  AlignedSphere a, b;
  /// Eq. 6.5, with its surface term (BoneAxisOptions::gamma), at the rotation used (non-root
  /// pairs; also for the piece-wise baseline, where φ is not searched), Eq. 6.1 (mean arc², rad²)
  /// for the root pair.
  double cost = 0;
  double boneAxisAngle = 0;      // φ of R⊥ (rad); 0 for the root pair and the piece-wise baseline
  bool boneAxisDetermined = false;
  /// Where its children's loops went on this pair's spheres: 0 at A's, 1 at B's (½: half way).
  double parentWeight = 0.5;
  /// Its parent boundary's loop on the parent's spheres: the share of the blended loop's radii it
  /// was shrunk to (1: not; AlignOptions::loopShrinkFloor).
  double shieldShrink = 1;
  /// With the child twist (Alignment::childTwist): the turn of B's parent loop, about the bone
  /// axis on this pair's child sphere, that matches it to A's as the parent sphere has them (rad;
  /// each side's loop then moves half of it); 0 otherwise.
  double childTwist = 0;
  TipAlignmentStats tip;         // leaf pairs (AlignOptions::alignTips)
  double boundaryGap = 0;        // rad, over this pair's parent boundary on both spheres
  bool boundaryOrderKept = true;
};

struct Alignment {
  bool piecewise = false;
  Similarity placement;  // B's bind space into A's, as given (R_pat's R; the morph places B by it)
  bool layout = false;  // whether the shields were laid out (only when the alignment without failed)
  bool untwisted = false;  // whether they were also untwisted (AlignOptions::untwist)
  bool childTwist = false;  // whether the children's spheres took the twist (AlignOptions::childTwist)
  /// Why each attempt before the one that went through failed, in order (alignCharacters).
  std::vector<std::string> failedAttempts;
  /// R⊥'s search window about R_pat that went through (rad; π: the whole circle, when the
  /// geometric twist could not be reached; see alignCharacters).
  double boneAxisWindow = std::numbers::pi;
  MajorPairs major;
  std::vector<AlignedPair> pairs;  // in MajorPairs::pairs order
  int invertedAfterMerge = 0;
  int invertedAfterAlignment = 0;
  double boundaryGapMax = 0;  // rad
  bool boundaryOrderKept = true;
  double seconds = 0;
};

/// Merges and aligns the spheres of `pa` (character A's hierarchical parameterization) and `pb`
/// (B's) by `major` (validateMajorPairs on the same segmentations); `placement` takes B's bind
/// space to A's (placementOfB on the same pairs). Progress: stages "merge A", "merge B", "align"
/// (fraction of pairs). Throws InputError for a single-sphere
/// parameterization or major pairs that do not fit the parameterizations; InvariantError if an
/// invariant breaks.
Alignment alignCharacters(const SphereParameterization& pa, const SphereParameterization& pb, const MajorPairs& major,
                          const Similarity& placement, const AlignOptions& options = {}, const ProgressFn& progress = {});

}  // namespace sm
