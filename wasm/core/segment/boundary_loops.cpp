#include "segment/boundary_loops.h"

#include <map>

namespace sm {

double loopLength(const std::vector<int>& vertices, const std::vector<Vec3>& positions) {
  double len = 0;
  for (std::size_t i = 0; i < vertices.size(); ++i)
    len += (positions[vertices[(i + 1) % vertices.size()]] - positions[vertices[i]]).norm();
  return len;
}

std::vector<BoundaryLoop> boundaryLoopsOf(int s, const std::vector<std::array<int, 3>>& triangles,
                                          const std::vector<std::array<int, 3>>& neighbors,
                                          const std::vector<int>& labels, const std::vector<Vec3>& positions,
                                          std::vector<std::string>* problems) {
  // other label -> (from vertex -> to vertex)
  std::map<int, std::multimap<int, int>> halfEdges;
  const int F = static_cast<int>(triangles.size());
  for (int t = 0; t < F; ++t) {
    if (labels[t] != s) continue;
    for (int k = 0; k < 3; ++k) {
      const int u = neighbors[t][k];
      if (u >= 0 && labels[u] == s) continue;
      halfEdges[u >= 0 ? labels[u] : -1].emplace(triangles[t][k], triangles[t][(k + 1) % 3]);
    }
  }
  std::vector<BoundaryLoop> loops;
  for (auto& [other, edges] : halfEdges) {
    if (other < 0 && problems)
      problems->push_back("segment " + std::to_string(s) + " has edges without a neighbouring triangle");
    for (auto it = edges.begin(); it != edges.end(); ++it)
      if (edges.count(it->first) > 1 && problems) {
        problems->push_back("segment " + std::to_string(s) + ": its boundary towards segment " +
                            std::to_string(other) + " passes twice through vertex " + std::to_string(it->first));
        break;
      }
    while (!edges.empty()) {
      BoundaryLoop loop;
      loop.segment = s;
      loop.otherSegment = other;
      const int start = edges.begin()->first;
      int v = start;
      bool closed = false;
      while (true) {
        auto it = edges.find(v);
        if (it == edges.end()) break;
        loop.vertices.push_back(v);
        const int next = it->second;
        edges.erase(it);
        v = next;
        if (v == start) {
          closed = true;
          break;
        }
      }
      if (!closed && problems)
        problems->push_back("segment " + std::to_string(s) + ": its boundary towards segment " +
                            std::to_string(other) + " does not close at vertex " + std::to_string(v));
      loop.length = loopLength(loop.vertices, positions);
      loops.push_back(std::move(loop));
    }
  }
  return loops;
}

}  // namespace sm
