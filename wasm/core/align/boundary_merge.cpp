#include "align/boundary_merge.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "align/loop_correspondence.h"
#include "common/error.h"

namespace sm {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// The loop's polar angles, made to increase along the loop (negated if it runs clockwise about
// the axis); +1 or −1 in `turn` for the direction found. InvariantError unless monotone.
std::vector<double> loopAngles(const PolarFrame& frame, std::span<const Vec3> loop, const char* name, int& turn) {
  const int n = static_cast<int>(loop.size());
  std::vector<double> angle(n);
  for (int i = 0; i < n; ++i) {
    const Vec3& v = loop[i];
    if ((v - v.dot(frame.axis) * frame.axis).norm() < 1e-9)
      throw InvariantError(std::string("boundary merge: vertex ") + std::to_string(i) + " of loop " + name +
                           " is on the bone axis");
    angle[i] = frame.angle(v);
  }
  double total = 0;
  int positive = 0;
  for (int i = 0; i < n; ++i) {
    double d = angle[(i + 1) % n] - angle[i];
    if (d > std::numbers::pi) d -= kTwoPi;
    if (d <= -std::numbers::pi) d += kTwoPi;
    total += d;
    positive += d > 0;
  }
  turn = total > 0 ? 1 : -1;
  if (std::abs(std::abs(total) - kTwoPi) > 1e-6 || (positive != 0 && positive != n))
    throw InvariantError(std::string("boundary merge: loop ") + name +
                         " does not run once around the bone axis (its polar angles are not monotone)");
  if (turn < 0)
    for (double& a : angle) a = wrapAngle(-a);
  return angle;
}

// Where a loop vertex lies on the character: an edge of the mesh (from, to) and the share along
// it; a vertex of the mesh is (v, v, 0).
BoundaryPoint onMesh(const SegmentSphere& sphere, const std::vector<BoundaryPoint>& points, int v) {
  if (sphere.vertexSource[v] >= 0) return {v, sphere.vertexSource[v], sphere.vertexSource[v], 0};
  for (const BoundaryPoint& p : points)
    if (p.vertex == v) return p;
  throw InvariantError("boundary merge: a loop vertex is neither a mesh vertex nor an inserted point");
}

// The point at share t from x to y, both on one edge of the mesh.
BoundaryPoint between(BoundaryPoint x, BoundaryPoint y, double t) {
  const bool xv = x.from == x.to, yv = y.from == y.to;
  int from = -1, to = -1;
  if (xv && yv) {
    from = x.from, to = y.from;
  } else {
    from = xv ? y.from : x.from, to = xv ? y.to : x.to;
  }
  auto share = [&](const BoundaryPoint& p) {
    if (p.from == p.to) {
      if (p.from == from) return 0.0;
      if (p.from == to) return 1.0;
    } else if (p.from == from && p.to == to) {
      return p.t;
    } else if (p.from == to && p.to == from) {
      return 1 - p.t;
    }
    throw InvariantError("boundary merge: two neighbours on a loop do not lie on one edge of the character");
  };
  const double sx = share(x), sy = share(y);
  return {-1, from, to, sx + t * (sy - sx)};
}

struct Item {
  double angle;
  int side;   // 0: A, 1: B
  int index;  // into that side's loop
};

}  // namespace

void BoundaryMergeOptions::validate() const {
  if (!(snap >= 0 && snap < 0.5)) throw InputError("boundary merge option out of range: snap must be in [0, 0.5)");
}

std::vector<CommonLoopVertex> mergeLoops(const Vec3& axis, std::span<const Vec3> loopA, std::span<const Vec3> loopB,
                                         const BoundaryMergeOptions& options) {
  options.validate();
  if (loopA.size() < 3 || loopB.size() < 3) throw InvariantError("boundary merge: a loop has fewer than 3 vertices");
  const PolarFrame frame(axis);
  int turnA = 0, turnB = 0;
  const std::vector<double> angleA = loopAngles(frame, loopA, "A", turnA);
  const std::vector<double> angleB = loopAngles(frame, loopB, "B", turnB);
  if (turnA != turnB) throw InvariantError("boundary merge: the two loops run opposite ways around the bone axis");
  const std::vector<double>* angles[2] = {&angleA, &angleB};
  const int size[2] = {static_cast<int>(loopA.size()), static_cast<int>(loopB.size())};

  std::vector<Item> items;
  items.reserve(size[0] + size[1]);
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < size[side]; ++i) items.push_back({(*angles[side])[i], side, i});
  std::sort(items.begin(), items.end(), [](const Item& x, const Item& y) {
    return x.angle != y.angle ? x.angle < y.angle : x.side < y.side;
  });
  const int n = static_cast<int>(items.size());

  // Per item, the nearest item of the other side before and after it (cyclically).
  std::vector<int> before(n, -1), after(n, -1);
  for (int pass = 0; pass < 2; ++pass) {
    int last[2] = {-1, -1};
    for (int k = 0; k < 2 * n; ++k) {
      const int i = pass == 0 ? k % n : (2 * n - 1 - k) % n;
      const int other = 1 - items[i].side;
      if (k >= n) (pass == 0 ? before : after)[i] = last[other];
      last[items[i].side] = i;
    }
  }
  auto gap = [](double from, double to) { return wrapAngle(to - from); };  // counter-clockwise
  auto span = [&](int side, int index) {
    const auto& a = *angles[side];
    const int m = size[side];
    return std::min(gap(a[(index + m - 1) % m], a[index]), gap(a[index], a[(index + 1) % m]));
  };
  // Nearest item of the other side, and the bracket.
  std::vector<int> nearest(n);
  std::vector<double> nearGap(n), lambda(n);
  for (int i = 0; i < n; ++i) {
    const double g0 = gap(items[before[i]].angle, items[i].angle);
    const double g1 = gap(items[i].angle, items[after[i]].angle);
    nearest[i] = g0 <= g1 ? before[i] : after[i];
    nearGap[i] = std::min(g0, g1);
    lambda[i] = g0 + g1 > 0 ? g0 / (g0 + g1) : 0.5;
  }
  std::vector<int> match(n, -1);
  for (int i = 0; i < n; ++i) {
    const int j = nearest[i];
    if (nearest[j] != i || items[i].side != 0) continue;
    const double limit = options.snap * std::min(span(0, items[i].index), span(1, items[j].index));
    if (nearGap[i] < limit) match[i] = j, match[j] = i;
  }

  std::vector<CommonLoopVertex> out;
  out.reserve(n);
  std::vector<uint8_t> done(n, 0);
  for (int i = 0; i < n; ++i) {
    if (done[i]) continue;
    const Item& it = items[i];
    CommonLoopVertex c;
    (it.side == 0 ? c.a : c.b) = it.index;
    if (match[i] >= 0) {
      (it.side == 0 ? c.b : c.a) = items[match[i]].index;
      done[match[i]] = 1;
    } else {
      c.first = items[before[i]].index;
      c.second = items[after[i]].index;
      c.lambda = lambda[i];
      const int m = size[1 - it.side];
      if (c.second != (c.first + 1) % m)
        throw InvariantError("boundary merge: a vertex's bracket on the other loop is not one of its edges");
    }
    done[i] = 1;
    out.push_back(c);
  }
  return out;
}

std::vector<int> insertOnLoop(SegmentSphere& sphere, std::vector<int>& loop, std::span<const EdgeInsertion> at,
                              std::vector<BoundaryPoint>& points, std::vector<int>* vertexSegment) {
  std::vector<int> created(at.size(), -1);
  // Group by edge, in order of first appearance.
  std::vector<int> order(at.size());
  for (std::size_t i = 0; i < at.size(); ++i) order[i] = static_cast<int>(i);
  auto key = [&](int i) { return std::minmax(at[i].u, at[i].v); };
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return key(x) < key(y); });
  for (std::size_t g = 0; g < order.size();) {
    std::size_t e = g;
    while (e < order.size() && key(order[e]) == key(order[g])) ++e;
    const int u = at[order[g]].u, v = at[order[g]].v;
    const int n = static_cast<int>(loop.size());
    int k = 0;
    while (k < n && !((loop[k] == u && loop[(k + 1) % n] == v) || (loop[k] == v && loop[(k + 1) % n] == u))) ++k;
    if (k == n) throw InvariantError("boundary merge: an edge to split is not on its loop");
    const int x = loop[k], y = loop[(k + 1) % n];
    // The points from x to y.
    std::vector<std::pair<double, int>> along;
    for (std::size_t i = g; i < e; ++i) {
      const EdgeInsertion& p = at[order[i]];
      along.push_back({p.u == x ? p.lambda : 1 - p.lambda, order[i]});
    }
    std::sort(along.begin(), along.end());
    std::vector<int> fresh;
    for (const auto& [t, i] : along) {
      const int w = static_cast<int>(sphere.vertexSource.size());
      sphere.vertexSource.push_back(-1);
      sphere.vertexRole.push_back(sphere.vertexRole[x]);
      sphere.position.push_back((1 - t) * sphere.position[x] + t * sphere.position[y]);
      sphere.sphere.push_back(slerp(sphere.sphere[x], sphere.sphere[y], t));
      BoundaryPoint q = between(onMesh(sphere, points, x), onMesh(sphere, points, y), t);
      q.vertex = w;
      points.push_back(q);
      if (vertexSegment) vertexSegment->push_back((*vertexSegment)[x]);
      fresh.push_back(w);
      created[i] = w;
    }
    // Split both triangles of the edge into fans to their opposite corners.
    auto split = [&](int from, int to, const std::vector<int>& inner) {
      const int T = static_cast<int>(sphere.triangles.size());
      for (int t = 0; t < T; ++t) {
        auto tri = sphere.triangles[t];
        for (int r = 0; r < 3; ++r) {
          if (tri[r] != from || tri[(r + 1) % 3] != to) continue;
          const int o = tri[(r + 2) % 3];
          std::vector<int> chain{from};
          chain.insert(chain.end(), inner.begin(), inner.end());
          chain.push_back(to);
          sphere.triangles[t] = {chain[0], chain[1], o};
          for (std::size_t c = 1; c + 1 < chain.size(); ++c) {
            sphere.triangles.push_back({chain[c], chain[c + 1], o});
            sphere.triangleRole.push_back(sphere.triangleRole[t]);
            sphere.triangleSource.push_back(sphere.triangleSource[t]);
          }
          return;
        }
      }
      throw InvariantError("boundary merge: a loop edge is not in two triangles");
    };
    split(x, y, fresh);
    split(y, x, std::vector<int>(fresh.rbegin(), fresh.rend()));
    loop.insert(loop.begin() + k + 1, fresh.begin(), fresh.end());
    g = e;
  }
  return created;
}

}  // namespace sm
