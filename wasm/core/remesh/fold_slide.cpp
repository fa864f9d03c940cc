#include "remesh/fold_slide.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <span>

#include "common/error.h"
#include "common/stopwatch.h"
#include "mesh/surface_distance.h"
#include "mesh/weld.h"
#include "remesh/morph_metrics.h"
#include "segment/dual_graph.h"

namespace sm {

void FoldSlideOptions::validate() const {
  if (!(maxError > 0 && maxError < 1)) throw InputError("fold slide maxError must be in (0, 1)");
  if (!(maxNormalTurn > 0 && maxNormalTurn < std::numbers::pi)) throw InputError("fold slide maxNormalTurn must be in (0, π) rad");
  if (!(margin > 0 && margin <= 1)) throw InputError("fold slide margin must be in (0, 1]");
  if (directions < 1) throw InputError("fold slide directions must be >= 1");
  if (sweeps < 0) throw InputError("fold slide sweeps must be >= 0");
  if (removalRing < 3) throw InputError("fold slide removalRing must be >= 3");
}

namespace {

using Triangle = std::array<int, 3>;

double segmentPointDistance(const Vec3& q, const Vec3& r, const Vec3& p) {
  const Vec3 d = r - q;
  const double t = d.squaredNorm() > 0 ? std::clamp((p - q).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (q + t * d - p).norm();
}

// The distance from p to the nearest of `tris` (vertex triples into X).
double distanceToTriangles(const std::vector<Vec3>& X, std::span<const Triangle> tris, const Vec3& p) {
  double least = INFINITY;
  for (const auto& [i, j, k] : tris) least = std::min(least, (closestPointOnTriangle(p, X[i], X[j], X[k]) - p).norm());
  return least;
}

// One side's surface: its mesh, exact distances to it, and per triangle t the triangle across its
// edge t[k] → t[k + 1] where no seam separates the two (−1 on a seam, an open or non-manifold edge,
// or between triangles that disagree in orientation).
struct Surface {
  const Mesh& mesh;
  SurfaceDistance exact;
  std::vector<std::array<int, 3>> across;
  std::vector<int> mark, seen;  // per triangle: the last `reach` that took it, that looked at it
  int visit = 0;
  std::vector<int> near;        // scratch
  std::vector<Vec3> covered;

  explicit Surface(const Mesh& m)
      : mesh(m), exact(m.positions, m.triangles), across(triangleNeighbors(m.triangles)), mark(m.triangles.size(), -1),
        seen(m.triangles.size(), -1) {
    for (std::size_t t = 0; t < across.size(); ++t)
      for (int k = 0; k < 3; ++k)
        if (across[t][k] >= 0 && !continuous(static_cast<int>(t), k)) across[t][k] = -1;
  }

  // Whether t and the triangle across its edge k agree in orientation and in their corners'
  // attributes at both ends of that edge.
  bool continuous(int t, int k) const {
    const int o = across[t][k];
    const auto &one = mesh.triangles[t], &two = mesh.triangles[o];
    const auto k2 = static_cast<int>(std::find(two.begin(), two.end(), one[(k + 1) % 3]) - two.begin());
    if (two[(k2 + 1) % 3] != one[k]) return false;  // the same way round
    return sameCornerAttributes(mesh, {t, Vec3::Unit(k)}, {o, Vec3::Unit((k2 + 1) % 3)}) &&
           sameCornerAttributes(mesh, {t, Vec3::Unit((k + 1) % 3)}, {o, Vec3::Unit(k2)});
  }

  Vec3 corner(int t, int k) const { return mesh.positions[mesh.triangles[t][k]]; }
  Vec3 at(const SurfacePoint& s) const {
    return s.weights[0] * corner(s.triangle, 0) + s.weights[1] * corner(s.triangle, 1) + s.weights[2] * corner(s.triangle, 2);
  }
  Vec3 unitNormal(int t) const { return (corner(t, 1) - corner(t, 0)).cross(corner(t, 2) - corner(t, 0)).normalized(); }

  // The triangles reached from `seeds` across edges without a seam, each within `radius` of p,
  // in `out` (at most `cap` of them).
  void reach(const std::vector<int>& seeds, const Vec3& p, double radius, std::size_t cap, std::vector<int>& out) {
    ++visit;
    out.clear();
    for (int t : seeds)
      if (mark[t] != visit) mark[t] = seen[t] = visit, out.push_back(t);
    for (std::size_t n = 0; n < out.size() && out.size() < cap; ++n)
      for (int k = 0; k < 3; ++k) {
        const int o = across[out[n]][k];
        if (o < 0 || seen[o] == visit) continue;
        seen[o] = visit;
        if ((closestPointOnTriangle(p, corner(o, 0), corner(o, 1), corner(o, 2)) - p).norm() <= radius)
          mark[o] = visit, out.push_back(o);
      }
  }

  // In `out`, the surface's samples in the box [lo, hi] that `within` takes, of the triangles within
  // `radius` of p. Denser than Hausdorff's (a 4 × 4 grid and the centroid): the character's own
  // mesh, whose samples the figure takes, is coarser than this one (segmentation refined it), and
  // its samples lie between these.
  template <class Within>
  void collectSamples(const Vec3& p, double radius, const Vec3& lo, const Vec3& hi, Within&& within, std::vector<Vec3>& out) {
    out.clear();
    exact.trianglesNear(p, radius, near);
    auto look = [&](const Vec3& w) {
      if ((w.array() >= lo.array()).all() && (w.array() <= hi.array()).all() && within(w)) out.push_back(w);
    };
    for (int t : near) {
      const Vec3 q0 = corner(t, 0), q1 = corner(t, 1), q2 = corner(t, 2);
      if ((q0.cwiseMax(q1).cwiseMax(q2).array() < lo.array()).any() || (q0.cwiseMin(q1).cwiseMin(q2).array() > hi.array()).any())
        continue;
      for (int i = 0; i <= 4; ++i)
        for (int j = 0; i + j <= 4; ++j) look((i * q0 + j * q1 + (4 - i - j) * q2) / 4);
      look((q0 + q1 + q2) / 3);
    }
  }

  // Whether the triangles `after` (vertex triples into X) may replace `before` within `bound` of
  // this surface: their edges that are new and their centroids lie within it, and every sample
  // that `before` covered within it stays covered, by `after` or by `others`.
  bool keepsWithin(const std::vector<Vec3>& X, std::span<const Triangle> before, std::span<const Triangle> after,
                   std::span<const Triangle> others, double bound) {
    auto isEdgeOf = [](std::span<const Triangle> tris, int i, int j) {
      for (const Triangle& t : tris)
        for (int k = 0; k < 3; ++k)
          if ((t[k] == i && t[(k + 1) % 3] == j) || (t[k] == j && t[(k + 1) % 3] == i)) return true;
      return false;
    };
    for (const Triangle& t : after) {
      if (!(exact.distance((X[t[0]] + X[t[1]] + X[t[2]]) / 3) <= bound)) return false;
      for (int k = 0; k < 3; ++k)
        if (!isEdgeOf(before, t[k], t[(k + 1) % 3]) && !(exact.distance(0.5 * (X[t[k]] + X[t[(k + 1) % 3]])) <= bound))
          return false;
    }
    Vec3 centre = Vec3::Zero(), lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (const Triangle& t : before)
      for (int v : t) centre += X[v] / double(3 * before.size()), lo = lo.cwiseMin(X[v]), hi = hi.cwiseMax(X[v]);
    double radius = 0;
    for (const Triangle& t : before)
      for (int v : t) radius = std::max(radius, (X[v] - centre).norm());
    lo.array() -= bound, hi.array() += bound;
    collectSamples(centre, radius + bound, lo, hi, [&](const Vec3& w) { return distanceToTriangles(X, before, w) <= bound; },
                   covered);
    for (const Vec3& w : covered)
      if (!(distanceToTriangles(X, after, w) <= bound) && !(distanceToTriangles(X, others, w) <= bound))
        return false;  // (`others` last: `after` covers most)
    return true;
  }

  // The point nearest to q of the triangles that the last `reach` got to, given one of them
  // within `within` of q (`scratch`: room for the candidates).
  SurfacePoint nearestReached(const Vec3& q, double within, std::vector<int>& scratch) const {
    exact.trianglesNear(q, within, scratch);
    SurfacePoint best;
    double least = INFINITY;
    for (int t : scratch) {
      if (mark[t] != visit) continue;
      const Vec3 y = closestPointOnTriangle(q, corner(t, 0), corner(t, 1), corner(t, 2));
      if (const double d = (y - q).squaredNorm(); d < least)
        least = d, best = {t, planarBarycentric(y, corner(t, 0), corner(t, 1), corner(t, 2))};
    }
    return best;
  }
};

// How a place is judged: the folding triangles, then Σ (τ − m)² over those whose fold margin m
// is below τ.
struct Score {
  int folds = 0;
  double penalty = 0;
  bool beats(const Score& o) const { return folds < o.folds || (folds == o.folds && penalty < o.penalty * (1 - 1e-9)); }
};

}  // namespace

struct FoldSlider::Surfaces {
  Surface side[2];
};

FoldSlider::FoldSlider(const SphereParameterization& pa, const SphereParameterization& pb)
    : surfaces_(new Surfaces{{Surface(pa.mesh), Surface(pb.mesh)}}), pa_(pa), pb_(pb) {}

FoldSlider::~FoldSlider() = default;

bool FoldSlider::keepsWithin(int side, const std::vector<Vec3>& x, std::span<const std::array<int, 3>> before,
                             std::span<const std::array<int, 3>> after, std::span<const std::array<int, 3>> others,
                             double bound) {
  return surfaces_->side[side].keepsWithin(x, before, after, others, bound);
}

FoldSlideStats slideFoldingVertices(CommonMesh& mesh, const SphereParameterization& pa,
                                    const SphereParameterization& pb, const Similarity& placement,
                                    const FoldSlideOptions& options, const std::function<void(double)>& progress) {
  return FoldSlider(pa, pb).slide(mesh, placement, options, progress);
}

FoldSlideStats FoldSlider::slide(CommonMesh& mesh, const Similarity& placement, const FoldSlideOptions& options,
                                 const std::function<void(double)>& progress) {
  options.validate();
  const Stopwatch watch;
  const int V = static_cast<int>(mesh.positionA.size()), T = static_cast<int>(mesh.triangles.size());
  std::vector<Vec3>* x[2] = {&mesh.positionA, &mesh.positionB};
  std::vector<SurfacePoint>* corners[2] = {&mesh.cornerA, &mesh.cornerB};
  Surface (&surface)[2] = surfaces_->side;
  const double diag[2] = {boundingBoxDiagonal(mesh.positionA), boundingBoxDiagonal(mesh.positionB)};
  const double bound[2] = {options.maxError * diag[0], options.maxError * diag[1]};
  const double tiny[2] = {1e-14 * diag[0] * diag[0], 1e-14 * diag[1] * diag[1]};
  const double cosTurn = std::cos(options.maxNormalTurn), tau = options.margin;
  const std::vector<uint8_t> seam = commonSeamVertices(mesh, pa_.mesh, pb_.mesh);
  std::vector<Vec3> placedB = placement.apply(mesh.positionB);
  std::vector<std::vector<int>> around(V);  // a vertex's corners 3t + k
  for (int c = 0; c < 3 * T; ++c) around[mesh.triangles[c / 3][c % 3]].push_back(c);

  const auto& a = mesh.positionA;
  auto foldsOf = [&](const std::array<int, 3>& t) {
    const auto& [i, j, k] = t;
    return int(foldsInMorph(a[i], a[j], a[k], placedB[i], placedB[j], placedB[k]));
  };
  auto folds = [&](int t) { return foldsOf(mesh.triangles[t]) != 0; };
  auto penaltyOf = [&](const std::array<int, 3>& t) {
    const auto& [i, j, k] = t;
    const double m = morphFoldMargin(a[i], a[j], a[k], placedB[i], placedB[j], placedB[k], tau);
    return m < tau ? (tau - m) * (tau - m) : 0.0;
  };
  auto add = [&](Score& s, const std::array<int, 3>& t) { s.folds += foldsOf(t), s.penalty += penaltyOf(t); };
  // v's triangles' score where it may beat `best`; else only a fold count above best's (the folds
  // first: the margins cost more).
  auto scoreAround = [&](int v, const Score& best) {
    Score s;
    for (int c : around[v])
      if ((s.folds += foldsOf(mesh.triangles[c / 3])) > best.folds) return s;
    for (int c : around[v]) s.penalty += penaltyOf(mesh.triangles[c / 3]);
    return s;
  };
  // The least cosine between triangle `t` (its corners `at`) on side s and the surface under
  // each corner; −2 if it degenerates.
  auto leastCosine = [&](int s, const std::array<int, 3>& t, const SurfacePoint* const at[3]) {
    const auto& X = *x[s];
    const Vec3 n = (X[t[1]] - X[t[0]]).cross(X[t[2]] - X[t[0]]);
    const double length = n.norm();
    if (!(length > tiny[s])) return -2.0;
    double least = 1;
    for (int k = 0; k < 3; ++k) least = std::min(least, n.dot(surface[s].unitNormal(at[k]->triangle)) / length);
    return least;
  };
  // leastCosine of triangle t at its own corners on side s.
  auto cosineAsItIs = [&](int s, int t) {
    const auto& C = *corners[s];
    const SurfacePoint* at[3] = {&C[3 * t], &C[3 * t + 1], &C[3 * t + 2]};
    return leastCosine(s, mesh.triangles[t], at);
  };
  auto distanceToStar = [&](int s, int v, const Vec3& p) {
    double least = INFINITY;
    for (int c : around[v]) least = std::min(least, distanceToTriangles(*x[s], {&mesh.triangles[c / 3], 1}, p));
    return least;
  };

  std::vector<int> seeds, reach, scratch, neighbourhood;
  std::vector<Triangle> others;
  // The triangles with a corner at one of `vertices`' ring (what may cover what they uncover).
  auto collectNeighbourhood = [&](std::initializer_list<int> vertices) {
    neighbourhood.clear();
    for (int v : vertices)
      for (int c : around[v])
        for (int w : mesh.triangles[c / 3])
          for (int c2 : around[w]) neighbourhood.push_back(c2 / 3);
    std::sort(neighbourhood.begin(), neighbourhood.end());
    neighbourhood.erase(std::unique(neighbourhood.begin(), neighbourhood.end()), neighbourhood.end());
  };
  auto neighbourhoodCovers = [&](int s, const Vec3& p) {
    const auto& X = *x[s];
    for (int t : neighbourhood) {
      const auto& [i, j, k] = mesh.triangles[t];
      if ((closestPointOnTriangle(p, X[i], X[j], X[k]) - p).norm() <= bound[s]) return true;
    }
    return false;
  };
  std::vector<Vec3> covered;
  std::vector<double> cosNow;

  // Moves v to its best allowed place on either side (see the header), if that beats where it
  // is; returns whether it moved.
  const double radii[] = {0.1, 0.2, 0.35, 0.5, 0.7};
  auto slide = [&](int v) {
    Score best = scoreAround(v, Score{.folds = 1 << 30});
    int bestSide = -1;
    SurfacePoint bestAt;
    for (int s = 0; s < 2; ++s) {
      if (seam[v] & seamOfSide(s)) continue;  // its corners there stay where they are
      std::vector<Vec3>& X = *x[s];
      const Vec3 p = X[v];
      Vec3 n = Vec3::Zero();
      double sum = 0, longest = 0, height = INFINITY;  // height: to the nearest opposite edge
      seeds.clear();
      for (int c : around[v]) {
        const auto& tri = mesh.triangles[c / 3];
        const Vec3 &q = X[tri[(c + 1) % 3]], &r = X[tri[(c + 2) % 3]];
        n += (q - p).cross(r - p);
        sum += (q - p).norm();
        longest = std::max({longest, (q - p).norm(), (r - p).norm()});
        height = std::min(height, segmentPointDistance(q, r, p));
        seeds.push_back((*corners[s])[c].triangle);
      }
      if (!(n.norm() > tiny[s]) || !(longest > 0)) continue;
      n.normalize();
      const double mean = sum / double(around[v].size());
      surface[s].reach(seeds, p, longest + bound[s], 4096, reach);
      Vec3 lo = p, hi = p;
      for (int c : around[v])
        for (int w : mesh.triangles[c / 3]) lo = lo.cwiseMin(X[w]), hi = hi.cwiseMax(X[w]);
      lo.array() -= bound[s], hi.array() += bound[s];
      surface[s].collectSamples(p, longest + bound[s], lo, hi, [&](const Vec3& w) { return distanceToStar(s, v, w) <= bound[s]; },
                                covered);
      covered.push_back(p);
      // What the triangles about the star, which do not move, cover stays covered.
      collectNeighbourhood({v});
      std::erase_if(neighbourhood, [&](int t) { return std::find(mesh.triangles[t].begin(), mesh.triangles[t].end(), v) != mesh.triangles[t].end(); });
      std::erase_if(covered, [&](const Vec3& w) { return neighbourhoodCovers(s, w); });
      cosNow.clear();
      for (int c : around[v]) cosNow.push_back(cosineAsItIs(s, c / 3));
      const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
      for (int ring = 0; ring < 10; ++ring)
        for (int d = 0; d < options.directions; ++d) {
          // Rings at shares of the distance to the nearest opposite edge, then of the mean edge.
          const double r = radii[ring % 5] * (ring < 5 ? height : mean);
          const double phi = 2 * std::numbers::pi * (d + 0.5 * (ring % 2)) / options.directions;
          // p, a reached point, is r from the candidate: the nearest is no further.
          const SurfacePoint to = surface[s].nearestReached(p + r * (std::cos(phi) * e1 + std::sin(phi) * e2), r * (1 + 1e-9), scratch);
          if (to.triangle < 0) continue;
          const Vec3 y = surface[s].at(to);
          if (!((y - p).norm() > 1e-9 * mean)) continue;
          X[v] = y;
          if (s == 1) placedB[v] = placement.apply(y);
          bool allowed = true;
          for (std::size_t n2 = 0; n2 < around[v].size() && allowed; ++n2) {
            const int c = around[v][n2];
            const auto& C = *corners[s];
            const SurfacePoint* at[3] = {&C[c - c % 3], &C[c - c % 3 + 1], &C[c - c % 3 + 2]};
            at[c % 3] = &to;
            allowed = leastCosine(s, mesh.triangles[c / 3], at) >= std::min(cosTurn, cosNow[n2]);
          }
          const Score here = allowed ? scoreAround(v, best) : best;
          if (allowed && here.beats(best)) {
            // Within the bound: what moved (the edges at v, the centroids) from the surface, and
            // the covered samples from v's triangles.
            for (std::size_t n2 = 0; n2 < around[v].size() && allowed; ++n2) {
              const int c = around[v][n2];
              const auto& tri = mesh.triangles[c / 3];
              const Vec3 &q = X[tri[(c + 1) % 3]], &r2 = X[tri[(c + 2) % 3]];
              for (const Vec3& sample : {Vec3(0.5 * (y + q)), Vec3(0.5 * (y + r2)), Vec3((y + q + r2) / 3)})
                allowed = allowed && surface[s].exact.distance(sample) <= bound[s];
            }
            for (std::size_t w = 0; w < covered.size() && allowed; ++w)
              allowed = distanceToStar(s, v, covered[w]) <= bound[s];
            if (allowed) best = here, bestSide = s, bestAt = to;
          }
          X[v] = p;
          if (s == 1) placedB[v] = placement.apply(p);
        }
    }
    if (bestSide < 0) return false;
    (*x[bestSide])[v] = surface[bestSide].at(bestAt);
    if (bestSide == 1) placedB[v] = placement.apply(mesh.positionB[v]);
    for (int c : around[v]) (*corners[bestSide])[c] = bestAt;
    return true;
  };

  // The triangle across t's edge p→q (the one with q→p), −1 if none.
  auto opposite = [&](int t, int p, int q) {
    for (int c : around[q])
      if (c / 3 != t && mesh.triangles[c / 3][(c % 3 + 1) % 3] == p) return c / 3;
    return -1;
  };
  // Flips t's edge k (p→q) to the quad's other diagonal r–s if that is allowed on both sides as
  // a slide is (no seam along p–q, no turn against the surface, within the bound) and beats the
  // two triangles as they are; returns whether it did.
  auto flip = [&](int t, int k) {
    const std::array<int, 3> one = mesh.triangles[t];
    const int p = one[k], q = one[(k + 1) % 3], r = one[(k + 2) % 3];
    const int t2 = opposite(t, p, q);
    if (t2 < 0 || mesh.trianglePair[t2] != mesh.trianglePair[t]) return false;
    const std::array<int, 3> two = mesh.triangles[t2];
    const int k2 = static_cast<int>(std::find(two.begin(), two.end(), q) - two.begin());
    const int s = two[(k2 + 2) % 3];
    if (s == r) return false;
    for (int c : around[r])
      if (std::find(mesh.triangles[c / 3].begin(), mesh.triangles[c / 3].end(), s) != mesh.triangles[c / 3].end())
        return false;  // r–s is an edge already
    const int cp = 3 * t + k, cq = 3 * t + (k + 1) % 3, cr = 3 * t + (k + 2) % 3;
    const int cq2 = 3 * t2 + k2, cp2 = 3 * t2 + (k2 + 1) % 3, cs = 3 * t2 + (k2 + 2) % 3;
    const std::array<int, 3> n1 = {p, s, r}, n2 = {s, q, r};
    Score before, after;
    add(before, one), add(before, two), add(after, n1), add(after, n2);
    if (!after.beats(before)) return false;
    collectNeighbourhood({p, q, r, s});
    others.clear();
    for (int o : neighbourhood)
      if (o != t && o != t2) others.push_back(mesh.triangles[o]);
    for (int side = 0; side < 2; ++side) {
      const auto& C = *corners[side];
      const Mesh& m = surface[side].mesh;
      if (!sameCornerAttributes(m, C[cp], C[cp2]) || !sameCornerAttributes(m, C[cq], C[cq2])) return false;
      const SurfacePoint *atOne[3] = {&C[cp], &C[cq], &C[cr]}, *atTwo[3] = {&C[cq2], &C[cp2], &C[cs]};
      const SurfacePoint *at1[3] = {&C[cp], &C[cs], &C[cr]}, *at2[3] = {&C[cs], &C[cq], &C[cr]};
      const double was = std::min(leastCosine(side, one, atOne), leastCosine(side, {q, p, s}, atTwo));
      if (std::min(leastCosine(side, n1, at1), leastCosine(side, n2, at2)) < std::min(cosTurn, was)) return false;
      const Triangle was2[2] = {one, two}, is2[2] = {n1, n2};
      if (!surface[side].keepsWithin(*x[side], was2, is2, others, bound[side])) return false;
    }
    const int from1[3] = {cp, cs, cr}, from2[3] = {cs, cq, cr};  // p s r, s q r
    SurfacePoint ca[6], cb[6];
    for (int c = 0; c < 3; ++c) {
      ca[c] = mesh.cornerA[from1[c]], cb[c] = mesh.cornerB[from1[c]];
      ca[3 + c] = mesh.cornerA[from2[c]], cb[3 + c] = mesh.cornerB[from2[c]];
    }
    for (int w : {p, q, r, s}) std::erase_if(around[w], [&](int c) { return c / 3 == t || c / 3 == t2; });
    mesh.triangles[t] = n1, mesh.triangles[t2] = n2;
    for (int c = 0; c < 3; ++c) {
      mesh.cornerA[3 * t + c] = ca[c], mesh.cornerB[3 * t + c] = cb[c];
      mesh.cornerA[3 * t2 + c] = ca[3 + c], mesh.cornerB[3 * t2 + c] = cb[3 + c];
      around[n1[c]].push_back(3 * t + c);
      around[n2[c]].push_back(3 * t2 + c);
    }
    return true;
  };

  // Removes v and triangulates its ring anew (see the header); returns whether it did. The dead
  // triangles (two per removal) leave the mesh at the end.
  std::vector<uint8_t> dead(T, 0);
  std::vector<int> ring, star;             // v's ring in order; star[i]: v's corner in (v, ring[i], ring[i + 1])
  /// Per side and sheet, each ring vertex's corner in the star. Sheet 0 is the star's triangles
  /// from ring position `cut[0]` to `cut[1]`, sheet 1 the rest; without a seam at v both are alike.
  std::vector<SurfacePoint> ringAt[2][2];
  int cut[2] = {0, 0};
  std::vector<double> cost;                // cost[i·n + j]: the least of the triangulations of poly i … j
  std::vector<int> split;                  // and the apex of its triangle on i–j
  std::vector<int> poly;                   // a polygon of ring positions
  std::vector<std::array<SurfacePoint, 6>> freshAt;  // per new triangle, its corners on A, then B
  std::vector<std::pair<int, int>> todo;
  std::vector<Triangle> star3, fresh;
  // A fold outweighs the penalty of any ring: (τ − m)² ≤ 4 per triangle.
  const double kNever = 1e30, kPerFold = 1e6;
  // The star's corner 3t + k after corner c in its triangle.
  auto nextCorner = [](int c, int by) { return c - c % 3 + (c % 3 + by) % 3; };
  // Where v is on a seam of side s: whether the seam runs straight through v, between two ring
  // vertices p = ring[a] and q = ring[b] (a < b), as the collapse's alongSeams asks: the corners
  // differ across v–p and v–q at both ends and alike across every other edge at v, v is no vertex
  // of that side's mesh and lies on the straight segment p–q. Then v, p and q lie on one edge of
  // that mesh, so the chord p–q carries the seam and its attributes exactly.
  auto straightSeam = [&](int s, int v, int& a, int& b) {
    const auto& C = *corners[s];
    const Mesh& m = surface[s].mesh;
    const int k = static_cast<int>(ring.size());
    int found = 0, at[2] = {-1, -1};
    for (int i = 0; i < k; ++i) {
      const int here = star[i], before = star[(i + k - 1) % k];  // the triangles on edge v–ring[i]
      if (!(C[here].weights.maxCoeff() < 1 - 1e-9)) return false;
      const Across across = cornersAcross(m, C[here], C[before], C[nextCorner(here, 1)], C[nextCorner(before, 2)]);
      if (across == Across::Alike) continue;
      if (across == Across::Crossed || found == 2) return false;
      at[found++] = i;
    }
    if (found != 2) return false;
    a = at[0], b = at[1];
    const auto& X = *x[s];
    return insideSegment(X[v], X[ring[a]], X[ring[b]]);
  };
  auto removeVertex = [&](int v) {
    const int k = static_cast<int>(around[v].size());
    if (k < 3 || k > options.removalRing) return false;
    // The ring, walked from each triangle (v, a, b) to the one starting at b.
    ring.clear(), star.clear();
    int c = around[v][0];
    for (int n = 0; n < k; ++n) {
      if (mesh.trianglePair[c / 3] != mesh.trianglePair[around[v][0] / 3]) return false;
      const auto& tri = mesh.triangles[c / 3];
      ring.push_back(tri[(c % 3 + 1) % 3]);
      star.push_back(c);
      const int b = tri[(c % 3 + 2) % 3];
      const auto it = std::find_if(around[v].begin(), around[v].end(),
                                   [&](int c2) { return mesh.triangles[c2 / 3][(c2 % 3 + 1) % 3] == b; });
      if (it == around[v].end()) return false;
      c = *it;
    }
    if (c != around[v][0]) return false;
    for (int i = 0; i < k; ++i)
      for (int j = i + 1; j < k; ++j)
        if (ring[i] == ring[j]) return false;
    // On a seam, the chord it runs along cuts the ring in two; on both sides' seams, the same one.
    cut[0] = cut[1] = -1;
    for (int side = 0; side < 2; ++side) {
      if (!(seam[v] & seamOfSide(side))) continue;
      int a = -1, b = -1;
      if (!straightSeam(side, v, a, b) || (cut[0] >= 0 && (a != cut[0] || b != cut[1]))) return false;
      cut[0] = a, cut[1] = b;
    }
    const bool seamed = cut[0] >= 0;
    if (seamed && !options.seamRemovals) return false;
    // Each ring vertex's corner on each side and sheet: alike in the two star triangles it is in,
    // but at the chord's ends on a seamed side, where each sheet keeps its own.
    auto inSheet0 = [&](int i) { return seamed && i >= cut[0] && i < cut[1]; };  // star triangle i
    double worst[2] = {1, 1};
    for (int side = 0; side < 2; ++side) {
      const auto& C = *corners[side];
      for (auto& r : ringAt[side]) r.assign(k, SurfacePoint{});
      for (int i = 0; i < k; ++i) {
        const int here = star[i], before = star[(i + k - 1) % k];
        const SurfacePoint &at = C[nextCorner(here, 1)], &prior = C[nextCorner(before, 2)];
        const bool end = seamed && (i == cut[0] || i == cut[1]) && (seam[v] & seamOfSide(side));
        if (!end && !sameCornerAttributes(surface[side].mesh, at, prior)) return false;
        // At the chord's ends, star triangle i is in one sheet and i − 1 in the other.
        const int sheetHere = inSheet0(i) ? 0 : 1, sheetBefore = inSheet0((i + k - 1) % k) ? 0 : 1;
        ringAt[side][sheetHere][i] = at;
        ringAt[side][sheetBefore][i] = end ? prior : at;
        worst[side] = std::min(worst[side], cosineAsItIs(side, here / 3));
      }
    }
    // Whether the chord i–j is an edge already (outside the star: ring neighbours are joined in it).
    auto joined = [&](int i, int j) {
      if (i > j) std::swap(i, j);
      if (j - i == 1 || (i == 0 && j == k - 1)) return false;
      for (int c2 : around[ring[i]])
        if (std::find(mesh.triangles[c2 / 3].begin(), mesh.triangles[c2 / 3].end(), ring[j]) != mesh.triangles[c2 / 3].end())
          return true;
      return false;
    };
    auto triangleCost = [&](int sheet, int i, int m, int j) {
      const Triangle t = {ring[i], ring[m], ring[j]};
      for (int side = 0; side < 2; ++side) {
        const auto& R = ringAt[side][sheet];
        const SurfacePoint* at3[3] = {&R[i], &R[m], &R[j]};
        if (leastCosine(side, t, at3) < std::min(cosTurn, worst[side])) return kNever;
      }
      Score sc;
      add(sc, t);
      return kPerFold * sc.folds + sc.penalty;
    };
    // The least-cost triangulation of the polygon `poly` (ring positions in order) in one sheet,
    // appended to fresh; kNever if there is none.
    auto triangulate = [&](int sheet) {
      const int n = static_cast<int>(poly.size());
      cost.assign(n * n, 0);
      split.assign(n * n, -1);
      for (int length = 2; length < n; ++length)
        for (int i = 0; i + length < n; ++i) {
          const int j = i + length;
          double& best = cost[i * n + j];
          best = kNever;
          if (length < n - 1 && joined(poly[i], poly[j])) continue;
          for (int m = i + 1; m < j; ++m) {
            const double sides = cost[i * n + m] + cost[m * n + j];
            if (sides >= kNever) continue;
            if (const double c2 = sides + triangleCost(sheet, poly[i], poly[m], poly[j]); c2 < best) best = c2, split[i * n + j] = m;
          }
        }
      if (n < 3) return 0.0;
      if (!(cost[n - 1] < kNever)) return kNever;
      todo.assign(1, {0, n - 1});
      while (!todo.empty()) {
        const auto [i, j] = todo.back();
        todo.pop_back();
        if (j - i < 2) continue;
        const int m = split[i * n + j];
        const int r[3] = {poly[i], poly[m], poly[j]};
        fresh.push_back({ring[r[0]], ring[r[1]], ring[r[2]]});
        auto& at = freshAt.emplace_back();
        for (int q = 0; q < 3; ++q) at[q] = ringAt[0][sheet][r[q]], at[3 + q] = ringAt[1][sheet][r[q]];
        todo.push_back({i, m}), todo.push_back({m, j});
      }
      return cost[n - 1];
    };
    fresh.clear(), freshAt.clear();
    if (!seamed) {
      poly.resize(k);
      for (int i = 0; i < k; ++i) poly[i] = i;
      if (!(triangulate(1) < kNever)) return false;
    } else {
      if (joined(cut[0], cut[1])) return false;
      poly.clear();
      for (int i = cut[0]; i <= cut[1]; ++i) poly.push_back(i);
      if (!(triangulate(0) < kNever)) return false;
      poly.clear();
      for (int i = cut[1]; i != cut[0]; i = (i + 1) % k) poly.push_back(i);
      poly.push_back(cut[0]);
      if (!(triangulate(1) < kNever)) return false;
    }
    Score was, is;
    star3.clear();
    for (int c2 : star) add(was, mesh.triangles[c2 / 3]), star3.push_back(mesh.triangles[c2 / 3]);
    for (const Triangle& t : fresh) add(is, t);
    if (!is.beats(was)) return false;
    collectNeighbourhood({v});
    others.clear();
    for (int o : neighbourhood)
      if (std::find(mesh.triangles[o].begin(), mesh.triangles[o].end(), v) == mesh.triangles[o].end()) others.push_back(mesh.triangles[o]);
    for (int side = 0; side < 2; ++side)
      if (!surface[side].keepsWithin(*x[side], star3, fresh, others, bound[side])) return false;
    // The star's first k − 2 triangles become the new ones; the last two die.
    auto inStar = [&](int t) { return std::any_of(star.begin(), star.end(), [&](int c2) { return c2 / 3 == t; }); };
    for (int w : ring) std::erase_if(around[w], [&](int c2) { return inStar(c2 / 3); });
    for (int n = 0; n < k; ++n) {
      const int t = star[n] / 3;
      if (n + 2 >= k) {
        dead[t] = 1;
        continue;
      }
      mesh.triangles[t] = fresh[n];
      for (int i = 0; i < 3; ++i) {
        mesh.cornerA[3 * t + i] = freshAt[n][i];
        mesh.cornerB[3 * t + i] = freshAt[n][3 + i];
        around[fresh[n][i]].push_back(3 * t + i);
      }
    }
    around[v].clear();
    return true;
  };

  // A vertex's slide depends only on its triangles: one that failed is tried again only after one
  // of them changed (`touched` after `failed`, on one clock).
  std::vector<long> failed(V, -1), touched(V, 0);
  long clock = 0;
  auto touch = [&](std::initializer_list<int> vertices) {
    ++clock;
    for (int v : vertices)
      for (int c : around[v])
        for (int w : mesh.triangles[c / 3]) touched[w] = clock;
  };

  FoldSlideStats st;
  std::vector<int> folding;
  for (int sweep = 0; sweep <= options.sweeps; ++sweep) {
    folding.clear();
    for (int t = 0; t < T; ++t)
      if (!dead[t] && folds(t)) folding.push_back(t);
    if (sweep == 0) st.foldsBefore = static_cast<int>(folding.size());
    st.foldsAfter = static_cast<int>(folding.size());
    if (sweep == options.sweeps || folding.empty()) break;
    int changed = 0;
    for (std::size_t n = 0; n < folding.size(); ++n) {
      const int t = folding[n];
      if (progress && n % 256 == 0) progress((sweep + double(n) / double(folding.size())) / options.sweeps);
      for (int k = 0; k < 3 && !dead[t] && folds(t); ++k) {
        const int v = mesh.triangles[t][k];
        // Locked on both sides, or nothing about it changed since it last failed.
        if (seam[v] == (kSeamOfA | kSeamOfB) || failed[v] > touched[v]) continue;
        if (slide(v)) ++st.slides, ++changed, touch({v});
        else failed[v] = ++clock;
      }
      for (int k = 0; k < 3 && !dead[t] && folds(t); ++k)
        if (const auto was = mesh.triangles[t]; flip(t, k)) ++st.flips, ++changed, touch({was[0], was[1], was[2], mesh.triangles[t][1]});
      for (int k = 0; options.removals && k < 3 && !dead[t] && folds(t); ++k) {
        if (const int v = mesh.triangles[t][k]; removeVertex(v)) {
          ++st.removals, ++changed;
          st.seamRemovals += seam[v] != 0;
          for (int w : ring) touch({w});  // the removed vertex's ring
        }
      }
    }
    if (changed == 0) break;
  }
  if (st.removals > 0) st.keptVertex = compactCommonMesh(mesh, dead);
  st.seconds = watch.seconds();
  return st;
}

}  // namespace sm
