// How far apart two corresponding boundary loops are on one sphere (issue invariant of stage 4:
// every boundary vertex of A lies on B's boundary polyline and vice versa, in the same cyclic
// order). The polylines are the loops' great-arc edges.
#pragma once

#include <span>

#include "common/math.h"

namespace sm {

/// Arc distance from unit p to the great arc from u to v (shorter than π). Cost: O(1).
double arcToSegment(const Vec3& p, const Vec3& u, const Vec3& v);

struct BoundaryGap {
  double gap = 0;         // rad: max over both loops' vertices of the distance to the other polyline
  bool sameOrder = true;  // each loop's vertices, matched to their nearest vertex of the other loop,
                          // run through it as a cyclic shift in the same direction (loops of equal
                          // length only; false otherwise)
};

/// Both directions of the invariant for loops a and b (unit vectors, each in loop order).
/// Cost: O(p·q).
BoundaryGap boundaryGap(std::span<const Vec3> a, std::span<const Vec3> b);

}  // namespace sm
