// The morph as one binary glTF (issue 6, item 4).
//
// Its ordinary glTF content is A's side of the common mesh: skinned to A's skeleton, with A's
// clips, materials and textures, so that any viewer shows a valid character. B's side rides along
// on the same primitives as application-specific attributes, per vertex of the written mesh:
//   _POSITION_B (VEC3, B's bind space, B placed as it was loaded), _NORMAL_B (VEC3),
//   _TEXCOORD_B (VEC2, if B has UVs), _COLOR_B (VEC4, if B has colours), _MATERIAL_B (SCALAR,
//   index into B's materials), _JOINTS_B and _WEIGHTS_B (VEC4: B's four largest influences,
//   joints in B's skin order), and _COMMON_VERTEX (SCALAR: the common mesh's vertex, so that a
//   reader can weld the corners the two sides split differently).
// B's skeleton, clips, materials, textures and images are B itself, exported whole as GLB and
// stored in one bufferView: asset.extras.spheremorph.b_glb is its index. asset.extras.spheremorph
// also holds "morph_version" (1), "common_vertices", "common_triangles" and B's placement in A's
// frame (pairing/placement.h): "b_scale", "b_rotation_x" … "b_rotation_w" (a unit quaternion),
// "b_translation_x" … "b_translation_z" — placed B = scale · rotation · B + translation.
#pragma once

#include <cstdint>
#include <vector>

#include "remesh/common_mesh.h"
#include "pairing/placement.h"

namespace sm {

std::vector<uint8_t> morphGlb(const CommonMesh& mesh, const Character& a, const SphereParameterization& pa,
                              const Character& b, const SphereParameterization& pb, const Similarity& placement);

}  // namespace sm
