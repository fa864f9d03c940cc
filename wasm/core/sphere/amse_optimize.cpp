#include "sphere/amse_optimize.h"

#include <algorithm>

#include "sphere/spherical_geometry.h"

namespace sm {

double optimizeVertex(SegmentSphere& sphere, const ProgressiveMesh& mesh, KernelSearch& search, int v,
                      std::vector<std::array<Vec3, 3>>& star) {
  star.clear();
  for (const int* t = mesh.vertexTrianglesBegin(v); t != mesh.vertexTrianglesEnd(v); ++t) {
    const auto& tri = mesh.triangle(*t);
    star.push_back({sphere.sphere[tri[0]], sphere.sphere[tri[1]], sphere.sphere[tri[2]]});
  }
  search.setVertex(v, true);
  const Vec3 old = sphere.sphere[v];
  Vec3 best;
  double cost;
  if (!search.best(star, &old, best, cost) || best == old) return 0;
  sphere.sphere[v] = best;
  return arcLength(old, best);
}

int optimizeVertexDistribution(SegmentSphere& sphere, const ProgressiveMesh& mesh, KernelSearch& search,
                               const AmseOptions& options, const std::function<void()>& afterSweep) {
  const int V = mesh.vertexSlots();
  std::vector<int> order;
  for (int v = 0; v < V; ++v)
    if (mesh.isVertexActive(v) && sphere.isMovable(v)) order.push_back(v);
  // Eq. 5.3 accumulated per vertex: Σ arc² of neighbour moves / degree.
  std::vector<double> amse(V, 0.0);
  std::vector<std::array<Vec3, 3>> star;
  std::vector<int> ring;
  int sweeps = 0;
  for (; sweeps < options.maxSweeps; ++sweeps) {
    if (sweeps > 0)
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return amse[a] > amse[b]; });
    double maxDisplacement = 0;
    for (int v : order) {
      if (sweeps > 0 && amse[v] <= options.threshold) continue;
      amse[v] = 0;
      const double d = optimizeVertex(sphere, mesh, search, v, star);
      if (d == 0) continue;
      maxDisplacement = std::max(maxDisplacement, d);
      mesh.ring(v, ring);
      for (int w : ring) amse[w] += d * d / std::max(1, mesh.degree(w));
    }
    if (afterSweep) afterSweep();
    if (maxDisplacement < options.minOffset) {
      ++sweeps;
      break;
    }
  }
  return sweeps;
}

}  // namespace sm
