#include "remesh_checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>

#include "mesh/surface_distance.h"
#include "mesh/topology.h"
#include "mesh/weld.h"
#include "remesh/correspondence_relax.h"
#include "sphere/sphere_check.h"

namespace smtest {

// Item 2's checks on one common mesh: one closed genus-0 piece; both sides are their characters'
// surfaces (Hausdorff within 1e-5 of the diagonal); every corner's surface point is where its
// vertex is.
void expectCommonMeshInvariants(const sm::CommonMesh& cm, const sm::Character& a, const sm::SphereParameterization& pa,
                                const sm::Character& b, const sm::SphereParameterization& pb) {
  const sm::TopologyReport topo = sm::commonMeshTopology(cm);
  EXPECT_TRUE(topo.isSphere()) << "pieces " << topo.pieces << ", boundary edges " << topo.boundaryEdges
                               << ", non-manifold edges " << topo.nonManifoldEdges << ", genus " << topo.genus;
  EXPECT_EQ(topo.unusedVertices, 0);
  EXPECT_EQ(cm.inverted, 0);
  ASSERT_EQ(cm.cornerA.size(), 3 * cm.triangles.size());
  ASSERT_EQ(cm.cornerB.size(), 3 * cm.triangles.size());
  const double diagA = sm::boundingBoxDiagonal(a.mesh.positions), diagB = sm::boundingBoxDiagonal(b.mesh.positions);
  const double hausdorffA = sm::hausdorffDistance(cm.positionA, cm.triangles, a.mesh.positions, a.mesh.triangles);
  const double hausdorffB = sm::hausdorffDistance(cm.positionB, cm.triangles, b.mesh.positions, b.mesh.triangles);
  EXPECT_LE(hausdorffA, 1e-5 * diagA);
  EXPECT_LE(hausdorffB, 1e-5 * diagB);
  double worstA = 0, worstB = 0;
  for (std::size_t c = 0; c < cm.cornerA.size(); ++c) {
    const int v = cm.triangles[c / 3][c % 3];
    for (const auto& [corner, mesh, position, worst] :
         {std::tuple{&cm.cornerA[c], &pa.mesh, &cm.positionA[v], &worstA}, std::tuple{&cm.cornerB[c], &pb.mesh, &cm.positionB[v], &worstB}}) {
      const auto& t = mesh->triangles[corner->triangle];
      EXPECT_NEAR(corner->weights.sum(), 1.0, 1e-12);
      const sm::Vec3 at = corner->weights[0] * mesh->positions[t[0]] + corner->weights[1] * mesh->positions[t[1]] +
                          corner->weights[2] * mesh->positions[t[2]];
      *worst = std::max(*worst, (at - *position).norm());
    }
  }
  EXPECT_LE(worstA, 1e-9 * diagA);
  EXPECT_LE(worstB, 1e-9 * diagB);
  // Each side's attributes.
  for (const auto& [side, p, c] : {std::tuple{sm::Side::A, &pa, &a}, std::tuple{sm::Side::B, &pb, &b}}) {
    const sm::CommonSide s = sm::commonSide(cm, side, *p);
    ASSERT_EQ(s.mesh.triangles.size(), cm.triangles.size());
    EXPECT_EQ(s.mesh.hasNormals(), p->mesh.hasNormals());
    EXPECT_EQ(s.mesh.hasUVs(), p->mesh.hasUVs());
    int badMaterial = 0, badNormal = 0, badSkin = 0;
    for (int m : s.mesh.triangleMaterial) badMaterial += m < 0 || m >= int(c->materials.size());
    for (const sm::Vec3f& n : s.mesh.cornerNormals) badNormal += std::abs(n.norm() - 1) > 1e-5;
    ASSERT_EQ(s.skin.offsets.size(), s.mesh.positions.size() + 1);
    for (std::size_t v = 0; v < s.mesh.positions.size(); ++v) {
      float total = 0;
      bool valid = s.skin.influenceCount(int(v)) > 0;
      for (int i = s.skin.offsets[v]; i < s.skin.offsets[v + 1]; ++i) {
        total += s.skin.weights[i];
        valid = valid && s.skin.joints[i] >= 0 && s.skin.joints[i] < int(c->skeleton.joints.size());
      }
      badSkin += !valid || std::abs(total - 1) > 1e-5;
    }
    EXPECT_EQ(badMaterial, 0);
    EXPECT_EQ(badNormal, 0);
    EXPECT_EQ(badSkin, 0);
  }
}

// What the morph overlays: the alignment with its correspondence relaxed. The loops stay put bit
// for bit, every moved sphere stays bijective, and the common mesh keeps item 2's invariants
// (the relaxed spheres once met a case the overlay's trace did not handle, on quadruped↔hexapod).
void expectRelaxedCommonMeshInvariants(const sm::Alignment& al, const sm::Character& a,
                                       const sm::SphereParameterization& pa, const sm::Character& b,
                                       const sm::SphereParameterization& pb) {
  const sm::Alignment relaxed = sm::relaxAlignment(al);
  for (std::size_t p = 0; p < relaxed.pairs.size(); ++p) {
    SCOPED_TRACE("pair " + std::to_string(p));
    expectRelaxationKeptLoopsAndBijectivity(al.pairs[p], relaxed.pairs[p]);
  }
  expectCommonMeshInvariants(sm::buildCommonMesh(relaxed, pa, pb), a, pa, b, pb);
}

void expectRelaxationKeptLoopsAndBijectivity(const sm::AlignedPair& was, const sm::AlignedPair& now) {
  for (const auto side : {&sm::AlignedPair::a, &sm::AlignedPair::b}) {
    const sm::SegmentSphere& before = (was.*side).aligned;
    const sm::SegmentSphere& after = (now.*side).aligned;
    for (int v : before.parentLoop) EXPECT_EQ(after.sphere[v], before.sphere[v]);
    for (const auto& shield : before.shields)
      for (int v : shield.loop) EXPECT_EQ(after.sphere[v], before.sphere[v]);
    EXPECT_TRUE(sm::isBijective(after));
  }
}

}  // namespace smtest
