// A SphereParameterization for people and scripts: the JSON of `spheremorph param --json`.
#pragma once

#include <nlohmann/json.hpp>

#include "character/character.h"
#include "sphere/sphere_param.h"

namespace sm {

/// {"mode": "hierarchical"|"single-sphere", "spheres": [{"joint", "segment", "vertices",
///  "triangles" (all, shields and cap included), "own_triangles", "inverted", "area_within_2",
///  "area_within_1", "area_median_abs", "angle_mean_abs", "fallback_insertions", "seconds"}],
///  "inverted", "area_within_2", "area_within_1", "area_median_abs", "angle_mean_abs",
///  "fallback_insertions", "chords_split", "triangles" (own, all spheres), "seconds",
///  "triangles_per_second"}. Joint names are Skeleton::jointName.
nlohmann::json sphereParameterizationToJson(const SphereParameterization& p, const Skeleton& skeleton);

}  // namespace sm
