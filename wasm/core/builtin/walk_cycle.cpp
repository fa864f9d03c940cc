#include "builtin/walk_cycle.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <map>

#include "common/error.h"

namespace sm::builtin {

double wave(double phase, double offset) { return std::sin(2 * std::numbers::pi * (phase + offset)); }

Clip makeWalkCycle(const Skeleton& skeleton, const WalkCycleSpec& spec) {
  SM_ASSERT(spec.duration > 0 && spec.keysPerSecond > 0, "makeWalkCycle: bad timing");
  Clip clip;
  clip.name = spec.name;
  const int n = std::max(2, static_cast<int>(std::lround(spec.duration * spec.keysPerSecond)));
  std::vector<float> times(n + 1);
  for (int i = 0; i <= n; ++i) times[i] = static_cast<float>(spec.duration * i / n);
  // Joints in order of first appearance among the swings.
  std::vector<int> order;
  for (const JointSwing& s : spec.swings) {
    SM_ASSERT(s.joint >= 0 && s.joint < static_cast<int>(skeleton.joints.size()),
              "makeWalkCycle: swing of an unknown joint");
    if (std::find(order.begin(), order.end(), s.joint) == order.end()) order.push_back(s.joint);
  }
  for (int j : order) {
    const int node = skeleton.joints[j].node;
    Channel ch;
    ch.node = node;
    ch.path = ChannelPath::Rotation;
    ch.interpolation = Interpolation::Linear;
    ch.times = times;
    for (int i = 0; i <= n; ++i) {
      const double phase = static_cast<double>(i % n) / n;
      Quat q = skeleton.nodes[node].rest.rotation;
      for (const JointSwing& s : spec.swings)
        if (s.joint == j) q = q * Quat(Eigen::AngleAxisd(s.angle(phase), s.axis.normalized()));
      q.normalize();
      ch.values.insert(ch.values.end(), {static_cast<float>(q.x()), static_cast<float>(q.y()),
                                         static_cast<float>(q.z()), static_cast<float>(q.w())});
    }
    clip.channels.push_back(std::move(ch));
  }
  if (spec.bobJoint >= 0 && spec.bob) {
    const int node = skeleton.joints[spec.bobJoint].node;
    Channel ch;
    ch.node = node;
    ch.path = ChannelPath::Translation;
    ch.times = times;
    for (int i = 0; i <= n; ++i) {
      const Vec3 t = skeleton.nodes[node].rest.translation + spec.bob(static_cast<double>(i % n) / n);
      ch.values.insert(ch.values.end(), {static_cast<float>(t.x()), static_cast<float>(t.y()),
                                         static_cast<float>(t.z())});
    }
    clip.channels.push_back(std::move(ch));
  }
  clip.duration = times.back();
  return clip;
}

}  // namespace sm::builtin
