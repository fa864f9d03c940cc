// Keeps the largest edge-connected piece of a triangle soup and drops unused vertices.
#pragma once

#include "builtin/marching_tetrahedra.h"

namespace sm::builtin {

/// Replaces `soup` by its piece with the most triangles (connectivity through shared edges;
/// ties go to the piece with the lowest first triangle). Vertices are renumbered in order of
/// first use, so the result is deterministic. Returns the number of triangles dropped.
/// Cost: O(F log F).
int keepLargestPiece(TriangleSoup& soup);

}  // namespace sm::builtin
