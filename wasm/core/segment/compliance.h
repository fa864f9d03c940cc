// Deforming compliance (reference §4.2): how strongly a joint deforms a triangle.
#pragma once

#include <utility>
#include <vector>

#include "character/character.h"

namespace sm {

/// Sparse per-triangle values over groups (compressed rows): the entries of triangle t are
/// indices [offsets[t], offsets[t+1]) of `group` / `value`, groups increasing within a row.
struct SparseTriangleValues {
  std::vector<int> offsets{0};
  std::vector<int> group;
  std::vector<double> value;
  int triangleCount() const { return static_cast<int>(offsets.size()) - 1; }
  /// The value of group g at triangle t (0 if absent). Cost: O(row length).
  double at(int t, int g) const;
};

/// Compliance of triangle t to every joint that influences one of its vertices: the sum of that
/// joint's weights over the three vertices (0 for a joint that influences none). Pairs (joint,
/// compliance), sorted by decreasing compliance, ties by joint index. Cost: O(influences of t).
std::vector<std::pair<int, double>> triangleCompliance(const Mesh& mesh, const SkinWeights& skin, int t);

/// Per triangle, the joint of largest compliance (ties: lower joint index; -1 if no weights):
/// the crisp initial labelling (the "naive" segmentation). Cost: O(F · influences).
std::vector<int> largestComplianceJoints(const Mesh& mesh, const SkinWeights& skin);

/// Per triangle, the compliance of every group of joints: group g's compliance is the summed
/// compliance of the joints j with jointGroup[j] == g (e.g. the segments, contracted joints
/// counting towards their segment). Only groups with compliance > 0 are stored. Cost: O(F · influences).
SparseTriangleValues groupCompliance(const Mesh& mesh, const SkinWeights& skin, const std::vector<int>& jointGroup);

/// Per vertex, the summed weight of the joints whose `group[joint]` is set. Cost: O(influences).
std::vector<double> groupWeight(const SkinWeights& skin, int vertexCount, const std::vector<uint8_t>& group);

}  // namespace sm
