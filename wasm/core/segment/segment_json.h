// A Segmentation for people: the JSON of `spheremorph segment --json` and a colour-per-segment
// copy of the character (COLOR_0) to look at.
#pragma once

#include <nlohmann/json.hpp>

#include "character/character.h"
#include "segment/segmentation.h"

namespace sm {

/// {"segments": [{"joint", "parent_joint" (null for the root), "triangles", "type", "contracted",
///   "boundaries": [{"to_joint", "vertices" (count), "length", "balance", "zigzag"}]}], "reparented": [{"joint",
///   "skeleton_parent", "new_parent", "reason"}], "tree_valid", "boundary_balance",
///   "boundary_balance_naive", "zigzag", "seconds", "vertices", "triangles", "notes"}.
/// Joint names are Skeleton::jointName.
nlohmann::json segmentationToJson(const Segmentation& seg, const Skeleton& skeleton);

/// The character with the refined mesh and skin of `seg`, every corner coloured by its segment
/// (distinct hues by the golden angle). Materials, clips and accessories are kept.
Character segmentationPreview(const Character& character, const Segmentation& seg);

}  // namespace sm
