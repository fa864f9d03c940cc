// Stage 4 as one pipeline: common boundary loops (boundary_merge.h), the boundary gap check, edge
// refinement, the exact alignment with its fold prevention, and alignCharacters on real spheres.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <numbers>

#include "align/align_json.h"
#include "align/boundary_gap.h"
#include "align/boundary_merge.h"
#include "align/edge_refinement.h"
#include "align/loop_separation.h"
#include "align/exact_alignment.h"
#include "align/hierarchical_alignment.h"
#include "align/shield_layout.h"
#include "align/tip_alignment.h"
#include "builtin/builtin.h"
#include "common/error.h"
#include "pairing/major_pairs.h"
#include "pairing/suggest_pairs.h"
#include "remesh/common_mesh.h"
#include "remesh/morph.h"
#include "segment/segment.h"
#include "sphere/parameterize.h"
#include "sphere/progressive_mesh.h"
#include "sphere/sphere_check.h"
#include "sphere/spherical_geometry.h"
#include "remesh_checks.h"
#include "test_support.h"

namespace {

constexpr double kPi = std::numbers::pi;
const sm::Vec3 X = sm::Vec3::UnitX(), Y = sm::Vec3::UnitY(), Z = sm::Vec3::UnitZ();
using VR = sm::SegmentSphere::VertexRole;
using TR = sm::SegmentSphere::TriangleRole;

double degrees(double d) { return d * kPi / 180; }

// The point at polar angle θ on the circle at height −1/3 around +z (the cone base of stage 2).
sm::Vec3 onCircle(double theta) {
  const double r = std::sqrt(8.0) / 3;
  return {r * std::cos(theta), r * std::sin(theta), -1.0 / 3};
}

// A regular octahedron as a sphere of one segment, its equator (X, Y, −X, −Y) the parent loop:
// the segment is the north half, the cap the south pole.
sm::SegmentSphere octahedron() {
  sm::SegmentSphere s;
  s.position = {Z, X, Y, -X, -Y, -Z};
  s.sphere = s.position;
  s.vertexSource = {0, 1, 2, 3, 4, -1};
  s.vertexRole = {VR::Own, VR::ParentBoundary, VR::ParentBoundary, VR::ParentBoundary, VR::ParentBoundary, VR::Cap};
  s.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}, {5, 2, 1}, {5, 3, 2}, {5, 4, 3}, {5, 1, 4}};
  s.triangleRole = {TR::Own, TR::Own, TR::Own, TR::Own, TR::Cap, TR::Cap, TR::Cap, TR::Cap};
  s.triangleSource = {0, 1, 2, 3, -1, -1, -1, -1};
  s.parentLoop = {1, 2, 3, 4};
  s.cap = 5;
  return s;
}

void expectClosedAndBijective(const sm::SegmentSphere& s) {
  sm::ProgressiveMesh mesh(static_cast<int>(s.sphere.size()), s.triangles);
  const auto problems = mesh.validate();
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_EQ(sm::countInverted(s), 0);
  EXPECT_NEAR(sm::coverage(s), 1.0, 1e-9);
  for (const sm::Vec3& v : s.sphere) EXPECT_NEAR(v.norm(), 1.0, 1e-12);
}

// Issue 5, item 4: no inverted triangle after merging and after alignment; corresponding
// boundaries coincide within 1e-9 rad in the same cyclic order; every sphere closed and bijective.
void expectAlignmentInvariants(const sm::Alignment& al) {
  EXPECT_EQ(al.invertedAfterMerge, 0);
  EXPECT_EQ(al.invertedAfterAlignment, 0);
  EXPECT_LT(al.boundaryGapMax, 1e-9);
  EXPECT_TRUE(al.boundaryOrderKept);
  for (const sm::AlignedPair& p : al.pairs) {
    for (const sm::AlignedSphere* s : {&p.a, &p.b}) expectClosedAndBijective(s->aligned);
    if (p.tip.aligned)  // tip_alignment.h: the leaves' tips coincide too
      EXPECT_LT(sm::arcLength(p.a.aligned.sphere[sm::leafTip(p.a.aligned)], p.b.aligned.sphere[sm::leafTip(p.b.aligned)]), 1e-9);
  }
}

// An octahedron whose equator carries `perEdge` extra vertices per edge and whose other edges are
// refined below `maxArc`: a fine sphere with a 4·(perEdge + 1)-vertex boundary loop.
sm::SegmentSphere fineSphere(int perEdge, double maxArc) {
  sm::SegmentSphere s = octahedron();
  std::vector<sm::EdgeInsertion> at;
  for (int k = 0; k < 4; ++k)
    for (int i = 1; i <= perEdge; ++i) at.push_back({1 + k, 1 + (k + 1) % 4, double(i) / (perEdge + 1)});
  std::vector<sm::BoundaryPoint> points;
  sm::insertOnLoop(s, s.parentLoop, at, points, nullptr);
  if (maxArc > 0) sm::refineLongEdges(s, maxArc, nullptr);
  return s;
}

TEST(BoundaryMerge, CommonLoopByPolarAngleWithHandValues) {
  // A at 0°, 90°, 180°, 270°; B at 10°, 135°, 185°, 300° (both counter-clockwise about +z).
  const std::vector<sm::Vec3> a = {onCircle(0), onCircle(degrees(90)), onCircle(degrees(180)), onCircle(degrees(270))};
  const std::vector<sm::Vec3> b = {onCircle(degrees(10)), onCircle(degrees(135)), onCircle(degrees(185)),
                                   onCircle(degrees(300))};
  std::vector<sm::CommonLoopVertex> c = sm::mergeLoops(Z, a, b);
  // The common loop may start anywhere: start it at a0.
  const auto start = std::find_if(c.begin(), c.end(), [](const sm::CommonLoopVertex& v) { return v.a == 0; });
  ASSERT_NE(start, c.end());
  std::rotate(c.begin(), start, c.end());
  // a0–b0 (10° apart, under 0.3 of the shorter edge, 70°) and a2–b2 (5° < 0.3 · 50°) become one;
  // a1–b1 (45° > 0.3 · 50°) and a3–b3 (30° > 0.3 · 70°) are inserted on each other's edges.
  ASSERT_EQ(c.size(), 6u);
  auto expect = [&](int i, int ai, int bi, int first, int second, double lambda) {
    SCOPED_TRACE(i);
    EXPECT_EQ(c[i].a, ai);
    EXPECT_EQ(c[i].b, bi);
    if (ai >= 0 && bi >= 0) return;
    EXPECT_EQ(c[i].first, first);
    EXPECT_EQ(c[i].second, second);
    EXPECT_NEAR(c[i].lambda, lambda, 1e-12);
  };
  expect(0, 0, 0, -1, -1, 0);
  expect(1, 1, -1, 0, 1, 80.0 / 125);  // a1 on B's edge b0 → b1
  expect(2, -1, 1, 1, 2, 45.0 / 90);   // b1 on A's edge a1 → a2
  expect(3, 2, 2, -1, -1, 0);
  expect(4, 3, -1, 2, 3, 85.0 / 115);
  expect(5, -1, 3, 3, 0, 30.0 / 90);
  // Loops turning opposite ways cannot share a cyclic order.
  const std::vector<sm::Vec3> reversed(b.rbegin(), b.rend());
  EXPECT_THROW(sm::mergeLoops(Z, a, reversed), sm::InvariantError);
  EXPECT_THROW(sm::mergeLoops(Z, a, b, {.snap = 0.5}), sm::InputError);
}

TEST(BoundaryMerge, InsertingOnALoopSplitsBothSidesAndKeepsTheMeshBijective) {
  sm::SegmentSphere s = octahedron();
  std::vector<sm::BoundaryPoint> points;
  std::vector<int> segment(6, 7);
  // Two points on X–Y (given from the far end once, to check the direction), one on −X–−Y.
  const std::vector<sm::EdgeInsertion> at = {{1, 2, 0.25}, {2, 1, 0.25}, {3, 4, 0.5}};
  const std::vector<int> made = sm::insertOnLoop(s, s.parentLoop, at, points, &segment);
  ASSERT_EQ(made, (std::vector<int>{6, 7, 8}));
  EXPECT_EQ(s.parentLoop, (std::vector<int>{1, 6, 7, 2, 3, 8, 4}));
  EXPECT_EQ(s.sphere.size(), 9u);
  EXPECT_EQ(s.triangles.size(), 14u);
  EXPECT_EQ(segment.size(), 9u);
  expectClosedAndBijective(s);
  EXPECT_NEAR(sm::arcLength(s.sphere[1], s.sphere[6]), kPi / 8, 1e-12);
  EXPECT_NEAR(sm::arcLength(s.sphere[1], s.sphere[7]), 3 * kPi / 8, 1e-12);
  EXPECT_TRUE(s.position[8].isApprox(sm::Vec3(-0.5, -0.5, 0)));
  EXPECT_EQ(s.vertexRole[6], VR::ParentBoundary);
  EXPECT_EQ(s.vertexSource[6], -1);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].vertex, 6);
  EXPECT_EQ(points[0].from, 1);
  EXPECT_EQ(points[0].to, 2);
  EXPECT_NEAR(points[0].t, 0.25, 1e-15);
  EXPECT_NEAR(points[1].t, 0.75, 1e-15);
  // A point between two inserted ones lies on the same edge of the character.
  const std::vector<sm::EdgeInsertion> inner = {{6, 7, 0.5}};
  const std::vector<int> mid = sm::insertOnLoop(s, s.parentLoop, inner, points, nullptr);
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(points[3].vertex, mid[0]);
  EXPECT_EQ(points[3].from, 1);
  EXPECT_EQ(points[3].to, 2);
  EXPECT_NEAR(points[3].t, 0.5, 1e-15);
  EXPECT_TRUE(s.position[mid[0]].isApprox(sm::Vec3(0.5, 0.5, 0)));
  expectClosedAndBijective(s);
  // Own and cap triangles stay own and cap: 4 + 4 own (the north fan), 4 + 4 cap.
  EXPECT_EQ(std::count(s.triangleRole.begin(), s.triangleRole.end(), TR::Own), 8);
  EXPECT_EQ(std::count(s.triangleRole.begin(), s.triangleRole.end(), TR::Cap), 8);
  std::vector<sm::EdgeInsertion> notOnLoop = {{0, 1, 0.5}};
  EXPECT_THROW(sm::insertOnLoop(s, s.parentLoop, notOnLoop, points, nullptr), sm::InvariantError);
}

TEST(BoundaryGap, DistancesToTheOtherPolylineAndTheCyclicOrder) {
  // Distance to a great arc: across it in its span, to the nearer end beyond it.
  const sm::Vec3 mid = (X + Y).normalized();
  EXPECT_NEAR(sm::arcToSegment(std::cos(0.1) * mid + std::sin(0.1) * Z, X, Y), 0.1, 1e-12);
  EXPECT_NEAR(sm::arcToSegment(sm::Vec3(1, -1, 0).normalized(), X, Y), kPi / 4, 1e-12);
  std::vector<sm::Vec3> a;
  for (int i = 0; i < 6; ++i) a.push_back(onCircle(i * kPi / 3));
  std::vector<sm::Vec3> shifted(a.begin() + 2, a.end());
  shifted.insert(shifted.end(), a.begin(), a.begin() + 2);
  sm::BoundaryGap g = sm::boundaryGap(a, shifted);
  EXPECT_LT(g.gap, 1e-15);
  EXPECT_TRUE(g.sameOrder);
  const std::vector<sm::Vec3> reversed(a.rbegin(), a.rend());
  g = sm::boundaryGap(a, reversed);
  EXPECT_LT(g.gap, 1e-15);
  EXPECT_FALSE(g.sameOrder);
  // One vertex of b lifted off the polyline by 0.01 rad towards the pole at its own place.
  std::vector<sm::Vec3> lifted = a;
  const sm::Vec3 up = (Z - Z.dot(a[3]) * a[3]).normalized();
  lifted[3] = std::cos(0.01) * a[3] + std::sin(0.01) * up;
  g = sm::boundaryGap(a, lifted);
  EXPECT_GT(g.gap, 0.009);
  EXPECT_LT(g.gap, 0.01 + 1e-12);
  EXPECT_TRUE(g.sameOrder);
}

// The small circle of radius r about c, n points, counter-clockwise about c.
std::vector<sm::Vec3> smallCircle(const sm::Vec3& c, double r, int n) {
  const sm::Vec3 u = c.unitOrthogonal(), v = c.cross(u);
  std::vector<sm::Vec3> out;
  for (int i = 0; i < n; ++i)
    out.push_back(std::cos(r) * c + std::sin(r) * (std::cos(2 * kPi * i / n) * u + std::sin(2 * kPi * i / n) * v));
  return out;
}

TEST(LoopSeparation, CrossingsAndGapsOfLoopsOnTheSphere) {
  const sm::Vec3 c0 = X, c1 = std::cos(0.5) * X + std::sin(0.5) * Y;  // 0.5 rad apart
  // Two circles of radius 0.2, 0.1 apart: the polylines' gap is that within the spacing's
  // effect (64 points: below 1e-3).
  std::vector<std::vector<sm::Vec3>> loops{smallCircle(c0, 0.2, 64), smallCircle(c1, 0.2, 64)};
  sm::LoopSeparation s = sm::loopSeparation(loops);
  EXPECT_TRUE(s.separate());
  EXPECT_EQ(s.crossings, 0);
  EXPECT_NEAR(s.gap, 0.1, 1e-3);
  // Radius 0.3: each crosses the other twice (the 0.1 rad overlap spans many edges).
  loops = {smallCircle(c0, 0.3, 64), smallCircle(c1, 0.3, 64)};
  s = sm::loopSeparation(loops);
  EXPECT_FALSE(s.separate());
  EXPECT_EQ(s.crossings, 2);
  // One loop: no gap; a figure eight (a point swapped across the loop) crosses itself.
  std::vector<sm::Vec3> eight = smallCircle(c0, 0.2, 8);
  loops = {eight};
  s = sm::loopSeparation(loops);
  EXPECT_EQ(s.crossings, 0);
  EXPECT_EQ(s.gap, 1e9);
  std::swap(eight[2], eight[6]);
  loops = {eight};
  EXPECT_GT(sm::loopSeparation(loops).crossings, 0);
  // Nested loops do not cross, and their gap is the difference of radii.
  loops = {smallCircle(c0, 0.1, 64), smallCircle(c0, 0.3, 64)};
  s = sm::loopSeparation(loops);
  EXPECT_EQ(s.crossings, 0);
  EXPECT_NEAR(s.gap, 0.2, 1e-3);
  EXPECT_EQ(s.crossingsBetween(0, 1), 0);
  EXPECT_NEAR(s.gapBetween(1, 0), 0.2, 1e-3);
}

TEST(LoopSeparation, ShrinksTheSmallerOfLoopsTooNearUntilApart) {
  // shrinkAbout keeps the direction and scales the arc.
  const sm::Vec3 far = std::cos(0.4) * X + std::sin(0.4) * Y;
  const sm::Vec3 in = sm::shrinkAbout(X, far, 0.5);
  EXPECT_NEAR(sm::arcLength(X, in), 0.2, 1e-12);
  EXPECT_NEAR(in.z(), 0, 1e-15);
  EXPECT_GT(in.y(), 0);
  // Circles of radii 0.25 and 0.3, 0.5 apart, overlap by 0.05; for a gap of 0.05 the smaller must
  // shrink to a radius of 0.15 (share 0.6): 0.9⁵ = 0.59 is the first share below.
  const sm::Vec3 c0 = X, c1 = std::cos(0.5) * X + std::sin(0.5) * Y;
  const std::vector<std::vector<sm::Vec3>> loops{smallCircle(c0, 0.25, 64), smallCircle(c1, 0.3, 64)};
  const std::vector<sm::Vec3> centres{c0, c1};
  const std::vector<uint8_t> both{1, 1}, second{0, 1}, neither{0, 0};
  std::vector<double> share = sm::shrinkToSeparate(loops, centres, both, 0.05);
  ASSERT_EQ(share.size(), 2u);
  EXPECT_NEAR(share[0], std::pow(0.9, 5), 1e-12);
  EXPECT_EQ(share[1], 1);
  // Only the larger may shrink: to 0.2 (share 2/3), 0.9⁴ = 0.66 the first below.
  share = sm::shrinkToSeparate(loops, centres, second, 0.05);
  ASSERT_EQ(share.size(), 2u);
  EXPECT_EQ(share[0], 1);
  EXPECT_NEAR(share[1], std::pow(0.9, 4), 1e-12);
  // Nothing may shrink, or not far enough: refused.
  EXPECT_TRUE(sm::shrinkToSeparate(loops, centres, neither, 0.05).empty());
  EXPECT_TRUE(sm::shrinkToSeparate(loops, centres, both, 0.05, {.step = 0.9, .floor = 0.7}).empty());
}

TEST(EdgeRefinement, SplitsEveryLongEdgeButTheLoopsAndStaysBijective) {
  // An octahedron whose equator (the loop) already has edges of π/16: every edge ends <= 0.5.
  sm::SegmentSphere s = fineSphere(7, 0);
  const std::vector<int> loop = s.parentLoop;
  const std::size_t before = s.sphere.size();
  std::vector<int> segment(before, 3);
  const int splits = sm::refineLongEdges(s, 0.5, &segment);
  EXPECT_GT(splits, 0);
  EXPECT_EQ(s.sphere.size(), before + splits);
  EXPECT_EQ(segment.size(), s.sphere.size());
  expectClosedAndBijective(s);
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k) EXPECT_LE(sm::arcLength(s.sphere[t[k]], s.sphere[t[(k + 1) % 3]]), 0.5);
  EXPECT_EQ(s.parentLoop, loop);  // loop edges are never split
  // A loop edge longer than the bound stays (its triangles' other edges then stay long too).
  sm::SegmentSphere coarse = octahedron();
  sm::refineLongEdges(coarse, 0.5, nullptr);
  expectClosedAndBijective(coarse);
  EXPECT_EQ(coarse.parentLoop, (std::vector<int>{1, 2, 3, 4}));
}

// Edges between two held vertices that are not loop edges get a free midpoint; loop edges never
// split. On the octahedron with its equator (the parent loop) and its north pole held: the four
// edges from the pole.
TEST(EdgeRefinement, SplitsTheEdgesBetweenHeldVerticesButTheLoops) {
  sm::SegmentSphere s = octahedron();
  std::vector<uint8_t> held = {0, 1, 1, 1, 1, 0};
  EXPECT_EQ(sm::splitEdgesBetween(s, held, nullptr), 0);
  held[0] = 1;
  std::vector<int> segment(6, 2);
  EXPECT_EQ(sm::splitEdgesBetween(s, held, &segment), 4);
  EXPECT_EQ(s.sphere.size(), 10u);
  EXPECT_EQ(segment.size(), 10u);
  expectClosedAndBijective(s);
  EXPECT_EQ(s.parentLoop, (std::vector<int>{1, 2, 3, 4}));
  for (int v = 6; v < 10; ++v) EXPECT_NEAR(sm::arcLength(s.sphere[v], Z), kPi / 4, 1e-12);
  // Asked for by name, a loop edge stays whole and the others split once.
  EXPECT_TRUE(sm::splitEdges(s, {{1, 2}}, nullptr).empty());
  EXPECT_EQ(sm::splitEdges(s, {{0, 6}, {1, 5}}, nullptr).size(), 2u);
  expectClosedAndBijective(s);
}

// Twisting the boundary loop of a fine sphere: the loop ends exactly at its targets, the sphere
// stays bijective, small and large twists alike (the large one needs the fold prevention).
TEST(ExactAlignment, MovesTheBoundaryExactlyAndNeverFolds) {
  for (const double twist : {0.05, 0.6, 1.4}) {
    SCOPED_TRACE(twist);
    sm::SegmentSphere s = fineSphere(7, 0.3);
    ASSERT_EQ(s.parentLoop.size(), 32u);
    const Eigen::AngleAxisd turn(twist, Z);
    std::vector<sm::Vec3> targets;
    for (int v : s.parentLoop) targets.push_back(turn * s.sphere[v]);
    const sm::ExactAlignmentStats st = sm::alignExactly(s, s.parentLoop, targets, "twisted sphere");
    expectClosedAndBijective(s);
    for (std::size_t k = 0; k < targets.size(); ++k) EXPECT_LT((s.sphere[s.parentLoop[k]] - targets[k]).norm(), 1e-15);
    EXPECT_LT(st.rbfResidual, 1e-9);
    EXPECT_GT(st.rbfMaxDisplacement, 0.0);
    EXPECT_EQ(st.inverted, 0);
    EXPECT_EQ(st.steps, 1);  // a turn about the loop's axis is in the field's linear part
  }
}

// A wave along the loop (tangential and in latitude): at amplitude 0.9 the field alone folds
// triangles next to the loop, and the fold prevention reaches the same targets without.
TEST(ExactAlignment, PreventsTheFoldsOfTheFieldOnAWavyLoop) {
  for (const double amplitude : {0.3, 0.9}) {
    SCOPED_TRACE(amplitude);
    sm::SegmentSphere s = fineSphere(7, 0.3);
    std::vector<sm::Vec3> targets;
    for (int v : s.parentLoop) {
      const double theta = std::atan2(s.sphere[v].y(), s.sphere[v].x());
      const double azimuth = theta + 0.3 * std::sin(3 * theta), latitude = amplitude * std::sin(2 * theta);
      targets.emplace_back(std::cos(latitude) * std::cos(azimuth), std::cos(latitude) * std::sin(azimuth),
                           std::sin(latitude));
    }
    const sm::ExactAlignmentStats st = sm::alignExactly(s, s.parentLoop, targets, "wavy loop");
    expectClosedAndBijective(s);
    for (std::size_t k = 0; k < targets.size(); ++k) EXPECT_LT((s.sphere[s.parentLoop[k]] - targets[k]).norm(), 1e-15);
    EXPECT_EQ(st.steps, 1);
    if (amplitude < 0.5) EXPECT_EQ(st.foldedByField, 0);  // the field alone
    else EXPECT_GT(st.foldedByField, 0);                  // the fold prevention
  }
}

// Two boundary vertices a hair apart (as the shield layout can leave two loops): the field of
// their moves, fitted as it is, is singular; the free vertices follow it with the two taken as one
// centre, and the boundary still ends exactly at its targets.
TEST(ExactAlignment, FollowsBoundaryVerticesAHairApart) {
  for (const double hair : {2e-9, 1e-8}) {
    SCOPED_TRACE(hair);
    sm::SegmentSphere s = fineSphere(7, 0.3);
    // A free neighbour of the loop's first vertex, moved along their edge to `hair` from it.
    const int loopVertex = s.parentLoop[0];
    int free = -1;
    for (const auto& t : s.triangles)
      for (int k = 0; k < 3 && free < 0; ++k)
        if (t[k] == loopVertex && std::find(s.parentLoop.begin(), s.parentLoop.end(), t[(k + 1) % 3]) == s.parentLoop.end())
          free = t[(k + 1) % 3];
    ASSERT_GE(free, 0);
    const sm::Vec3 l = s.sphere[loopVertex];
    s.sphere[free] = sm::slerp(l, s.sphere[free], hair / sm::arcLength(l, s.sphere[free]));
    ASSERT_TRUE(sm::isBijective(s));
    std::vector<int> boundary = s.parentLoop;
    boundary.push_back(free);
    const Eigen::AngleAxisd turn(0.05, Z);
    const sm::Vec3 shift = sm::Vec3(0.3, -0.2, 0.1).normalized() * 0.02;  // not a rigid turn
    std::vector<sm::Vec3> centres, moves, targets;
    for (int v : boundary) {
      targets.push_back((turn * s.sphere[v] + (v == free || v == loopVertex ? shift : sm::Vec3::Zero())).normalized());
      centres.push_back(s.sphere[v]);
      moves.push_back(sm::tangentStepTo(s.sphere[v], targets.back()));
    }
    ASSERT_FALSE(sm::RbfDisplacement(centres, moves).fitted());  // what the merging is for
    const sm::ExactAlignmentStats st = sm::alignExactly(s, boundary, targets, "a hair apart");
    expectClosedAndBijective(s);
    for (std::size_t k = 0; k < targets.size(); ++k) EXPECT_LT((s.sphere[boundary[k]] - targets[k]).norm(), 1e-15);
    EXPECT_GT(st.rbfMaxDisplacement, 0.0);  // the free vertices followed
    EXPECT_EQ(st.inverted, 0);
  }
}

TEST(ExactAlignment, RefusesTargetsNoEmbeddingCanReach) {
  // The loop mirrored (y → −y) runs the other way round: every embedding with it inverts.
  sm::SegmentSphere s = fineSphere(3, 0.4);
  std::vector<sm::Vec3> targets;
  const Eigen::AngleAxisd turn(0.3, Z);  // (not antipodal anywhere)
  for (int v : s.parentLoop) targets.push_back(turn * sm::Vec3(s.sphere[v].x(), -s.sphere[v].y(), s.sphere[v].z()));
  sm::ExactAlignmentOptions o;
  o.maxSteps = 60;
  EXPECT_THROW(sm::alignExactly(s, s.parentLoop, targets, "mirrored", o), sm::InvariantError);
  EXPECT_THROW(sm::alignExactly(s, s.parentLoop, std::vector<sm::Vec3>(3, X), "short"), sm::InputError);
}

// A leaf's tip: its own vertex farthest from the parent loop in the dress pose. Two copies of
// a fine half-sphere leaf stretched along z (the tip is the north pole), B's bent by 0.4 rad about
// x away from the loop (a tail that curves): both tips meet half way, the loops stay exactly where
// they were, both spheres stay bijective, and the leaf's sampled morph distorts less; tips turned
// apart in the dress pose, or already together, are left alone.
TEST(TipAlignment, MovesBothTipsHalfWayAndHoldsTheLoops) {
  sm::SegmentSphere a = fineSphere(7, 0.3);
  for (std::size_t v = 0; v < a.position.size(); ++v) a.position[v] = a.sphere[v].cwiseProduct(sm::Vec3(1, 1, 3));
  ASSERT_EQ(sm::leafTip(a), 0);
  sm::SegmentSphere b = a;
  for (std::size_t v = 0; v < b.sphere.size(); ++v)
    if (b.sphere[v].z() > 0) b.sphere[v] = Eigen::AngleAxisd(0.4 * b.sphere[v].z(), X) * b.sphere[v];
  expectClosedAndBijective(b);
  const std::vector<sm::Vec3> loopA = [&] {
    std::vector<sm::Vec3> l;
    for (int v : a.parentLoop) l.push_back(a.sphere[v]);
    return l;
  }();
  std::vector<int> segmentA(a.sphere.size(), 0), segmentB(b.sphere.size(), 0);
  {  // Not the same feature: B's tip points another way in the dress pose.
    sm::SegmentSphere a2 = a, b2 = b;
    const sm::Similarity quarterTurn{.rotation = Eigen::AngleAxisd(kPi / 2, X).toRotationMatrix()};
    const sm::TipAlignmentStats turned = sm::alignTips(a2, segmentA, b2, segmentB, quarterTurn, "turned", {});
    EXPECT_FALSE(turned.aligned);
    EXPECT_NEAR(turned.turn, kPi / 2, 1e-12);
    EXPECT_EQ(a2.sphere, a.sphere);
    EXPECT_EQ(b2.sphere, b.sphere);
  }
  const sm::TipAlignmentStats st = sm::alignTips(a, segmentA, b, segmentB, sm::Similarity{}, "bent leaf", {});
  EXPECT_TRUE(st.aligned);
  EXPECT_NEAR(st.arcBefore, 0.4, 1e-12);
  EXPECT_LT(st.sizeShapeAfter, 0.99 * st.sizeShapeBefore);  // the leaf's sampled morph, better
  EXPECT_LE(st.foldsAfter, st.foldsBefore);
  EXPECT_EQ(sm::leafTip(a), 0);
  EXPECT_EQ(sm::leafTip(b), 0);
  EXPECT_LT(sm::arcLength(a.sphere[0], b.sphere[0]), 1e-12);
  EXPECT_NEAR(sm::arcLength(a.sphere[0], Z), 0.2, 1e-12);
  for (std::size_t k = 0; k < loopA.size(); ++k) {
    EXPECT_LT((a.sphere[a.parentLoop[k]] - loopA[k]).norm(), 1e-15);
    EXPECT_LT((b.sphere[b.parentLoop[k]] - loopA[k]).norm(), 1e-15);
  }
  expectClosedAndBijective(a);
  expectClosedAndBijective(b);
  EXPECT_EQ(segmentA.size(), a.sphere.size());
  EXPECT_EQ(segmentB.size(), b.sphere.size());
  // Already together: nothing moves.
  const std::vector<sm::Vec3> before = a.sphere;
  const sm::TipAlignmentStats again = sm::alignTips(a, segmentA, b, segmentB, sm::Similarity{}, "bent leaf", {});
  EXPECT_FALSE(again.aligned);
  EXPECT_EQ(a.sphere, before);
}

// The whole of stages 3–4 on the built-in biped and quadruped, with the root segments and the
// heads as the major pairs (every other segment merged into the root's sphere), by Alg. 6.
// (Of the full pairings of tests/pairs only quadruped↔hexapod aligns so far, below; see the issue
// notes for the others.)
TEST(AlignCharacters, BuiltinBipedAndQuadrupedMergeAndAlignWithCoincidentBoundaries) {
  const smtest::PreparedPair r =
      smtest::prepareBuiltinPair("biped", "quadruped", R"({"pairs": [["Hips", "Hips"], ["Head", "Head"]]})");
  const sm::Character &a = r.a, &b = r.b;
  const sm::SphereParameterization &pa = r.pa, &pb = r.pb;
  const sm::MajorPairs& major = r.major;
  const sm::AlignOptions options;
  std::vector<std::string> stages;
  const sm::Alignment al = sm::alignCharacters(pa, pb, major, sm::placementOfB(major, a.skeleton, b.skeleton), options, [&](std::string_view stage, double) {
    if (stages.empty() || stages.back() != stage) stages.emplace_back(stage);
  });
  EXPECT_EQ(stages, (std::vector<std::string>{"merge A", "merge B", "align"}));
  ASSERT_EQ(al.pairs.size(), 2u);
  expectAlignmentInvariants(al);
  for (const sm::AlignedPair& p : al.pairs)
    for (const sm::AlignedSphere* s : {&p.a, &p.b}) {
      EXPECT_EQ(s->vertexSegment.size(), s->aligned.sphere.size());
      EXPECT_NEAR((s->rotation * s->rotation.transpose() - sm::Mat3::Identity()).norm(), 0.0, 1e-12);
      EXPECT_NEAR(s->rotation.determinant(), 1.0, 1e-12);
    }
  // A's spheres are not rotated; the head pair's parent loops coincide vertex for vertex, each
  // side holding its own vertices and the other's.
  const sm::AlignedPair& head = al.pairs[1];
  EXPECT_TRUE(head.a.rotation.isIdentity());
  EXPECT_TRUE(head.boneAxisDetermined);
  ASSERT_EQ(head.a.aligned.parentLoop.size(), head.b.aligned.parentLoop.size());
  EXPECT_GE(head.a.aligned.parentLoop.size(), head.a.merged.sphere.parentLoop.size());
  EXPECT_GE(head.a.aligned.parentLoop.size(), head.b.merged.sphere.parentLoop.size());
  // Every inserted vertex lies on an edge of its character, where its 3D position says.
  for (const auto& [side, param] : {std::pair{&head.a, &pa}, std::pair{&head.b, &pb}})
    for (const sm::BoundaryPoint& q : side->inserted) {
      ASSERT_GE(q.from, 0);
      ASSERT_GE(q.to, 0);
      EXPECT_GE(q.t, 0.0);
      EXPECT_LE(q.t, 1.0);
      const sm::Vec3 expected = (1 - q.t) * param->mesh.positions[q.from] + q.t * param->mesh.positions[q.to];
      EXPECT_LT((side->aligned.position[q.vertex] - expected).norm(), 1e-12);
    }
  const nlohmann::json j = sm::alignmentToJson(al, options, a.skeleton, b.skeleton);
  EXPECT_EQ(j["mode"], "hierarchical");
  EXPECT_EQ(j["major_spheres"], 2);
  EXPECT_EQ(j["spheres"][1]["joint_a"], "Head");
  EXPECT_EQ(j["spheres"][1]["parent_b"], "Hips");
  EXPECT_TRUE(j["spheres"][0]["parent_a"].is_null());
  EXPECT_FALSE(j["spheres"][0]["merged_a"].empty());
  // A single sphere has no hierarchy to align.
  sm::SphereParameterization single = pa;
  single.mode = sm::SphereParameterization::Mode::SingleSphere;
  EXPECT_THROW(sm::alignCharacters(single, pb, major, {}), sm::InputError);
}

}  // namespace

// The boundary can follow a given family of loops: a half turn of the loop about its axis (beyond
// the field's one step) through the rotations in between, ending exactly at the targets.
TEST(ExactAlignment, FollowsTheCallersPathsOfTheBoundary) {
  sm::SegmentSphere s = fineSphere(7, 0.3);
  const double turn = 2.0;
  std::vector<sm::Vec3> start, targets;
  for (int v : s.parentLoop) start.push_back(s.sphere[v]), targets.push_back(Eigen::AngleAxisd(turn, Z) * s.sphere[v]);
  int calls = 0;
  const sm::BoundaryPath path = [&](std::size_t k, double t) {
    ++calls;
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, 1.0);
    return sm::Vec3(Eigen::AngleAxisd(t * turn, Z) * start[k]);
  };
  const sm::ExactAlignmentStats st = sm::alignExactly(s, s.parentLoop, targets, "half-turned loop", {}, path);
  expectClosedAndBijective(s);
  for (std::size_t k = 0; k < targets.size(); ++k) EXPECT_LT((s.sphere[s.parentLoop[k]] - targets[k]).norm(), 1e-15);
  EXPECT_GT(st.steps, 1);
  EXPECT_GT(calls, 0);
}

// Shield layout on a real sphere (the built-in quadruped's root, straight from stage 2): every
// shield is pulled in about its representative copy and dragged to its geometric direction, and
// the sphere stays bijective.
TEST(ShieldLayout, ShrinksAndDragsTheShieldsOfARootSphereBijectively) {
  const sm::Character c = sm::builtinCharacter("quadruped").make();
  const sm::SphereParameterization p = sm::parameterizeHierarchical(c, sm::segmentCharacter(c));
  sm::SegmentSphere root = p.spheres[0];
  ASSERT_GE(root.shields.size(), 3u);
  const std::vector<sm::Vec3> directions = sm::shieldDirections(root);
  ASSERT_EQ(directions.size(), root.shields.size());
  for (const sm::Vec3& d : directions) EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  const sm::ShieldLayoutOptions options;
  auto radii = [&] {
    std::vector<double> r;
    for (const auto& shield : root.shields) {
      double m = 0;
      for (int v : shield.loop) m = std::max(m, sm::arcLength(root.sphere[shield.representative], root.sphere[v]));
      r.push_back(m);
    }
    return r;
  };
  const std::vector<double> before = radii();
  const sm::ShieldLayoutStats st = sm::layOutShields(root, directions, options);
  const std::vector<double> after = radii();
  // The shrink is best effort (a step that would fold is not taken), and in the drag the loops
  // are free again; on this sphere every shield still ends smaller (measured: the biggest
  // 1.67 → 0.97 rad, 1.56 when the shrink's own relaxation left the loops free).
  for (std::size_t k = 0; k < after.size(); ++k) EXPECT_LT(after[k], before[k]) << "shield " << k;
  EXPECT_LT(after[0], 1.2);
  expectClosedAndBijective(root);
  EXPECT_GT(st.before, 0.1);
  EXPECT_LT(st.after, options.tolerance);
  EXPECT_GT(st.rounds, 0);
  for (std::size_t k = 0; k < root.shields.size(); ++k) {
    const auto& shield = root.shields[k];
    EXPECT_LT(sm::arcLength(root.sphere[shield.representative], directions[k]), options.tolerance);
  }
  EXPECT_THROW(sm::layOutShields(root, std::vector<sm::Vec3>(1, X)), sm::InputError);
}

// A full hand-made pairing of tests/pairs (issue 5, item 7): the built-in quadruped and the
// many-legged creature, eleven pairs (the extra legs merged into their parent). Item 4's
// invariants after merging and after alignment.
TEST(AlignCharacters, BuiltinQuadrupedAndHexapodByTheirFullPairingFile) {
  const sm::Character a = sm::builtinCharacter("quadruped").make();
  const sm::Character b = sm::builtinCharacter("hexapod").make();
  const sm::Segmentation segA = sm::segmentCharacter(a), segB = sm::segmentCharacter(b);
  std::ifstream in(std::string(SM_PAIRS_DIR) + "/quadruped-hexapod.json");
  ASSERT_TRUE(in);
  const sm::Pairing pairing = sm::pairingFromJson(nlohmann::json::parse(in), a.skeleton, b.skeleton);
  const sm::MajorPairs major = sm::validateMajorPairs(pairing, a, segA, b, segB);
  const sm::SphereParameterization pa = sm::parameterizeHierarchical(a, segA), pb = sm::parameterizeHierarchical(b, segB);
  const sm::Alignment al = sm::alignCharacters(pa, pb, major, sm::placementOfB(major, a.skeleton, b.skeleton));
  ASSERT_EQ(al.pairs.size(), 11u);
  expectAlignmentInvariants(al);
  // Stage 5 on it (issue 6, item 2): the common mesh of all eleven spheres, as aligned and as the
  // morph builds it, relaxed.
  smtest::expectCommonMeshInvariants(sm::buildCommonMesh(al, pa, pb), a, pa, b, pb);
  smtest::expectRelaxedCommonMeshInvariants(al, a, pa, b, pb);
}

namespace {

// The hand-made pairings of tests/pairs (issue 5, item 7; the corpus's characters are skipped
// without it): item 4's invariants after merging and after alignment. Quadruped–hexapod's
// hierarchical run is BuiltinQuadrupedAndHexapodByTheirFullPairingFile above. Quadruped–hexapod's
// suggested pairing piece-wise aligns (283 s measured, on its layout attempt) but is left out for
// time. Fox–cesium_man by its file goes through only with the child twist
// (AlignOptions::childTwist): hierarchically after one failed attempt (143 s on the command line),
// piece-wise after two (292 s and 257 s), the corpus's slowest.
struct PairingCase {
  const char* name;
  bool piecewise;
  bool suggested = false;  // suggest-pairs' pairing (fitted to the segment trees, as the CLI's) instead of the file's
  /// R⊥ found near R_pat (the first attempts of alignCharacters, the limbs' twist following their
  /// 3D shape) rather than anywhere on the circle: measured so, and kept so.
  bool geometric = false;
  /// Aligned only with the child twist (AlignOptions::childTwist); measured so.
  bool childTwist = false;
};

void PrintTo(const PairingCase& c, std::ostream* os) {
  *os << c.name << (c.piecewise ? " piece-wise" : "") << (c.suggested ? " suggested" : "");
}

class AlignPairingFile : public ::testing::TestWithParam<PairingCase> {};

TEST_P(AlignPairingFile, KeepsTheInvariants) {
  const std::string name = GetParam().name;
  const std::string stemA = name.substr(0, name.find('-')), stemB = name.substr(name.find('-') + 1);
  const std::optional<sm::Character> a = smtest::characterByStem(stemA), b = smtest::characterByStem(stemB);
  SM_REQUIRE_CORPUS(std::string(a && b ? "present" : ""));
  const sm::Segmentation segA = sm::segmentCharacter(*a), segB = sm::segmentCharacter(*b);
  sm::Pairing pairing;
  if (GetParam().suggested) {
    pairing = sm::fitPairingToSegments(sm::suggestPairs(*a, *b), *a, segA, *b, segB);
  } else {
    std::ifstream in(std::string(SM_PAIRS_DIR) + "/" + name + ".json");
    ASSERT_TRUE(in);
    pairing = sm::pairingFromJson(nlohmann::json::parse(in), a->skeleton, b->skeleton);
  }
  const sm::MajorPairs major = sm::validateMajorPairs(pairing, *a, segA, *b, segB);
  sm::AlignOptions options;
  options.piecewise = GetParam().piecewise;
  const sm::SphereParameterization pa = sm::parameterizeHierarchical(*a, segA), pb = sm::parameterizeHierarchical(*b, segB);
  const sm::Alignment al = sm::alignCharacters(pa, pb, major, sm::placementOfB(major, a->skeleton, b->skeleton), options);
  EXPECT_EQ(al.pairs.size(), pairing.pairs.size());
  EXPECT_EQ(al.piecewise, options.piecewise);
  if (GetParam().geometric) EXPECT_NEAR(al.boneAxisWindow, kPi / 4, 1e-15);
  EXPECT_EQ(al.childTwist, GetParam().childTwist);
  if (GetParam().childTwist) EXPECT_FALSE(al.layout);  // the twist's own attempt, before the layout's: measured so
  // Only the first attempt (as merged, R⊥ near R_pat or piece-wise without the child twist) has
  // no failures before it.
  const bool firstAttempt =
      !al.layout && !al.childTwist && (options.piecewise || std::abs(al.boneAxisWindow - kPi / 4) < 1e-15);
  EXPECT_EQ(al.failedAttempts.empty(), firstAttempt);
  for (const std::string& why : al.failedAttempts) EXPECT_FALSE(why.empty());
  expectAlignmentInvariants(al);
  // Stage 5 on every aligned test pair (issue 6, item 2), as aligned and relaxed.
  smtest::expectCommonMeshInvariants(sm::buildCommonMesh(al, pa, pb), *a, pa, *b, pb);
  smtest::expectRelaxedCommonMeshInvariants(al, *a, pa, *b, pb);
}

// Issue 6, item 5 on cesium_man↔biped by its hand pairing (corpus): two rigs with different bone
// rolls. With R⊥ started from R_pat (the dress poses, B placed in A's frame) and kept near it, the
// geometric attempt goes through and the morph distorts less (Eq. 7.3 at u = ½) than the
// piece-wise baseline's (measured unsimplified: 0.3582 against 0.3800 with the correspondence
// relaxation trying every overlapped triangle and sampling about folds, 0.3623 against 0.3863
// before that with 40 sweeps, 0.3692 against 0.3904 with 12; 0.3757 at 12 without the surfaces in
// Eq. 6.5, BoneAxisOptions::gamma; before the piece-wise turn came from the surfaces,
// piecewise_roll.h, 0.385 against 0.514).
TEST(AlignCharacters, CesiumManToBipedHierarchicalMorphDistortsLessThanPiecewise) {
  const std::optional<smtest::PreparedPair> r = smtest::prepareTestPair("cesium_man-biped");
  SM_REQUIRE_CORPUS(std::string(r ? "present" : ""));
  const sm::Character *a = &r->a, *b = &r->b;
  const sm::MajorPairs& major = r->major;
  const sm::SphereParameterization &pa = r->pa, &pb = r->pb;
  double epsilon[2];
  for (const bool piecewise : {false, true}) {
    sm::AlignOptions options;
    options.piecewise = piecewise;
    const sm::Alignment al = sm::alignCharacters(pa, pb, major, sm::placementOfB(major, a->skeleton, b->skeleton), options);
    if (!piecewise) EXPECT_NEAR(al.boneAxisWindow, kPi / 4, 1e-15);  // the first attempt went through
    epsilon[piecewise] = sm::morphCharacters(al, *a, pa, *b, pb, {}).figures.sizeShapeMeanU05;
    if (piecewise) continue;

    // The correspondence relaxation (remesh/correspondence_relax.h), which the morph above ran:
    // the boundaries stay put bit for bit, the moved spheres stay bijective, the folds it
    // measures go down; and without it, the morph folds more and distorts more (measured
    // unsimplified: 4 260 most inverted and ε 0.3767 without, 1 681 and 0.3582 with).
    sm::Alignment relaxed = al;
    int before = 0, after = 0;
    for (std::size_t p = 0; p < relaxed.pairs.size(); ++p) {
      std::vector<double> fractions;  // reported after every sweep, rising, within (0, 1]
      const sm::CorrespondenceRelaxStats st =
          sm::relaxCorrespondence(relaxed.pairs[p], al.placement, {}, [&](double f) { fractions.push_back(f); });
      EXPECT_EQ(static_cast<int>(fractions.size()), st.sweeps) << "pair " << p;
      for (std::size_t k = 0; k < fractions.size(); ++k) {
        EXPECT_GT(fractions[k], k ? fractions[k - 1] : 0.0);
        EXPECT_LE(fractions[k], 1.0);
      }
      before += st.foldsBefore, after += st.foldsAfter;
      SCOPED_TRACE("pair " + std::to_string(p));
      smtest::expectRelaxationKeptLoopsAndBijectivity(al.pairs[p], relaxed.pairs[p]);
    }
    std::printf("cesium_man-biped: folding own triangles before the relaxation %d, after %d\n", before, after);
    EXPECT_LT(after, 0.7 * before);
    sm::MorphOptions off;
    off.relax.enabled = false;
    const sm::Morph with = sm::morphCharacters(al, *a, pa, *b, pb, {}), without = sm::morphCharacters(al, *a, pa, *b, pb, off);
    std::printf("cesium_man-biped: most inverted %d with the relaxation, %d without; ε %.4f and %.4f\n",
                with.figures.invertedMorphedMax, without.figures.invertedMorphedMax, with.figures.sizeShapeMeanU05,
                without.figures.sizeShapeMeanU05);
    EXPECT_LT(with.figures.invertedMorphedMax, 0.85 * without.figures.invertedMorphedMax);
    EXPECT_LT(with.figures.sizeShapeMeanU05, without.figures.sizeShapeMeanU05);
  }
  std::printf("cesium_man-biped: ε at u = ½ hierarchical %.4f, piece-wise %.4f\n", epsilon[0], epsilon[1]);
  EXPECT_LT(epsilon[0], epsilon[1]);
}

// Issue 6, items 2 and 5 on two flat-shaded characters (corpus): every edge of deer and husky is a
// crease, and no seam (common_mesh.h). The simplification crosses the creases, checked against
// the surfaces there (common_simplify.h), and keeps both sides within 0.2 % of their diagonals;
// each side's triangles stay flat-shaded. Measured, hierarchical: with every crease a seam
// (before), 44 458 of the overlay's 180 826 vertices on seams, 130 most inverted, 14 170
// triangles; crossing the creases on the quadrics alone, the A side 0.331 % off; now 5 220 seam
// vertices, 45 most inverted, 9 852 triangles, Hausdorff 0.150 % and 0.149 %.
TEST(CommonSimplify, FlatShadedDeerAndHuskyCrossTheirCreasesWithinTheBound) {
  const std::optional<smtest::PreparedPair> r = smtest::prepareTestPair("deer-husky");
  SM_REQUIRE_CORPUS(std::string(r ? "present" : ""));
  const sm::SphereParameterization &pa = r->pa, &pb = r->pb;
  for (const sm::SphereParameterization* p : {&pa, &pb})
    for (int t = 0; t < p->mesh.triangleCount(); ++t) ASSERT_TRUE(sm::flatShaded(p->mesh, t)) << "triangle " << t;
  const sm::Alignment al = sm::alignCharacters(pa, pb, r->major, sm::placementOfB(r->major, r->a.skeleton, r->b.skeleton));
  sm::MorphOptions options;
  options.simplify = true;
  const sm::Morph m = sm::morphCharacters(al, r->a, pa, r->b, pb, options);
  const sm::SimplifyStats& st = *m.simplified;
  std::printf("deer-husky simplified: %d → %d triangles, %d seam vertices of %d, Hausdorff %.4f %% and %.4f %%, %d most "
              "inverted\n",
              st.trianglesBefore, st.trianglesAfter, st.seamVertices, st.verticesBefore, 100 * m.exactness.hausdorffA,
              100 * m.exactness.hausdorffB, m.figures.invertedMorphedMax);
  EXPECT_TRUE(sm::commonMeshTopology(m.common).isSphere());
  EXPECT_LE(m.exactness.hausdorffA, 0.002);
  EXPECT_LE(m.exactness.hausdorffB, 0.002);
  EXPECT_LT(st.seamVertices, st.verticesBefore / 10);  // UV seams only
  EXPECT_LT(m.figures.invertedMorphedMax, 100);
  for (const auto& [side, p] : {std::pair{sm::Side::A, &pa}, std::pair{sm::Side::B, &pb}}) {
    const sm::CommonSide s = sm::commonSide(m.common, side, *p);
    int notFlat = 0;
    for (int t = 0; t < s.mesh.triangleCount(); ++t) notFlat += !sm::flatShaded(s.mesh, t);
    EXPECT_EQ(notFlat, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, AlignPairingFile,
                         ::testing::Values(PairingCase{"fox-husky", false}, PairingCase{"fox-cesium_man", false, false, true, true},
                                           PairingCase{"horse-deer", false}, PairingCase{"alpaca-horse", false, false, true},
                                           PairingCase{"deer-husky", false}, PairingCase{"cesium_man-biped", false, false, true},
                                           PairingCase{"quadruped-fox", false, false, true},
                                           PairingCase{"cesium_man-biped", true}, PairingCase{"quadruped-hexapod", true},
                                           PairingCase{"alpaca-horse", true}, PairingCase{"quadruped-fox", true},
                                           PairingCase{"horse-deer", true}, PairingCase{"deer-husky", true},
                                           PairingCase{"fox-husky", true},
                                           // suggest-pairs' pairings
                                           PairingCase{"fox-husky", false, true}, PairingCase{"fox-cesium_man", false, true},
                                           PairingCase{"horse-deer", false, true},
                                           PairingCase{"alpaca-horse", false, true}, PairingCase{"deer-husky", false, true},
                                           PairingCase{"cesium_man-biped", false, true},
                                           PairingCase{"quadruped-fox", false, true},
                                           PairingCase{"quadruped-hexapod", false, true},
                                           PairingCase{"horse-deer", true, true}, PairingCase{"alpaca-horse", true, true},
                                           PairingCase{"deer-husky", true, true}, PairingCase{"cesium_man-biped", true, true},
                                           PairingCase{"quadruped-fox", true, true}, PairingCase{"fox-husky", true, true},
                                           PairingCase{"fox-cesium_man", true, false, false, true},
                                           PairingCase{"fox-cesium_man", true, true, false, true}),
                         [](const ::testing::TestParamInfo<PairingCase>& info) {
                           std::string n = info.param.name;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n + (info.param.piecewise ? "_piecewise" : "") + (info.param.suggested ? "_suggested" : "");
                         });

}  // namespace
