// Segmentation: the result of stage 1 (segment by deforming properties, reference ch. 4).
//
// The mesh is the input surface refined along the cuts: triangles crossed by a boundary are split
// so that the boundary runs along edges (the surface itself is unchanged; new vertices lie on
// input edges or inside input triangles, their attributes interpolated linearly). Every refined
// triangle belongs to exactly one segment; the segments form a tree, and the boundary between a
// segment and its parent is one simple closed loop of refined vertices.
#pragma once

#include <string>
#include <vector>

#include "character/character.h"

namespace sm {

/// One boundary loop of a segment. The loop is cyclic (the last vertex connects to the first)
/// and oriented so that `segment` lies to its LEFT seen from outside the surface: every pair
/// (vertices[i], vertices[i+1]) is a directed edge of a counter-clockwise triangle of `segment`.
/// The same loop seen from `otherSegment` is the reverse sequence.
struct BoundaryLoop {
  int segment = -1;       // index into Segmentation::segments
  int otherSegment = -1;  // the neighbour across the loop (parent or child)
  std::vector<int> vertices;  // refined mesh vertex indices
  double length = 0;          // bind-space length of the closed polyline
};

struct Segment {
  int joint = -1;   // the segment's joint (index into Skeleton::joints)
  int parent = -1;  // segment index, -1 for the root segment
  /// Joints folded into this segment (their weight counts as the segment's weight): joints that
  /// own no triangles, and joints merged because their region was too small or invalid.
  std::vector<int> contractedJoints;
  std::vector<int> children;  // segment indices
  int triangles = 0;          // refined triangles labelled with this segment
  enum Type { Bag, Tube, Vest };
  Type type = Bag;  // bag: one boundary (or none); tube: two; vest: three or more
  /// The loop to the parent first (absent for the root), then one loop per child in `children` order.
  std::vector<BoundaryLoop> boundaries;
};

/// A segment hung under another segment than its joint's (contracted) skeleton parent, because
/// the geometry disagrees with the rig (several skeleton roots, IK-parented feet or hands).
struct Reparenting {
  int joint = -1;           // the re-hung segment's joint
  int skeletonParent = -1;  // joint of the segment the skeleton says (-1: a skeleton root)
  int newParent = -1;       // joint of the segment it now hangs under
  std::string reason;
};

struct Segmentation {
  Mesh mesh;          // refined surface (bind space)
  SkinWeights skin;   // per refined vertex, interpolated
  std::vector<int> triangleSegment;  // per refined triangle, index into segments
  std::vector<int> sourceTriangle;   // per refined triangle, the input triangle it lies in
  std::vector<Segment> segments;     // segments[0] is the root
  std::vector<Reparenting> reparented;
  /// Per joint, the segment whose weight it counts towards (its own or the one it is contracted into).
  std::vector<int> jointSegment;

  // Figures (see segment_metrics.h).
  bool treeValid = false;          // checkSegmentation found nothing
  double boundaryBalance = 0;      // mean |w_p - w_c| / (w_p + w_c) over boundary vertices
  double boundaryBalanceNaive = 0; // the same for the per-triangle largest-compliance labelling
  double zigzag = 0;               // median over loops of length / convex-hull perimeter
  double seconds = 0;              // wall time of segmentCharacter
  std::vector<std::string> notes;  // decisions worth telling a person (merges, contractions)
};

}  // namespace sm
