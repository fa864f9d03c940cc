// Untangling a spherical embedding that is bijective but for a few folded triangles.
//
// A needle of the embedding (a sliver left by the segmentation's cut, or two vertices that
// merging left a hair apart) inverts under a rounding of its corners (a rotation of the sphere)
// or under a smooth move that is thinner across it than its own height. Every free corner of a
// folded triangle goes to the deepest point of its kernel (kernel_center.h), a few rounds; corners
// held by the caller do not move.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sphere/sphere_param.h"

namespace sm {

/// Returns whether `sphere` is bijective afterwards (every triangle strictly counter-clockwise by
/// the exact predicate, coverage 1). `held[v]` (size V, or empty: none) keeps vertex v where it
/// is. Cost: O(F) per round (rounds >= 1).
bool untangle(SegmentSphere& sphere, const std::vector<uint8_t>& held, int rounds = 4);

/// Moves vertex v to the deepest point of its kernel (kernel_center.h, within half a radian) if
/// that leaves every triangle of `around` (v's triangles, each with v as a corner)
/// counter-clockwise and the thinnest of them fatter. `edges` is scratch. Returns whether v moved.
bool fattenVertex(SegmentSphere& sphere, int v, std::span<const std::array<int, 3>> around,
                  std::vector<std::array<Vec3, 2>>& edges);

/// On a bijective sphere: every corner of a triangle with triangleThinness <= thinness that is not held goes to the deepest point of its kernel when that leaves its ring
/// counter-clockwise and its thinnest triangle fatter. Returns the vertices moved. Cost: O(F).
int fattenNeedles(SegmentSphere& sphere, const std::vector<uint8_t>& held, double thinness);

}  // namespace sm
