// The correspondence relaxation of the aligned spheres, before they are overlaid (issue 6).
//
// What the morph sees of an alignment is its relative map: a point of A's surface goes to the
// point of B's surface at the same place on the pair's sphere. The exact alignment pulls each
// side's loops to the common ones and leaves each side's own map anisotropic there, in its own
// way; where the two sides' anisotropies disagree, the relative map shears and turns, and the
// bind-pose morph folds: a linear blend u·I + (1 − u)·M folds exactly when M has negative real
// eigenvalues, a turn of over ~125° at anisotropy 10 (a pure turn never folds). Relaxing each
// side alone for its own distortion does not remove that: it is the relative map that must be
// faithful.
//
// Per major pair, this moves the free vertices of one side on the sphere — the finer side, the
// one with more own triangles — with the other side fixed, minimizing
//
//   E = Σ_t  C(M_t) + λ·(a_t + 1/a_t) + w_fold·((τ − m_t) / τ)²   (the last where m_t < τ)
//
//  - M_t: the linear map from t's 3D triangle to its image, the triangle of the points of the
//    other side's surface at t's corners' places on the sphere (B placed in A's frame);
//  - C = (σ1² + σ2²) / (2·σ1·σ2), the MIPS distortion of M_t; a_t = det M_t / k, k the pair's
//    image area per own area; an image that faces against the other surface costs `flipCost`;
//  - m_t: t's fold margin in the morph (morphFoldMargin, morph_metrics.h: negative where it
//    folds), the least over the overlay pieces below.
//
// The morph term looks at the overlay's pieces themselves: every piece of a moving triangle t and
// a fixed triangle g carries one linear map, t's corners to where g's own map (extrapolated)
// puts them, so the term tries t against every g that it overlaps (a walk from the g's of its
// corners across the edges of g that reach into t). The chord image alone said that the folds
// fell by half where the overlay's did not move. Both sides are refined to short arcs before
// this (AlignOptions::maxEdgeArc), so the finer side is not finer everywhere: on quadruped↔fox,
// most of the moving triangles that still fold overlap four or more of the other side's; trying
// only the g's at t's corners and centre left 1 150 most inverted (unsimplified), all of them 1 015.
//
// Vertex by vertex: a finite-difference gradient in a tangent chart, a step along it halved
// until E decreases; where the vertex's triangles fold, also samples about it (`foldSamples`
// directions at five distances), keeping the lowest E, since the fold term has narrow minima
// that the gradient does not find. Measured, not hoped: the relaxation stops in a local minimum
// with folds left, so it lowers the figure but does not make it 0; and moving the coarser side,
// or both, does worse (alternating sides, quadruped↔fox went from about 700 to 2 117 most
// inverted; the two sides' counts of the same folds disagreed, likely because a fine triangle's
// map extrapolated to a coarse triangle's corners is far less accurate than the other way).
//
// Invariants (checked): the boundaries never move (loop vertices, the other side's inserted
// vertices, representative copies, the cap), so they still coincide; every
// triangle of the moving sphere stays strictly counter-clockwise by the exact predicate and
// keeps the shape margin (kernel_search.h), so it stays bijective; every free vertex stays inside
// the other side's own triangles. The figure that this serves is the morph's (morph_metrics.h):
// the relaxation is measured by it, not by its own energy.
//
// Cost: O(sweeps · F · walk length).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "align/hierarchical_alignment.h"
#include "pairing/placement.h"

namespace sm {

struct CorrespondenceRelaxOptions {
  bool enabled = true;
  /// >= 0. Most pairs ran into 12 with E still falling; 40 lets them settle (quadruped↔fox
  /// gives the same at 120). Measured before the overlap walk and `foldSamples`, unsimplified,
  /// most inverted / ε(½), hierarchical: quadruped↔fox 1 291 / 0.3595 at 12, 1 150 / 0.3554 at
  /// 40; cesium_man↔biped 2 751 / 0.3692, 2 658 / 0.3623; horse↔deer 4 013 / 0.3754, 3 795 /
  /// 0.3716; about 4 s more on quadruped↔fox.
  int maxSweeps = 40;
  double areaWeight = 1;     // λ >= 0
  /// The morph term: w_fold · ((τ − m) / τ)² where the fold margin m (morphFoldMargin) of a
  /// triangle against any piece it was tried on is below τ; m < 0 is a fold.
  double foldCost = 4;       // w_fold >= 0
  double foldMargin = 0.25;  // τ in (0, 1]
  double flipCost = 100;     // >= 0
  double step = 0.25;        // first step: this share of the vertex's shortest arc, in (0, 0.5]
  double tolerance = 1e-3;   // stop when a sweep lowers E by less than this fraction
  /// A vertex is visited again only after it or a neighbour moved more than this share of its
  /// shortest arc.
  double settled = 1e-3;
  /// det(x, p, q) >= margin · (longest chord)² (or no worse than before), as kernel_search.h.
  /// cesium_man↔biped, simplified, most inverted / ε: 1e-2 347 / 0.390, 1e-3 323 / 0.389, 1e-5
  /// 317 / 0.390 (a needle there first showed the overlay's shared-trace case, sphere_overlay.h).
  double margin = 1e-3;
  /// Where a vertex's triangles fold: this many directions (>= 0; 0: none) at 0.1, 0.2, 0.35, 0.5
  /// and 0.7 of its shortest arc, tried after the gradient step. Quadruped↔fox, unsimplified,
  /// most inverted: 0 → 1 015, 8 → 778, 16 → 721, 32 → 709, 64 → 726 (692 at 16 since
  /// morphFoldMargin finds its least exactly); turning the directions otherwise moves these by
  /// about ±50. Relaxation time there: 6.3 s before the overlap walk and the samples, 17 s now;
  /// on the page's default pair (biped↔quadruped by Hips and Head) 5.3 s → 34 s. Within that spread, neither distances out to 1.2 of the
  /// arc nor sampling where a triangle is only near a fold (m < τ) did better.
  int foldSamples = 16;
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

struct CorrespondenceRelaxStats {
  int side = -1;  // 0: A's sphere moved, 1: B's; −1: not run
  int freeVertices = 0;
  int sweeps = 0;
  double energyBefore = 0, energyAfter = 0;  // E over the moving side's own triangles
  int foldsBefore = 0, foldsAfter = 0;       // own triangles with a fold margin below 0
  double seconds = 0;
};

/// The vertices that stay where they are: every one that is not an own vertex off the loops
/// (loop and inserted vertices, representative copies, the cap, any corner of a shield or cap
/// triangle).
std::vector<uint8_t> fixedVertices(const SegmentSphere& s);

/// Relaxes `pair`'s correspondence (its spheres as alignCharacters left them), B placed in A's
/// frame by `placement`. `progress` (may be empty) gets the share of `maxSweeps` done after every
/// sweep. InvariantError if the moving sphere is not bijective at the end.
CorrespondenceRelaxStats relaxCorrespondence(AlignedPair& pair, const Similarity& placement,
                                             const CorrespondenceRelaxOptions& options = {},
                                             const std::function<void(double)>& progress = {});

/// A copy of `alignment` with every pair relaxed in turn (what the morph overlays), each pair's
/// stats appended to `stats` (may be null). `progress` gets the share of all pairs done.
Alignment relaxAlignment(const Alignment& alignment, const CorrespondenceRelaxOptions& options = {},
                         std::vector<CorrespondenceRelaxStats>* stats = nullptr,
                         const std::function<void(double)>& progress = {});

}  // namespace sm
