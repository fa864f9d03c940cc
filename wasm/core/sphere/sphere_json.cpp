#include "sphere/sphere_json.h"

namespace sm {
namespace {

nlohmann::json phasesToJson(const SpherePhaseSeconds& p) {
  return {{"decimate", p.decimate}, {"project", p.project}, {"insert", p.insert}, {"pair_relax", p.pairRelax},
          {"amse", p.amse},         {"relax", p.relax},     {"untwist", p.untwist}, {"check", p.check}};
}

}  // namespace

nlohmann::json sphereParameterizationToJson(const SphereParameterization& p, const Skeleton& skeleton) {
  nlohmann::json spheres = nlohmann::json::array();
  for (const SegmentSphere& s : p.spheres) {
    const SphereFigures& f = s.figures;
    spheres.push_back({{"joint", skeleton.jointName(s.joint)},
                       {"segment", s.segment},
                       {"vertices", s.vertexSource.size()},
                       {"triangles", s.triangles.size()},
                       {"own_triangles", f.ownTriangles},
                       {"inverted", f.inverted},
                       {"area_within_2", f.areaWithin2},
                       {"area_within_1", f.areaWithin1},
                       {"area_median_abs", f.areaMedianAbs},
                       {"angle_mean_abs", f.angleMeanAbs},
                       {"fallback_insertions", f.fallbackInsertions},
                       {"rings_moved_aside", f.ringsMovedAside},
                       {"shield_twist_before", f.shieldTwistBefore},
                       {"shield_twist_after", f.shieldTwistAfter},
                       {"seconds", f.seconds},
                       {"phase_seconds", phasesToJson(f.phases)}});
  }
  const SphereFigures& t = p.totals;
  return {{"mode", p.mode == SphereParameterization::Mode::Hierarchical ? "hierarchical" : "single-sphere"},
          {"spheres", spheres},
          {"inverted", t.inverted},
          {"area_within_2", t.areaWithin2},
          {"area_within_1", t.areaWithin1},
          {"area_median_abs", t.areaMedianAbs},
          {"angle_mean_abs", t.angleMeanAbs},
          {"fallback_insertions", t.fallbackInsertions},
          {"rings_moved_aside", t.ringsMovedAside},
          {"shield_twist_before", t.shieldTwistBefore},
          {"shield_twist_after", t.shieldTwistAfter},
          {"chords_split", p.chordsSplit},
          {"triangles", t.ownTriangles},
          {"seconds", p.seconds},
          {"phase_seconds", phasesToJson(t.phases)},
          {"triangles_per_second", p.trianglesPerSecond}};
}

}  // namespace sm
