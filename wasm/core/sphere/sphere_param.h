// Stage 2's result: one bijective sphere per segment (reference ch. 5; METHOD.md §2), or one
// sphere for the whole character (the single-sphere baseline).
//
// Every sphere is a CLOSED genus-0 mesh on the unit sphere, so that one orientation test decides
// bijectivity everywhere:
//  - the segment's own triangles;
//  - per child, its boundary loop filled by a fan to a copy of the child's representative vertex
//    (the child's "shield" in this sphere, reference ch. 5.1 and 6.1);
//  - for a non-root segment, the parent side closed by a fan from the parent boundary loop to a
//    cap vertex at the pole opposite the cone apex (never counted in figures: it stands for the
//    rest of the body).
// The sphere frame is the joint's dress-pose orientation: a direction d in bind space is the
// sphere point frame^T · d (the frame's columns are the joint's axes in bind space).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "character/character.h"
#include "common/error.h"
#include "sphere/progressive_mesh.h"

namespace sm {

/// Where one sphere's time went, by phase of stage 2, in seconds. The phases are disjoint and
/// run in this order; their sum is `SphereFigures::seconds` less the set-up between them.
struct SpherePhaseSeconds {
  double decimate = 0;   // half-edge collapses down to the base shape (decimate.h)
  double project = 0;    // the base shape onto the cone, or by rays (base_shape.h)
  double insert = 0;     // vertex splits placed by Eq. 5.2's kernel search (embed.h)
  double pairRelax = 0;  // splits the sample grid missed: the new pair re-placed (embed.h)
  double amse = 0;       // AMSE re-optimization at each level and at the end (amse_optimize.h)
  double relax = 0;      // distortion relaxation at each level and at the end (distortion_relax.h)
  double untwist = 0;    // shield untwisting and the relaxation after it (shield_untwist.h)
  double check = 0;      // the final bijectivity check (sphere_check.h)

  SpherePhaseSeconds& operator+=(const SpherePhaseSeconds& o) {
    decimate += o.decimate, project += o.project, insert += o.insert, pairRelax += o.pairRelax;
    amse += o.amse, relax += o.relax, untwist += o.untwist, check += o.check;
    return *this;
  }
};

struct SphereFigures {
  int inverted = 0;          // triangles (all roles) not strictly counter-clockwise on the sphere
  double areaWithin2 = 0;    // fraction of own triangles with |Eq. 7.2| <= 2 (per-sphere normalization)
  double areaWithin1 = 0;    // the same with <= 1
  double areaMedianAbs = 0;  // median |Eq. 7.2| over own triangles
  double angleMeanAbs = 0;   // mean |Eq. 7.1| over own triangles' corners
  int ownTriangles = 0;
  int fallbackInsertions = 0;  // insertions whose kernel held no valid sample (see embed.h)
  int ringsMovedAside = 0;     // insertions placed only after their neighbourhood moved (see embed.h)
  double shieldTwistBefore = 0;  // rad: the largest |twist| of a shield after the embedding (shield_untwist.h)
  double shieldTwistAfter = 0;   // … and after untwisting (0 where nothing was turned)
  double seconds = 0;
  SpherePhaseSeconds phases;  // where `seconds` went
};

struct SegmentSphere {
  enum class VertexRole : uint8_t {
    Own,             // a vertex of the segment (child loop vertices included)
    ParentBoundary,  // on the loop to the parent: fixed on the cone's base circle
    ChildRepresentative,  // copy of a child's representative vertex (apex of a shield fan)
    Cap,             // closes the parent side (non-root only)
  };
  enum class TriangleRole : uint8_t { Own, Shield, Cap };
  struct Shield {
    int child = -1;           // segment index
    int representative = -1;  // local vertex: the copy of the child's representative vertex
    std::vector<int> loop;    // local vertices of the child loop, in the parent's loop order
  };

  int segment = -1;  // index into Segmentation::segments (0 in single-sphere mode)
  int joint = -1;
  Mat3 frame = Mat3::Identity();

  // Local mesh, full resolution.
  std::vector<int> vertexSource;   // vertex of SphereParameterization::mesh (-1 for the cap)
  std::vector<VertexRole> vertexRole;
  std::vector<Vec3> position;      // bind-space positions (the cap: the loop's centroid)
  std::vector<Vec3> sphere;        // unit vectors in the sphere frame
  std::vector<std::array<int, 3>> triangles;  // local vertices, counter-clockwise from outside
  std::vector<TriangleRole> triangleRole;
  std::vector<int> triangleSource;  // Own: triangle of SphereParameterization::mesh; Shield: child segment; Cap: -1

  std::vector<int> parentLoop;  // local vertices, segment on the left; empty for the root
  std::vector<Shield> shields;  // in Segment::children order
  int representative = -1;      // local vertex left by decimation (the cone apex); -1 for the root
  int cap = -1;                 // local cap vertex; -1 for the root
  int representativeSource = -1;  // vertexSource[representative]

  /// The decimation (reference Alg. 3), collapses in order; the embedding undid them all. Kept for
  /// sphere merging and remeshing, which replay the insertions. baseVertices: what was left.
  std::vector<CollapseRecord> collapses;
  std::vector<int> collapseChanged;  // CollapseRecord::changedBegin/End index this
  std::vector<int> baseVertices;

  SphereFigures figures;

  /// Index into `shields` of child segment `childSegment`'s shield; InvariantError if it has none.
  int shieldIndex(int childSegment) const {
    for (std::size_t k = 0; k < shields.size(); ++k)
      if (shields[k].child == childSegment) return static_cast<int>(k);
    throw InvariantError("segment " + std::to_string(segment) + "'s sphere has no shield of child segment " +
                         std::to_string(childSegment));
  }
  const Shield& shieldOf(int childSegment) const { return shields[shieldIndex(childSegment)]; }
  /// The normalized mean of a shield's loop on the sphere (its copy's place if that mean is 0).
  Vec3 shieldCentre(const Shield& shield) const {
    Vec3 c = Vec3::Zero();
    for (int v : shield.loop) c += sphere[v];
    return c.norm() > 1e-12 ? Vec3(c.normalized()) : sphere[shield.representative];
  }
  Shield& shieldOf(int childSegment) { return shields[shieldIndex(childSegment)]; }

  /// Vertices that decimation may remove and the embedding may move: the segment's own and the
  /// children's representative copies (the parent loop and the cap stay fixed).
  bool isMovable(int v) const {
    return vertexRole[v] == VertexRole::Own || vertexRole[v] == VertexRole::ChildRepresentative;
  }
};

struct SphereParameterization {
  enum class Mode { Hierarchical, SingleSphere };
  Mode mode = Mode::Hierarchical;
  /// The surface the spheres cover: the segmentation's refined mesh with its chords split
  /// (edges joining two non-adjacent vertices of one parent loop, reference ch. 5.1), or the
  /// character's mesh in single-sphere mode.
  Mesh mesh;
  SkinWeights skin;
  std::vector<int> triangleSegment;  // per mesh triangle (0 everywhere in single-sphere mode)
  std::vector<SegmentSphere> spheres;  // spheres[i] is segment i's

  int chordsSplit = 0;
  SphereFigures totals;  // over all spheres (fractions/medians over all own triangles)
  double seconds = 0;
  double trianglesPerSecond = 0;  // own triangles / seconds
};

}  // namespace sm
