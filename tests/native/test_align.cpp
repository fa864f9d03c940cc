// Stage 4's mathematics, hierarchical alignment (reference §6.2): Eq. 6.1 (root rotation),
// Eq. 6.2–6.3 (loop correspondence), Eq. 6.4–6.5 (the twist about the bone axis) and Eq. 6.6 (the
// RBF displacement), each on known answers: synthetic rotations recovered exactly, hand-computed
// λ and costs, reproduced constraints and linear fields.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "align/bone_axis_rotation.h"
#include "align/loop_correspondence.h"
#include "align/piecewise_roll.h"
#include "align/rbf_displacement.h"
#include "align/root_rotation.h"
#include "common/error.h"
#include "sphere/spherical_geometry.h"

namespace {

using sm::Mat3;
using sm::Vec3;
constexpr double kPi = std::numbers::pi;
const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();

double deg(double d) { return d * kPi / 180; }

Mat3 turn(double angle, const Vec3& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

// The angle of the rotation r1ᵀ·r2 (rad).
double rotationGap(const Mat3& r1, const Mat3& r2) { return Eigen::AngleAxisd(r1.transpose() * r2).angle(); }

struct Random {
  std::mt19937_64 engine{12345};
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine); }
  Vec3 unit() {
    for (;;) {
      const Vec3 v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      if (v.norm() > 0.1 && v.norm() <= 1) return v.normalized();
    }
  }
  Mat3 rotation() { return turn(uniform(0.1, kPi - 0.1), unit()); }
};

// The point at polar angle θ and height h about `axis` in `frame` (a unit vector).
Vec3 onCircle(const sm::PolarFrame& frame, double theta, double height = 0) {
  const double r = std::sqrt(1 - height * height);
  return height * frame.axis + r * (std::cos(theta) * frame.u + std::sin(theta) * frame.w);
}

std::vector<Vec3> circle(const sm::PolarFrame& frame, const std::vector<double>& degrees, double height = 0) {
  std::vector<Vec3> out;
  for (double d : degrees) out.push_back(onCircle(frame, deg(d), height));
  return out;
}

std::vector<Vec3> turnAll(const Mat3& r, const std::vector<Vec3>& v) {
  std::vector<Vec3> out;
  for (const Vec3& x : v) out.push_back(r * x);
  return out;
}

// ---- Eq. 6.1 -------------------------------------------------------------------------------

TEST(AlignRootRotation, RecoversARandomRotationExactly) {
  Random rnd;
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 q = rnd.rotation();
    std::vector<Vec3> b(3 + trial);
    for (Vec3& v : b) v = rnd.unit();
    const std::vector<Vec3> a = turnAll(q, b);
    const sm::RootRotation r = sm::rootRotation(a, b);
    EXPECT_EQ(r.fit, sm::RotationFit::Unique);
    EXPECT_LT(rotationGap(r.rotation, q), 1e-12) << "trial " << trial;
    EXPECT_LT(r.cost, 1e-24);
    EXPECT_NEAR(r.rotation.determinant(), 1, 1e-14);
  }
}

TEST(AlignRootRotation, WithNoiseItIsCloseAndNeverWorseThanKabsch) {
  Random rnd;
  int improved = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Mat3 q = rnd.rotation();
    const double noise = trial < 15 ? 0.02 : 0.3;
    std::vector<Vec3> a, b;
    for (int j = 0; j < 6; ++j) {
      b.push_back(rnd.unit());
      a.push_back((q * b.back() + noise * Vec3(rnd.uniform(-1, 1), rnd.uniform(-1, 1), rnd.uniform(-1, 1))).normalized());
    }
    const sm::RootRotation r = sm::rootRotation(a, b);
    EXPECT_LE(r.cost, r.kabschCost) << "trial " << trial;
    EXPECT_LE(r.cost, sm::rootRotationCost(a, b, q) + 1e-15);  // the truth is no better than the optimum
    if (noise > 0.1 && r.cost < r.kabschCost * (1 - 1e-6)) ++improved;
    if (noise < 0.1) EXPECT_LT(rotationGap(r.rotation, q), 0.03) << "trial " << trial;
    // A local minimum of Eq. 6.1: no small turn about any axis lowers it.
    for (const Vec3& axis : {X, Y, Z, Vec3(1, 1, 1).normalized()})
      for (double eps : {1e-5, -1e-5})
        EXPECT_GE(sm::rootRotationCost(a, b, turn(eps, axis) * r.rotation), r.cost - 1e-15);
  }
  EXPECT_GE(improved, 12);  // arcs are not chords: with large residuals the refinement matters
}

TEST(AlignRootRotation, TheCostNeverIncreasesStepByStep) {
  Random rnd;
  for (int trial = 0; trial < 10; ++trial) {
    const Mat3 q = rnd.rotation();
    std::vector<Vec3> a, b;
    for (int j = 0; j < 8; ++j) {
      b.push_back(rnd.unit());
      a.push_back((q * b.back() + 0.5 * rnd.unit()).normalized());
    }
    double previous = INFINITY;
    for (int steps = 0; steps <= 10; ++steps) {
      sm::RootRotationOptions options;
      options.maxIterations = steps;
      const sm::RootRotation r = sm::rootRotation(a, b, options);
      if (steps == 0) EXPECT_EQ(r.cost, r.kabschCost);
      EXPECT_LE(r.cost, previous) << "trial " << trial << ", " << steps << " steps";
      EXPECT_NEAR(r.cost, sm::rootRotationCost(a, b, r.rotation), 1e-15);
      previous = r.cost;
    }
  }
}

TEST(AlignRootRotation, OnePairGivesTheMinimalRotation) {
  const Vec3 b = X, a = Vec3(1, 2, 2).normalized();
  const sm::RootRotation r = sm::rootRotation(std::vector<Vec3>{a}, std::vector<Vec3>{b});
  EXPECT_EQ(r.fit, sm::RotationFit::Minimal);
  EXPECT_LT((r.rotation * b - a).norm(), 1e-15);
  EXPECT_LT(r.cost, 1e-30);
  const Eigen::AngleAxisd aa(r.rotation);  // about b × a, by the arc between them
  EXPECT_NEAR(aa.angle(), sm::arcLength(a, b), 1e-15);
  EXPECT_LT((aa.axis() - b.cross(a).normalized()).norm(), 1e-14);
  // Antipodal: a half turn.
  const sm::RootRotation h = sm::rootRotation(std::vector<Vec3>{-X}, std::vector<Vec3>{X});
  EXPECT_LT((h.rotation * X + X).norm(), 1e-15);
}

TEST(AlignRootRotation, TwoPairsSplitTheDifference) {
  // a: 40° apart, b: 70° apart elsewhere; the best rotation leaves each pair 15° off.
  const std::vector<Vec3> a = {X, Vec3(std::cos(deg(40)), std::sin(deg(40)), 0)};
  const Mat3 q = turn(1.1, Vec3(1, -2, 0.5));
  const std::vector<Vec3> b = {q * X, q * Vec3(std::cos(deg(70)), std::sin(deg(70)), 0)};
  const sm::RootRotation r = sm::rootRotation(a, b);
  EXPECT_EQ(r.fit, sm::RotationFit::Unique);
  EXPECT_NEAR(r.cost, deg(15) * deg(15), 1e-14);
  EXPECT_NEAR(sm::arcLength(a[0], r.rotation * b[0]), deg(15), 1e-7);
  EXPECT_NEAR(sm::arcLength(a[1], r.rotation * b[1]), deg(15), 1e-7);
}

TEST(AlignRootRotation, ParallelTargetsGoToTheSphericalMean) {
  // All a at Y, b at ±25° about X: R takes X (their mean) to Y by the minimal rotation, a quarter
  // turn about Z; each pair is 25° off.
  const std::vector<Vec3> a = {Y, Y, Y};
  const std::vector<Vec3> b = {turn(deg(25), Z) * X, turn(deg(-25), Z) * X, turn(deg(25), Y) * X};
  const sm::RootRotation r = sm::rootRotation(a, b);
  EXPECT_EQ(r.fit, sm::RotationFit::Minimal);
  EXPECT_LE(r.cost, r.kabschCost);
  // The Karcher mean of b is not X exactly (three points), but R·mean is at Y, so check optimality.
  for (const Vec3& axis : {X, Z})
    for (double eps : {1e-5, -1e-5})
      EXPECT_GE(sm::rootRotationCost(a, b, turn(eps, axis) * r.rotation), r.cost - 1e-15);
  // Two symmetric points: exactly the quarter turn about Z.
  const std::vector<Vec3> a2 = {Y, Y}, b2 = {b[0], b[1]};
  const sm::RootRotation r2 = sm::rootRotation(a2, b2);
  EXPECT_LT(rotationGap(r2.rotation, turn(kPi / 2, Z)), 1e-12);
  EXPECT_NEAR(r2.cost, deg(25) * deg(25), 1e-14);
}

TEST(AlignRootRotation, DegenerateAndBadInput) {
  const sm::RootRotation none = sm::rootRotation({}, {});
  EXPECT_EQ(none.fit, sm::RotationFit::Identity);
  EXPECT_TRUE(none.rotation.isIdentity(0));
  EXPECT_EQ(none.cost, 0);
  const std::vector<Vec3> one = {X}, two = {X, Y}, bad = {Vec3(1, 1, 0)};
  EXPECT_THROW(sm::rootRotation(one, two), sm::InputError);
  EXPECT_THROW(sm::rootRotation(bad, one), sm::InputError);
  EXPECT_THROW(sm::rootRotation(std::vector<Vec3>{Vec3(NAN, 0, 0)}, one), sm::InputError);
  sm::RootRotationOptions options;
  options.maxIterations = -1;
  EXPECT_THROW(sm::rootRotation(one, one, options), sm::InputError);
}

// ---- Eq. 6.2–6.3 ---------------------------------------------------------------------------

TEST(AlignLoops, QuarterTurnsMeetHalfWay) {
  const sm::PolarFrame frame(Z);
  const std::vector<Vec3> a = circle(frame, {0, 90, 180, 270}), b = circle(frame, {45, 135, 225, 315});
  const sm::LoopCorrespondence c = sm::correspondLoops(Z, a, a, b, b);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(c.bracketA[i].lambda, 0.5, 1e-15);
    EXPECT_NEAR(c.bracketB[i].lambda, 0.5, 1e-15);
    EXPECT_EQ(c.bracketA[i].first, (i + 3) % 4);  // 0° lies between 315° and 45°
    EXPECT_EQ(c.bracketA[i].second, i);
    EXPECT_EQ(c.bracketB[i].first, i);
    EXPECT_EQ(c.bracketB[i].second, (i + 1) % 4);
    // Partners on the great circle itself: the midpoints are the vertices.
    EXPECT_LT((c.targetA[i] - a[i]).norm(), 1e-15);
    EXPECT_LT((c.targetB[i] - b[i]).norm(), 1e-15);
  }
}

TEST(AlignLoops, IrregularLoopsByHand) {
  // A at 10°, 100°, 200°; B at 0°, 60°, 180°, 300°, listed out of order. By Eq. 6.2:
  //   A on B: 10° in [0, 60]: 1/6; 100° in [60, 180]: 1/3; 200° in [180, 300]: 1/6;
  //   B on A: 0° in [200, 370]: 160/170; 60° in [10, 100]: 50/90; 180° in [100, 200]: 0.8;
  //           300° in [200, 370]: 100/170.
  const Vec3 axis = Vec3(0.2, -0.4, 1).normalized();
  const sm::PolarFrame frame(axis);
  const std::vector<double> degA = {10, 100, 200}, degB = {180, 0, 300, 60};
  // Small circle (height 0.6) for the loops: λ depends on angles only.
  const std::vector<Vec3> a = circle(frame, degA, 0.6), b = circle(frame, degB, 0.6);
  // Partners on a great circle of a turned parent frame: then every target must be the partner
  // of the vertex's own angle, which checks λ, the brackets and the slerp together.
  const Mat3 g = turn(0.9, Vec3(1, 1, 0));
  const std::vector<Vec3> pa = turnAll(g, circle(frame, degA)), pb = turnAll(g, circle(frame, degB));
  const sm::LoopCorrespondence c = sm::correspondLoops(axis, a, pa, b, pb);
  const double lambdaA[] = {1.0 / 6, 1.0 / 3, 1.0 / 6};
  const int firstA[] = {1, 3, 0}, secondA[] = {3, 0, 2};  // indices into degB
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(c.bracketA[i].lambda, lambdaA[i], 1e-14) << i;
    EXPECT_EQ(c.bracketA[i].first, firstA[i]);
    EXPECT_EQ(c.bracketA[i].second, secondA[i]);
    EXPECT_LT((c.targetA[i] - pa[i]).norm(), 1e-14);
  }
  const double lambdaB[] = {0.8, 16.0 / 17, 10.0 / 17, 5.0 / 9};  // for 180°, 0°, 300°, 60°
  const int firstB[] = {1, 2, 2, 0}, secondB[] = {2, 0, 0, 1};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(c.bracketB[i].lambda, lambdaB[i], 1e-14) << i;
    EXPECT_EQ(c.bracketB[i].first, firstB[i]);
    EXPECT_EQ(c.bracketB[i].second, secondB[i]);
    EXPECT_LT((c.targetB[i] - pb[i]).norm(), 1e-14);
  }
}

TEST(AlignLoops, SlerpAndShiftsAndOneVertex) {
  EXPECT_LT((sm::slerp(X, Y, 1.0 / 3) - Vec3(std::cos(deg(30)), std::sin(deg(30)), 0)).norm(), 1e-15);
  EXPECT_LT((sm::slerp(X, X, 0.4) - X).norm(), 1e-15);
  EXPECT_NEAR(sm::wrapAngle(-1e-20), 0, 1e-15);
  EXPECT_NEAR(sm::wrapAngle(-kPi / 2), 1.5 * kPi, 1e-15);
  EXPECT_NEAR(sm::wrapAngle(5 * kPi), kPi, 1e-14);
  const sm::PolarFrame frame(Z);
  const std::vector<Vec3> b = circle(frame, {0, 90, 180, 270});
  const sm::PolarLoop loop = sm::makePolarLoop(frame, b, b, "b");
  // The loop turned by 30°: 50° falls in [30, 120] at 20/90.
  const sm::LoopBracket k = sm::bracketAngle(deg(50), loop, deg(30));
  EXPECT_EQ(k.first, 0);
  EXPECT_EQ(k.second, 1);
  EXPECT_NEAR(k.lambda, 20.0 / 90, 1e-14);
  // Exactly on a vertex: λ = 0 at that vertex.
  const sm::LoopBracket on = sm::bracketAngle(deg(180), loop);
  EXPECT_EQ(on.first, 2);
  EXPECT_NEAR(on.lambda, 0, 1e-14);
  // A one-vertex loop brackets everything by itself, over the whole turn.
  const std::vector<Vec3> single = circle(frame, {90});
  const sm::PolarLoop one = sm::makePolarLoop(frame, single, single, "one");
  const sm::LoopBracket w = sm::bracketAngle(deg(0), one);
  EXPECT_EQ(w.first, 0);
  EXPECT_EQ(w.second, 0);
  EXPECT_NEAR(w.lambda, 0.75, 1e-14);
}

TEST(AlignLoops, BadInputIsNamed) {
  const sm::PolarFrame frame(Z);
  const std::vector<Vec3> a = circle(frame, {0, 120, 240});
  EXPECT_THROW(sm::makePolarLoop(frame, a, std::vector<Vec3>{X}, "a"), sm::InputError);
  EXPECT_THROW(sm::makePolarLoop(frame, {}, {}, "a"), sm::InputError);
  EXPECT_THROW(sm::makePolarLoop(frame, std::vector<Vec3>{Z, X}, std::vector<Vec3>{Z, X}, "a"), sm::InputError);
  EXPECT_THROW(sm::makePolarLoop(frame, std::vector<Vec3>{X, Y}, std::vector<Vec3>{X, -X}, "a"), sm::InputError);
  EXPECT_THROW(sm::PolarFrame(Vec3(0, 0, 2)), sm::InputError);
  try {
    sm::makePolarLoop(frame, std::vector<Vec3>{X, Z}, std::vector<Vec3>{X, Z}, "loop B");
    FAIL();
  } catch (const sm::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("loop B"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vertex 1"), std::string::npos) << e.what();
  }
}

// ---- Eq. 6.4–6.5 ---------------------------------------------------------------------------

// Sphere j of B is A's twisted by −φ about the bone axis: loops on the great circle about it,
// partners on the parent sphere by a fixed rotation G, child representative vertices turned.
struct TwistedPair {
  std::vector<Vec3> loopA, partnerA, loopB, partnerB, childA, childB;
  sm::BoneAxisInput input() const {
    sm::BoneAxisInput in;
    in.axis = axis;
    in.loopA = loopA, in.partnerA = partnerA, in.loopB = loopB, in.partnerB = partnerB;
    in.childA = childA, in.childB = childB;
    return in;
  }
  Vec3 axis;
};

TwistedPair twisted(double phi, bool loops, bool children) {
  TwistedPair t;
  t.axis = Vec3(0.3, -0.2, 1).normalized();
  const sm::PolarFrame frame(t.axis);
  const Mat3 g = turn(0.7, Vec3(-1, 2, 0.3)), untwist = turn(-phi, t.axis);
  if (loops) {
    const std::vector<double> degA = {3, 41, 80, 150, 199, 260, 318}, degB = {20, 95, 170, 240, 300};
    t.loopA = circle(frame, degA);
    t.partnerA = turnAll(g, t.loopA);
    const std::vector<Vec3> trueB = circle(frame, degB);
    t.loopB = turnAll(untwist, trueB);
    t.partnerB = turnAll(g, trueB);
  }
  if (children) {
    Random rnd;
    for (int k = 0; k < 3; ++k) {
      t.childA.push_back(rnd.unit());
      t.childB.push_back(untwist * t.childA.back());
    }
  }
  return t;
}

TEST(AlignBoneAxis, RecoversAKnownTwist) {
  for (double phi : {0.7, -2.5, 3.0, 0.0})
    for (const auto form : {sm::Eq65Form::Product, sm::Eq65Form::OnePlus})
      for (const auto [loops, children] : std::initializer_list<std::pair<bool, bool>>{{true, true}, {true, false}, {false, true}}) {
        const TwistedPair t = twisted(phi, loops, children);
        sm::BoneAxisOptions options;
        options.form = form;
        const sm::BoneAxisRotation r = sm::boneAxisRotation(t.input(), options);
        EXPECT_TRUE(r.determined);
        EXPECT_NEAR(std::remainder(r.angle - phi, 2 * kPi), 0, 1e-6)
            << "φ " << phi << " loops " << loops << " children " << children;
        EXPECT_LT(rotationGap(r.rotation, turn(phi, t.axis)), 1e-6);
        if (loops) {  // the twist undone, every loop vertex's target is its partner
          const sm::BoneAxisCost cost(t.input(), options);
          EXPECT_LT(cost.parentTerm(phi), 1e-28);
        }
      }
}

TEST(AlignBoneAxis, SearchesOnlyItsWindow) {
  // A twist inside the window is found as on the whole circle; one outside it is not: the answer
  // is then the best angle of the window.
  sm::BoneAxisOptions options;
  options.window = kPi / 4;
  for (const auto [loops, children] : std::initializer_list<std::pair<bool, bool>>{{true, true}, {true, false}, {false, true}}) {
    const sm::BoneAxisRotation inside = sm::boneAxisRotation(twisted(-0.6, loops, children).input(), options);
    EXPECT_NEAR(inside.angle, -0.6, 1e-6) << "loops " << loops << " children " << children;
    const TwistedPair far = twisted(2.5, loops, children);
    const sm::BoneAxisRotation outside = sm::boneAxisRotation(far.input(), options);
    EXPECT_LE(std::abs(outside.angle), kPi / 4 + 1e-12);
    const sm::BoneAxisCost cost(far.input(), options);
    for (int i = 0; i <= 1000; ++i) EXPECT_LE(outside.cost, cost(-kPi / 4 + i * kPi / 2000) + 1e-12) << i;
  }
  options.window = 0;
  EXPECT_THROW(sm::boneAxisRotation(sm::BoneAxisInput{}, options), sm::InputError);
  options.window = 4;
  EXPECT_THROW(sm::boneAxisRotation(sm::BoneAxisInput{}, options), sm::InputError);
}

TEST(AlignBoneAxis, Eq65ByHand) {
  // Loops at 0°, 90°, 180°, 270° on the equator, partners the loops themselves, B turned by 45°:
  // every vertex lies half-way between two of the other loop, whose partners' midpoint is 45° from
  // its own partner: cost = ½·45° each, P = 2·(π/8)² = π²/32.
  const sm::PolarFrame frame(Z);
  const std::vector<Vec3> loop = circle(frame, {0, 90, 180, 270});
  // One child at X on both: C(φ) = φ² (the equator's arc).
  const std::vector<Vec3> child = {X};
  sm::BoneAxisInput in;
  in.axis = Z;
  in.loopA = loop, in.partnerA = loop, in.loopB = loop, in.partnerB = loop;
  in.childA = child, in.childB = child;
  sm::BoneAxisOptions product, onePlus;
  product.form = sm::Eq65Form::Product;
  onePlus.form = sm::Eq65Form::OnePlus;
  const sm::BoneAxisCost cp(in, product), c1(in, onePlus);
  const double p = kPi * kPi / 32, c = (kPi / 4) * (kPi / 4);
  EXPECT_NEAR(cp.parentTerm(kPi / 4), p, 1e-15);
  EXPECT_NEAR(cp.childTerm(kPi / 4), c, 1e-15);
  EXPECT_NEAR(cp(kPi / 4), std::pow(p, 0.8) * std::pow(c, 0.2), 1e-15);
  EXPECT_NEAR(c1(kPi / 4), std::pow(1 + p, 0.8) * std::pow(1 + c, 0.2), 1e-15);
  EXPECT_NEAR(cp(0), 0, 1e-15);
  EXPECT_NEAR(c1(0), 1, 1e-15);
  // No children: P^α alone; no loops: C^β alone.
  sm::BoneAxisInput noChildren = in, noLoops = in;
  noChildren.childA = noChildren.childB = {};
  noLoops.loopA = noLoops.partnerA = noLoops.loopB = noLoops.partnerB = {};
  EXPECT_NEAR(sm::BoneAxisCost(noChildren, product)(kPi / 4), std::pow(p, 0.8), 1e-15);
  EXPECT_NEAR(sm::BoneAxisCost(noLoops, product)(0.3), std::pow(0.09, 0.2), 1e-15);
  EXPECT_NEAR(sm::BoneAxisCost(noChildren)(kPi / 4), std::pow(1 + p, 0.8), 1e-15);  // the default: OnePlus
}

TEST(AlignBoneAxis, SurfaceTermByHand) {
  // The surfaces' fit c·cos φ + s·sin φ with (c, s) = 0.6·(cos 1, sin 1): S(φ) = 1.2·(1 − cos(φ − 1)).
  const sm::Vec2 fit = 0.6 * sm::Vec2(std::cos(1.0), std::sin(1.0));
  sm::BoneAxisInput in;
  in.axis = Z;
  in.surface = fit;
  sm::BoneAxisOptions off, on, product;
  on.gamma = product.gamma = 0.5;
  product.form = sm::Eq65Form::Product;
  // γ = 0 (BoneAxisOptions' default): the surfaces are not a term, and there is nothing to align.
  EXPECT_FALSE(sm::BoneAxisCost(in, off).hasSurface());
  EXPECT_FALSE(sm::boneAxisRotation(in, off).determined);
  const sm::BoneAxisCost c1(in, on), cp(in, product);
  for (const double phi : {0.0, 1.0, -2.0, 3.0}) {
    const double S = 1.2 * (1 - std::cos(phi - 1));
    EXPECT_NEAR(c1.surfaceTerm(phi), S, 1e-15) << phi;
    EXPECT_NEAR(c1(phi), std::pow(1 + S, 0.5), 1e-15) << phi;
    EXPECT_NEAR(cp(phi), std::pow(S, 0.5), 1e-15) << phi;
  }
  // Alone, it turns to the surfaces' angle; with the child of Eq65ByHand (C = φ², its best at 0)
  // the answer lies between the two, where (1 + C)^β·(1 + S)^γ is least.
  const sm::BoneAxisRotation alone = sm::boneAxisRotation(in, on);
  EXPECT_TRUE(alone.determined);
  EXPECT_NEAR(alone.angle, 1.0, 1e-7);
  const std::vector<Vec3> child = {X};
  in.childA = child, in.childB = child;
  const sm::BoneAxisRotation both = sm::boneAxisRotation(in, on);
  EXPECT_GT(both.angle, 0.1);
  EXPECT_LT(both.angle, 0.9);
  const double h = 1e-6;
  auto lnCost = [&](double phi) { return 0.2 * std::log1p(phi * phi) + 0.5 * std::log1p(1.2 * (1 - std::cos(phi - 1))); };
  EXPECT_NEAR((lnCost(both.angle + h) - lnCost(both.angle - h)) / (2 * h), 0, 1e-5);
  in.surface = sm::Vec2(NAN, 0);
  EXPECT_THROW(sm::BoneAxisCost(in, on), sm::InputError);
}

TEST(AlignBoneAxis, FindsTheGlobalMinimumOnMessyLoops) {
  // Loops on a small circle with jittered angles and heights, partners not on one circle, children
  // at random: no exact answer, but nothing a fine scan finds may be better.
  Random rnd;
  for (int trial = 0; trial < 5; ++trial) {
    const Vec3 axis = rnd.unit();
    const sm::PolarFrame frame(axis);
    const Mat3 g = rnd.rotation();
    std::vector<Vec3> la, pa, lb, pb, ca, cb;
    for (int i = 0; i < 23; ++i) {
      la.push_back(onCircle(frame, deg(i * 360.0 / 23 + rnd.uniform(-5, 5)), 0.4 + rnd.uniform(-0.02, 0.02)));
      pa.push_back((g * la.back() + 0.05 * rnd.unit()).normalized());
    }
    for (int i = 0; i < 17; ++i) {
      lb.push_back(onCircle(frame, deg(i * 360.0 / 17 + rnd.uniform(-5, 5)), 0.4 + rnd.uniform(-0.02, 0.02)));
      pb.push_back((g * turn(1.0, axis) * lb.back() + 0.05 * rnd.unit()).normalized());
    }
    for (int k = 0; k < 2; ++k) ca.push_back(rnd.unit()), cb.push_back(rnd.unit());
    sm::BoneAxisInput in;
    in.axis = axis;
    in.loopA = la, in.partnerA = pa, in.loopB = lb, in.partnerB = pb, in.childA = ca, in.childB = cb;
    const sm::BoneAxisRotation r = sm::boneAxisRotation(in);
    const sm::BoneAxisCost cost(in);
    EXPECT_NEAR(cost(r.angle), r.cost, 1e-15);
    double fine = INFINITY;
    for (int i = 0; i < 36000; ++i) fine = std::min(fine, cost(i * 2 * kPi / 36000));
    EXPECT_LE(r.cost, fine + 1e-12) << "trial " << trial;
  }
}

TEST(AlignBoneAxis, NothingToAlignAndBadInput) {
  const sm::BoneAxisRotation none = sm::boneAxisRotation(sm::BoneAxisInput{});
  EXPECT_FALSE(none.determined);
  EXPECT_EQ(none.angle, 0);
  EXPECT_TRUE(none.rotation.isIdentity(0));
  const sm::PolarFrame frame(Z);
  const std::vector<Vec3> loop = circle(frame, {0, 120, 240}), child = {X}, children = {X, Y};
  sm::BoneAxisInput oneLoop;
  oneLoop.loopA = loop, oneLoop.partnerA = loop;
  EXPECT_THROW(sm::BoneAxisCost{oneLoop}, sm::InputError);
  sm::BoneAxisInput mismatch;
  mismatch.childA = child, mismatch.childB = children;
  EXPECT_THROW(sm::BoneAxisCost{mismatch}, sm::InputError);
  sm::BoneAxisOptions options;
  options.scanSteps = 4;
  EXPECT_THROW(sm::boneAxisRotation(sm::BoneAxisInput{}, options), sm::InputError);
}

// ---- The piece-wise baseline's turn about the bone axis ------------------------------------

// A segment sphere of small triangles scattered over the sphere, its bind positions a bent,
// uneven ellipsoid of the sphere points (so that its moment is no multiple of a rotation).
sm::SegmentSphere scatteredSegment(Random& random, int triangles) {
  sm::SegmentSphere s;
  for (int t = 0; t < triangles; ++t) {
    const Vec3 c = random.unit();
    const Vec3 u = c.unitOrthogonal(), w = c.cross(u);
    const int first = static_cast<int>(s.sphere.size());
    for (int k = 0; k < 3; ++k) {
      const double angle = 2 * kPi * k / 3;
      const Vec3 p = (c + 0.05 * (std::cos(angle) * u + std::sin(angle) * w)).normalized();
      s.sphere.push_back(p);
      s.position.push_back(Vec3(0.3 * p.x() + 0.1 * p.z() * p.z(), 0.8 * p.y(), 2.0 * p.z()) + Vec3(1, 2, 3));
    }
    s.triangles.push_back({first, first + 1, first + 2});
    s.triangleRole.push_back(sm::SegmentSphere::TriangleRole::Own);
  }
  return s;
}

// B is A's surface on a sphere turned by −ψ about the axis and then tilted (its axis elsewhere),
// in a bind space turned by Sᵀ: the roll undoes exactly that, from the surfaces alone.
TEST(AlignPiecewiseRoll, RecoversAKnownRollFromTheSurfaces) {
  Random random;
  const sm::SegmentSphere a = scatteredSegment(random, 200);
  const Vec3 axis = Vec3(0.2, -0.3, 1).normalized();
  for (const double psi : {0.3, -2.0, 3.0}) {
    const Mat3 tilt = random.rotation(), s = random.rotation();
    const Mat3 toB = tilt * turn(-psi, axis);  // A's sphere point p is B's toB·p
    sm::SegmentSphere b = a;
    for (Vec3& p : b.sphere) p = toB * p;
    for (Vec3& x : b.position) x = s.transpose() * x;
    const sm::PiecewiseRoll r = sm::piecewiseRoll(sm::surfaceOverSphere(a), sm::surfaceOverSphere(b, s), sm::minimalRotation(tilt * axis, axis), axis, {}, {});
    EXPECT_LT(rotationGap(r.rotation, toB.transpose()), 1e-12) << psi;
    // Matching fits: the share of A's across the axis (|G P|² over |G|², P = I − a aᵀ).
    const Mat3 g = sm::surfaceOverSphere(a), across = g * (Mat3::Identity() - axis * axis.transpose());
    EXPECT_NEAR(r.surfaceStrength, across.squaredNorm() / g.squaredNorm(), 1e-12);
    EXPECT_GT(r.surfaceStrength, 0.2);  // 0.297: the ellipsoid is longest near the axis
    // A child off the axis that wants another turn: the two terms add as (cos, sin) vectors, the
    // child weighted by its distances from the axis (1 and sin 60° here), the surfaces by their
    // strength, about the surfaces' turn found above.
    const Vec3 childA = turn(0.4, axis) * axis.unitOrthogonal();
    const Vec3 tilted = (0.5 * axis + std::sin(deg(60)) * axis.unitOrthogonal()).normalized();
    const Vec3 childB = sm::minimalRotation(tilt * axis, axis).transpose() * turn(-1.1, axis) * tilted;
    const std::vector<Vec3> ca = {childA}, cb = {childB};
    const sm::PiecewiseRoll both =
        sm::piecewiseRoll(sm::surfaceOverSphere(a), sm::surfaceOverSphere(b, s), sm::minimalRotation(tilt * axis, axis), axis, ca, cb);
    const double w = std::sin(deg(60)), st = r.surfaceStrength, t = r.angle;
    EXPECT_NEAR(both.angle, std::atan2(st * std::sin(t) + w * std::sin(1.5), st * std::cos(t) + w * std::cos(1.5)), 1e-12)
        << psi;
  }
}

// With no own triangles, the children alone: each counts with the product of its distances from
// the axis on the two sides (Eq. 6.1's chord form), so the turn is their weighted circular mean,
// by hand; a child on the axis counts for nothing.
TEST(AlignPiecewiseRoll, ChildrenByHand) {
  const Vec3 axis = Z;
  const Vec3 a1 = X, a2 = Vec3(0, std::sin(deg(30)), std::cos(deg(30)));
  const std::vector<Vec3> childA = {a1, a2, Z};
  const std::vector<Vec3> childB = {turn(-0.2, Z) * a1, turn(-1.0, Z) * a2, Z};
  const sm::PiecewiseRoll r = sm::piecewiseRoll(Mat3::Zero(), Mat3::Zero(), Mat3::Identity(), axis, childA, childB);
  EXPECT_NEAR(r.angle, std::atan2(std::sin(0.2) + 0.25 * std::sin(1.0), std::cos(0.2) + 0.25 * std::cos(1.0)), 1e-14);
  EXPECT_EQ(r.surfaceStrength, 0);
  EXPECT_LT(rotationGap(r.rotation, turn(r.angle, Z)), 1e-14);
  // Nothing fixes it: no turn.
  EXPECT_EQ(sm::piecewiseRoll(Mat3::Zero(), Mat3::Zero(), Mat3::Identity(), axis, {}, {}).angle, 0);
  EXPECT_THROW(sm::piecewiseRoll(Mat3::Zero(), Mat3::Zero(), Mat3::Identity(), axis, childA, {}), sm::InputError);
}

// ---- Eq. 6.6 -------------------------------------------------------------------------------

TEST(AlignRbf, CtpsC2bShape) {
  EXPECT_EQ(sm::ctpsC2b(0), 1);
  EXPECT_EQ(sm::ctpsC2b(1), 0);
  EXPECT_EQ(sm::ctpsC2b(1.5), 0);
  EXPECT_NEAR(sm::ctpsC2b(0.5), 2.6875 + 3.75 * std::log(0.5), 1e-15);  // 1 − 5 + 10 − 45/16 − 1/2 + 60/16 ln ½
  EXPECT_NEAR(sm::ctpsC2b(1 - 1e-12), 0, 1e-14);  // rounding in the sum, not 4e-60
  // Smooth at the support's edge: φ′ to φ⁗ vanish at r = 1, φ(1 − h) = 4h⁵ − 2h⁶ + O(h⁷).
  for (double h : {1e-2, 3e-2}) EXPECT_NEAR(sm::ctpsC2b(1 - h) / std::pow(h, 5), 4 - 2 * h, 20 * h * h);
  // Positive and decreasing on [0, 1).
  for (int i = 1; i < 1000; ++i) {
    EXPECT_GT(sm::ctpsC2b(i / 1000.0), 0);
    EXPECT_LT(sm::ctpsC2b(i / 1000.0), sm::ctpsC2b((i - 1) / 1000.0));
  }
}

// Centres as on a sphere with a parent boundary and two child boundaries.
std::vector<Vec3> boundaryCentres(Random& rnd, int parent, int child) {
  std::vector<Vec3> c;
  const sm::PolarFrame fp(Z), f1(Vec3(1, 0, -0.3).normalized()), f2(Vec3(-0.5, 0.8, -0.4).normalized());
  for (int i = 0; i < parent; ++i) c.push_back(onCircle(fp, 2 * kPi * (i + rnd.uniform(-0.3, 0.3)) / parent, -0.7));
  for (int i = 0; i < child; ++i) c.push_back(onCircle(f1, 2 * kPi * (i + rnd.uniform(-0.3, 0.3)) / child, 0.9));
  for (int i = 0; i < child; ++i) c.push_back(onCircle(f2, 2 * kPi * (i + rnd.uniform(-0.3, 0.3)) / child, 0.92));
  return c;
}

TEST(AlignRbf, ReproducesItsConstraintsExactly) {
  Random rnd;
  for (const auto distance : {sm::RbfDistance::Arc, sm::RbfDistance::Chord}) {
    const std::vector<Vec3> centres = boundaryCentres(rnd, 120, 40);
    std::vector<Vec3> targets, d;
    for (const Vec3& c : centres) {
      targets.push_back((c + 0.05 * rnd.unit()).normalized());
      d.push_back(sm::tangentStepTo(c, targets.back()));
    }
    sm::RbfOptions options;
    options.distance = distance;
    const sm::RbfDisplacement f(centres, d, options);
    ASSERT_TRUE(f.fitted());
    EXPECT_EQ(f.polynomialTerms(), 4);
    EXPECT_LT(f.residual(), 1e-12);
    for (size_t k = 0; k < centres.size(); ++k) {
      EXPECT_LT((f.evaluate(centres[k]) - d[k]).norm(), 1e-12);
      EXPECT_LT((f.displace(centres[k]) - targets[k]).norm(), 1e-12);  // exactly where they were sent
    }
    // Elsewhere: moved on the sphere, by about the size of the moves.
    for (int i = 0; i < 100; ++i) {
      const Vec3 v = rnd.unit(), w = f.displace(v);
      EXPECT_NEAR(w.norm(), 1, 1e-15);
      EXPECT_LT(sm::arcLength(v, w), 0.5);
    }
  }
}

TEST(AlignRbf, ReproducesALinearFieldEverywhere) {
  Random rnd;
  std::vector<Vec3> centres = boundaryCentres(rnd, 60, 20);
  const Vec3 g0(0.01, -0.02, 0.03);
  Mat3 g;
  g << 0.1, -0.2, 0.05, 0.3, 0.0, -0.1, 0.02, 0.04, -0.3;
  std::vector<Vec3> d;
  for (const Vec3& c : centres) d.push_back(g0 + g * c);
  const sm::RbfDisplacement f(centres, d);
  ASSERT_TRUE(f.fitted());
  EXPECT_EQ(f.polynomialTerms(), 4);
  for (int i = 0; i < 200; ++i) {
    const Vec3 v = rnd.unit();
    EXPECT_LT((f.evaluate(v) - (g0 + g * v)).norm(), 1e-12);
    EXPECT_LT(f.radialPart(v).norm(), 1e-12);
  }
}

TEST(AlignRbf, CompactSupport) {
  // Centres within 0.3 rad of the north pole, ρ = 0.5: beyond 0.8 from the pole the radial part
  // is exactly zero, the field the polynomial alone.
  Random rnd;
  std::vector<Vec3> centres, d;
  for (int i = 0; i < 40; ++i) {
    const double around = rnd.uniform(0, 2 * kPi);
    centres.push_back(turn(rnd.uniform(0, 0.3), Vec3(std::cos(around), std::sin(around), 0)) * Z);
    d.push_back(0.02 * rnd.unit());
  }
  sm::RbfOptions options;
  options.supportRadius = 0.5;
  const sm::RbfDisplacement f(centres, d, options);
  ASSERT_TRUE(f.fitted());
  EXPECT_LT(f.residual(), 1e-12);
  int outside = 0, inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 v = rnd.unit();
    double nearest = INFINITY;
    for (const Vec3& c : centres) nearest = std::min(nearest, sm::arcLength(v, c));
    if (nearest >= 0.5) {
      ++outside;
      EXPECT_EQ(f.radialPart(v), Vec3::Zero());
      EXPECT_EQ(f.evaluate(v), f.polynomialPart(v));
    } else if (nearest < 0.4) {
      inside += f.radialPart(v).norm() > 0;
    }
  }
  EXPECT_GT(outside, 1000);
  EXPECT_GT(inside, 50);
}

TEST(AlignRbf, CoplanarAndFewCentres) {
  Random rnd;
  // One loop, a circle: the linear term across its plane is dropped.
  const sm::PolarFrame frame(Vec3(0.1, 0.2, 1).normalized());
  std::vector<Vec3> loop, d;
  for (int i = 0; i < 50; ++i) {
    loop.push_back(onCircle(frame, 2 * kPi * (i + rnd.uniform(-0.3, 0.3)) / 50, 0.5));
    d.push_back(sm::tangentStepTo(loop.back(), turn(0.1, frame.axis) * loop.back()));
  }
  const sm::RbfDisplacement f(loop, d);
  ASSERT_TRUE(f.fitted());
  EXPECT_EQ(f.polynomialTerms(), 3);
  EXPECT_LT(f.residual(), 1e-12);
  EXPECT_LT(f.evaluate(-frame.axis).norm(), 1);  // bounded on the far side
  // Nearly coplanar (heights jittered by 1e-3): the normal term is still dropped; kept, it took
  // rotations of 0.1 rad to fields of 4 at the far pole.
  std::vector<Vec3> rough, roughD;
  for (int i = 0; i < 50; ++i) {
    rough.push_back(onCircle(frame, 2 * kPi * (i + rnd.uniform(-0.3, 0.3)) / 50, 0.5 + rnd.uniform(-1e-3, 1e-3)));
    roughD.push_back(sm::tangentStepTo(rough.back(), (turn(0.1, frame.axis) * rough.back() + 0.01 * rnd.unit()).normalized()));
  }
  const sm::RbfDisplacement fr(rough, roughD);
  EXPECT_EQ(fr.polynomialTerms(), 3);
  EXPECT_LT(fr.residual(), 1e-12);
  EXPECT_LT(fr.evaluate(-frame.axis).norm(), 0.2);
  EXPECT_LT(fr.evaluate(frame.axis).norm(), 0.2);
  // One centre: a constant field.
  const std::vector<Vec3> one = {Y}, oneD = {Vec3(0.1, 0, 0.2)};
  const sm::RbfDisplacement c(one, oneD);
  ASSERT_TRUE(c.fitted());
  EXPECT_EQ(c.polynomialTerms(), 1);
  EXPECT_LT((c.evaluate(-Y) - oneD[0]).norm(), 1e-15);
  EXPECT_LT((c.evaluate(X) - oneD[0]).norm(), 1e-15);
  // Two centres: constant and one direction.
  const std::vector<Vec3> two = {X, Y}, twoD = {Vec3(0, 0, 0.1), Vec3(0, 0, -0.1)};
  const sm::RbfDisplacement t(two, twoD);
  ASSERT_TRUE(t.fitted());
  EXPECT_EQ(t.polynomialTerms(), 2);
  EXPECT_LT(t.residual(), 1e-15);
}

TEST(AlignRbf, BadInput) {
  const std::vector<Vec3> c = {X, Y}, d = {Z, Z}, dup = {X, X}, one = {Z};
  EXPECT_THROW(sm::RbfDisplacement(c, one), sm::InputError);
  // Coincident centres make the system singular: the field is not fitted and moves nothing.
  const sm::RbfDisplacement singular(dup, d);
  EXPECT_FALSE(singular.fitted());
  EXPECT_EQ(singular.evaluate(Y), Vec3::Zero());
  EXPECT_EQ(singular.displace(Y), Y);
  EXPECT_THROW(sm::RbfDisplacement({}, {}), sm::InputError);
  EXPECT_THROW(sm::RbfDisplacement(std::vector<Vec3>{X, 2 * Y}, d), sm::InputError);
  EXPECT_THROW(sm::RbfDisplacement(c, std::vector<Vec3>{Z, Vec3(NAN, 0, 0)}), sm::InputError);
  sm::RbfOptions options;
  options.supportRadius = 4;
  EXPECT_THROW(sm::RbfDisplacement(c, d, options), sm::InputError);
}

TEST(AlignRbf, ThreeHundredCentresFitQuickly) {
  Random rnd;
  const std::vector<Vec3> centres = boundaryCentres(rnd, 160, 70);
  std::vector<Vec3> d;
  for (const Vec3& c : centres) d.push_back(sm::tangentStepTo(c, (c + 0.03 * rnd.unit()).normalized()));
  const auto t0 = std::chrono::steady_clock::now();
  const sm::RbfDisplacement f(centres, d);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(f.fitted());
  EXPECT_LT(f.residual(), 1e-12);
  std::printf("RBF fit, %zu centres: %.1f ms\n", centres.size(), seconds * 1e3);
  EXPECT_LT(seconds, 2.0);
}

}  // namespace
