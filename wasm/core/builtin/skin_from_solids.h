// Skin weights from the distance of each vertex to the solids each joint owns.
#pragma once

#include <vector>

#include "builtin/implicit_surface.h"
#include "character/character.h"

namespace sm::builtin {

struct SolidSkinOptions {
  double falloff = 0.02;     // metres: weight exp(-(d_j - d_min) / falloff), > 0
  int maxInfluences = 4;     // strongest joints kept per vertex
  double minWeight = 0.01;   // influences below this (before renormalizing) are dropped
};

/// For vertex p and joint j, d_j = min over j's solids of their signed distance to p; the joint
/// with the smallest d_j is the dominant influence, so every joint owning a solid that reaches
/// the surface dominates the region nearest to it. Weights are normalized and sorted by
/// decreasing weight (ties by joint index). Cost O(V * solids).
SkinWeights skinFromSolids(const std::vector<Vec3>& positions,
                           const std::vector<Primitive>& solids, int jointCount,
                           const SolidSkinOptions& options = {});

}  // namespace sm::builtin
