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
// Splits edge (u, v), whose triangles are tris, at its midpoint (the great-arc midpoint on the
// sphere, the 3D midpoint on the surface).
void splitEdge(SegmentSphere& sphere, int u, int v, const std::array<int, 2>& tris, std::vector<int>* vertexSegment) {
  using TR = SegmentSphere::TriangleRole;
  using VR = SegmentSphere::VertexRole;
  const int w = static_cast<int>(sphere.sphere.size());
  const bool own = sphere.triangleRole[tris[0]] == TR::Own && sphere.triangleRole[tris[1]] == TR::Own;
  sphere.vertexSource.push_back(-1);
  sphere.vertexRole.push_back(own ? VR::Own : VR::ChildRepresentative);
  sphere.position.push_back(0.5 * (sphere.position[u] + sphere.position[v]));
  sphere.sphere.push_back(slerp(sphere.sphere[u], sphere.sphere[v], 0.5));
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
  }
}

std::set<std::pair<int, int>> loopEdgesOf(const SegmentSphere& sphere) {
  std::set<std::pair<int, int>> loopEdges;
  auto addLoop = [&](const std::vector<int>& loop) {
    for (std::size_t k = 0; k < loop.size(); ++k) loopEdges.insert(std::minmax(loop[k], loop[(k + 1) % loop.size()]));
  };
  addLoop(sphere.parentLoop);
  for (const auto& shield : sphere.shields) addLoop(shield.loop);
  return loopEdges;
}

// Every edge with its (up to two) triangles, by (min, max) vertex; [0]: the triangle where it runs
// min → max.
std::map<std::pair<int, int>, std::array<int, 2>> edgeTriangles(const SegmentSphere& sphere) {
  std::map<std::pair<int, int>, std::array<int, 2>> edges;
  for (int t = 0; t < static_cast<int>(sphere.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      const int u = sphere.triangles[t][k], v = sphere.triangles[t][(k + 1) % 3];
      edges.try_emplace(std::minmax(u, v), std::array<int, 2>{-1, -1}).first->second[u < v ? 0 : 1] = t;
    }
  return edges;
}

}  // namespace

int refineLongEdges(SegmentSphere& sphere, double maxArc, std::vector<int>* vertexSegment) {
  int splits = 0;
  const std::set<std::pair<int, int>> loopEdges = loopEdgesOf(sphere);
  auto splittable = [&](int u, int v) { return !loopEdges.count(std::minmax(u, v)); };
  for (int pass = 0, again = 1; again && pass < kMaxPasses; ++pass) {
    again = 0;
    // Longest-edge bisection (Rivara): an edge is split when it is the longest splittable edge of
    // both its triangles; the globally longest always is, so every pass makes progress, and the
    // triangles' angles stay bounded below.
    const int T = static_cast<int>(sphere.triangles.size());
    std::vector<std::pair<int, int>> longestOf(T, {-1, -1});
    const auto edges = edgeTriangles(sphere);
    // Longest by (length, edge): the same total order seen from both triangles of an edge, so
    // that equal lengths (a regular mesh) do not leave every edge waiting for its neighbour.
    auto length = [&](const std::pair<int, int>& e) { return arcLength(sphere.sphere[e.first], sphere.sphere[e.second]); };
    for (int t = 0; t < T; ++t) {
      std::pair<double, std::pair<int, int>> best{-1, {-1, -1}};
      for (int k = 0; k < 3; ++k) {
        const int u = sphere.triangles[t][k], v = sphere.triangles[t][(k + 1) % 3];
        const std::pair<int, int> key = std::minmax(u, v);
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
      splitEdge(sphere, e.first, e.second, tris, vertexSegment);
      for (int t : tris) touched[t] = 1;
      ++splits;
    }
  }
  return splits;
}

std::vector<std::pair<int, int>> splitEdges(SegmentSphere& sphere, const std::set<std::pair<int, int>>& which,
                                            std::vector<int>* vertexSegment) {
  const std::set<std::pair<int, int>> loopEdges = loopEdgesOf(sphere);
  std::vector<std::pair<int, int>> split;
  // An edge stays an edge when another one is split, so the wanted ones are found again, pass by
  // pass, until each of them has been split once.
  std::set<std::pair<int, int>> left;
  for (const auto& e : which)
    if (!loopEdges.count(e)) left.insert(e);
  for (int pass = 0; !left.empty() && pass < kMaxPasses; ++pass) {
    std::vector<uint8_t> touched(sphere.triangles.size(), 0);
    for (const auto& [e, tris] : edgeTriangles(sphere)) {
      if (!left.count(e)) continue;
      if (tris[0] < 0 || tris[1] < 0) throw InvariantError("edge refinement: the mesh is not closed");
      if (touched[tris[0]] || touched[tris[1]]) continue;  // next pass, with the triangles as they are then
      splitEdge(sphere, e.first, e.second, tris, vertexSegment);
      touched[tris[0]] = touched[tris[1]] = 1;
      split.push_back(e);
      left.erase(e);
    }
  }
  return split;
}

int splitEdgesBetween(SegmentSphere& sphere, const std::vector<uint8_t>& held, std::vector<int>* vertexSegment) {
  std::set<std::pair<int, int>> between;
  for (const auto& t : sphere.triangles)
    for (int k = 0; k < 3; ++k)
      if (held[t[k]] && held[t[(k + 1) % 3]]) between.insert(std::minmax(t[k], t[(k + 1) % 3]));
  return static_cast<int>(splitEdges(sphere, between, vertexSegment).size());
}

}  // namespace sm
