#include "align/edge_refinement.h"

#include <algorithm>
#include <map>
#include <set>

#include "align/loop_correspondence.h"
#include "common/error.h"
#include "sphere/spherical_geometry.h"

namespace sm {
namespace {
constexpr int kMaxPasses = 64;  // each pass halves the longest edges: far more than ever needed
}  // namespace

int refineLongEdges(SegmentSphere& sphere, double maxArc, std::vector<int>* vertexSegment) {
  using TR = SegmentSphere::TriangleRole;
  using VR = SegmentSphere::VertexRole;
  int splits = 0;
  std::set<std::pair<int, int>> loopEdges;
  auto addLoop = [&](const std::vector<int>& loop) {
    for (std::size_t k = 0; k < loop.size(); ++k) loopEdges.insert(std::minmax(loop[k], loop[(k + 1) % loop.size()]));
  };
  addLoop(sphere.parentLoop);
  for (const auto& shield : sphere.shields) addLoop(shield.loop);
  auto splittable = [&](int u, int v) { return !loopEdges.count(std::minmax(u, v)); };
  for (int pass = 0, again = 1; again && pass < kMaxPasses; ++pass) {
    again = 0;
    // Longest-edge bisection (Rivara): an edge is split when it is the longest splittable edge of
    // both its triangles; the globally longest always is, so every pass makes progress, and the
    // triangles' angles stay bounded below.
    const int T = static_cast<int>(sphere.triangles.size());
    std::vector<std::pair<int, int>> longestOf(T, {-1, -1});
    std::map<std::pair<int, int>, std::array<int, 2>> edges;
    // Longest by (length, edge): the same total order seen from both triangles of an edge, so
    // that equal lengths (a regular mesh) do not leave every edge waiting for its neighbour.
    auto length = [&](const std::pair<int, int>& e) { return arcLength(sphere.sphere[e.first], sphere.sphere[e.second]); };
    for (int t = 0; t < T; ++t) {
      std::pair<double, std::pair<int, int>> best{-1, {-1, -1}};
      for (int k = 0; k < 3; ++k) {
        const int u = sphere.triangles[t][k], v = sphere.triangles[t][(k + 1) % 3];
        const std::pair<int, int> key = std::minmax(u, v);
        auto& e = edges.try_emplace(key, std::array<int, 2>{-1, -1}).first->second;
        e[u < v ? 0 : 1] = t;
        if (splittable(u, v)) best = std::max(best, {length(key), key});
      }
      longestOf[t] = best.second;
    }
    std::vector<uint8_t> touched(T, 0);
    for (const auto& [e, tris] : edges) {
      if (!splittable(e.first, e.second)) continue;
      if (tris[0] < 0 || tris[1] < 0) throw InvariantError("edge refinement: the mesh is not closed");
      if (longestOf[tris[0]] != e || longestOf[tris[1]] != e) continue;
      if (!(length(e) > maxArc)) continue;
      if (touched[tris[0]] || touched[tris[1]]) continue;
      const int u = e.first, v = e.second;
      const Vec3 mid = slerp(sphere.sphere[u], sphere.sphere[v], 0.5);
      // A sliver whose third corner is (nearly) on the edge would only be cut into slivers.
      bool sliver = false;
      for (int t : tris)
        for (int c : sphere.triangles[t])
          if (c != u && c != v && arcLength(sphere.sphere[c], mid) < 0.1 * maxArc) sliver = true;
      if (sliver) continue;
      again = 1;
      const int w = static_cast<int>(sphere.sphere.size());
      const bool own = sphere.triangleRole[tris[0]] == TR::Own && sphere.triangleRole[tris[1]] == TR::Own;
      sphere.vertexSource.push_back(-1);
      sphere.vertexRole.push_back(own ? VR::Own : VR::ChildRepresentative);
      sphere.position.push_back(0.5 * (sphere.position[u] + sphere.position[v]));
      sphere.sphere.push_back(mid);
      if (vertexSegment) vertexSegment->push_back((*vertexSegment)[u]);
      for (int t : tris) {
        const auto tri = sphere.triangles[t];
        int r = 0;
        while (!((tri[r] == u && tri[(r + 1) % 3] == v) || (tri[r] == v && tri[(r + 1) % 3] == u))) ++r;
        const int a = tri[r], b = tri[(r + 1) % 3], o = tri[(r + 2) % 3];
        sphere.triangles[t] = {a, w, o};
        sphere.triangles.push_back({w, b, o});
        sphere.triangleRole.push_back(sphere.triangleRole[t]);
        sphere.triangleSource.push_back(sphere.triangleSource[t]);
        touched[t] = 1;
      }
      ++splits;
    }
  }
  return splits;
}

}  // namespace sm
