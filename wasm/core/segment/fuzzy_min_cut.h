// The exact boundary between a child and its parent by a minimum cut inside their fuzzy region
// (Katz & Tal, "Hierarchical mesh decomposition using fuzzy clustering and cuts", SIGGRAPH 2003,
// §3.4; reference §4.2), adapted to skinning.
//
// Inside the parent's remaining region (`available`), with q(t) the probability that triangle t
// belongs to the child's subtree (fuzzy_clustering.h) and f the cut field (zero where the
// child's and the parent's weights cross, positive on the child's side):
//  - fuzzy region C: triangles with |q - (1 - q)| <= ε (Katz & Tal: the two probabilities within
//    ε), plus every triangle within the fuzzy radius of the weight crossing (the caller's
//    `crossingDistance`; so C contains the crossing), plus triangles where the probabilities and
//    the weights disagree on the side (q > 1/2 but f's mean <= 0 or the reverse);
//  - terminals: the child side A = available triangles outside C with q > 1/2 and the child's
//    representatives (glued to the source), the parent side B = every other triangle outside C, other segments included (glued
//    to the sink, so the child never reaches the parent's other loops);
//  - capacities on the dual arcs of C (and from C to A and B), between triangles t and u across
//    a mesh edge of length ℓ, with f̄ a triangle's mean of f:
//      cap = ℓ · 1 / (1 + λ · ang / mean ang) · (τ + |f̄(t) + f̄(u)| / 2)
//    Katz & Tal's angular term (λ = `crease`, ang from dual_graph.h: large across concave
//    creases, so cuts prefer them) times a weight term that is cheapest where the weights cross
//    (τ = `crossingFloor`). The triangle means, not the edge's end values, make the term small
//    also where weights jump from one vertex ring to the next (|f| = 1 at every vertex, but the
//    two triangles straddling the jump have means of opposite sign); on a smooth ramp both agree.
//    The length ℓ makes the cost independent of the tessellation.
//  - the child's representatives (optional `childCore`) in C on the child's side of the weights
//    are glued to the source by an arc no cut can pay.
//  - minimum cut by push-relabel (push_relabel.h): C's triangles on the source side join A.
#pragma once

#include <cstdint>
#include <vector>

#include "character/character.h"
#include "segment/dual_graph.h"

namespace sm {

struct FuzzyCutOptions {
  double epsilon = 0.2;         // Katz–Tal ε: fuzzy where |P_child - P_other| <= ε, in [0, 1]
  double crease = 1.0;          // λ >= 0: Katz–Tal's angular term (0: no crease preference)
  double crossingFloor = 0.05;  // τ > 0: the weight term's floor (weight units)
  double crossingRadius = 1.5;  // C holds the triangles within this combined dual distance of the
                                // weight crossing (≈ arcs), >= 0
};

struct FuzzyCutInput {
  const Mesh* mesh = nullptr;
  const DualGraph* graph = nullptr;                 // of `mesh`
  const std::vector<uint8_t>* available = nullptr;  // per triangle: the parent's remaining region
  const std::vector<double>* childProbability = nullptr;  // per triangle, q in [0, 1]
  const std::vector<double>* field = nullptr;             // per vertex, f
  const std::vector<double>* crossingDistance = nullptr;  // per triangle, dual distance to the crossing
  /// Optional, per triangle: the child's representatives (fuzzy_clustering.h). Those in C on the
  /// child's side of the weights are glued to the source, so a child that lies wholly in C
  /// still has a core.
  const std::vector<uint8_t>* childCore = nullptr;
};

struct FuzzyCut {
  std::vector<uint8_t> fuzzy;      // per triangle, C
  std::vector<uint8_t> childSide;  // per triangle: A plus C's source side (available ones only)
  int fuzzyTriangles = 0;
  double cutCapacity = 0;  // the minimum cut's value
  bool solved = false;     // false: no triangle of A (nor a core) or none of B borders C
};

/// The minimum cut between the child and the parent. Cost: one push-relabel max flow on C's dual
/// graph plus O(F).
FuzzyCut minCutInFuzzyRegion(const FuzzyCutInput& in, const FuzzyCutOptions& options = {});

}  // namespace sm
