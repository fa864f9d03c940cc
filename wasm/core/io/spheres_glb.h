// The spherical embedding itself as binary glTF, for anyone to check with their own tools: one
// mesh node per sphere, named after its joint, POSITION on the unit sphere (sphere frame),
// _POSITION_3D the vertex's bind position, the segment's own triangles only (no shield or cap).
#pragma once

#include <cstdint>
#include <vector>

#include "character/character.h"
#include "sphere/sphere_param.h"

namespace sm {

std::vector<uint8_t> spheresGlb(const SphereParameterization& p, const Skeleton& skeleton);

}  // namespace sm
