// Checks of the compatible remesh (issue 6, item 2) shared by the remesh and the alignment tests.
#pragma once

#include "character/character.h"
#include "align/hierarchical_alignment.h"
#include "remesh/common_mesh.h"

namespace smtest {

/// One closed, manifold, genus-0 piece; both sides within 1e-5 of their diagonals of their
/// characters' surfaces (sampled Hausdorff); every corner's surface point where its vertex is; the
/// sides' attributes well formed (valid materials, unit normals, skin rows summing to 1 over
/// valid joints).
void expectCommonMeshInvariants(const sm::CommonMesh& cm, const sm::Character& a, const sm::SphereParameterization& pa,
                                const sm::Character& b, const sm::SphereParameterization& pb);

/// The same on the common mesh of the relaxed alignment (correspondence_relax.h), which is what
/// the morph builds; and the relaxation kept the loops bit for bit and every sphere bijective.
void expectRelaxedCommonMeshInvariants(const sm::Alignment& al, const sm::Character& a,
                                       const sm::SphereParameterization& pa, const sm::Character& b,
                                       const sm::SphereParameterization& pb);

/// One pair before and after relaxCorrespondence: both sides' loops bit for bit where they were,
/// both spheres bijective.
void expectRelaxationKeptLoopsAndBijectivity(const sm::AlignedPair& was, const sm::AlignedPair& now);

}  // namespace smtest
