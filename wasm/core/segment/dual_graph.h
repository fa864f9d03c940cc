// The dual graph of a triangle mesh with Katz & Tal's distances (reference §4.2; Katz & Tal,
// "Hierarchical mesh decomposition using fuzzy clustering and cuts", SIGGRAPH 2003).
//
// Nodes are triangles, arcs join triangles sharing an edge. Each arc carries
//  - the geodesic distance: centroid -> shared-edge midpoint -> centroid (bind-space units);
//  - the angular distance η (1 - cos α), α the angle between the two normals, η = 1 across a
//    concave edge and `convexEta` across a convex one (cuts prefer concave creases);
//  - the combined distance δ·geod/mean(geod) + (1-δ)·ang/mean(ang), δ = `geodesicShare`.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "character/character.h"

namespace sm {

/// Neighbour of every triangle across its edge (corner k -> corner k+1), -1 where the edge is a
/// boundary or non-manifold. Cost: O(F log F).
std::vector<std::array<int, 3>> triangleNeighbors(const std::vector<std::array<int, 3>>& triangles);

struct DualGraphOptions {
  double geodesicShare = 0.5;  // δ in [0, 1]
  double convexEta = 0.1;      // η for convex edges, in (0, 1]
};

struct DualGraph {
  std::vector<std::array<int, 3>> neighbor;   // as triangleNeighbors
  std::vector<std::array<double, 3>> geodesic;  // per triangle edge k (0 where no neighbour)
  std::vector<std::array<double, 3>> angular;
  std::vector<std::array<double, 3>> distance;  // combined
  std::vector<std::array<uint8_t, 3>> concave;  // 1 if the edge is concave
  double meanGeodesic = 0, meanAngular = 0;
};

/// Builds the dual graph. Degenerate (zero-area) triangles get a zero normal: angular distance 0.
/// Cost: O(F log F).
DualGraph buildDualGraph(const Mesh& mesh, const DualGraphOptions& options = {});

/// Multi-source Dijkstra over the combined distance, only through triangles with allowed[t] set;
/// stops at maxDistance (farther triangles get +infinity). Cost: O(F log F).
std::vector<double> dualDistances(const DualGraph& graph, const std::vector<int>& sources,
                                  const std::vector<uint8_t>& allowed, double maxDistance);

}  // namespace sm
