// Stage 2: hierarchical spherical parameterization (reference ch. 5; METHOD.md §2).
//
// Leaf to root over the segment tree (Alg. 3): each segment's closed local mesh
// (segment_sphere_mesh.h: own triangles, shield fans to the children's representative vertices,
// the parent side capped) is decimated to its base shape (decimate.h, Eq. 5.1), projected
// (base_shape.h: cone or tetrahedron, in the joint's dress-pose frame) and embedded back vertex
// by vertex (embed.h: kernel sampling by Eq. 5.2, AMSE re-optimization by Alg. 4–5 at vertex
// counts on a geometric progression). Before that, chords of parent loops are split
// (split_chords.h); after it, each non-root sphere's child loops are turned about their shields to
// their 3D twist, which the embedding leaves to chance, and relaxed again (shield_untwist.h). The single-sphere baseline runs the same progressive embedding on the whole
// character as one root sphere.
//
// Invariant: every sphere is bijective (sphere_check.h) — checked after every insertion and
// sweep when options.embed.checkEveryStep, and always once at the end.
#pragma once

#include "character/character.h"
#include "common/progress.h"
#include "segment/segmentation.h"
#include "sphere/decimate.h"
#include "sphere/embed.h"
#include "sphere/shield_untwist.h"
#include "sphere/sphere_param.h"

namespace sm {

struct SphereParamOptions {
  DecimateOptions decimate;
  EmbedOptions embed;
  /// After the embedding: each child loop turned about its shield to its 3D twist, then the
  /// relaxation again at full resolution (shield_untwist.h).
  ShieldUntwistOptions untwist;
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

/// One sphere per segment of `seg` (a segmentation of `character`). Progress: stage
/// "sphere <joint name>", fraction of all triangles done. Cost: about O(F log F) · samples.
SphereParameterization parameterizeHierarchical(const Character& character, const Segmentation& seg,
                                                const SphereParamOptions& options = {},
                                                const ProgressFn& progress = {});

/// The whole character as one sphere (its mesh must be one closed, manifold, genus-0 surface;
/// InputError otherwise). Progress: stage "sphere (single)".
SphereParameterization parameterizeSingleSphere(const Character& character, const SphereParamOptions& options = {},
                                                const ProgressFn& progress = {});

}  // namespace sm
