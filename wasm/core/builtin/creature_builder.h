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

  /// Adds a joint at a bind-space position; returns its index.
  int addJoint(const std::string& jointName, int parent, const Vec3& position) {
    joints.push_back({jointName, parent, position});
    return static_cast<int>(joints.size()) - 1;
  }
  int addJoint(const std::string& jointName, int parent, double x, double y, double z) {
    return addJoint(jointName, parent, Vec3(x, y, z));
  }
  /// A round cone from a (radius ra) to b (radius rb) owned by `joint`, blended with smoothness k.
  void addCone(int joint, const Vec3& a, const Vec3& b, double ra, double rb, double k) {
    solids.push_back(Primitive::cone(a, b, ra, rb, joint, k));
  }
  /// An ellipsoid with centre c and radii r owned by `joint`, blended with smoothness k.
  void addEllipsoid(int joint, const Vec3& c, const Vec3& r, double k) {
    solids.push_back(Primitive::ellipsoid(c, r, joint, k));
  }
};

/// Builds the character; the surface is checked to be one closed genus-0 manifold (an
/// InvariantError otherwise: the body plan is broken). Deterministic. Cost: dominated by
/// grid evaluation and remeshing, O((grid nodes + iterations * V) * solids).
Character buildCreature(const CreatureSpec& spec);

}  // namespace sm::builtin
