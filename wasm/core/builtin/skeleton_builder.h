// A skeleton from joint positions: one node per joint, rest pose = bind pose.
#pragma once

#include <string>
#include <vector>

#include "character/character.h"

namespace sm::builtin {

struct JointSpec {
  std::string name;
  int parent = -1;                   // index of an earlier JointSpec, -1 for the root
  Vec3 position = Vec3::Zero();      // world (bind-space) rest position, metres
};

/// Node j and joint j for every spec j (Node::sourceIndex = j). Rest rotations are identity and
/// rest translations the offsets from the parent, so every joint frame is axis-aligned with the
/// world; inverseBind = inverse(world rest matrix), dressPose = world rest matrix.
/// Precondition: parents come before children. Cost O(joints).
Skeleton buildSkeleton(const std::vector<JointSpec>& joints);

}  // namespace sm::builtin
