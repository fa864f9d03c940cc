#include "segment/cut_band.h"

#include <algorithm>

#include "common/error.h"

namespace sm {

std::vector<double> bandCutField(const Mesh& mesh, const std::vector<uint8_t>& childSide,
                                 const std::vector<double>& field, int rings, double floor) {
  const int V = mesh.vertexCount();
  const int F = mesh.triangleCount();
  SM_ASSERT(static_cast<int>(field.size()) == V && static_cast<int>(childSide.size()) == F, "sizes");
  std::vector<uint8_t> usedChild(V, 0), usedOther(V, 0);
  for (int t = 0; t < F; ++t)
    for (int v : mesh.triangles[t]) (childSide[t] ? usedChild : usedOther)[v] = 1;
  // Vertex adjacency (compressed rows; duplicates are harmless for the search).
  std::vector<int> start(V + 1, 0), adj(6 * static_cast<std::size_t>(F));
  for (const auto& tri : mesh.triangles)
    for (int v : tri) start[v + 1] += 2;
  for (int v = 0; v < V; ++v) start[v + 1] += start[v];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (const auto& tri : mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const int v = tri[k];
        adj[fill[v]++] = tri[(k + 1) % 3];
        adj[fill[v]++] = tri[(k + 2) % 3];
      }
  }
  std::vector<int> ring(V, -1), frontier, nextFrontier;
  for (int v = 0; v < V; ++v)
    if (usedChild[v] && usedOther[v]) {
      ring[v] = 0;
      frontier.push_back(v);
    }
  for (int r = 1; r <= rings && !frontier.empty(); ++r) {
    nextFrontier.clear();
    for (int v : frontier)
      for (int i = start[v]; i < start[v + 1]; ++i)
        if (ring[adj[i]] < 0) {
          ring[adj[i]] = r;
          nextFrontier.push_back(adj[i]);
        }
    frontier.swap(nextFrontier);
  }
  std::vector<double> g(V);
  for (int v = 0; v < V; ++v) {
    if (ring[v] >= 0) {
      g[v] = field[v];
    } else {
      const double s = usedChild[v] && !usedOther[v] ? 1.0 : -1.0;
      g[v] = s * std::max(s * field[v], floor);
    }
  }
  return g;
}

}  // namespace sm
