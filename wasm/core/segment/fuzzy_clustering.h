// Katz & Tal's k-way iterative fuzzy clustering on the dual graph ("Hierarchical mesh
// decomposition using fuzzy clustering and cuts", SIGGRAPH 2003, §3.2-3.3), adapted to
// skinning as the reference does (§4.2): the probabilities also carry the deforming compliance.
//
// Clusters are groups of joints (the segments; k = the joints that own triangles). With Dist the
// combined geodesic + angular distance of the dual graph (dual_graph.h, shortest paths):
//  1. representatives: rep_j = the triangle of largest compliance to j (ties: lower index);
//  2. probabilities: P_j(t) ∝ c_j(t)^γ / (Dist(t, rep_j) + d0), normalised over j. Katz & Tal use
//     P_j ∝ 1 / Dist(t, rep_j); the factor c_j^γ (compliance, γ = `complianceExponent`) keeps
//     skinning the main signal and makes P_j zero where j deforms nothing, and the offset d0
//     (`distanceOffset`, about one dual arc) keeps P finite at the representative;
//  3. representatives re-chosen: rep_j = argmin over candidates x of Σ_t P_j(t) · Dist(t, x),
//     candidates being the current representative and the `candidates` triangles of largest
//     P_j (Katz & Tal minimise over every triangle with all-pairs distances; the candidates keep
//     it to k · candidates shortest-path searches per iteration, and keeping the current
//     representative among them makes the objective non-increasing);
//  4. repeat 2-3 until no representative changes (at most `maxIterations` re-choices).
// Shortest paths run over the whole dual graph but stop once every triangle where the cluster
// has compliance is reached, so the cost follows the clusters' supports, not k · F.
#pragma once

#include <vector>

#include "segment/compliance.h"
#include "segment/dual_graph.h"

namespace sm {

struct FuzzyClusteringOptions {
  int maxIterations = 10;           // re-choices of the representatives, >= 0
  double complianceExponent = 2.0;  // γ >= 0 (0: Katz & Tal's distance-only probabilities)
  double distanceOffset = 1.0;      // d0 > 0, in combined-distance units (one mean dual arc ≈ 1)
  int candidates = 8;               // per cluster and iteration, >= 1
};

struct FuzzyClustering {
  std::vector<int> representative;  // per cluster, a triangle (-1: no compliance anywhere)
  /// P_j(t), stored where c_j(t) > 0 (same rows as the compliance); each row sums to 1.
  SparseTriangleValues probability;
  std::vector<int> label;  // per triangle, the cluster of largest probability (ties: lower), -1 if none
  int iterations = 0;      // re-choices done
  bool converged = false;  // the last re-choice changed no representative
};

/// Clusters the triangles of `graph` into k clusters. `compliance`: per triangle, the compliance
/// of each cluster (groups 0 .. k-1, values > 0). Cost: O(iterations · candidates · Σ_j |S_j| log F)
/// for supports S_j (the triangles where c_j > 0).
FuzzyClustering fuzzyClusterKWay(const DualGraph& graph, const SparseTriangleValues& compliance, int k,
                                 const FuzzyClusteringOptions& options = {});

}  // namespace sm
