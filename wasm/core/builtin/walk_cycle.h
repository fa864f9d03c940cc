// A looping walk clip from per-joint periodic rotations.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "character/character.h"

namespace sm::builtin {

/// A rotation of one joint about a fixed axis of its rest frame, angle(phase) in radians with
/// phase in [0, 1). Several swings of one joint are composed in the order given.
struct JointSwing {
  int joint = -1;
  Vec3 axis = Vec3::UnitX();
  std::function<double(double)> angle;
};

struct WalkCycleSpec {
  std::string name = "Walk";
  double duration = 1.0;    // seconds, > 0
  int keysPerSecond = 30;
  std::vector<JointSwing> swings;
  int bobJoint = -1;        // joint whose translation bobs (the root), -1 = none
  std::function<Vec3(double)> bob;  // offset from the rest translation at a phase
};

/// One clip, LINEAR, keys at round(duration * keysPerSecond) + 1 evenly spaced times from 0 to
/// duration; the last key repeats the first exactly so the clip loops. Rotation channels hold
/// rest rotation * swings; Clip::duration = the last key time. Cost O(keys * swings).
Clip makeWalkCycle(const Skeleton& skeleton, const WalkCycleSpec& spec);

/// Phase helper: sin(2 pi (phase + offset)).
double wave(double phase, double offset);

}  // namespace sm::builtin
