// Makes every joint's dominant-influence region one connected patch of the surface.
#pragma once

#include <array>
#include <vector>

#include "character/character.h"

namespace sm::builtin {

/// The dominant joint of a vertex is its first (largest) influence. For every joint whose
/// dominant vertices form several edge-connected patches, all but the largest patch are handed
/// to the joint that dominates most of their surrounding vertices: that joint's weight is raised
/// just above the old largest one, then the row is renormalized and re-sorted. Repeats until
/// stable (at most `rounds` times). Returns the number of vertices changed. Cost O(rounds * F).
int connectDominantRegions(const std::vector<std::array<int, 3>>& triangles, int vertexCount,
                           SkinWeights& skin, int rounds = 4);

}  // namespace sm::builtin
