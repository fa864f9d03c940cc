// One common boundary loop for a pair of corresponding boundaries (reference §6.2.2, made exact).
//
// After the rigid alignment, the parent boundary loops of corresponding spheres j of A and B lie
// on (about) one circle around the bone axis, but with their own vertices: A has p, B has q, at
// other polar angles. Eq. 6.2–6.3 give every vertex a target on the other loop, and the exact
// alignment moves both half-way. Moving vertices alone cannot make two different polylines on a
// sphere coincide, so each side also gets the other side's vertices inserted on its boundary
// edges: afterwards both loops have the same vertices in the same cyclic order, and the exact
// alignment sends each such common vertex, on both sides, to one point.
//
// The common loop is the merge of both loops by polar angle (Eq. 6.2). A vertex of A and a vertex
// of B that are each other's nearest in angle, closer than `snap` of the shorter of their two loop
// edges, become one common vertex (an insertion there would leave an edge shorter than the snap
// share of its neighbours on each side). Every other vertex of one side is inserted on the other
// side's edge that brackets its angle, at the fraction λ of Eq. 6.2 — on the spheres (slerp) and
// on the surface (the 3D edge at the same fraction, so every inserted vertex lies on the
// character: the morph's endpoints stay exact).
//
// The same common loop is used on the parent sphere, where the boundary is a child loop: the
// cyclic order is the same on both spheres by construction.
#pragma once

#include <span>
#include <vector>

#include "common/math.h"
#include "sphere/sphere_param.h"

namespace sm {

/// One vertex of the common loop: the index into A's loop and into B's loop, or −1 on the side
/// that lacks it; a one-sided vertex is inserted on the other side's edge (first, second) (indices
/// into that loop, cyclically adjacent) at `lambda` ∈ (0, 1) from `first`.
struct CommonLoopVertex {
  int a = -1, b = -1;
  int first = -1, second = -1;
  double lambda = 0;
};

struct BoundaryMergeOptions {
  double snap = 0.3;  // in [0, 0.5): see the top of this file
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

/// The common loop of two loops around the unit `axis`, from their vertices' positions (loops
/// in the same orientation; each loop's polar angles must run monotonically around the axis,
/// every vertex at least 1e-9 from it; InvariantError otherwise). In the angular order of the
/// merge, starting anywhere. Cost: O((p + q) log(p + q)).
std::vector<CommonLoopVertex> mergeLoops(const Vec3& axis, std::span<const Vec3> loopA, std::span<const Vec3> loopB,
                                         const BoundaryMergeOptions& options = {});

/// A vertex inserted on a boundary edge: local vertex `vertex` of its sphere is the point
/// (1 − t)·from + t·to of the character's edge between the parameterization mesh's vertices
/// `from` and `to` (also when it was inserted between earlier inserted vertices of that edge).
struct BoundaryPoint {
  int vertex = -1;
  int from = -1, to = -1;
  double t = 0;
};

/// Inserts points on edges of `loop` (local vertices of `sphere`, the parent loop or a shield's
/// loop): for each i, at[i] = {u, v, λ} puts a new vertex on the edge u–v (either direction in the
/// loop) at fraction λ from u, on the sphere (slerp) and in 3D (lerp; u and v may be points
/// inserted earlier, listed in `points`, on one edge of the character); several points on one edge
/// go in by increasing distance from its end. Both triangles of the edge are split into fans, with
/// their roles and sources; the new vertices take u's role and get vertexSource −1. Appends one
/// BoundaryPoint per new vertex to `points`, and to `vertexSegment` (if not null) u's entry.
/// Returns the new local vertex of each at[i]. InvariantError if an edge is not in the loop.
struct EdgeInsertion {
  int u = -1, v = -1;
  double lambda = 0;
};
std::vector<int> insertOnLoop(SegmentSphere& sphere, std::vector<int>& loop, std::span<const EdgeInsertion> at,
                              std::vector<BoundaryPoint>& points, std::vector<int>* vertexSegment);

}  // namespace sm
