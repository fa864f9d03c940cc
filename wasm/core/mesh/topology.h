// Topology of a triangle soup over shared vertex indices: connected pieces, boundary loops
// (holes), non-manifold edges and genus.
#pragma once

#include <array>
#include <vector>

#include "common/math.h"

namespace sm {

struct TopologyReport {
  int vertices = 0;            // vertices used by at least one triangle
  int edges = 0;               // undirected edges
  int triangles = 0;
  int pieces = 0;              // connected components (through shared vertices)
  int holes = 0;               // boundary loops
  int boundaryEdges = 0;       // edges with exactly one triangle
  int nonManifoldEdges = 0;    // edges with three or more triangles
  int inconsistentEdges = 0;   // two triangles traversing an edge in the same direction
  int nonManifoldVertices = 0; // vertices whose triangles do not form one fan
  int unusedVertices = 0;      // vertex indices no triangle references
  int eulerCharacteristic = 0; // V - E + F over used vertices
  /// Sum over pieces of (2 - chi_p - holes_p) / 2: the genus of an orientable manifold mesh.
  /// Meaningless (and reported as computed) where the mesh is non-manifold.
  int genus = 0;
  /// Triangles of the largest piece; piece of every triangle (0 = largest piece first).
  int largestPieceTriangles = 0;
  std::vector<int> trianglePiece;

  bool closed() const { return boundaryEdges == 0; }
  bool manifold() const {
    return nonManifoldEdges == 0 && nonManifoldVertices == 0 && inconsistentEdges == 0;
  }
  /// One closed, manifold, orientable, genus-0 piece: what the method needs.
  bool isSphere() const { return pieces == 1 && closed() && manifold() && genus == 0; }
};

/// Cost: O(F log F).
TopologyReport analyzeTopology(int vertexCount, const std::vector<std::array<int, 3>>& triangles);

}  // namespace sm
