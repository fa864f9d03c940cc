// Measures on the unit sphere and on 3D triangles, and the reference's distortion formulas:
// Eq. 5.1 (collapse cost), Eq. 5.2 (insertion distortion), Eq. 5.3 (AMSE), Eq. 7.1 (angle
// distortion), Eq. 7.2 (area distortion). Points on the sphere are unit vectors.
#pragma once

#include "common/math.h"

namespace sm {

/// Great-circle distance between unit vectors a and b (radians, [0, π]).
double arcLength(const Vec3& a, const Vec3& b);

/// Area of the spherical triangle (a, b, c) of unit vectors: its spherical excess, by
/// tan(E/2) = |a·(b×c)| / (1 + a·b + b·c + c·a) (stable for small triangles). Unsigned, [0, 2π).
double sphericalArea(const Vec3& a, const Vec3& b, const Vec3& c);
/// The same from det = a · (b × c) and den = 1 + a·b + b·c + c·a (for callers that have them).
double sphericalAreaOf(double det, double den);

/// Angle at `at` between the great arcs to b and to c (radians, [0, π]).
double sphericalCornerAngle(const Vec3& at, const Vec3& b, const Vec3& c);

/// The central-projection barycentric coordinates of unit x in the spherical triangle (p, q, r):
/// the weights of the point of the flat triangle that x projects to (great arcs map to straight
/// segments, so a point on an edge gets a zero weight). Clamped to [0, 1] and summing to 1.
Vec3 sphereBarycentric(const Vec3& x, const Vec3& p, const Vec3& q, const Vec3& r);

double planarArea(const Vec3& a, const Vec3& b, const Vec3& c);
/// The triangle (a, b, c) in a frame of its own plane: the columns are b − a and c − a as 2D
/// vectors (b − a along x, c on the positive side). Zero if a == b.
Eigen::Matrix2d planarEdges(const Vec3& a, const Vec3& b, const Vec3& c);
/// The square of the triangle's longest edge: the shape margins compare det(a, b, c) against it.
double longestChordSquared(const Vec3& a, const Vec3& b, const Vec3& c);
/// det(a, b, c) / (longest chord)², 0 for coincident points: the shape margin that the kernel
/// searches and relaxations keep triangles above (scale-free, negative when clockwise).
double shapeMargin(const Vec3& a, const Vec3& b, const Vec3& c);
/// Angle at `at` between the segments to b and to c (radians, [0, π]).
double planarCornerAngle(const Vec3& at, const Vec3& b, const Vec3& c);

/// Aspect ratio R / (2r) of the triangle (circumradius over twice the inradius): 1 for an
/// equilateral triangle, growing without bound as it degenerates (+inf when degenerate). Used
/// for the 3D triangles of Eq. 5.1 and the chord triangles of spherical triangles in Eq. 5.2.
double aspectRatio(const Vec3& a, const Vec3& b, const Vec3& c);
/// The same from the side lengths x = |b − c|, y = |c − a|, z = |a − b| (for callers that have them).
double aspectRatioOfSides(double x, double y, double z);

/// Gaussian curvature at a vertex as its angle defect 2π − Σ corner angles (radians).
inline double angleDefect(double cornerAngleSum) { return 2 * 3.14159265358979323846 - cornerAngleSum; }

/// Eq. 5.1: cost(v1 → v2) = Σ AR(t) over the triangles around the merged vertex, divided by the
/// Gaussian curvature g(v1). The curvature enters by magnitude with a floor (`curvatureFloor`, >
/// 0, radians): flat and saddle vertices must not get infinite or negative cost.
inline double collapseCost(double aspectRatioSum, double gaussianCurvature, double curvatureFloor) {
  const double g = gaussianCurvature < 0 ? -gaussianCurvature : gaussianCurvature;
  return aspectRatioSum / (g > curvatureFloor ? g : curvatureFloor);
}

/// Eq. 5.2: d(v) = Σ_t (k·A_s(t)/A(t) + A(t)/(k·A_s(t)))^θ1 · AR(t_s)^θ2 over the n triangles
/// around v, k = ΣA / ΣA_s (3D areas A, spherical areas A_s, chord aspect ratios AR). Areas are
/// floored at `areaFloor` so that a degenerate triangle costs much but finitely. `k` > 0 replaces
/// the 1-ring ratio by a given one.
double insertionDistortion(const double* area3d, const double* areaSphere, const double* aspect,
                           int n, double theta1, double theta2, double areaFloor, double k = 0);

/// Eq. 5.3: AMSE = (1/n) Σ arc²(v_j − v̂_j) over a vertex's n neighbours, from their arc
/// displacements (radians).
double arcMeanSquaredError(const double* arcDisplacements, int n);

/// Eq. 7.1: ln(angle on the sphere / angle in 3D).
double angleDistortion(double sphereAngle, double angle3d);

/// Eq. 7.2: ln((A_s / ΣA_s) / (A / ΣA)), each area normalized by its own total.
double areaDistortion(double areaSphere, double totalAreaSphere, double area3d, double totalArea3d);

}  // namespace sm
