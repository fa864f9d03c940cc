// Area- and angle-faithful relaxation of a spherical embedding, never leaving the kernel: vertex
// by vertex, or all vertices at once.
//
// Eq. 5.2 and AMSE place vertices well locally, but nothing in them moves area across the
// sphere: a region squeezed at a coarse level stays squeezed, and Eq. 7.2 (reference ch. 7.1)
// measures exactly that. This pass minimizes, over the movable vertices,
//
//   E = Σ_t  C_t + λ · (a_t + 1/a_t),
//
//  - C_t = (σ1² + σ2²) / (2 σ1 σ2), the conformal (MIPS) distortion of the linear map from the
//    rest triangle to the chord triangle (the triangle of its three unit vectors): 1 when the
//    shape is kept up to scale;
//  - a_t = A(t) / (s · A_rest(t)), the spherical area against the rest area, s the sphere's
//    spherical area per unit rest area: 1 when the area is kept, and a barrier as the spherical
//    triangle degenerates (which its chord triangle alone would not show: three points on one
//    great circle span a fat chord triangle). A(t) = 4·tan(E/4) of the spherical excess E
//    (areaMeasure): E to within E³/48, smooth and monotone for every E < 2π (a base
//    tetrahedron's triangles have E = π), and free of the atan2 that made up a fifth of the
//    stage's time.
//
// Every triangle counts the same, as the figures of Eq. 7.2 do. Rest shapes: an own triangle's 3D
// triangle; a shield triangle's 3D triangle with the child's representative copy moved to the
// centre of the child's loop (the shield then stands for the cross-section it fills, not for the
// whole limb); cap triangles never move. A rest triangle smaller than `areaFloor` of the mean
// becomes an equilateral one of that area, so that a sliver left by a cut does not lock its
// neighbours.
//
// Two solvers, both keeping every triangle strictly counter-clockwise by the exact predicate (and
// its shape margin) after every step, so the embedding stays bijective:
//  - VertexNewton: a sweep takes every movable vertex that is not settled: Newton steps in a
//    tangent chart (a finite-difference Hessian; the gradient where it is not positive definite),
//    backtracking until the energy of its triangles decreases. Cost O(F) per sweep, but smooth,
//    sphere-wide errors fall slowly: stage 2 used to end most relaxations at the sweep limit.
//  - GlobalNewton (stage 2's): projected Newton on every movable vertex at once. Each triangle's
//    analytic Hessian in R⁹ (relaxEnergyHessian) is taken to its corners' tangent planes and
//    projected to positive semi-definite; the sum is solved by sparse LDLᵀ (pattern analysed once
//    per call); then a backtracking line search over the whole sphere. Where one triangle at its
//    margin blocks every step, a few vertex sweeps free it and the global steps resume. On the
//    corpus it ends lower than VertexNewton (fox Eq. 7.1 0.443 → 0.360, cesium_man 0.372 → 0.275)
//    in fewer iterations. Cost per iteration: O(F) plus the factorization.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "sphere/progressive_mesh.h"
#include "sphere/sphere_param.h"

namespace sm {

struct DistortionRelaxOptions {
  /// VertexNewton: vertex by vertex (Gauss–Seidel), a sweep per iteration. GlobalNewton: every
  /// movable vertex at once, projected Newton on the sparse Hessian (maxSweeps its iterations).
  enum class Solver { VertexNewton, GlobalNewton };
  Solver solver = Solver::VertexNewton;
  int maxSweeps = 30;        // >= 0 (0: off)
  int stepsPerVertex = 2;    // accepted steps per vertex per sweep, >= 1
  double areaWeight = 2;     // λ, >= 0 (1 left fox's root sphere at 0.995 within e²; 4 cost angle)
  /// ω: Newton steps start at ω times the step, in [1, 2). Like successive over-relaxation, it
  /// speeds up the slow, smooth part of vertex-by-vertex convergence (1.5: fox's root sphere went
  /// from 0.995 to 0.998 within e² at the same sweep count).
  double overRelaxation = 1.5;
  double tolerance = 1e-4;   // stop when a sweep lowers E by less than this fraction
  /// A vertex is visited again only after it or a neighbour moved more than this share of its
  /// shortest arc (0: every vertex every sweep).
  double settled = 1e-3;
  double areaFloor = 1e-2;   // rest areas below this share of the mean become equilateral
  /// Shield triangles' rest areas are scaled by this (> 0; 1 in stage 2). The alignment's shield
  /// layout makes shields small, so that they can move past one another.
  double shieldArea = 1;
  /// Moves keep det(x, p, q) >= margin · (longest chord)² in every triangle (or no worse than
  /// before where one is already below), as kernel_search.h does: a needle left on the sphere
  /// leaves a later insertion next to it no room.
  double margin = 1e-5;
};

/// Relaxes the active movable vertices of `mesh` (positions in sphere.sphere; the parent loop and
/// the cap stay fixed), except those flagged in `held` (vertices past its end are not held): a caller
/// that holds loops or shields where they are says so here. `afterSweep` (may be empty) is called
/// after every sweep. Returns the sweeps run.
int relaxDistortion(SegmentSphere& sphere, const ProgressiveMesh& mesh, const DistortionRelaxOptions& options,
                    const std::vector<uint8_t>& held = {}, const std::function<void()>& afterSweep = {});

/// 4·tan(E/4) of the spherical excess E of the triangle (a, b, c).
double areaMeasure(const Vec3& a, const Vec3& b, const Vec3& c);

/// E of one triangle: rest corners (2D, counter-clockwise), scale s, corners x on the sphere.
/// +inf when degenerate. Exposed for tests.
double relaxEnergy(const std::array<Vec2, 3>& rest, double s, double areaWeight, const std::array<Vec3, 3>& x);

/// The same E with its gradient and Hessian in the corners' 3D coordinates (corner k at rows
/// 3k…3k+2), the global solver's per-triangle model. False where E is +inf. Exposed for tests.
bool relaxEnergyHessian(const std::array<Vec2, 3>& rest, double s, double areaWeight, const std::array<Vec3, 3>& x,
                        double& energy, Eigen::Matrix<double, 9, 1>& gradient, Eigen::Matrix<double, 9, 9>& hessian);

}  // namespace sm
