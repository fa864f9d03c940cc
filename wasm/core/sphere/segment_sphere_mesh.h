// The closed local mesh of one segment's sphere (see sphere_param.h): own triangles, one shield
// fan per child to a copy of the child's representative vertex, and for a non-root segment a cap
// fan closing the parent side. Sphere positions are left unset (stage 2 fills them).
#pragma once

#include <vector>

#include "segment/segmentation.h"
#include "sphere/sphere_param.h"

namespace sm {

/// Builds segment s's local mesh over `seg` (chords already split, see split_chords.h).
/// `representativeSource[c]` is the mesh vertex chosen as representative of each child c of s.
/// Cost: O(F) (one pass over the triangles).
SegmentSphere buildSegmentSphereMesh(const Segmentation& seg, int s, const std::vector<int>& representativeSource);

/// The whole surface as one root sphere (single-sphere baseline), joint = `rootJoint`.
SegmentSphere buildWholeSphereMesh(const Mesh& mesh, int rootJoint);

}  // namespace sm
