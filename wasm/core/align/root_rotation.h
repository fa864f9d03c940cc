// Eq. 6.1: the rotation that aligns the root sphere of character B with the root sphere of A
// (reference §6.2.1, Alg. 6 line 3): R_root = argmin (1/m) Σ_j arc(a_j, R·b_j)² over m
// corresponding unit vectors — on the root spheres, the representative vertices of the paired
// children, a_j on A's sphere and b_j on B's.
//
// Solved in two steps:
//  1. the least-squares chord rotation (Wahba's problem, solved as Kabsch does with an SVD of
//     H = Σ b_j a_jᵀ and the reflection fix R = V·diag(1, 1, det(V Uᵀ))·Uᵀ; no centring: the
//     rotation is about the sphere's centre). It minimizes Σ |a_j − R b_j|², not arcs, so it is
//     exact without noise and a close start with it;
//  2. Gauss–Newton on SO(3) for the arc objective itself: residuals e_j = log_{c_j}(a_j) (the
//     tangent vector at c_j = R b_j towards a_j, of length arc(a_j, c_j)), steps R ← exp([ω]×)·R
//     with ω = (Σ I − c_j c_jᵀ)⁺ · Σ c_j × e_j — the exact gradient preconditioned by the
//     small-arc Hessian, so always a descent direction — and step halving until the cost does not
//     increase. The result is never worse than step 1 (`cost <= kabschCost`).
//
// Degenerate input:
//  - m = 0: the identity (RotationFit::Identity);
//  - when all a_j or all b_j are parallel (m = 1 among them; antipodal counts as parallel) the
//    pairs fix only where one direction goes and the twist about it is free: the start is the
//    smallest rotation taking that direction of B onto that of A (for m = 1: b onto a, so the cost
//    is 0), and refinement steps never turn about the free axis (RotationFit::Minimal);
//  - otherwise the minimizer is unique near the start (RotationFit::Unique). m = 2 is not special:
//    the two pairs are placed symmetrically, each off by half the difference of their arcs.
#pragma once

#include <cstdint>
#include <span>

#include "common/math.h"

namespace sm {

struct RootRotationOptions {
  int maxIterations = 50;        // Gauss–Newton steps after step 1, >= 0 (0: step 1's rotation)
  double stepTolerance = 1e-15;  // rad, >= 0: stop once a step turns by less
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

enum class RotationFit : uint8_t {
  Identity,  // no pairs
  Minimal,   // only one direction is fixed; the twist about it is the minimal rotation's
  Unique,    // the pairs fix the rotation
};

struct RootRotation {
  Mat3 rotation = Mat3::Identity();  // proper rotation (det +1) applied to B's sphere
  double cost = 0;        // Eq. 6.1 at `rotation`: mean arc² (rad²)
  double kabschCost = 0;  // Eq. 6.1 at step 1's rotation (>= cost)
  int iterations = 0;     // accepted Gauss–Newton steps
  RotationFit fit = RotationFit::Identity;
};

/// Eq. 6.1 for the pairs (a[j], b[j]): unit vectors (|‖v‖ − 1| <= 1e-9), a.size() == b.size();
/// InputError otherwise, naming the vector. Cost: O(m) per Gauss–Newton step, a few steps.
RootRotation rootRotation(std::span<const Vec3> a, std::span<const Vec3> b, const RootRotationOptions& options = {});

/// The objective of Eq. 6.1: (1/m) Σ arc(a_j, r·b_j)² (rad²; 0 when m = 0). No input checks.
double rootRotationCost(std::span<const Vec3> a, std::span<const Vec3> b, const Mat3& r);

}  // namespace sm
