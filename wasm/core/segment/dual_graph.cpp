#include "segment/dual_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

namespace sm {

std::vector<std::array<int, 3>> triangleNeighbors(const std::vector<std::array<int, 3>>& triangles) {
  const int F = static_cast<int>(triangles.size());
  std::vector<std::tuple<int, int, int, int>> half;  // lo, hi, triangle, corner
  half.reserve(3 * static_cast<std::size_t>(F));
  for (int t = 0; t < F; ++t)
    for (int k = 0; k < 3; ++k) {
      int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      half.emplace_back(std::min(a, b), std::max(a, b), t, k);
    }
  std::sort(half.begin(), half.end());
  std::vector<std::array<int, 3>> n(F, {-1, -1, -1});
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    while (j < half.size() && std::get<0>(half[j]) == std::get<0>(half[i]) &&
           std::get<1>(half[j]) == std::get<1>(half[i]))
      ++j;
    if (j - i == 2) {
      auto [l0, h0, t0, k0] = half[i];
      auto [l1, h1, t1, k1] = half[i + 1];
      n[t0][k0] = t1;
      n[t1][k1] = t0;
    }
    i = j;
  }
  return n;
}

DualGraph buildDualGraph(const Mesh& mesh, const DualGraphOptions& options) {
  DualGraph g;
  const int F = mesh.triangleCount();
  g.neighbor = triangleNeighbors(mesh.triangles);
  std::vector<Vec3> centroid(F), normal(F);
  for (int t = 0; t < F; ++t) {
    const Vec3& a = mesh.positions[mesh.triangles[t][0]];
    const Vec3& b = mesh.positions[mesh.triangles[t][1]];
    const Vec3& c = mesh.positions[mesh.triangles[t][2]];
    centroid[t] = (a + b + c) / 3.0;
    Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    normal[t] = len > 0 ? Vec3(n / len) : Vec3::Zero();
  }
  g.geodesic.assign(F, {0, 0, 0});
  g.angular.assign(F, {0, 0, 0});
  g.distance.assign(F, {0, 0, 0});
  g.concave.assign(F, {0, 0, 0});
  double sumG = 0, sumA = 0;
  int arcs = 0;
  for (int t = 0; t < F; ++t)
    for (int k = 0; k < 3; ++k) {
      const int u = g.neighbor[t][k];
      if (u < 0) continue;
      const Vec3 mid = 0.5 * (mesh.positions[mesh.triangles[t][k]] + mesh.positions[mesh.triangles[t][(k + 1) % 3]]);
      g.geodesic[t][k] = (centroid[t] - mid).norm() + (mid - centroid[u]).norm();
      const bool concave = (centroid[u] - centroid[t]).dot(normal[t]) > 0;
      const double cosA = std::clamp(normal[t].dot(normal[u]), -1.0, 1.0);
      g.concave[t][k] = concave;
      g.angular[t][k] = (concave ? 1.0 : options.convexEta) * (1.0 - cosA);
      sumG += g.geodesic[t][k];
      sumA += g.angular[t][k];
      ++arcs;
    }
  g.meanGeodesic = arcs ? sumG / arcs : 0;
  g.meanAngular = arcs ? sumA / arcs : 0;
  const double d = options.geodesicShare;
  for (int t = 0; t < F; ++t)
    for (int k = 0; k < 3; ++k) {
      if (g.neighbor[t][k] < 0) continue;
      g.distance[t][k] = (g.meanGeodesic > 0 ? d * g.geodesic[t][k] / g.meanGeodesic : 0) +
                         (g.meanAngular > 0 ? (1 - d) * g.angular[t][k] / g.meanAngular : 0);
    }
  return g;
}

std::vector<double> dualDistances(const DualGraph& graph, const std::vector<int>& sources,
                                  const std::vector<uint8_t>& allowed, double maxDistance) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(graph.neighbor.size(), inf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (int s : sources)
    if (allowed[s]) {
      dist[s] = 0;
      heap.emplace(0.0, s);
    }
  while (!heap.empty()) {
    auto [d, t] = heap.top();
    heap.pop();
    if (d > dist[t]) continue;
    for (int k = 0; k < 3; ++k) {
      const int u = graph.neighbor[t][k];
      if (u < 0 || !allowed[u]) continue;
      const double nd = d + graph.distance[t][k];
      if (nd <= maxDistance && nd < dist[u]) {
        dist[u] = nd;
        heap.emplace(nd, u);
      }
    }
  }
  return dist;
}

}  // namespace sm
