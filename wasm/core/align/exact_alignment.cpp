#include "align/exact_alignment.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "align/loop_correspondence.h"
#include "common/error.h"
#include "sphere/progressive_mesh.h"
#include "sphere/sphere_check.h"
#include "sphere/spherical_geometry.h"

namespace sm {
namespace {

bool bijective(const SegmentSphere& s) { return countInverted(s) == 0 && std::abs(coverage(s) - 1) <= 1e-6; }

}  // namespace

void ExactAlignmentOptions::validate() const {
  rbf.validate();
  if (!(minStep > 0 && minStep < 1)) throw InputError("exact alignment option out of range: minStep must be in (0, 1)");
  if (maxSteps < 1) throw InputError("exact alignment option out of range: maxSteps must be >= 1");
  if (relax.maxSweeps < 0) throw InputError("exact alignment option out of range: relaxation sweeps must be >= 0");
}

ExactAlignmentStats alignExactly(SegmentSphere& sphere, std::span<const int> boundary, std::span<const Vec3> targets,
                                 const std::string& what, const ExactAlignmentOptions& options) {
  options.validate();
  const int V = static_cast<int>(sphere.sphere.size());
  if (boundary.size() != targets.size() || boundary.empty())
    throw InputError(what + ": exact alignment needs one target per boundary vertex");
  if (!bijective(sphere)) throw InvariantError(what + ": not bijective before the exact alignment");
  std::vector<uint8_t> isBoundary(V, 0);
  std::vector<Vec3> centres, moves;
  bool near = true;
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    const int v = boundary[k];
    if (v < 0 || v >= V || isBoundary[v]) throw InputError(what + ": a boundary vertex is out of range or repeated");
    if (!(targets[k].norm() > 0.5) || targets[k].dot(sphere.sphere[v]) <= -1 + 1e-12)
      throw InputError(what + ": a boundary target is not a unit vector or is antipodal to its vertex");
    isBoundary[v] = 1;
    centres.push_back(sphere.sphere[v]);
    // The field in one step needs every target within a quarter turn (tangentStepTo is gnomonic).
    near = near && sphere.sphere[v].dot(targets[k]) > 0.1;
    moves.push_back(near ? tangentStepTo(sphere.sphere[v], targets[k]) : Vec3::Zero());
  }
  ExactAlignmentStats stats;
  const std::vector<Vec3> start = sphere.sphere;
  std::vector<Vec3> end(V);
  auto spanOf = [&](const std::vector<Vec3>& to) {
    double m = 0;
    for (int v = 0; v < V; ++v)
      if (!isBoundary[v]) m = std::max(m, arcLength(start[v], to[v]));
    return m;
  };
  if (near) {
    const RbfDisplacement field(centres, moves, options.rbf);
    if (!field.fitted()) throw InvariantError(what + ": the RBF system of the exact alignment is singular");
    stats.rbfResidual = field.residual();
    for (int v = 0; v < V; ++v)
      if (!isBoundary[v]) end[v] = field.displace(start[v]);
    for (std::size_t k = 0; k < boundary.size(); ++k) end[boundary[k]] = targets[k];
    stats.rbfMaxDisplacement = spanOf(end);
    sphere.sphere = end;
    if (bijective(sphere)) return stats;
  } else {
    for (std::size_t k = 0; k < boundary.size(); ++k) end[boundary[k]] = targets[k];
  }

  // Fold prevention: the boundary along the same paths in steps, the free vertices by the field of
  // each step, relaxed after it.
  ProgressiveMesh mesh(V, sphere.triangles);
  const std::vector<SegmentSphere::VertexRole> roles = sphere.vertexRole;
  for (int v = 0; v < V; ++v)
    if (isBoundary[v]) sphere.vertexRole[v] = SegmentSphere::VertexRole::ParentBoundary;
  // Room first: the free vertices relaxed with the boundary where it is (a sliver left by the
  // embedding inverts under any move of its corners).
  sphere.sphere = start;
  DistortionRelaxOptions prepare = options.relax;
  prepare.maxSweeps = std::max(prepare.maxSweeps, 50);
  relaxDistortion(sphere, mesh, prepare);
  const std::vector<Vec3> relaxed = sphere.sphere;
  auto path = [&](int v, double s) { return slerp(start[v], end[v], s); };  // boundary vertices only
  std::vector<Vec3> current = relaxed, trial(V);
  double done = 0, step = 0.5;
  stats.steps = 0;
  for (int attempts = 0; done < 1; ++attempts) {
    if (attempts == options.maxSteps) {
      sphere.sphere = current;
      sphere.vertexRole = roles;
      throw InvariantError(what + ": the exact alignment cannot move the boundary to its targets without folding "
                           "within " + std::to_string(options.maxSteps) + " steps (stuck at " + std::to_string(done) +
                           " of the way)");
    }
    const double next = std::min(1.0, done + step);
    // The field of this step's boundary moves, from where the boundary is now (a flow: each
    // step's map is close to the identity, so the free vertices follow their boundary).
    std::vector<Vec3> from, by;
    for (int v : boundary) from.push_back(current[v]), by.push_back(tangentStepTo(current[v], path(v, next)));
    const RbfDisplacement stepField(from, by, options.rbf);
    for (int v = 0; v < V; ++v) trial[v] = isBoundary[v] ? path(v, next) : stepField.displace(current[v]);
    sphere.sphere = trial;
    if (!bijective(sphere)) {
      step /= 2;
      if (step < options.minStep) {
        sphere.sphere = current;
        sphere.vertexRole = roles;
        throw InvariantError(what + ": the exact alignment cannot move the boundary to its targets without folding "
                             "(stuck at " + std::to_string(done) + " of the way)");
      }
      continue;
    }
    relaxDistortion(sphere, mesh, options.relax);
    current = sphere.sphere;
    done = next;
    step = std::min(1.0, 2 * step);
    ++stats.steps;
  }
  for (std::size_t k = 0; k < boundary.size(); ++k) sphere.sphere[boundary[k]] = targets[k];
  sphere.vertexRole = roles;
  if (!near) stats.rbfMaxDisplacement = spanOf(sphere.sphere);
  stats.inverted = countInverted(sphere);
  if (!bijective(sphere)) throw InvariantError(what + ": not bijective after the exact alignment");
  return stats;
}

}  // namespace sm
