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
// Kept: every seam of either side (where a vertex's corners differ in material, UVs or normal;
// a crease between flat-shaded triangles is no seam, sameCornerAttributes), exactly as it was. A
// vertex on a seam goes only along it, into a neighbour on it, where on each side whose seam it is
// on the seam runs straight through it between two neighbours and it is no vertex of that side's
// mesh: it lies inside one of that mesh's edges, whose attributes are linear along it, and the
// edge's ends stay. Most of the overlay's seam vertices are such, where the other
// side's edges cut a seam; keeping them all left the mesh two to seven times larger, in slivers
// along the seams that folded in the morph (cesium_man↔biped, hierarchical: 41 120 triangles and
// 54 most inverted, against 14 518 and 9). Also kept: the link condition (the mesh stays closed,
// manifold, genus 0); no triangle turns by more than `maxNormalTurn` or degenerates on either side.
// Where u's triangles lie across a crease of a side (in flat-shaded triangles of more than one
// normal), the quadrics do not bound what replaces them: a fan from v over the crease can cut it
// (deer↔husky's A side reached 0.331 % of its diagonal so). There the collapse is also checked
// against the surfaces, as the slides are (FoldSlider::keepsWithin, within slideMaxError).
// Crossing the creases of the flat-shaded Quaternius animals, simplified, hierarchical, most
// inverted / triangles, with every crease a seam → now: alpaca↔horse 84 / 14 358 → 28 / 9 814,
// deer↔husky 130 / 14 170 → 45 / 9 852.
//
// Folds (issue 6, item 5): a triangle folds when, somewhere along the bind-pose morph, it turns
// against the blend of its two ends' normals (morph_metrics.h). Where the overlay is exact, that
// is the correspondence's doing, not the triangulation's: every piece of one A triangle and one B
// triangle carries the same linear map between the two, and whether u·I + (1 − u)·M folds does
// not depend on the piece's shape (measured on cesium_man↔biped: the folding triangles turn their
// tangent frame by 90–180° with an anisotropy of 10–100). A collapse, though, averages such maps,
// and can fold a triangle that was not folding: no collapse may leave more folding triangles
// around its vertex than before. Then repair sweeps try, on each triangle still folding, the
// collapse of one of its edges (within the same bounds) where that leaves fewer folds. Then, on
// the simplified mesh, the vertices of the triangles still folding slide along the surfaces, and
// their edges flip (fold_slide.h): there the correspondence itself changes.
//
// And again, in rounds: the next round's collapses and repairs start from the slid mesh, where
// folds that no collapse could take away before may now go, and its slides from there. The
// quadrics are carried through, so they still measure the overlay's planes; the slid triangles
// are off those planes, though, by up to the slides' bound, and a collapse there could add its own
// error to theirs unseen (the default pair's A side reached 0.205 % of its diagonal in three
// rounds). So from the second round on every collapse is also checked against the surfaces as
// the slides are (FoldSlider::keepsWithin), within slideMaxError. Simplified, hierarchical, most
// inverted with one round → with rounds (folding anywhere after each round):
//  - cesium_man↔biped 9 → 0 (1, 0); quadruped↔fox 1 → 0 (4, 0);
//  - fox↔husky 123 → 58 (172, 133, 122, 113, 109, 108); horse↔deer 73 → 61 (122, 114, 113);
//  - quadruped↔hexapod 686 → 502 (1 072, 958, 935, 931);
//  - the default pair (biped↔quadruped by Hips and Head) 782 → 693 (1 156, 1 078, 1 074), its
//    slides 9.8 s → 17 s natively;
//  - ε(½) down by up to .046 (fox↔husky .5016 → .4562); Hausdorff at most 0.175 % of the diagonal.
// After the last round, if its slides changed the mesh, one more pass of collapses and repairs
// (checked against the surfaces) takes away what they left removable: where the first round's
// slides take every fold away, the rounds end there, and without it the mesh stays as the first
// round's collapses left it (quadruped↔fox: 14 380 triangles, against 14 002 after the pass).
#pragma once

#include "pairing/placement.h"
#include "remesh/common_mesh.h"
#include "remesh/fold_slide.h"

namespace sm {

struct SimplifyOptions {
  double maxError = 0.002;     // of each side's bounding-box diagonal, > 0
  double maxNormalTurn = 1.0;  // rad, in (0, π): how far a triangle's normal may turn per collapse
  /// No collapse adds a triangle that folds in the morph (inverted at some u in (0, 1) with B
  /// placed, morph_metrics.h), and afterwards up to repairSweeps sweeps collapse edges of the
  /// triangles that still fold, within the same bounds, where that leaves fewer folds.
  bool keepMorphUnfolded = true;
  int repairSweeps = 4;  // >= 0
  /// Then, with keepMorphUnfolded, the vertices of the triangles that still fold slide along
  /// either side's surface, and their edges flip (fold_slide.h), for this many sweeps (0: none),
  /// within maxNormalTurn and slideMaxError of the diagonal, in (0, maxError]: a quarter of the
  /// budget is kept back, as the slides hold the bound on their own samples of the surface and
  /// the figure samples the character's mesh. When they came, simplified, most inverted before →
  /// after, hierarchical / piece-wise: cesium_man↔biped 238 → 130 / 442 → 209, quadruped↔fox
  /// 76 → 20 / 68 → 26, fox↔husky 1 243 → 754 / 1 328 → 756; ε(½) up by at most 0.0014.
  int slideSweeps = 8;
  double slideMaxError = 0.0015;
  /// With the slides: vertices of triangles that still fold are also tried removed
  /// (FoldSlideOptions::removals).
  bool slideRemovals = true;
  /// And of those on a straight seam (FoldSlideOptions::seamRemovals).
  bool slideSeamRemovals = true;
  /// >= 1: at most this many rounds of collapses, repairs and slides, while the slides lower the
  /// folds. A slide moves the correspondence where no collapse undid a fold, and the collapses of
  /// the next round start from there.
  int rounds = 8;
  /// In (0, 1): the rounds stop after one that took away less than this share of the folds it
  /// started with.
  double minRoundGain = 0.01;
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

struct SimplifyStats {
  int trianglesBefore = 0, trianglesAfter = 0;
  int verticesBefore = 0, verticesAfter = 0;
  int seamVertices = 0;  // on a seam of either side before (they go only along it)
  int foldsRepaired = 0;  // edges collapsed by the repair sweeps
  FoldSlideStats slid;    // the slides and flips of every round (fold_slide.h): folds before the first, after the last
  int rounds = 0;
  std::vector<int> roundFolds;  // triangles folding after each round's slides
  int finalCollapses = 0;       // triangles the pass after the last round took away
  int foldsAfter = 0;           // triangles folding at the end (with keepMorphUnfolded)
  double seconds = 0;
};

/// Simplifies `mesh` in place (see above); `pa`, `pb` carry the sides' attributes, `placement`
/// puts B in A's frame for the morph (Alignment::placement). `progress` (may be empty) gets the
/// share done: 0.5 after the collapses, then the slides' (fold_slide.h) in the second half.
/// Cost: O(F log F).
SimplifyStats simplifyCommonMesh(CommonMesh& mesh, const SphereParameterization& pa, const SphereParameterization& pb,
                                 const Similarity& placement, const SimplifyOptions& options = {},
                                 const std::function<void(double)>& progress = {});

}  // namespace sm
