// Assembles a built-in character from a body plan: joints, the solids of its implicit body,
// texture style and walk cycle.
//
// Pipeline: implicit surface (smooth union of the solids) -> marching tetrahedra -> largest
// piece -> isotropic remeshing with reprojection -> grounded on y = 0 -> smooth corner normals,
// planar atlas UVs, procedural PNG -> skeleton, skin weights from the solids (each joint's
// dominant region made connected), walk clip.
#pragma once

#include <string>
#include <vector>

#include "builtin/creature_texture.h"
#include "builtin/implicit_surface.h"
#include "builtin/skeleton_builder.h"
#include "builtin/skin_from_solids.h"
#include "builtin/walk_cycle.h"
#include "character/character.h"

namespace sm::builtin {

struct CreatureSpec {
  std::string name;
  std::vector<JointSpec> joints;
  std::vector<Primitive> solids;  // Primitive::joint indexes `joints`
  double gridStep = 0.01;         // marching tetrahedra cell, metres
  double targetEdge = 0.025;      // isotropic remeshing edge length, metres
  int remeshIterations = 8;
  SolidSkinOptions skin;
  CreatureTextureStyle texture;
  WalkCycleSpec walk;             // joint indices into `joints`
};

/// Builds the character; the surface is checked to be one closed genus-0 manifold (an
/// InvariantError otherwise: the body plan is broken). Deterministic. Cost: dominated by
/// grid evaluation and remeshing, O((grid nodes + iterations * V) * solids).
Character buildCreature(const CreatureSpec& spec);

}  // namespace sm::builtin
