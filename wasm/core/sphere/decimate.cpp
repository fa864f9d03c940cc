#include "sphere/decimate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "common/error.h"
#include "sphere/spherical_geometry.h"

namespace sm {

namespace {

// Σ of the 3D corner angles at `from`: Eq. 5.1's curvature, the same for every target.
double angleSumAt(const ProgressiveMesh& mesh, const std::vector<Vec3>& position, int from) {
  double angleSum = 0;
  for (const int* t = mesh.vertexTrianglesBegin(from); t != mesh.vertexTrianglesEnd(from); ++t) {
    const auto [p, q] = mesh.oppositeEdge(*t, from);
    angleSum += planarCornerAngle(position[from], position[p], position[q]);
  }
  return angleSum;
}

// Eq. 5.1 with the angle sum at `from` given.
double collapseCostWith(const ProgressiveMesh& mesh, const std::vector<Vec3>& position, int from, int to,
                        double angleSum, double curvatureFloor, bool* folds) {
  if (!mesh.isCollapseOk(from, to)) return std::numeric_limits<double>::infinity();
  double arSum = 0;
  bool flip = false;
  for (const int* t = mesh.vertexTrianglesBegin(from); t != mesh.vertexTrianglesEnd(from); ++t) {
    const auto [p, q] = mesh.oppositeEdge(*t, from);
    if (p == to || q == to) continue;  // removed by the collapse
    const Vec3 before = (position[p] - position[from]).cross(position[q] - position[from]);
    const Vec3 after = (position[p] - position[to]).cross(position[q] - position[to]);
    if (before.dot(after) <= 0) flip = true;
    arSum += std::min(aspectRatio(position[to], position[p], position[q]), 1e6);
  }
  for (const int* t = mesh.vertexTrianglesBegin(to); t != mesh.vertexTrianglesEnd(to); ++t) {
    const auto& tri = mesh.triangle(*t);
    if (tri[0] == from || tri[1] == from || tri[2] == from) continue;
    arSum += std::min(aspectRatio(position[tri[0]], position[tri[1]], position[tri[2]]), 1e6);
  }
  if (folds) *folds = flip;
  return collapseCost(arSum, angleDefect(angleSum), curvatureFloor);
}

}  // namespace

double collapseCostOf(const ProgressiveMesh& mesh, const std::vector<Vec3>& position, int from, int to,
                      double curvatureFloor, bool* folds) {
  return collapseCostWith(mesh, position, from, to, angleSumAt(mesh, position, from), curvatureFloor, folds);
}

void decimateToBaseShape(SegmentSphere& sphere, ProgressiveMesh& mesh, const DecimateOptions& options) {
  using VR = SegmentSphere::VertexRole;
  const int V = mesh.vertexSlots();
  const bool root = sphere.cap < 0;
  int movableLeft = 0;
  for (int v = 0; v < V; ++v) movableLeft += sphere.isMovable(v) && mesh.isVertexActive(v);
  auto done = [&] { return root ? mesh.activeVertices() <= 4 : movableLeft <= 1; };

  constexpr double kFoldPenalty = 1e30;
  constexpr double kLowDegreePenalty = 1e15;
  constexpr int kLowDegree = 5;
  struct Entry {
    double cost;
    int from, to, stamp;
    bool operator<(const Entry& o) const { return cost > o.cost; }  // min-heap
  };
  std::vector<int> stamp(V, 0);
  std::priority_queue<Entry> heap;
  std::vector<int> ring;
  bool relaxed = false;  // allow collapsing into a child's representative copy
  auto target = [&](int to) {
    return sphere.isMovable(to) && (relaxed || sphere.vertexRole[to] != VR::ChildRepresentative);
  };
  auto update = [&](int v) {
    ++stamp[v];
    if (!mesh.isVertexActive(v) || !sphere.isMovable(v)) return;
    mesh.ring(v, ring);
    Entry best{std::numeric_limits<double>::infinity(), v, -1, stamp[v]};
    const double angleSum = angleSumAt(mesh, sphere.position, v);
    for (int w : ring) {
      if (!target(w)) continue;
      bool folds = false;
      double c = collapseCostWith(mesh, sphere.position, v, w, angleSum, options.curvatureFloor, &folds);
      if (folds) c += kFoldPenalty;
      // A target of low degree would, on the way back, leave v's kernel a thin wedge at the
      // target (v takes nearly all of its triangles): prefer targets of degree 6 and more.
      if (mesh.degree(w) <= kLowDegree) c += kLowDegreePenalty;
      if (c < best.cost) best.cost = c, best.to = w;
    }
    if (best.to >= 0) heap.push(best);
  };
  std::vector<int> touched, first;
  for (int pass = 0; pass < 2 && !done(); ++pass) {
    relaxed = pass == 1;
    for (int v = 0; v < V; ++v) update(v);
    while (!done() && !heap.empty()) {
      const Entry e = heap.top();
      heap.pop();
      if (e.stamp != stamp[e.from] || !mesh.isVertexActive(e.from)) continue;
      if (!mesh.isCollapseOk(e.from, e.to) || !target(e.to)) {
        update(e.from);
        continue;
      }
      mesh.collapse(e.from, e.to);
      --movableLeft;
      ++stamp[e.from];
      // Costs change for the 2-ring of the kept vertex.
      touched.clear();
      touched.push_back(e.to);
      mesh.ring(e.to, ring);
      first = ring;  // scratch reused across collapses
      for (int w : first) {
        touched.push_back(w);
        mesh.ring(w, ring);
        touched.insert(touched.end(), ring.begin(), ring.end());
      }
      std::sort(touched.begin(), touched.end());
      touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
      for (int w : touched) update(w);
    }
  }
  if (!done())
    throw InvariantError("decimation of segment " + std::to_string(sphere.segment) + " stuck with " +
                         std::to_string(mesh.activeVertices()) + " vertices (" + std::to_string(movableLeft) +
                         " movable): no collapse keeps the link condition");
  const auto& h = mesh.history();
  sphere.collapses.assign(h.begin(), h.end());
  sphere.collapseChanged = mesh.changedSlots();
  sphere.baseVertices.clear();
  sphere.representative = -1;
  for (int v = 0; v < V; ++v)
    if (mesh.isVertexActive(v)) {
      sphere.baseVertices.push_back(v);
      if (!root && sphere.isMovable(v)) sphere.representative = v;
    }
}

}  // namespace sm
