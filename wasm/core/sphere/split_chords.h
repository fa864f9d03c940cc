// Splitting chords of parent boundary loops (reference ch. 5.1: "edges joining two non-adjacent
// boundary vertices are split first").
//
// A chord is an edge of a segment's triangles that joins two vertices of the segment's parent
// loop without being a loop edge. Such an edge cuts the segment's interior apart, and decimation
// (which never moves a parent-boundary vertex) could not reach the base pyramid. Each chord gets
// a vertex at its midpoint; its two triangles become four. Positions, skin weights and corner
// attributes are interpolated, so the surface is unchanged; the loops keep their vertices.
#pragma once

#include <vector>

#include "segment/segmentation.h"

namespace sm {

/// Splits every chord of every segment's parent loop in `seg` (mesh, skin, triangleSegment,
/// sourceTriangle). Returns the number of chords split. Cost: O(F + c·F) for c chords.
int splitChords(Segmentation& seg);

/// Splits edge (a, b) at its midpoint (both triangles of the edge; corner attributes and skin
/// weights interpolated; each vector in `perTriangle` extended with the split triangle's entry).
/// Returns the new vertex. Precondition: (a, b) is an edge of exactly two triangles.
int splitEdgeAtMidpoint(Mesh& mesh, SkinWeights& skin, int a, int b,
                        const std::vector<std::vector<int>*>& perTriangle);

}  // namespace sm
