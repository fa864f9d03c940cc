#include "remesh/common_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include "common/error.h"
#include "common/stopwatch.h"
#include "mesh/surface_distance.h"
#include "mesh/weld.h"
#include "sphere/spherical_geometry.h"

namespace sm {

void CommonMeshOptions::validate() const {
  overlay.validate();
  if (!(loopTolerance > 0 && loopTolerance < 1e-3)) throw InputError("remesh loop tolerance must be in (0, 1e-3) rad");
}

namespace {

// Where an overlay vertex lies on a side's mesh: at `vertex` if it is that side's own vertex
// (else −1); otherwise from the distinct triangles of that side whose overlay pieces it is a corner of (up to three, −1
// after the last): on the edge that two of them share; at the one vertex that all of them share
// where they share no edge (three, or two meeting at a vertex: the overlay put a crossing within
// snap of that vertex and bent one of its edges through the crossing, which then lies on two of
// its edges); else (one triangle) inside it.
struct OnMesh {
  int vertex = -1;
  std::array<int, 2> edge{-1, -1};
};
OnMesh onMesh(const SegmentSphere& s, int vertex, const std::array<int, 3>& in) {
  OnMesh out;
  if (vertex >= 0) out.vertex = vertex;
  if (vertex >= 0 || in[1] < 0) return out;
  std::array<int, 3> common{-1, -1, -1};
  int n = 0;
  for (int u : s.triangles[in[0]]) {
    bool inAll = true;
    for (int k = 1; k < 3 && in[k] >= 0; ++k)
      inAll = inAll && std::find(s.triangles[in[k]].begin(), s.triangles[in[k]].end(), u) != s.triangles[in[k]].end();
    if (inAll) common[n++] = u;
  }
  if (n == 2 && in[2] < 0) out.edge = {common[0], common[1]};
  else if (n == 1) out.vertex = common[0];
  return out;
}

// Where overlay point x, in local triangle `triangle` of one side's aligned sphere, lies on that
// character: its bind position (that of the sphere's vertex `vertex` when x is that vertex or
// at it within snap, onMesh; on `edge` when the overlay puts x on that edge of the side's mesh;
// else by the central-projection weights) and its place in the parameterization mesh's source
// triangle. A point that the overlay snapped onto an edge lies up to its `snap` off it, and the
// two triangles' weights would put it at two points of the character, up to `snap` times the
// local 3D scale apart (6e-9 of the diagonal on biped↔quadruped by roots and heads); on the
// edge, both corners agree.
std::pair<Vec3, SurfacePoint> onSide(const SegmentSphere& s, int triangle, int vertex, std::array<int, 2> edge,
                                     const Vec3& x, const Mesh& mesh) {
  const auto& t = s.triangles[triangle];
  Vec3 p;
  if (vertex >= 0) {
    p = s.position[vertex];
  } else if (edge[0] >= 0) {
    // x's central projection onto the chord of the edge (the limit of sphereBarycentric there).
    const Vec3 &u = s.sphere[edge[0]], &w = s.sphere[edge[1]];
    const double uu = u.dot(u), uw = u.dot(w), ww = w.dot(w), xu = x.dot(u), xw = x.dot(w), det = uu * ww - uw * uw;
    double alpha = det > 0 ? std::max(0.0, (xu * ww - xw * uw) / det) : 0.5;
    double beta = det > 0 ? std::max(0.0, (xw * uu - xu * uw) / det) : 0.5;
    if (!(alpha + beta > 0)) alpha = beta = 0.5;
    p = (alpha * s.position[edge[0]] + beta * s.position[edge[1]]) / (alpha + beta);
  } else {
    const Vec3 w = sphereBarycentric(x, s.sphere[t[0]], s.sphere[t[1]], s.sphere[t[2]]);
    p = w[0] * s.position[t[0]] + w[1] * s.position[t[1]] + w[2] * s.position[t[2]];
  }
  const int source = s.triangleSource[triangle];
  const auto& src = mesh.triangles[source];
  return {p, {source, planarBarycentric(p, mesh.positions[src[0]], mesh.positions[src[1]], mesh.positions[src[2]])}};
}

std::string pairName(int p) { return "pair " + std::to_string(p); }

std::vector<Vec3> pointsOf(const std::vector<Vec3>& x, const std::vector<int>& vertices) {
  std::vector<Vec3> out;
  out.reserve(vertices.size());
  for (int v : vertices) out.push_back(x[v]);
  return out;
}

// For each point of `from`, the nearest point of `to`, when it is within `tolerance` and no other
// point of `from` took it; nothing if the two sets do not match so. Cost: O(n²) (loops are short).
std::optional<std::vector<int>> matchPoints(const std::vector<Vec3>& from, const std::vector<Vec3>& to, double tolerance) {
  if (from.size() != to.size()) return std::nullopt;
  std::vector<int> out;
  std::vector<uint8_t> taken(to.size(), 0);
  for (const Vec3& x : from) {
    std::size_t best = 0;
    double nearest = INFINITY;
    for (std::size_t k = 0; k < to.size(); ++k) {
      const double d = (to[k] - x).norm();
      if (d < nearest) nearest = d, best = k;
    }
    if (!(nearest <= tolerance) || taken[best]) return std::nullopt;
    taken[best] = 1;
    out.push_back(static_cast<int>(best));
  }
  return out;
}

}  // namespace

CommonMesh buildCommonMesh(const Alignment& al, const SphereParameterization& pa, const SphereParameterization& pb,
                           const CommonMeshOptions& options, const ProgressFn& progress) {
  options.validate();
  const Stopwatch watch;
  const MajorPairs& major = al.major;
  const int P = static_cast<int>(al.pairs.size());
  if (P != int(major.pairs.size())) throw InputError("remesh: the alignment's pairs do not match its major pairs");
  const double toleranceA = 1e-9 * boundingBoxDiagonal(pa.mesh.positions), toleranceB = 1e-9 * boundingBoxDiagonal(pb.mesh.positions);
  CommonMesh out;
  const Vec3 unset = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());

  // The loops: each boundary's vertices, one common vertex for the child sphere's parent loop and
  // the parent sphere's shield loop (the same points of A).
  std::vector<std::unordered_map<int, int>> globalOf(P);  // per pair: A's local vertex → common vertex
  std::vector<std::vector<int>> children(P);
  for (int c = 0; c < P; ++c) {
    if (c == major.root) continue;
    const int pp = major.pairs[c].parent;
    children[pp].push_back(c);
    const SegmentSphere& child = al.pairs[c].a.aligned;
    const SegmentSphere& parent = al.pairs[pp].a.aligned;
    const std::vector<int>& onChild = child.parentLoop;
    const std::vector<int>& onParent = parent.shieldOf(major.pairs[c].segmentA).loop;
    if (onChild.size() != onParent.size())
      throw InvariantError("remesh: " + pairName(c) + "'s loop has " + std::to_string(onChild.size()) +
                           " vertices on its sphere and " + std::to_string(onParent.size()) + " on its parent's");
    const auto at = matchPoints(pointsOf(child.position, onChild), pointsOf(parent.position, onParent), toleranceA);
    if (!at) throw InvariantError("remesh: " + pairName(c) + "'s loop vertices are not the same points of A on both spheres");
    for (std::size_t i = 0; i < onChild.size(); ++i) {
      const int g = static_cast<int>(out.positionA.size());
      out.positionA.push_back(child.position[onChild[i]]);
      out.positionB.push_back(unset);
      globalOf[c][onChild[i]] = g;
      globalOf[pp][onParent[(*at)[i]]] = g;
    }
  }

  for (int p = 0; p < P; ++p) {
    const SegmentSphere& A = al.pairs[p].a.aligned;
    const SegmentSphere& B = al.pairs[p].b.aligned;
    // B's loop vertices are A's.
    std::vector<int> shared(B.sphere.size(), -1);
    auto matchLoops = [&](const std::vector<int>& la, const std::vector<int>& lb) {
      if (la.size() != lb.size())
        throw InvariantError("remesh: on " + pairName(p) + "'s sphere a loop has " + std::to_string(la.size()) +
                             " vertices in A and " + std::to_string(lb.size()) + " in B");
      const auto at = matchPoints(pointsOf(B.sphere, lb), pointsOf(A.sphere, la), options.loopTolerance);
      if (!at)
        throw InvariantError("remesh: on " + pairName(p) + "'s sphere A's and B's loops do not coincide within " +
                             std::to_string(options.loopTolerance) + " rad");
      for (std::size_t i = 0; i < lb.size(); ++i) shared[lb[i]] = la[(*at)[i]];
    };
    if (p != major.root) matchLoops(A.parentLoop, B.parentLoop);
    for (int c : children[p])
      matchLoops(A.shieldOf(major.pairs[c].segmentA).loop, B.shieldOf(major.pairs[c].segmentB).loop);
    std::vector<uint8_t> insert(B.triangles.size());
    for (std::size_t f = 0; f < B.triangles.size(); ++f) insert[f] = B.triangleRole[f] == SegmentSphere::TriangleRole::Own;
    const SphereOverlay ov = overlaySpheres({A.sphere, A.triangles}, {B.sphere, B.triangles}, insert, shared, options.overlay);
    out.crossings += ov.crossings;
    out.flips += ov.flips;

    // Per overlay vertex and side, the first three distinct triangles of that side whose overlay
    // pieces it is a corner of (onMesh).
    const std::size_t N = ov.positions.size();
    std::vector<std::array<int, 3>> inA(N, {-1, -1, -1}), inB(N, {-1, -1, -1});
    auto note = [](std::array<int, 3>& in, int t) {
      for (int& slot : in) {
        if (slot == t) return;
        if (slot < 0) {
          slot = t;
          return;
        }
      }
    };
    for (std::size_t f = 0; f < ov.triangles.size(); ++f)
      for (int v : ov.triangles[f]) {
        note(inA[v], ov.triangleA[f]);
        if (ov.triangleB[f] >= 0) note(inB[v], ov.triangleB[f]);
      }
    std::vector<int> common(N, -1);
    for (std::size_t f = 0; f < ov.triangles.size(); ++f) {
      const int ta = ov.triangleA[f], tb = ov.triangleB[f];
      const bool own = A.triangleRole[ta] == SegmentSphere::TriangleRole::Own;
      if (own != (tb >= 0))
        throw InvariantError("remesh: on " + pairName(p) + "'s sphere B's own triangles do not cover exactly A's own region");
      if (!own) continue;
      std::array<int, 3> tri;
      for (int k = 0; k < 3; ++k) {
        const int v = ov.triangles[f][k];
        const OnMesh la = onMesh(A, ov.vertexA[v], inA[v]), lb = onMesh(B, ov.vertexB[v], inB[v]);
        const auto [onA, atA] = onSide(A, ta, la.vertex, la.edge, ov.positions[v], pa.mesh);
        const auto [onB, atB] = onSide(B, tb, lb.vertex, lb.edge, ov.positions[v], pb.mesh);
        out.cornerA.push_back(atA);
        out.cornerB.push_back(atB);
        if (common[v] < 0) {
          const auto loop = ov.vertexA[v] >= 0 ? globalOf[p].find(ov.vertexA[v]) : globalOf[p].end();
          if (loop != globalOf[p].end()) {
            const int g = common[v] = loop->second;
            if (std::isnan(out.positionB[g][0])) out.positionB[g] = onB;
            else if (!((out.positionB[g] - onB).norm() <= toleranceB))
              throw InvariantError("remesh: a loop vertex of " + pairName(p) + " is not one point of B on both spheres");
          } else {
            common[v] = static_cast<int>(out.positionA.size());
            out.positionA.push_back(onA);
            out.positionB.push_back(onB);
          }
        }
        tri[k] = common[v];
      }
      out.triangles.push_back(tri);
      out.trianglePair.push_back(p);
    }
    report(progress, "remesh", double(p + 1) / double(P));
  }
  for (const Vec3& x : out.positionB)
    if (std::isnan(x[0])) throw InvariantError("remesh: a loop vertex is on no sphere's own triangles");
  out.seconds = watch.seconds();
  return out;
}

namespace {
template <class Value>
Value blendAt(const std::vector<Value>& corner, const SurfacePoint& at) {
  const Vec3f w = at.weights.cast<float>();
  const std::size_t base = 3 * std::size_t(at.triangle);
  return w[0] * corner[base] + w[1] * corner[base + 1] + w[2] * corner[base + 2];
}
}  // namespace

Vec3f cornerNormalAt(const Mesh& from, const SurfacePoint& at) {
  const Vec3f n = blendAt(from.cornerNormals, at);
  return n.norm() > 0 ? Vec3f(n.normalized()) : from.cornerNormals[3 * std::size_t(at.triangle)];
}
Vec2f cornerUVAt(const Mesh& from, const SurfacePoint& at) { return blendAt(from.cornerUVs, at); }
Vec4f cornerColorAt(const Mesh& from, const SurfacePoint& at) { return blendAt(from.cornerColors, at); }

namespace {
bool sameNormal(const Vec3f& n, const Vec3f& m) { return n.dot(m) >= 1 - 1e-6f; }
}  // namespace

bool flatShaded(const Mesh& m, int t) {
  if (!m.hasNormals()) return false;
  const Vec3f* n = &m.cornerNormals[3 * std::size_t(t)];
  return sameNormal(n[0], n[1]) && sameNormal(n[0], n[2]);
}

bool sameCornerNormal(const Mesh& m, const SurfacePoint& x, const SurfacePoint& y) {
  return !m.hasNormals() || sameNormal(cornerNormalAt(m, x), cornerNormalAt(m, y));
}

bool sameCornerAttributes(const Mesh& m, const SurfacePoint& x, const SurfacePoint& y) {
  if (m.triangleMaterial[x.triangle] != m.triangleMaterial[y.triangle]) return false;
  if (m.hasUVs() && (cornerUVAt(m, x) - cornerUVAt(m, y)).cwiseAbs().maxCoeff() > 1e-6f) return false;
  if (!sameCornerNormal(m, x, y) && !(flatShaded(m, x.triangle) && flatShaded(m, y.triangle))) return false;
  if (m.hasColors() && (cornerColorAt(m, x) - cornerColorAt(m, y)).cwiseAbs().maxCoeff() > 1e-6f) return false;
  return true;
}

Across cornersAcross(const Mesh& m, const SurfacePoint& atU, const SurfacePoint& acrossU, const SurfacePoint& atW,
                     const SurfacePoint& acrossW) {
  const bool sameAtU = sameCornerAttributes(m, atU, acrossU), sameAtW = sameCornerAttributes(m, atW, acrossW);
  return sameAtU && sameAtW ? Across::Alike : !sameAtU && !sameAtW ? Across::Seam : Across::Crossed;
}

bool insideSegment(const Vec3& x, const Vec3& p, const Vec3& q) {
  const Vec3 d = q - p, e = x - p;
  return e.cross(d).norm() <= 1e-9 * d.squaredNorm() && e.dot(d) > 0 && e.dot(d) < d.squaredNorm();
}

std::vector<uint8_t> commonSeamVertices(const CommonMesh& mesh, const Mesh& a, const Mesh& b) {
  const std::size_t V = mesh.positionA.size();
  std::vector<uint8_t> seam(V, 0);
  std::vector<int> first(V, -1);
  for (std::size_t c = 0; c < 3 * mesh.triangles.size(); ++c) {
    const int v = mesh.triangles[c / 3][c % 3];
    if (first[v] < 0) first[v] = static_cast<int>(c);
    else {
      if (!sameCornerAttributes(a, mesh.cornerA[c], mesh.cornerA[first[v]])) seam[v] |= kSeamOfA;
      if (!sameCornerAttributes(b, mesh.cornerB[c], mesh.cornerB[first[v]])) seam[v] |= kSeamOfB;
    }
  }
  return seam;
}

CommonSide commonSide(const CommonMesh& mesh, Side side, const SphereParameterization& p) {
  const std::vector<Vec3>& positions = side == Side::A ? mesh.positionA : mesh.positionB;
  const std::vector<SurfacePoint>& corners = side == Side::A ? mesh.cornerA : mesh.cornerB;
  const Mesh& from = p.mesh;
  CommonSide out;
  Mesh& m = out.mesh;
  m.positions = positions;
  m.triangles = mesh.triangles;
  const std::size_t T = mesh.triangles.size();
  m.triangleMaterial.resize(T);
  if (from.hasNormals()) m.cornerNormals.resize(3 * T);
  if (from.hasUVs()) m.cornerUVs.resize(3 * T);
  if (from.hasColors()) m.cornerColors.resize(3 * T);
  std::vector<int> firstCorner(positions.size(), -1);
  for (std::size_t c = 0; c < 3 * T; ++c) {
    const SurfacePoint& at = corners[c];
    if (c % 3 == 0) m.triangleMaterial[c / 3] = from.triangleMaterial[at.triangle];
    if (from.hasNormals()) m.cornerNormals[c] = cornerNormalAt(from, at);
    if (from.hasUVs()) m.cornerUVs[c] = cornerUVAt(from, at);
    if (from.hasColors()) m.cornerColors[c] = cornerColorAt(from, at);
    int& first = firstCorner[mesh.triangles[c / 3][c % 3]];
    if (first < 0) first = static_cast<int>(c);
  }
  // Flat-shaded triangles stay flat.
  for (std::size_t t = 0; t < T && from.hasNormals(); ++t) {
    const SurfacePoint* at = &corners[3 * t];
    if (!flatShaded(from, at[0].triangle) || !flatShaded(from, at[1].triangle) || !flatShaded(from, at[2].triangle))
      continue;
    Vec3f* n = &m.cornerNormals[3 * t];
    const Vec3f one = sameNormal(n[0], n[1]) || sameNormal(n[0], n[2]) ? n[0]
                      : sameNormal(n[1], n[2])                         ? n[1]
                      : (n[0] + n[1] + n[2]).norm() > 0                ? Vec3f((n[0] + n[1] + n[2]).normalized())
                                                                       : n[0];
    n[0] = n[1] = n[2] = one;
  }
  // Skin weights: the three rows blended, merged by joint.
  std::vector<std::pair<int, float>> row;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    row.clear();
    if (firstCorner[v] >= 0) {
      const SurfacePoint& at = corners[firstCorner[v]];
      for (int k = 0; k < 3; ++k) {
        const int source = from.triangles[at.triangle][k];
        for (int i = p.skin.offsets[source]; i < p.skin.offsets[source + 1]; ++i) {
          const float w = float(at.weights[k]) * p.skin.weights[i];
          if (w <= 0) continue;
          auto it = std::find_if(row.begin(), row.end(), [&](const auto& e) { return e.first == p.skin.joints[i]; });
          if (it == row.end()) row.emplace_back(p.skin.joints[i], w);
          else it->second += w;
        }
      }
    }
    std::sort(row.begin(), row.end(), [](const auto& x, const auto& y) {
      return x.second != y.second ? x.second > y.second : x.first < y.first;
    });
    float total = 0;
    for (const auto& e : row) total += e.second;
    for (const auto& e : row) {
      out.skin.joints.push_back(e.first);
      out.skin.weights.push_back(total > 0 ? e.second / total : 0);
    }
    out.skin.offsets.push_back(static_cast<int>(out.skin.joints.size()));
  }
  return out;
}

std::vector<int> compactCommonMesh(CommonMesh& mesh, const std::vector<uint8_t>& removed) {
  const std::size_t T = mesh.triangles.size();
  std::vector<int> index(mesh.positionA.size(), -1);
  CommonMesh out;
  out.crossings = mesh.crossings;
  out.flips = mesh.flips;
  out.inverted = mesh.inverted;
  out.seconds = mesh.seconds;
  for (std::size_t t = 0; t < T; ++t) {
    if (removed[t]) continue;
    std::array<int, 3> tri;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      if (index[v] < 0) {
        index[v] = static_cast<int>(out.positionA.size());
        out.positionA.push_back(mesh.positionA[v]);
        out.positionB.push_back(mesh.positionB[v]);
      }
      tri[k] = index[v];
      out.cornerA.push_back(mesh.cornerA[3 * t + k]);
      out.cornerB.push_back(mesh.cornerB[3 * t + k]);
    }
    out.triangles.push_back(tri);
    out.trianglePair.push_back(mesh.trianglePair[t]);
  }
  mesh = std::move(out);
  return index;
}

TopologyReport commonMeshTopology(const CommonMesh& mesh) {
  return analyzeTopology(static_cast<int>(mesh.positionA.size()), mesh.triangles);
}

}  // namespace sm
