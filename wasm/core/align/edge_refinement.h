// Refining a spherical mesh where its edges are long, before the exact alignment moves it.
//
// A sphere of a segment with few triangles (a root with big shields) has edges of a radian or
// more. A smooth displacement of the sphere is bijective, but a long great-arc edge does not
// bend with it: its ends move and its middle does not, and a long thin triangle folds under a
// shear that a finer mesh follows without trouble. So every edge longer than `maxArc` is split at
// its midpoint, longest first, on the sphere (the great-arc midpoint) and on the surface (the 3D
// midpoint, which lies on the character: inside or on the edge of the source triangle), until
// none is longer. Boundary-loop edges are not split (the common loops are fixed by then), nor is
// an edge whose midpoint would land next to a corner of its triangles (a sliver).
//
// Invariant (by construction): the mesh stays closed and manifold, and the split triangles keep
// their orientation (a split point lies on the arc it splits).
#pragma once

#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "sphere/sphere_param.h"

namespace sm {

/// Splits the long edges of `sphere` (see above) but those of its parent loop and shield loops;
/// `vertexSegment` (if not null) grows with the mesh. New
/// vertices get vertexSource −1, role Own inside own triangles, ChildRepresentative inside a
/// shield or the cap (free to move; not on the surface). Returns the number of splits.
/// Cost: O(splits · F).
int refineLongEdges(SegmentSphere& sphere, double maxArc, std::vector<int>* vertexSegment);

/// Splits each edge (u, v), u < v, of `which` that is not a loop edge at its midpoint, once;
/// returns them in the order of the new vertices (the first is vertex V). New vertices as above.
/// Cost: O(F log F) per pass.
std::vector<std::pair<int, int>> splitEdges(SegmentSphere& sphere, const std::set<std::pair<int, int>>& which,
                                            std::vector<int>* vertexSegment);

/// Splits every edge whose two ends are held (`held`, one flag per vertex) but that is not a loop
/// edge, at its midpoint, so that every triangle has a corner free to move (a fold of a
/// triangle whose corners are all held cannot be undone). New vertices as above. Returns the
/// number of splits. Cost: O(F log F) per pass, at most three passes.
int splitEdgesBetween(SegmentSphere& sphere, const std::vector<uint8_t>& held, std::vector<int>* vertexSegment);

}  // namespace sm
