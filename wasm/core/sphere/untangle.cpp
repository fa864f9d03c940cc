#include "sphere/untangle.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "mesh/predicates.h"
#include "sphere/kernel_center.h"
#include "sphere/sphere_check.h"

namespace sm {

bool fattenVertex(SegmentSphere& s, int v, std::span<const std::array<int, 3>> around,
                  std::vector<std::array<Vec3, 2>>& edges) {
  auto thinness = [&](const std::array<int, 3>& t) { return triangleThinness(s.sphere[t[0]], s.sphere[t[1]], s.sphere[t[2]]); };
  edges.clear();
  double worst = 1;
  for (const auto& tri : around) {
    const int k = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
    edges.push_back({s.sphere[tri[(k + 1) % 3]], s.sphere[tri[(k + 2) % 3]]});
    worst = std::min(worst, thinness(tri));
  }
  Vec3 centre;
  double depth;
  if (!kernelCenter(s.sphere[v], edges, 0.5, centre, depth)) return false;
  const Vec3 was = s.sphere[v];
  s.sphere[v] = centre;
  for (const auto& tri : around)
    if (orientSphere(s.sphere[tri[0]], s.sphere[tri[1]], s.sphere[tri[2]]) <= 0 || !(thinness(tri) > worst)) {
      s.sphere[v] = was;
      return false;
    }
  return true;
}

int fattenNeedles(SegmentSphere& s, const std::vector<uint8_t>& held, double thinness) {
  const int V = static_cast<int>(s.sphere.size());
  std::vector<std::vector<std::array<int, 3>>> around(V);
  for (const auto& t : s.triangles)
    for (int v : t) around[v].push_back(t);
  std::vector<std::array<Vec3, 2>> edges;
  int moved = 0;
  for (const auto& t : s.triangles) {
    for (int v : t) {
      if ((!held.empty() && held[v]) || triangleThinness(s.sphere[t[0]], s.sphere[t[1]], s.sphere[t[2]]) > thinness) continue;
      moved += fattenVertex(s, v, around[v], edges);
    }
  }
  return moved;
}

bool untangle(SegmentSphere& s, const std::vector<uint8_t>& held, int rounds) {
  const int V = static_cast<int>(s.sphere.size());
  auto folded = [&](const std::array<int, 3>& t) { return orientSphere(s.sphere[t[0]], s.sphere[t[1]], s.sphere[t[2]]) <= 0; };
  std::vector<std::vector<int>> around;
  for (int round = 0; round < rounds; ++round) {
    std::vector<int> corners;
    for (const auto& t : s.triangles)
      if (folded(t))
        for (int v : t)
          if (held.empty() || !held[v]) corners.push_back(v);
    if (corners.empty()) break;
    if (around.empty()) {
      around.resize(V);
      for (std::size_t t = 0; t < s.triangles.size(); ++t)
        for (int v : s.triangles[t]) around[v].push_back(static_cast<int>(t));
    }
    std::sort(corners.begin(), corners.end());
    corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
    for (int v : corners) {
      std::vector<std::array<Vec3, 2>> edges;
      for (int t : around[v]) {
        const auto& tri = s.triangles[t];
        const int k = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
        edges.push_back({s.sphere[tri[(k + 1) % 3]], s.sphere[tri[(k + 2) % 3]]});
      }
      Vec3 centre;
      double depth;
      if (kernelCenter(s.sphere[v], edges, 0.5, centre, depth)) s.sphere[v] = centre;
    }
  }
  return isBijective(s);
}

}  // namespace sm
