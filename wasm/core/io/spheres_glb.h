// The spherical embedding itself as binary glTF, for anyone to check with their own tools: one
// mesh node per sphere, named after its joint, POSITION on the unit sphere (sphere frame),
// _POSITION_3D the vertex's bind position, the segment's own triangles only (no shield or cap).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "character/character.h"
#include "sphere/sphere_param.h"

namespace sm {

/// One node per segment sphere of `p`, named after its joint.
std::vector<uint8_t> spheresGlb(const SphereParameterization& p, const Skeleton& skeleton);

/// One node per given sphere, with the given names (spheres without own triangles are skipped).
struct NamedSphere {
  std::string name;
  const SegmentSphere* sphere = nullptr;
};
std::vector<uint8_t> spheresGlb(std::span<const NamedSphere> spheres);

}  // namespace sm
