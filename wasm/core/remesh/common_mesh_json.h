// The figures of `spheremorph morph --json` that the compatible remesh gives (issue 6, item 4).
#pragma once

#include <nlohmann/json.hpp>

#include "character/character.h"
#include "remesh/common_mesh.h"

namespace sm {

/// Item 2's exactness figures of a common mesh: the sampled Hausdorff distance of each side to
/// its character's surface (mesh/surface_distance.h), as a fraction of that character's
/// bounding-box diagonal.
struct CommonMeshExactness {
  double hausdorffA = 0, hausdorffB = 0;  // fractions of the diagonals
  double diagonalA = 0, diagonalB = 0;
};
CommonMeshExactness measureExactness(const CommonMesh& mesh, const Character& a, const Character& b);

/// {"common_vertices", "common_triangles", "hausdorff_a", "hausdorff_b" (fractions of each
///  character's bounding-box diagonal), "diagonal_a", "diagonal_b", "inverted", "crossings", "flips",
///  "closed", "manifold", "genus", "pieces", "remesh_seconds",
///  "spheres": [per pair: {"triangles"}]}.
nlohmann::json commonMeshToJson(const CommonMesh& mesh, const CommonMeshExactness& exactness, int pairs);

}  // namespace sm
