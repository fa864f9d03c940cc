// The morph of two aligned characters (issue 6): the common mesh of their aligned spheres
// (common_mesh.h), optionally simplified (common_simplify.h), B placed in A's frame by the
// alignment's placement (Alignment::placement), and its figures — exactness of both sides
// (common_mesh_json.h) and Eq. 7.3 over the bind-pose morph (morph_metrics.h). What `spheremorph morph` and the page's Morph share.
#pragma once

#include <optional>

#include <nlohmann/json.hpp>

#include "align/hierarchical_alignment.h"
#include "common/progress.h"
#include "remesh/common_mesh.h"
#include "remesh/common_mesh_json.h"
#include "remesh/common_simplify.h"
#include "remesh/correspondence_relax.h"
#include "remesh/morph_metrics.h"

namespace sm {

struct MorphOptions {
  CorrespondenceRelaxOptions relax;
  CommonMeshOptions remesh;
  bool simplify = false;
  SimplifyOptions simplifyOptions;
  void validate() const;
};

struct Morph {
  std::vector<CorrespondenceRelaxStats> relaxation;  // per major pair (MorphOptions::relax)
  CommonMesh common;
  std::optional<SimplifyStats> simplified;  // with MorphOptions::simplify
  CommonMeshExactness exactness;
  MorphFigures figures;                     // B placed
};

/// The morph of `alignment` (of `pa`, A's parameterization of `a`, and `pb`, B's of `b`).
/// Progress: stages "relax" (with options.relax.enabled), "remesh", "simplify" (with options.simplify), "measure".
/// Throws InputError for options out of range, InvariantError if the common mesh breaks one.
/// Cost: buildCommonMesh's, plus O(F log F) to simplify and O(F) to measure.
Morph morphCharacters(const Alignment& alignment, const Character& a, const SphereParameterization& pa,
                      const Character& b, const SphereParameterization& pb, const MorphOptions& options = {},
                      const ProgressFn& progress = {});

/// `spheremorph morph --json` without "mode", "align_seconds" and "seconds" (the caller's): the
/// common mesh's figures (commonMeshToJson), "size_shape_mean_u05", "size_shape_max",
/// "inverted_morphed_max", "inverted_any_u", "inverted_any_u_opposite", "folded_morphed_max", "folded_by_u", "size_shape_by_u", "inverted_by_u", "measured_triangles",
/// "placement" {"scale", "rotation_angle", "translation"}, "simplify" (if simplified)
/// {"triangles_before", "triangles_after", "vertices_before", "vertices_after", "seam_vertices",
/// "folds_repaired", "seconds", "slide" {"folds_before", "folds_after", "slides", "flips", "removals", "seam_removals", "seconds"},
/// "rounds", "round_folds", "final_collapses", "folds_after"}, and
/// "major_spheres".
nlohmann::json morphToJson(const Morph& morph, const Alignment& alignment);

}  // namespace sm
