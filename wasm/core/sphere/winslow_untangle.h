// Untangling a spherical embedding with some vertices held: the regularized Winslow energy of
// Garanzha, Kaporin, Kudryavtseva, Protais, Ray and Sokolov ("Foldover-free maps in 50 lines of
// code", 2021), on the sphere.
//
// Moving loops of an embedding to given points and the rest by a smooth field folds triangles
// where the field shears faster than the mesh is fine. A barrier (distortion_relax.h) cannot
// start from there, and a flow that keeps the mesh bijective at every step gets stuck behind one
// sliver. This pass accepts folded triangles and removes them: it minimizes, over the free
// vertices,
//
//   E_ε = Σ_t  A_t · (‖J‖² + λ (D² + 1)) / χ(D, ε),   χ(D, ε) = (D + √(ε² + D²)) / 2,
//
//  - J: the linear map from the triangle's rest shape to its chord triangle (its three unit
//    vectors), so ‖J‖² needs no chart;
//  - D = det(a, b, c) / (2 A_t): smooth, of the orientation's sign, 0 exactly when the spherical
//    triangle degenerates (1 at rest);
//  - A_t: the rest area. Rest shapes are the chord triangles of a given bijective embedding
//    (typically the sphere before the move); one below areaFloor of the mean becomes an
//    equilateral one of that area.
// χ > 0 for every D, so E_ε is finite on folded triangles; as ε → 0 it becomes a barrier to them.
// Each round minimizes E_ε by L-BFGS over the free vertices' tangent coordinates (x =
// normalize(p + E u), re-based every round), then shrinks ε by the paper's rule (by the energy's
// progress and the most folded triangle's D), but not below epsilonDecay of what it was. The first
// ε is capped (maxEpsilon).
//
// Held vertices never move, so a folded triangle whose corners are all held stays folded: the
// caller refines it first (edge_refinement.h). Success is decided by the exact predicate
// (sphere_check.h).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "sphere/sphere_param.h"

namespace sm {

struct WinslowUntangleOptions {
  double areaWeight = 1;     // λ >= 0
  double areaFloor = 1e-2;   // in [0, 1)
  int maxRounds = 40;        // >= 1: ε updates
  /// ε starts at 0.2·|min det J| but at most this (> 0): a large ε makes E_ε the Dirichlet energy,
  /// which on the sphere (no fixed outer boundary) shrinks the free regions instead of unfolding
  /// them (measured: alpaca's root, 442 folded, left 213 at ε = 1, 113 at 0.2).
  double maxEpsilon = 0.2;
  /// ε shrinks by at most this factor per round (in (0, 1]): after a round that lowers E_ε
  /// hundredfold the rule would take it to 1/20 at once, and the barrier would freeze the folds
  /// left (alpaca's root: 0.3 untangled both sides, the rule alone one).
  double epsilonDecay = 0.3;
  int iterationsPerRound = 500;  // >= 1: L-BFGS iterations at one ε
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

struct WinslowUntangleResult {
  bool bijective = false;  // isBijective at the end
  int invertedBefore = 0;
  int invertedAfter = 0;
  int rounds = 0;
  int iterations = 0;  // L-BFGS iterations, all rounds
};

/// `rest` (size V, a bijective embedding of the same triangles) gives the shapes to keep;
/// `held[v]` (size V) keeps vertex v where it is. Stops as soon as the sphere is bijective.
/// Cost: O(F) per L-BFGS iteration and per line-search trial.
WinslowUntangleResult untangleWinslow(SegmentSphere& sphere, const std::vector<Vec3>& rest,
                                      const std::vector<uint8_t>& held, const WinslowUntangleOptions& options = {});

/// (‖J‖² + λ (D² + 1)) / χ(D, ε) of one triangle of unit vectors, `now`, against its rest shape
/// `rest` (counter-clockwise, not a sliver): the term above without its weight. 2 + 2λ at rest
/// as ε → 0.
double winslowEnergy(const std::array<Vec3, 3>& rest, const std::array<Vec3, 3>& now, double areaWeight, double epsilon);

}  // namespace sm
