// Welding points that lie within a tolerance of each other (spatial hash on a uniform grid).
#pragma once

#include <vector>

#include "common/math.h"

namespace sm {

/// Maps every point to a representative: result[i] is the index (into the unique list, in order
/// of first appearance) of the first earlier point within `tolerance` (Euclidean) of point i, or
/// a new index. `uniqueCount` receives the number of representatives. Cost: O(n) expected.
std::vector<int> weldPoints(const std::vector<Vec3>& points, double tolerance, int* uniqueCount);

/// Diagonal of the axis-aligned bounding box (0 for fewer than two distinct points).
double boundingBoxDiagonal(const std::vector<Vec3>& points);

}  // namespace sm
