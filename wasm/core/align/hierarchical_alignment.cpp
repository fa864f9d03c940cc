#include "align/hierarchical_alignment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <unordered_map>

#include <Eigen/Geometry>

#include "align/boundary_gap.h"
#include "align/edge_refinement.h"
#include "align/loop_correspondence.h"
#include "common/error.h"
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

const Shield& shieldOf(const SegmentSphere& s, int childSegment) {
  for (const Shield& sh : s.shields)
    if (sh.child == childSegment) return sh;
  throw InvariantError("alignment: a major child has no shield on its parent's merged sphere");
}
Shield& shieldOf(SegmentSphere& s, int childSegment) {
  return const_cast<Shield&>(shieldOf(static_cast<const SegmentSphere&>(s), childSegment));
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
// targets, reached half way as §6.2.2 says: weight w = ½ of the way from A's side to B's).
// Where the two loops nearly coincide (the child sphere, both on the bone axis's circle) a common
// vertex goes to the point at w between its own two positions. Where they can be far apart (the
// parent sphere, where the two embeddings placed the child's shield differently), per-vertex
// points of two monotone sequences on two distant curves can zig-zag, and a loop that folds back
// on itself has no fold-free embedding; there each common vertex goes to the curve
// M(s) = the point at w between the two loops at the same share s of their lengths, at
// s = its shares along A's loop and along B's mixed by w, so the targets run along M in loop
// order (and w = 0 leaves A's loop where it is, w = 1 B's).
class HalfwayLoop {
 public:
  HalfwayLoop(std::vector<Vec3> a, std::vector<Vec3> b, bool byLength)
      : a_(std::move(a)), b_(std::move(b)), byLength_(byLength), cumA_(shares(a_)), cumB_(shares(b_)) {}
  /// The target of the point at fraction f ∈ [0, 1) from common vertex k towards k + 1.
  Vec3 target(std::size_t k, double f, double w) const {
    const std::size_t n = a_.size(), next = (k + 1) % n;
    if (!byLength_) return slerp(slerp(a_[k], a_[next], f), slerp(b_[k], b_[next], f), w);
    const double s0 = (1 - w) * cumA_[k] + w * cumB_[k], s1 = (1 - w) * cumA_[k + 1] + w * cumB_[k + 1];
    const double s = s0 + f * (s1 - s0);
    return slerp(at(a_, cumA_, s), at(b_, cumB_, s), w);
  }

 private:
  // Cumulative arc-length shares of the loop's vertices (0 for the first), and 1 at the end.
  static std::vector<double> shares(const std::vector<Vec3>& l) {
    std::vector<double> cum{0};
    for (std::size_t k = 0; k < l.size(); ++k) cum.push_back(cum.back() + arcLength(l[k], l[(k + 1) % l.size()]));
    for (double& c : cum) c /= cum.back() > 0 ? cum.back() : 1;
    return cum;
  }
  static Vec3 at(const std::vector<Vec3>& l, const std::vector<double>& cum, double s) {
    const std::size_t k = std::min<std::size_t>(
        std::upper_bound(cum.begin(), cum.end(), s) - cum.begin() - 1, l.size() - 1);
    const double span = cum[k + 1] - cum[k];
    return slerp(l[k], l[(k + 1) % l.size()], span > 0 ? std::clamp((s - cum[k]) / span, 0.0, 1.0) : 0.0);
  }

  std::vector<Vec3> a_, b_;
  bool byLength_;
  std::vector<double> cumA_, cumB_;
};

// Where a sphere's boundary vertices go: each at point (k, f) of one boundary's HalfwayLoop.
struct TargetRef {
  int vertex = -1;
  int loop = -1;  // index into the HalfwayLoops
  int k = 0;
  double f = 0;
  bool parentLevel = false;  // a child's loop on this sphere: its weight is the sphere's choice
};


}  // namespace

void AlignOptions::validate() const {
  boneAxis.validate();
  rootRotation.validate();
  boundary.validate();
  exact.validate();
  if (!(maxEdgeArc >= 0)) throw InputError("alignment option out of range: maxEdgeArc must be >= 0");
  if (weightTries < 1) throw InputError("alignment option out of range: weightTries must be >= 1");
}

Alignment alignCharacters(const SphereParameterization& pa, const SphereParameterization& pb, const MajorPairs& major,
                          const AlignOptions& options, const ProgressFn& progress) {
  options.validate();
  const auto started = std::chrono::steady_clock::now();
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

  // Stage 3: merging, both sides.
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
      merged = mergeSpheres(p, isMajor, options.merge);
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

  std::vector<std::vector<int>> children;
  const std::vector<int> order = topDown(major, children);
  auto segmentOf = [&](int pair, int side) { return side == 0 ? major.pairs[pair].segmentA : major.pairs[pair].segmentB; };

  // Stage 4a: the rigid alignment, parent before child (Alg. 6).
  std::vector<Vec3> axisA(P, Vec3::Zero());
  for (int p : order) {
    AlignedPair& ap = out.pairs[p];
    const SegmentSphere& A = ap.a.merged.sphere;
    const SegmentSphere& B = ap.b.merged.sphere;
    std::vector<Vec3> childA, childB;
    for (int c : children[p]) {
      childA.push_back(A.sphere[shieldOf(A, segmentOf(c, 0)).representative]);
      childB.push_back(B.sphere[shieldOf(B, segmentOf(c, 1)).representative]);
    }
    if (p == major.root) {
      const RootRotation r = rootRotation(childA, childB, options.rootRotation);
      ap.b.rotation = r.rotation;
      ap.cost = r.cost;
      continue;
    }
    const int parent = major.pairs[p].parent;
    const AlignedPair& pp = out.pairs[parent];
    const Vec3 a = boneAxis(A), b = boneAxis(B);
    axisA[p] = a;
    const std::vector<int> onParentA = loopOnParent(A, pp.a.merged.sphere, shieldOf(pp.a.merged.sphere, segmentOf(p, 0)));
    const std::vector<int> onParentB = loopOnParent(B, pp.b.merged.sphere, shieldOf(pp.b.merged.sphere, segmentOf(p, 1)));
    const std::vector<Vec3> loopA = positions(A.sphere, A.parentLoop, Mat3::Identity());
    const std::vector<Vec3> partnerA = positions(pp.a.merged.sphere.sphere, onParentA, Mat3::Identity());
    const std::vector<Vec3> partnerB = positions(pp.b.merged.sphere.sphere, onParentB, pp.b.rotation);
    Mat3 r;
    if (options.piecewise) {
      std::vector<Vec3> fa{a}, fb{b};
      fa.insert(fa.end(), childA.begin(), childA.end());
      fb.insert(fb.end(), childB.begin(), childB.end());
      r = rootRotation(fa, fb, options.rootRotation).rotation;
    } else {
      const Mat3 toAxis = Eigen::Quaterniond::FromTwoVectors(b, a).toRotationMatrix();
      const std::vector<Vec3> loopB = positions(B.sphere, B.parentLoop, toAxis);
      std::vector<Vec3> turnedB;
      for (const Vec3& c : childB) turnedB.push_back(toAxis * c);
      const BoneAxisRotation twist =
          boneAxisRotation({a, loopA, partnerA, loopB, partnerB, childA, turnedB}, options.boneAxis);
      r = twist.rotation * toAxis;
      ap.boneAxisAngle = twist.angle;
      ap.boneAxisDetermined = twist.determined;
    }
    ap.b.rotation = r;
    // Eq. 6.5 at the rotation used, about A's bone axis.
    const std::vector<Vec3> loopB = positions(B.sphere, B.parentLoop, r);
    std::vector<Vec3> turnedB;
    for (const Vec3& c : childB) turnedB.push_back(r * c);
    ap.cost = BoneAxisCost({a, loopA, partnerA, loopB, partnerB, childA, turnedB}, options.boneAxis)(0);
  }

  // Both sides in the pair's frame.
  for (AlignedPair& ap : out.pairs)
    for (int side = 0; side < 2; ++side) {
      AlignedSphere& s = sideOf(ap, side);
      s.aligned = s.merged.sphere;
      s.vertexSegment = s.merged.vertexSegment;
      for (Vec3& x : s.aligned.sphere) x = (s.rotation * x).normalized();
    }

  // Stage 4b: one common loop per boundary, inserted on both sides of it on both spheres, with
  // every common vertex's target half way between its two sides.
  std::vector<HalfwayLoop> halfways;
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
      onParent[side] = loopOnParent(*child[side], *above[side], shieldOf(*above[side], segmentOf(p, side)));
    }
    const Vec3 axis = (axisA[p] + ap.b.rotation * boneAxis(ap.b.merged.sphere)).normalized();
    const std::vector<CommonLoopVertex> common =
        mergeLoops(axis, positions(child[0]->sphere, loop[0], Mat3::Identity()),
                   positions(child[1]->sphere, loop[1], Mat3::Identity()), options.boundary);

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
    halfways.emplace_back(side[0][0], side[0][1], false);
    halfways.emplace_back(side[1][0], side[1][1], true);
    std::vector<Vec3> target[2];
    for (int level = 0; level < 2; ++level)
      for (std::size_t k = 0; k < common.size(); ++k) target[level].push_back(halfways[halfway + level].target(k, 0, 0.5));
    // Insert, per side and level, the vertices the side lacks.
    std::vector<int> local[2][2];  // [side][level]: per common vertex, the local vertex
    auto ownerOf = [&](int side, int level) -> AlignedSphere& { return sideOf(level == 0 ? ap : pp, side); };
    auto loopOf = [&](int side, int level) -> std::vector<int>& {
      SegmentSphere& s = ownerOf(side, level).aligned;
      return level == 0 ? s.parentLoop : shieldOf(s, segmentOf(p, side)).loop;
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
    auto attempt = [&](int side, double w, SegmentSphere& sphere, ExactAlignmentStats& stats) {
      const std::vector<TargetRef>& refs = targets[2 * p + side];
      if (refs.empty()) return true;
      std::vector<int> vertex;
      std::vector<Vec3> target;
      for (const TargetRef& r : refs)
        vertex.push_back(r.vertex), target.push_back(halfways[r.loop].target(r.k, r.f, r.parentLevel ? w : 0.5));
      try {
        stats = alignExactly(sphere, vertex, target,
                             "aligning " + sideName(side) + "'s sphere of segment " + std::to_string(sphere.segment),
                             options.exact);
        return true;
      } catch (const InvariantError&) {
        if (children[p].empty()) throw;  // no weight to choose
        return false;
      }
    };
    double lo = 0, hi = 1, w = 0.5;
    bool done = false;
    std::string failure;
    for (int tries = 0; tries < options.weightTries && !done; ++tries) {
      SegmentSphere trial[2] = {ap.a.aligned, ap.b.aligned};
      ExactAlignmentStats stats[2];
      const bool okA = attempt(0, w, trial[0], stats[0]);
      const bool okB = okA && attempt(1, w, trial[1], stats[1]);
      if (okA && okB) {
        ap.a.aligned = std::move(trial[0]), ap.b.aligned = std::move(trial[1]);
        ap.a.exact = stats[0], ap.b.exact = stats[1];
        ap.parentWeight = w;
        done = true;
      } else {
        (okA ? lo : hi) = w;  // A failed: A must move less (smaller w); B failed: B must (larger)
        w = 0.5 * (lo + hi);
      }
    }
    if (!done)
      throw InvariantError("aligning the spheres of " + std::string("segments ") + std::to_string(segmentOf(p, 0)) + " (A) and " +
                           std::to_string(segmentOf(p, 1)) + " (B): no weight between the two sides lets both reach "
                           "their children's loops without a fold (the two embeddings place those loops too differently)");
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
        boundaryGap(positions(pp.a.aligned.sphere, shieldOf(pp.a.aligned, segmentOf(p, 0)).loop, Mat3::Identity()),
                    positions(pp.b.aligned.sphere, shieldOf(pp.b.aligned, segmentOf(p, 1)).loop, Mat3::Identity()));
    ap.boundaryGap = std::max(onChild.gap, onParent.gap);
    ap.boundaryOrderKept = onChild.sameOrder && onParent.sameOrder;
    out.boundaryGapMax = std::max(out.boundaryGapMax, ap.boundaryGap);
    out.boundaryOrderKept = out.boundaryOrderKept && ap.boundaryOrderKept;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return out;
}

}  // namespace sm
