// Per-corner UVs by dominant-axis planar projection into a six-cell atlas.
//
// Each triangle goes to the cell of its normal's dominant axis and sign (+X, -X, +Y, -Y, +Z,
// -Z), laid out 3 x 2 over the unit square with a small gutter; inside a cell, (s, t) are the
// two other world coordinates scaled by the mesh's largest extent, so texel density is the same
// everywhere. Side cells (X, Z) have t = height (0 at the lowest point); Y cells have s = x,
// t = z. Seams are fine: UVs live on corners.
#pragma once

#include <array>
#include <vector>

#include "common/math.h"

namespace sm::builtin {

enum class AtlasCell { PosX = 0, NegX = 1, PosY = 2, NegY = 3, PosZ = 4, NegZ = 5 };

/// Atlas (u, v) of cell-local (s, t) in [0,1]^2.
Vec2f atlasUV(AtlasCell cell, double s, double t);
/// Inverse of atlasUV: the cell under (u, v) and its local (s, t); false in a gutter.
bool atlasCellAt(double u, double v, AtlasCell& cell, double& s, double& t);

/// Three UVs per triangle (corner 3t+k). Cost O(F).
std::vector<Vec2f> planarAtlasUVs(const std::vector<Vec3>& positions,
                                  const std::vector<std::array<int, 3>>& triangles);

}  // namespace sm::builtin
