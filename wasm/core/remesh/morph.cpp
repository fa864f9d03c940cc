#include "remesh/morph.h"

#include <Eigen/Geometry>

namespace sm {

void MorphOptions::validate() const {
  relax.validate();
  remesh.validate();
  if (simplify) simplifyOptions.validate();
}

Morph morphCharacters(const Alignment& alignment, const Character& a, const SphereParameterization& pa,
                      const Character& b, const SphereParameterization& pb, const MorphOptions& options,
                      const ProgressFn& progress) {
  options.validate();
  Morph m;
  const CorrespondenceRelaxOptions& relax = options.relax;
  Alignment relaxed;  // the alignment with its correspondence relaxed (correspondence_relax.h)
  if (relax.enabled) {
    report(progress, "relax", 0);
    relaxed = relaxAlignment(alignment, relax, &m.relaxation, [&](double f) { report(progress, "relax", f); });
  }
  m.common = buildCommonMesh(relax.enabled ? relaxed : alignment, pa, pb, options.remesh, progress);
  if (options.simplify) {
    report(progress, "simplify", 0);
    m.simplified = simplifyCommonMesh(m.common, pa, pb, alignment.placement, options.simplifyOptions,
                                      [&](double f) { report(progress, "simplify", f); });
    report(progress, "simplify", 1);
  }
  report(progress, "measure", 0);
  m.exactness = measureExactness(m.common, a, b);
  report(progress, "measure", 0.5);
  m.figures = measureMorph(m.common.positionA, alignment.placement.apply(m.common.positionB), m.common.triangles);
  report(progress, "measure", 1);
  return m;
}

nlohmann::json morphToJson(const Morph& m, const Alignment& alignment) {
  nlohmann::json j = commonMeshToJson(m.common, m.exactness, static_cast<int>(alignment.pairs.size()));
  const MorphFigures& f = m.figures;
  j["size_shape_mean_u05"] = f.sizeShapeMeanU05;
  j["size_shape_max"] = f.sizeShapeMax;
  j["inverted_morphed_max"] = f.invertedMorphedMax;
  j["inverted_any_u"] = f.invertedAnyU;
  j["inverted_any_u_opposite"] = f.invertedAnyUOpposite;
  j["folded_morphed_max"] = f.foldedMorphedMax;
  j["folded_by_u"] = f.folded;
  j["size_shape_by_u"] = f.sizeShapeMean;
  j["inverted_by_u"] = f.inverted;
  j["measured_triangles"] = f.measuredTriangles;
  // Per major sphere: where its triangles fold and stretch.
  std::vector<int> invertedAnyU(alignment.pairs.size(), 0);
  std::vector<double> sizeShapeSum(alignment.pairs.size(), 0);
  for (std::size_t t = 0; t < m.common.trianglePair.size() && t < f.invertedAtSomeU.size(); ++t) {
    invertedAnyU[m.common.trianglePair[t]] += f.invertedAtSomeU[t];
    sizeShapeSum[m.common.trianglePair[t]] += f.sizeShapeU05[t];
  }
  for (std::size_t p = 0; p < alignment.pairs.size() && p < j["spheres"].size(); ++p) {
    j["spheres"][p]["inverted_any_u"] = invertedAnyU[p];
    j["spheres"][p]["size_shape_sum_u05"] = sizeShapeSum[p];
  }
  const Similarity& p = alignment.placement;
  j["placement"] = {{"scale", p.scale},
                    {"rotation_angle", Eigen::AngleAxisd(p.rotation).angle()},
                    {"translation", {p.translation.x(), p.translation.y(), p.translation.z()}}};
  if (m.simplified) {
    const SimplifyStats& s = *m.simplified;
    j["simplify"] = {{"triangles_before", s.trianglesBefore}, {"triangles_after", s.trianglesAfter},
                     {"vertices_before", s.verticesBefore},   {"vertices_after", s.verticesAfter},
                     {"seam_vertices", s.seamVertices},       {"folds_repaired", s.foldsRepaired},
                     {"seconds", s.seconds},              {"rounds", s.rounds},
                     {"round_folds", s.roundFolds},           {"final_collapses", s.finalCollapses},
                     {"folds_after", s.foldsAfter},
                     {"slide", {{"folds_before", s.slid.foldsBefore}, {"folds_after", s.slid.foldsAfter},
                                {"slides", s.slid.slides}, {"flips", s.slid.flips}, {"removals", s.slid.removals},
                                {"seam_removals", s.slid.seamRemovals},
                                {"seconds", s.slid.seconds}}}};
  }
  j["major_spheres"] = alignment.pairs.size();
  nlohmann::json relax = nlohmann::json::array();
  for (const CorrespondenceRelaxStats& r : m.relaxation)
    relax.push_back({{"side", r.side}, {"free_vertices", r.freeVertices}, {"sweeps", r.sweeps},
                     {"energy_before", r.energyBefore}, {"energy_after", r.energyAfter},
                     {"folds_before", r.foldsBefore}, {"folds_after", r.foldsAfter}, {"seconds", r.seconds}});
  j["correspondence_relaxation"] = relax;
  // Which of alignCharacters' attempts went through.
  j["bone_axis_window"] = alignment.boneAxisWindow;
  j["shield_layout"] = alignment.layout;
  j["shield_untwist"] = alignment.untwisted;
  j["child_twist"] = alignment.childTwist;
  j["failed_attempts"] = alignment.failedAttempts;
  return j;
}

}  // namespace sm
