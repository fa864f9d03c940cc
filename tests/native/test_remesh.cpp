// Stage 5: the compatible remesh (issue 6) — the overlay of two spheres and the common mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <numbers>
#include <random>
#include <set>

#include "align/hierarchical_alignment.h"
#include "builtin/planar_uv_atlas.h"
#include "mesh/predicates.h"
#include "mesh/surface_distance.h"
#include "mesh/topology.h"
#include "mesh/weld.h"
#include "remesh/common_mesh.h"
#include "remesh/common_simplify.h"
#include "remesh/fold_slide.h"
#include "remesh/morph_metrics.h"
#include "pairing/placement.h"
#include "remesh/sphere_overlay.h"
#include "sphere/spherical_geometry.h"
#include "remesh_checks.h"
#include "test_support.h"

namespace {

struct TestSphere {
  std::vector<sm::Vec3> x;
  std::vector<std::array<int, 3>> t;
  sm::SphereMeshView view() const { return {x, t}; }
};

// The octahedron with every face cut into 4^levels, on the unit sphere, turned by `turn`.
TestSphere octaSphere(int levels, const sm::Mat3& turn = sm::Mat3::Identity()) {
  TestSphere s;
  s.x = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  s.t = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      s.x.push_back((s.x[a] + s.x[b]).normalized());
      return mid[key] = int(s.x.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& [a, b, c] : s.t) {
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}});
    }
    s.t = std::move(next);
  }
  for (sm::Vec3& p : s.x) p = (turn * p).normalized();
  return s;
}

double totalArea(const sm::SphereOverlay& o) {
  double sum = 0;
  for (const auto& [a, b, c] : o.triangles) sum += sm::sphericalArea(o.positions[a], o.positions[b], o.positions[c]);
  return sum;
}

bool inside(const sm::Vec3& p, const sm::Vec3& a, const sm::Vec3& b, const sm::Vec3& c) {
  return sm::orientSphere(a, b, p) > 0 && sm::orientSphere(b, c, p) > 0 && sm::orientSphere(c, a, p) > 0;
}

// The triangles of `m` that fold somewhere in the morph, B placed by `placement`.
int foldingTriangles(const sm::CommonMesh& m, const sm::Similarity& placement = {}) {
  int n = 0;
  for (const auto& [i, j, k] : m.triangles)
    n += sm::foldsInMorph(m.positionA[i], m.positionA[j], m.positionA[k], placement.apply(m.positionB[i]),
                          placement.apply(m.positionB[j]), placement.apply(m.positionB[k]));
  return n;
}

}  // namespace

// Two spheres in general position: the overlay refines both. Every result triangle lies in the A
// and the B triangle it names, the areas add up to the sphere's, and the counts obey Euler's
// formula with one vertex per crossing.
TEST(SphereOverlay, RefinesBothMeshesOfTwoSpheresInGeneralPosition) {
  const TestSphere a = octaSphere(3);
  const TestSphere b = octaSphere(2, sm::Mat3(Eigen::AngleAxisd(0.3, sm::Vec3(1, 2, 3).normalized())));
  const std::vector<uint8_t> all(b.t.size(), 1);
  const sm::SphereOverlay o = sm::overlaySpheres(a.view(), b.view(), all, {});
  EXPECT_NEAR(totalArea(o), 4 * std::numbers::pi, 1e-9);
  const sm::TopologyReport topo = sm::analyzeTopology(int(o.positions.size()), o.triangles);
  EXPECT_TRUE(topo.isSphere());
  EXPECT_EQ(o.positions.size(), a.x.size() + b.x.size() + std::size_t(o.crossings));
  // One vertex per proper crossing of an A edge with a B edge (counted here over all pairs), and
  // none where neither mesh has an edge.
  std::set<std::pair<int, int>> edgesA, edgesB;
  for (const auto& tri : a.t)
    for (int k = 0; k < 3; ++k) edgesA.insert(std::minmax(tri[k], tri[(k + 1) % 3]));
  for (const auto& tri : b.t)
    for (int k = 0; k < 3; ++k) edgesB.insert(std::minmax(tri[k], tri[(k + 1) % 3]));
  int crossings = 0;
  for (const auto& [a0, a1] : edgesA)
    for (const auto& [b0, b1] : edgesB) {
      const sm::Vec3 &p0 = a.x[a0], &p1 = a.x[a1], &q0 = b.x[b0], &q1 = b.x[b1];
      crossings += (p0 + p1).dot(q0 + q1) > 0 && sm::orientSphere(p0, p1, q0) * sm::orientSphere(p0, p1, q1) < 0 &&
                   sm::orientSphere(q0, q1, p0) * sm::orientSphere(q0, q1, p1) < 0;
    }
  EXPECT_EQ(o.crossings, crossings);
  EXPECT_GT(o.crossings, int(b.t.size()));
  int countA = 0, countB = 0;
  for (std::size_t v = 0; v < o.positions.size(); ++v) {
    if (o.vertexA[v] >= 0) {
      ++countA;
      EXPECT_EQ(o.positions[v], a.x[o.vertexA[v]]);
    }
    if (o.vertexB[v] >= 0) {
      ++countB;
      EXPECT_EQ(o.positions[v], b.x[o.vertexB[v]]);
    }
  }
  EXPECT_EQ(countA, int(a.x.size()));
  EXPECT_EQ(countB, int(b.x.size()));
  for (std::size_t f = 0; f < o.triangles.size(); ++f) {
    const auto& [p, q, r] = o.triangles[f];
    const sm::Vec3 centre = (o.positions[p] + o.positions[q] + o.positions[r]).normalized();
    ASSERT_GE(o.triangleB[f], 0);
    const auto& ta = a.t[o.triangleA[f]];
    const auto& tb = b.t[o.triangleB[f]];
    EXPECT_TRUE(inside(centre, a.x[ta[0]], a.x[ta[1]], a.x[ta[2]])) << f;
    EXPECT_TRUE(inside(centre, b.x[tb[0]], b.x[tb[1]], b.x[tb[2]])) << f;
  }
}

// Only part of B is put in, and B shares A's vertices on a loop (the equator of two spheres cut
// alike there): nothing is cut along the shared loop, the uncovered half keeps A's triangles
// whole, and B's triangles cover exactly A's northern half.
TEST(SphereOverlay, SharedLoopVerticesAreNotCutAndOnlyTheInsertedRegionIsCovered) {
  const TestSphere a = octaSphere(2);
  TestSphere b = octaSphere(2);
  // B: the same mesh with its strictly northern vertices turned about z (the equator stays).
  const sm::Mat3 turn(Eigen::AngleAxisd(0.2, sm::Vec3::UnitZ()));
  std::vector<int> shared(b.x.size(), -1);
  for (std::size_t v = 0; v < b.x.size(); ++v) {
    if (std::abs(b.x[v].z()) < 1e-12) shared[v] = int(v);
    else if (b.x[v].z() > 0 && b.x[v].z() < 0.99) b.x[v] = turn * b.x[v];
  }
  std::vector<uint8_t> north(b.t.size());
  for (std::size_t f = 0; f < b.t.size(); ++f)
    north[f] = (b.x[b.t[f][0]] + b.x[b.t[f][1]] + b.x[b.t[f][2]]).z() > 0;
  const sm::SphereOverlay o = sm::overlaySpheres(a.view(), b.view(), north, shared);
  EXPECT_GT(o.crossings, 0);
  EXPECT_NEAR(totalArea(o), 4 * std::numbers::pi, 1e-9);
  EXPECT_TRUE(sm::analyzeTopology(int(o.positions.size()), o.triangles).isSphere());
  double coveredArea = 0;
  int southern = 0;
  for (std::size_t f = 0; f < o.triangles.size(); ++f) {
    const auto& [p, q, r] = o.triangles[f];
    const bool aNorth = (a.x[a.t[o.triangleA[f]][0]] + a.x[a.t[o.triangleA[f]][1]] + a.x[a.t[o.triangleA[f]][2]]).z() > 0;
    EXPECT_EQ(o.triangleB[f] >= 0, aNorth) << f;
    if (o.triangleB[f] >= 0) coveredArea += sm::sphericalArea(o.positions[p], o.positions[q], o.positions[r]);
    southern += !aNorth;
  }
  EXPECT_NEAR(coveredArea, 2 * std::numbers::pi, 1e-9);
  int southernA = 0;
  for (const auto& tri : a.t) southernA += (a.x[tri[0]] + a.x[tri[1]] + a.x[tri[2]]).z() < 0;
  EXPECT_EQ(southern, southernA);  // the south is not refined
  // The equator's vertices are A's and B's at once; no crossing lies on it.
  for (std::size_t v = 0; v < o.positions.size(); ++v)
    if (std::abs(o.positions[v].z()) < 1e-12) {
      EXPECT_GE(o.vertexA[v], 0);
      EXPECT_GE(o.vertexB[v], 0);
    }
}

// Two B edges leave P 5e-5 rad apart and cross A's edge 1e-5 rad from P, where they are less
// than the snap apart: the second trace goes through the first's crossing, and the needle between
// them is empty along their shared edge. Its region is found from an edge that only it has (the
// flood used to start from the shared first edge, in its neighbour's region, and threw "overlap").
TEST(SphereOverlay, ANeedleWhoseEdgesShareTheirFirstCrossingKeepsItsRegion) {
  const TestSphere a = octaSphere(0);
  const sm::Vec3 P = sm::Vec3(1, 1, 1.4e-5).normalized(), Q = sm::Vec3(1, 1, -1).normalized();
  const sm::Vec3 n = P.cross(Q).normalized();
  const sm::Vec3 R = (Q + 5e-5 * n).normalized(), S = (Q + 0.3 * n).normalized();
  const TestSphere b{{P, Q, R, S}, {{0, 1, 2}, {0, 2, 3}}};
  ASSERT_GT(sm::orientSphere(P, Q, R), 0);
  const sm::SphereOverlay o = sm::overlaySpheres(a.view(), b.view(), std::vector<uint8_t>{1, 1}, {});
  EXPECT_EQ(o.crossings, 2);  // one of the three crossings is shared
  double area[2] = {0, 0};
  for (std::size_t f = 0; f < o.triangles.size(); ++f) {
    const auto& [i, j, k] = o.triangles[f];
    if (o.triangleB[f] >= 0) area[o.triangleB[f]] += sm::sphericalArea(o.positions[i], o.positions[j], o.positions[k]);
  }
  EXPECT_NEAR(area[0], sm::sphericalArea(P, Q, R), 1e-9);
  EXPECT_NEAR(area[1], sm::sphericalArea(P, R, S), 1e-9);
  EXPECT_NEAR(totalArea(o), 4 * std::numbers::pi, 1e-9);
}

// Fans of B edges that leave one vertex P at angles 1e-6 to 1e-2 rad apart, with one of A's
// edges passing 1e-10 to 1e-5 rad from P: their crossings lie within a few snaps of one another,
// and each trace must still keep its place in the fan, and every B triangle's region its area.
// The relaxed spheres of quadruped↔hexapod had such a fan (three B edges about 1e-3 rad apart,
// crossing an A edge 1.4e-7 rad from their common vertex) and threw "found nothing ahead". The
// overlay before this test failed on 284 of these 200 000 fans: traces that found no sector or
// crossed another, regions that overlapped, and regions pinched in two at a crossing that two
// traces went through, of which the flood filled one piece.
TEST(SphereOverlay, FansOfNearlyParallelEdgesBesideAnAEdgeKeepTheirPlaces) {
  const TestSphere a = octaSphere(0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  int failed = 0;
  double worst = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const double r = std::pow(10.0, -10 + 5 * U(rng));  // P's distance from the equator, A's edge
    const double longitude = 0.3 + 0.9 * U(rng);
    const double tilt = (U(rng) - 0.5) * 2.4;  // the fan's first direction from due south
    const sm::Vec3 P = sm::Vec3(std::cos(longitude), std::sin(longitude), r).normalized();
    const sm::Vec3 south(0, 0, -1), east(-std::sin(longitude), std::cos(longitude), 0);
    const int k = 3 + int(U(rng) * 4);
    TestSphere b{{P}, {}};
    double angle = tilt;
    for (int i = 0; i < k; ++i, angle += std::pow(10.0, -6 + 4 * U(rng))) {
      sm::Vec3 d = std::cos(angle) * south + std::sin(angle) * east;
      d = (d - d.dot(P) * P).normalized();
      b.x.push_back((std::cos(0.7) * P + std::sin(0.7) * d).normalized());
    }
    for (int i = 1; i + 1 < k; ++i)
      b.t.push_back(sm::orientSphere(b.x[0], b.x[i], b.x[i + 1]) > 0 ? std::array{0, i, i + 1} : std::array{0, i + 1, i});
    std::shuffle(b.t.begin(), b.t.end(), rng);  // the order the edges are traced in
    try {
      const sm::SphereOverlay o = sm::overlaySpheres(a.view(), b.view(), std::vector<uint8_t>(b.t.size(), 1), {});
      std::vector<double> area(b.t.size());
      for (std::size_t f = 0; f < o.triangles.size(); ++f)
        if (o.triangleB[f] >= 0) {
          const auto& [i, j, l] = o.triangles[f];
          area[o.triangleB[f]] += sm::sphericalArea(o.positions[i], o.positions[j], o.positions[l]);
        }
      for (std::size_t t = 0; t < b.t.size(); ++t)
        worst = std::max(worst, std::abs(area[t] - sm::sphericalArea(b.x[b.t[t][0]], b.x[b.t[t][1]], b.x[b.t[t][2]])));
    } catch (const sm::InvariantError& e) {
      if (++failed <= 3) ADD_FAILURE() << "fan " << trial << " (P " << r << " from A's edge): " << e.what();
    }
  }
  EXPECT_EQ(failed, 0);
  // B's side bends by at most the snap (1e-9 rad) along edges 0.7 rad long.
  EXPECT_LT(worst, 2e-9);
}

TEST(SphereOverlay, CentralProjectionBarycentricsOfPointsOnTheSphere) {
  const sm::Vec3 p(1, 0, 0), q(0, 1, 0), r(0, 0, 1);
  EXPECT_NEAR((sm::sphereBarycentric(sm::Vec3(1, 1, 1).normalized(), p, q, r) - sm::Vec3(1, 1, 1) / 3).norm(), 0, 1e-15);
  // On the edge p–q the weight of r is 0; the flat point (p + 3q)/4 projects to x.
  const sm::Vec3 x = (p + 3 * q).normalized();
  EXPECT_NEAR((sm::sphereBarycentric(x, p, q, r) - sm::Vec3(0.25, 0.75, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((sm::sphereBarycentric(p, p, q, r) - sm::Vec3(1, 0, 0)).norm(), 0, 1e-15);
}

// The default pair of the page (the built-in biped and quadruped by their roots and heads): the
// common mesh of its alignment keeps item 2's invariants, and it holds every vertex of both.
TEST(CommonMesh, BuiltinBipedAndQuadrupedByRootsAndHeadsIsOneClosedMeshExactAtBothEnds) {
  const smtest::PreparedPair r =
      smtest::prepareBuiltinPair("biped", "quadruped", R"({"pairs": [["Hips", "Hips"], ["Head", "Head"]]})");
  const sm::SphereParameterization &pa = r.pa, &pb = r.pb;
  const sm::Alignment al = sm::alignCharacters(pa, pb, r.major, sm::placementOfB(r.major, r.a.skeleton, r.b.skeleton));
  std::vector<std::string> stages;
  const sm::CommonMesh cm = sm::buildCommonMesh(al, pa, pb, {}, [&](std::string_view stage, double) {
    if (stages.empty() || stages.back() != stage) stages.emplace_back(stage);
  });
  EXPECT_EQ(stages, std::vector<std::string>{"remesh"});
  smtest::expectCommonMeshInvariants(cm, r.a, pa, r.b, pb);
  EXPECT_GE(cm.positionA.size(), pa.mesh.positions.size());
  EXPECT_GE(cm.positionA.size(), pb.mesh.positions.size());
  EXPECT_GT(cm.crossings, 0);
  for (int p = 0; p < 2; ++p) EXPECT_GT(std::count(cm.trianglePair.begin(), cm.trianglePair.end(), p), 0);
  // Item 2's optional simplification: both sides within 0.2 % of their diagonals, still one
  // closed genus-0 piece (measured: 157 k → 45 k triangles).
  sm::CommonMesh simple = cm;
  std::vector<double> shares;
  const sm::SimplifyStats st =
      sm::simplifyCommonMesh(simple, pa, pb, al.placement, {}, [&](double f) { shares.push_back(f); });
  ASSERT_GE(shares.size(), 2u);  // the collapses, then the slides' sweeps
  EXPECT_EQ(shares.front(), 0.5);
  EXPECT_TRUE(std::is_sorted(shares.begin(), shares.end()));
  EXPECT_LE(shares.back(), 1);
  EXPECT_EQ(st.trianglesBefore, int(cm.triangles.size()));
  EXPECT_EQ(st.trianglesAfter, int(simple.triangles.size()));
  EXPECT_LT(st.trianglesAfter, st.trianglesBefore / 2);
  EXPECT_GT(st.seamVertices, 0);
  EXPECT_TRUE(sm::commonMeshTopology(simple).isSphere());
  for (const auto& [side, mesh] : {std::pair{&simple.positionA, &r.a.mesh}, std::pair{&simple.positionB, &r.b.mesh}})
    EXPECT_LE(sm::hausdorffDistance(*side, simple.triangles, mesh->positions, mesh->triangles),
              0.002 * sm::boundingBoxDiagonal(mesh->positions));
  // No collapse adds a triangle that folds in the morph, and the repair and the slides take some
  // away: fewer fold than when the folds are not looked at (measured: 785 against 2 778; 58
  // repair collapses, then in 3 rounds slides, flips and removals 2 629 → 785).
  auto folding = [&](const sm::CommonMesh& m) { return foldingTriangles(m, al.placement); };
  sm::CommonMesh blind = cm;
  sm::SimplifyOptions noFolds;
  noFolds.keepMorphUnfolded = false;
  const sm::SimplifyStats blindStats = sm::simplifyCommonMesh(blind, pa, pb, al.placement, noFolds);
  EXPECT_EQ(blindStats.foldsRepaired, 0);
  EXPECT_EQ(blindStats.slid.slides + blindStats.slid.flips, 0);
  const int foldsSeen = folding(simple), foldsBlind = folding(blind);
  std::printf("default pair simplified: %d triangles fold in the morph (%d repairs, then %d → %d by %d slides and %d "
              "flips in %d rounds), %d when blind to them\n",
              foldsSeen, st.foldsRepaired, st.slid.foldsBefore, st.slid.foldsAfter, st.slid.slides, st.slid.flips, st.rounds,
              foldsBlind);
  EXPECT_GT(st.foldsRepaired, 0);
  // The slides along the surfaces (fold_slide.h) take folds away that no collapse or flip did,
  // and the rounds after the first take away more: each but the last at least minRoundGain of them.
  // The pass of collapses after the last slides adds no fold (its repairs may take some away).
  EXPECT_EQ(st.foldsAfter, foldsSeen);
  EXPECT_LE(foldsSeen, st.slid.foldsAfter);
  EXPECT_LT(st.slid.foldsAfter, st.slid.foldsBefore);
  EXPECT_GT(st.finalCollapses, 0);
  ASSERT_EQ(int(st.roundFolds.size()), st.rounds);
  ASSERT_GE(st.rounds, 2);
  EXPECT_EQ(st.roundFolds.back(), st.slid.foldsAfter);
  for (int r = 1; r + 1 < st.rounds; ++r)
    EXPECT_GE(st.roundFolds[r - 1] - st.roundFolds[r], sm::SimplifyOptions{}.minRoundGain * st.roundFolds[r - 1]);
  EXPECT_LT(st.roundFolds.back(), st.roundFolds.front());
  EXPECT_LT(foldsSeen, 0.95 * foldsBlind);
  EXPECT_LT(foldsSeen, folding(cm));
  // The removals (fold_slide.h) take away folds that no slide or flip did: fewer fold than with
  // slides and flips alone (measured, before the removals on seams: 837 against 1 080, by 375 removals).
  // The common mesh simplified with the removals cut down by `without`.
  auto simplifiedWithout = [&](bool sm::SimplifyOptions::*without) {
    std::pair<sm::CommonMesh, sm::SimplifyStats> out{cm, {}};
    sm::SimplifyOptions options;
    options.*without = false;
    out.second = sm::simplifyCommonMesh(out.first, pa, pb, al.placement, options);
    return out;
  };
  const auto [noRemovals, aloneStats] = simplifiedWithout(&sm::SimplifyOptions::slideRemovals);
  EXPECT_EQ(aloneStats.slid.removals, 0);
  EXPECT_GT(st.slid.removals, 0);
  std::printf("default pair simplified: %d removals; %d fold without them\n", st.slid.removals, folding(noRemovals));
  EXPECT_LT(foldsSeen, folding(noRemovals));
  EXPECT_TRUE(sm::commonMeshTopology(noRemovals).isSphere());
  // Most corners of the folding triangles lie on the built-ins' UV seams: removals of vertices on
  // a straight seam take away more (measured: 785 against 837 without them, by 478 removals, 95 of
  // them on seams).
  const auto [offSeams, offSeamStats] = simplifiedWithout(&sm::SimplifyOptions::slideSeamRemovals);
  EXPECT_EQ(offSeamStats.slid.seamRemovals, 0);
  EXPECT_GT(offSeamStats.slid.removals, 0);
  EXPECT_GT(st.slid.seamRemovals, 0);
  std::printf("default pair simplified: %d removals on seams; %d fold without them\n", st.slid.seamRemovals, folding(offSeams));
  EXPECT_LT(foldsSeen, folding(offSeams));
  // The seams stay where they were: every triangle's corners lie, on each side, in one cell of
  // the built-ins' UV atlas (planar_uv_atlas.h), as each triangle of the overlay does.
  auto mixingCells = [&](const sm::CommonMesh& m) {
    int mixed = 0;
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      for (const auto& [corners, mesh] : {std::pair{&m.cornerA, &pa.mesh}, std::pair{&m.cornerB, &pb.mesh}}) {
        sm::builtin::AtlasCell cell[3];
        for (int k = 0; k < 3; ++k) {
          const sm::Vec2f uv = sm::cornerUVAt(*mesh, (*corners)[3 * t + k]);
          double s, tt;  // (a corner at the character's extreme may round into the gutter: its cell is still found)
          sm::builtin::atlasCellAt(uv.x(), uv.y(), cell[k], s, tt);
        }
        mixed += cell[0] != cell[1] || cell[0] != cell[2];
      }
    return mixed;
  };
  EXPECT_EQ(mixingCells(cm), 0);
  EXPECT_EQ(mixingCells(simple), 0);
  EXPECT_LT(folding(offSeams), folding(noRemovals));
  EXPECT_TRUE(sm::commonMeshTopology(offSeams).isSphere());
}

// The exactness check's distance: hand values of the closest point in each region of a triangle,
// and the Hausdorff distance of a square to the same square lifted by 0.25 (0.25 each way) and to
// itself cut differently (0).
TEST(SurfaceDistance, ClosestPointsAndHausdorffDistanceWithHandValues) {
  const sm::Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_NEAR((sm::closestPointOnTriangle(sm::Vec3(0.2, 0.3, 5), a, b, c) - sm::Vec3(0.2, 0.3, 0)).norm(), 0, 1e-15);  // face
  EXPECT_EQ(sm::closestPointOnTriangle(sm::Vec3(-1, -1, 0), a, b, c), a);                        // vertex
  EXPECT_EQ(sm::closestPointOnTriangle(sm::Vec3(0.5, -2, 1), a, b, c), sm::Vec3(0.5, 0, 0));     // edge a–b
  EXPECT_NEAR((sm::closestPointOnTriangle(sm::Vec3(1, 1, 0), a, b, c) - sm::Vec3(0.5, 0.5, 0)).norm(), 0, 1e-15);  // edge b–c
  const std::vector<sm::Vec3> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<std::array<int, 3>> cut1 = {{0, 1, 2}, {0, 2, 3}}, cut2 = {{0, 1, 3}, {1, 2, 3}};
  std::vector<sm::Vec3> lifted = square;
  for (sm::Vec3& p : lifted) p.z() = 0.25;
  EXPECT_NEAR(sm::hausdorffDistance(square, cut1, lifted, cut1), 0.25, 1e-15);
  EXPECT_NEAR(sm::hausdorffDistance(square, cut1, square, cut2), 0.0, 1e-15);
  const sm::SurfaceDistance d(square, cut1);
  EXPECT_NEAR(d.distance(sm::Vec3(3, 0.5, 0)), 2.0, 1e-15);  // far outside the grid
  EXPECT_NEAR(d.distance(sm::Vec3(0.5, 0.5, -1)), 1.0, 1e-15);
}

// Placement (item 3): a known similarity is recovered from five joints; two joints (a line) give
// the shortest turn of B's line onto A's, with the scale and the midpoint matched.
TEST(Placement, FitsAKnownSimilarityAndTurnsALineTheShortestWay) {
  const sm::Mat3 r(Eigen::AngleAxisd(0.7, sm::Vec3(1, -2, 0.5).normalized()));
  const sm::Vec3 t(0.3, -1, 2);
  const std::vector<sm::Vec3> from = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}, {1, 1, 1}};
  std::vector<sm::Vec3> to;
  for (const sm::Vec3& p : from) to.push_back(1.5 * (r * p) + t);
  const sm::Similarity s = sm::fitSimilarity(from, to);
  EXPECT_NEAR((s.rotation - r).norm(), 0, 1e-12);
  EXPECT_NEAR(s.scale, 1.5, 1e-12);
  EXPECT_NEAR((s.translation - t).norm(), 0, 1e-12);
  // A horizontal spine onto a vertical one, twice as long: a quarter turn about x.
  const std::vector<sm::Vec3> spineB = {{0, 0, 0}, {0, 0, 1}}, spineA = {{5, 0, 0}, {5, 2, 0}};
  const sm::Similarity line = sm::fitSimilarity(spineB, spineA);
  EXPECT_NEAR(line.scale, 2, 1e-12);
  EXPECT_NEAR((line.apply(spineB[0]) - spineA[0]).norm(), 0, 1e-12);
  EXPECT_NEAR((line.apply(spineB[1]) - spineA[1]).norm(), 0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(line.rotation).angle(), std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR((line.rotation * sm::Vec3::UnitX() - sm::Vec3::UnitX()).norm(), 0, 1e-12);  // the axis of the turn
  // One joint: a translation.
  const sm::Similarity one = sm::fitSimilarity(std::vector<sm::Vec3>{{1, 1, 1}}, std::vector<sm::Vec3>{{0, 0, 3}});
  EXPECT_TRUE(one.rotation.isIdentity());
  EXPECT_EQ(one.translation, sm::Vec3(-1, -1, 2));
}

// Eq. 7.3 on hand values: 0 for a triangle moved rigidly, 1 − ¼ for one scaled by 2 (τ = 4, shape
// 1), 1 − √(2/(2 + s²)) for a unit right triangle sheared by s (τ = 1); and the blended figures of
// a morph between a mesh and itself, and of a triangle that turns over on the way.
TEST(MorphMetrics, SizeShapeOfEquation73AndTheBlendedFigures) {
  const sm::Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  const sm::Mat3 r(Eigen::AngleAxisd(1.1, sm::Vec3(0.3, 1, 0.2).normalized()));
  const sm::Vec3 t(2, 3, 4);
  EXPECT_NEAR(sm::sizeShapeDistortion(a, b, c, r * a + t, r * b + t, r * c + t), 0, 1e-12);
  EXPECT_NEAR(sm::sizeShapeDistortion(a, b, c, 2 * a, 2 * b, 2 * c), 0.75, 1e-12);
  const double s = 0.5;
  EXPECT_NEAR(sm::sizeShapeDistortion(a, b, c, a, b, c + sm::Vec3(s, 0, 0)), 1 - std::sqrt(2 / (2 + s * s)), 1e-12);
  EXPECT_EQ(sm::sizeShapeDistortion(a, b, c, a, b, a), 1.0);  // degenerate
  const TestSphere mesh = octaSphere(1);
  const sm::MorphFigures same = sm::measureMorph(mesh.x, mesh.x, mesh.t);
  EXPECT_EQ(same.u.size(), 11u);
  EXPECT_EQ(same.measuredTriangles, int(mesh.t.size()));
  EXPECT_NEAR(same.sizeShapeMeanU05, 0, 1e-12);
  EXPECT_EQ(same.invertedMorphedMax, 0);
  // A triangle turned half a turn in its plane, a little off: counter-clockwise at both ends,
  // clockwise half way (its corner a passes the moving edge b–c).
  const std::vector<sm::Vec3> endA = {{0, 1, 0}, {-1, 0, 0}, {1, 0, 0}}, endB = {{0.2, -1, 0}, {1, -0.1, 0}, {-1, 0, 0}};
  const std::vector<std::array<int, 3>> one = {{0, 1, 2}};
  const sm::MorphFigures turn = sm::measureMorph(endA, endB, one);
  EXPECT_EQ(turn.inverted[5], 1);
  EXPECT_EQ(turn.inverted.front(), 0);
  EXPECT_EQ(turn.inverted.back(), 0);
  EXPECT_EQ(turn.invertedMorphedMax, 1);
  EXPECT_GT(turn.sizeShapeMax, 0.5);
  // Per triangle: where it folds, and its ε at ½ (the mean of one triangle).
  EXPECT_EQ(turn.invertedAtSomeU, std::vector<uint8_t>{1});
  ASSERT_EQ(turn.sizeShapeU05.size(), 1u);
  EXPECT_EQ(turn.sizeShapeU05[0], turn.sizeShapeMeanU05);
  EXPECT_EQ(same.invertedAtSomeU, std::vector<uint8_t>(mesh.t.size(), 0));
  // Turned in its plane, its ends face the same way.
  EXPECT_EQ(turn.invertedAnyU, 1);
  EXPECT_EQ(turn.invertedAnyUOpposite, 0);
  // Half a turn about x, and shrunk to 0.3: its ends face away from each other. M(u) = u·I +
  // 0.3(1 − u)·diag(1, −1, −1) gives it the normal (u + 0.3(1 − u))(u − 0.3(1 − u))·z against the
  // blend (2u − 1)·z: turned for u in (0.23, ½), at 0.3 and 0.4. The same half turn unshrunk is a
  // rigid turn, (2u − 1)² ≥ 0: never turned.
  const sm::Mat3 half = sm::Vec3(1, -1, -1).asDiagonal();
  std::vector<sm::Vec3> flipped, shrunk;
  for (const sm::Vec3& x : endA) flipped.push_back(half * x), shrunk.push_back(0.3 * (half * x));
  const sm::MorphFigures away = sm::measureMorph(endA, shrunk, one);
  EXPECT_EQ(away.inverted, (std::vector<int>{0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(away.invertedAnyU, 1);
  EXPECT_EQ(away.invertedAnyUOpposite, 1);
  const sm::MorphFigures rigid = sm::measureMorph(endA, flipped, one);
  EXPECT_EQ(rigid.invertedMorphedMax, 0);
  EXPECT_EQ(rigid.invertedAnyU, 0);
  // A whole closed surface half-turned and shrunk so: its triangles facing sideways are counted
  // turned against the blend of their ends, but at every measured u the surface is the sphere's
  // image by u·I + 0.3(1 − u)·diag(1, −1, −1), whose determinant is ≥ 0: nothing is turned
  // against the surface about it. With one vertex pushed through the middle on B's side, its
  // triangles face inwards there: turned against the surface about them at u = 0, not at u = 1.
  std::vector<sm::Vec3> small;
  for (const sm::Vec3& x : mesh.x) small.push_back(0.3 * (half * x));
  const sm::MorphFigures whole = sm::measureMorph(mesh.x, small, mesh.t);
  EXPECT_GT(whole.invertedAnyU, 0);
  EXPECT_EQ(whole.invertedAnyUOpposite, whole.invertedAnyU);
  EXPECT_EQ(whole.folded, std::vector<int>(11, 0));
  EXPECT_EQ(whole.foldedMorphedMax, 0);
  EXPECT_EQ(same.foldedMorphedMax, 0);
  std::vector<sm::Vec3> dented = mesh.x;
  dented[4] = sm::Vec3(0, 0, -0.5);
  const sm::MorphFigures dent = sm::measureMorph(mesh.x, dented, mesh.t);
  EXPECT_GT(dent.folded.front(), 0);
  EXPECT_EQ(dent.folded.back(), 0);
  EXPECT_EQ(dent.foldedMorphedMax, *std::max_element(dent.folded.begin(), dent.folded.end()));
}

// The fold test of the repair: a triangle mapped by T = diag(−k·s, −s/k) in its plane (both ends
// counter-clockwise, det T = s² > 0) is clockwise exactly for u between (s/k)/(1 + s/k) and
// k·s/(1 + k·s): with k·s = 1.381 and s/k = 1.0833, for u in (0.520, 0.580), between two measured
// steps; the measure misses it, the cubic does not. A rigid turn never folds (its normal along the
// way is det M(u)·M(u)^−T n against the blend M(u) n), nor does a triangle against itself.
TEST(MorphMetrics, FoldsAnywhereInTheMorphNotOnlyAtTheMeasuredSteps) {
  const sm::Vec3 a0(0, 0, 0), a1(1, 0, 0), a2(0, 1, 0);
  const double ks = 1.381, sk = 1.0833;
  const sm::Vec3 b0(0, 0, 0), b1(-ks, 0, 0), b2(0, -sk, 0);
  for (double u : {0.53, 0.55, 0.57}) {  // clockwise there: (u − ks(1 − u))(u − sk(1 − u)) < 0
    EXPECT_LT((u - ks * (1 - u)) * (u - sk * (1 - u)), 0);
  }
  EXPECT_TRUE(sm::foldsInMorph(a0, a1, a2, b0, b1, b2));
  const sm::MorphFigures measured = sm::measureMorph(std::vector<sm::Vec3>{a0, a1, a2}, std::vector<sm::Vec3>{b0, b1, b2},
                                                     std::vector<std::array<int, 3>>{{0, 1, 2}});
  EXPECT_EQ(measured.invertedMorphedMax, 0);
  // Folding through both measured steps: T = diag(−2, −½), clockwise for u in (⅓, ⅔).
  EXPECT_TRUE(sm::foldsInMorph(a0, a1, a2, b0, sm::Vec3(-2, 0, 0), sm::Vec3(0, -0.5, 0)));
  const sm::Mat3 r(Eigen::AngleAxisd(2.9, sm::Vec3(0.2, 0.1, 1).normalized()));
  EXPECT_FALSE(sm::foldsInMorph(a0, a1, a2, r * a0, r * a1, r * a2));
  EXPECT_FALSE(sm::foldsInMorph(a0, a1, a2, a0, a1, a2));
  EXPECT_FALSE(sm::foldsInMorph(a0, a1, a2, b0, b1, b1));  // degenerate at one end: not measured
}

// The fold margin: for T = diag(−2, −½) both ends face +z with area ½, so the ratio is the
// morph's z-normal (3u − 2)(1.5u − 0.5) = 4.5u² − 4.5u + 1, least at u = ½: −⅛. A triangle against
// itself keeps 1 all the way; a rigid turn stays positive; the fold between two measured steps
// above is caught.
TEST(MorphMetrics, FoldMarginIsTheLeastNormalRatioAlongTheMorph) {
  const sm::Vec3 a0(0, 0, 0), a1(1, 0, 0), a2(0, 1, 0);
  EXPECT_NEAR(sm::morphFoldMargin(a0, a1, a2, a0, sm::Vec3(-2, 0, 0), sm::Vec3(0, -0.5, 0)), -0.125, 1e-9);
  EXPECT_NEAR(sm::morphFoldMargin(a0, a1, a2, a0, a1, a2), 1, 1e-12);
  const sm::Mat3 r(Eigen::AngleAxisd(2.9, sm::Vec3(0.2, 0.1, 1).normalized()));
  EXPECT_GT(sm::morphFoldMargin(a0, a1, a2, r * a0, r * a1, r * a2), 0);
  EXPECT_LT(sm::morphFoldMargin(a0, a1, a2, a0, sm::Vec3(-1.381, 0, 0), sm::Vec3(0, -1.0833, 0)), 0);
  EXPECT_EQ(sm::morphFoldMargin(a0, a1, a2, a0, a1, a1), 1);  // degenerate at one end: not measured
  // B = 2·A: the ratio is (2 − u)² / (4 − 3u), least at u = ⅔: 8/9 (found, not sampled).
  EXPECT_NEAR(sm::morphFoldMargin(a0, a1, a2, 2 * a0, 2 * a1, 2 * a2), 8.0 / 9.0, 1e-9);
}

// The margin found is the least ratio along the whole morph: on random pairs of triangles, never
// above the least over 20 000 steps of u, and below it by no more than the steps can miss
// (measured: 4e-9 at most).
TEST(MorphMetrics, FoldMarginIsTheLeastRatioOverDenseStepsOnRandomTriangles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-1, 1);
  auto point = [&] { return sm::Vec3(coordinate(rng), coordinate(rng), coordinate(rng)); };
  int folding = 0;
  for (int n = 0; n < 300; ++n) {
    const sm::Vec3 a[3] = {point(), point(), point()}, b[3] = {point(), point(), point()};
    const sm::Vec3 na = (a[1] - a[0]).cross(a[2] - a[0]), nb = (b[1] - b[0]).cross(b[2] - b[0]);
    double least = 1;
    for (int step = 1; step < 20000; ++step) {
      const double u = step / 20000.0;
      sm::Vec3 x[3];
      for (int k = 0; k < 3; ++k) x[k] = u * a[k] + (1 - u) * b[k];
      const sm::Vec3 blend = nb.normalized() + (na.normalized() - nb.normalized()) * u;
      least = std::min(least, (x[1] - x[0]).cross(x[2] - x[0]).dot(blend) / ((1 - u) * nb.norm() + u * na.norm()));
    }
    const double margin = sm::morphFoldMargin(a[0], a[1], a[2], b[0], b[1], b[2]);
    EXPECT_LE(margin, least + 1e-12) << n;
    EXPECT_GE(margin, least - 1e-7) << n;  // the steps miss the least by up to ratio''·step²/8
    folding += margin < 0;
  }
  EXPECT_GT(folding, 30);  // random pairs fold often: the roots below 0 are tested too
}

// With a floor, the margin is the same below it, and the floor where the ratio provably stays
// above: a triangle against itself (ratio 1 throughout) at once, B = 2·A (8/9) at or above it.
TEST(MorphMetrics, FoldMarginWithAFloorIsExactBelowIt) {
  const sm::Vec3 a0(0, 0, 0), a1(1, 0, 0), a2(0, 1, 0);
  EXPECT_NEAR(sm::morphFoldMargin(a0, a1, a2, a0, sm::Vec3(-2, 0, 0), sm::Vec3(0, -0.5, 0), 0.25), -0.125, 1e-9);
  EXPECT_EQ(sm::morphFoldMargin(a0, a1, a2, a0, a1, a2, 0.25), 0.25);
  EXPECT_GE(sm::morphFoldMargin(a0, a1, a2, 2 * a0, 2 * a1, 2 * a2, 0.25), 0.25);
  EXPECT_LT(sm::morphFoldMargin(a0, a1, a2, a0, sm::Vec3(-1.381, 0, 0), sm::Vec3(0, -1.0833, 0), 0.25), 0);
  EXPECT_EQ(sm::morphFoldMargin(a0, a1, a2, a0, a1, a1, 0.25), 1);  // degenerate at one end: not measured
}

namespace {

// A closed cube of side 1, each face cut into an n × n grid, as one side's parameterization mesh
// (one joint, no attributes), scaled by `scale`.
sm::SphereParameterization gridCube(int n, double scale) {
  sm::SphereParameterization p;
  std::map<std::array<long, 3>, int> index;
  auto vertex = [&](const sm::Vec3& x) {
    const std::array<long, 3> key = {std::lround(x.x() * 1e6), std::lround(x.y() * 1e6), std::lround(x.z() * 1e6)};
    const auto [it, added] = index.emplace(key, int(p.mesh.positions.size()));
    if (added) p.mesh.positions.push_back(scale * x);
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const sm::Vec3 normal = (side ? 1.0 : -1.0) * sm::Vec3::Unit(axis);
      const sm::Vec3 e1 = sm::Vec3::Unit((axis + 1) % 3), e2 = normal.cross(e1);
      const sm::Vec3 centre = sm::Vec3::Constant(0.5) + 0.5 * normal;
      auto at = [&](int i, int j) { return vertex(centre + (double(i) / n - 0.5) * e1 + (double(j) / n - 0.5) * e2); };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          p.mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
          p.mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
  p.mesh.triangleMaterial.assign(p.mesh.triangles.size(), 0);
  for (std::size_t v = 0; v < p.mesh.positions.size(); ++v) {
    p.skin.joints.push_back(0);
    p.skin.weights.push_back(1);
    p.skin.offsets.push_back(int(v) + 1);
  }
  return p;
}

// The common mesh of two sides with the same triangles: every corner at its own triangle's corner.
sm::CommonMesh identityCommonMesh(const sm::SphereParameterization& pa, const sm::SphereParameterization& pb) {
  sm::CommonMesh cm;
  cm.positionA = pa.mesh.positions;
  cm.positionB = pb.mesh.positions;
  cm.triangles = pa.mesh.triangles;
  for (std::size_t t = 0; t < cm.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      cm.cornerA.push_back({int(t), sm::Vec3::Unit(k)});
      cm.cornerB.push_back({int(t), sm::Vec3::Unit(k)});
    }
  cm.trianglePair.assign(cm.triangles.size(), 0);
  return cm;
}

// Every vertex of `cm` is, on each side, the point of its corners' SurfacePoints (within 1e-12),
// and each side is exactly its character's surface (Hausdorff within 1e-12).
void expectBothSidesExact(const sm::CommonMesh& cm, const sm::SphereParameterization& pa, const sm::SphereParameterization& pb) {
  for (int side = 0; side < 2; ++side) {
    const sm::Mesh& m = side == 0 ? pa.mesh : pb.mesh;
    const auto& corners = side == 0 ? cm.cornerA : cm.cornerB;
    const auto& x = side == 0 ? cm.positionA : cm.positionB;
    for (std::size_t c = 0; c < corners.size(); ++c) {
      const auto& t = m.triangles[corners[c].triangle];
      const sm::Vec3& w = corners[c].weights;
      EXPECT_LT((w[0] * m.positions[t[0]] + w[1] * m.positions[t[1]] + w[2] * m.positions[t[2]] - x[cm.triangles[c / 3][c % 3]]).norm(), 1e-12);
    }
    EXPECT_LT(sm::hausdorffDistance(x, cm.triangles, m.positions, m.triangles), 1e-12);
  }
}

}  // namespace

namespace {

// Three triangles about vertex 0 of a roof with its ridge along x (0 → 1): two on the slope y > 0
// (one plane), one on y < 0 (another), flat-shaded: each triangle's corners carry its plane's
// normal.
sm::SphereParameterization flatShadedRoof() {
  sm::SphereParameterization p;
  p.mesh.positions = {{0, 0, 1}, {1, 0, 1}, {1, 1, 0}, {0, 1, 0}, {0, -1, 0}};
  p.mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 0, 4}};
  p.mesh.triangleMaterial = {0, 0, 0};
  for (const auto& [i, j, k] : p.mesh.triangles) {
    const sm::Vec3& a = p.mesh.positions[i];
    const sm::Vec3f n = (p.mesh.positions[j] - a).cross(p.mesh.positions[k] - a).normalized().cast<float>();
    p.mesh.cornerNormals.insert(p.mesh.cornerNormals.end(), {n, n, n});
  }
  for (std::size_t v = 0; v < p.mesh.positions.size(); ++v) {
    p.skin.joints.push_back(0);
    p.skin.weights.push_back(1);
    p.skin.offsets.push_back(int(v) + 1);
  }
  return p;
}

}  // namespace

// Between two flat-shaded triangles a change of normal is a crease, not a seam: the corners at the
// ridge carry the same attributes (but for a material or a smooth normal), and a common triangle
// whose corners lie in flat-shaded triangles stays flat, with the normal two corners share.
TEST(CommonMesh, ACreaseBetweenFlatShadedTrianglesIsNoSeamAndTheirPiecesStayFlat) {
  sm::SphereParameterization roof = flatShadedRoof();
  const sm::Mesh& m = roof.mesh;
  for (int t = 0; t < 3; ++t) EXPECT_TRUE(sm::flatShaded(m, t));
  const sm::SurfacePoint slopeAt0{0, sm::Vec3::Unit(0)}, otherSlopeAt0{2, sm::Vec3::Unit(1)};
  ASSERT_LT(m.cornerNormals[0].dot(m.cornerNormals[6]), 0.9f);  // the roof's two planes
  EXPECT_TRUE(sm::sameCornerAttributes(m, slopeAt0, otherSlopeAt0));
  {
    sm::Mesh smooth = m;  // one corner's normal off its plane's: the triangle is smoothly shaded
    smooth.cornerNormals[7] = (smooth.cornerNormals[7] + sm::Vec3f(0.1f, 0, 0)).normalized();
    EXPECT_FALSE(sm::flatShaded(smooth, 2));
    EXPECT_FALSE(sm::sameCornerAttributes(smooth, slopeAt0, otherSlopeAt0));
    sm::Mesh painted = m;
    painted.triangleMaterial[2] = 1;
    EXPECT_FALSE(sm::sameCornerAttributes(painted, slopeAt0, otherSlopeAt0));
  }
  // One common triangle with two corners on the slope y > 0 and one on the other side of the
  // ridge (as a collapse across it leaves one), and one within the other slope.
  sm::CommonMesh cm;
  cm.positionA = cm.positionB = {{0, 0, 1}, {1, 1, 0}, {0, -1, 0}, {1, 0, 1}};
  cm.triangles = {{0, 2, 1}, {3, 0, 2}};
  cm.cornerA = {slopeAt0, {2, sm::Vec3::Unit(2)}, {0, sm::Vec3::Unit(2)}, {2, sm::Vec3::Unit(0)}, otherSlopeAt0, {2, sm::Vec3::Unit(2)}};
  cm.cornerB = cm.cornerA;
  cm.trianglePair = {0, 0};
  const sm::CommonSide side = sm::commonSide(cm, sm::Side::A, roof);
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(side.mesh.cornerNormals[c].isApprox(m.cornerNormals[0], 1e-6f)) << "corner " << c;
  for (int c = 3; c < 6; ++c) EXPECT_TRUE(side.mesh.cornerNormals[c].isApprox(m.cornerNormals[6], 1e-6f)) << "corner " << c;
  // On a smoothly shaded side every corner keeps its own normal.
  roof.mesh.cornerNormals[7] = (roof.mesh.cornerNormals[7] + sm::Vec3f(0.1f, 0, 0)).normalized();
  const sm::CommonSide smooth = sm::commonSide(cm, sm::Side::A, roof);
  EXPECT_TRUE(smooth.mesh.cornerNormals[1].isApprox(roof.mesh.cornerNormals[8], 1e-6f));
  EXPECT_TRUE(smooth.mesh.cornerNormals[0].isApprox(roof.mesh.cornerNormals[0], 1e-6f));
}

// Each option out of range (`cases`: its name, how to spoil it) is refused by validate() with an
// error naming it; the defaults are accepted.
template <class Options>
void expectRefusedByName(std::initializer_list<std::pair<const char*, void (*)(Options&)>> cases) {
  EXPECT_NO_THROW(Options{}.validate());
  for (const auto& [name, spoil] : cases) {
    Options options;
    spoil(options);
    try {
      options.validate();
      ADD_FAILURE() << name << " out of range was accepted";
    } catch (const sm::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

// Options out of range are refused with an error naming the option, before any work.
TEST(CommonSimplify, OptionsOutOfRangeNameTheOption) {
  expectRefusedByName<sm::SimplifyOptions>({
      {"maxError", [](sm::SimplifyOptions& o) { o.maxError = 0; }},
      {"maxNormalTurn", [](sm::SimplifyOptions& o) { o.maxNormalTurn = 4; }},
      {"repairSweeps", [](sm::SimplifyOptions& o) { o.repairSweeps = -1; }},
      {"slideSweeps", [](sm::SimplifyOptions& o) { o.slideSweeps = -1; }},
      {"slideMaxError", [](sm::SimplifyOptions& o) { o.slideMaxError = 2 * o.maxError; }},
      {"rounds", [](sm::SimplifyOptions& o) { o.rounds = 0; }},
      {"minRoundGain", [](sm::SimplifyOptions& o) { o.minRoundGain = 0; }},
  });
}

TEST(FoldSlide, OptionsOutOfRangeNameTheOption) {
  expectRefusedByName<sm::FoldSlideOptions>({
      {"maxError", [](sm::FoldSlideOptions& o) { o.maxError = 1; }},
      {"maxNormalTurn", [](sm::FoldSlideOptions& o) { o.maxNormalTurn = 0; }},
      {"margin", [](sm::FoldSlideOptions& o) { o.margin = 0; }},
      {"directions", [](sm::FoldSlideOptions& o) { o.directions = 0; }},
      {"sweeps", [](sm::FoldSlideOptions& o) { o.sweeps = -1; }},
      {"removalRing", [](sm::FoldSlideOptions& o) { o.removalRing = 2; }},
  });
}

// The simplification on a common mesh whose sides are two flat-faced cubes (B twice A's size):
// every vertex inside a face or on an edge goes, the corners stay, the mesh stays one closed
// genus-0 piece and both sides stay exactly the cubes.
TEST(CommonSimplify, FlatFacesCollapseToTheCornersAndBothSidesStayExact) {
  const sm::SphereParameterization pa = gridCube(6, 1), pb = gridCube(6, 2);
  sm::CommonMesh cm = identityCommonMesh(pa, pb);
  const sm::SimplifyStats st = sm::simplifyCommonMesh(cm, pa, pb, sm::Similarity{});
  EXPECT_EQ(st.trianglesBefore, 6 * 2 * 36);
  EXPECT_EQ(st.seamVertices, 0);
  EXPECT_LE(st.trianglesAfter, 24);  // about two per face
  EXPECT_GE(st.verticesAfter, 8);    // the corners cannot go
  EXPECT_TRUE(sm::commonMeshTopology(cm).isSphere());
  expectBothSidesExact(cm, pa, pb);
}

namespace {

// The cube with its face z = 1 cut into six materials by the lines x = ½, y = ½ and x = y through
// the face's centre (edges of the grid, n even): seams along them, through the centre.
int sectorOnTop(const sm::Vec3& x) {
  const sm::Vec3 c = x - sm::Vec3(0.5, 0.5, 1);
  return std::abs(c.z()) < 1e-12 ? 1 + (c.x() > 0) + 2 * (c.y() > 0) + 4 * (c.x() > c.y()) : 0;
}
sm::SphereParameterization gridCubeWithSectorsOnTop(int n) {
  sm::SphereParameterization p = gridCube(n, 1);
  for (std::size_t t = 0; t < p.mesh.triangles.size(); ++t) {
    const auto& [i, j, k] = p.mesh.triangles[t];
    p.mesh.triangleMaterial[t] = sectorOnTop((p.mesh.positions[i] + p.mesh.positions[j] + p.mesh.positions[k]) / 3);
  }
  return p;
}

// Where x lies on `m`: the first triangle that holds it (barycentric weights all >= 0, x in its
// plane), at x's weights there; triangle −1 if none.
sm::SurfacePoint surfacePointAt(const sm::Mesh& m, const sm::Vec3& x) {
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& [i, j, k] = m.triangles[t];
    const sm::Vec3 w = sm::planarBarycentric(x, m.positions[i], m.positions[j], m.positions[k]);
    const sm::Vec3 back = w[0] * m.positions[i] + w[1] * m.positions[j] + w[2] * m.positions[k];
    if (w.minCoeff() >= 0 && (back - x).norm() < 1e-12) return {static_cast<int>(t), w};
  }
  return {};
}

// The common mesh of a coarse side A over a fine side B whose grid refines it (the same cube, B's
// n a multiple of A's): B's triangles, each corner placed in the A triangle that holds it.
sm::CommonMesh coarseOverFineCommonMesh(const sm::SphereParameterization& pa, const sm::SphereParameterization& pb) {
  sm::CommonMesh cm;
  cm.positionA = cm.positionB = pb.mesh.positions;
  cm.triangles = pb.mesh.triangles;
  cm.trianglePair.assign(cm.triangles.size(), 0);
  for (std::size_t t = 0; t < cm.triangles.size(); ++t) {
    const auto& tri = cm.triangles[t];
    const sm::Vec3 centroid = (pb.mesh.positions[tri[0]] + pb.mesh.positions[tri[1]] + pb.mesh.positions[tri[2]]) / 3;
    const int holder = surfacePointAt(pa.mesh, centroid).triangle;
    EXPECT_GE(holder, 0);
    const auto& [i, j, k] = pa.mesh.triangles[holder];
    for (int c = 0; c < 3; ++c) {
      const sm::Vec3& x = pb.mesh.positions[tri[c]];
      cm.cornerA.push_back({holder, sm::planarBarycentric(x, pa.mesh.positions[i], pa.mesh.positions[j], pa.mesh.positions[k])});
      cm.cornerB.push_back({static_cast<int>(t), sm::Vec3::Unit(c)});
    }
  }
  return cm;
}

}  // namespace

// A's seams (the three lines, and the rim of the face against the material of the others) run along
// the edges of its coarse grid, which B's fine grid cuts into many common vertices. Those that lie
// inside one of A's edges go along the seam where it is straight, so the seams stay exactly as they
// were: no common triangle crosses one (its corners and its middle are of one material); what stays
// on the lines is the centre, where they meet, and their ends at the face's rim, which are
// vertices of A. Both sides stay exact.
TEST(CommonSimplify, SeamVerticesGoAlongStraightSeamsAndTheSeamsStay) {
  const sm::SphereParameterization pa = gridCubeWithSectorsOnTop(2), pb = gridCube(6, 1);
  sm::CommonMesh cm = coarseOverFineCommonMesh(pa, pb);
  const sm::SimplifyStats st = sm::simplifyCommonMesh(cm, pa, pb, sm::Similarity{});
  EXPECT_EQ(st.seamVertices, 19 + 24 - 6);  // B's grid vertices on the three lines and on the face's rim
  EXPECT_TRUE(sm::commonMeshTopology(cm).isSphere());
  for (std::size_t t = 0; t < cm.triangles.size(); ++t) {
    const auto& [i, j, k] = cm.triangles[t];
    const int material = sectorOnTop((cm.positionA[i] + cm.positionA[j] + cm.positionA[k]) / 3);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(pa.mesh.triangleMaterial[cm.cornerA[3 * t + c].triangle], material) << "triangle " << t;
  }
  int onSeams = 0;
  for (const sm::Vec3& x : cm.positionA) {
    const sm::Vec3 c = x - sm::Vec3(0.5, 0.5, 1);
    onSeams += std::abs(c.z()) < 1e-12 && (std::abs(c.x()) < 1e-12 || std::abs(c.y()) < 1e-12 || std::abs(c.x() - c.y()) < 1e-12);
  }
  EXPECT_EQ(onSeams, 1 + 6);  // the centre, the lines' ends
  expectBothSidesExact(cm, pa, pb);
}

namespace {

// Moves the vertex at `from` on the cube's face z = 1 (6 × 6 cells) on B's side of `cm` by `by`
// along that face, so that the triangles around it fold in the morph if that passes a neighbour
// (A's side is the cube as it is); returns that vertex.
int pushOnTopOfB(sm::CommonMesh& cm, const sm::SphereParameterization& pb, const sm::Vec3& from, const sm::Vec3& by) {
  const sm::Vec3 pushed = from + by;
  const auto v = static_cast<int>(std::find_if(cm.positionB.begin(), cm.positionB.end(),
                                               [&](const sm::Vec3& x) { return (x - from).norm() < 1e-9; }) -
                                  cm.positionB.begin());
  EXPECT_LT(v, int(cm.positionB.size()));
  const sm::SurfacePoint at = surfacePointAt(pb.mesh, pushed);  // on the face z = 1
  EXPECT_GE(at.triangle, 0);
  cm.positionB[v] = pushed;
  for (std::size_t c = 0; c < cm.cornerB.size(); ++c)
    if (cm.triangles[c / 3][c % 3] == v) cm.cornerB[c] = at;
  return v;
}

}  // namespace

// A vertex of B's side moved along a face of the cube, 1.4 grid cells past its neighbour, folds
// the triangles around it in the morph (A's side is the cube as it is). Slides along the face undo
// that: no fold is left, every vertex is still the point of its corners' SurfacePoints, B's side
// is still the cube (flat there: within 1e-12) and the connectivity is the same.
TEST(FoldSlide, AVertexPushedPastItsNeighbourOnAFaceSlidesBackAndUnfolds) {
  const sm::SphereParameterization pa = gridCube(6, 1), pb = gridCube(6, 1);
  sm::CommonMesh cm = identityCommonMesh(pa, pb);
  const int v = pushOnTopOfB(cm, pb, {0.5, 0.5, 1}, {1.4 / 6, 0.1 / 6, 0});
  const auto triangles = cm.triangles;
  const int before = foldingTriangles(cm);
  ASSERT_GT(before, 0);

  const sm::FoldSlideStats st = sm::slideFoldingVertices(cm, pa, pb, sm::Similarity{});
  EXPECT_EQ(st.foldsBefore, before);
  EXPECT_EQ(st.foldsAfter, 0);
  EXPECT_EQ(foldingTriangles(cm), 0);
  EXPECT_GT(st.slides, 0);
  // Only vertices of the folding triangles moved, and only along the face z = 1.
  for (std::size_t w = 0; w < cm.positionB.size(); ++w) {
    EXPECT_EQ(cm.positionA[w], pa.mesh.positions[w]);
    if (cm.positionB[w] != pb.mesh.positions[w] && w != std::size_t(v)) {
      EXPECT_NEAR(cm.positionB[w].z(), 1, 1e-12);
      EXPECT_LT((cm.positionB[w] - pb.mesh.positions[w]).norm(), 1.0 / 6);
    }
  }
  EXPECT_EQ(cm.triangles, triangles);
  expectBothSidesExact(cm, pa, pb);
}


// The same push where every vertex about it lies on seams of both sides, and it on A's: only its
// B point is free (its corners there all lie in the one triangle it was pushed into), so it must
// slide on B alone — and unfolds as before; nothing else moves on either side.
TEST(FoldSlide, AVertexOnASeamOfOneSideSlidesOnTheOther) {
  const sm::SphereParameterization pa = gridCubeWithSectorsOnTop(6), pb = gridCubeWithSectorsOnTop(6);
  sm::CommonMesh cm = identityCommonMesh(pa, pb);
  const int v = pushOnTopOfB(cm, pb, {0.5, 0.5, 1}, {1.4 / 6, 0.1 / 6, 0});
  const std::vector<uint8_t> seam = sm::commonSeamVertices(cm, pa.mesh, pb.mesh);
  ASSERT_EQ(seam[v], sm::kSeamOfA);
  const auto cornersA = cm.cornerA;
  ASSERT_GT(foldingTriangles(cm), 0);
  const sm::FoldSlideStats st = sm::slideFoldingVertices(cm, pa, pb, sm::Similarity{});
  EXPECT_EQ(st.foldsAfter, 0);
  EXPECT_EQ(foldingTriangles(cm), 0);
  EXPECT_GT(st.slides, 0);
  EXPECT_LT((cm.positionB[v] - pb.mesh.positions[v]).norm(), 1.0 / 6);  // back towards where it was
  EXPECT_NEAR(cm.positionB[v].z(), 1, 1e-12);
  EXPECT_EQ(cm.positionA, pa.mesh.positions);
  for (std::size_t c = 0; c < cornersA.size(); ++c) {
    EXPECT_EQ(cm.cornerA[c].triangle, cornersA[c].triangle);
    EXPECT_EQ(cm.cornerA[c].weights, cornersA[c].weights);
  }
  for (std::size_t w = 0; w < cm.positionB.size(); ++w)
    if (w != std::size_t(v)) EXPECT_EQ(cm.positionB[w], pb.mesh.positions[w]);
  for (const auto& t : cm.triangles)
    if (std::find(t.begin(), t.end(), v) != t.end())
      for (int w : t)
        if (w != v) EXPECT_EQ(seam[w], sm::kSeamOfA | sm::kSeamOfB);
}
