// Stage 5: the compatible remesh (reference §6.3; METHOD.md §5).
//
// Per major pair, A's and B's aligned spheres are overlaid (sphere_overlay.h) over their own
// triangles: after the exact alignment the boundary loops coincide vertex for vertex, so B's loop
// vertices are taken as A's and the loops are common polylines that nothing cuts. The spheres'
// overlays are then stitched along those loops into one mesh — the child sphere's parent loop
// and the parent sphere's shield loop are the same vertices of the character. Every common vertex
// lies in one triangle of each character's mesh (for a corner, in the triangle its common
// triangle came from): its place there, by barycentric weights, carries every attribute —
// bind position, corner normal, UVs and material, skin weights.
//
// Exactness: the A side of a common triangle is a flat piece of one of A's triangles (the
// central projection maps great arcs to straight segments), and every one of A's triangles is
// covered: at u = 1 the common mesh is A's surface; the same for B at u = 0.
//
// Invariants (checked, InvariantError): on every sphere the overlay is bijective and B's own
// triangles cover exactly A's own region; the loops match vertex for vertex (within
// CommonMeshOptions::loopTolerance on the sphere) on both spheres they bound; the common mesh is
// closed, manifold and genus 0 (commonMeshTopology).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "align/hierarchical_alignment.h"
#include "mesh/topology.h"
#include "remesh/sphere_overlay.h"

namespace sm {

/// A point of one character's surface: in triangle `triangle` of its parameterization mesh
/// (SphereParameterization::mesh), at barycentric `weights` of that triangle's corners.
struct SurfacePoint {
  int triangle = -1;
  Vec3 weights = Vec3::Zero();
};

struct CommonMesh {
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise from outside
  std::vector<Vec3> positionA, positionB;     // per vertex, each character's bind space
  /// Per corner (3·t + k): where it lies on A's and on B's surface (the corner's triangle there,
  /// so that corner attributes — normals, UVs — come from the side of a seam it is on).
  std::vector<SurfacePoint> cornerA, cornerB;
  std::vector<int> trianglePair;  // per triangle: the major pair (MajorPairs::pairs index) of its sphere
  int crossings = 0;              // overlay vertices where an edge of B crosses an edge of A
  int flips = 0;                  // overlay edges on neither mesh flipped out of B's edges' way
  int inverted = 0;               // overlay triangles not counter-clockwise on their sphere (0: checked)
  double seconds = 0;
};

struct CommonMeshOptions {
  SphereOverlayOptions overlay;
  /// Two loop vertices closer than this on a sphere (rad) are one; alignment leaves them 1e-9
  /// apart at most (its invariant).
  double loopTolerance = 1e-9;
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

/// The common mesh of an alignment of `pa` (A's parameterization) and `pb` (B's). Progress:
/// stage "remesh", fraction of pairs. Throws InvariantError if an invariant above breaks.
/// Cost: O(V + F + crossings) walking steps per sphere.
CommonMesh buildCommonMesh(const Alignment& alignment, const SphereParameterization& pa,
                           const SphereParameterization& pb, const CommonMeshOptions& options = {},
                           const ProgressFn& progress = {});

/// One side of the common mesh as that character's mesh: its bind positions; per corner the
/// normal (re-normalized), UVs and colour interpolated in the character's triangle where the
/// corner lies, and that triangle's material (where all three corners of a common triangle lie
/// in flat-shaded triangles, it stays flat: its corners take the normal that two of them share,
/// else the mean of the three — a triangle the simplification made across a crease); per vertex
/// the skin weights interpolated at its first corner (every influence kept, sorted by decreasing
/// weight, summing to 1).
struct CommonSide {
  Mesh mesh;
  SkinWeights skin;
};
enum class Side { A, B };
/// `p` is that side's parameterization (its mesh carries the attributes). Cost: O(F).
CommonSide commonSide(const CommonMesh& mesh, Side side, const SphereParameterization& p);

/// One corner's attributes where it lies in `from` (a side's parameterization mesh), as commonSide
/// gives them: the corner normals blended and re-normalized (the triangle's first one if the blend
/// is 0), the UVs and colours blended. Only for a mesh that has them. Cost: O(1).
Vec3f cornerNormalAt(const Mesh& from, const SurfacePoint& at);
Vec2f cornerUVAt(const Mesh& from, const SurfacePoint& at);
Vec4f cornerColorAt(const Mesh& from, const SurfacePoint& at);

/// Whether triangle t of `m` is flat-shaded: its three corners carry one normal (as on every
/// triangle of the Quaternius animals, and of a glTF mesh without normals). Cost: O(1).
bool flatShaded(const Mesh& m, int t);

/// Whether two corners at one point of `m` carry the same normal (or `m` has none). Cost: O(1).
bool sameCornerNormal(const Mesh& m, const SurfacePoint& x, const SurfacePoint& y);

/// Whether two corners at one point of `m` carry the same attributes as commonSide gives them
/// (material, UVs, normal, colour): no seam between them there. Between two flat-shaded
/// triangles the normal is the face's, so a change of it is a crease of the surface, which its
/// positions carry, and no seam: on a flat-shaded character every edge would be one, and every
/// vertex of the common mesh on an edge of it locked (alpaca↔horse: 3 029 of the simplified
/// mesh's 7 181 vertices on seams of both sides; 48 844 seam vertices before the simplification,
/// 3 912 without the creases). Cost: O(1).
bool sameCornerAttributes(const Mesh& m, const SurfacePoint& x, const SurfacePoint& y);

/// How the corners of `m` differ across an edge u–w of a common mesh: `atU`, `atW` are a
/// triangle's corners at its ends, `acrossU`, `acrossW` those of the triangle across. Alike at both
/// ends (no seam), differing at both (the edge runs along a seam), or at one only (the seam crosses
/// it at that end). Cost: O(1).
enum class Across { Alike, Seam, Crossed };
Across cornersAcross(const Mesh& m, const SurfacePoint& atU, const SurfacePoint& acrossU, const SurfacePoint& atW,
                     const SurfacePoint& acrossW);

/// Whether x lies inside the straight segment p–q, off its line by at most 1e-9 of its squared
/// length: where a seam runs straight through x between p and q. Cost: O(1).
bool insideSegment(const Vec3& x, const Vec3& p, const Vec3& q);

/// Per vertex of `mesh`: where its corners differ in attributes on a side, that side's bit — a seam
/// of A (whose parameterization mesh is `a`): kSeamOfA; of B (`b`): kSeamOfB; 0 on neither.
/// Cost: O(F).
constexpr uint8_t kSeamOfA = 1, kSeamOfB = 2;
/// The seam bit of side s (0: A, 1: B), for code that loops over the sides.
constexpr uint8_t seamOfSide(int s) { return s == 0 ? kSeamOfA : kSeamOfB; }
std::vector<uint8_t> commonSeamVertices(const CommonMesh& mesh, const Mesh& a, const Mesh& b);

/// Drops the triangles marked in `removed` (one flag per triangle) and the vertices that no
/// triangle left uses, keeping the order of the rest; returns per vertex its index after (−1:
/// dropped). Cost: O(V + F).
std::vector<int> compactCommonMesh(CommonMesh& mesh, const std::vector<uint8_t>& removed);

/// The topology of the common mesh (one closed, manifold, genus-0 piece is expected).
TopologyReport commonMeshTopology(const CommonMesh& mesh);

}  // namespace sm
