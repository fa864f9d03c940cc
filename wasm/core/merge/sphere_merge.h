// Stage 3: sphere merging by major joints (reference ch. 6.1; METHOD.md §3).
//
// A segment whose joint is not major is merged into its parent's sphere, recursively, until the
// spheres left are those of major joints. On the parent's sphere the child's shield (the fan
// from the child's loop to the copy of its representative vertex) is exactly the child's base
// shape seen from the other side: the child's decimation left its representative vertex joined to
// every vertex of that loop. So merging is replaying the child's vertex splits there: the child's
// own triangles replace the shield fan, its collapses are redone on the joined mesh, and its
// vertices are inserted back in reverse order by the same progressive embedding as stage 2
// (kernel samples by Eq. 5.2, AMSE, the distortion relaxation), with the parent's vertices held
// fixed and only the merged region counted. Grandchildren's shields come along with the child's
// triangles and are merged the same way if their joints are not major.
//
// Invariants (checked): the joined mesh is closed and manifold, every replayed collapse keeps the
// link condition, and the merged sphere is bijective (every triangle strictly counter-clockwise,
// area 4π) — after every insertion and sweep when options.checkEveryStep.
#pragma once

#include <vector>

#include "sphere/embed.h"
#include "sphere/sphere_param.h"

namespace sm {

/// One major segment's sphere after merging.
struct MergedSphere {
  SegmentSphere sphere;              // shields: only those of major descendants remain
  std::vector<int> vertexSegment;    // per local vertex: the segment it belongs to (its own
                                     // segment for shield copies); -1 for the cap
  std::vector<int> mergedSegments;   // the non-major segments merged in, in merge order
  int inverted = 0;                  // after merging (0: checked)
};

/// The merge's embedding: stage 2's, but relaxing vertex by vertex. With stage 2's global solver
/// the built-in quadruped's head shield, replayed inside its merged neck, was squeezed to loop
/// edges of 4e-14 rad (3e-4 vertex by vertex), and the root's exact alignment then failed: two
/// boundary vertices within 1e-9 rad make its RBF system singular.
EmbedOptions mergeEmbedOptions();

/// Each merged sphere, once its children are in: stage 2's final relaxation (its global solver;
/// the parent loop, the cap and the loops between merged segments held, so that every region
/// stays where stage 2 put its shield). The replay alone leaves what its insertions made: on
/// stage 2's spheres, the built-in quadruped's Spine2 band inside Spine1's sphere as spikes of
/// 0.5 rad for 3D edges of 0.02 (thinness 1e-7, E 957 per triangle) around Chest's shield, with a
/// third of its share of Spine2's region by 3D area; relaxed, thinness 0.019 and 0.6 of its share.
/// Relaxed with those loops free, biped↔quadruped by roots and heads (everything merged into the
/// roots) folded in 48 685 triangles of its morph instead of 2 799: the regions drift apart.
DistortionRelaxOptions mergedSphereRelax();

/// Merges every segment of `p` whose `major[s]` is false into its parent, recursively up to a
/// major one; returns one MergedSphere per major segment, in segment order. The root segment must
/// be major (InputError otherwise). Cost: about that of stage 2 for the merged segments.
std::vector<MergedSphere> mergeSpheres(const SphereParameterization& p, const std::vector<uint8_t>& major,
                                       const EmbedOptions& options = mergeEmbedOptions(),
                                       const DistortionRelaxOptions& mergedRelax = mergedSphereRelax());

}  // namespace sm
