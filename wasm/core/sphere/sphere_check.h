// Bijectivity of a closed spherical mesh: every triangle strictly counter-clockwise (exact
// predicate) and the triangles covering the sphere once (total spherical area 4π, not a
// multiple). Together these make the embedding a bijection onto the sphere.
#pragma once

#include <string>

#include "sphere/progressive_mesh.h"
#include "sphere/sphere_param.h"

namespace sm {

/// Triangles of `sphere` (all of them, or only those active in `mesh`) that are not strictly
/// counter-clockwise on the sphere. Cost: O(F).
int countInverted(const SegmentSphere& sphere, const ProgressiveMesh* mesh = nullptr);

/// Σ spherical areas / 4π over the same triangles (1 for a bijective embedding). Cost: O(F).
double coverage(const SegmentSphere& sphere, const ProgressiveMesh* mesh = nullptr);

/// Whether the embedding is bijective: no triangle inverted and coverage 1 (to 1e-6).
bool isBijective(const SegmentSphere& sphere, const ProgressiveMesh* mesh = nullptr);

/// det(a, b, c) / (longest chord)²: how far a spherical triangle is from a needle (≤ 0: folded or
/// degenerate). Rounding (a rotation of the sphere) can flip a triangle whose value is near 0.
double triangleThinness(const Vec3& a, const Vec3& b, const Vec3& c);

/// The least triangleThinness over the triangles of `sphere` (1 if it has none). Cost: O(F).
double thinnestTriangle(const SegmentSphere& sphere);

/// Throws InvariantError naming `when` if the embedding is not bijective.
void requireBijective(const SegmentSphere& sphere, const ProgressiveMesh* mesh, const std::string& when);

}  // namespace sm
