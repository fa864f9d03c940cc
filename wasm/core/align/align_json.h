// The JSON of `spheremorph align --json` and the aligned spheres as binary glTF.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "align/hierarchical_alignment.h"
#include "character/character.h"

namespace sm {

/// {"mode": "hierarchical" | "piecewise", "alpha", "beta", "major_spheres", "inverted_after_merge",
///  "inverted_after_alignment", "boundary_gap_max" (rad), "boundary_order_kept", "seconds",
///  "spheres": [per pair in pairing order: {"joint_a", "joint_b", "parent_a", "parent_b" (null
///  for the root pair), "cost", "bone_axis_angle" (rad), "bone_axis_determined",
///  "rbf_max_displacement" (rad, both sides), "boundary_gap" (rad), "children_weight" (where its
///  children's loops went: 0 at A's, 1 at B's, ½ half way), "fold_prevention_steps",
///  "merged_a", "merged_b" (joints merged in), and per side "a"/"b": {"vertices", "inserted",
///  "inverted_after_merge", "inverted", "area_within_2", "rbf_max_displacement",
///  "fold_prevention_steps", "refined_edges"}}]}.
nlohmann::json alignmentToJson(const Alignment& alignment, const AlignOptions& options, const Skeleton& a,
                               const Skeleton& b);

/// Every pair's spheres after alignment, in the pair's frame: nodes "A:<joint>" and "B:<joint>",
/// POSITION on the unit sphere, _POSITION_3D the bind position, each character's own triangles.
std::vector<uint8_t> alignedSpheresGlb(const Alignment& alignment, const Skeleton& a, const Skeleton& b);

}  // namespace sm
