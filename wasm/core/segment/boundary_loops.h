// Boundary loops between labelled regions of a closed triangle mesh.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/math.h"
#include "segment/segmentation.h"

namespace sm {

/// Every closed loop between segment `s` and any other label, oriented with `s` on the left (the
/// loop follows the counter-clockwise half-edges of s's triangles). Loops are grouped by the
/// neighbouring label in increasing order; one neighbour may give several loops (an invalid
/// segmentation). A vertex with two outgoing boundary half-edges towards the same neighbour
/// (a pinch) or a chain that does not close is reported in `problems` (if given), naming the
/// segment and the vertex. Cost: O(F).
std::vector<BoundaryLoop> boundaryLoopsOf(int s, const std::vector<std::array<int, 3>>& triangles,
                                          const std::vector<std::array<int, 3>>& neighbors,
                                          const std::vector<int>& labels, const std::vector<Vec3>& positions,
                                          std::vector<std::string>* problems = nullptr);

/// Length of a closed polyline through `vertices`.
double loopLength(const std::vector<int>& vertices, const std::vector<Vec3>& positions);

}  // namespace sm
