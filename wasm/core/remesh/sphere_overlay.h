// The overlay of two spherical triangulations (reference §6.3; METHOD.md §5): the common
// refinement of A's and B's meshes on one sphere, found by walking.
//
// A's mesh is the frame: it is closed and bijective on the unit sphere. B's vertices are put in
// one by one, each located by a visibility walk from the last and splitting the A triangle (or
// the edge) it falls in; then each of B's edges is traced from one end to the other through the
// triangles it crosses, the great arc splitting every edge it crosses at the crossing. Only the
// edges the arc actually meets are visited, never all pairs. Afterwards every B edge is a chain
// of edges of the result, every A edge too, so every result triangle lies in one A triangle and
// in at most one B triangle (the region the chains of a B triangle close is flood-filled, from
// every edge of its chains that no other B edge runs along: two B edges that leave a vertex closer
// than the snap share their first pieces, and a needle between them is empty there; where a
// trace goes through another's crossing, the region is pieces that meet at that vertex).
// Each step of a trace stays inside the triangle its arc enters, so traces only meet at
// vertices and along shared pieces, never cross; where a crossing falls within snap of two
// others' crossings, it joins the one whose B edges leave its own end closest in angle, which
// keeps the edges of a fan in their order.
//
// Shared vertices: where both meshes have a vertex at one point (the coincident boundary loops
// after the exact alignment), B's vertex is given as A's (`shared`), and a B edge between two
// shared vertices must be an A edge: the loops are then common polylines, and nothing is cut
// along them.
//
// Only B's triangles flagged in `insert` are put in (their vertices and edges): the caller's
// region, e.g. the segment's own triangles, whose loops match A's.
//
// Invariants (checked): the result is a closed triangulation of the sphere refining A's (every
// triangle counter-clockwise by the exact predicate, or the overlay throws InvariantError naming
// the place); B's edges do not cross one another; every inserted B triangle's chains close one
// region of result triangles and no two such regions overlap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "common/math.h"

namespace sm {

/// A triangle mesh on the unit sphere: unit positions, counter-clockwise triangles.
struct SphereMeshView {
  std::span<const Vec3> positions;
  std::span<const std::array<int, 3>> triangles;
};

struct SphereOverlayOptions {
  /// Distance (rad, or the sine of it) under which two things count as one: a B vertex as on an
  /// A vertex or edge, a vertex as on the B arc being traced, a crossing as an end of its edge.
  /// The overlay then goes through what is there instead of cutting slivers beside it, and B's
  /// side bends by at most this much. > 0, small.
  double snap = 1e-9;
  /// The refinement may not grow past this many vertices (InputError): two spheres whose dense
  /// regions lie far apart (a limb merged into the root on one side and not at the same place
  /// on the other) cross in millions of points.
  std::size_t maxVertices = 2'000'000;
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

struct SphereOverlay {
  std::vector<Vec3> positions;             // unit
  std::vector<int> vertexA, vertexB;       // per vertex: the A / B vertex it is, or −1
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise
  std::vector<int> triangleA;              // per triangle: the A triangle containing it
  std::vector<int> triangleB;              // … the inserted B triangle containing it, or −1
  int crossings = 0;                       // vertices made where a B edge crosses an edge
  int flips = 0;                           // edges on neither mesh flipped out of a trace's way
};

/// Overlays B's triangles flagged in `insert` (one flag per B triangle) on A's closed mesh.
/// `shared` (empty, or one entry per B vertex): A's vertex at the same point, or −1.
/// Throws InputError on inconsistent sizes, InvariantError if an invariant above breaks.
/// Cost: O((V_A + V_B + crossings) · walk length).
SphereOverlay overlaySpheres(const SphereMeshView& a, const SphereMeshView& b, std::span<const uint8_t> insert,
                             std::span<const int> shared, const SphereOverlayOptions& options = {});

}  // namespace sm
