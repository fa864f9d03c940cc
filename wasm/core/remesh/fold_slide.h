// The last repair of the simplified common mesh's folds (issue 6, item 5): a vertex of a triangle
// that still folds slides along one side's surface, or one of its edges flips, or a vertex of it
// goes and its ring is triangulated anew.
//
// Collapses and flips (common_simplify.h) only choose which samples of the overlay's
// correspondence the mesh keeps; where every choice folds, the correspondence itself has to change
// there. A vertex of the common mesh is a point of A and a point of B: moving either point along
// its own surface keeps the vertex a point of both characters and changes only what it
// corresponds to.
//
// Per triangle that folds, per vertex, on each side where the vertex is on no seam of that side
// (on a seam of one side alone it still slides on the other: a move on one side leaves the other's
// corners as they are. On cesium_man↔biped most of the folding triangles' corners lie on the
// biped's seams; letting them slide on cesium_man took the most inverted from 130 to 54): the
// candidate places are the surface points nearest to the vertex moved in its tangent plane, in
// `directions` directions at 0.1, 0.2, 0.35, 0.5 and 0.7 of the distance to the nearest opposite
// edge of its triangles, and of their mean edge. The best one is taken if it beats the vertex's
// current place; then, while the triangle still folds, its edges are tried flipped. Best means
// the fewest folding triangles around (foldsInMorph), then the least Σ (τ − m)² over those with
// a fold margin m (morphFoldMargin) below τ = `margin`, so that a fold that no single move undoes
// can still be worked loose. A place or a flip is allowed only if, on each side:
//  - the surface there is reached from the vertex's own triangles without crossing a seam of that
//    side, so the vertex's corners keep continuous attributes (material, UVs, normal, colour;
//    a crease between flat-shaded triangles is crossed, sameCornerAttributes); no edge along a
//    seam flips;
//  - no triangle it changes degenerates on that side or turns against the surface under its
//    corners (their triangles' normals) by more than `maxNormalTurn`, or more than it already did;
//  - that side stays within `maxError` of its bounding-box diagonal, as hausdorffDistance samples
//    it. The changed triangles' samples (vertices, edge midpoints, centroids) are measured from the
//    surface exactly (surface_distance.h). Every point of the surface that they covered within the
//    bound, on a 4 × 4 grid per surface triangle and its centroid, must stay covered by them or by
//    the triangles about them. The grid is denser than the figure's samples because the figure
//    samples the character's own mesh, which the segmentation refined into this one: its samples
//    lie between these. fox↔husky's B side, simplified: 0.189 % with the figure's samples here,
//    0.138 % with the grid, against a bound of 0.15 %.
//
// Where neither took the triangle's fold away, each of its vertices v is tried removed: the ring
// of v (inside one sphere's triangles, at most `removalRing` vertices) is triangulated anew, the best way by the same measure (folds, then the penalty, summed over the
// new triangles: a least-cost triangulation of the ring polygon by dynamic programming, O(k³)),
// with each new triangle allowed as a slide's is on both sides, its corners those of the ring's
// vertices in v's triangles, no new edge an edge already, and taken if it beats v's triangles and
// keeps both sides within the bound. No place of v might unfold its triangles: where the
// correspondence twists about v, every place that undoes the fold in the morph turns one of them
// against the surface on one side (measured at the slides' plateau: 85 of alpaca↔horse's 92
// vertices whose folds some move lowered), but the ring alone may not twist. Simplified,
// hierarchical, most inverted without → with removals: the default pair 693 → 547,
// alpaca↔horse 28 → 19, deer↔husky 45 → 40, fox↔husky 52 → 39.
//
// A vertex v on a seam of a side is removed only where that seam runs straight through it, as a
// collapse along a seam needs (common_simplify.h): the corners differ across exactly two edges
// v–p and v–q, v is no vertex of that side's mesh and lies on the segment p–q. Then v, p and q lie
// on one edge of that mesh, the chord p–q is a piece of it and carries the seam and its
// attributes exactly: the chord is kept in the new triangulation (on both sides' seams, the same
// chord), each of the two sheets it cuts the ring into is triangulated on its own, and each
// sheet's triangles take the corners of its side of the seam. On the built-ins, whose planar UV
// atlas puts a seam along one edge in eight, the folding triangles' corners lie mostly on seams
// (the default pair: 400 of 758 folding triangles have no vertex off one); with these removals,
// the default pair's most inverted goes 551 → 519.
//
// Invariants: the mesh stays closed, manifold and genus 0 (a flip only where the new diagonal is
// not an edge already, a removal only where no new edge is); every vertex stays a point of both characters, at its corners'
// SurfacePoints of each side; both sides stay within the bound at every sample that was within it.
#pragma once

#include <functional>
#include <memory>
#include <span>

#include "pairing/placement.h"
#include "remesh/common_mesh.h"

namespace sm {

struct FoldSlideOptions {
  double maxError = 0.0015;    // of each side's bounding-box diagonal, in (0, 1)
  double maxNormalTurn = 1.0;  // rad, in (0, π)
  double margin = 0.25;        // τ in (0, 1]
  /// >= 1. The default pair (biped↔quadruped by Hips and Head), simplified: 16 left 2 281
  /// folding in 14 s natively, 8 left 2 296 in 9 s (before a vertex on one side's seam slid on
  /// the other and seam vertices went along straight seams: now 8 leave 1 148 in 9.7 s).
  int directions = 8;
  int sweeps = 8;              // >= 0: each visits the vertices of the triangles folding at its start
  /// Where neither a slide nor a flip took a triangle's fold away, each of its vertices is tried
  /// removed, its ring triangulated anew (see above), if the ring has at most `removalRing`
  /// vertices (>= 3; the search costs O(k³)).
  bool removals = true;
  int removalRing = 10;
  /// With removals: a vertex on a seam is tried too where the seam runs straight through it on
  /// every side it is a seam of (see above).
  bool seamRemovals = true;
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

struct FoldSlideStats {
  int foldsBefore = 0, foldsAfter = 0;  // triangles folding somewhere in the morph
  int slides = 0, flips = 0;            // vertex moves and edge flips taken
  int removals = 0;                     // vertices removed
  int seamRemovals = 0;                 // of them, on a seam
  /// Per vertex of the mesh as it came, its index after (−1: removed); empty if none was removed.
  std::vector<int> keptVertex;
  double seconds = 0;
};

/// Slides vertices of common meshes of one pair of characters (see above). The surfaces the slides
/// search (exact distances, the triangles' neighbours across seamless edges) are built once, for
/// every mesh slid: the simplification slides after each of its rounds (common_simplify.h).
class FoldSlider {
 public:
  /// `pa`, `pb`: the sides' parameterizations (their meshes are the surfaces); they must outlive
  /// the slider. Cost: O(F) in their triangles.
  FoldSlider(const SphereParameterization& pa, const SphereParameterization& pb);
  ~FoldSlider();
  FoldSlider(const FoldSlider&) = delete;
  FoldSlider& operator=(const FoldSlider&) = delete;

  /// Slides vertices of `mesh`, a common mesh of pa and pb; `placement` puts B in A's frame for
  /// the morph. `progress` (may be empty) gets the share of `sweeps` done, every 256 folding
  /// triangles. Cost: O(F) to set up, then per folding triangle O(directions · the surface
  /// triangles within reach of its vertices).
  FoldSlideStats slide(CommonMesh& mesh, const Similarity& placement, const FoldSlideOptions& options = {},
                       const std::function<void(double)>& progress = {});

  /// Whether the triangles `after` (vertex triples into x, side `side`'s positions: 0 for A, 1
  /// for B) may replace `before` within `bound` (a distance) of that side's surface, as a slide
  /// or a flip is checked (see above): the centroids and new edges of `after` lie within it, and
  /// every sample of the surface that `before` covered within it stays covered, by `after` or by
  /// `others` (the triangles about them).
  bool keepsWithin(int side, const std::vector<Vec3>& x, std::span<const std::array<int, 3>> before,
                   std::span<const std::array<int, 3>> after, std::span<const std::array<int, 3>> others, double bound);

 private:
  struct Surfaces;
  std::unique_ptr<Surfaces> surfaces_;
  const SphereParameterization &pa_, &pb_;
};

/// One slide of `mesh` with a slider built for it alone (FoldSlider).
FoldSlideStats slideFoldingVertices(CommonMesh& mesh, const SphereParameterization& pa,
                                    const SphereParameterization& pb, const Similarity& placement,
                                    const FoldSlideOptions& options = {},
                                    const std::function<void(double)>& progress = {});

}  // namespace sm
