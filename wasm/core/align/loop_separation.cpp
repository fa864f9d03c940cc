#include "align/loop_separation.h"

#include <algorithm>
#include <cmath>

#include "align/boundary_gap.h"
#include "mesh/predicates.h"
#include "sphere/spherical_geometry.h"

namespace sm {
namespace {

struct Edge {
  Vec3 u, v, mid;
  double radius;  // chord from mid to either end
  int loop, index, size;
};

bool properlyCross(const Edge& a, const Edge& b) {
  return orientSphere(a.u, a.v, b.u) * orientSphere(a.u, a.v, b.v) < 0 &&
         orientSphere(b.u, b.v, a.u) * orientSphere(b.u, b.v, a.v) < 0;
}

}  // namespace

LoopSeparation loopSeparation(std::span<const std::vector<Vec3>> loops) {
  std::vector<Edge> edges;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const std::vector<Vec3>& p = loops[l];
    const int n = static_cast<int>(p.size());
    for (int k = 0; k < n; ++k) {
      const Vec3 &u = p[k], &v = p[(k + 1) % n];
      const Vec3 mid = 0.5 * (u + v);
      edges.push_back({u, v, mid, (u - mid).norm(), static_cast<int>(l), k, n});
    }
  }
  LoopSeparation out;
  const int L = static_cast<int>(loops.size());
  out.loops = L;
  out.pairCrossings.assign(L * L, 0);
  out.pairGap.assign(L * L, 1e9);
  for (std::size_t i = 0; i < edges.size(); ++i)
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
      const Edge &a = edges[i], &b = edges[j];
      if (a.loop == b.loop) {  // neighbours share an end and cannot cross properly
        const int d = std::abs(a.index - b.index);
        if (d <= 1 || d == a.size - 1) continue;
      }
      // Great arcs lie within their end-chord's ball (radius × √2 covers the bulge of an arc
      // shorter than π/2), so balls apart are arcs apart.
      if ((a.mid - b.mid).norm() > std::sqrt(2.0) * (a.radius + b.radius)) continue;
      if (!properlyCross(a, b)) continue;
      ++out.crossings;
      ++out.pairCrossings[std::min(a.loop, b.loop) * L + std::max(a.loop, b.loop)];
    }
  // The gap, from each loop's vertices to the other loops' edges.
  for (std::size_t l = 0; l < loops.size(); ++l)
    for (const Vec3& x : loops[l])
      for (const Edge& e : edges)
        if (e.loop != static_cast<int>(l)) {
          double& g = out.pairGap[std::min<int>(l, e.loop) * L + std::max<int>(l, e.loop)];
          g = std::min(g, arcToSegment(x, e.u, e.v));
          out.gap = std::min(out.gap, g);
        }
  return out;
}

Vec3 shrinkAbout(const Vec3& c, const Vec3& p, double share) {
  const Vec3 t = p - p.dot(c) * c;
  if (!(t.norm() > 0)) return p;  // at the centre (or antipodal: no direction)
  const double r = share * arcLength(c, p);
  return (std::cos(r) * c + std::sin(r) * t.normalized()).normalized();
}

std::vector<double> shrinkToSeparate(std::span<const std::vector<Vec3>> loops, std::span<const Vec3> centres,
                                     std::span<const uint8_t> shrinkable, double minGap,
                                     const LoopShrinkOptions& options) {
  const int L = static_cast<int>(loops.size());
  std::vector<double> share(L, 1.0);
  std::vector<std::vector<Vec3>> now(loops.begin(), loops.end());
  // Mean arc of each shrinkable loop from its centre, as given; shrinkAbout scales it by the share.
  std::vector<double> radius(L, 0.0);
  for (int i = 0; i < L; ++i) {
    if (!shrinkable[i]) continue;
    for (const Vec3& p : loops[i]) radius[i] += arcLength(centres[i], p);
    radius[i] /= static_cast<double>(std::max<std::size_t>(1, loops[i].size()));
  }
  while (true) {
    const LoopSeparation s = loopSeparation(now);
    std::vector<uint8_t> chosen(L, 0);
    bool near = false;
    for (int i = 0; i < L; ++i) {
      if (s.crossingsBetween(i, i) > 0) return {};
      for (int j = i + 1; j < L; ++j) {
        if (s.crossingsBetween(i, j) == 0 && s.gapBetween(i, j) >= minGap) continue;
        near = true;
        if (!shrinkable[i] && !shrinkable[j]) return {};
        chosen[!shrinkable[j] || (shrinkable[i] && share[i] * radius[i] <= share[j] * radius[j]) ? i : j] = 1;
      }
    }
    if (!near) return share;
    for (int i = 0; i < L; ++i) {
      if (!chosen[i]) continue;
      if (share[i] * options.step < options.floor) return {};
      share[i] *= options.step;
      for (std::size_t k = 0; k < now[i].size(); ++k) now[i][k] = shrinkAbout(centres[i], loops[i][k], share[i]);
    }
  }
}

}  // namespace sm
