// Deforming compliance (reference §4.2): how strongly a joint deforms a triangle.
#pragma once

#include <utility>
#include <vector>

#include "character/character.h"

namespace sm {

/// Compliance of triangle t to every joint that influences one of its vertices: the sum of that
/// joint's weights over the three vertices (0 for a joint that influences none). Pairs (joint,
/// compliance), sorted by decreasing compliance, ties by joint index. Cost: O(influences of t).
std::vector<std::pair<int, double>> triangleCompliance(const Mesh& mesh, const SkinWeights& skin, int t);

/// Per triangle, the joint of largest compliance (ties: lower joint index; -1 if no weights):
/// the crisp initial labelling (the "naive" segmentation). Cost: O(F · influences).
std::vector<int> largestComplianceJoints(const Mesh& mesh, const SkinWeights& skin);

/// Per vertex, the summed weight of the joints whose `group[joint]` is set. Cost: O(influences).
std::vector<double> groupWeight(const SkinWeights& skin, int vertexCount, const std::vector<uint8_t>& group);

}  // namespace sm
