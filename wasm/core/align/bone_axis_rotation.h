// R⊥ of Alg. 6 line 7: the twist about the bone axis that best matches sphere j of character B to
// sphere j of A, minimizing Eq. 6.5 over the angle φ (reference §6.2.1, Eq. 6.2–6.5, Listing A.3,
// Fig. 6.2).
//
// Inputs, all unit vectors in one frame: A's, after the previous steps have aligned the parent
// spheres and turned sphere j of B by R_pat = R_A,j,d · R_B,j,d⁻¹ (so both parent boundary loops
// lie on about one circle around the axis):
//   axis      the bone axis on sphere j; R⊥(φ) turns by φ about it, right-handed
//   loopA     A's parent boundary loop on sphere j (p vertices, any start, counter-clockwise)
//   partnerA  per vertex of loopA, the same character vertex on A's parent sphere (there it lies on
//             the child boundary of sphere j: μ of Eq. 6.3)
//   loopB     B's parent boundary loop on sphere j before R⊥ (q vertices; q may differ from p)
//   partnerB  per vertex of loopB, the same vertex on B's parent sphere (aligned with A's)
//   childA    the representative vertices of sphere j's m paired children on A's sphere j
//   childB    the same children on B's sphere j before R⊥, matched to childA by index
//
// Cost of an angle φ: loopB is turned by φ (its polar angles grow by φ; the partners do not move,
// they are on the parent spheres) and Eq. 6.2–6.3 (loop_correspondence.h) give each vertex a of A
// a target p_a between B's partners and each vertex b of B a target p_b between A's. Eq. 6.4:
//   cost_a = ½ arc(partnerA[a], p_a)   (½: in the exact alignment each side moves half-way)
//   cost_b = ½ arc(partnerB[b], p_b)
//   cost_k = arc(childA[k], R⊥(φ)·childB[k])
// and with P = mean_a cost_a² + mean_b cost_b², C = mean_k cost_k², Eq. 6.5 is
//   Eq65Form::Product  P^α · C^β, as printed;
//   Eq65Form::OnePlus  (1 + P)^α · (1 + C)^β, as Listing A.3 computes it (which drops Eq. 6.4's ½;
//                      we keep it): for arcs well below a radian it is ≈ 1 + αP + βC, a weighted
//                      sum, where Product weighs relative changes and a zero factor hides the other.
// With no children (m = 0) the C factor is dropped; with no loops (p = q = 0), the P factor.
//
// A third factor, not in the reference, when γ > 0 and the caller gives the two segments' surfaces
// (`surface`, piecewise_roll.h's fit of the bind positions over the spheres): S(φ) = 2(ρ − c·cos φ
// − s·sin φ), ρ = √(c² + s²), the relative misfit of the surfaces' moments less its least value,
// in [0, 4ρ]; (1 + S)^γ (OnePlus) or S^γ (Product). The loops and the children say where a
// segment's boundary and its children's shields lie; the surface says which way on the sphere
// leads which way on the limb, the feature the piece-wise baseline turns by. Without it, Eq. 6.5
// lost to that baseline on ε at u = ½ on 4 of the 8 test pairs (hierarchical_alignment.h).
//
// Search: the cost at `scanSteps` angles evenly over [−window, window] (the whole circle when
// window = π), then golden-section search between the neighbours of the best one, down to
// `tolerance`. The cost is continuous in φ but has kinks
// where a vertex passes one of the other loop, so no derivatives are used; the scan keeps the
// search from a local minimum as long as the best basin is wider than two scan steps.
#pragma once

#include <numbers>
#include <span>
#include <vector>

#include "align/loop_correspondence.h"
#include "common/math.h"

namespace sm {

enum class Eq65Form : uint8_t { Product, OnePlus };

struct BoneAxisOptions {
  double alpha = 0.8;        // Eq. 6.5 exponent of the parent-space term P, >= 0
  double beta = 0.2;         // Eq. 6.5 exponent of the child term C, >= 0
  double gamma = 0;          // exponent of the surfaces' term S (BoneAxisInput::surface), >= 0
  /// OnePlus by default: with Product, a child term near zero hides the parent term, and R⊥ then
  /// left horse↔deer's loops turned by up to π against each other on their parent spheres, which
  /// no fold-free exact alignment could undo; OnePlus (the reference's own code) keeps both terms.
  Eq65Form form = Eq65Form::OnePlus;
  /// R⊥ is searched over [−window, window] (rad, in (0, π]; π: the whole circle). Eq. 6.5 alone is
  /// flat in φ about near-circular loops (an upper arm's, a shin's): its minima hundreds of degrees
  /// apart differ by a few percent, and the lowest is as often the limb turned inside out. The
  /// hierarchical alignment therefore searches about R_pat, the dress poses' answer
  /// (AlignOptions::boneAxis), as Alg. 6 refines R_pat rather than replaces it.
  double window = std::numbers::pi;
  int scanSteps = 720;       // angles scanned over the window, >= 8
  double tolerance = 1e-10;  // rad, > 0: width of the golden-section bracket at which it stops
  /// Throws InputError naming the first option out of range.
  void validate() const;
};

/// Views of the caller's arrays (see the top of this file); they must outlive the objects below.
struct BoneAxisInput {
  Vec3 axis = Vec3::UnitZ();
  std::span<const Vec3> loopA, partnerA, loopB, partnerB;
  std::span<const Vec3> childA, childB;
  /// The two segments' surfaces (piecewise_roll.h): their fit is c·cos φ + s·sin φ + const, and
  /// S(φ) = 2(√(c² + s²) − c·cos φ − s·sin φ) ≥ 0 its misfit's part that turns with φ. (0, 0): none.
  Vec2 surface = Vec2::Zero();
};

/// Eq. 6.5 as a function of φ, prepared once (loops sorted by angle, children split about the
/// axis) and evaluated without allocating. Construction checks the input: unit vectors, loops
/// with their partners as makePolarLoop wants, both loops empty or both not, childA and childB of
/// equal length; InputError otherwise. Cost: O((p + q) log(p + q) + m) to build,
/// O(p log q + q log p + m) per evaluation.
class BoneAxisCost {
 public:
  BoneAxisCost(const BoneAxisInput& input, const BoneAxisOptions& options = {});

  /// Eq. 6.5 at angle φ (rad, any value). 0 when there is nothing to align.
  double operator()(double phi) const;
  /// P and C of Eq. 6.5 at φ (each 0 when its terms are absent).
  double parentTerm(double phi) const;
  double childTerm(double phi) const;
  double surfaceTerm(double phi) const;
  bool hasSurface() const { return options_.gamma > 0 && surface_.squaredNorm() > 0; }

  bool hasLoops() const { return hasLoops_; }
  bool hasChildren() const { return !childA_.empty(); }
  const PolarFrame& frame() const { return frame_; }

 private:
  BoneAxisOptions options_;
  PolarFrame frame_;
  bool hasLoops_ = false;
  PolarLoop loopA_, loopB_;
  std::vector<Vec3> childA_;
  Vec2 surface_ = Vec2::Zero();
  std::vector<Vec3> childAlong_, childAcross_, childTurned_;  // childB = along + across; turned = axis × across
};

struct BoneAxisRotation {
  double angle = 0;                  // φ, rad, in (−π, π]
  Mat3 rotation = Mat3::Identity();  // R⊥ = rotation by `angle` about the axis
  double cost = 0;                   // Eq. 6.5 at `angle`
  bool determined = false;           // false when there was nothing to align (no loops, no children): φ = 0
};

/// R⊥ for `input` (checked as BoneAxisCost does). Cost: scanSteps + about
/// 2.1·ln(4π / (scanSteps · tolerance)) evaluations of BoneAxisCost (760 with the defaults).
BoneAxisRotation boneAxisRotation(const BoneAxisInput& input, const BoneAxisOptions& options = {});

}  // namespace sm
