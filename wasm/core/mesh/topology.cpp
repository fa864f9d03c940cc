#include "mesh/topology.h"

#include "mesh/disjoint_sets.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace sm {
namespace {

// A directed edge of a triangle, keyed by its undirected vertex pair.
struct HalfEdge {
  int lo, hi;     // undirected key (lo < hi)
  int from, to;   // direction as traversed by the triangle
  int triangle;
};

}  // namespace

TopologyReport analyzeTopology(int vertexCount, const std::vector<std::array<int, 3>>& triangles) {
  TopologyReport r;
  const int F = static_cast<int>(triangles.size());
  r.triangles = F;

  std::vector<uint8_t> used(vertexCount, 0);
  std::vector<HalfEdge> halfEdges;
  halfEdges.reserve(3 * static_cast<std::size_t>(F));
  for (int t = 0; t < F; ++t)
    for (int k = 0; k < 3; ++k) {
      int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      used[a] = 1;
      halfEdges.push_back({std::min(a, b), std::max(a, b), a, b, t});
    }
  r.vertices = static_cast<int>(std::count(used.begin(), used.end(), 1));
  r.unusedVertices = vertexCount - r.vertices;
  std::sort(halfEdges.begin(), halfEdges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.triangle < y.triangle;
  });

  // Pieces: triangles connected through shared vertices.
  DisjointSets pieces(vertexCount);
  for (const auto& t : triangles) {
    pieces.unite(t[0], t[1]);
    pieces.unite(t[0], t[2]);
  }

  // Edges and their multiplicities.
  std::vector<std::pair<int, int>> boundary;  // boundary edges (from, to)
  for (std::size_t i = 0; i < halfEdges.size();) {
    std::size_t j = i;
    while (j < halfEdges.size() && halfEdges[j].lo == halfEdges[i].lo &&
           halfEdges[j].hi == halfEdges[i].hi)
      ++j;
    const std::size_t n = j - i;
    ++r.edges;
    if (n == 1) {
      ++r.boundaryEdges;
      boundary.emplace_back(halfEdges[i].from, halfEdges[i].to);
    } else if (n == 2) {
      if (halfEdges[i].from == halfEdges[i + 1].from) ++r.inconsistentEdges;
    } else {
      ++r.nonManifoldEdges;
    }
    i = j;
  }

  // Holes: boundary loops. A boundary component that is one simple cycle is one hole; where
  // loops touch at a vertex the component holds as many loops as its cycle rank (E - V + 1);
  // an open boundary chain (possible only next to non-manifold or inconsistent edges) counts
  // as one hole.
  std::vector<int> holesPerRoot(vertexCount, 0);
  {
    DisjointSets loops(vertexCount);
    std::vector<int> degree(vertexCount, 0);
    for (auto [a, b] : boundary) {
      loops.unite(a, b);
      ++degree[a], ++degree[b];
    }
    std::vector<int> edgesOf(vertexCount, 0), verticesOf(vertexCount, 0);
    for (auto [a, b] : boundary) ++edgesOf[loops.find(a)];
    for (int v = 0; v < vertexCount; ++v)
      if (degree[v] > 0) ++verticesOf[loops.find(v)];
    for (int v = 0; v < vertexCount; ++v)
      if (degree[v] > 0 && loops.find(v) == v) {
        const int n = std::max(1, edgesOf[v] - verticesOf[v] + 1);
        r.holes += n;
        holesPerRoot[pieces.find(v)] += n;
      }
  }

  // Non-manifold vertices: the triangles around a manifold vertex form one fan (connected
  // through the edges at the vertex). Count vertices whose corners form several fans.
  {
    std::vector<int> cornerOffset(vertexCount + 1, 0);
    for (const auto& t : triangles)
      for (int k = 0; k < 3; ++k) ++cornerOffset[t[k] + 1];
    std::partial_sum(cornerOffset.begin(), cornerOffset.end(), cornerOffset.begin());
    std::vector<int> cornerTri(cornerOffset.back());
    std::vector<int> fill(cornerOffset.begin(), cornerOffset.end() - 1);
    for (int t = 0; t < F; ++t)
      for (int k = 0; k < 3; ++k) cornerTri[fill[triangles[t][k]]++] = t;
    std::vector<int> localParent;
    std::vector<std::pair<int, int>> spokes;  // (other vertex, local corner index)
    for (int v = 0; v < vertexCount; ++v) {
      int begin = cornerOffset[v], end = cornerOffset[v + 1];
      int n = end - begin;
      if (n <= 1) continue;
      localParent.resize(n);
      std::iota(localParent.begin(), localParent.end(), 0);
      auto find = [&](int x) {
        while (localParent[x] != x) x = localParent[x] = localParent[localParent[x]];
        return x;
      };
      spokes.clear();
      for (int c = 0; c < n; ++c) {
        const auto& t = triangles[cornerTri[begin + c]];
        for (int k = 0; k < 3; ++k)
          if (t[k] != v) spokes.emplace_back(t[k], c);
      }
      std::sort(spokes.begin(), spokes.end());
      for (std::size_t i = 1; i < spokes.size(); ++i)
        if (spokes[i].first == spokes[i - 1].first)
          localParent[find(spokes[i].second)] = find(spokes[i - 1].second);
      int fans = 0;
      for (int c = 0; c < n; ++c)
        if (find(c) == c) ++fans;
      if (fans > 1) ++r.nonManifoldVertices;
    }
  }

  // Per piece Euler characteristic, genus, sizes.
  std::vector<int> rootId(vertexCount, -1);
  std::vector<int> pieceV, pieceE, pieceF, pieceH;
  auto pieceOf = [&](int v) {
    int root = pieces.find(v);
    if (rootId[root] < 0) {
      rootId[root] = static_cast<int>(pieceV.size());
      pieceV.push_back(0), pieceE.push_back(0), pieceF.push_back(0);
      pieceH.push_back(holesPerRoot[root]);
    }
    return rootId[root];
  };
  for (int v = 0; v < vertexCount; ++v)
    if (used[v]) ++pieceV[pieceOf(v)];
  for (std::size_t i = 0; i < halfEdges.size(); ++i)
    if (i == 0 || halfEdges[i].lo != halfEdges[i - 1].lo || halfEdges[i].hi != halfEdges[i - 1].hi)
      ++pieceE[pieceOf(halfEdges[i].lo)];
  std::vector<int> triPiece(F);
  for (int t = 0; t < F; ++t) ++pieceF[triPiece[t] = pieceOf(triangles[t][0])];
  r.pieces = static_cast<int>(pieceV.size());
  r.eulerCharacteristic = 0;
  r.genus = 0;
  for (int p = 0; p < r.pieces; ++p) {
    int chi = pieceV[p] - pieceE[p] + pieceF[p];
    r.eulerCharacteristic += chi;
    r.genus += (2 - chi - pieceH[p]) / 2;
  }
  // Renumber pieces by decreasing triangle count (stable) so that piece 0 is the largest.
  std::vector<int> order(r.pieces);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int x, int y) { return pieceF[x] > pieceF[y]; });
  std::vector<int> rank(r.pieces);
  for (int i = 0; i < r.pieces; ++i) rank[order[i]] = i;
  r.trianglePiece.resize(F);
  for (int t = 0; t < F; ++t) r.trianglePiece[t] = rank[triPiece[t]];
  r.largestPieceTriangles = r.pieces ? pieceF[order[0]] : 0;
  return r;
}

}  // namespace sm
