#include "remesh/common_simplify.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "common/error.h"
#include "common/stopwatch.h"
#include "mesh/weld.h"
#include "remesh/morph_metrics.h"

namespace sm {

void SimplifyOptions::validate() const {
  if (!(maxError > 0 && maxError < 1)) throw InputError("simplify maxError must be in (0, 1)");
  if (!(maxNormalTurn > 0 && maxNormalTurn < 3.14159)) throw InputError("simplify maxNormalTurn must be in (0, π) rad");
  if (repairSweeps < 0) throw InputError("simplify repairSweeps must be >= 0");
  if (slideSweeps < 0) throw InputError("simplify slideSweeps must be >= 0");
  if (!(slideMaxError > 0 && slideMaxError <= maxError)) throw InputError("simplify slideMaxError must be in (0, maxError]");
  if (rounds < 1) throw InputError("simplify rounds must be >= 1");
  if (!(minRoundGain > 0 && minRoundGain < 1)) throw InputError("simplify minRoundGain must be in (0, 1)");
}

namespace {

using Quadric = Eigen::Matrix4d;

// The quadric of the plane of (a, b, c): its value at x is the squared distance to the plane.
void addPlane(Quadric& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double twice = n.norm();
  if (!(twice > 0)) return;
  const Vec4 p((n / twice).x(), (n / twice).y(), (n / twice).z(), -(n / twice).dot(a));
  q += p * p.transpose();
}

// The sum of squared distances to the planes: at least the largest one's.
double squaredDistances(const Quadric& q, const Vec3& x) {
  const Vec4 h(x.x(), x.y(), x.z(), 1);
  return std::max(0.0, h.dot(q * h));
}

// Each side's quadrics to the vertices of a compacted mesh (`index`: compactCommonMesh's, onto V).
void carryQuadrics(std::vector<Quadric> (&q)[2], const std::vector<int>& index, int V) {
  for (int s = 0; s < 2; ++s) {
    std::vector<Quadric> kept(V);
    for (std::size_t w = 0; w < index.size(); ++w)
      if (index[w] >= 0) kept[index[w]] = q[s][w];
    q[s] = std::move(kept);
  }
}

struct Candidate {
  double cost;
  int u, v;          // collapse u into v
  int stampU, stampV;
  bool operator<(const Candidate& o) const { return cost > o.cost; }  // the cheapest on top
};

// One pass of collapses (cheapest first) and repair sweeps over `mesh`, then its compaction.
// `locked`: the mesh's seam vertices (commonSeamVertices). `q`: per side, per vertex, the quadric
// of the planes merged into it, carried to the compacted mesh's vertices. `diag`: the sides'
// bounding-box diagonals. A collapse is also checked against the surfaces (`exact`, within
// slideMaxError: FoldSlider::keepsWithin) where u's triangles lie across a crease of a side, and
// with `exactEverywhere` every one.
void collapsePass(CommonMesh& mesh, const SphereParameterization& pa, const SphereParameterization& pb,
                  const std::vector<uint8_t>& locked, const Similarity& placement, const SimplifyOptions& options,
                  const double diag[2], std::vector<Quadric> (&q)[2], FoldSlider& exact, bool exactEverywhere,
                  SimplifyStats& st) {
  const int V = static_cast<int>(mesh.positionA.size()), T = static_cast<int>(mesh.triangles.size());
  const std::vector<Vec3>* x[2] = {&mesh.positionA, &mesh.positionB};
  const double limit[2] = {std::pow(options.maxError * diag[0], 2), std::pow(options.maxError * diag[1], 2)};
  const double tiny[2] = {1e-14 * diag[0] * diag[0], 1e-14 * diag[1] * diag[1]};
  const double cosTurn = std::cos(options.maxNormalTurn);
  // The morph's B side, for the folds (morph_metrics.h).
  const std::vector<Vec3> placedB = placement.apply(mesh.positionB);
  auto folds = [&](const std::array<int, 3>& t) {
    const auto& a = mesh.positionA;
    return options.keepMorphUnfolded &&
           foldsInMorph(a[t[0]], a[t[1]], a[t[2]], placedB[t[0]], placedB[t[1]], placedB[t[2]]);
  };

  // Seams of either side lock their vertices, but along the seam where it is straight (below).
  std::vector<SurfacePoint>* corners[2] = {&mesh.cornerA, &mesh.cornerB};
  const Mesh* surfaceOf[2] = {&pa.mesh, &pb.mesh};
  std::vector<std::vector<int>> around(V);
  for (int t = 0; t < T; ++t)
    for (int v : mesh.triangles[t]) around[v].push_back(t);

  std::vector<uint8_t> removed(T, 0);
  std::vector<int> stamp(V, 0);
  std::priority_queue<Candidate> heap;
  auto cost = [&](int u, int v) {
    double c = 0;
    for (int s = 0; s < 2; ++s)
      c = std::max(c, squaredDistances(q[s][u] + q[s][v], (*x[s])[v]) / limit[s]);
    return c;
  };
  std::vector<int> ringU, ringV, common, aboutU;
  std::vector<std::array<int, 3>> before, after, others;
  const double bound[2] = {options.slideMaxError * diag[0], options.slideMaxError * diag[1]};
  // Corner 3t + k of triangle t at its vertex w.
  auto cornerOf = [&](int t, int w) {
    const auto& tri = mesh.triangles[t];
    return 3 * t + static_cast<int>(std::find(tri.begin(), tri.end(), w) - tri.begin());
  };
  auto has = [&](int t, int w) { return std::find(mesh.triangles[t].begin(), mesh.triangles[t].end(), w) != mesh.triangles[t].end(); };
  // Whether u may go into v along its seams: on each side whose seam u is on, the seam comes into
  // u from v and leaves to one other neighbour w, the corners differing across both edges at both
  // ends, and u lies on the straight segment v–w and is no vertex of that side's mesh. Then that
  // segment is where the seam runs: every vertex of the seam's own mesh stays, so u, v and w lie on
  // one edge of that mesh, and its attributes are linear along it — the collapse keeps the seam
  // and its attributes exactly.
  auto alongSeams = [&](int u, int v) {
    for (int s = 0; s < 2; ++s) {
      if (!(locked[u] & seamOfSide(s))) continue;
      const auto& C = *corners[s];
      const Mesh& m = *surfaceOf[s];
      int found = 0, other = -1;
      bool fromV = false;
      for (int t : around[u]) {
        if (removed[t]) continue;
        const int cu = cornerOf(t, u);
        if (!(C[cu].weights.maxCoeff() < 1 - 1e-9)) return false;
        const int w = mesh.triangles[t][(cu % 3 + 1) % 3];
        int o = -1;  // the triangle across u–w
        for (int t2 : around[u])
          if (t2 != t && !removed[t2] && has(t2, w)) o = t2;
        if (o < 0) return false;
        const Across across = cornersAcross(m, C[cu], C[cornerOf(o, u)], C[cornerOf(t, w)], C[cornerOf(o, w)]);
        if (across == Across::Alike) continue;
        if (across == Across::Crossed || ++found > 2) return false;
        if (w == v) fromV = true;
        else other = w;
      }
      if (found != 2 || !fromV) return false;
      const auto& X = *x[s];
      if (!insideSegment(X[u], X[v], X[other])) return false;
    }
    return true;
  };
  auto offer = [&](int u, int v) {
    if (locked[u] && !alongSeams(u, v)) return;
    const double c = cost(u, v);
    if (c <= 1) heap.push({c, u, v, stamp[u], stamp[v]});
  };
  for (int t = 0; t < T; ++t)
    for (int k = 0; k < 3; ++k) offer(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]);

  auto ring = [&](int v, std::vector<int>& out) {
    out.clear();
    for (int t : around[v])
      if (!removed[t])
        for (int a : mesh.triangles[t])
          if (a != v) out.push_back(a);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  };
  auto normal = [&](int s, const std::array<int, 3>& t) {
    return Vec3(((*x[s])[t[1]] - (*x[s])[t[0]]).cross((*x[s])[t[2]] - (*x[s])[t[0]]));
  };
  // Whether triangle `after` may replace `before` on side s: not degenerate, not turned by more
  // than maxNormalTurn (a degenerate `before` has no direction to keep).
  auto keeps = [&](int s, const std::array<int, 3>& before, const std::array<int, 3>& after) {
    const Vec3 was = normal(s, before), is = normal(s, after);
    if (!(is.norm() > tiny[s])) return false;
    return !(was.norm() > tiny[s] && was.dot(is) < cosTurn * was.norm() * is.norm());
  };

  // Whether u's triangles lie in flat-shaded triangles of more than one normal on a side: across a
  // crease, where the quadrics do not bound what replaces them (a fan from v over the crease cuts
  // it; deer↔husky's A side reached 0.331 % of its diagonal, against a bound of 0.2 %).
  auto acrossCrease = [&](int u) {
    for (int s = 0; s < 2; ++s) {
      const Mesh& m = *surfaceOf[s];
      const SurfacePoint* first = nullptr;
      for (int t : around[u]) {
        if (removed[t]) continue;
        for (int k = 0; k < 3; ++k) {
          const SurfacePoint& at = (*corners[s])[3 * t + k];
          if (!flatShaded(m, at.triangle)) continue;
          if (!first) first = &at;
          else if (!sameCornerNormal(m, *first, at)) return true;
        }
      }
    }
    return false;
  };

  // Collapses u into v if it keeps the mesh valid (see the top of the header) and, with
  // keepMorphUnfolded, leaves fewer triangles folding in the morph around u than before
  // (`gain`: strictly fewer). Returns whether it did.
  auto collapse = [&](int u, int v, bool gain) {
    if (stamp[u] < 0 || stamp[v] < 0 || (locked[u] && !alongSeams(u, v))) return false;
    ring(u, ringU);
    if (!std::binary_search(ringU.begin(), ringU.end(), v)) return false;
    ring(v, ringV);
    common.clear();
    std::set_intersection(ringU.begin(), ringU.end(), ringV.begin(), ringV.end(), std::back_inserter(common));
    if (common.size() != 2) return false;  // the link condition
    int foldsBefore = 0, foldsAfter = 0;
    before.clear(), after.clear();
    for (int t : around[u]) {
      if (removed[t]) continue;
      const auto& tri = mesh.triangles[t];
      foldsBefore += folds(tri);
      before.push_back(tri);
      if (has(t, v)) continue;
      std::array<int, 3> moved = tri;
      for (int& a : moved)
        if (a == u) a = v;
      for (int s = 0; s < 2; ++s)
        if (!keeps(s, tri, moved)) return false;
      foldsAfter += folds(moved);
      after.push_back(moved);
    }
    if (foldsAfter > foldsBefore - (gain ? 1 : 0)) return false;
    if (exactEverywhere || acrossCrease(u)) {
      aboutU.clear();
      for (int w : ringU)
        for (int t : around[w])
          if (!removed[t] && !has(t, u)) aboutU.push_back(t);
      std::sort(aboutU.begin(), aboutU.end());
      aboutU.erase(std::unique(aboutU.begin(), aboutU.end()), aboutU.end());
      others.clear();
      for (int t : aboutU) others.push_back(mesh.triangles[t]);
      for (int s = 0; s < 2; ++s)
        if (!exact.keepsWithin(s, *x[s], before, after, others, bound[s])) return false;
    }
    // Collapse. u's corners take v's place on both sides, as v is in a triangle they shared; on a
    // side whose seam u is on, the one on their side of the seam (alongSeams: the seam splits u's
    // triangles in two at u–v, each side's corners alike at u); elsewhere the one whose normal at u
    // they share, if only one does (on a crease along u–v).
    int gone[2] = {-1, -1};  // the two triangles with edge u–v
    for (int t : around[u])
      if (!removed[t] && has(t, v)) gone[gone[0] < 0 ? 0 : 1] = t;
    if (gone[1] < 0) return false;
    for (int t : gone) removed[t] = 1;
    for (int t : around[u]) {
      if (removed[t]) continue;
      const int c = cornerOf(t, u);
      for (int s = 0; s < 2; ++s) {
        auto& C = *corners[s];
        const Mesh& m = *surfaceOf[s];
        const SurfacePoint &at0 = C[cornerOf(gone[0], u)], &at1 = C[cornerOf(gone[1], u)];
        const bool far = (locked[u] & seamOfSide(s)) ? !sameCornerAttributes(m, C[c], at0)
                                                     : !sameCornerNormal(m, C[c], at0) && sameCornerNormal(m, C[c], at1);
        C[c] = C[cornerOf(gone[far ? 1 : 0], v)];
      }
      mesh.triangles[t][c % 3] = v;
      around[v].push_back(t);
    }
    around[u].clear();
    for (int s = 0; s < 2; ++s) q[s][v] += q[s][u];
    stamp[u] = -1;
    ++stamp[v];
    std::erase_if(around[v], [&](int t) { return removed[t] != 0; });
    return true;
  };

  while (!heap.empty()) {
    const Candidate c = heap.top();
    heap.pop();
    if (stamp[c.u] != c.stampU || stamp[c.v] != c.stampV) continue;
    if (!collapse(c.u, c.v, false)) continue;
    ring(c.v, ringV);
    for (int n : ringV) offer(c.v, n), offer(n, c.v);
  }

  // Repair: a triangle that still folds somewhere in the morph loses an edge, if a collapse
  // within the error bounds leaves fewer folds around it.
  for (int sweep = 0; options.keepMorphUnfolded && sweep < options.repairSweeps; ++sweep) {
    int repaired = 0;
    for (int t = 0; t < T; ++t) {
      if (removed[t] || !folds(mesh.triangles[t])) continue;
      bool done = false;
      for (int k = 0; k < 3 && !done; ++k) {
        const int i = mesh.triangles[t][k], j = mesh.triangles[t][(k + 1) % 3];
        done = (cost(i, j) <= 1 && collapse(i, j, true)) || (cost(j, i) <= 1 && collapse(j, i, true));
      }
      repaired += done;
    }
    st.foldsRepaired += repaired;
    if (repaired == 0) break;
  }

  // Compact, the quadrics carried.
  const std::vector<int> index = compactCommonMesh(mesh, removed);
  carryQuadrics(q, index, static_cast<int>(mesh.positionA.size()));
}

}  // namespace

SimplifyStats simplifyCommonMesh(CommonMesh& mesh, const SphereParameterization& pa, const SphereParameterization& pb,
                                 const Similarity& placement, const SimplifyOptions& options,
                                 const std::function<void(double)>& progress) {
  options.validate();
  const Stopwatch watch;
  SimplifyStats st;
  st.trianglesBefore = static_cast<int>(mesh.triangles.size());
  st.verticesBefore = static_cast<int>(mesh.positionA.size());
  const double diag[2] = {boundingBoxDiagonal(mesh.positionA), boundingBoxDiagonal(mesh.positionB)};
  const std::vector<Vec3>* x[2] = {&mesh.positionA, &mesh.positionB};
  std::vector<Quadric> q[2];
  for (int s = 0; s < 2; ++s) {
    q[s].assign(mesh.positionA.size(), Quadric::Zero());
    for (const auto& [i, j, k] : mesh.triangles)
      for (int v : {i, j, k}) addPlane(q[s][v], (*x[s])[i], (*x[s])[j], (*x[s])[k]);
  }

  // Rounds of collapses and slides (see the header), until one takes away less than minRoundGain
  // of the folds. From the second on, the collapses are checked against the surfaces as the slides
  // are: the slid triangles are off the overlay's planes, which the quadrics carried still are.
  const bool slides = options.keepMorphUnfolded && options.slideSweeps > 0;
  FoldSlider slider(pa, pb);
  FoldSlideOptions slide;
  slide.maxError = options.slideMaxError;
  slide.maxNormalTurn = options.maxNormalTurn;
  slide.sweeps = options.slideSweeps;
  slide.removals = options.slideRemovals;
  slide.seamRemovals = options.slideSeamRemovals;
  // Shares: the first round's collapses 0.5, its slides 0.5–0.75, each next round half what is left.
  double share = 0.5;
  bool lastChanged = false;
  for (int round = 0; round < options.rounds; ++round) {
    const std::vector<uint8_t> seams = commonSeamVertices(mesh, pa.mesh, pb.mesh);
    if (round == 0) st.seamVertices = static_cast<int>(std::count_if(seams.begin(), seams.end(), [](uint8_t s) { return s != 0; }));
    collapsePass(mesh, pa, pb, seams, placement, options, diag, q, slider, round > 0, st);
    ++st.rounds;
    if (progress && round == 0) progress(share);
    if (!slides) break;
    const double from = share, span = round == 0 ? 0.25 : 0.5 * (1 - share);
    const FoldSlideStats s = slider.slide(mesh, placement, slide, [&](double f) {
      if (progress) progress(from + span * f);
    });
    share = from + span;
    if (!s.keptVertex.empty()) carryQuadrics(q, s.keptVertex, static_cast<int>(mesh.positionA.size()));
    const int before = round == 0 ? s.foldsBefore : st.slid.foldsAfter;
    if (round == 0) st.slid.foldsBefore = s.foldsBefore;
    st.slid.foldsAfter = s.foldsAfter;
    st.slid.slides += s.slides, st.slid.flips += s.flips, st.slid.removals += s.removals,
    st.slid.seamRemovals += s.seamRemovals, st.slid.seconds += s.seconds;
    st.roundFolds.push_back(s.foldsAfter);
    lastChanged = s.slides + s.flips + s.removals > 0;
    if (s.foldsAfter == 0 || before - s.foldsAfter < options.minRoundGain * before) break;
  }
  // What the last slides left removable (see the header).
  if (lastChanged) {
    const int was = static_cast<int>(mesh.triangles.size());
    collapsePass(mesh, pa, pb, commonSeamVertices(mesh, pa.mesh, pb.mesh), placement, options, diag, q, slider, true, st);
    st.finalCollapses = was - static_cast<int>(mesh.triangles.size());
  }
  if (options.keepMorphUnfolded) {
    const std::vector<Vec3> placedB = placement.apply(mesh.positionB);
    const auto& a = mesh.positionA;
    for (const auto& [i, j, k] : mesh.triangles) st.foldsAfter += foldsInMorph(a[i], a[j], a[k], placedB[i], placedB[j], placedB[k]);
  }
  st.trianglesAfter = static_cast<int>(mesh.triangles.size());
  st.verticesAfter = static_cast<int>(mesh.positionA.size());
  st.seconds = watch.seconds();
  return st;
}

}  // namespace sm
