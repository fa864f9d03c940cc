#include "align/hierarchical_alignment.h"

#include <algorithm>
#include <exception>
#include <cmath>
#include <string>
#include <map>
#include <span>
#include <unordered_map>

#include <Eigen/Geometry>

#include "align/boundary_gap.h"
#include "align/edge_refinement.h"
#include "align/loop_correspondence.h"
#include "align/loop_separation.h"
#include "align/piecewise_roll.h"
#include "common/error.h"
#include "common/stopwatch.h"
#include "sphere/sphere_check.h"
#include "sphere/sphere_metrics.h"
#include "sphere/spherical_geometry.h"

namespace sm {
namespace {

using Shield = SegmentSphere::Shield;

std::string sideName(int side) { return side == 0 ? "A" : "B"; }

AlignedSphere& sideOf(AlignedPair& p, int side) { return side == 0 ? p.a : p.b; }

// The axis of a non-root sphere's parent-loop circle (the inscribed cone's axis, towards the
// apex): Newell's normal of the loop, oriented away from the loop's centroid.
Vec3 boneAxis(const SegmentSphere& s) {
  Vec3 n = Vec3::Zero(), centroid = Vec3::Zero();
  const std::size_t L = s.parentLoop.size();
  for (std::size_t k = 0; k < L; ++k) {
    const Vec3& p = s.sphere[s.parentLoop[k]];
    n += p.cross(s.sphere[s.parentLoop[(k + 1) % L]]);
    centroid += p;
  }
  if (!(n.norm() > 1e-12)) throw InvariantError("alignment: a parent loop spans no plane");
  n.normalize();
  return n.dot(centroid) > 0 ? Vec3(-n) : n;
}

// Per vertex of child's parent loop (in order), the same vertex on the parent's shield loop.
std::vector<int> loopOnParent(const SegmentSphere& child, const SegmentSphere& parent, const Shield& shield) {
  std::unordered_map<int, int> bySource;
  for (int l : shield.loop) bySource.emplace(parent.vertexSource[l], l);
  std::vector<int> out;
  for (int v : child.parentLoop) {
    const auto it = bySource.find(child.vertexSource[v]);
    if (it == bySource.end()) throw InvariantError("alignment: a parent-loop vertex is not on the parent's shield loop");
    out.push_back(it->second);
  }
  return out;
}

std::vector<Vec3> positions(const std::vector<Vec3>& sphere, const std::vector<int>& vertices, const Mat3& r) {
  std::vector<Vec3> out;
  out.reserve(vertices.size());
  for (int v : vertices) out.push_back(r * sphere[v]);
  return out;
}

// Parent before child.
std::vector<int> topDown(const MajorPairs& major, std::vector<std::vector<int>>& children) {
  const int P = static_cast<int>(major.pairs.size());
  children.assign(P, {});
  for (int p = 0; p < P; ++p)
    if (major.pairs[p].parent >= 0) children[major.pairs[p].parent].push_back(p);
  std::vector<int> order{major.root};
  for (std::size_t k = 0; k < order.size(); ++k)
    for (int c : children[order[k]]) order.push_back(c);
  if (static_cast<int>(order.size()) != P) throw InputError("alignment: the major pairs do not form one tree");
  return order;
}

// The targets of one boundary's common vertices on one sphere, between its two sides (Eq. 6.3's
// targets, reached half way as §6.2.2 says: weight w = ½ of the way from A's side to B's), as a
// family in w: w = 0 is A's loop, w = 1 B's.
//  - Child sphere: both loops lie on the bone axis's circle and nearly coincide, so a common
//    vertex goes to the point at w between its own two positions — except with a child twist
//    (AlignOptions::childTwist), where B's loop is matched to A's turned about the axis: then the
//    blend is polar about the cap, along the circle.
//  - Parent sphere: the two loops can be apart and turned against each other about their
//    shields, and per-vertex points between them then cut across the loop, so that the target
//    loop crosses itself (measured on horse↔deer's root). There the blend is polar about the
//    shields' representative copies: each loop is star-shaped about its copy (the shield's fan is
//    bijective), so in polar coordinates (arc r, angle θ) about it both loops have θ increasing.
//    The target of a common vertex is at r and θ mixed by w (θ unwrapped along the loop, B's frame
//    parallel transported from A's copy), about the copy's point at w: again star-shaped, θ
//    increasing, so a simple loop for every w.
class HalfwayLoop {
 public:
  /// Per-vertex blend.
  HalfwayLoop(std::vector<Vec3> a, std::vector<Vec3> b) : a_(std::move(a)), b_(std::move(b)) {}
  /// Polar blend about centreA (inside loop a, which is star-shaped about it) and centreB.
  HalfwayLoop(std::vector<Vec3> a, std::vector<Vec3> b, const Vec3& centreA, const Vec3& centreB)
      : a_(std::move(a)), b_(std::move(b)), polar_(true), centreA_(centreA), centreB_(centreB) {
    uA_ = centreA_.unitOrthogonal();
    vA_ = centreA_.cross(uA_);
    const Mat3 toB = Eigen::Quaterniond::FromTwoVectors(centreA_, centreB_).toRotationMatrix();
    uB_ = toB * uA_;
    vB_ = toB * vA_;
    const std::size_t n = a_.size();
    thetaA_.resize(n);
    delta_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double ta = angle(a_[k], centreA_, uA_, vA_), tb = angle(b_[k], centreB_, uB_, vB_);
      thetaA_[k] = k == 0 ? ta : thetaA_[k - 1] + wrapSigned(ta - thetaA_[k - 1]);
      delta_[k] = k == 0 ? wrapSigned(tb - ta) : delta_[k - 1] + wrapSigned(tb - ta - delta_[k - 1]);
    }
  }
  /// The target at weight w of the point at fraction f ∈ [0, 1) from common vertex k towards k + 1;
  /// k = −1: the centre of the polar blend (the shield's representative copy goes there, so that
  /// the shield's fan stays counter-clockwise for every w). A polar blend's radii are scaled by
  /// `shrink` (in (0, 1]): the loop stays star-shaped about the centre, inside the blended one.
  Vec3 target(int k, double f, double w, double shrink = 1) const {
    if (k < 0) return slerp(centreA_, centreB_, w);
    const std::size_t next = (k + 1) % a_.size();
    const Vec3 pa = slerp(a_[k], a_[next], f), pb = slerp(b_[k], b_[next], f);  // (k >= 0 here)
    if (!polar_) return slerp(pa, pb, w);
    if (shrink == 1 && w == 0) return pa;
    if (shrink == 1 && w == 1) return pb;
    const double ta = thetaA_[k] + wrapSigned(angle(pa, centreA_, uA_, vA_) - thetaA_[k]);
    const double d = delta_[k] + wrapSigned(angle(pb, centreB_, uB_, vB_) - ta - delta_[k]);
    const double phi = ta + w * d;
    const double r = shrink * ((1 - w) * arcLength(centreA_, pa) + w * arcLength(centreB_, pb));
    const Vec3 c = slerp(centreA_, centreB_, w);
    const Mat3 toC = Eigen::Quaterniond::FromTwoVectors(centreA_, c).toRotationMatrix();
    return (std::cos(r) * c + std::sin(r) * (std::cos(phi) * (toC * uA_) + std::sin(phi) * (toC * vA_))).normalized();
  }

 private:
  static double angle(const Vec3& p, const Vec3& c, const Vec3& u, const Vec3& v) {
    const Vec3 t = p - p.dot(c) * c;
    return std::atan2(t.dot(v), t.dot(u));
  }

  std::vector<Vec3> a_, b_;
  bool polar_ = false;
  Vec3 centreA_, centreB_, uA_, vA_, uB_, vB_;
  std::vector<double> thetaA_, delta_;  // per common vertex: A's angle (unwrapped), B's − A's (unwrapped)
};

// Where a sphere's boundary vertices go: each at point (k, f) of one boundary's HalfwayLoop.
struct TargetRef {
  int vertex = -1;
  int loop = -1;  // index into the HalfwayLoops
  int k = 0;      // common vertex; −1: the shield's centre (HalfwayLoop::target)
  double f = 0;
  bool parentLevel = false;  // a child's loop on this sphere: its weight is the sphere's choice
};

// One sphere's target loops as polylines (loop_separation.h): its children's at weight w, its own
// parent loop at ½.
class SphereTargetLoops {
 public:
  SphereTargetLoops(const std::vector<HalfwayLoop>& halfways, std::span<const TargetRef> refs) : halfways_(halfways) {
    std::map<int, int> index;  // halfway loop → loops_
    for (const TargetRef& r : refs) {
      if (r.k < 0) continue;
      const auto [it, fresh] = index.emplace(r.loop, static_cast<int>(loops_.size()));
      if (fresh) loops_.push_back({r.loop, r.parentLevel, {}});
      loops_[it->second].points.push_back({r.k, r.f});
    }
    for (Loop& l : loops_) std::sort(l.points.begin(), l.points.end());
  }

  std::vector<std::vector<Vec3>> polylines(double w) const {
    std::vector<std::vector<Vec3>> out;
    for (const Loop& l : loops_) {
      out.emplace_back();
      for (const auto& [k, f] : l.points) out.back().push_back(halfways_[l.halfway].target(k, f, l.parentLevel ? w : 0.5));
    }
    return out;
  }

  /// Per halfway loop, the share its radii shrink to (HalfwayLoop::target) for the loops at w to
  /// be separate and minGap apart, the children's loops shrinking about their centres
  /// (shrinkToSeparate); empty when they cannot.
  std::vector<double> separatingShrink(double w, double minGap, const LoopShrinkOptions& options) const {
    std::vector<Vec3> centres;
    std::vector<uint8_t> shrinkable;
    for (const Loop& l : loops_) {
      centres.push_back(l.parentLevel ? halfways_[l.halfway].target(-1, 0, w) : Vec3::UnitZ());
      shrinkable.push_back(l.parentLevel);
    }
    const std::vector<double> share = shrinkToSeparate(polylines(w), centres, shrinkable, minGap, options);
    if (share.empty()) return {};
    std::vector<double> out(halfways_.size(), 1.0);
    for (std::size_t i = 0; i < loops_.size(); ++i) out[loops_[i].halfway] = share[i];
    return out;
  }

 private:
  struct Loop {
    int halfway = -1;
    bool parentLevel = false;
    std::vector<std::pair<int, double>> points;  // (common vertex, fraction), in loop order
  };
  const std::vector<HalfwayLoop>& halfways_;
  std::vector<Loop> loops_;
};


}  // namespace

void AlignOptions::validate() const {
  boneAxis.validate();
  rootRotation.validate();
  boundary.validate();
  exact.validate();
  shieldLayout.validate();
  shieldUntwist.validate();
  tips.validate();
  if (!(maxEdgeArc >= 0)) throw InputError("alignment option out of range: maxEdgeArc must be >= 0");
  if (weightTries < 1) throw InputError("alignment option out of range: weightTries must be >= 1");
  if (!(loopShrinkFloor > 0 && loopShrinkFloor <= 1))
    throw InputError("alignment option out of range: loopShrinkFloor must be in (0, 1]");
}

namespace {

// Stage 3 on both sides: the alignment with every pair's `merged` set, nothing aligned yet.
Alignment mergeBoth(const SphereParameterization& pa, const SphereParameterization& pb, const MajorPairs& major,
                    const AlignOptions& options, const ProgressFn& progress) {
  if (pa.mode != SphereParameterization::Mode::Hierarchical || pb.mode != SphereParameterization::Mode::Hierarchical)
    throw InputError("alignment needs hierarchical parameterizations (one sphere per segment), not single spheres");
  const SphereParameterization* param[2] = {&pa, &pb};
  const std::vector<int>* majorOf[2] = {&major.majorOfSegmentA, &major.majorOfSegmentB};
  const int P = static_cast<int>(major.pairs.size());
  if (P == 0 || major.root < 0 || major.root >= P) throw InputError("alignment: no root pair");
  for (int side = 0; side < 2; ++side)
    if (majorOf[side]->size() != param[side]->spheres.size())
      throw InputError("alignment: the major pairs were made for another segmentation of " + sideName(side));

  Alignment out;
  out.piecewise = options.piecewise;
  out.major = major;
  out.pairs.resize(P);
  for (int side = 0; side < 2; ++side) {
    const SphereParameterization& p = *param[side];
    std::vector<uint8_t> isMajor(p.spheres.size(), 0);
    for (const MajorPair& mp : major.pairs) {
      const int s = side == 0 ? mp.segmentA : mp.segmentB;
      if (s < 0 || s >= static_cast<int>(p.spheres.size()))
        throw InputError("alignment: a major pair's segment is out of range on " + sideName(side));
      isMajor[s] = 1;
    }
    report(progress, "merge " + sideName(side), 0);
    std::vector<MergedSphere> merged;
    try {
      merged = mergeSpheres(p, isMajor, options.merge, options.mergedRelax);
    } catch (const InvariantError& e) {
      throw InvariantError("merging " + sideName(side) + "'s spheres: " + e.what());
    }
    for (MergedSphere& m : merged) {
      out.invertedAfterMerge += m.inverted;
      AlignedSphere& s = sideOf(out.pairs[(*majorOf[side])[m.sphere.segment]], side);
      for (int c : m.mergedSegments) s.mergedJoints.push_back(p.spheres[c].joint);
      s.merged = std::move(m);
    }
    report(progress, "merge " + sideName(side), 1);
  }
  return out;
}

// Stage 4 on the merged spheres of `out` (mergeBoth's).
void alignMerged(Alignment& out, const AlignOptions& options, const ProgressFn& progress) {
  const MajorPairs& major = out.major;
  const int P = static_cast<int>(major.pairs.size());
  out.layout = options.layout;
  out.untwisted = options.layout && options.untwist;
  out.childTwist = options.childTwist;
  std::vector<std::vector<int>> children;
  const std::vector<int> order = topDown(major, children);
  auto segmentOf = [&](int pair, int side) { return side == 0 ? major.pairs[pair].segmentA : major.pairs[pair].segmentB; };

  // Each side's shields to their geometric directions, in the side's own sphere frame
  // (shield_layout.h), so that the rigid alignment compares layouts tied to the shapes.
  for (AlignedPair& ap : out.pairs)
    for (int side = 0; side < 2; ++side) {
      AlignedSphere& s = sideOf(ap, side);
      s.aligned = s.merged.sphere;
      s.vertexSegment = s.merged.vertexSegment;
      if (options.layout) {
        s.layoutOwn = layOutShields(s.aligned, shieldDirections(s.aligned), options.shieldLayout);
        if (options.untwist) s.untwist = untwistShields(s.aligned, options.shieldUntwist);
      }
    }
  report(progress, "align", 0.1);

  // Stage 4a: the rigid alignment, parent before child (Alg. 6).
  // Once a pair's rotation is known, B's sphere goes into the pair's frame and both sides' shields
  // of its children half way between their two places (shield_layout.h), before the children's
  // R⊥ are chosen against them: the common loops below then start near each other, and Eq. 6.5's
  // parent terms see the twist of the loops rather than the offset of the shields.
  auto settle = [&](int p) {
    AlignedPair& ap = out.pairs[p];
    for (Vec3& x : ap.b.aligned.sphere) x = (ap.b.rotation * x).normalized();
    if (!options.layout || children[p].empty()) return;
    SegmentSphere* on[2] = {&ap.a.aligned, &ap.b.aligned};
    std::vector<Vec3> goal[2] = {std::vector<Vec3>(on[0]->shields.size()), std::vector<Vec3>(on[1]->shields.size())};
    for (int c : children[p]) {
      const int k[2] = {on[0]->shieldIndex(segmentOf(c, 0)), on[1]->shieldIndex(segmentOf(c, 1))};
      const Vec3 mid = on[0]->sphere[on[0]->shields[k[0]].representative] + on[1]->sphere[on[1]->shields[k[1]].representative];
      for (int side = 0; side < 2; ++side) goal[side][k[side]] = mid.normalized();
    }
    for (int side = 0; side < 2; ++side)
      sideOf(ap, side).layoutHalfway = layOutShields(*on[side], goal[side], options.shieldLayout);
  };
  std::vector<Vec3> axisA(P, Vec3::Zero());
  for (int p : order) {
    AlignedPair& ap = out.pairs[p];
    const SegmentSphere& A = ap.a.aligned;
    const SegmentSphere& B = ap.b.aligned;
    std::vector<Vec3> childA, childB;
    for (int c : children[p]) {
      childA.push_back(A.sphere[A.shieldOf(segmentOf(c, 0)).representative]);
      childB.push_back(B.sphere[B.shieldOf(segmentOf(c, 1)).representative]);
    }
    if (p == major.root) {
      const RootRotation r = rootRotation(childA, childB, options.rootRotation);
      ap.b.rotation = r.rotation;
      ap.cost = r.cost;
      settle(p);
      continue;
    }
    const int parent = major.pairs[p].parent;
    const AlignedPair& pp = out.pairs[parent];
    const Vec3 a = boneAxis(A), b = boneAxis(B);
    axisA[p] = a;
    const std::vector<int> onParentA = loopOnParent(A, pp.a.aligned, pp.a.aligned.shieldOf(segmentOf(p, 0)));
    const std::vector<int> onParentB = loopOnParent(B, pp.b.aligned, pp.b.aligned.shieldOf(segmentOf(p, 1)));
    const std::vector<Vec3> loopA = positions(A.sphere, A.parentLoop, Mat3::Identity());
    const std::vector<Vec3> partnerA = positions(pp.a.aligned.sphere, onParentA, Mat3::Identity());
    const std::vector<Vec3> partnerB = positions(pp.b.aligned.sphere, onParentB, Mat3::Identity());  // (settled)
    // The two segments' surfaces over their spheres (piecewise_roll.h), B's in A's bind space.
    const Mat3 surfaceA = surfaceOverSphere(A), surfaceB = surfaceOverSphere(B, out.placement.rotation);
    Mat3 r;
    if (options.piecewise) {
      // The pair on its own: axis onto axis, turned about it by its children and its two
      // segments' surfaces.
      r = piecewiseRoll(surfaceA, surfaceB, minimalRotation(b, a), a, childA, childB).rotation;
    } else {
      const Mat3 pat = A.frame.transpose() * out.placement.rotation * B.frame;  // R_pat
      const Mat3 toAxis = minimalRotation(pat * b, a) * pat;
      const std::vector<Vec3> loopB = positions(B.sphere, B.parentLoop, toAxis);
      std::vector<Vec3> turnedB;
      for (const Vec3& c : childB) turnedB.push_back(toAxis * c);
      // The two segments' surfaces as a third term (BoneAxisOptions::gamma): the feature the
      // piece-wise baseline turns by, here weighed against the parent loops and the children.
      const Vec2 surface = surfaceFit(surfaceA, surfaceB, toAxis, a);
      const BoneAxisRotation twist =
          boneAxisRotation({a, loopA, partnerA, loopB, partnerB, childA, turnedB, surface}, options.boneAxis);
      r = twist.rotation * toAxis;
      ap.boneAxisAngle = twist.angle;
      ap.boneAxisDetermined = twist.determined;
    }
    ap.b.rotation = r;
    // Eq. 6.5 at the rotation used, about A's bone axis.
    const std::vector<Vec3> loopB = positions(B.sphere, B.parentLoop, r);
    std::vector<Vec3> turnedB;
    for (const Vec3& c : childB) turnedB.push_back(r * c);
    ap.cost = BoneAxisCost({a, loopA, partnerA, loopB, partnerB, childA, turnedB, surfaceFit(surfaceA, surfaceB, r, a)},
                           options.boneAxis)(0);
    if (options.childTwist) {
      // Where the parent sphere has the loops: the turn of B's loop that Eq. 6.5's loop term
      // alone chooses, over the whole circle.
      BoneAxisOptions loopsOnly = options.boneAxis;
      loopsOnly.alpha = 1, loopsOnly.beta = 0, loopsOnly.window = std::numbers::pi;
      ap.childTwist = boneAxisRotation({a, loopA, partnerA, loopB, partnerB, {}, {}}, loopsOnly).angle;
    }
    settle(p);
  }

  report(progress, "align", 0.2);

  // Stage 4b: one common loop per boundary, inserted on both sides of it on both spheres, with
  // every common vertex's target half way between its two sides.
  std::vector<HalfwayLoop> halfways;
  std::vector<int> parentHalfway(P, -1);  // per pair: its boundary's halfway loop on the parent sphere
  std::vector<std::vector<TargetRef>> targets(2 * P);  // [2 · pair + side]
  for (int p : order) {
    if (p == major.root) continue;
    const int parent = major.pairs[p].parent;
    AlignedPair& ap = out.pairs[p];
    AlignedPair& pp = out.pairs[parent];
    SegmentSphere* child[2] = {&ap.a.aligned, &ap.b.aligned};
    SegmentSphere* above[2] = {&pp.a.aligned, &pp.b.aligned};
    std::vector<int> loop[2], onParent[2];
    for (int side = 0; side < 2; ++side) {
      loop[side] = child[side]->parentLoop;
      onParent[side] = loopOnParent(*child[side], *above[side], above[side]->shieldOf(segmentOf(p, side)));
    }
    const Vec3 axis = (axisA[p] + ap.b.rotation * boneAxis(ap.b.merged.sphere)).normalized();
    // (With a child twist, B's loop is matched to A's as the parent sphere has them.)
    const Mat3 matched = Eigen::AngleAxisd(ap.childTwist, axis).toRotationMatrix();
    const std::vector<CommonLoopVertex> common =
        mergeLoops(axis, positions(child[0]->sphere, loop[0], Mat3::Identity()),
                   positions(child[1]->sphere, loop[1], matched), options.boundary);

    // Each common vertex's two sides on the child sphere (level 0) and the parent sphere (level
    // 1), from the positions before any insertion.
    std::vector<Vec3> side[2][2];  // [level][side]
    for (int level = 0; level < 2; ++level) {
      const SegmentSphere* const* on = level == 0 ? child : above;
      const std::vector<int>* idx = level == 0 ? loop : onParent;
      auto at = [&](int s, int k) { return on[s]->sphere[idx[s][k]]; };
      for (const CommonLoopVertex& c : common) {
        side[level][0].push_back(c.a >= 0 ? at(0, c.a) : slerp(at(0, c.first), at(0, c.second), c.lambda));
        side[level][1].push_back(c.b >= 0 ? at(1, c.b) : slerp(at(1, c.first), at(1, c.second), c.lambda));
      }
    }
    const int halfway = static_cast<int>(halfways.size());  // this boundary's: + level
    parentHalfway[p] = halfway + 1;
    // A twisted loop turns about the axis on the child sphere, staying on its circle.
    if (ap.childTwist != 0) halfways.emplace_back(side[0][0], side[0][1], Vec3(-axis), Vec3(-axis));
    else halfways.emplace_back(side[0][0], side[0][1]);
    halfways.emplace_back(side[1][0], side[1][1], above[0]->sphere[above[0]->shieldOf(segmentOf(p, 0)).representative],
                          above[1]->sphere[above[1]->shieldOf(segmentOf(p, 1)).representative]);
    std::vector<Vec3> target[2];
    for (int level = 0; level < 2; ++level)
      for (std::size_t k = 0; k < common.size(); ++k) target[level].push_back(halfways[halfway + level].target(k, 0, 0.5));
    // Insert, per side and level, the vertices the side lacks.
    std::vector<int> local[2][2];  // [side][level]: per common vertex, the local vertex
    auto ownerOf = [&](int side, int level) -> AlignedSphere& { return sideOf(level == 0 ? ap : pp, side); };
    auto loopOf = [&](int side, int level) -> std::vector<int>& {
      SegmentSphere& s = ownerOf(side, level).aligned;
      return level == 0 ? s.parentLoop : s.shieldOf(segmentOf(p, side)).loop;
    };
    for (int side = 0; side < 2; ++side)
      for (int level = 0; level < 2; ++level) {
        const std::vector<int>& idx = level == 0 ? loop[side] : onParent[side];
        std::vector<EdgeInsertion> at;
        std::vector<int> entry;  // common-loop index of each insertion
        std::vector<int>& l = local[side][level];
        l.assign(common.size(), -1);
        for (std::size_t k = 0; k < common.size(); ++k) {
          const CommonLoopVertex& c = common[k];
          const int own = side == 0 ? c.a : c.b;
          if (own >= 0) {
            l[k] = idx[own];
            continue;
          }
          at.push_back({idx[c.first], idx[c.second], c.lambda});
          entry.push_back(static_cast<int>(k));
        }
        AlignedSphere& owner = ownerOf(side, level);
        const std::vector<int> created =
            insertOnLoop(owner.aligned, loopOf(side, level), at, owner.inserted, &owner.vertexSegment);
        for (std::size_t i = 0; i < created.size(); ++i) l[entry[i]] = created[i];
      }
    // Densify: a common edge longer than maxEdgeArc on any of the four spheres gets common
    // vertices at even fractions on all four (an embedding can leave a loop edge of a radian).
    std::vector<std::vector<double>> extra(common.size());  // per common edge k → k+1: fractions
    const std::size_t E = common.size();
    if (options.maxEdgeArc > 0)
      for (std::size_t k = 0; k < E; ++k) {
        double longest = 0;
        for (int side = 0; side < 2; ++side)
          for (int level = 0; level < 2; ++level) {
            const auto& x = ownerOf(side, level).aligned.sphere;
            longest = std::max(longest, arcLength(x[local[side][level][k]], x[local[side][level][(k + 1) % E]]));
            longest = std::max(longest, arcLength(target[level][k], target[level][(k + 1) % E]));
          }
        const int pieces = static_cast<int>(std::ceil(longest / options.maxEdgeArc));
        for (int j = 1; j < pieces; ++j) extra[k].push_back(double(j) / pieces);
      }
    std::vector<int> added[2][2];
    for (int side = 0; side < 2; ++side)
      for (int level = 0; level < 2; ++level) {
        std::vector<EdgeInsertion> at;
        for (std::size_t k = 0; k < E; ++k)
          for (double f : extra[k]) at.push_back({local[side][level][k], local[side][level][(k + 1) % E], f});
        AlignedSphere& owner = ownerOf(side, level);
        added[side][level] = insertOnLoop(owner.aligned, loopOf(side, level), at, owner.inserted, &owner.vertexSegment);
      }
    for (int level = 0; level < 2; ++level)
      for (int side = 0; side < 2; ++side) {
        std::vector<TargetRef>& t = targets[2 * (level == 0 ? p : parent) + side];
        for (std::size_t k = 0; k < E; ++k) t.push_back({local[side][level][k], halfway + level, int(k), 0, level == 1});
        std::size_t i = 0;
        for (std::size_t k = 0; k < E; ++k)
          for (double f : extra[k]) t.push_back({added[side][level][i++], halfway + level, int(k), f, level == 1});
        if (level == 1)  // the shield's representative copy, to the blend's centre
          t.push_back({sideOf(pp, side).aligned.shieldOf(segmentOf(p, side)).representative, halfway + 1, -1, 0, true});
      }
  }

  // Stage 4c: every sphere to its targets (the root pair's children's loops, every other's
  // parent loop and children's loops), the rest by the RBF field. On a sphere with children, both
  // sides must reach the same targets for the children's loops; half way (w = ½) first, and when
  // one side cannot get there without a fold, a point nearer to it (that side moving less, the
  // other more), by bisection on w ∈ [0, 1] (parentWeight records the choice).
  for (std::size_t n = 0; n < order.size(); ++n) {
    const int p = order[n];
    AlignedPair& ap = out.pairs[p];
    for (int side = 0; side < 2; ++side) {
      AlignedSphere& s = sideOf(ap, side);
      if (options.maxEdgeArc > 0) s.refined = refineLongEdges(s.aligned, options.maxEdgeArc, &s.vertexSegment);
    }
    std::vector<double> shrink(halfways.size(), 1.0);  // the children's loops' (SphereTargetLoops)
    auto attempt = [&](int side, double w, SegmentSphere& sphere, std::vector<int>& vertexSegment,
                       ExactAlignmentStats& stats) {
      const std::vector<TargetRef>& refs = targets[2 * p + side];
      if (refs.empty()) return true;
      std::vector<int> vertex;
      std::vector<Vec3> target;
      auto weight = [&](const TargetRef& r) { return r.parentLevel ? w : 0.5; };
      auto scale = [&](const TargetRef& r) { return r.parentLevel ? shrink[r.loop] : 1.0; };
      for (const TargetRef& r : refs)
        vertex.push_back(r.vertex), target.push_back(halfways[r.loop].target(r.k, r.f, weight(r), scale(r)));
      // The flow runs through the family of loops from this side's (w = 0 for A, 1 for B), the
      // shrink growing along it.
      const BoundaryPath path = [&](std::size_t i, double t) {
        const TargetRef& r = refs[i];
        return halfways[r.loop].target(r.k, r.f, side == 0 ? t * weight(r) : 1 - t * (1 - weight(r)),
                                       1 - t * (1 - scale(r)));
      };
      try {
        stats = alignExactly(sphere, vertex, target,
                             "aligning " + sideName(side) + "'s sphere of segment " + std::to_string(sphere.segment),
                             options.exact, path, &vertexSegment);
        return true;
      } catch (const InvariantError&) {
        if (children[p].empty()) throw;  // no weight to choose
        return false;
      }
    };
    // Only weights whose target loops can be reached at all are tried: the blend of two layouts
    // of disjoint loops can cross itself (loop_separation.h), and then every attempt would fail,
    // slowly. A weight is acceptable when its loops are simple, disjoint and at least half as far
    // apart as on the nearer of the two sides' own spheres; it is snapped to the nearest
    // acceptable one on a grid. When no weight gets both sides through so, a second pass lets the
    // children's loops shrink about their shields' centres until they are acceptable (on the
    // parent sphere a shield's loop may take any shape both sides agree on).
    const SphereTargetLoops loops(halfways, targets[2 * p]);
    const std::vector<double> unshrunk(halfways.size(), 1.0);
    const double minGap = children[p].empty()
                              ? 0
                              : 0.5 * std::min(loopSeparation(loops.polylines(0)).gap, loopSeparation(loops.polylines(1)).gap);
    constexpr int grid = 32;
    bool done = false, blendable = false;
    for (int pass = 0; pass < 2 && !done; ++pass) {
      if (pass == 1 && (children[p].empty() || options.loopShrinkFloor >= 1)) break;
      std::vector<std::vector<double>> shrinkAt(grid + 1);
      std::vector<int> acceptable(grid + 1, -1);  // −1: not measured yet
      auto snap = [&](double lo, double hi, double aim) {
        if (children[p].empty()) return aim;
        std::vector<int> nearest;
        for (int j = 1; j < grid; ++j)
          if (double(j) / grid > lo && double(j) / grid < hi) nearest.push_back(j);
        std::stable_sort(nearest.begin(), nearest.end(),
                         [&](int i, int j) { return std::abs(double(i) / grid - aim) < std::abs(double(j) / grid - aim); });
        for (int j : nearest) {
          const double g = double(j) / grid;
          if (acceptable[j] < 0) {
            if (pass == 0) {
              const LoopSeparation s = loopSeparation(loops.polylines(g));
              acceptable[j] = s.separate() && s.gap >= minGap;
              shrinkAt[j] = unshrunk;
            } else {
              // (Weights that need no shrink are the first pass's.)
              shrinkAt[j] = loops.separatingShrink(g, minGap, {.step = 0.9, .floor = options.loopShrinkFloor});
              acceptable[j] = shrinkAt[j] != unshrunk && !shrinkAt[j].empty();
            }
          }
          if (acceptable[j]) {
            shrink = shrinkAt[j];
            return g;
          }
        }
        return -1.0;  // none
      };
      double lo = 0, hi = 1, w = snap(lo, hi, 0.5);
      blendable = blendable || w >= 0;
      for (int tries = 0; tries < options.weightTries && !done && w >= 0; ++tries) {
        SegmentSphere trial[2] = {ap.a.aligned, ap.b.aligned};
        std::vector<int> trialSegment[2] = {ap.a.vertexSegment, ap.b.vertexSegment};
        ExactAlignmentStats stats[2];
        const bool okA = attempt(0, w, trial[0], trialSegment[0], stats[0]);
        const bool okB = okA && attempt(1, w, trial[1], trialSegment[1], stats[1]);
        if (okA && okB) {
          ap.a.aligned = std::move(trial[0]), ap.b.aligned = std::move(trial[1]);
          ap.a.vertexSegment = std::move(trialSegment[0]), ap.b.vertexSegment = std::move(trialSegment[1]);
          ap.a.refined += stats[0].refined, ap.b.refined += stats[1].refined;
          ap.a.exact = stats[0], ap.b.exact = stats[1];
          ap.parentWeight = w;
          for (int c : children[p]) out.pairs[c].shieldShrink = shrink[parentHalfway[c]];
          done = true;
        } else {
          (okA ? lo : hi) = w;  // A failed: A must move less (smaller w); B failed: B must (larger)
          w = snap(lo, hi, 0.5 * (lo + hi));
        }
      }
    }
    if (!done)
      throw InvariantError("aligning the spheres of " + std::string("segments ") + std::to_string(segmentOf(p, 0)) + " (A) and " +
                           std::to_string(segmentOf(p, 1)) + " (B): " +
                           (blendable ? "no weight between the two sides lets both reach their children's loops without a fold"
                                      : "every blend between the two sides of their children's loops makes loops cross") +
                           " (the two embeddings place those loops too differently)");
    if (options.alignTips && children[p].empty() && p != major.root) {
      ap.tip = alignTips(ap.a.aligned, ap.a.vertexSegment, ap.b.aligned, ap.b.vertexSegment, out.placement,
                         "aligning the tips of segments " + std::to_string(segmentOf(p, 0)) + " (A) and " +
                             std::to_string(segmentOf(p, 1)) + " (B)",
                         options.exact, options.tips);
      ap.a.refined += ap.tip.refinedA, ap.b.refined += ap.tip.refinedB;
    }
    for (int side = 0; side < 2; ++side) {
      AlignedSphere& s = sideOf(ap, side);
      s.aligned.figures = SphereFigures{};
      measureSphere(s.aligned);
      s.exact.inverted = s.aligned.figures.inverted;
      out.invertedAfterAlignment += s.exact.inverted;
    }
    report(progress, "align", double(n + 1) / double(order.size()));
  }

  // The invariant: corresponding boundaries coincide, in the same cyclic order, on both spheres.
  for (int p : order) {
    if (p == major.root) continue;
    AlignedPair& ap = out.pairs[p];
    const AlignedPair& pp = out.pairs[major.pairs[p].parent];
    const BoundaryGap onChild = boundaryGap(positions(ap.a.aligned.sphere, ap.a.aligned.parentLoop, Mat3::Identity()),
                                            positions(ap.b.aligned.sphere, ap.b.aligned.parentLoop, Mat3::Identity()));
    const BoundaryGap onParent =
        boundaryGap(positions(pp.a.aligned.sphere, pp.a.aligned.shieldOf(segmentOf(p, 0)).loop, Mat3::Identity()),
                    positions(pp.b.aligned.sphere, pp.b.aligned.shieldOf(segmentOf(p, 1)).loop, Mat3::Identity()));
    ap.boundaryGap = std::max(onChild.gap, onParent.gap);
    ap.boundaryOrderKept = onChild.sameOrder && onParent.sameOrder;
    out.boundaryGapMax = std::max(out.boundaryGapMax, ap.boundaryGap);
    out.boundaryOrderKept = out.boundaryOrderKept && ap.boundaryOrderKept;
  }
}

}  // namespace

Alignment alignCharacters(const SphereParameterization& pa, const SphereParameterization& pb, const MajorPairs& major,
                          const Similarity& placement, const AlignOptions& options, const ProgressFn& progress) {
  options.validate();
  const Stopwatch watch;
  Alignment merged = mergeBoth(pa, pb, major, options, progress);
  merged.placement = placement;
  auto align = [&](bool layout, bool untwist, double window, bool childTwist) {
    AlignOptions o = options;
    o.layout = layout;
    o.untwist = untwist;
    o.childTwist = childTwist;
    o.boneAxis.window = window;
    Alignment out = merged;
    out.boneAxisWindow = window;
    alignMerged(out, o, progress);
    out.seconds = watch.seconds();
    return out;
  };
  // The attempts, in order, all from one merge; the first that goes through is the answer, and
  // the first failure is the one reported:
  //  1. R⊥ within options.boneAxis.window of R_pat, the spheres as stage 2 left them: the limbs'
  //     twist follows their 3D shape;
  //  1b. as 1, with the children's spheres taking the twist between the parent sphere's loops and
  //     R⊥ (AlignOptions::childTwist): where two parent spheres place a child's loops too
  //     differently for one weight between them (fox↔cesium_man's chest), the common loop follows
  //     the parent's and R⊥ still follows the shapes. Measured on fox↔cesium_man (morph
  //     --simplify, 12 relaxation sweeps): ε(½) 0.4960 and 273 most inverted, against 0.5309 and
  //     696 on attempt 2 (at 40 sweeps, 0.4974 and 277; piece-wise 0.4995 and 330);
  //  2. as 1, with the shields laid out first and then turned to their loops' 3D twist, the
  //     root's too (stage 2 untwists only the others': a root's shields sit wherever its area
  //     spreading put them, up to 150° from their geometric directions);
  //  3. R⊥ anywhere on the circle, as Eq. 6.5 alone chooses it: the twist the parent spheres'
  //     shield loops agree with. Where two sides' loops disagree by much, the geometric twist
  //     cannot be reached without a fold;
  //  4. as 3, with the shields laid out first (the built-in biped↔quadruped by roots and heads
  //     goes through without it and, in the browser's build, not with it).
  // The piece-wise baseline searches no angle: it makes 1 and 4 only, and then both again with
  // the children's spheres taking the twist.
  const double circle = std::numbers::pi;
  struct Attempt {
    bool layout, untwist;
    double window;
    bool childTwist = false;
  };
  std::vector<Attempt> attempts = {{false, false, options.boneAxis.window}};
  if (!options.piecewise && options.childTwist) attempts.push_back({false, false, options.boneAxis.window, true});
  const bool windowed = !options.piecewise && options.boneAxis.window < circle;
  if (windowed && options.layout && options.untwist) attempts.push_back({true, true, options.boneAxis.window});
  if (windowed) attempts.push_back({false, false, circle});
  if (options.layout) attempts.push_back({true, false, options.piecewise ? options.boneAxis.window : circle});
  if (options.piecewise && options.childTwist) {
    attempts.push_back({false, false, options.boneAxis.window, true});
    if (options.layout) attempts.push_back({true, false, options.boneAxis.window, true});
  }
  std::exception_ptr first;
  std::vector<std::string> failed;
  auto record = [&](const std::exception& e) {
    if (!first) first = std::current_exception();
    failed.push_back(e.what());
  };
  for (const auto& [layout, untwist, window, childTwist] : attempts) {
    try {
      Alignment out = align(layout, untwist, window, childTwist);
      out.failedAttempts = std::move(failed);
      return out;
    } catch (const InvariantError& e) {
      record(e);
    } catch (const InputError& e) {  // (a degenerate RBF system: boundary vertices a hair apart)
      record(e);
    }
  }
  std::rethrow_exception(first);
}

}  // namespace sm
