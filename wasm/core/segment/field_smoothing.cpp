#include "segment/field_smoothing.h"

#include <algorithm>

namespace sm {

void smoothFieldAcrossCreases(const Mesh& mesh, const DualGraph& graph, std::vector<double>& values,
                              const std::vector<uint8_t>& active, const FieldSmoothingOptions& options) {
  if (options.iterations <= 0) return;
  struct Edge { int a, b; double c; };
  std::vector<Edge> edges;
  const int F = mesh.triangleCount();
  for (int t = 0; t < F; ++t)
    for (int k = 0; k < 3; ++k) {
      const int u = graph.neighbor[t][k];
      if (u >= 0 && u < t) continue;
      const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      if (!active[a] && !active[b]) continue;
      const double ang = u >= 0 && graph.meanAngular > 0 ? graph.angular[t][k] / graph.meanAngular : 0;
      edges.push_back({a, b, 1.0 / (1.0 + options.crease * ang)});
    }
  std::vector<double> sum(values.size()), wsum(values.size());
  for (int it = 0; it < options.iterations; ++it) {
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(wsum.begin(), wsum.end(), 0.0);
    for (const Edge& e : edges) {
      sum[e.a] += e.c * values[e.b];
      wsum[e.a] += e.c;
      sum[e.b] += e.c * values[e.a];
      wsum[e.b] += e.c;
    }
    for (std::size_t v = 0; v < values.size(); ++v)
      if (active[v] && wsum[v] > 0)
        values[v] = (1 - options.step) * values[v] + options.step * sum[v] / wsum[v];
  }
}

std::vector<double> vertexCreaseStrength(const Mesh& mesh, const DualGraph& graph) {
  std::vector<double> k(mesh.vertexCount(), 0.0);
  for (int t = 0; t < mesh.triangleCount(); ++t)
    for (int e = 0; e < 3; ++e) {
      if (graph.neighbor[t][e] < 0 || !graph.concave[t][e]) continue;
      const double strength = std::min(1.0, 2.0 * graph.angular[t][e]);  // η = 1 on concave edges
      for (int v : {mesh.triangles[t][e], mesh.triangles[t][(e + 1) % 3]}) k[v] = std::max(k[v], strength);
    }
  return k;
}

void snapFieldToCreases(const std::vector<double>& creaseStrength, std::vector<double>& values,
                        const std::vector<uint8_t>& active, double snap) {
  for (std::size_t v = 0; v < values.size(); ++v)
    if (active[v]) values[v] *= 1.0 - snap * creaseStrength[v];
}

}  // namespace sm
