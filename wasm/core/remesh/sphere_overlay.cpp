#include "remesh/sphere_overlay.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/error.h"
#include "mesh/predicates.h"
#include "sphere/spherical_geometry.h"

namespace sm {

void SphereOverlayOptions::validate() const {
  if (!(snap > 0 && snap < 1e-3)) throw InputError("overlay snap must be in (0, 1e-3) rad");
  if (maxVertices < 4) throw InputError("overlay maxVertices must be at least 4");
}

namespace {

std::uint64_t edgeKey(int u, int v) {
  if (u > v) std::swap(u, v);
  return (std::uint64_t(std::uint32_t(u)) << 32) | std::uint32_t(v);
}

// A closed triangulation of the sphere with triangle adjacency, refined in place.
class Refinement {
 public:
  std::vector<Vec3> x;
  std::vector<int> va, vb;
  std::vector<std::array<int, 3>> t;
  std::vector<int> ta;

  explicit Refinement(const SphereMeshView& a) {
    x.assign(a.positions.begin(), a.positions.end());
    va.resize(x.size());
    for (std::size_t v = 0; v < x.size(); ++v) va[v] = static_cast<int>(v);
    vb.assign(x.size(), -1);
    vt.assign(x.size(), -1);
    t.assign(a.triangles.begin(), a.triangles.end());
    n.assign(t.size(), {-1, -1, -1});
    ta.resize(t.size());
    std::unordered_map<std::uint64_t, std::pair<int, int>> open;  // directed (u, v) → (triangle, edge)
    auto directed = [](int u, int v) { return (std::uint64_t(std::uint32_t(u)) << 32) | std::uint32_t(v); };
    for (std::size_t f = 0; f < t.size(); ++f) {
      ta[f] = static_cast<int>(f);
      for (int k = 0; k < 3; ++k) {
        const int u = t[f][k], v = t[f][(k + 1) % 3];
        if (u < 0 || v < 0 || u >= int(x.size()) || v >= int(x.size()))
          throw InputError("overlay: A's triangle " + std::to_string(f) + " has a vertex out of range");
        vt[u] = static_cast<int>(f);
        const auto back = open.find(directed(v, u));
        if (back != open.end()) {
          n[f][k] = back->second.first;
          n[back->second.first][back->second.second] = static_cast<int>(f);
          open.erase(back);
        } else if (!open.emplace(directed(u, v), std::pair{int(f), k}).second) {
          throw InvariantError("overlay: A's mesh has the edge " + std::to_string(u) + "-" + std::to_string(v) +
                               " twice in one direction");
        }
      }
    }
    if (!open.empty()) throw InvariantError("overlay: A's mesh is not closed");
  }

  int addVertex(const Vec3& p) {
    x.push_back(p);
    va.push_back(-1);
    vb.push_back(-1);
    vt.push_back(-1);
    return static_cast<int>(x.size()) - 1;
  }

  /// Corner k of f around which the triangles are listed counter-clockwise, for vertex v.
  struct Corner {
    int f, k;
  };
  /// The triangles around v, counter-clockwise (reused buffer).
  const std::vector<Corner>& fan(int v) {
    ring.clear();
    const int start = vt[v];
    int f = start;
    do {
      const int k = cornerOf(f, v);
      ring.push_back({f, k});
      f = n[f][(k + 2) % 3];
      if (ring.size() > t.size()) throw InvariantError("overlay: the fan of a vertex does not close");
    } while (f != start);
    return ring;
  }

  /// The triangle containing unit p, by a visibility walk from `from`.
  int locate(const Vec3& p, int from) const {
    int f = from;
    unsigned turn = 0;
    for (std::size_t step = 0; step < 4 * t.size() + 16; ++step) {
      bool moved = false;
      for (int i = 0; i < 3 && !moved; ++i) {
        const int k = int((i + turn) % 3);
        if (orientSphere(x[t[f][k]], x[t[f][(k + 1) % 3]], p) < 0) {
          f = n[f][k];
          moved = true;
        }
      }
      if (!moved) return f;
      ++turn;
    }
    for (std::size_t g = 0; g < t.size(); ++g)  // the walk cycled (possible on a non-Delaunay mesh)
      if (orientSphere(x[t[g][0]], x[t[g][1]], p) >= 0 && orientSphere(x[t[g][1]], x[t[g][2]], p) >= 0 &&
          orientSphere(x[t[g][2]], x[t[g][0]], p) >= 0)
        return static_cast<int>(g);
    throw InvariantError("overlay: a point lies in no triangle of A's sphere");
  }

  /// New vertex v inside f: f becomes three triangles.
  void splitTriangle(int f, int v) {
    const auto [a, b, c] = t[f];
    const auto [nab, nbc, nca] = n[f];
    const int f1 = static_cast<int>(t.size()), f2 = f1 + 1;
    set(f, {a, b, v}, {nab, f1, f2}, ta[f]);
    push({b, c, v}, {nbc, f2, f}, ta[f]);
    push({c, a, v}, {nca, f, f1}, ta[f]);
    repoint(nbc, c, b, f1);
    repoint(nca, a, c, f2);
    vt[v] = f, vt[a] = f, vt[b] = f, vt[c] = f1;
  }

  /// New vertex v on edge k of f (from corner k to k + 1): both triangles of the edge split in two.
  void splitEdge(int f, int k, int v) {
    const Quad e = quad(f, k);
    const int f1 = static_cast<int>(t.size()), s1 = f1 + 1;
    const int af = ta[f], as = ta[e.s];
    set(f, {e.p, v, e.r}, {s1, f1, e.nrp}, af);
    push({v, e.q, e.r}, {e.s, e.nqr, f}, af);
    set(e.s, {e.q, v, e.w}, {f1, s1, e.nwq}, as);
    push({v, e.p, e.w}, {f, e.npw, e.s}, as);
    repoint(e.nqr, e.r, e.q, f1);
    repoint(e.npw, e.w, e.p, s1);
    vt[v] = f, vt[e.p] = f, vt[e.r] = f, vt[e.q] = f1, vt[e.w] = e.s;
  }

  /// Whether splitting edge k of f at unit p leaves every piece counter-clockwise.
  bool canSplitEdge(int f, int k, const Vec3& p) const {
    const Quad e = quad(f, k);
    return orientSphere(x[e.p], p, x[e.r]) > 0 && orientSphere(p, x[e.q], x[e.r]) > 0 &&
           orientSphere(x[e.q], p, x[e.w]) > 0 && orientSphere(p, x[e.p], x[e.w]) > 0;
  }

  /// Edge k of f (from corner k to k + 1) replaced by the other diagonal of its two triangles,
  /// from f's third corner r. Both triangles take the far one's A triangle: the same one when
  /// the edge is on neither mesh, and the right one when r lies on an A edge within rounding.
  void flip(int f, int k) {
    const Quad e = quad(f, k);
    const int as = ta[e.s];
    set(f, {e.r, e.p, e.w}, {e.nrp, e.npw, e.s}, as);
    set(e.s, {e.r, e.w, e.q}, {f, e.nwq, e.nqr}, as);
    repoint(e.npw, e.w, e.p, f);
    repoint(e.nqr, e.r, e.q, e.s);
    vt[e.r] = f, vt[e.p] = f, vt[e.w] = f, vt[e.q] = e.s;
  }

  int neighbour(int f, int k) const { return n[f][k]; }
  /// The corner across edge k of f, in the neighbouring triangle.
  int opposite(int f, int k) const { return quad(f, k).w; }
  /// Whether edge k of f lies inside one A triangle (so on no A edge).
  bool virtualEdge(int f, int k) const { return ta[f] == ta[n[f][k]]; }

  int edgeOf(int f, int u, int v) const {
    for (int k = 0; k < 3; ++k)
      if (t[f][k] == u && t[f][(k + 1) % 3] == v) return k;
    throw InvariantError("overlay: adjacency lost an edge");
  }

 private:
  std::vector<std::array<int, 3>> n;  // n[f][k]: the triangle across edge (t[f][k], t[f][k + 1])
  std::vector<int> vt;                // one triangle per vertex
  std::vector<Corner> ring;

  // The two triangles of edge k of f: f = (p, q, r), its neighbour s = (q, p, w), and the
  // triangles across their other edges.
  struct Quad {
    int p, q, r, s, w, nqr, nrp, npw, nwq;
  };
  Quad quad(int f, int k) const {
    Quad e;
    e.p = t[f][k], e.q = t[f][(k + 1) % 3], e.r = t[f][(k + 2) % 3];
    e.nqr = n[f][(k + 1) % 3], e.nrp = n[f][(k + 2) % 3];
    e.s = n[f][k];
    const int j = edgeOf(e.s, e.q, e.p);
    e.w = t[e.s][(j + 2) % 3];
    e.npw = n[e.s][(j + 1) % 3], e.nwq = n[e.s][(j + 2) % 3];
    return e;
  }
  int cornerOf(int f, int v) const {
    for (int k = 0; k < 3; ++k)
      if (t[f][k] == v) return k;
    throw InvariantError("overlay: a vertex lost its triangle");
  }
  void set(int f, std::array<int, 3> v, std::array<int, 3> nb, int a) {
    t[f] = v;
    n[f] = nb;
    ta[f] = a;
  }
  void push(std::array<int, 3> v, std::array<int, 3> nb, int a) {
    t.push_back(v);
    n.push_back(nb);
    ta.push_back(a);
  }
  // In triangle g, the edge u → v now borders `to`.
  void repoint(int g, int u, int v, int to) { n[g][edgeOf(g, u, v)] = to; }
};

}  // namespace

SphereOverlay overlaySpheres(const SphereMeshView& a, const SphereMeshView& b, std::span<const uint8_t> insert,
                             std::span<const int> shared, const SphereOverlayOptions& options) {
  options.validate();
  if (insert.size() != b.triangles.size()) throw InputError("overlay: one insert flag per B triangle is needed");
  if (!shared.empty() && shared.size() != b.positions.size())
    throw InputError("overlay: `shared` needs one entry per B vertex");
  Refinement m(a);
  const double snap = options.snap;
  SphereOverlay out;

  // B's vertices.
  std::vector<int> at(b.positions.size(), -1);  // B vertex → refinement vertex
  int hint = 0;
  for (std::size_t bt = 0; bt < b.triangles.size(); ++bt) {
    if (!insert[bt]) continue;
    for (int bv : b.triangles[bt]) {
      if (bv < 0 || bv >= int(b.positions.size()))
        throw InputError("overlay: B's triangle " + std::to_string(bt) + " has a vertex out of range");
      if (at[bv] >= 0) continue;
      if (!shared.empty() && shared[bv] >= 0) {
        if (shared[bv] >= int(a.positions.size())) throw InputError("overlay: a shared vertex is out of A's range");
        at[bv] = shared[bv];
        m.vb[shared[bv]] = bv;
        continue;
      }
      const Vec3& p = b.positions[bv];
      const int f = hint = m.locate(p, hint);
      int onto = -1;
      for (int k = 0; k < 3; ++k)
        if ((m.x[m.t[f][k]] - p).norm() < snap) onto = m.t[f][k];
      if (onto >= 0) {
        if (m.vb[onto] >= 0)
          throw InvariantError("overlay: B's vertices " + std::to_string(m.vb[onto]) + " and " + std::to_string(bv) +
                               " are at one point");
        m.vb[onto] = bv;
        at[bv] = onto;
        continue;
      }
      const int v = m.addVertex(p);
      m.vb[v] = bv;
      at[bv] = v;
      // On the nearest edge within snap, where its four pieces are counter-clockwise (in a thin
      // triangle the point can be within snap of an edge's great circle far from the edge).
      int onEdge = -1;
      double nearest = snap;
      for (int k = 0; k < 3; ++k) {
        const Vec3 e = m.x[m.t[f][k]].cross(m.x[m.t[f][(k + 1) % 3]]);
        const double d = std::abs(e.dot(p)) / e.norm();
        if (d < nearest && m.canSplitEdge(f, k, p)) nearest = d, onEdge = k;
      }
      if (onEdge >= 0) m.splitEdge(f, onEdge, v);
      else m.splitTriangle(f, v);
    }
  }

  // B's edges, each traced from its lower end.
  // Refinement edges on B's edges, with how many of B's edges run along each: two B edges that
  // leave one vertex less than `snap` apart share their first edges (the second trace goes
  // through the first's crossings), and the sliver between them is empty there.
  std::unordered_map<std::uint64_t, int> constrained;
  std::unordered_map<std::uint64_t, std::vector<int>> chains;  // B edge → refinement vertices, from its lower B end
  std::unordered_multimap<int, std::uint64_t> through;          // crossing → the B edges whose chains pass it
  // The least angle, at a shared end, between B's edge bu-bw and a B edge whose chain passes the
  // crossing w (infinite if none shares an end with it). Exact enough to order B edges that
  // leave one vertex at any angle the sphere can hold, unlike the directions to crossings near it.
  auto fanGap = [&](int bu, int bw, int w) {
    double gap = INFINITY;
    const auto [first, last] = through.equal_range(w);
    for (auto it = first; it != last; ++it) {
      const int cu = int(it->second >> 32), cw = int(it->second & 0xffffffffu);
      const int apex = cu == bu || cu == bw ? cu : cw == bu || cw == bw ? cw : -1;
      if (apex < 0) continue;
      gap = std::min(gap, sphericalCornerAngle(b.positions[apex], b.positions[apex == bu ? bw : bu],
                                               b.positions[apex == cu ? cw : cu]));
    }
    return gap;
  };
  for (std::size_t bt = 0; bt < b.triangles.size(); ++bt) {
    if (!insert[bt]) continue;
    for (int k = 0; k < 3; ++k) {
      int bu = b.triangles[bt][k], bw = b.triangles[bt][(k + 1) % 3];
      if (bu > bw) std::swap(bu, bw);
      std::vector<int>& chain = chains[edgeKey(bu, bw)];
      if (!chain.empty()) continue;
      const int u = at[bu], v = at[bw];
      const Vec3 P = m.x[u], Q = m.x[v];
      const Vec3 normal = P.cross(Q).normalized();
      const Vec3 e2 = (Q - P.dot(Q) * P).normalized();
      auto along = [&](const Vec3& y) { return std::atan2(y.dot(e2), y.dot(P)); };
      const double end = along(Q);
      chain.push_back(u);
      int cur = u;
      for (std::size_t guard = 0; cur != v; ++guard) {
        if (guard > m.t.size())
          throw InvariantError("overlay: the trace of B's edge " + std::to_string(bu) + "-" + std::to_string(bw) +
                               " does not end");
        const auto& ring = m.fan(cur);
        bool direct = false;
        for (const auto& c : ring) direct = direct || m.t[c.f][(c.k + 1) % 3] == v;
        if (direct) {
          chain.push_back(v);
          break;
        }
        // What lies ahead: the triangle (cur, p, q) whose sector at cur holds the forward
        // direction τ. cur is on the arc only within snap, so the sector is found in cur's own
        // tangent frame (τ, level), `level` being the great circle through cur parallel to the
        // arc (within snap of it everywhere): p not above that circle and q above it. Every step
        // then stays inside that triangle — to p or q, or across p-q — so a trace never jumps
        // over another B edge's chain, as it could by going to any vertex within snap of the
        // arc: a few snaps from cur, such a vertex can lie in any direction, even beyond a B
        // edge that leaves cur at a small angle to this one.
        // The trace goes to p or q where one is A's or B's own vertex on the arc ahead of cur;
        // another trace's crossing only where the cut would fall within snap of it (below).
        const Vec3 tau = normal.cross(m.x[cur]);
        const Vec3 level = normal - normal.dot(m.x[cur]) * m.x[cur];
        int crossF = -1, crossK = -1;
        double crossAhead = -INFINITY;
        for (const auto& c : ring) {
          const int p = m.t[c.f][(c.k + 1) % 3], q = m.t[c.f][(c.k + 2) % 3];
          const double hp = level.dot(m.x[p]), hq = level.dot(m.x[q]);
          if (!(hp <= 0 && hq > 0)) continue;
          // A sector narrower than a half turn with p not above and q above holds τ (not −τ).
          // Only one does, but rounding can make a second of a vertex just behind cur: then the
          // one whose chord p-q crosses the circle farthest ahead (near cur, the chord of a
          // nearly flat corner passes cur within rounding, so this alone does not tell).
          const double ap = (m.x[p] - m.x[cur]).dot(tau), aq = (m.x[q] - m.x[cur]).dot(tau);
          const double ahead = (ap * hq - aq * hp) / (hq - hp);
          if (crossF < 0 || ahead > crossAhead) crossF = c.f, crossK = (c.k + 1) % 3, crossAhead = ahead;
        }
        int ahead = -1;
        if (crossF >= 0) {
          double aheadDistance = INFINITY;
          for (const int w : {m.t[crossF][crossK], m.t[crossF][(crossK + 1) % 3]}) {
            const double d = (m.x[w] - m.x[cur]).dot(tau);
            const bool own = m.va[w] >= 0 || m.vb[w] >= 0;
            if (own && std::abs(normal.dot(m.x[w])) < snap && d > 0 && d < aheadDistance) aheadDistance = d, ahead = w;
          }
        }
        if (ahead >= 0) {
          chain.push_back(cur = ahead);
        } else if (crossF >= 0) {
          const int p = m.t[crossF][crossK], q = m.t[crossF][(crossK + 1) % 3];
          const bool onB = constrained.count(edgeKey(p, q)) > 0;
          if (onB)
            throw InvariantError("overlay: B's edge " + std::to_string(bu) + "-" + std::to_string(bw) +
                                 " crosses another of B's edges");
          // An edge on neither mesh (left inside one A triangle by earlier splits) is flipped out
          // of the way where its quadrilateral is convex, as a constrained triangulation inserts
          // a segment: cutting it would make a vertex that neither mesh has, and every later trace
          // through that A triangle would cut the new edges again.
          if (m.virtualEdge(crossF, crossK)) {
            const int w = m.opposite(crossF, crossK);
            if (orientSphere(m.x[cur], m.x[p], m.x[w]) > 0 && orientSphere(m.x[cur], m.x[w], m.x[q]) > 0) {
              m.flip(crossF, crossK);
              ++out.flips;
              continue;
            }
          }
          Vec3 y = level.cross(m.x[p].cross(m.x[q])).normalized();
          if (y.dot(m.x[p] + m.x[q]) < 0) y = -y;
          // A crossing next to an end of the edge is that end (no sliver pair beside it). Next to
          // both (two crossings of other traces, a few snaps apart, with this one between them):
          // the one whose traces leave this edge's end closest in angle, so that B edges leaving
          // one vertex stay in their order there; by distance only where that does not tell.
          // So is a crossing that would not split the edge into counter-clockwise pieces: among
          // vertices a few 1e-9 rad apart, just beyond snap, the two circles can cross outside the
          // edge by rounding (alpaca↔horse by its suggested pairing, with the leaf tips aligned:
          // an edge of 3e-9 rad, the crossing 1.3e-8 beyond its end, three triangles inverted).
          const double toP = (y - m.x[p]).norm(), toQ = (y - m.x[q]).norm();
          if (toP < snap || toQ < snap || !m.canSplitEdge(crossF, crossK, y)) {
            int to = toP < toQ ? p : q;
            if (toP < snap && toQ < snap) {
              const double gapP = fanGap(bu, bw, p), gapQ = fanGap(bu, bw, q);
              if (gapP != gapQ) to = gapP < gapQ ? p : q;
            }
            chain.push_back(cur = to);
            continue;
          }
          if ((y - m.x[cur]).norm() < snap) {  // cur is on the edge: no triangle there to cut
            m.flip(crossF, crossK);
            continue;
          }
          if (!(along(y) < end))
            throw InvariantError("overlay: the trace of B's edge " + std::to_string(bu) + "-" + std::to_string(bw) +
                                 " passed its end");
          if (m.x.size() >= options.maxVertices)
            throw InputError("overlay: the common refinement of one pair of spheres passes " +
                             std::to_string(options.maxVertices) +
                             " vertices (the two characters' spheres place their parts too differently: pair more joints)");
          const int xv = m.addVertex(y);
          m.splitEdge(crossF, crossK, xv);
          ++out.crossings;
          chain.push_back(cur = xv);
        } else {
          throw InvariantError("overlay: the trace of B's edge " + std::to_string(bu) + "-" + std::to_string(bw) +
                               " found nothing ahead");
        }
      }
      for (std::size_t i = 0; i + 1 < chain.size(); ++i) ++constrained[edgeKey(chain[i], chain[i + 1])];
      for (std::size_t i = 1; i + 1 < chain.size(); ++i) through.emplace(chain[i], edgeKey(bu, bw));
    }
  }

  // Each inserted B triangle's region: flooded from the left of every edge of its chains that no
  // other B edge runs along, up to the chains. All of them, not one: where a trace went through
  // another's vertex within snap of it (two B edges touch there), the region is two pieces that
  // meet at that vertex, and a flood does not pass a vertex.
  out.triangleB.assign(m.t.size(), -1);
  std::vector<int> stack;
  for (std::size_t bt = 0; bt < b.triangles.size(); ++bt) {
    if (!insert[bt]) continue;
    stack.clear();
    for (int k = 0; k < 3; ++k) {
      const int b0 = b.triangles[bt][k], b1 = b.triangles[bt][(k + 1) % 3];
      const std::vector<int>& chain = chains[edgeKey(b0, b1)];
      const std::size_t n = chain.size();
      // Walked from b0 to b1 (the chain runs from the lower end): the region is on its left.
      auto walked = [&](std::size_t i) { return b0 < b1 ? chain[i] : chain[n - 1 - i]; };
      for (std::size_t i = 0; i + 1 < n; ++i) {
        const int from = walked(i), to = walked(i + 1);
        if (constrained.find(edgeKey(from, to))->second != 1) continue;
        int seed = -1;
        for (const auto& c : m.fan(from))
          if (m.t[c.f][(c.k + 1) % 3] == to) seed = c.f;
        SM_ASSERT(seed >= 0, "a chain's edge is an edge of the refinement");
        stack.push_back(seed);
      }
    }
    // No such edge: every edge shared, the triangle covers nothing of the refinement.
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      if (out.triangleB[f] == int(bt)) continue;
      if (out.triangleB[f] >= 0)
        throw InvariantError("overlay: B's triangles " + std::to_string(out.triangleB[f]) + " and " +
                             std::to_string(bt) + " overlap on A's sphere");
      out.triangleB[f] = static_cast<int>(bt);
      for (int k = 0; k < 3; ++k)
        if (!constrained.count(edgeKey(m.t[f][k], m.t[f][(k + 1) % 3]))) stack.push_back(m.neighbour(f, k));
    }
  }

  int inverted = 0;
  for (const auto& tri : m.t) inverted += orientSphere(m.x[tri[0]], m.x[tri[1]], m.x[tri[2]]) <= 0;
  if (inverted > 0) throw InvariantError("overlay: " + std::to_string(inverted) + " triangles are not counter-clockwise");
  out.positions = std::move(m.x);
  out.vertexA = std::move(m.va);
  out.vertexB = std::move(m.vb);
  out.triangles = std::move(m.t);
  out.triangleA = std::move(m.ta);
  return out;
}

}  // namespace sm
