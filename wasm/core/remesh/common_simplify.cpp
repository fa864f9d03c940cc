#include "remesh/common_simplify.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>

#include "common/error.h"
#include "mesh/weld.h"

namespace sm {

void SimplifyOptions::validate() const {
  if (!(maxError > 0 && maxError < 1)) throw InputError("simplify maxError must be in (0, 1)");
  if (!(maxNormalTurn > 0 && maxNormalTurn < 3.14159)) throw InputError("simplify maxNormalTurn must be in (0, π) rad");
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

// Whether the corners' attributes on one side differ (a seam through the vertex).
bool sameCorner(const Mesh& m, std::size_t c, std::size_t d) {
  if (m.triangleMaterial[c / 3] != m.triangleMaterial[d / 3]) return false;
  if (m.hasUVs() && (m.cornerUVs[c] - m.cornerUVs[d]).cwiseAbs().maxCoeff() > 1e-6f) return false;
  if (m.hasNormals() && m.cornerNormals[c].dot(m.cornerNormals[d]) < 1 - 1e-6f) return false;
  if (m.hasColors() && (m.cornerColors[c] - m.cornerColors[d]).cwiseAbs().maxCoeff() > 1e-6f) return false;
  return true;
}

struct Candidate {
  double cost;
  int u, v;          // collapse u into v
  int stampU, stampV;
  bool operator<(const Candidate& o) const { return cost > o.cost; }  // the cheapest on top
};

}  // namespace

SimplifyStats simplifyCommonMesh(CommonMesh& mesh, const SphereParameterization& pa, const SphereParameterization& pb,
                                 const SimplifyOptions& options) {
  options.validate();
  const auto started = std::chrono::steady_clock::now();
  const int V = static_cast<int>(mesh.positionA.size()), T = static_cast<int>(mesh.triangles.size());
  SimplifyStats st;
  st.trianglesBefore = T;
  st.verticesBefore = V;
  const std::vector<Vec3>* x[2] = {&mesh.positionA, &mesh.positionB};
  const double diag[2] = {boundingBoxDiagonal(mesh.positionA), boundingBoxDiagonal(mesh.positionB)};
  const double limit[2] = {std::pow(options.maxError * diag[0], 2), std::pow(options.maxError * diag[1], 2)};
  const double tiny[2] = {1e-14 * diag[0] * diag[0], 1e-14 * diag[1] * diag[1]};
  const double cosTurn = std::cos(options.maxNormalTurn);

  // Seams of either side lock their vertices.
  std::vector<uint8_t> locked(V, 0);
  {
    const Mesh sides[2] = {commonSide(mesh, Side::A, pa).mesh, commonSide(mesh, Side::B, pb).mesh};
    std::vector<int> first(V, -1);
    for (std::size_t c = 0; c < 3 * std::size_t(T); ++c) {
      const int v = mesh.triangles[c / 3][c % 3];
      if (first[v] < 0) first[v] = static_cast<int>(c);
      else if (!sameCorner(sides[0], c, first[v]) || !sameCorner(sides[1], c, first[v])) locked[v] = 1;
    }
  }
  st.seamVertices = static_cast<int>(std::count(locked.begin(), locked.end(), 1));

  std::vector<Quadric> q[2] = {std::vector<Quadric>(V, Quadric::Zero()), std::vector<Quadric>(V, Quadric::Zero())};
  std::vector<std::vector<int>> around(V);
  for (int t = 0; t < T; ++t) {
    const auto& [i, j, k] = mesh.triangles[t];
    for (int s = 0; s < 2; ++s)
      for (int v : {i, j, k}) addPlane(q[s][v], (*x[s])[i], (*x[s])[j], (*x[s])[k]);
    for (int v : {i, j, k}) around[v].push_back(t);
  }

  std::vector<uint8_t> removed(T, 0);
  std::vector<int> stamp(V, 0);
  std::priority_queue<Candidate> heap;
  auto cost = [&](int u, int v) {
    double c = 0;
    for (int s = 0; s < 2; ++s)
      c = std::max(c, squaredDistances(q[s][u] + q[s][v], (*x[s])[v]) / limit[s]);
    return c;
  };
  auto offer = [&](int u, int v) {
    if (locked[u]) return;
    const double c = cost(u, v);
    if (c <= 1) heap.push({c, u, v, stamp[u], stamp[v]});
  };
  for (int t = 0; t < T; ++t)
    for (int k = 0; k < 3; ++k) offer(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]);

  std::vector<int> ringU, ringV;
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

  while (!heap.empty()) {
    const Candidate c = heap.top();
    heap.pop();
    const int u = c.u, v = c.v;
    if (stamp[u] != c.stampU || stamp[v] != c.stampV || stamp[u] < 0 || stamp[v] < 0) continue;
    ring(u, ringU);
    if (!std::binary_search(ringU.begin(), ringU.end(), v)) continue;
    ring(v, ringV);
    std::vector<int> common;
    std::set_intersection(ringU.begin(), ringU.end(), ringV.begin(), ringV.end(), std::back_inserter(common));
    if (common.size() != 2) continue;  // the link condition
    bool ok = true;
    for (int t : around[u]) {
      if (removed[t]) continue;
      const auto& tri = mesh.triangles[t];
      if (std::find(tri.begin(), tri.end(), v) != tri.end()) continue;
      std::array<int, 3> moved = tri;
      for (int& a : moved)
        if (a == u) a = v;
      for (int s = 0; s < 2 && ok; ++s) {
        const Vec3 before = normal(s, tri), after = normal(s, moved);
        if (!(after.norm() > tiny[s])) ok = false;
        else if (before.norm() > tiny[s] && before.dot(after) < cosTurn * before.norm() * after.norm()) ok = false;
      }
      if (!ok) break;
    }
    if (!ok) continue;
    // Collapse. u's corners take v's place on both sides, as v is in a triangle they shared.
    SurfacePoint atA, atB;
    for (int t : around[u]) {
      if (removed[t]) continue;
      const auto& tri = mesh.triangles[t];
      const auto k = std::find(tri.begin(), tri.end(), v) - tri.begin();
      if (k < 3) {
        if (atA.triangle < 0) atA = mesh.cornerA[3 * t + k], atB = mesh.cornerB[3 * t + k];
        removed[t] = 1;
      }
    }
    for (int t : around[u]) {
      if (removed[t]) continue;
      for (int k = 0; k < 3; ++k)
        if (mesh.triangles[t][k] == u) {
          mesh.triangles[t][k] = v;
          mesh.cornerA[3 * t + k] = atA;
          mesh.cornerB[3 * t + k] = atB;
        }
      around[v].push_back(t);
    }
    around[u].clear();
    for (int s = 0; s < 2; ++s) q[s][v] += q[s][u];
    stamp[u] = -1;
    ++stamp[v];
    std::erase_if(around[v], [&](int t) { return removed[t] != 0; });
    ring(v, ringV);
    for (int n : ringV) offer(v, n), offer(n, v);
  }

  // Compact.
  std::vector<int> index(V, -1);
  CommonMesh out;
  out.crossings = mesh.crossings;
  out.flips = mesh.flips;
  out.inverted = mesh.inverted;
  for (int t = 0; t < T; ++t) {
    if (removed[t]) continue;
    std::array<int, 3> tri;
    for (int k = 0; k < 3; ++k) {
      int& i = index[mesh.triangles[t][k]];
      if (i < 0) {
        i = static_cast<int>(out.positionA.size());
        out.positionA.push_back(mesh.positionA[mesh.triangles[t][k]]);
        out.positionB.push_back(mesh.positionB[mesh.triangles[t][k]]);
      }
      tri[k] = i;
      out.cornerA.push_back(mesh.cornerA[3 * t + k]);
      out.cornerB.push_back(mesh.cornerB[3 * t + k]);
    }
    out.triangles.push_back(tri);
    out.trianglePair.push_back(mesh.trianglePair[t]);
  }
  out.seconds = mesh.seconds;
  mesh = std::move(out);
  st.trianglesAfter = static_cast<int>(mesh.triangles.size());
  st.verticesAfter = static_cast<int>(mesh.positionA.size());
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return st;
}

}  // namespace sm
