// The segment tree, decided from the rig and from which parts touch (reference §4.3 adapted to
// real rigs).
//
// Candidate segments are the joints that own triangles in the crisp largest-compliance labelling
// (k = their count). A joint that owns nothing is contracted into its nearest owning ancestor (or
// into the root segment when it has none). The contracted joint tree is kept wherever the
// geometry agrees; a segment that touches its contracted parent along less than `keepShare`
// of its longest contact with another (non-descendant) segment, or that has no contracted
// parent (a second skeleton root), is hung under the segment it touches most, and that is
// recorded as a re-parenting. The root segment is the main root's (or, when the main root owns
// nothing, the owning top segment below it with most triangles).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "character/character.h"
#include "segment/segmentation.h"

namespace sm {

struct SegmentTree {
  std::vector<int> joint;         // per segment, its joint
  std::vector<int> parent;        // per segment, parent segment (-1 for the root, segment 0)
  std::vector<int> jointSegment;  // per joint, the segment it counts towards
  std::vector<int> triangleLabel; // per triangle, the segment of its largest-compliance joint
  std::vector<Reparenting> reparented;
};

/// `largestJoint`: per triangle the joint of largest compliance (compliance.h). Triangles with -1
/// count for the root segment. Cost: O(F · depth + k²).
SegmentTree decideSegmentTree(const Skeleton& skeleton, const Mesh& mesh,
                              const std::vector<int>& largestJoint,
                              const std::vector<std::array<int, 3>>& neighbors, double keepShare = 0.05);

}  // namespace sm
