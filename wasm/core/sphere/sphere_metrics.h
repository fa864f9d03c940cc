// Parameterization quality (reference ch. 7.1): Eq. 7.2 area distortion per own triangle
// (normalized per sphere: the segment's 3D area and the same triangles' spherical area), Eq. 7.1
// angle distortion per corner (angles between great-circle arcs against 3D angles), inverted
// triangles. Shield and cap triangles are not counted in the distortions.
#pragma once

#include <vector>

#include "sphere/sphere_param.h"

namespace sm {

/// Per own triangle of `sphere`, Eq. 7.2 (ln of the normalized area ratio; ±inf for a triangle
/// of zero area on one side).
std::vector<double> areaDistortions(const SegmentSphere& sphere);

/// Fills sphere.figures (inverted over all triangles, distortions over own triangles).
void measureSphere(SegmentSphere& sphere);

/// Totals over every sphere's own triangles: fractions and medians over the union, the mean
/// angle distortion over all their corners, inverted and fallbacks summed.
SphereFigures totalFigures(const std::vector<SegmentSphere>& spheres);

}  // namespace sm
