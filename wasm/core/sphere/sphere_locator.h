// A closed sphere mesh as a surface to look points up in: the triangle that holds a unit vector,
// found by a visibility walk across its edges from a hint, and the surface point there.
//
// Used where one side's sphere is read at the other side's points: the correspondence
// relaxation (remesh/correspondence_relax.cpp) and the alignment's check of a tip move
// (align/tip_alignment.cpp). A walk from the last point's triangle is a few steps when the points
// come in mesh order; on a non-Delaunay mesh it can cycle, and then every triangle is tried.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "sphere/sphere_param.h"

namespace sm {

class SphereLocator {
 public:
  /// `surface`: per vertex of `s`, its surface point (its bind position, or that placed in another
  /// frame). Throws InvariantError "`what` is not closed" if `s` is not.
  SphereLocator(const SegmentSphere& s, std::vector<Vec3> surface, const std::string& what);
  /// With the bind positions as the surface.
  SphereLocator(const SegmentSphere& s, const std::string& what) : SphereLocator(s, s.position, what) {}

  /// The triangle containing unit p (on its edges included), walking from `from` (< 0: from the
  /// first); −1 if none does.
  int locate(const Vec3& p, int from) const;
  /// The surface point at unit p, in triangle f (central-projection barycentrics, clamped).
  Vec3 point(int f, const Vec3& p) const;

  const SegmentSphere& sphere() const { return s_; }
  const Vec3& surface(int v) const { return surface_[v]; }
  /// The triangle across edge k (corner k to k + 1) of triangle f.
  int neighbour(int f, int k) const { return next_[f][k]; }

 private:
  const SegmentSphere& s_;
  std::vector<std::array<int, 3>> next_;
  std::vector<Vec3> surface_;
};

}  // namespace sm
