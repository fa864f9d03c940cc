#include "builtin/skeleton_builder.h"

#include "common/error.h"

namespace sm::builtin {

Skeleton buildSkeleton(const std::vector<JointSpec>& specs) {
  Skeleton s;
  const int n = static_cast<int>(specs.size());
  s.nodes.resize(n);
  s.joints.resize(n);
  std::vector<Mat4> world(n);
  for (int j = 0; j < n; ++j) {
    const JointSpec& js = specs[j];
    SM_ASSERT(js.parent < j, "buildSkeleton: parent after child at joint " + js.name);
    Node& node = s.nodes[j];
    node.name = js.name;
    node.parent = js.parent;
    node.sourceIndex = j;
    node.rest.translation = js.parent < 0 ? js.position : Vec3(js.position - specs[js.parent].position);
    world[j] = js.parent < 0 ? node.rest.matrix() : Mat4(world[js.parent] * node.rest.matrix());
    Joint& joint = s.joints[j];
    joint.node = j;
    joint.parent = js.parent;
    joint.dressPose = world[j];
    joint.inverseBind = world[j].inverse();
  }
  return s;
}

}  // namespace sm::builtin
