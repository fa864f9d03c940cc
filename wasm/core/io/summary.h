// The JSON summary of a Character printed by `spheremorph inspect --json` and returned by the
// worker after a load: the same function serves both.
#pragma once

#include <nlohmann/json.hpp>

#include "character/character.h"

namespace sm {

/// Fields (contract, never renamed): vertices, triangles, joints, pieces, holes,
/// non_manifold_edges, genus, clips [{name, duration}], materials, textures, accessories,
/// plus name, skeleton [{name, node, parent}], roots, report {...}, bounds {min, max}.
nlohmann::json summarize(const Character& character);

}  // namespace sm
