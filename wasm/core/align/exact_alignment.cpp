#include "align/exact_alignment.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "align/edge_refinement.h"
#include "align/loop_correspondence.h"
#include "common/error.h"
#include "mesh/predicates.h"
#include "sphere/untangle.h"
#include "sphere/winslow_untangle.h"
#include "sphere/progressive_mesh.h"
#include "sphere/sphere_check.h"
#include "sphere/spherical_geometry.h"

namespace sm {
namespace {

bool counterClockwise(const SegmentSphere& s, const std::array<int, 3>& t) {
  return orientSphere(s.sphere[t[0]], s.sphere[t[1]], s.sphere[t[2]]) > 0;
}

// The field of the boundary's moves. Only the free vertices follow it (the boundary is put where
// it goes), so it needs to be smooth, not to reproduce every move: where boundary vertices a hair
// apart (a merged sphere's needle, or two loops that the shield layout made touch) leave the
// saddle system numerically singular, those closer than `mergeArc` become one centre with their
// moves averaged, and where it is still singular the merging reaches 10 times as far, up to
// 1e-3 rad. Cost: O(B²) on top of the fit's O(B³) where it merges.
RbfDisplacement boundaryField(std::span<const Vec3> centres, std::span<const Vec3> moves, double mergeArc,
                              const RbfOptions& options) {
  RbfDisplacement field(centres, moves, options);
  std::vector<Vec3> kept, summed;
  std::vector<int> count;
  for (; !field.fitted() && mergeArc <= 1e-3; mergeArc *= 10) {
    kept.clear(), summed.clear(), count.clear();
    for (std::size_t k = 0; k < centres.size(); ++k) {
      std::size_t j = 0;
      while (j < kept.size() && !(arcLength(kept[j], centres[k]) <= mergeArc)) ++j;
      if (j == kept.size()) kept.push_back(centres[k]), summed.push_back(Vec3::Zero()), count.push_back(0);
      summed[j] += moves[k], ++count[j];
    }
    for (std::size_t j = 0; j < kept.size(); ++j) summed[j] /= count[j];
    field = RbfDisplacement(kept, summed, options);
  }
  return field;
}

}  // namespace

void ExactAlignmentOptions::validate() const {
  rbf.validate();
  if (!(localStep > 0 && localStep < 1)) throw InputError("exact alignment option out of range: localStep must be in (0, 1)");
  if (!(localReach > 0 && localReach <= 1)) throw InputError("exact alignment option out of range: localReach must be in (0, 1]");
  if (maxSteps < 1) throw InputError("exact alignment option out of range: maxSteps must be >= 1");
  if (!(mergeCentres > 0)) throw InputError("exact alignment option out of range: mergeCentres must be > 0");
  if (!(fattenBelow >= 0)) throw InputError("exact alignment option out of range: fattenBelow must be >= 0");
  if (!(refineArc >= 0)) throw InputError("exact alignment option out of range: refineArc must be >= 0");
  if (maxRefinements < 0) throw InputError("exact alignment option out of range: maxRefinements must be >= 0");
  if (untangleSteps < 1) throw InputError("exact alignment option out of range: untangleSteps must be >= 1");
  winslow.validate();
  if (relax.maxSweeps < 0) throw InputError("exact alignment option out of range: relaxation sweeps must be >= 0");
}

ExactAlignmentStats alignExactly(SegmentSphere& sphere, std::span<const int> boundary, std::span<const Vec3> targets,
                                 const std::string& what, const ExactAlignmentOptions& options,
                                 const BoundaryPath& boundaryPath, std::vector<int>* vertexSegment) {
  options.validate();
  int V = static_cast<int>(sphere.sphere.size());
  if (boundary.size() != targets.size() || boundary.empty())
    throw InputError(what + ": exact alignment needs one target per boundary vertex");
  if (!isBijective(sphere)) throw InvariantError(what + ": not bijective before the exact alignment");
  std::vector<uint8_t> isBoundary(V, 0);
  bool near = true;
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    const int v = boundary[k];
    if (v < 0 || v >= V || isBoundary[v]) throw InputError(what + ": a boundary vertex is out of range or repeated");
    if (!(targets[k].norm() > 0.5) || targets[k].dot(sphere.sphere[v]) <= -1 + 1e-12)
      throw InputError(what + ": a boundary target is not a unit vector or is antipodal to its vertex");
    isBoundary[v] = 1;
    // The field in one step needs every target within a quarter turn (tangentStepTo is gnomonic).
    near = near && sphere.sphere[v].dot(targets[k]) > 0.1;
  }
  ExactAlignmentStats stats;
  if (options.untangle) {
    // Every triangle gets a free corner: the untangling cannot unfold one whose corners are all
    // on the boundary (an ear of a loop, a fan, an edge between two loops).
    stats.refined += splitEdgesBetween(sphere, isBoundary, vertexSegment);
    V = static_cast<int>(sphere.sphere.size());
    isBoundary.resize(V, 0);
  }
  const std::size_t B = boundary.size();
  std::vector<Vec3> start = sphere.sphere;
  std::vector<Vec3> end(V);
  for (std::size_t k = 0; k < B; ++k) end[boundary[k]] = targets[k];
  std::vector<int> indexOf(V, -1);
  for (std::size_t k = 0; k < B; ++k) indexOf[boundary[k]] = static_cast<int>(k);
  auto path = [&](int v, double s) {  // boundary vertices only
    if (s >= 1) return end[v];
    return boundaryPath ? boundaryPath(static_cast<std::size_t>(indexOf[v]), s) : slerp(start[v], end[v], s);
  };
  // One step of the field: the boundary from where it is in `from` to `to` (a point per boundary
  // vertex), every other vertex by the RBF field of those moves (which, unfitted when two
  // boundary vertices meet, leaves them where they are). `out` may be `from`.
  auto fieldStep = [&](const std::vector<Vec3>& from, const std::vector<Vec3>& to, std::vector<Vec3>& out) {
    std::vector<Vec3> centres(B), moves(B);
    for (std::size_t k = 0; k < B; ++k) {
      centres[k] = from[boundary[k]];
      moves[k] = tangentStepTo(centres[k], to[k]);
    }
    RbfDisplacement field = boundaryField(centres, moves, options.mergeCentres, options.rbf);
    out.resize(V);
    for (int v = 0; v < V; ++v)
      if (!isBoundary[v]) out[v] = field.displace(from[v]);
    for (std::size_t k = 0; k < B; ++k) out[boundary[k]] = to[k];
    return field;
  };
  auto spanOf = [&](const std::vector<Vec3>& to) {
    double m = 0;
    for (int v = 0; v < V; ++v)
      if (!isBoundary[v]) m = std::max(m, arcLength(start[v], to[v]));
    return m;
  };
  if (near) {
    const RbfDisplacement field = fieldStep(start, std::vector<Vec3>(targets.begin(), targets.end()), end);
    if (!field.fitted()) throw InvariantError(what + ": the RBF system of the exact alignment is singular");
    stats.rbfResidual = field.residual();
    stats.rbfMaxDisplacement = spanOf(end);
    sphere.sphere = end;
    if (isBijective(sphere)) return stats;
  }
  if (options.untangle) {
    // Fold prevention, first: the field's map with its folds removed by Winslow untangling, the
    // boundary held at its targets (winslow_untangle.h).
    auto untangled = [&] {
      for (int round = 0;; ++round) {
        const WinslowUntangleResult r = untangleWinslow(sphere, start, isBoundary, options.winslow);
        stats.untangleIterations += r.iterations;
        if (r.bijective) return true;
        // Where a few triangles stay folded next to the boundary, their free corners may have no
        // room (a vertex fanned to a stretch of loop that is not convex from its side): split
        // those triangles' edges to the boundary, here and in the rest shape, and try again.
        // (Many folds are not a lack of room; splitting them only makes more.)
        if (round == options.maxRefinements || r.invertedAfter > options.refineFolded * sphere.triangles.size()) return false;
        std::set<std::pair<int, int>> folded;
        for (const auto& t : sphere.triangles)
          if (orientSphere(sphere.sphere[t[0]], sphere.sphere[t[1]], sphere.sphere[t[2]]) <= 0)
            for (int k = 0; k < 3; ++k)
              if (isBoundary[t[k]] != isBoundary[t[(k + 1) % 3]]) folded.insert(std::minmax(t[k], t[(k + 1) % 3]));
        const std::vector<std::pair<int, int>> split = splitEdges(sphere, folded, vertexSegment);
        if (split.empty()) return false;
        for (const auto& [u, v] : split) start.push_back(slerp(start[u], start[v], 0.5));
        stats.refined += static_cast<int>(split.size());
        V = static_cast<int>(sphere.sphere.size());
        isBoundary.resize(V, 0);
        end.resize(V);
      }
    };
    // The boundary along its paths in `steps` steps from the start, the free vertices by each
    // step's field, composed. False when a step has no field (boundary vertices meet on their
    // paths).
    auto followPaths = [&](int steps) {
      sphere.sphere = start;
      std::vector<Vec3> to(B), next;
      for (int i = 1; i <= steps; ++i) {
        for (std::size_t k = 0; k < B; ++k) to[k] = path(boundary[k], double(i) / steps);
        if (!fieldStep(sphere.sphere, to, next).fitted()) return false;
        sphere.sphere = next;
      }
      stats.rbfMaxDisplacement = spanOf(sphere.sphere);
      stats.steps = steps;
      return true;
    };
    // The field in one step (near targets) or composed along the paths. (Untangling after each
    // of 16 steps along the paths as well was measured on the test pairs' failing spheres: it
    // got none of them through, at minutes each.)
    bool done = near || followPaths(options.untangleSteps);
    stats.foldedByField = countInverted(sphere);
    done = done && untangled();
    if (done) {
      relaxDistortion(sphere, ProgressiveMesh(V, sphere.triangles), options.relax, isBoundary);
      stats.inverted = countInverted(sphere);
      if (!isBijective(sphere)) throw InvariantError(what + ": not bijective after the exact alignment");
      return stats;
    }
    sphere.sphere = start;  // the flow below, from the start
  }

  // Fold prevention: the boundary along the same paths in steps, the free vertices by the field of
  // each step, relaxed after it.
  ProgressiveMesh mesh(V, sphere.triangles);
  std::vector<std::vector<int>> around(V);
  for (std::size_t t = 0; t < sphere.triangles.size(); ++t)
    for (int v : sphere.triangles[t]) around[v].push_back(static_cast<int>(t));
  // The boundary is held in every relaxation below: it moves only along its paths.
  // Room first: the free vertices relaxed with the boundary where it is (a sliver left by the
  // embedding inverts under any move of its corners).
  sphere.sphere = start;
  DistortionRelaxOptions prepare = options.relax;
  prepare.maxSweeps = std::max(prepare.maxSweeps, 50);
  relaxDistortion(sphere, mesh, prepare, isBoundary);
  // A free vertex left flat on an edge between two boundary vertices (as a merge's replay left
  // them on the built-in quadruped's Spine1 sphere before merged spheres were relaxed as a whole)
  // blocks every boundary vertex of that triangle: the relaxation does not lift it, its kernel's
  // centre does.
  fattenNeedles(sphere, isBoundary, options.fattenBelow);
  const std::vector<Vec3> relaxed = sphere.sphere;
  // Each boundary vertex's share of its path so far: the field moves them together; where it
  // cannot, they advance one by one, each as far as its own ring stays counter-clockwise (a move
  // inside a vertex's kernel keeps a bijective embedding bijective), and the relaxation makes room.
  indexOf.resize(V, -1);  // the vertices the untangling's refinement added are free
  std::vector<double> at(B, 0.0);
  auto least = [&] { return *std::min_element(at.begin(), at.end()); };
  auto ringKept = [&](int v) {
    for (int t : around[v])
      if (!counterClockwise(sphere, sphere.triangles[t])) return false;
    return true;
  };
  std::vector<Vec3> current = relaxed, trial(V);
  auto giveUp = [&](const std::string& why) {
    sphere.sphere = current;
    throw InvariantError(what + ": the exact alignment cannot move the boundary to its targets without folding " + why +
                         " (stuck at " + std::to_string(least()) + " of the way)");
  };
  // Where the flow is stuck, the rest of the way at once: the boundary at its targets, the free
  // vertices by the field from the last bijective state, their folds untangled against that
  // state's shapes. (Deer↔husky piece-wise: B's root stuck at 0.83 of the way with every
  // boundary vertex blocked by a sliver of its ring; at once, 508 folds, untangled.)
  auto finish = [&] {
    if (!options.untangle) return false;
    std::vector<Vec3> to(B);
    for (std::size_t k = 0; k < B; ++k) to[k] = path(boundary[k], 1.0);
    fieldStep(current, to, trial);
    sphere.sphere = trial;
    const WinslowUntangleResult r = untangleWinslow(sphere, current, isBoundary, options.winslow);
    stats.untangleIterations += r.iterations;
    if (!r.bijective) {
      sphere.sphere = current;
      return false;
    }
    std::fill(at.begin(), at.end(), 1.0);
    relaxDistortion(sphere, mesh, options.relax, isBoundary);
    current = sphere.sphere;
    ++stats.steps;
    return true;
  };
  double step = 0.5;
  int refinements = 0;
  stats.steps = 0;
  for (int attempts = 0; least() < 1; ++attempts) {
    if (attempts == options.maxSteps) {
      if (finish()) break;
      giveUp("within " + std::to_string(options.maxSteps) + " steps");
    }
    const double done = least();
    if (step >= options.localStep) {
      // The field of this step's boundary moves, from where the boundary is now (a flow: each
      // step's map is close to the identity, so the free vertices follow their boundary).
      const double next = std::min(1.0, done + step);
      std::vector<Vec3> to(B);
      for (std::size_t k = 0; k < B; ++k) to[k] = path(boundary[k], std::max(at[k], next));
      fieldStep(current, to, trial);
      sphere.sphere = trial;
      if (isBijective(sphere) || untangle(sphere, isBoundary)) {
        for (double& s : at) s = std::max(s, next);
        relaxDistortion(sphere, mesh, options.relax, isBoundary);
        current = sphere.sphere;
        step = std::min(1.0, 2 * step);
        ++stats.steps;
      } else {
        sphere.sphere = current;
        step /= 2;
      }
      continue;
    }
    // One by one, up to localReach further along.
    const double next = std::min(1.0, done + options.localReach);
    bool moved = false;
    for (std::size_t k = 0; k < B; ++k) {
      const int v = boundary[k];
      if (at[k] >= next) continue;
      double s = next;
      for (int tries = 0; tries < 6; ++tries, s = 0.5 * (s + at[k])) {
        sphere.sphere[v] = path(v, s);
        if (ringKept(v)) {
          at[k] = s;
          moved = true;
          break;
        }
        sphere.sphere[v] = current[v];
      }
    }
    if (!moved) {
      // Edges that the flow stretched (between two loops, or from a loop to a far vertex) do not
      // bend: split them and go on (new vertices are free), as edge_refinement.h does before.
      const int split = options.refineArc > 0 && refinements < options.maxRefinements
                            ? refineLongEdges(sphere, options.refineArc, vertexSegment)
                            : 0;
      if (split > 0) {
        ++refinements;
        stats.refined += split;
        const int grown = static_cast<int>(sphere.sphere.size());
        isBoundary.resize(grown, 0);
        indexOf.resize(grown, -1);
        for (int v = V; v < grown; ++v) start.push_back(sphere.sphere[v]);
        end.resize(grown);
        V = grown;
        mesh = ProgressiveMesh(V, sphere.triangles);
        around.assign(V, {});
        for (std::size_t t = 0; t < sphere.triangles.size(); ++t)
          for (int v : sphere.triangles[t]) around[v].push_back(static_cast<int>(t));
        relaxDistortion(sphere, mesh, options.relax, isBoundary);
        current = sphere.sphere;
        trial.resize(V);
        continue;
      }
      if (finish()) break;
      giveUp("(no boundary vertex can move on its own)");
    }
    relaxDistortion(sphere, mesh, options.relax, isBoundary);
    current = sphere.sphere;
    ++stats.steps;
    step = 2 * options.localStep;  // the field again
  }
  for (std::size_t k = 0; k < boundary.size(); ++k) sphere.sphere[boundary[k]] = targets[k];
  if (!near) stats.rbfMaxDisplacement = spanOf(sphere.sphere);
  stats.inverted = countInverted(sphere);
  if (!isBijective(sphere)) throw InvariantError(what + ": not bijective after the exact alignment");
  return stats;
}

}  // namespace sm
