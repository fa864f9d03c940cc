// Progressive embedding: the base shape's vertices are on the sphere; the decimated vertices are
// inserted back in reverse order of collapse (reference ch. 5.2) and the distribution is
// re-optimized whenever the vertex count passes a term of a geometric progression (ch. 5.3).
//
// Inserting v1 undoes the collapse v1 -> v2: v1 goes to the best kernel point (kernel_search.h)
// among samples of the triangles it takes over from v2. When no sample lies in the kernel (a
// kernel too thin for the grid), v1 goes to the kernel's deepest point (kernel_center.h, an exact
// small linear program) and is refined from there. Only if that point misses the shape margin is
// v1 also tried next to v2: with v1 = normalize(v2 + ε·d), each new triangle (v1, p, q) has
// orientation det(v2, p, q) + ε·det(d, p, q); the triangles that v2 had are strictly positive
// already, and the two new triangles on the edge (v1, v2) are positive when d lies in two open
// half-planes (their unit normals' sum does unless they are opposite: a wedge of angle 0 at
// v2, where floating point cannot tell the sides apart). The better-shaped of the two wins;
// placements without the margin are counted as fallbacks, and the pair is relaxed after them.
// When even that finds no representable position (a neighbour of v2 a hair away from it leaves
// only wedges thinner than rounding; seen when merging the built-in quadruped's spheres), the
// collapse is redone, v2 and its ring move to the deepest points of their kernels where that
// fattens their thinnest triangles, and the split is tried again (counted: ringsMovedAside).
//
// After the AMSE re-optimization of every level and at the end, the distortion relaxation
// (distortion_relax.h) moves area to where the 3D surface has it.
#pragma once

#include <functional>

#include "sphere/amse_optimize.h"
#include "sphere/distortion_relax.h"
#include "sphere/kernel_search.h"
#include "sphere/progressive_mesh.h"
#include "sphere/sphere_param.h"

namespace sm {

struct EmbedOptions {
  KernelSearchOptions kernel;  // insertion (the text: Eq. 5.2 with AR(t_s))
  /// The shape factor used by the AMSE re-optimization (Alg. 5's projection error).
  KernelSearchOptions::Shape optimizeShape = KernelSearchOptions::Shape::MapConformality;
  AmseOptions amse;
  double optimizeRatio = 2.0;  // optimize when the vertex count reaches start·ratio^k, > 1
  int optimizeStart = 16;      // first term of the progression, >= 4
  int finalSweeps = 0;         // extra Alg. 4 sweeps at full resolution, >= 0
  /// Eq. 5.2's k: Local is the text's 1-ring ratio; Sphere is the ratio of the whole sphere (the
  /// current mesh's 3D area over the sphere area it covers), recomputed as vertices come back. A
  /// local k is blind to scale: a region squeezed small stays small.
  enum class AreaScale { Local, Sphere };
  AreaScale areaScale = AreaScale::Sphere;
  /// After each AMSE re-optimization (and at the end): the distortion relaxation that
  /// moves area where the 3D surface has it (distortion_relax.h). maxSweeps = 0 turns it off.
  DistortionRelaxOptions relax{.solver = DistortionRelaxOptions::Solver::GlobalNewton};
  int finalRelaxSweeps = 200;  // the relaxation's sweeps at full resolution
  bool checkEveryStep = false; // full bijectivity check after every insertion and sweep (tests)
};

/// Undoes every collapse of `mesh`, placing each vertex; then optimizes. `progress` gets the
/// fraction of vertices inserted (may be empty). Throws InvariantError if the embedding ever
/// stops being bijective (never expected).
void embedProgressively(SegmentSphere& sphere, ProgressiveMesh& mesh, const EmbedOptions& options,
                        const std::function<void(double)>& progress = {});

}  // namespace sm
