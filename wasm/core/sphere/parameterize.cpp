#include "sphere/parameterize.h"

#include <algorithm>

#include "common/error.h"
#include "common/stopwatch.h"
#include "segment/segment.h"
#include "sphere/base_shape.h"
#include "sphere/segment_sphere_mesh.h"
#include "sphere/sphere_check.h"
#include "sphere/sphere_metrics.h"
#include "sphere/split_chords.h"

namespace sm {

void SphereParamOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("sphere parameterization option out of range: ") + what);
  };
  require(decimate.curvatureFloor > 0, "curvature floor must be > 0");
  require(embed.kernel.sampleDivisions >= 2 && embed.kernel.sampleDivisions <= 64, "sample divisions in [2, 64]");
  require(embed.kernel.refineSteps >= 0 && embed.kernel.refineSteps <= 30, "refine steps in [0, 30]");
  require(embed.kernel.theta1 >= 0 && embed.kernel.theta2 >= 0, "θ1, θ2 >= 0");
  require(embed.optimizeRatio > 1, "optimize ratio > 1");
  require(embed.optimizeStart >= 4, "optimize start >= 4");
  require(embed.finalSweeps >= 0 && embed.amse.maxSweeps >= 0, "sweeps >= 0");
  require(embed.amse.minOffset >= 0 && embed.amse.threshold >= 0, "AMSE thresholds >= 0");
  const DistortionRelaxOptions& r = embed.relax;
  require(r.maxSweeps >= 0 && embed.finalRelaxSweeps >= 0 && r.stepsPerVertex >= 1, "relaxation sweeps >= 0, steps >= 1");
  require(r.areaWeight >= 0 && r.tolerance >= 0 && r.settled >= 0 && r.margin >= 0, "relaxation weights >= 0");
  require(r.areaFloor >= 0 && r.areaFloor < 1, "relaxation area floor in [0, 1)");
  require(r.overRelaxation >= 1 && r.overRelaxation < 2, "over-relaxation in [1, 2)");
  untwist.validate();
}

namespace {

// Decimate, project, embed, check, measure one sphere.
void parameterizeSphere(SegmentSphere& sphere, const Skeleton& skeleton, const SphereParamOptions& options,
                        const std::function<void(double)>& progress) {
  const Stopwatch watch;
  SpherePhaseSeconds& phases = sphere.figures.phases;
  ProgressiveMesh mesh(static_cast<int>(sphere.vertexSource.size()), sphere.triangles);
  if (options.embed.checkEveryStep) {
    const auto problems = mesh.validate();
    if (!problems.empty()) throw InvariantError(std::string("sphere mesh invalid: ") + problems.front());
  }
  {
    ScopedSeconds timed(phases.decimate);
    decimateToBaseShape(sphere, mesh, options.decimate);
  }
  if (progress) progress(0.3);
  {
    ScopedSeconds timed(phases.project);
    projectBaseShape(sphere, mesh, skeleton);
  }
  embedProgressively(sphere, mesh, options.embed, [&](double f) {
    if (progress) progress(0.3 + 0.7 * f);
  });
  SM_ASSERT(mesh.triangles() == sphere.triangles, "embedding restores the full mesh");
  {
    ScopedSeconds timed(phases.untwist);
    const ShieldUntwistStats untwisted = untwistShields(sphere, options.untwist);
    sphere.figures.shieldTwistBefore = untwisted.before;
    sphere.figures.shieldTwistAfter = untwisted.after;
    if (untwisted.rounds > 0) {
      DistortionRelaxOptions relax = options.embed.relax;
      if (relax.maxSweeps > 0) relax.maxSweeps = options.embed.finalRelaxSweeps;
      relaxDistortion(sphere, mesh, relax);
    }
  }
  {
    ScopedSeconds timed(phases.check);
    requireBijective(sphere, nullptr, "at the end");
  }
  sphere.representativeSource = sphere.representative >= 0 ? sphere.vertexSource[sphere.representative] : -1;
  sphere.figures.seconds = watch.seconds();
  measureSphere(sphere);
}

void finish(SphereParameterization& p, const Stopwatch& watch) {
  p.totals = totalFigures(p.spheres);
  p.seconds = watch.seconds();
  p.trianglesPerSecond = p.seconds > 0 ? p.totals.ownTriangles / p.seconds : 0;
}

}  // namespace

SphereParameterization parameterizeHierarchical(const Character& character, const Segmentation& input,
                                                const SphereParamOptions& options, const ProgressFn& progress) {
  options.validate();
  const Stopwatch watch;
  Segmentation seg = input;
  SphereParameterization p;
  p.mode = SphereParameterization::Mode::Hierarchical;
  p.chordsSplit = splitChords(seg);
  // Leaf to root: children before parents (post-order of the segment tree).
  const int S = static_cast<int>(seg.segments.size());
  std::vector<int> order, stack{0};
  while (!stack.empty()) {
    const int s = stack.back();
    stack.pop_back();
    order.push_back(s);
    for (int c : seg.segments[s].children) stack.push_back(c);
  }
  SM_ASSERT(static_cast<int>(order.size()) == S, "segment tree reaches every segment");
  std::reverse(order.begin(), order.end());
  p.spheres.resize(S);
  std::vector<int> representative(S, -1);
  const double totalTriangles = seg.mesh.triangleCount();
  double done = 0;
  for (int s : order) {
    SegmentSphere sphere = buildSegmentSphereMesh(seg, s, representative);
    const std::string stage = "sphere " + character.skeleton.jointName(sphere.joint);
    const double share = seg.segments[s].triangles / totalTriangles;
    parameterizeSphere(sphere, character.skeleton, options, [&](double f) { report(progress, stage, done + share * f); });
    done += share;
    report(progress, stage, done);
    representative[s] = sphere.representativeSource;
    p.spheres[s] = std::move(sphere);
  }
  p.mesh = std::move(seg.mesh);
  p.skin = std::move(seg.skin);
  p.triangleSegment = std::move(seg.triangleSegment);
  finish(p, watch);
  return p;
}

SphereParameterization parameterizeSingleSphere(const Character& character, const SphereParamOptions& options,
                                                const ProgressFn& progress) {
  options.validate();
  requireSegmentableSurface(character);
  const Stopwatch watch;
  SphereParameterization p;
  p.mode = SphereParameterization::Mode::SingleSphere;
  p.mesh = character.mesh;
  p.skin = character.skin;
  p.triangleSegment.assign(p.mesh.triangleCount(), 0);
  SegmentSphere sphere = buildWholeSphereMesh(p.mesh, character.skeleton.mainRoot());
  parameterizeSphere(sphere, character.skeleton, options, [&](double f) { report(progress, "sphere (single)", f); });
  p.spheres.push_back(std::move(sphere));
  finish(p, watch);
  return p;
}

}  // namespace sm
