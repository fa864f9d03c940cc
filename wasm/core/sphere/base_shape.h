// Projecting the base shape onto the unit sphere (reference ch. 5.2, Fig. 5.4).
//
//  - Root: the tetrahedron, centred at its centroid, by rays from the centre. A tetrahedron that
//    is flat or inside out in 3D (its four vertices are whatever decimation left) would project
//    inverted or to slivers; it is then replaced by a regular one with the same combinatorics.
//  - Non-root: the open pyramid onto the right circular cone of maximal volume inscribed in the
//    unit sphere: height 4/3, apex on the sphere (the representative vertex), base circle at
//    height −1/3 below the centre carrying the parent loop in loop order, spaced by the loop's 3D
//    arc length (every edge at least a tenth of the mean edge), starting at the azimuth of the loop's first vertex. The cone axis is the normal
//    of the loop's least-squares plane (SVD), pointing to the segment's side. The cap vertex goes
//    to the pole opposite the apex.
// Both are expressed in the sphere frame: the joint's dress-pose orientation (frame^T · direction).
#pragma once

#include <vector>

#include "character/character.h"
#include "sphere/progressive_mesh.h"
#include "sphere/sphere_param.h"

namespace sm {

/// The rotation part of a dress pose (nearest rotation by SVD; a mirror is turned proper).
Mat3 dressOrientation(const Mat4& dressPose);

/// The maximal-volume inscribed cone for a loop with bind positions `loop` (segment on the left
/// seen from outside): apex direction and base-circle points (unit vectors, bind-space
/// directions), one per loop vertex. Cost: O(n).
struct InscribedCone {
  Vec3 axis;                 // unit apex direction
  std::vector<Vec3> circle;  // unit vectors at height −1/3 along `axis`
};
InscribedCone inscribedCone(const std::vector<Vec3>& loop);

/// Sets sphere.frame and the sphere positions of the base shape's vertices (sphere.baseVertices).
/// Throws InvariantError if the base shape is not the expected tetrahedron / pyramid.
void projectBaseShape(SegmentSphere& sphere, const ProgressiveMesh& mesh, const Skeleton& skeleton);

}  // namespace sm
