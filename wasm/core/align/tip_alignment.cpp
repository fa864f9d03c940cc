#include "align/tip_alignment.h"

#include <algorithm>
#include <numbers>
#include <utility>

#include "align/loop_correspondence.h"
#include "common/error.h"
#include "mesh/morph_distortion.h"
#include "sphere/sphere_locator.h"
#include "sphere/spherical_geometry.h"

namespace sm {

namespace {

Vec3 loopCentre(const SegmentSphere& sphere) {
  Vec3 centre = Vec3::Zero();
  for (int v : sphere.parentLoop) centre += sphere.position[v];
  return centre / double(sphere.parentLoop.size());
}

// The morph of one pair's spheres as they stand, sampled at each side's own triangles: each
// corner's place on the other side (B placed in A's frame), the blended ε of Eq. 7.3 at u = ½
// summed and the triangles that fold in the morph counted.
struct PairMorph {
  int folds = 0;
  double sizeShape = 0;
};
PairMorph pairMorph(const SegmentSphere& a, const SegmentSphere& b, const Similarity& placement) {
  PairMorph out;
  const char* what = "tip alignment: a sphere of the pair";
  const SphereLocator onA(a, what), onB(b, what);
  for (int side = 0; side < 2; ++side) {
    const SegmentSphere& from = side == 0 ? a : b;
    const SphereLocator& other = side == 0 ? onB : onA;
    int hint = -1;
    for (std::size_t t = 0; t < from.triangles.size(); ++t) {
      if (from.triangleRole[t] != SegmentSphere::TriangleRole::Own) continue;
      Vec3 pa[3], pb[3];
      bool found = true;
      for (int c = 0; c < 3 && found; ++c) {
        const int v = from.triangles[t][c];
        const int f = other.locate(from.sphere[v], hint);
        if (!(found = f >= 0)) break;
        hint = f;
        (side == 0 ? pa : pb)[c] = from.position[v];
        (side == 0 ? pb : pa)[c] = other.point(f, from.sphere[v]);
      }
      if (!found) continue;
      for (Vec3& p : pb) p = placement.apply(p);
      Vec3 mid[3];
      for (int c = 0; c < 3; ++c) mid[c] = 0.5 * (pa[c] + pb[c]);
      out.sizeShape += 0.5 * sizeShapeDistortion(pa[0], pa[1], pa[2], mid[0], mid[1], mid[2]) +
                       0.5 * sizeShapeDistortion(pb[0], pb[1], pb[2], mid[0], mid[1], mid[2]);
      out.folds += foldsInMorph(pa[0], pa[1], pa[2], pb[0], pb[1], pb[2]);
    }
  }
  return out;
}

// Whether the sampled morph `after` is the better one (see tip_alignment.h).
bool better(const PairMorph& before, const PairMorph& after, double minGain) {
  const bool gain = after.folds < before.folds || after.sizeShape < (1 - minGain) * before.sizeShape;
  return gain && after.folds <= before.folds && after.sizeShape <= before.sizeShape;
}

// Moves vertex `tip` of the leaf sphere `s` to `to` by the exact alignment, its parent loop held;
// the edges that split, or −1 if that cannot be done without a fold.
int moveTip(SegmentSphere& s, std::vector<int>& segment, int tip, const Vec3& to, const std::string& what,
            const ExactAlignmentOptions& exact) {
  std::vector<int> held = s.parentLoop;
  std::vector<Vec3> target;
  for (int v : held) target.push_back(s.sphere[v]);
  held.push_back(tip);
  target.push_back(to);
  try {
    return alignExactly(s, held, target, what, exact, {}, &segment).refined;
  } catch (const InvariantError&) {
    return -1;
  }
}

}  // namespace

void TipAlignmentOptions::validate() const {
  if (!(minArc >= 0)) throw InputError("tip alignment option out of range: minArc must be >= 0");
  if (!(minGain >= 0 && minGain < 1)) throw InputError("tip alignment option out of range: minGain must be in [0, 1)");
  if (!(maxTurn >= 0 && maxTurn <= std::numbers::pi))
    throw InputError("tip alignment option out of range: maxTurn must be in [0, π]");
}

int leafTip(const SegmentSphere& sphere) {
  if (sphere.parentLoop.empty()) return -1;
  const Vec3 centre = loopCentre(sphere);
  std::vector<uint8_t> onLoop(sphere.sphere.size(), 0);
  for (int v : sphere.parentLoop) onLoop[v] = 1;
  int tip = -1;
  double farthest = -1;
  for (std::size_t v = 0; v < sphere.vertexRole.size(); ++v) {
    if (sphere.vertexRole[v] != SegmentSphere::VertexRole::Own || onLoop[v]) continue;
    const double d = (sphere.position[v] - centre).squaredNorm();
    if (d > farthest) farthest = d, tip = static_cast<int>(v);
  }
  return tip;
}

TipAlignmentStats alignTips(SegmentSphere& a, std::vector<int>& segmentA, SegmentSphere& b, std::vector<int>& segmentB,
                            const Similarity& placement, const std::string& what, const ExactAlignmentOptions& exact,
                            const TipAlignmentOptions& options) {
  options.validate();
  TipAlignmentStats stats;
  const int tip[2] = {leafTip(a), leafTip(b)};
  if (tip[0] < 0 || tip[1] < 0) return stats;
  stats.arcBefore = arcLength(a.sphere[tip[0]], b.sphere[tip[1]]);
  stats.turn = arcLength((a.position[tip[0]] - loopCentre(a)).normalized(),
                         (placement.rotation * (b.position[tip[1]] - loopCentre(b))).normalized());
  if (!(stats.arcBefore >= options.minArc) || !(stats.turn <= options.maxTurn)) return stats;
  const Vec3 target = slerp(a.sphere[tip[0]], b.sphere[tip[1]], 0.5);
  SegmentSphere trial[2] = {a, b};
  std::vector<int> segment[2] = {segmentA, segmentB};
  int refined[2];
  for (int side = 0; side < 2; ++side)
    if ((refined[side] = moveTip(trial[side], segment[side], tip[side], target,
                                 what + (side == 0 ? " (A's tip)" : " (B's tip)"), exact)) < 0)
      return stats;
  const PairMorph before = pairMorph(a, b, placement), after = pairMorph(trial[0], trial[1], placement);
  stats.foldsBefore = before.folds, stats.foldsAfter = after.folds;
  stats.sizeShapeBefore = before.sizeShape, stats.sizeShapeAfter = after.sizeShape;
  if (!better(before, after, options.minGain)) return stats;
  a = std::move(trial[0]), b = std::move(trial[1]);
  segmentA = std::move(segment[0]), segmentB = std::move(segment[1]);
  stats.aligned = true;
  stats.refinedA = refined[0], stats.refinedB = refined[1];
  return stats;
}

}  // namespace sm
