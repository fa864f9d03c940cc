// Figures of a segmentation (issue stage 1, item 3).
#pragma once

#include <vector>

#include "character/character.h"
#include "segment/segmentation.h"

namespace sm {

/// Weight of segment s at vertex v: the summed weight of the joints j with jointSegment[j] == s.
double segmentWeightAt(const SkinWeights& skin, const std::vector<int>& jointSegment, int v, int s);

/// Mean of |w_a - w_b| / (w_a + w_b) over the vertices of one loop (a = loop.segment, b = other).
double loopBalance(const Segmentation& seg, const BoundaryLoop& loop);

/// Mean over the vertices of every parent-child loop of |w_p - w_c| / (w_p + w_c) (1 where both
/// are 0). 0 means every cut runs exactly where the two segments' weights cross. Cost: O(loops).
double boundaryBalance(const Segmentation& seg);

/// The same figure for the crisp labelling of the input mesh by largest compliance (labels are
/// joints, weights a joint's own weight): every vertex of an edge between two labels, once per
/// pair of labels meeting there. Cost: O(F · influences).
/// With `jointGroup` (joint -> segment, e.g. Segmentation::jointSegment), labels and weights are
/// those of the groups: the largest-compliance joint's segment, a segment's summed weight.
double naiveBoundaryBalance(const Mesh& mesh, const SkinWeights& skin, const std::vector<int>* jointGroup = nullptr);

/// Length of a closed loop over the perimeter of the convex hull of the loop projected onto its
/// least-squares plane (>= 1; near 1 for a clean planar cut).
double loopZigzag(const std::vector<int>& loop, const std::vector<Vec3>& positions);

/// Median of loopZigzag over the parent loops of all non-root segments (0 if there are none).
double medianZigzag(const Segmentation& seg);

}  // namespace sm
