#include "align/align_json.h"

#include <algorithm>

#include "io/spheres_glb.h"

namespace sm {
namespace {

// Steps the fold prevention took (0 when the field alone kept the sphere bijective).
int foldSteps(const ExactAlignmentStats& e) { return e.steps > 1 ? e.steps : 0; }

nlohmann::json sideJson(const AlignedSphere& s) {
  return {{"vertices", s.aligned.sphere.size()},
          {"inserted", s.inserted.size()},
          {"inverted_after_merge", s.merged.inverted},
          {"inverted", s.exact.inverted},
          {"area_within_2", s.aligned.figures.areaWithin2},
          {"rbf_max_displacement", s.exact.rbfMaxDisplacement},
          {"fold_prevention_steps", foldSteps(s.exact)},
          {"folded_by_field", s.exact.foldedByField},
          {"untangle_iterations", s.exact.untangleIterations},
          {"refined_edges", s.refined},
          {"layout_shift_before", s.layoutOwn.before},
          {"layout_rounds", s.layoutOwn.rounds + s.layoutHalfway.rounds},
          {"layout_halfway_before", s.layoutHalfway.before},
          {"layout_halfway_after", s.layoutHalfway.after},
          {"untwist_before", s.untwist.before},
          {"untwist_after", s.untwist.after}};
}

nlohmann::json jointNames(const std::vector<int>& joints, const Skeleton& skeleton) {
  nlohmann::json out = nlohmann::json::array();
  for (int j : joints) out.push_back(skeleton.jointName(j));
  return out;
}

}  // namespace

nlohmann::json alignmentToJson(const Alignment& alignment, const AlignOptions& options, const Skeleton& a,
                               const Skeleton& b) {
  nlohmann::json spheres = nlohmann::json::array();
  for (std::size_t p = 0; p < alignment.pairs.size(); ++p) {
    const AlignedPair& ap = alignment.pairs[p];
    const MajorPair& mp = alignment.major.pairs[p];
    nlohmann::json parentA = nullptr, parentB = nullptr;
    if (mp.parent >= 0) {
      parentA = a.jointName(alignment.major.pairs[mp.parent].jointA);
      parentB = b.jointName(alignment.major.pairs[mp.parent].jointB);
    }
    spheres.push_back({{"joint_a", a.jointName(mp.jointA)},
                       {"joint_b", b.jointName(mp.jointB)},
                       {"parent_a", parentA},
                       {"parent_b", parentB},
                       {"cost", ap.cost},
                       {"bone_axis_angle", ap.boneAxisAngle},
                       {"bone_axis_determined", ap.boneAxisDetermined},
                       {"rbf_max_displacement", std::max(ap.a.exact.rbfMaxDisplacement, ap.b.exact.rbfMaxDisplacement)},
                       {"boundary_gap", ap.boundaryGap},
                       {"children_weight", ap.parentWeight},
                       {"shield_shrink", ap.shieldShrink},
                       {"child_twist", ap.childTwist},
                       {"tip_arc", ap.tip.arcBefore},
                       {"tip_turn", ap.tip.turn},
                       {"tip_aligned", ap.tip.aligned},
                       {"boundary_order_kept", ap.boundaryOrderKept},
                       {"fold_prevention_steps", foldSteps(ap.a.exact) + foldSteps(ap.b.exact)},
                       {"merged_a", jointNames(ap.a.mergedJoints, a)},
                       {"merged_b", jointNames(ap.b.mergedJoints, b)},
                       {"a", sideJson(ap.a)},
                       {"b", sideJson(ap.b)}});
  }
  return {{"mode", alignment.piecewise ? "piecewise" : "hierarchical"},
          {"alpha", options.boneAxis.alpha},
          {"beta", options.boneAxis.beta},
          {"gamma", options.boneAxis.gamma},
          {"eq65_form", options.boneAxis.form == Eq65Form::Product ? "product" : "one_plus"},
          {"shield_layout", alignment.layout},
          {"shield_untwist", alignment.untwisted},
          {"child_twist", alignment.childTwist},
          {"failed_attempts", alignment.failedAttempts},
          {"bone_axis_window", alignment.boneAxisWindow},
          {"major_spheres", alignment.pairs.size()},
          {"inverted_after_merge", alignment.invertedAfterMerge},
          {"inverted_after_alignment", alignment.invertedAfterAlignment},
          {"boundary_gap_max", alignment.boundaryGapMax},
          {"boundary_order_kept", alignment.boundaryOrderKept},
          {"seconds", alignment.seconds},
          {"spheres", spheres}};
}

std::vector<uint8_t> alignedSpheresGlb(const Alignment& alignment, const Skeleton& a, const Skeleton& b) {
  std::vector<NamedSphere> named;
  for (std::size_t p = 0; p < alignment.pairs.size(); ++p) {
    const MajorPair& mp = alignment.major.pairs[p];
    named.push_back({"A:" + a.jointName(mp.jointA), &alignment.pairs[p].a.aligned});
    named.push_back({"B:" + b.jointName(mp.jointB), &alignment.pairs[p].b.aligned});
  }
  return spheresGlb(named);
}

}  // namespace sm
