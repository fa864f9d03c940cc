#include "align/tip_alignment.h"

#include <algorithm>
#include <numbers>
#include <utility>

#include "align/loop_correspondence.h"
#include "common/error.h"
#include "mesh/morph_distortion.h"
#include "sphere/spherical_geometry.h"

namespace sm {

namespace {

Vec3 loopCentre(const SegmentSphere& sphere) {
  Vec3 centre = Vec3::Zero();
  for (int v : sphere.parentLoop) centre += sphere.position[v];
  return centre / double(sphere.parentLoop.size());
}

// Finds the triangle of `s` containing the unit vector d (brute force behind a bounding cap per
// triangle) and returns the bind position there; false if none does (rounding at an edge).
class SphereLocator {
 public:
  explicit SphereLocator(const SegmentSphere& s) : s_(s) {
    for (const auto& [i, j, k] : s.triangles) {
      const Vec3 c = (s.sphere[i] + s.sphere[j] + s.sphere[k]).normalized();
      centre_.push_back(c);
      reach_.push_back(std::min({c.dot(s.sphere[i]), c.dot(s.sphere[j]), c.dot(s.sphere[k])}) - 1e-12);
    }
  }
  bool positionAt(const Vec3& d, Vec3& out) const {
    for (std::size_t t = 0; t < s_.triangles.size(); ++t) {
      if (d.dot(centre_[t]) < reach_[t]) continue;
      const auto& [i, j, k] = s_.triangles[t];
      const Vec3 &a = s_.sphere[i], &b = s_.sphere[j], &c = s_.sphere[k];
      const double w0 = d.dot(b.cross(c)), w1 = d.dot(c.cross(a)), w2 = d.dot(a.cross(b));
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      const double sum = w0 + w1 + w2;
      if (!(sum > 0)) continue;
      out = (w0 * s_.position[i] + w1 * s_.position[j] + w2 * s_.position[k]) / sum;
      return true;
    }
    return false;
  }

 private:
  const SegmentSphere& s_;
  std::vector<Vec3> centre_;
  std::vector<double> reach_;
};

// The leaf's morph as the spheres make it, sampled at each side's own triangles: each corner's
// place on the other side (B placed in A's frame), the blended ε of Eq. 7.3 at u = ½ summed and
// the triangles that fold in the morph counted.
struct LeafMorph {
  int folds = 0;
  double sizeShape = 0;
};
LeafMorph leafMorph(const SegmentSphere& a, const SegmentSphere& b, const Similarity& placement) {
  LeafMorph out;
  const SphereLocator onA(a), onB(b);
  for (int side = 0; side < 2; ++side) {
    const SegmentSphere& from = side == 0 ? a : b;
    const SphereLocator& other = side == 0 ? onB : onA;
    for (std::size_t t = 0; t < from.triangles.size(); ++t) {
      if (from.triangleRole[t] != SegmentSphere::TriangleRole::Own) continue;
      Vec3 pa[3], pb[3];
      bool found = true;
      for (int c = 0; c < 3 && found; ++c) {
        const int v = from.triangles[t][c];
        Vec3 there;
        if (!(found = other.positionAt(from.sphere[v], there))) break;
        (side == 0 ? pa : pb)[c] = from.position[v];
        (side == 0 ? pb : pa)[c] = there;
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
  for (int side = 0; side < 2; ++side) {
    SegmentSphere& s = trial[side];
    std::vector<int> held = s.parentLoop;
    std::vector<Vec3> to;
    for (int v : held) to.push_back(s.sphere[v]);
    held.push_back(tip[side]);
    to.push_back(target);
    try {
      alignExactly(s, held, to, what + (side == 0 ? " (A's tip)" : " (B's tip)"), exact, {}, &segment[side]);
    } catch (const InvariantError&) {
      return stats;
    }
  }
  const LeafMorph before = leafMorph(a, b, placement), after = leafMorph(trial[0], trial[1], placement);
  stats.foldsBefore = before.folds, stats.foldsAfter = after.folds;
  stats.sizeShapeBefore = before.sizeShape, stats.sizeShapeAfter = after.sizeShape;
  const bool better = after.folds < before.folds || after.sizeShape < (1 - options.minGain) * before.sizeShape;
  if (!better || after.folds > before.folds || after.sizeShape > before.sizeShape) return stats;
  a = std::move(trial[0]), b = std::move(trial[1]);
  segmentA = std::move(segment[0]), segmentB = std::move(segment[1]);
  stats.aligned = true;
  return stats;
}

}  // namespace sm
