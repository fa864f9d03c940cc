// Placement of B in A's frame before the morph (issue 6, item 3): the similarity — rotation,
// uniform scale, translation — that best fits B's paired joints' dress positions onto A's
// (least squares, Umeyama 1991; the rotation is Wahba's, common/math.h's chordRotation), so that characters of different size and facing morph without
// spinning or shrinking through nothing.
//
// With fewer than three pairs, or pairs on one line (the roots and heads of two characters), the
// turn about that line is not determined by the joints: of the rotations that fit, the one
// nearest the identity is taken (B keeps its facing about the line).
#pragma once

#include <span>
#include <vector>

#include "character/character.h"
#include "common/math.h"
#include "pairing/major_pairs.h"

namespace sm {

struct Similarity {
  Mat3 rotation = Mat3::Identity();
  double scale = 1;
  Vec3 translation = Vec3::Zero();
  Vec3 apply(const Vec3& p) const { return scale * (rotation * p) + translation; }
  /// Every point placed (the morph's B side: B's positions in A's frame). Cost: O(n).
  std::vector<Vec3> apply(std::span<const Vec3> points) const;
};

/// The similarity x ↦ s·R·x + t minimizing Σ |s·R·from_i + t − to_i|² (see above). `from` and
/// `to` have the same size, at least 1 (one pair: a translation). Cost: O(n).
Similarity fitSimilarity(std::span<const Vec3> from, std::span<const Vec3> to);

/// B's placement: fitSimilarity of B's paired joints' dress positions (the translations of their
/// dress-pose frames M_j,d) onto A's, over the major pairs.
Similarity placementOfB(const MajorPairs& major, const Skeleton& a, const Skeleton& b);

}  // namespace sm
