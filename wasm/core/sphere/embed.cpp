#include "sphere/embed.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "common/stopwatch.h"
#include "mesh/predicates.h"
#include "sphere/kernel_center.h"
#include "sphere/sphere_check.h"
#include "sphere/spherical_geometry.h"
#include "sphere/untangle.h"

namespace sm {
namespace {

// The open half-planes at v2 in which v1 = normalize(v2 + ε·d) keeps the two new triangles on
// the edge (v1, v2) counter-clockwise: d · n > 0 for each returned n (tangent at v2). Also the
// shortest arc from v2 to a neighbour.
Vec3 wedgeDirection(const SegmentSphere& s, const ProgressiveMesh& mesh, int v1, int v2, double& shortest) {
  const Vec3 c = s.sphere[v2];
  Vec3 d = Vec3::Zero();
  shortest = std::numeric_limits<double>::infinity();
  for (const int* t = mesh.vertexTrianglesBegin(v1); t != mesh.vertexTrianglesEnd(v1); ++t) {
    const auto [p, q] = mesh.oppositeEdge(*t, v1);
    const Vec3 P = p == v2 ? c : s.sphere[p], Q = q == v2 ? c : s.sphere[q];
    if (p != v2) shortest = std::min(shortest, arcLength(c, P));
    if (q != v2) shortest = std::min(shortest, arcLength(c, Q));
    if (p == v2 || q == v2) {
      Vec3 n = P.cross(Q);  // det(d, P, Q) = d · (P × Q) > 0
      n -= n.dot(c) * c;    // in the tangent plane at v2
      if (n.norm() > 0) d += n.normalized();
    }
  }
  return d.norm() > 0 ? Vec3(d.normalized()) : Vec3::Zero();
}

// Places v1 next to v2 along the wedge direction (see embed.h): first the largest step that
// keeps the kernel margin, else (counted as a fallback) the largest that keeps the exact sign.
// Returns 0 if placed with the margin, 1 if without, -1 if not at all.
int placeNextTo(SegmentSphere& s, const ProgressiveMesh& mesh, int v1, int v2, KernelSearch& search) {
  double shortest = 0;
  const Vec3 d = wedgeDirection(s, mesh, v1, v2, shortest);
  if (d.norm() == 0 || !(shortest > 0)) return -1;
  const Vec3 c = s.sphere[v2];
  search.setVertex(v1);
  const double margin = search.margin();
  int result = -1;
  // Margins decreasing by 100 down to the exact sign alone: the best-shaped placement that works.
  for (int pass = 0; result < 0; ++pass) {
    const double m = pass < 6 ? margin * std::pow(1e-2, pass) : 0;
    search.setMargin(m);
    double best = std::numeric_limits<double>::infinity();
    for (double eps = 0.5 * shortest; eps > 1e-15; eps *= 0.5) {
      const Vec3 x = (c + eps * d).normalized();
      const double cost = search.distortion(x);
      if (cost < best) {
        best = cost;
        s.sphere[v1] = x;
        result = pass == 0 ? 0 : 1;
      } else if (result >= 0) {
        break;  // past the best step
      }
    }
    if (m == 0) break;
  }
  search.setMargin(margin);
  return result;
}

// The point deepest inside v1's kernel (kernel_center.h), then Eq. 5.2's pattern search from
// there; for thin kernels that the grid of samples misses. Returns 0 if placed keeping the shape
// margin, 1 if the deepest point only keeps the exact sign (still the fattest choice there is),
// -1 if not placed.
int placeAtKernelCenter(SegmentSphere& s, const ProgressiveMesh& mesh, int v1, int v2, KernelSearch& search,
                        const std::vector<std::array<Vec3, 3>>& samples, std::vector<std::array<Vec3, 2>>& edges) {
  edges.clear();
  Vec3 mean = Vec3::Zero();
  for (const int* t = mesh.vertexTrianglesBegin(v1); t != mesh.vertexTrianglesEnd(v1); ++t) {
    const auto [p, q] = mesh.oppositeEdge(*t, v1);
    edges.push_back({s.sphere[p], s.sphere[q]});
    mean += s.sphere[p];
  }
  // The kernel touches v2 and lies towards the ring: the chart is centred between the two.
  const Vec3 towards = mean.norm() > 0 ? Vec3((s.sphere[v2] + mean.normalized()).normalized()) : s.sphere[v2];
  Vec3 x;
  double depth = 0;
  if (!(towards.allFinite() && kernelCenter(towards, edges, 2.0, x, depth)) &&
      !kernelCenter(s.sphere[v2], edges, 1.0, x, depth))
    return -1;
  Vec3 out;
  double cost;
  if (search.best(samples, &x, out, cost)) {
    s.sphere[v1] = out;
    return 0;
  }
  for (const auto& [p, q] : edges)
    if (orientSphere(x, p, q) <= 0) return -1;
  s.sphere[v1] = x;
  return 1;
}

// After a split placed next to v2: v1 and v2 (and their neighbours) re-placed a few rounds, so
// that v2 moves aside and opens v1's kernel instead of leaving a cluster of small triangles.
void relaxPair(SegmentSphere& s, const ProgressiveMesh& mesh, KernelSearch& search, int v1, int v2,
               std::vector<std::array<Vec3, 3>>& scratch, std::vector<int>& ring) {
  for (int round = 0; round < 3; ++round) {
    for (int v : {v2, v1})
      if (s.isMovable(v)) optimizeVertex(s, mesh, search, v, scratch);
    for (int c : {v1, v2}) {
      mesh.ring(c, ring);
      for (int w : ring)
        if (s.isMovable(w)) optimizeVertex(s, mesh, search, w, scratch);
    }
  }
}

// v and its movable neighbours, each to the deepest point of its kernel where that fattens its
// thinnest triangle (untangle.h: fattenVertex), two rounds. Returns the moves made.
int moveRingAside(SegmentSphere& s, const ProgressiveMesh& mesh, int v, std::vector<int>& ring,
                  std::vector<std::array<Vec3, 2>>& edges) {
  mesh.ring(v, ring);
  ring.push_back(v);
  std::vector<std::array<int, 3>> around;
  int moved = 0;
  for (int round = 0; round < 2; ++round)
    for (int w : ring) {
      if (!s.isMovable(w)) continue;
      around.clear();
      for (const int* t = mesh.vertexTrianglesBegin(w); t != mesh.vertexTrianglesEnd(w); ++t) around.push_back(mesh.triangle(*t));
      moved += fattenVertex(s, w, around, edges);
    }
  return moved;
}

// 3D area per unit sphere area over the active non-cap triangles.
double sphereAreaScale(const SegmentSphere& s, const ProgressiveMesh& mesh) {
  double area3d = 0, areaS = 0;
  for (int t = 0; t < mesh.triangleSlots(); ++t) {
    if (!mesh.isTriangleActive(t) || s.triangleRole[t] == SegmentSphere::TriangleRole::Cap) continue;
    const auto& tri = mesh.triangle(t);
    area3d += planarArea(s.position[tri[0]], s.position[tri[1]], s.position[tri[2]]);
    areaS += sphericalArea(s.sphere[tri[0]], s.sphere[tri[1]], s.sphere[tri[2]]);
  }
  return areaS > 0 ? area3d / areaS : 0;
}

}  // namespace

void embedProgressively(SegmentSphere& sphere, ProgressiveMesh& mesh, const EmbedOptions& options,
                        const std::function<void(double)>& progress) {
  KernelSearch search(mesh, sphere.position, sphere.sphere, options.kernel);
  std::function<void()> check;
  if (options.checkEveryStep) check = [&] { requireBijective(sphere, &mesh, "after an optimization sweep"); };
  const int total = mesh.splitsLeft();
  double nextOptimize = options.optimizeStart;
  std::vector<std::array<Vec3, 3>> samples;
  std::vector<int> ring;
  std::vector<std::array<Vec3, 2>> edges;
  SpherePhaseSeconds& phases = sphere.figures.phases;
  int inserted = 0;
  // Places v1 of the split just made (see embed.h): 0 with the shape margin, 1 without, -1 not.
  auto place = [&](const CollapseRecord& r) {
    const int v1 = r.from, v2 = r.to;
    // v1 takes over these triangles from v2: sample them as they were (v1's corner at v2).
    samples.clear();
    const auto& changed = mesh.changedSlots();
    for (int i = r.changedBegin; i < r.changedEnd; ++i) {
      const auto& tri = mesh.triangle(changed[i]);
      std::array<Vec3, 3> s;
      for (int k = 0; k < 3; ++k) s[k] = sphere.sphere[tri[k] == v1 ? v2 : tri[k]];
      samples.push_back(s);
    }
    search.setVertex(v1);
    Vec3 x;
    double cost;
    if (search.best(samples, nullptr, x, cost)) {
      sphere.sphere[v1] = x;
      return 0;
    }
    // A kernel too thin for the grid: its deepest point, else next to v2 (see embed.h).
    int placed = placeAtKernelCenter(sphere, mesh, v1, v2, search, samples, edges);
    if (placed != 0) {
      const Vec3 centre = sphere.sphere[v1];
      const int next = placeNextTo(sphere, mesh, v1, v2, search);
      if (next == 0 || placed < 0) placed = next;
      else sphere.sphere[v1] = centre;  // the deepest point beats a placement without margin
    }
    sphere.figures.fallbackInsertions += placed == 1;
    if (placed >= 0) {
      ScopedSeconds timed(phases.pairRelax);
      relaxPair(sphere, mesh, search, v1, v2, samples, ring);
    }
    return placed;
  };
  while (mesh.splitsLeft() > 0) {
    const Stopwatch insertion;
    const double pairRelaxBefore = phases.pairRelax;
    CollapseRecord r = mesh.splitLast();
    if (options.areaScale == EmbedOptions::AreaScale::Sphere && (inserted % 32) == 0)
      search.setAreaScale(sphereAreaScale(sphere, mesh));
    int placed = place(r);
    if (placed < 0) {
      // No representable position: a neighbour of v2 a hair away from it (an earlier placement
      // next to a vertex) leaves v1 only wedges thinner than rounding. The collapse is redone,
      // v2 and its ring move to the middle of their kernels, and the split is tried again.
      mesh.collapseAgain();
      const bool moved = moveRingAside(sphere, mesh, r.to, ring, edges) > 0;
      r = mesh.splitLast();
      if (moved) placed = place(r);
      sphere.figures.ringsMovedAside += moved && placed >= 0;
    }
    if (placed < 0)
      throw InvariantError("no valid position for vertex " + std::to_string(r.from) + " next to " + std::to_string(r.to) +
                           " on the sphere of segment " + std::to_string(sphere.segment));
    if (options.checkEveryStep) requireBijective(sphere, &mesh, "after an insertion");
    phases.insert += insertion.seconds() - (phases.pairRelax - pairRelaxBefore);
    ++inserted;
    if (mesh.activeVertices() >= nextOptimize && mesh.splitsLeft() > 0) {
      if (options.areaScale == EmbedOptions::AreaScale::Sphere) search.setAreaScale(sphereAreaScale(sphere, mesh));
      search.setShape(options.optimizeShape);
      {
        ScopedSeconds timed(phases.amse);
        optimizeVertexDistribution(sphere, mesh, search, options.amse, check);
      }
      {
        ScopedSeconds timed(phases.relax);
        relaxDistortion(sphere, mesh, options.relax, {}, check);
      }
      search.setShape(options.kernel.shape);
      while (nextOptimize <= mesh.activeVertices()) nextOptimize *= options.optimizeRatio;
    }
    if (progress && (inserted & 255) == 0) progress(double(inserted) / total);
  }
  if (options.areaScale == EmbedOptions::AreaScale::Sphere) search.setAreaScale(sphereAreaScale(sphere, mesh));
  AmseOptions last = options.amse;
  last.maxSweeps = options.finalSweeps;
  search.setShape(options.optimizeShape);
  {
    ScopedSeconds timed(phases.amse);
    optimizeVertexDistribution(sphere, mesh, search, last, check);
  }
  DistortionRelaxOptions relax = options.relax;
  if (relax.maxSweeps > 0) relax.maxSweeps = options.finalRelaxSweeps;
  ScopedSeconds timed(phases.relax);
  relaxDistortion(sphere, mesh, relax, {}, check);
}

}  // namespace sm
