// Isotropic remeshing of a closed manifold triangle mesh onto an implicit surface
// (Botsch & Kobbelt 2004, "A remeshing approach to multiresolution modeling", Sec. 4):
// repeated passes of splitting long edges, collapsing short ones, flipping edges toward
// valence 6, and tangential relaxation, with every moved or new vertex projected back onto the
// implicit surface.
//
// Topology is preserved: a collapse is done only if the link condition holds, a flip only if
// the new edge does not exist yet and both end points keep valence >= 3, so a closed, oriented,
// genus-0 input stays so. Edits that would turn a triangle against the surface normal are
// refused.
#pragma once

#include "builtin/implicit_surface.h"
#include "builtin/marching_tetrahedra.h"

namespace sm::builtin {

struct IsotropicRemeshOptions {
  double targetEdge = 0.02;   // target edge length L, metres (> 0): split > 4L/3, collapse < 4L/5
  int iterations = 8;         // split / collapse / flip / relax rounds
  int relaxSteps = 2;         // tangential relaxation steps per round
  double minNormalDot = 0.2;  // edits whose triangles' unit normals fall below this cosine
                              // against their vertices' surface normals are refused
};

/// Remeshes `mesh` (closed, manifold, consistently oriented, on or near the zero set of
/// `surface`) in place; vertices are renumbered compactly in a deterministic order.
/// Cost: O(iterations * V * primitives) field evaluations.
void isotropicRemesh(TriangleSoup& mesh, const ImplicitSurface& surface,
                     const IsotropicRemeshOptions& options = {});

}  // namespace sm::builtin
