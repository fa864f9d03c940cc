#include "remesh/correspondence_relax.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "common/stopwatch.h"
#include "mesh/predicates.h"
#include "remesh/morph_metrics.h"
#include "remesh/sphere_overlay.h"
#include "sphere/sphere_locator.h"
#include "sphere/spherical_geometry.h"

namespace sm {
namespace {

using Role = SegmentSphere::TriangleRole;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Whether the arc p→q (shorter than π) meets the inside of the counter-clockwise spherical
// triangle t: an end inside, or a proper crossing of one of t's edges. In floating point, not by
// the exact predicate: this only chooses which pieces the fold term looks at, and a piece of
// next to no area missed or added changes nothing.
bool arcMeetsTriangle(const Vec3& p, const Vec3& q, const std::array<Vec3, 3>& t) {
  auto side = [](const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); };
  auto inside = [&](const Vec3& x) { return side(t[0], t[1], x) > 0 && side(t[1], t[2], x) > 0 && side(t[2], t[0], x) > 0; };
  if (inside(p) || inside(q)) return true;
  const Vec3 n = p.cross(q);
  for (int k = 0; k < 3; ++k) {
    const Vec3 &r = t[k], &w = t[(k + 1) % 3];
    if (n.dot(r) * n.dot(w) < 0) {
      const Vec3 m = r.cross(w);
      if (m.dot(p) * m.dot(q) < 0) return true;
    }
  }
  return false;
}

// A bound on the triangles of the other side that one moving triangle is tried against, a guard
// against walking the whole sphere (on quadruped↔fox a moving triangle overlaps at most 39).
constexpr std::size_t kMaxOverlap = 256;

// The fixed side's sphere as a surface to look points up in (sphere_locator.h, B's placed), with
// what the fold term needs besides: the triangles' normals, their maps extended, and the
// triangles that overlap a moving one.
class SurfaceOnSphere {
 public:
  SurfaceOnSphere(const SegmentSphere& s, const Similarity* placement)
      : at_(s, placed(s, placement), "correspondence relaxation: a sphere of the pair") {
    normal_.reserve(s.triangles.size());
    for (const auto& [i, j, k] : s.triangles) {
      const Vec3 n = (at_.surface(j) - at_.surface(i)).cross(at_.surface(k) - at_.surface(i));
      normal_.push_back(n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero());
    }
  }

  /// The triangle containing unit p, walking from `from`; −1 if none contains it.
  int locate(const Vec3& p, int from) const { return at_.locate(p, from); }
  /// The surface point at p, in triangle f.
  Vec3 point(int f, const Vec3& p) const { return at_.point(f, p); }
  bool isOwn(int f) const { return at_.sphere().triangleRole[f] == Role::Own; }
  /// The point that triangle f's own linear map puts at p, inside f or not (central-projection
  /// weights, extrapolated): with it, the overlay piece that f shares with a moving triangle
  /// carries the map of the moving triangle's corners to these points.
  Vec3 extended(int f, const Vec3& p) const {
    const SegmentSphere& s = at_.sphere();
    const auto& [i, j, k] = s.triangles[f];
    const Vec3 &a = s.sphere[i], &b = s.sphere[j], &c = s.sphere[k];
    const Vec3 w(p.dot(b.cross(c)), a.dot(p.cross(c)), a.dot(b.cross(p)));
    const double sum = w.sum();
    if (!(sum > 0)) return point(f, p);
    return (w.x() * at_.surface(i) + w.y() * at_.surface(j) + w.z() * at_.surface(k)) / sum;
  }
  const Vec3& normal(int f) const { return normal_[f]; }

  /// Every triangle of this sphere that overlaps the spherical triangle `t` (counter-clockwise),
  /// given the triangles its corners lie in: from those, across every edge that reaches into t.
  /// Appends to `out` (cleared first).
  void overlapping(const std::array<Vec3, 3>& t, const std::array<int, 3>& seeds, std::vector<int>& out) const {
    out.clear();
    const SegmentSphere& s = at_.sphere();
    if (seeds[0] >= 0 && seeds[0] == seeds[1] && seeds[1] == seeds[2]) {  // three corners in one convex triangle
      out.push_back(seeds[0]);
      return;
    }
    for (int g : seeds)
      if (g >= 0 && std::find(out.begin(), out.end(), g) == out.end()) out.push_back(g);
    for (std::size_t n = 0; n < out.size() && out.size() < kMaxOverlap; ++n) {
      const auto& tri = s.triangles[out[n]];
      for (int k = 0; k < 3; ++k) {
        const int g = at_.neighbour(out[n], k);
        if (std::find(out.begin(), out.end(), g) != out.end()) continue;
        if (arcMeetsTriangle(s.sphere[tri[k]], s.sphere[tri[(k + 1) % 3]], t)) out.push_back(g);
      }
    }
  }

 private:
  static std::vector<Vec3> placed(const SegmentSphere& s, const Similarity* placement) {
    std::vector<Vec3> out;
    out.reserve(s.position.size());
    for (const Vec3& p : s.position) out.push_back(placement ? placement->apply(p) : p);
    return out;
  }

  SphereLocator at_;
  std::vector<Vec3> normal_;
};

int ownTriangles(const SegmentSphere& s) {
  return static_cast<int>(std::count(s.triangleRole.begin(), s.triangleRole.end(), Role::Own));
}

// The relaxation of one side (0: A's sphere moves, 1: B's) against the other.
class SideRelaxation {
 public:
  SideRelaxation(AlignedPair& pair, int side, const Similarity& placement, const CorrespondenceRelaxOptions& options)
      : o_(options),
        side_(side),
        S_((side == 0 ? pair.a : pair.b).aligned),
        X_(S_.sphere),
        other_((side == 0 ? pair.b : pair.a).aligned, side == 0 ? &placement : nullptr) {
    const int V = static_cast<int>(X_.size()), T = static_cast<int>(S_.triangles.size());
    own3d_.reserve(V);
    for (const Vec3& p : S_.position) own3d_.push_back(side == 1 ? placement.apply(p) : p);
    ringStart_.assign(V + 1, 0);
    for (const auto& tri : S_.triangles)
      for (int v : tri) ++ringStart_[v + 1];
    for (int v = 0; v < V; ++v) ringStart_[v + 1] += ringStart_[v];
    ring_.resize(ringStart_[V]);
    std::vector<int> fill(ringStart_.begin(), ringStart_.end() - 1);
    for (int t = 0; t < T; ++t)
      for (int v : S_.triangles[t]) ring_[fill[v]++] = t;

    // Where every vertex of an own triangle lies on the other side, and its image there.
    where_.assign(V, -1);
    image_.assign(V, Vec3::Zero());
    int hint = 0;
    for (int t = 0; t < T; ++t) {
      if (S_.triangleRole[t] != Role::Own) continue;
      for (int v : S_.triangles[t]) {
        if (where_[v] >= 0) continue;
        const int f = other_.locate(X_[v], hint);
        if (f < 0) throw InvariantError("correspondence relaxation: a vertex lies in no triangle of the other sphere");
        where_[v] = hint = f;
        image_[v] = other_.point(f, X_[v]);
      }
    }
    // Rest shapes: each own triangle's 3D edge matrix, inverted (an equilateral one of the floor
    // area for a sliver, as distortion_relax.h does); k, the image area per own area.
    restInverse_.assign(T, Eigen::Matrix2d::Zero());
    double ownArea = 0, imageArea = 0;
    int own = 0;
    for (int t = 0; t < T; ++t) {
      if (S_.triangleRole[t] != Role::Own) continue;
      const auto& [i, j, l] = S_.triangles[t];
      ownArea += planarEdges(own3d_[i], own3d_[j], own3d_[l]).determinant() / 2;
      imageArea += planarEdges(image_[i], image_[j], image_[l]).determinant() / 2;
      ++own;
    }
    if (own == 0 || !(ownArea > 0) || !(imageArea > 0)) return;
    k_ = imageArea / ownArea;
    const double floorArea = 1e-2 * ownArea / own;
    for (int t = 0; t < T; ++t) {
      if (S_.triangleRole[t] != Role::Own) continue;
      const auto& [i, j, l] = S_.triangles[t];
      Eigen::Matrix2d E = planarEdges(own3d_[i], own3d_[j], own3d_[l]);
      if (!(E.determinant() / 2 > floorArea)) {
        const double edge = std::sqrt(4 * floorArea / std::sqrt(3.0));
        E << edge, 0.5 * edge, 0, 0.5 * std::sqrt(3.0) * edge;
      }
      restInverse_[t] = E.inverse();
    }
    const std::vector<uint8_t> fixed = fixedVertices(S_);
    for (int v = 0; v < V; ++v)
      if (!fixed[v] && where_[v] >= 0) free_.push_back(v);
  }

  CorrespondenceRelaxStats run(const std::function<void(double)>& progress) {
    CorrespondenceRelaxStats stats;
    stats.side = side_;
    stats.freeVertices = static_cast<int>(free_.size());
    double energy = stats.energyBefore = total(&stats.foldsBefore);
    stats.energyAfter = energy;
    stats.foldsAfter = stats.foldsBefore;
    if (free_.empty() || !(k_ > 0)) return stats;
    std::vector<uint8_t> dirty(X_.size(), 0);
    for (int v : free_) dirty[v] = 1;
    for (int sweep = 0; sweep < o_.maxSweeps; ++sweep) {
      bool anyDirty = false;
      for (const int v : free_) {
        if (!dirty[v]) continue;
        dirty[v] = 0;
        const Vec3 start = X_[v];
        const double shortest = moveVertex(v);
        if ((start - X_[v]).norm() > o_.settled * shortest) {  // its neighbours' optimum moved too
          anyDirty = true;
          dirty[v] = 1;
          for (int r = ringStart_[v]; r < ringStart_[v + 1]; ++r)
            for (int u : S_.triangles[ring_[r]]) dirty[u] = 1;
        }
      }
      ++stats.sweeps;
      if (progress) progress(double(stats.sweeps) / o_.maxSweeps);
      int folds = 0;
      const double next = total(&folds);
      stats.energyAfter = next;
      stats.foldsAfter = folds;
      const bool converged = !(energy - next > o_.tolerance * energy);
      energy = next;
      if (converged || !anyDirty) break;
    }
    for (const auto& [i, j, l] : S_.triangles)
      if (orientSphereExact(X_[i], X_[j], X_[l]) <= 0)
        throw InvariantError("correspondence relaxation: a triangle of the moving sphere folded");
    return stats;
  }

 private:
  // E_t with v at x, its image y in the other side's triangle f (v = −1: as they are). `folds`:
  // whether t folds in the morph against any of the other side's triangles it was tried on.
  double triangleEnergy(int t, int v, const Vec3& x, const Vec3& y, int f, bool* folds) const {
    const auto& tri = S_.triangles[t];
    std::array<Vec3, 3> place, im;
    std::array<int, 3> pieces;
    Vec3 reference = Vec3::Zero();
    for (int c = 0; c < 3; ++c) {
      const bool replaced = tri[c] == v;
      place[c] = replaced ? x : X_[tri[c]];
      im[c] = replaced ? y : image_[tri[c]];
      pieces[c] = replaced ? f : where_[tri[c]];
      reference += other_.normal(pieces[c]);
    }
    if (folds) *folds = true;
    // The chord image: the smooth part of E, and the image facing the other surface's way.
    if (!((im[1] - im[0]).cross(im[2] - im[0]).dot(reference) > 0)) return o_.flipCost;
    const Eigen::Matrix2d M = planarEdges(im[0], im[1], im[2]) * restInverse_[t];
    const double det = M.determinant();
    if (!(det > 0)) return o_.flipCost;
    const double a = det / k_;
    double e = M.squaredNorm() / (2 * det) + o_.areaWeight * (a + 1 / a);
    // The morph, piece by piece: t against every triangle of the other side that it overlaps.
    other_.overlapping(place, pieces, overlap_);
    double margin = 1;
    for (const int g : overlap_) {
      std::array<Vec3, 3> piece;
      for (int c = 0; c < 3; ++c) piece[c] = other_.extended(g, place[c]);
      const Vec3 &m0 = own3d_[tri[0]], &m1 = own3d_[tri[1]], &m2 = own3d_[tri[2]];
      margin = std::min(margin, side_ == 0 ? morphFoldMargin(m0, m1, m2, piece[0], piece[1], piece[2], o_.foldMargin)
                                           : morphFoldMargin(piece[0], piece[1], piece[2], m0, m1, m2, o_.foldMargin));
    }
    if (folds) *folds = margin < 0;
    if (margin < o_.foldMargin) {
      const double h = (o_.foldMargin - margin) / o_.foldMargin;
      e += o_.foldCost * h * h;
    }
    return e;
  }

  double total(int* folds) const {
    double e = 0;
    *folds = 0;
    for (std::size_t t = 0; t < S_.triangles.size(); ++t) {
      if (S_.triangleRole[t] != Role::Own) continue;
      bool f = false;
      e += triangleEnergy(static_cast<int>(t), -1, Vec3::Zero(), Vec3::Zero(), -1, &f);
      *folds += f;
    }
    return e;
  }

  // One step of v down the finite-difference gradient of its triangles' E, halved until E
  // decreases and v stays in its kernel with the shape margin. Returns v's shortest arc.
  double moveVertex(int v) {
    opposite_.clear();
    double shortest = kInf;
    for (int r = ringStart_[v]; r < ringStart_[v + 1]; ++r) {
      const auto& tri = S_.triangles[ring_[r]];
      const int c = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
      const int p = tri[(c + 1) % 3], q = tri[(c + 2) % 3];
      opposite_.push_back({p, q});
      shortest = std::min(shortest, (X_[v] - X_[p]).norm());
    }
    double floor = o_.margin;  // or no worse than now where a triangle is already below it
    for (const auto& [p, q] : opposite_) floor = std::min(floor, shapeMargin(X_[v], X_[p], X_[q]));
    floor = std::max(floor, 0.0);
    auto inKernel = [&](const Vec3& x) {
      for (const auto& [p, q] : opposite_)
        if (orientSphere(x, X_[p], X_[q]) <= 0 || shapeMargin(x, X_[p], X_[q]) < floor) return false;
      return true;
    };
    // E of v's triangles with v at x; `folds` (may be null): whether any of them folds there.
    auto energyAt = [&](const Vec3& x, int* placeOut, Vec3* imageOut, bool* folds) {
      const int f = other_.locate(x, where_[v]);
      if (f < 0 || !other_.isOwn(f)) return kInf;  // the free vertices stay in the own region
      const Vec3 y = other_.point(f, x);
      double e = 0;
      bool any = false;
      for (int r = ringStart_[v]; r < ringStart_[v + 1]; ++r) {
        bool one = false;
        e += triangleEnergy(ring_[r], v, x, y, f, folds ? &one : nullptr);
        any = any || one;
      }
      if (placeOut) *placeOut = f, *imageOut = y;
      if (folds) *folds = any;
      return e;
    };
    const Vec3 x = X_[v];
    bool folds = false;  // whether v's triangles fold where v is
    const double e0 = energyAt(x, nullptr, nullptr, &folds);
    if (!std::isfinite(e0)) return shortest;
    const Vec3 e1 = x.unitOrthogonal(), e2 = x.cross(e1);
    const double h = 1e-3 * shortest;
    auto at = [&](double s, double t) { return energyAt((x + s * e1 + t * e2).normalized(), nullptr, nullptr, nullptr); };
    const Vec2 g((at(h, 0) - at(-h, 0)) / (2 * h), (at(0, h) - at(0, -h)) / (2 * h));
    if (!g.allFinite() || !(g.norm() > 0)) return shortest;
    const Vec3 d = -(g.x() * e1 + g.y() * e2).normalized();
    double best = e0;
    auto moveIfLower = [&](const Vec3& y, double than) {  // v to y if that is in its kernel and lowers E below `than`
      if (!inKernel(y)) return false;
      int f = -1;
      Vec3 im = Vec3::Zero();
      bool foldsThere = false;
      const double e = energyAt(y, &f, &im, &foldsThere);
      if (!(e < than)) return false;
      X_[v] = y;
      where_[v] = f;
      image_[v] = im;
      best = e;
      folds = foldsThere;
      return true;
    };
    double alpha = o_.step * shortest;
    for (int halving = 0; halving < 10; ++halving, alpha *= 0.5)
      if (moveIfLower((x + alpha * d).normalized(), e0)) break;
    // Where v's triangles fold, the samples about x: the fold term has narrow minima that a
    // gradient step does not find.
    if (o_.foldSamples > 0 && folds) {
      constexpr double kRadii[] = {0.1, 0.2, 0.35, 0.5, 0.7};  // of the shortest arc
      constexpr double kGoldenShift = 0.6180339887498949;    // of a step: each ring turned on from the last
      for (int ring = 0; ring < int(std::size(kRadii)); ++ring)
        for (int k = 0; k < o_.foldSamples; ++k) {
          const double phi = 2 * std::numbers::pi * (k + kGoldenShift * ring) / o_.foldSamples;
          moveIfLower((x + kRadii[ring] * shortest * (std::cos(phi) * e1 + std::sin(phi) * e2)).normalized(), best);
        }
    }
    return shortest;
  }

  const CorrespondenceRelaxOptions& o_;
  int side_;
  SegmentSphere& S_;
  std::vector<Vec3>& X_;
  SurfaceOnSphere other_;
  std::vector<Vec3> own3d_;
  std::vector<int> ringStart_, ring_, where_, free_;
  std::vector<Vec3> image_;
  std::vector<Eigen::Matrix2d> restInverse_;
  double k_ = 0;
  std::vector<std::array<int, 2>> opposite_;
  mutable std::vector<int> overlap_;
};

}  // namespace

void CorrespondenceRelaxOptions::validate() const {
  if (maxSweeps < 0) throw InputError("correspondence relaxation: maxSweeps must be >= 0");
  if (!(areaWeight >= 0)) throw InputError("correspondence relaxation: areaWeight must be >= 0");
  if (!(foldCost >= 0) || !(flipCost >= 0)) throw InputError("correspondence relaxation: costs must be >= 0");
  if (!(foldMargin > 0 && foldMargin <= 1)) throw InputError("correspondence relaxation: foldMargin must be in (0, 1]");
  if (!(step > 0 && step <= 0.5)) throw InputError("correspondence relaxation: step must be in (0, 0.5]");
  if (!(tolerance >= 0)) throw InputError("correspondence relaxation: tolerance must be >= 0");
  if (!(settled >= 0)) throw InputError("correspondence relaxation: settled must be >= 0");
  if (!(margin >= 0 && margin < 0.1)) throw InputError("correspondence relaxation: margin must be in [0, 0.1)");
  if (foldSamples < 0) throw InputError("correspondence relaxation: foldSamples must be >= 0");
}

std::vector<uint8_t> fixedVertices(const SegmentSphere& s) {
  const std::size_t V = s.sphere.size();
  std::vector<uint8_t> fixed(V, 0);
  for (std::size_t v = 0; v < V; ++v) fixed[v] = s.vertexRole[v] != SegmentSphere::VertexRole::Own;
  for (int v : s.parentLoop) fixed[v] = 1;
  for (const auto& shield : s.shields)
    for (int v : shield.loop) fixed[v] = 1;
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    if (s.triangleRole[t] != Role::Own)
      for (int v : s.triangles[t]) fixed[v] = 1;
  return fixed;
}

CorrespondenceRelaxStats relaxCorrespondence(AlignedPair& pair, const Similarity& placement,
                                             const CorrespondenceRelaxOptions& options,
                                             const std::function<void(double)>& progress) {
  options.validate();
  if (!options.enabled) return {};
  const Stopwatch watch;
  const int side = ownTriangles(pair.b.aligned) > ownTriangles(pair.a.aligned) ? 1 : 0;
  CorrespondenceRelaxStats stats = SideRelaxation(pair, side, placement, options).run(progress);
  stats.seconds = watch.seconds();
  return stats;
}

Alignment relaxAlignment(const Alignment& alignment, const CorrespondenceRelaxOptions& options,
                         std::vector<CorrespondenceRelaxStats>* stats, const std::function<void(double)>& progress) {
  Alignment relaxed = alignment;
  const double pairs = static_cast<double>(relaxed.pairs.size());
  for (std::size_t p = 0; p < relaxed.pairs.size(); ++p) {
    const CorrespondenceRelaxStats st = relaxCorrespondence(relaxed.pairs[p], alignment.placement, options, [&](double f) {
      if (progress) progress((double(p) + std::min(f, 1.0)) / pairs);
    });
    if (stats) stats->push_back(st);
    if (progress) progress(double(p + 1) / pairs);
  }
  return relaxed;
}

}  // namespace sm
