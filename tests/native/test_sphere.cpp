// Stage 2, hierarchical spherical parameterization: the reference's formulas on hand-computed
// values, the pieces (kernel membership, cone projection, collapse/split round trip), and the
// bijectivity invariant on real characters with a check after every insertion and sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include "builtin/builtin.h"
#include "common/error.h"
#include "io/gltf_load.h"
#include "mesh/predicates.h"
#include "segment/segment.h"
#include "sphere/base_shape.h"
#include "sphere/decimate.h"
#include "sphere/distortion_relax.h"
#include "sphere/kernel_center.h"
#include "sphere/kernel_search.h"
#include "sphere/parameterize.h"
#include "sphere/segment_sphere_mesh.h"
#include "sphere/shield_untwist.h"
#include "sphere/sphere_check.h"
#include "sphere/sphere_json.h"
#include "sphere/sphere_locator.h"
#include "sphere/spherical_geometry.h"
#include "sphere/winslow_untangle.h"
#include "test_support.h"

namespace {

constexpr double kPi = std::numbers::pi;
const sm::Vec3 X = sm::Vec3::UnitX(), Y = sm::Vec3::UnitY(), Z = sm::Vec3::UnitZ();

TEST(SphereFormulas, SphericalMeasuresOfTheOctant) {
  EXPECT_NEAR(sm::sphericalArea(X, Y, Z), kPi / 2, 1e-15);  // an eighth of 4π
  EXPECT_NEAR(sm::sphericalCornerAngle(X, Y, Z), kPi / 2, 1e-15);
  EXPECT_NEAR(sm::planarCornerAngle(X, Y, Z), kPi / 3, 1e-15);  // the chord triangle is equilateral
  EXPECT_NEAR(sm::arcLength(X, Y), kPi / 2, 1e-15);
  EXPECT_NEAR(sm::planarArea(X, Y, Z), std::sqrt(3.0) / 2, 1e-15);
}

TEST(SphereFormulas, AspectRatioIsOneForEquilateral) {
  EXPECT_NEAR(sm::aspectRatio(X, Y, Z), 1.0, 1e-14);
  // Right isosceles: R = √2/2, r = (2 − √2)/2, R/(2r) = 1.2071…
  EXPECT_NEAR(sm::aspectRatio(sm::Vec3(0, 0, 0), sm::Vec3(1, 0, 0), sm::Vec3(0, 1, 0)),
              (std::sqrt(2.0) / 2) / (2 - std::sqrt(2.0)), 1e-14);
  EXPECT_TRUE(std::isinf(sm::aspectRatio(sm::Vec3(0, 0, 0), sm::Vec3(1, 0, 0), sm::Vec3(2, 0, 0))));
}

TEST(SphereFormulas, Eq51CollapseCost) {
  EXPECT_DOUBLE_EQ(sm::collapseCost(6.0, 0.5, 1e-3), 12.0);
  EXPECT_DOUBLE_EQ(sm::collapseCost(6.0, -0.5, 1e-3), 12.0);  // by magnitude
  EXPECT_DOUBLE_EQ(sm::collapseCost(6.0, 0.0, 1e-3), 6000.0);  // floored
  EXPECT_NEAR(sm::angleDefect(2 * kPi - 0.25), 0.25, 1e-15);
}

TEST(SphereFormulas, Eq52InsertionDistortion) {
  // A = (1, 2), A_s = (1, 1), AR = (1, 2): k = 3/2, balances 1.5 + 1/1.5 and 0.75 + 1/0.75,
  // d = 13/6 · 1 + 25/12 · 2⁴ = 213/6.
  const double a[] = {1, 2}, as[] = {1, 1}, ar[] = {1, 2};
  EXPECT_NEAR(sm::insertionDistortion(a, as, ar, 2, 1, 4, 0), 213.0 / 6, 1e-12);
  // With a given k = 1: (1 + 1) · 1 + (0.5 + 2) · 16.
  EXPECT_NEAR(sm::insertionDistortion(a, as, ar, 2, 1, 4, 0, 1.0), 2 + 2.5 * 16, 1e-12);
  // θ1 = 2, θ2 = 0: squares of the balances.
  EXPECT_NEAR(sm::insertionDistortion(a, as, ar, 2, 2, 0, 0), std::pow(13.0 / 6, 2) + std::pow(25.0 / 12, 2), 1e-12);
}

TEST(SphereFormulas, Eq53AndEq71AndEq72) {
  const double d[] = {0.1, 0.2, 0.2};
  EXPECT_NEAR(sm::arcMeanSquaredError(d, 3), 0.03, 1e-15);
  EXPECT_NEAR(sm::angleDistortion(kPi / 2, kPi / 4), std::log(2.0), 1e-15);
  EXPECT_NEAR(sm::areaDistortion(1, 4, 1, 2), std::log(0.5), 1e-15);
  EXPECT_NEAR(sm::areaDistortion(2, 8, 3, 12), 0.0, 1e-15);
}

// An octahedron: the north pole's kernel is the open quarter-sphere square of its four
// equator neighbours.
TEST(SphereKernel, MembershipIsTheOpenSphericalPolygon) {
  // Vertices: 0 north, 1..4 equator (+x, +y, −x, −y), 5 south. Counter-clockwise from outside.
  std::vector<std::array<int, 3>> tris = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1},
                                          {5, 2, 1}, {5, 3, 2}, {5, 4, 3}, {5, 1, 4}};
  sm::ProgressiveMesh mesh(6, tris);
  EXPECT_TRUE(mesh.validate().empty());
  std::vector<sm::Vec3> sphere = {Z, X, Y, -X, -Y, -Z};
  std::vector<sm::Vec3> position = sphere;
  sm::KernelSearchOptions o;
  o.margin = 0;
  sm::KernelSearch search(mesh, position, sphere, o);
  search.setVertex(0);
  EXPECT_LT(search.distortion(Z), INFINITY);
  EXPECT_LT(search.distortion(sm::Vec3(0.5, 0.5, 0.1).normalized()), INFINITY);   // inside, near the equator
  EXPECT_EQ(search.distortion(sm::Vec3(0.5, 0.5, -0.1).normalized()), INFINITY);  // below the equator
  EXPECT_EQ(search.distortion(sm::Vec3(1, 0, 0)), INFINITY);                      // on the border: not open
  // The best kernel point of the north pole's own triangles is the pole (by symmetry), refined.
  std::vector<std::array<sm::Vec3, 3>> star;
  for (int t = 0; t < 4; ++t) star.push_back({sphere[tris[t][0]], sphere[tris[t][1]], sphere[tris[t][2]]});
  sm::Vec3 best;
  double cost;
  ASSERT_TRUE(search.best(star, nullptr, best, cost));
  EXPECT_GT(best.dot(Z), 0.99);
}

// The kernel's deepest point: the pole for a symmetric square ring at latitude 30° (in the
// gnomonic chart at the pole the ring is a square of circumradius 2, so the depth is √2), and a
// point strictly inside a thin wedge next to a vertex, where grid samples miss.
TEST(SphereKernel, DeepestPointIsTheCentreAndFindsThinWedges) {
  std::vector<sm::Vec3> ring;
  for (int k = 0; k < 4; ++k) ring.push_back(sm::Vec3(std::cos(k * kPi / 2), std::sin(k * kPi / 2), 0.5).normalized());
  std::vector<std::array<sm::Vec3, 2>> square;
  for (int k = 0; k < 4; ++k) square.push_back({ring[k], ring[(k + 1) % 4]});
  sm::Vec3 x;
  double depth = 0;
  ASSERT_TRUE(sm::kernelCenter(Z, square, 2.0, x, depth));
  EXPECT_NEAR(x.dot(Z), 1.0, 1e-12);
  EXPECT_NEAR(depth, std::sqrt(2.0), 1e-12);
  // A wedge of 1e-6 rad at the pole between the arcs to a and b (a vertex squeezed between two
  // nearly parallel arcs), closed by the arc from a to b.
  const double w = 1e-6;
  const sm::Vec3 a = sm::Vec3(1, 0, 1).normalized(), b = sm::Vec3(std::cos(w), std::sin(w), 1).normalized();
  const std::vector<std::array<sm::Vec3, 2>> wedge = {{Z, a}, {a, b}, {b, Z}};
  ASSERT_TRUE(sm::kernelCenter((a + b).normalized(), wedge, 1.0, x, depth));
  EXPECT_GT(depth, 0);
  for (const auto& [p, q] : wedge) EXPECT_GT(sm::orientSphere(x, p, q), 0);
}

// Eq. of the distortion relaxation on hand values: an equilateral rest triangle and a small
// equilateral spherical one are conformal (C = 1); with s matching their areas, a = 1 and
// E = 1 + 2λ; with s halved, a = 2 and E = 1 + λ(2 + 1/2). A degenerate one costs +inf.
TEST(SphereRelax, EnergyOnHandValues) {
  const std::array<sm::Vec2, 3> rest = {sm::Vec2(0, 0), sm::Vec2(1, 0), sm::Vec2(0.5, std::sqrt(3.0) / 2)};
  const double restArea = std::sqrt(3.0) / 4;
  const double h = 1e-3;
  std::array<sm::Vec3, 3> x;
  for (int k = 0; k < 3; ++k) {
    const double t = 2 * kPi * k / 3;
    x[k] = sm::Vec3(h * std::cos(t), h * std::sin(t), 1).normalized();
  }
  const double area = sm::areaMeasure(x[0], x[1], x[2]);
  EXPECT_NEAR(area, sm::sphericalArea(x[0], x[1], x[2]), 1e-15);  // 4·tan(E/4) = E + O(E³)
  EXPECT_NEAR(sm::relaxEnergy(rest, area / restArea, 2.0, x), 5.0, 1e-6);
  EXPECT_NEAR(sm::relaxEnergy(rest, 0.5 * area / restArea, 2.0, x), 1 + 2 * 2.5, 1e-6);
  // A base tetrahedron's face (E = π) has a finite measure: 4·tan(π/4) = 4.
  const double c = 1 / std::sqrt(3.0);
  EXPECT_NEAR(sm::areaMeasure(sm::Vec3(c, c, c), sm::Vec3(-c, -c, c), sm::Vec3(-c, c, -c)), 4.0, 1e-12);
  EXPECT_EQ(sm::relaxEnergy(rest, 1.0, 2.0, {X, Y, (X + Y).normalized()}), INFINITY);
}

// The global solver's model of one triangle: its gradient and Hessian in R⁹ agree with central
// differences of relaxEnergy (a skewed rest triangle, a spherical one far from it in shape and
// area, so that both terms of E and all their cross terms count).
TEST(SphereRelax, TriangleHessianMatchesFiniteDifferences) {
  const std::array<sm::Vec2, 3> rest = {sm::Vec2(0, 0), sm::Vec2(1.3, 0.1), sm::Vec2(0.2, 0.8)};
  const std::array<sm::Vec3, 3> x = {sm::Vec3(0.1, 0.05, 1).normalized(), sm::Vec3(0.4, -0.1, 1).normalized(),
                                     sm::Vec3(0.15, 0.3, 1).normalized()};
  const double s = 0.3, lambda = 2;
  double e = 0;
  Eigen::Matrix<double, 9, 1> g;
  Eigen::Matrix<double, 9, 9> H;
  ASSERT_TRUE(sm::relaxEnergyHessian(rest, s, lambda, x, e, g, H));
  EXPECT_NEAR(e, sm::relaxEnergy(rest, s, lambda, x), 1e-12 * e);
  auto at = [&](int i, double h) {
    std::array<sm::Vec3, 3> y = x;
    y[i / 3][i % 3] += h;
    return y;
  };
  const double h = 1e-6;
  for (int i = 0; i < 9; ++i) {
    const double fd = (sm::relaxEnergy(rest, s, lambda, at(i, h)) - sm::relaxEnergy(rest, s, lambda, at(i, -h))) / (2 * h);
    EXPECT_NEAR(g[i], fd, 1e-6 * g.norm()) << i;
    double e2 = 0;
    Eigen::Matrix<double, 9, 1> gp, gm;
    Eigen::Matrix<double, 9, 9> unused;
    ASSERT_TRUE(sm::relaxEnergyHessian(rest, s, lambda, at(i, h), e2, gp, unused));
    ASSERT_TRUE(sm::relaxEnergyHessian(rest, s, lambda, at(i, -h), e2, gm, unused));
    for (int j = 0; j < 9; ++j) EXPECT_NEAR(H(j, i), (gp[j] - gm[j]) / (2 * h), 1e-5 * H.norm()) << j << "," << i;
  }
  EXPECT_LT((H - H.transpose()).norm(), 1e-9 * H.norm());
}

// The relaxation takes a distorted embedding of a regular octahedron back to the regular one
// (up to a rotation: adjacent vertices a quarter turn apart), never leaving the kernel; vertex by
// vertex and globally (where a rotation of the whole sphere costs nothing: a singular Hessian).

class SphereRelaxSolver : public testing::TestWithParam<sm::DistortionRelaxOptions::Solver> {
 protected:
  const std::vector<std::array<int, 3>> tris = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1},
                                                {5, 2, 1}, {5, 3, 2}, {5, 4, 3}, {5, 1, 4}};
  sm::SegmentSphere s = [this] {
    sm::SegmentSphere o;
    o.position = {Z, X, Y, -X, -Y, -Z};
    o.sphere = {sm::Vec3(0.3, 0.2, 1).normalized(), sm::Vec3(1, 0.3, 0.2).normalized(), Y, -X,
                sm::Vec3(0.1, -1, -0.4).normalized(), -Z};
    o.triangles = tris;
    o.vertexRole.assign(6, sm::SegmentSphere::VertexRole::Own);
    o.triangleRole.assign(8, sm::SegmentSphere::TriangleRole::Own);
    return o;
  }();
  sm::ProgressiveMesh mesh{6, tris};
  sm::DistortionRelaxOptions o = [] {
    sm::DistortionRelaxOptions r;
    r.solver = GetParam();
    r.maxSweeps = 500;
    r.tolerance = 0;
    r.settled = 0;
    return r;
  }();
};

TEST_P(SphereRelaxSolver, RestoresAPerturbedOctahedron) {
  ASSERT_EQ(sm::countInverted(s), 0);
  int checks = 0, calls = 0;
  const int sweeps = sm::relaxDistortion(s, mesh, o, {}, [&] { ++calls, checks += sm::countInverted(s) == 0; });
  EXPECT_GT(checks, 0);
  EXPECT_EQ(checks, calls);
  EXPECT_GT(sweeps, 0);
  EXPECT_EQ(sm::countInverted(s), 0);
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(sm::arcLength(s.sphere[t[k]], s.sphere[t[(k + 1) % 3]]), kPi / 2, 1e-4);
}

// Held vertices stay exactly where they are; the rest relax around them. With −X and −Z held the
// regular octahedron is pinned (no rotation left), so every other vertex goes to its own axis.
TEST_P(SphereRelaxSolver, KeepsHeldVerticesWhereTheyAre) {
  const std::vector<uint8_t> held = {0, 0, 0, 1, 0, 1};
  EXPECT_GT(sm::relaxDistortion(s, mesh, o, held), 0);
  EXPECT_EQ(s.sphere[3], -X);  // exactly
  EXPECT_EQ(s.sphere[5], -Z);
  EXPECT_EQ(sm::countInverted(s), 0);
  for (int v : {0, 1, 2, 4}) EXPECT_LT((s.sphere[v] - s.position[v]).norm(), 1e-4) << v;
}

INSTANTIATE_TEST_SUITE_P(SphereRelax, SphereRelaxSolver,
                         testing::Values(sm::DistortionRelaxOptions::Solver::VertexNewton,
                                         sm::DistortionRelaxOptions::Solver::GlobalNewton),
                         [](const auto& info) {
                           return info.param == sm::DistortionRelaxOptions::Solver::VertexNewton ? "VertexNewton"
                                                                                                   : "GlobalNewton";
                         });

// Eq. of Garanzha et al. on one triangle: at rest ‖J‖² = 2 and D = 1, so (2 + 2λ) / χ(1, ε);
// the same for the triangle turned rigidly on the sphere; a mirrored triangle (folded) is finite
// and costs far more.
// The locator on the regular octahedron (surface: the unit octahedron scaled by 2 and moved):
// every face's centre is found from every face by the walk, a point on an edge or a corner is
// found in a face that has it, the surface point there is the flat triangle's, and a mesh that is
// not closed is refused.
TEST(SphereLocator, WalksToTheFaceHoldingAPointAndGivesItsSurfacePoint) {
  sm::SegmentSphere s;
  s.sphere = {Z, X, Y, -X, -Y, -Z};
  s.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}, {5, 2, 1}, {5, 3, 2}, {5, 4, 3}, {5, 1, 4}};
  s.triangleRole.assign(8, sm::SegmentSphere::TriangleRole::Own);
  const sm::Vec3 shift(1, -2, 0.5);
  std::vector<sm::Vec3> surface;
  for (const sm::Vec3& p : s.sphere) surface.push_back(2 * p + shift);
  const sm::SphereLocator at(s, surface, "the octahedron");
  for (int f = 0; f < 8; ++f) {
    const auto& [i, j, k] = s.triangles[f];
    const sm::Vec3 centre = (s.sphere[i] + s.sphere[j] + s.sphere[k]).normalized();
    for (int from = -1; from < 8; ++from) EXPECT_EQ(at.locate(centre, from), f) << "from " << from;
    EXPECT_NEAR((at.point(f, centre) - (2.0 / 3 * (s.sphere[i] + s.sphere[j] + s.sphere[k]) + shift)).norm(), 0, 1e-15);
    // A quarter of the way along the edge i → j: on the chord (3i + j)/4, scaled and moved.
    const sm::Vec3 onEdge = (3 * s.sphere[i] + s.sphere[j]).normalized();
    const int g = at.locate(onEdge, 7 - f);
    ASSERT_GE(g, 0);
    EXPECT_NEAR((at.point(g, onEdge) - (0.5 * (3 * s.sphere[i] + s.sphere[j]) + shift)).norm(), 0, 1e-15);
  }
  const int corner = at.locate(-Y, 0);
  ASSERT_GE(corner, 0);
  EXPECT_NEAR((at.point(corner, -Y) - (2 * -Y + shift)).norm(), 0, 1e-15);
  for (int f = 0; f < 8; ++f)  // neighbours are mutual, across the shared edge
    for (int k = 0; k < 3; ++k) {
      const int g = at.neighbour(f, k);
      int back = 0;
      for (int m = 0; m < 3; ++m) back += at.neighbour(g, m) == f;
      EXPECT_EQ(back, 1) << f << " across " << k;
    }
  s.triangles.pop_back();
  s.triangleRole.pop_back();
  try {
    sm::SphereLocator open(s, surface, "the octahedron");
    FAIL() << "an open mesh was taken";
  } catch (const sm::InvariantError& e) {
    EXPECT_STREQ(e.what(), "the octahedron is not closed");
  }
}

TEST(SphereUntangle, WinslowEnergyOnHandValues) {
  std::array<sm::Vec3, 3> rest;
  for (int k = 0; k < 3; ++k) {
    const double t = 2 * kPi * k / 3;
    rest[k] = sm::Vec3(0.05 * std::cos(t), 0.05 * std::sin(t), 1).normalized();
  }
  const double chi = (1 + std::sqrt(1 + 0.01)) / 2;  // χ(1, 0.1)
  EXPECT_NEAR(sm::winslowEnergy(rest, rest, 1.0, 1e-12), 4.0, 1e-9);
  EXPECT_NEAR(sm::winslowEnergy(rest, rest, 3.0, 0.1), 8.0 / chi, 1e-9);
  const Eigen::AngleAxisd turn(1.1, sm::Vec3(1, 2, 3).normalized());
  const std::array<sm::Vec3, 3> turned = {turn * rest[0], turn * rest[1], turn * rest[2]};
  EXPECT_NEAR(sm::winslowEnergy(rest, turned, 1.0, 1e-12), 4.0, 1e-9);
  const std::array<sm::Vec3, 3> mirrored = {rest[0], rest[2], rest[1]};
  const double folded = sm::winslowEnergy(rest, mirrored, 1.0, 1e-2);
  EXPECT_TRUE(std::isfinite(folded));
  EXPECT_GT(folded, 1e3);
}

// A real sphere (the built-in quadruped's root) twisted hard about one point: the vertices
// within 0.5 rad turn by up to 2 rad, which folds triangles; with everything farther held, the
// untangling makes it bijective again and leaves the held vertices exactly where they are.
TEST(SphereUntangle, UnfoldsATwistedPatchOfARealSphereWithTheRestHeld) {
  const sm::Character c = sm::builtinCharacter("quadruped").make();
  const sm::SphereParameterization p = sm::parameterizeHierarchical(c, sm::segmentCharacter(c));
  sm::SegmentSphere s = p.spheres[0];
  ASSERT_TRUE(sm::isBijective(s));
  const std::vector<sm::Vec3> rest = s.sphere;
  const sm::Vec3 centre = s.sphere[s.shields[0].loop[0]];
  std::vector<uint8_t> held(s.sphere.size(), 1);
  int free = 0;
  for (std::size_t v = 0; v < s.sphere.size(); ++v) {
    const double r = sm::arcLength(centre, s.sphere[v]);
    if (r >= 0.5) continue;
    held[v] = 0, ++free;
    const double angle = 2 * (1 - r / 0.5);
    s.sphere[v] = Eigen::AngleAxisd(angle, centre) * s.sphere[v];
  }
  ASSERT_GT(free, 20);
  ASSERT_GT(sm::countInverted(s), 0);
  const std::vector<sm::Vec3> twisted = s.sphere;
  const sm::WinslowUntangleResult r = sm::untangleWinslow(s, rest, held);
  EXPECT_GT(r.invertedBefore, 0);
  EXPECT_TRUE(r.bijective);
  EXPECT_EQ(r.invertedAfter, 0);
  EXPECT_TRUE(sm::isBijective(s));
  for (std::size_t v = 0; v < s.sphere.size(); ++v)
    if (held[v]) EXPECT_EQ(s.sphere[v], twisted[v]);
  EXPECT_THROW(sm::untangleWinslow(s, std::vector<sm::Vec3>(3, X), held), sm::InputError);
  sm::WinslowUntangleOptions bad;
  bad.epsilonDecay = 0;
  EXPECT_THROW(sm::untangleWinslow(s, rest, held, bad), sm::InputError);
}

TEST(SphereCone, MaximalVolumeConeCarriesTheLoopByArcLength) {
  // A regular hexagon in the plane z = 5, counter-clockwise around +z: the segment is above.
  std::vector<sm::Vec3> loop;
  for (int i = 0; i < 6; ++i) loop.emplace_back(std::cos(i * kPi / 3), std::sin(i * kPi / 3), 5.0);
  const sm::InscribedCone cone = sm::inscribedCone(loop);
  EXPECT_NEAR(cone.axis.dot(Z), 1.0, 1e-12);
  // Volume π r² h / 3 with r² = h (2 − h) is largest at h = 4/3: the base circle at z = −1/3.
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(cone.circle[i].z(), -1.0 / 3, 1e-12);
    EXPECT_NEAR(std::hypot(cone.circle[i].x(), cone.circle[i].y()), std::sqrt(8.0) / 3, 1e-12);
    const double azimuth = std::atan2(cone.circle[i].y(), cone.circle[i].x());
    EXPECT_NEAR(std::remainder(azimuth - i * kPi / 3, 2 * kPi), 0.0, 1e-12) << i;  // equal edges, first at its own azimuth
  }
  // A loop turning the other way puts the cone axis down.
  std::vector<sm::Vec3> reversed(loop.rbegin(), loop.rend());
  EXPECT_NEAR(sm::inscribedCone(reversed).axis.dot(Z), -1.0, 1e-12);
}

// Decimating a real closed mesh to a tetrahedron and splitting back restores it slot by slot.
TEST(SphereProgressiveMesh, CollapseSplitRoundTripRestoresTheExactMesh) {
  const sm::Character c = sm::builtinCharacters().front().make();
  sm::SegmentSphere sphere = sm::buildWholeSphereMesh(c.mesh, c.skeleton.mainRoot());
  sm::ProgressiveMesh mesh(static_cast<int>(sphere.vertexSource.size()), sphere.triangles);
  ASSERT_TRUE(mesh.validate().empty());
  sm::decimateToBaseShape(sphere, mesh);
  EXPECT_EQ(mesh.activeVertices(), 4);
  EXPECT_EQ(mesh.activeTriangles(), 4);
  EXPECT_TRUE(mesh.validate().empty());
  EXPECT_EQ(static_cast<int>(sphere.collapses.size()), c.mesh.vertexCount() - 4);
  int splits = 0;
  while (mesh.splitsLeft() > 0) {
    mesh.splitLast();
    if (++splits % 500 == 0) {
      const auto problems = mesh.validate();
      ASSERT_TRUE(problems.empty()) << problems.front();
    }
  }
  EXPECT_TRUE(mesh.validate().empty());
  EXPECT_EQ(mesh.triangles(), c.mesh.triangles);
  EXPECT_EQ(mesh.activeVertices(), c.mesh.vertexCount());
}

// A split undone by collapseAgain leaves the mesh as it was before the split, slot by slot, and
// the same split then goes on as if nothing had happened.
TEST(SphereProgressiveMesh, CollapseAgainRedoesTheLastSplitExactly) {
  const sm::Character c = sm::builtinCharacters().front().make();
  sm::SegmentSphere sphere = sm::buildWholeSphereMesh(c.mesh, c.skeleton.mainRoot());
  sm::ProgressiveMesh mesh(static_cast<int>(sphere.vertexSource.size()), sphere.triangles);
  sm::decimateToBaseShape(sphere, mesh);
  int splits = 0;
  while (mesh.splitsLeft() > 0) {
    const std::vector<std::array<int, 3>> before = mesh.triangles();
    const int vertices = mesh.activeVertices(), triangles = mesh.activeTriangles(), left = mesh.splitsLeft();
    const sm::CollapseRecord split = mesh.splitLast();
    if (++splits % 97 == 0) {
      const sm::CollapseRecord redone = mesh.collapseAgain();
      EXPECT_EQ(redone.from, split.from);
      EXPECT_EQ(redone.to, split.to);
      EXPECT_FALSE(mesh.isVertexActive(split.from));
      EXPECT_EQ(mesh.degree(split.from), 0);
      ASSERT_EQ(mesh.triangles(), before) << "split " << splits;
      EXPECT_EQ(mesh.activeVertices(), vertices);
      EXPECT_EQ(mesh.activeTriangles(), triangles);
      EXPECT_EQ(mesh.splitsLeft(), left);
      const auto problems = mesh.validate();
      ASSERT_TRUE(problems.empty()) << problems.front();
      EXPECT_EQ(mesh.splitLast().from, split.from);
    }
  }
  EXPECT_TRUE(mesh.validate().empty());
  EXPECT_EQ(mesh.triangles(), c.mesh.triangles);
}

TEST(SphereProgressiveMesh, LinkConditionRefusesTheTetrahedron) {
  sm::ProgressiveMesh tet(4, {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}});
  EXPECT_TRUE(tet.validate().empty());
  EXPECT_FALSE(tet.isCollapseOk(0, 1));  // would leave three vertices
  sm::ProgressiveMesh octa(6, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}, {5, 2, 1}, {5, 3, 2}, {5, 4, 3}, {5, 1, 4}});
  EXPECT_TRUE(octa.isCollapseOk(0, 1));
  EXPECT_FALSE(octa.isCollapseOk(0, 5));  // not an edge
}

// Every invariant of a hierarchical parameterization, with bijectivity checked after every
// insertion and optimization sweep.
void expectBijectiveSpheres(const sm::Character& c) {
  const sm::Segmentation seg = sm::segmentCharacter(c);
  sm::SphereParamOptions options;
  options.embed.checkEveryStep = true;
  const sm::SphereParameterization p = sm::parameterizeHierarchical(c, seg, options);
  ASSERT_EQ(p.spheres.size(), seg.segments.size());
  EXPECT_EQ(p.totals.inverted, 0) << c.name;
  std::vector<int> covered(p.mesh.triangleCount(), 0);
  for (const sm::SegmentSphere& s : p.spheres) {
    EXPECT_EQ(sm::countInverted(s), 0) << c.name << " " << c.skeleton.jointName(s.joint);
    EXPECT_NEAR(sm::coverage(s), 1.0, 1e-9) << c.name << " " << c.skeleton.jointName(s.joint);
    for (const sm::Vec3& x : s.sphere) EXPECT_NEAR(x.norm(), 1.0, 1e-12);
    for (std::size_t t = 0; t < s.triangles.size(); ++t)
      if (s.triangleRole[t] == sm::SegmentSphere::TriangleRole::Own) {
        ++covered[s.triangleSource[t]];
        // Own triangles are the mesh's, corner for corner.
        for (int k = 0; k < 3; ++k) EXPECT_EQ(s.vertexSource[s.triangles[t][k]], p.mesh.triangles[s.triangleSource[t]][k]);
      }
    if (s.segment == 0) continue;
    // The parent loop stays on the cone's base circle, 1/3 below the centre opposite the cap.
    const sm::Vec3 axis = -s.sphere[s.cap];
    for (int v : s.parentLoop) EXPECT_NEAR(axis.dot(s.sphere[v]), -1.0 / 3, 1e-9);
    EXPECT_EQ(s.vertexRole[s.representative], sm::SegmentSphere::VertexRole::Own);
  }
  for (int t = 0; t < p.mesh.triangleCount(); ++t) ASSERT_EQ(covered[t], 1) << "triangle " << t;
  const nlohmann::json j = sm::sphereParameterizationToJson(p, c.skeleton);
  for (const char* key : {"mode", "spheres", "inverted", "area_within_2", "area_within_1", "area_median_abs",
                          "angle_mean_abs", "seconds", "triangles_per_second"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"joint", "vertices", "triangles", "inverted", "area_within_2", "angle_mean_abs"})
    EXPECT_TRUE(j["spheres"][0].contains(key)) << key;
  // Where the time went: disjoint phases inside each sphere's seconds, and every sphere inserts
  // and relaxes.
  const char* phases[] = {"decimate", "project", "insert", "pair_relax", "amse", "relax", "untwist", "check"};
  double total = 0;
  for (const char* phase : phases) {
    ASSERT_TRUE(j["phase_seconds"].contains(phase)) << phase;
    EXPECT_GE(j["phase_seconds"][phase].get<double>(), 0) << phase;
    total += j["phase_seconds"][phase].get<double>();
  }
  EXPECT_LE(total, p.seconds);
  for (const sm::SegmentSphere& s : p.spheres) {
    const sm::SpherePhaseSeconds& f = s.figures.phases;
    EXPECT_LE(f.decimate + f.project + f.insert + f.pairRelax + f.amse + f.relax + f.untwist + f.check, s.figures.seconds);
    EXPECT_GT(f.insert, 0);
    EXPECT_GT(f.relax, 0);
  }
  testing::Test::RecordProperty("area_within_2", std::to_string(p.totals.areaWithin2));
}

class SphereCorpus : public testing::TestWithParam<const char*> {};

TEST_P(SphereCorpus, HierarchicalSpheresAreBijective) {
  const std::string path = smtest::corpusFile(GetParam());
  SM_REQUIRE_CORPUS(path);
  expectBijectiveSpheres(sm::loadGltfFile(path));
}

INSTANTIATE_TEST_SUITE_P(Sphere, SphereCorpus,
                         testing::Values(SM_SURFACE_CHARACTERS),
                         [](const auto& info) { return smtest::fileStem(info.param); });

TEST(SphereBuiltin, HierarchicalSpheresAreBijective) {
  for (const sm::BuiltinInfo& b : sm::builtinCharacters()) {
    SCOPED_TRACE(b.id);
    expectBijectiveSpheres(b.make());
  }
}

// The single-sphere baseline runs the same embedding on the whole mesh; the hierarchy keeps
// far more triangles within the area bound on the same character.
TEST(SphereSingle, BaselineIsBijectiveAndTheHierarchyBeatsIt) {
  const std::string path = smtest::corpusFile("fox.glb");
  SM_REQUIRE_CORPUS(path);
  const sm::Character c = sm::loadGltfFile(path);
  sm::SphereParamOptions options;
  options.embed.checkEveryStep = true;
  const sm::SphereParameterization single = sm::parameterizeSingleSphere(c, options);
  ASSERT_EQ(single.spheres.size(), 1u);
  EXPECT_EQ(single.totals.inverted, 0);
  EXPECT_NEAR(sm::coverage(single.spheres[0]), 1.0, 1e-9);
  EXPECT_EQ(single.totals.ownTriangles, c.mesh.triangleCount());
  const sm::SphereParameterization hier = sm::parameterizeHierarchical(c, sm::segmentCharacter(c), options);
  // Issue 4, item 5: higher within 2 than the baseline — or both at the figure's ceiling, 1 (the
  // fox's baseline reaches it under the global relaxation), where the hierarchy must still win on
  // the figures that are not saturated.
  if (single.totals.areaWithin2 < 1) EXPECT_GT(hier.totals.areaWithin2, single.totals.areaWithin2);
  else EXPECT_EQ(hier.totals.areaWithin2, 1.0);
  EXPECT_GT(hier.totals.areaWithin1, single.totals.areaWithin1);
  EXPECT_LT(hier.totals.areaMedianAbs, single.totals.areaMedianAbs);
  EXPECT_LT(hier.totals.angleMeanAbs, single.totals.angleMeanAbs);
}

// Stage 2 leaves child loops turned about their shields at random (shield_untwist.h); on the
// built-in biped, untwisting turns them back to their 3D twist, keeps every sphere bijective and
// leaves better spheres (Eq. 7.1 and 7.2 lower) than the same run without it.
TEST(SphereUntwist, TurnsTheBipedsLimbLoopsBackAndImprovesItsSpheres) {
  const sm::Character c = sm::builtinCharacter("biped").make();
  const sm::Segmentation seg = sm::segmentCharacter(c);
  // The fixture: the biped embedded with the vertex-by-vertex relaxation, which leaves its limb
  // loops turned the most (the global one leaves 5 over 0.5 rad and no winding past π) and so
  // gives the untwisting its hardest cases, the winding one below among them.
  sm::SphereParamOptions on;
  on.embed.relax.solver = sm::DistortionRelaxOptions::Solver::VertexNewton;
  sm::SphereParamOptions off = on;
  off.untwist.enabled = false;
  const sm::SphereParameterization before = sm::parameterizeHierarchical(c, seg, off);
  const sm::SphereParameterization after = sm::parameterizeHierarchical(c, seg, on);
  ASSERT_EQ(before.spheres.size(), after.spheres.size());

  // The twist is the loop's turn on the sphere: turning the whole sphere about a shield's centre
  // adds exactly that angle to its twist.
  int untwisted = 0;
  for (std::size_t i = 0; i < before.spheres.size(); ++i) {
    const sm::SegmentSphere& s = before.spheres[i];
    const std::vector<double> twist = sm::shieldTwists(s);
    ASSERT_EQ(twist.size(), s.shields.size());
    EXPECT_EQ(s.figures.shieldTwistBefore, 0);  // nothing turned, nothing recorded
    if (s.shields.empty()) continue;
    sm::SegmentSphere turned = s;
    const sm::Vec3 centre = s.shieldCentre(s.shields[0]);
    for (sm::Vec3& x : turned.sphere) x = Eigen::AngleAxisd(0.7, centre) * x;
    EXPECT_NEAR(std::remainder(sm::shieldTwists(turned)[0] - twist[0] - 0.7, 2 * kPi), 0, 1e-9) << "segment " << i;

    const sm::SegmentSphere& u = after.spheres[i];
    EXPECT_TRUE(sm::isBijective(u)) << "segment " << i;
    double largest = 0;
    for (double t : twist) largest = std::max(largest, std::abs(t));
    if (s.cap < 0) {  // the root's shields are left (ShieldUntwistOptions::root)
      EXPECT_EQ(u.figures.shieldTwistBefore, 0);
      continue;
    }
    EXPECT_NEAR(u.figures.shieldTwistBefore, largest, 1e-12) << "segment " << i;
    EXPECT_LE(u.figures.shieldTwistAfter, u.figures.shieldTwistBefore + 1e-9) << "segment " << i;
    untwisted += largest > 0.5 && u.figures.shieldTwistAfter < sm::ShieldUntwistOptions{}.tolerance;
  }
  std::printf("biped: %d limb spheres untwisted from over 0.5 rad; angle %.4f -> %.4f, area median %.4f -> %.4f\n",
              untwisted, before.totals.angleMeanAbs, after.totals.angleMeanAbs, before.totals.areaMedianAbs,
              after.totals.areaMedianAbs);
  EXPECT_GE(untwisted, 6);

  // Shin.R's foot loop sits −130° off on its own, but the shin winds +232° to it from the knee:
  // the untwist takes the unwinding branch, and the shin comes out as its mirror twin does
  // (measured: Eq. 7.1 mean 0.866 against Shin.L's 0.845; 1.07 when turned by +130°).
  auto sphereOf = [&](const sm::SphereParameterization& p, const char* joint) -> const sm::SegmentSphere& {
    for (const sm::SegmentSphere& s : p.spheres)
      if (c.skeleton.jointName(s.joint) == joint) return s;
    throw std::runtime_error(std::string("no sphere of ") + joint);
  };
  const double shinTwist = sm::shieldTwists(sphereOf(before, "Shin.R"))[0];
  EXPECT_GT(shinTwist, kPi) << "the loop's own angle, not the winding";
  EXPECT_LT(std::abs(sm::shieldTwists(sphereOf(after, "Shin.R"))[0]), 0.1);
  EXPECT_LT(sphereOf(after, "Shin.R").figures.angleMeanAbs, 1.05 * sphereOf(after, "Shin.L").figures.angleMeanAbs);
  EXPECT_LT(after.totals.angleMeanAbs, before.totals.angleMeanAbs);
  EXPECT_LT(after.totals.areaMedianAbs, before.totals.areaMedianAbs);
  EXPECT_EQ(after.totals.inverted, 0);
}

TEST(SphereErrors, SingleSphereRefusesAMultiPieceCharacter) {
  const std::string path = smtest::corpusFile("spider.glb");
  SM_REQUIRE_CORPUS(path);
  EXPECT_THROW(sm::parameterizeSingleSphere(sm::loadGltfFile(path)), sm::InputError);
}

TEST(SphereErrors, OptionsOutOfRangeNameTheOption) {
  sm::SphereParamOptions o;
  o.embed.optimizeRatio = 1.0;
  try {
    o.validate();
    FAIL();
  } catch (const sm::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ratio"), std::string::npos);
  }
  sm::SphereParamOptions u;
  u.untwist.maxStep = 0;
  try {
    u.validate();
    FAIL();
  } catch (const sm::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("maxStep"), std::string::npos);
  }
}

}  // namespace
