#include "builtin/isotropic_remesh.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "common/error.h"

namespace sm::builtin {

namespace {

class Remesher {
 public:
  Remesher(TriangleSoup& mesh, const ImplicitSurface& surface, const IsotropicRemeshOptions& o)
      : mesh_(mesh), surface_(surface), o_(o), P_(mesh.positions), T_(mesh.triangles) {
    triAlive_.assign(T_.size(), 1);
    vt_.assign(P_.size(), {});
    for (int t = 0; t < static_cast<int>(T_.size()); ++t)
      for (int v : T_[t]) vt_[v].push_back(t);
    // Initial normals from the faces (area-weighted), cheaper than the field's gradient.
    N_.assign(P_.size(), Vec3::Zero());
    for (const auto& t : T_) {
      const Vec3 n = (P_[t[1]] - P_[t[0]]).cross(P_[t[2]] - P_[t[0]]);
      for (int v : t) N_[v] += n;
    }
    for (Vec3& n : N_) n = n.norm() > 1e-20 ? Vec3(n.normalized()) : Vec3(0, 1, 0);
  }

  void run() {
    const double L = o_.targetEdge;
    const double hi = 4.0 / 3.0 * L, lo = 4.0 / 5.0 * L;
    // The polygonizer leaves many tiny edges: collapse them away first.
    // Cheaply: midpoints are not projected and their normals are interpolated; the relaxation
    // below projects every vertex anyway.
    for (int s = 0; s < 6; ++s)
      if (collapsePass(lo, hi, false) == 0) break;
    for (int it = 0; it < o_.iterations; ++it) {
      splitPass(hi);
      collapsePass(lo, hi, true);
      flipPass();
      for (int r = 0; r < o_.relaxSteps; ++r) relax();
    }
    compact();
  }

 private:
  bool has(int t, int v) const { return T_[t][0] == v || T_[t][1] == v || T_[t][2] == v; }

  // Triangles of edge (a,b): t1 holds a->b, t2 holds b->a; false if not found.
  bool edgeTriangles(int a, int b, int& t1, int& t2, int& c, int& d) const {
    t1 = t2 = -1;
    for (int t : vt_[a]) {
      if (!has(t, b)) continue;
      for (int k = 0; k < 3; ++k) {
        if (T_[t][k] == a && T_[t][(k + 1) % 3] == b) {
          t1 = t;
          c = T_[t][(k + 2) % 3];
        }
        if (T_[t][k] == b && T_[t][(k + 1) % 3] == a) {
          t2 = t;
          d = T_[t][(k + 2) % 3];
        }
      }
    }
    return t1 >= 0 && t2 >= 0;
  }

  void neighbors(int v, std::vector<int>& out) const {
    out.clear();
    for (int t : vt_[v])
      for (int u : T_[t])
        if (u != v) out.push_back(u);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  static void eraseValue(std::vector<int>& list, int value) {
    list.erase(std::remove(list.begin(), list.end(), value), list.end());
  }

  bool triangleOk(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n) const {
    const Vec3 tn = (b - a).cross(c - a);
    const double len = tn.norm();
    if (len < 1e-14) return false;
    return tn.dot(n) / len > o_.minNormalDot;
  }

  int splitPass(double hi) {
    int count = 0;
    const int F = static_cast<int>(T_.size());
    for (int t = 0; t < F; ++t)
      for (int k = 0; k < 3 && triAlive_[t]; ++k) {
        const int a = T_[t][k], b = T_[t][(k + 1) % 3];
        if (a > b || (P_[a] - P_[b]).norm() <= hi) continue;
        if (split(a, b)) {
          ++count;
          break;  // triangle t changed; its other edges wait for the next pass
        }
      }
    return count;
  }

  bool split(int a, int b) {
    int t1, t2, c = -1, d = -1;
    if (!edgeTriangles(a, b, t1, t2, c, d)) return false;
    Vec3 n;
    const Vec3 p = surface_.project(0.5 * (P_[a] + P_[b]), &n);
    const int m = static_cast<int>(P_.size());
    P_.push_back(p);
    N_.push_back(n);
    vt_.emplace_back();
    const int t3 = static_cast<int>(T_.size()), t4 = t3 + 1;
    T_[t1] = {a, m, c};
    T_[t2] = {b, m, d};
    T_.push_back({m, b, c});
    T_.push_back({m, a, d});
    triAlive_.push_back(1);
    triAlive_.push_back(1);
    eraseValue(vt_[b], t1);
    vt_[b].push_back(t3);
    eraseValue(vt_[a], t2);
    vt_[a].push_back(t4);
    vt_[c].push_back(t3);
    vt_[d].push_back(t4);
    vt_[m] = {t1, t3, t2, t4};
    return true;
  }

  int collapsePass(double lo, double hi, bool project) {
    int count = 0;
    const int F = static_cast<int>(T_.size());
    for (int t = 0; t < F; ++t)
      for (int k = 0; k < 3 && triAlive_[t]; ++k) {
        const int a = T_[t][k], b = T_[t][(k + 1) % 3];
        if (a > b || (P_[a] - P_[b]).norm() >= lo) continue;
        if (collapse(a, b, hi, project)) {
          ++count;
          break;
        }
      }
    return count;
  }

  // Collapses b into a, a moving to the midpoint (projected onto the surface if `project`).
  bool collapse(int a, int b, double hi, bool project) {
    int t1, t2, c = -1, d = -1;
    if (!edgeTriangles(a, b, t1, t2, c, d)) return false;
    neighbors(a, na_);
    neighbors(b, nb_);
    // Link condition: the common neighbours are exactly c and d.
    int common = 0;
    for (int u : na_)
      if (std::binary_search(nb_.begin(), nb_.end(), u)) {
        if (u != c && u != d) return false;
        ++common;
      }
    if (common != 2) return false;
    if (na_.size() + nb_.size() < 7) return false;  // would leave a vertex of valence < 3
    const Vec3 mid = 0.5 * (P_[a] + P_[b]);
    Vec3 np = (N_[a] + N_[b]).normalized();
    const Vec3 p = project ? surface_.project(mid, &np) : mid;
    for (int u : na_)
      if (u != b && (P_[u] - p).norm() > hi) return false;
    for (int u : nb_)
      if (u != a && (P_[u] - p).norm() > hi) return false;
    // Every surviving triangle around a or b, with the moved vertex.
    for (int side = 0; side < 2; ++side)
      for (int t : vt_[side == 0 ? a : b]) {
        if (t == t1 || t == t2) continue;
        Vec3 q[3], n = Vec3::Zero();
        for (int k = 0; k < 3; ++k) {
          const int v = T_[t][k];
          const bool moved = v == a || v == b;
          q[k] = moved ? p : P_[v];
          n += moved ? np : N_[v];
        }
        if (!triangleOk(q[0], q[1], q[2], n.normalized())) return false;
      }
    // Apply.
    triAlive_[t1] = triAlive_[t2] = 0;
    for (int v : {a, c, d}) {
      eraseValue(vt_[v], t1);
      eraseValue(vt_[v], t2);
    }
    for (int t : vt_[b]) {
      if (t == t1 || t == t2) continue;
      for (int& v : T_[t])
        if (v == b) v = a;
      vt_[a].push_back(t);
    }
    vt_[b].clear();
    P_[a] = p;
    N_[a] = np;
    return true;
  }

  int flipPass() {
    int count = 0;
    const int F = static_cast<int>(T_.size());
    for (int t = 0; t < F; ++t)
      for (int k = 0; k < 3 && triAlive_[t]; ++k) {
        const int a = T_[t][k], b = T_[t][(k + 1) % 3];
        if (a > b) continue;
        if (flip(a, b)) {
          ++count;
          break;
        }
      }
    return count;
  }

  bool flip(int a, int b) {
    int t1, t2, c = -1, d = -1;
    if (!edgeTriangles(a, b, t1, t2, c, d)) return false;
    if (c == d) return false;
    const int va = static_cast<int>(vt_[a].size()), vb = static_cast<int>(vt_[b].size());
    const int vc = static_cast<int>(vt_[c].size()), vd = static_cast<int>(vt_[d].size());
    if (va <= 3 || vb <= 3) return false;
    const int before = std::abs(va - 6) + std::abs(vb - 6) + std::abs(vc - 6) + std::abs(vd - 6);
    const int after =
        std::abs(va - 7) + std::abs(vb - 7) + std::abs(vc - 5) + std::abs(vd - 5);
    if (after >= before) return false;
    for (int t : vt_[c])
      if (has(t, d)) return false;  // edge c-d exists already
    const Vec3 n1 = (N_[d] + N_[b] + N_[c]).normalized();
    const Vec3 n2 = (N_[c] + N_[a] + N_[d]).normalized();
    if (!triangleOk(P_[d], P_[b], P_[c], n1) || !triangleOk(P_[c], P_[a], P_[d], n2))
      return false;
    T_[t1] = {d, b, c};
    T_[t2] = {c, a, d};
    eraseValue(vt_[a], t1);
    eraseValue(vt_[b], t2);
    vt_[c].push_back(t2);
    vt_[d].push_back(t1);
    return true;
  }

  void relax() {
    std::vector<Vec3> next = P_, nextN = N_;
    for (int v = 0; v < static_cast<int>(P_.size()); ++v) {
      if (vt_[v].empty()) continue;
      neighbors(v, na_);
      Vec3 c = Vec3::Zero();
      for (int u : na_) c += P_[u];
      c /= static_cast<double>(na_.size());
      const Vec3& n = N_[v];
      const Vec3 delta = c - P_[v];
      next[v] = surface_.project(P_[v] + delta - n * n.dot(delta), &nextN[v]);
    }
    P_ = std::move(next);
    N_ = std::move(nextN);
  }

  void compact() {
    std::vector<int> remap(P_.size(), -1);
    TriangleSoup out;
    for (int t = 0; t < static_cast<int>(T_.size()); ++t) {
      if (!triAlive_[t]) continue;
      std::array<int, 3> tri;
      for (int k = 0; k < 3; ++k) {
        int& r = remap[T_[t][k]];
        if (r < 0) {
          r = static_cast<int>(out.positions.size());
          out.positions.push_back(P_[T_[t][k]]);
        }
        tri[k] = r;
      }
      out.triangles.push_back(tri);
    }
    mesh_ = std::move(out);
  }

  TriangleSoup& mesh_;
  const ImplicitSurface& surface_;
  IsotropicRemeshOptions o_;
  std::vector<Vec3> P_;
  std::vector<std::array<int, 3>> T_;
  std::vector<char> triAlive_;
  std::vector<std::vector<int>> vt_;
  std::vector<Vec3> N_;
  std::vector<int> na_, nb_;
};

}  // namespace

void isotropicRemesh(TriangleSoup& mesh, const ImplicitSurface& surface,
                     const IsotropicRemeshOptions& options) {
  SM_ASSERT(options.targetEdge > 0, "isotropic remesh: the target edge length must be positive");
  Remesher(mesh, surface, options).run();
}

}  // namespace sm::builtin
