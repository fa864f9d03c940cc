#include "align/shield_layout.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "sphere/kernel_center.h"
#include "sphere/progressive_mesh.h"
#include "sphere/sphere_check.h"
#include "sphere/spherical_geometry.h"
#include "sphere/untangle.h"

namespace sm {
namespace {

using Role = SegmentSphere::VertexRole;

double shieldRadius(const SegmentSphere& s, const SegmentSphere::Shield& shield) {
  const Vec3 c = s.shieldCentre(shield);
  double r = 0;
  for (int v : shield.loop) r = std::max(r, arcLength(c, s.sphere[v]));
  return r;
}

// The target moved along its great circle from the cap until the shield (of radius r) clears the
// parent loop by `clearance`.
Vec3 clearOfCap(const SegmentSphere& s, const Vec3& target, double r, double clearance) {
  if (s.cap < 0 || s.parentLoop.empty()) return target;
  const Vec3 cap = s.sphere[s.cap];
  double capRadius = 0;
  for (int v : s.parentLoop) capRadius = std::max(capRadius, arcLength(cap, s.sphere[v]));
  const double least = std::min(capRadius + r + clearance, M_PI);
  if (arcLength(cap, target) >= least) return target;
  Vec3 away = target - target.dot(cap) * cap;  // the great circle from the cap through the target
  if (away.norm() < 1e-12) away = cap.unitOrthogonal();
  away.normalize();
  return (std::cos(least) * cap + std::sin(least) * away).normalized();
}

// The shield's representative copy to the deepest point of its kernel (kernel_center.h): the
// middle of the loop as seen from inside the fan, where polar coordinates about it are even.
void centreRepresentative(SegmentSphere& s, const SegmentSphere::Shield& shield) {
  const int rv = shield.representative;
  std::vector<std::array<Vec3, 2>> edges;
  for (const auto& t : s.triangles) {
    const int k = t[0] == rv ? 0 : t[1] == rv ? 1 : t[2] == rv ? 2 : -1;
    if (k >= 0) edges.push_back({s.sphere[t[(k + 1) % 3]], s.sphere[t[(k + 2) % 3]]});
  }
  Vec3 centre;
  double depth;
  if (kernelCenter(s.sphere[rv], edges, 1.0, centre, depth)) s.sphere[rv] = centre;
}

}  // namespace

void ShieldLayoutOptions::validate() const {
  auto fail = [](const char* what) { throw InputError(std::string("shield layout option out of range: ") + what); };
  if (!(maxStep > 0)) fail("maxStep must be > 0");
  if (!(reach > 0)) fail("reach must be > 0");
  if (!(tolerance > 0)) fail("tolerance must be > 0");
  if (!(capClearance >= 0)) fail("capClearance must be >= 0");
  if (maxRounds < 0) fail("maxRounds must be >= 0");
  if (halvings < 0) fail("halvings must be >= 0");
  if (!(shrinkRadius >= 0)) fail("shrinkRadius must be >= 0");
  if (!(relax.shieldArea > 0)) fail("the relaxation's shieldArea must be > 0");
  if (relax.maxSweeps < 0) fail("relaxation sweeps must be >= 0");
}

std::vector<Vec3> shieldDirections(const SegmentSphere& s) {
  Vec3 centre = Vec3::Zero();
  int own = 0;
  for (std::size_t v = 0; v < s.position.size(); ++v)
    if (s.vertexRole[v] == Role::Own) centre += s.position[v], ++own;
  if (own == 0) throw InputError("shield directions: the sphere of segment " + std::to_string(s.segment) + " has no own vertex");
  centre /= own;
  std::vector<Vec3> out;
  for (const SegmentSphere::Shield& shield : s.shields) {
    Vec3 c = Vec3::Zero();
    for (int v : shield.loop) c += s.position[v];
    c /= std::max<std::size_t>(1, shield.loop.size());
    const Vec3 d = s.frame.transpose() * (c - centre);
    // A loop around the centroid itself (never for a limb) keeps its shield where it is.
    out.push_back(d.norm() > 1e-12 ? Vec3(d.normalized()) : s.sphere[shield.representative]);
  }
  return out;
}

ShieldLayoutStats layOutShields(SegmentSphere& s, std::span<const Vec3> targets, const ShieldLayoutOptions& options) {
  options.validate();
  const std::string what = "laying out the shields of the sphere of segment " + std::to_string(s.segment);
  const int S = static_cast<int>(s.shields.size());
  if (static_cast<int>(targets.size()) != S) throw InputError(what + ": one target per shield is needed");
  ShieldLayoutStats stats;
  if (S == 0) return stats;
  // (A rotation into the pair's frame can flip a needle that merging left: untangle it first.)
  if (!isBijective(s) && !untangle(s, {})) throw InvariantError(what + ": not bijective before the layout");
  const int V = static_cast<int>(s.sphere.size());

  // Held by the fall-off: every shield (rigid with its own drag only), the parent loop, the cap.
  std::vector<int> shieldOf(V, -1);
  for (int k = 0; k < S; ++k) {
    shieldOf[s.shields[k].representative] = k;
    for (int v : s.shields[k].loop) shieldOf[v] = k;
  }
  // Needles fattened first, so that a later rounding (the rotation into the pair's frame) cannot
  // flip one: merging can leave vertices a hair apart (the built-in quadruped's root).
  std::vector<uint8_t> fixed(V, 0);
  for (int v = 0; v < V; ++v) fixed[v] = s.vertexRole[v] == Role::ParentBoundary || s.vertexRole[v] == Role::Cap;
  fattenNeedles(s, fixed, 1e-9);
  const ProgressiveMesh mesh(V, s.triangles);
  const double floor = std::min(thinnestTriangle(s), 1e-9);  // (no step makes the thinnest triangle thinner)
  std::vector<Vec3> saved;
  // Shrink: every shield's loop towards its representative copy (moved first to the middle of its
  // kernel), radially (the loop is star-shaped about the copy, so it stays so), in steps, each
  // checked bijective and followed by a few relaxation sweeps, until no loop vertex is beyond
  // shrinkRadius or a step cannot be taken. (A radial map of a whole zone about the copy, which
  // carries the surroundings along, was tried: horse↔deer's root then could not be aligned.)
  // The relaxation holds the loops shrunk so far: free, they spread out again to ease their
  // neighbours (the built-in quadruped's root: its biggest shield ended the layout at 1.56 rad
  // from 1.67 with the loops free, at 0.97 with them held).
  std::vector<uint8_t> shrunk(V, 0);
  for (int k = 0; k < S && options.shrinkRadius > 0; ++k) {
    const SegmentSphere::Shield& shield = s.shields[k];
    for (int v : shield.loop) shrunk[v] = 1;
    for (int round = 0; round < 40; ++round) {
      centreRepresentative(s, shield);
      const Vec3 c = s.sphere[shield.representative];
      double far = 0;
      for (int v : shield.loop) far = std::max(far, arcLength(c, s.sphere[v]));
      if (far <= options.shrinkRadius * (1 + 1e-6)) break;
      saved = s.sphere;
      double factor = std::max(options.shrinkRadius / far, 0.7);
      bool ok = false;
      for (int tries = 0; tries <= options.halvings && !ok; ++tries, factor = 0.5 * (1 + factor)) {
        for (int v : shield.loop) {
          const double r = arcLength(c, saved[v]);
          if (r <= options.shrinkRadius) continue;
          Vec3 t = saved[v] - saved[v].dot(c) * c;
          t.normalize();
          const double to = std::max(options.shrinkRadius, factor * r);
          s.sphere[v] = (std::cos(to) * c + std::sin(to) * t).normalized();
        }
        ok = thinnestTriangle(s) >= floor && isBijective(s);
        if (!ok) s.sphere = saved;
      }
      if (!ok) break;
      relaxDistortion(s, mesh, options.relax, shrunk);
    }
  }
  // The drag's relaxations hold the representative copies (the loops are free to make room).
  std::vector<uint8_t> copies(V, 0);
  for (const auto& shield : s.shields) copies[shield.representative] = 1;
  std::vector<Vec3> goal(S);
  std::vector<double> radius(S);
  for (int k = 0; k < S; ++k) {
    if (!(targets[k].norm() > 0.5)) throw InputError(what + ": a target is not a unit vector");
    radius[k] = shieldRadius(s, s.shields[k]);
    goal[k] = clearOfCap(s, targets[k].normalized(), radius[k], options.capClearance);
  }
  auto farthest = [&] {
    double m = 0;
    for (int k = 0; k < S; ++k) m = std::max(m, arcLength(s.sphere[s.shields[k].representative], goal[k]));
    return m;
  };
  stats.before = farthest();

  for (; stats.rounds < options.maxRounds; ++stats.rounds) {
    double moved = 0;
    bool done = true;
    for (int k = 0; k < S; ++k) {
      const Vec3 centre = s.sphere[s.shields[k].representative];
      const double left = arcLength(centre, goal[k]);
      if (left < options.tolerance) continue;
      done = false;
      const Vec3 axis = centre.cross(goal[k]).normalized();
      const double inner = shieldRadius(s, s.shields[k]), outer = inner + options.reach;
      saved = s.sphere;
      double step = std::min(left, options.maxStep);
      for (int tries = 0; tries <= options.halvings; ++tries, step /= 2) {
        for (int v = 0; v < V; ++v) {
          double w;
          if (shieldOf[v] == k) {
            w = 1;
          } else if (shieldOf[v] >= 0 || s.vertexRole[v] != Role::Own) {
            w = 0;
          } else {
            const double d = arcLength(saved[v], centre);
            const double t = std::clamp((outer - d) / (outer - inner), 0.0, 1.0);
            w = t * t * (3 - 2 * t);  // smoothstep: 1 at the shield, 0 at `reach` beyond it
          }
          s.sphere[v] = w > 0 ? Vec3((Eigen::AngleAxisd(w * step, axis) * saved[v]).normalized()) : saved[v];
        }
        if (thinnestTriangle(s) >= floor && isBijective(s)) break;
        s.sphere = saved;
        if (tries == options.halvings) step = 0;
      }
      moved = std::max(moved, step);
    }
    if (done) break;
    relaxDistortion(s, mesh, options.relax, copies);
    if (moved == 0) break;  // every shield that is not there is blocked
  }
  if (!isBijective(s)) throw InvariantError(what + ": not bijective after the layout");
  stats.after = farthest();
  return stats;
}

}  // namespace sm
