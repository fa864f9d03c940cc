#include "sphere/shield_untwist.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "common/error.h"
#include "sphere/progressive_mesh.h"
#include "sphere/sphere_check.h"
#include "sphere/spherical_geometry.h"
#include "sphere/untangle.h"

namespace sm {
namespace {

using Role = SegmentSphere::VertexRole;

// Polar angle of x about the unit axis a, from a fixed reference across it.
double polarAngle(const Vec3& a, const Vec3& x) {
  const Vec3 u = a.unitOrthogonal(), w = a.cross(u);
  return std::atan2(x.dot(w), x.dot(u));
}

// The mesh graph's neighbours, compressed: neighbours of v are at [begin[v], begin[v + 1]).
struct Graph {
  std::vector<int> begin, next;
  explicit Graph(const SegmentSphere& s) : begin(s.sphere.size() + 1, 0) {
    for (const auto& t : s.triangles)
      for (int v : t) begin[v + 1] += 2;
    for (std::size_t v = 0; v < s.sphere.size(); ++v) begin[v + 1] += begin[v];
    next.resize(begin.back());
    std::vector<int> at(begin.begin(), begin.end() - 1);
    for (const auto& t : s.triangles)
      for (int k = 0; k < 3; ++k) {
        next[at[t[k]]++] = t[(k + 1) % 3];
        next[at[t[k]]++] = t[(k + 2) % 3];
      }
  }
};

// The discrete harmonic weight of shield k: 1 on its loop and copy, 0 on the other `held`
// vertices (the fixed ones and the other shields), the graph Laplacian's solution elsewhere
// (over-relaxed Gauss–Seidel). Empty when nothing holds it at 0.
std::vector<double> harmonicWeight(const SegmentSphere& s, const Graph& graph, const std::vector<uint8_t>& held, int k) {
  const int V = static_cast<int>(s.sphere.size());
  std::vector<double> w(V, 0.0);
  for (int v : s.shields[k].loop) w[v] = 1;
  w[s.shields[k].representative] = 1;
  bool anchored = false;
  for (int v = 0; v < V && !anchored; ++v) anchored = held[v] && w[v] == 0;
  if (!anchored) return {};
  for (int iteration = 0; iteration < 5000; ++iteration) {
    double change = 0;
    for (int v = 0; v < V; ++v) {
      if (held[v] || graph.begin[v] == graph.begin[v + 1]) continue;
      double sum = 0;
      for (int i = graph.begin[v]; i < graph.begin[v + 1]; ++i) sum += w[graph.next[i]];
      const double step = 1.8 * (sum / (graph.begin[v + 1] - graph.begin[v]) - w[v]);
      w[v] += step;
      change = std::max(change, std::abs(step));
    }
    if (change < 1e-9) break;
  }
  for (double& x : w) x = std::clamp(x, 0.0, 1.0);
  return w;
}

// Shield `shield`'s twist about the axis from the cap to it, unwrapped from the parent loop over
// the segment's own triangles: each own vertex's polar angle on the sphere about the chord from
// the cap to the shield's centre, minus its 3D polar angle about the line from the parent loop's
// centroid to the child loop's, that line carried onto the chord by the smallest rotation. The
// difference is continuous over the segment (neither axis meets its surface), so the BFS
// unwrapping is path independent; the result is its mean over the child loop, counted from the
// parent loop's mean taken in (−π, π]. Unlike shieldTwists' per-loop measure it tells a turn
// from a turn and a whole winding.
double shieldWinding(const SegmentSphere& s, const SegmentSphere::Shield& shield) {
  const int V = static_cast<int>(s.sphere.size());
  Vec3 middle = Vec3::Zero();
  for (int v : shield.loop) middle += s.position[v];
  middle /= std::max<std::size_t>(1, shield.loop.size());
  const Vec3 from = s.position[s.cap];
  const Vec3 axis3 = s.frame.transpose() * (middle - from), chord = s.shieldCentre(shield) - s.sphere[s.cap];
  if (!(axis3.norm() > 0) || !(chord.norm() > 0)) return NAN;
  const Vec3 axis = chord.normalized();
  const Mat3 onto = minimalRotation(axis3.normalized(), axis);
  std::vector<double> d(V, NAN), unwrapped(V, NAN);
  std::vector<std::vector<int>> next(V);
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    if (s.triangleRole[t] != SegmentSphere::TriangleRole::Own) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = s.triangles[t][k], w = s.triangles[t][(k + 1) % 3];
      next[v].push_back(w), next[w].push_back(v);
      if (std::isnan(d[v]))
        d[v] = wrapSigned(polarAngle(axis, s.sphere[v]) - polarAngle(axis, onto * (s.frame.transpose() * (s.position[v] - from))));
    }
  }
  std::vector<int> queue{s.parentLoop.front()};
  unwrapped[queue[0]] = d[queue[0]];
  for (std::size_t i = 0; i < queue.size(); ++i)
    for (int w : next[queue[i]])
      if (std::isnan(unwrapped[w])) unwrapped[w] = unwrapped[queue[i]] + wrapSigned(d[w] - d[queue[i]]), queue.push_back(w);
  auto mean = [&](const std::vector<int>& loop) {
    double sum = 0;
    for (int v : loop) sum += unwrapped[v];
    return sum / double(loop.size());
  };
  const double parent = mean(s.parentLoop);
  return mean(shield.loop) - (parent - wrapSigned(parent));
}

double largest(const std::vector<double>& values) {
  double m = 0;
  for (double x : values) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

void ShieldUntwistOptions::validate() const {
  auto fail = [](const char* what) { throw InputError(std::string("shield untwist option out of range: ") + what); };
  if (!(tolerance > 0)) fail("tolerance must be > 0");
  if (!(maxStep > 0)) fail("maxStep must be > 0");
  if (halvings < 0) fail("halvings must be >= 0");
  if (maxRounds < 1) fail("maxRounds must be >= 1");
  if (relax.maxSweeps < 0) fail("relaxation sweeps must be >= 0");
}

std::vector<double> shieldTwists(const SegmentSphere& s) {
  // The segment's own centroid, to orient each loop's normal away from the segment.
  Vec3 centroid = Vec3::Zero();
  int own = 0;
  for (std::size_t v = 0; v < s.position.size(); ++v)
    if (s.vertexRole[v] == Role::Own) centroid += s.position[v], ++own;
  if (own > 0) centroid /= own;
  std::vector<double> out;
  for (const SegmentSphere::Shield& shield : s.shields) {
    const Vec3 c = s.shieldCentre(shield);
    Vec3 middle = Vec3::Zero();
    for (int v : shield.loop) middle += s.position[v];
    middle /= std::max<std::size_t>(1, shield.loop.size());
    Vec3 normal = Vec3::Zero();  // Newell's
    for (std::size_t i = 0; i < shield.loop.size(); ++i)
      normal += (s.position[shield.loop[i]] - middle).cross(s.position[shield.loop[(i + 1) % shield.loop.size()]] - middle);
    if (normal.dot(middle - centroid) < 0) normal = -normal;
    normal = s.frame.transpose() * normal;
    if (!(normal.norm() > 0)) {
      out.push_back(0);
      continue;
    }
    const Mat3 onto = minimalRotation(normal.normalized(), c);
    double sn = 0, cs = 0;
    for (int v : shield.loop) {
      const Vec3 g = onto * (s.frame.transpose() * (s.position[v] - middle));
      const double d = polarAngle(c, s.sphere[v]) - polarAngle(c, g);
      sn += std::sin(d), cs += std::cos(d);
    }
    double twist = sn == 0 && cs == 0 ? 0.0 : std::atan2(sn, cs);
    // The loop alone cannot tell −130° from +230°; turning back by the wrong one winds the limb
    // a full turn about its bone (the biped's Shin.R: Eq. 7.1 mean 0.98 → 1.07 instead of 0.87).
    // Where there is a parent loop to count from, the winding picks the turn.
    if (s.cap >= 0) {
      const double winding = shieldWinding(s, shield);
      if (std::isfinite(winding)) twist += 2 * std::numbers::pi * std::round((winding - twist) / (2 * std::numbers::pi));
    }
    out.push_back(twist);
  }
  return out;
}

ShieldUntwistStats untwistShields(SegmentSphere& s, const ShieldUntwistOptions& options) {
  options.validate();
  ShieldUntwistStats stats;
  const int S = static_cast<int>(s.shields.size());
  if (!options.enabled || S == 0 || (s.cap < 0 && !options.root)) return stats;
  const std::string what = "untwisting the shields of the sphere of segment " + std::to_string(s.segment);
  if (!isBijective(s)) throw InvariantError(what + ": not bijective before");
  const int V = static_cast<int>(s.sphere.size());
  // Held by the weights and by the untangling of a turn: the fixed vertices and every shield.
  std::vector<uint8_t> held(V, 0);
  for (int v = 0; v < V; ++v) held[v] = !s.isMovable(v);
  for (const SegmentSphere::Shield& shield : s.shields) {
    for (int v : shield.loop) held[v] = 1;
    held[shield.representative] = 1;
  }
  const Graph graph(s);
  std::vector<std::vector<double>> weight(S);
  for (int k = 0; k < S; ++k) weight[k] = harmonicWeight(s, graph, held, k);
  const ProgressiveMesh mesh(V, s.triangles);
  const double floor = std::min(thinnestTriangle(s), 1e-9);
  std::vector<double> twist = shieldTwists(s);
  stats.before = largest(twist);
  std::vector<Vec3> saved;
  for (; stats.rounds < options.maxRounds; ++stats.rounds) {
    bool turned = false, open = false;
    for (int k = 0; k < S; ++k) {
      if (weight[k].empty() || std::abs(twist[k]) < options.tolerance) continue;
      open = true;
      const Vec3 axis = s.shieldCentre(s.shields[k]);
      saved = s.sphere;
      double step = std::clamp(-twist[k], -options.maxStep, options.maxStep);
      for (int tries = 0; tries <= options.halvings; ++tries, step /= 2) {
        for (int v = 0; v < V; ++v)
          s.sphere[v] = weight[k][v] > 0 ? Vec3((Eigen::AngleAxisd(weight[k][v] * step, axis) * saved[v]).normalized())
                                         : saved[v];
        // A needle across the turn's gradient folds under any turn: its free corners go to their
        // kernels' deepest points (untangle.h).
        if ((isBijective(s) || untangle(s, held)) && thinnestTriangle(s) >= floor) {
          turned = true;
          break;
        }
        s.sphere = saved;
      }
    }
    if (!open || !turned) break;
    // Room for the next turn: the rest relaxed, every shield held where it now is.
    relaxDistortion(s, mesh, options.relax, held);
    twist = shieldTwists(s);
  }
  if (!isBijective(s)) throw InvariantError(what + ": not bijective after");
  stats.after = largest(shieldTwists(s));
  return stats;
}

}  // namespace sm
