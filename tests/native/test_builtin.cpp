// The built-in characters: topology, sizes, skeletons, skin, walk clip, texture, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <functional>
#include <map>
#include <numeric>
#include <set>

#include "builtin/builtin.h"
#include "mesh/topology.h"

namespace sm {
namespace {

// Each built-in is generated once for the whole test binary.
const Character& cached(const std::string& id) {
  static std::map<std::string, Character> cache;
  auto it = cache.find(id);
  if (it != cache.end()) return it->second;
  for (const BuiltinInfo& b : builtinCharacters())
    if (b.id == id) return cache.emplace(id, b.make()).first->second;
  throw std::runtime_error("no built-in " + id);
}

class BuiltinEach : public ::testing::TestWithParam<std::string> {};

TEST(Builtin, ListHasThreeInPageOrder) {
  const auto& list = builtinCharacters();
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].id, "biped");
  EXPECT_EQ(list[1].id, "quadruped");
  EXPECT_EQ(list[2].id, "hexapod");
  for (const auto& b : list) EXPECT_FALSE(b.title.empty());
}

TEST_P(BuiltinEach, IsOneClosedGenusZeroSurface) {
  const Character& c = cached(GetParam());
  EXPECT_EQ(c.name, GetParam());
  const TopologyReport t = analyzeTopology(c.mesh.vertexCount(), c.mesh.triangles);
  EXPECT_TRUE(t.isSphere()) << "pieces " << t.pieces << " genus " << t.genus << " boundary "
                            << t.boundaryEdges << " nonmanifold " << t.nonManifoldEdges;
  EXPECT_EQ(t.unusedVertices, 0);
  EXPECT_GE(c.mesh.triangleCount(), 2000);
  EXPECT_LE(c.mesh.triangleCount(), 10000);
}

TEST_P(BuiltinEach, TrianglesFaceOutwardAndAreNotDegenerate) {
  const Character& c = cached(GetParam());
  const auto& P = c.mesh.positions;
  double volume = 0, minAngle = std::numbers::pi;
  int thin = 0;
  for (const auto& t : c.mesh.triangles) {
    volume += P[t[0]].dot(P[t[1]].cross(P[t[2]])) / 6;
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = P[t[(k + 1) % 3]] - P[t[k]], b = P[t[(k + 2) % 3]] - P[t[k]];
      const double ang = std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
      minAngle = std::min(minAngle, ang);
      if (ang < 10 * std::numbers::pi / 180) ++thin;
    }
  }
  EXPECT_GT(volume, 0.0) << "inward-facing triangles";
  EXPECT_GT(minAngle, 1e-3);
  EXPECT_LT(thin, c.mesh.triangleCount() / 100) << "too many angles under 10 degrees";
}

TEST_P(BuiltinEach, SizeAndGround) {
  const Character& c = cached(GetParam());
  Vec3 lo = c.mesh.positions[0], hi = lo;
  for (const Vec3& p : c.mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_NEAR(lo.y(), 0.0, 1e-9);
  const Vec3 size = hi - lo;
  if (GetParam() == "biped") {
    EXPECT_NEAR(size.y(), 1.75, 0.1);
  } else if (GetParam() == "quadruped") {
    EXPECT_NEAR(size.y(), 1.05, 0.15);
    EXPECT_NEAR(size.z(), 1.45, 0.15);
  } else {
    EXPECT_NEAR(size.y(), 0.5, 0.08);
    EXPECT_NEAR(size.x(), 1.25, 0.15);
  }
}

TEST_P(BuiltinEach, Skeleton) {
  const Character& c = cached(GetParam());
  const Skeleton& s = c.skeleton;
  const int n = static_cast<int>(s.joints.size());
  if (GetParam() == "biped") {
    EXPECT_GE(n, 18);
    EXPECT_LE(n, 22);
    for (const char* name : {"Hips", "Spine", "Chest", "Neck", "Head", "UpperArm.L", "Forearm.R",
                             "Hand.L", "Thigh.R", "Shin.L", "Foot.R", "Toe.L"})
      EXPECT_GE(s.jointByName(name), 0) << name;
    EXPECT_EQ(s.jointName(s.mainRoot()), "Hips");
  } else if (GetParam() == "quadruped") {
    EXPECT_GE(n, 23);
    EXPECT_LE(n, 28);
    int tail = 0;
    for (int j = 0; j < n; ++j) tail += s.jointName(j).rfind("Tail", 0) == 0 ? 1 : 0;
    EXPECT_GE(tail, 3);
    EXPECT_EQ(s.jointName(s.mainRoot()), "Hips");
  } else {
    int legs = 0;  // leg chains: joints named *Coxa*
    for (int j = 0; j < n; ++j) legs += s.jointName(j).find("Coxa") != std::string::npos ? 1 : 0;
    EXPECT_GE(legs, 6);
    EXPECT_EQ(s.jointName(s.mainRoot()), "Body");
  }
  std::set<std::string> names;
  for (int j = 0; j < n; ++j) names.insert(s.jointName(j));
  EXPECT_EQ(static_cast<int>(names.size()), n) << "joint names are not unique";
  EXPECT_EQ(s.roots().size(), 1u);
  // Rest pose = bind pose: world rest matrices equal the dress poses, inverseBind inverts them.
  std::vector<Mat4> world(s.nodes.size());
  for (size_t i = 0; i < s.nodes.size(); ++i) {
    EXPECT_EQ(s.nodes[i].sourceIndex, static_cast<int>(i));
    const int p = s.nodes[i].parent;
    ASSERT_LT(p, static_cast<int>(i));
    world[i] = p < 0 ? s.nodes[i].rest.matrix() : Mat4(world[p] * s.nodes[i].rest.matrix());
  }
  for (int j = 0; j < n; ++j) {
    EXPECT_TRUE(world[s.joints[j].node].isApprox(s.joints[j].dressPose, 1e-12));
    EXPECT_TRUE((s.joints[j].inverseBind * s.joints[j].dressPose).isApprox(Mat4::Identity(), 1e-12));
  }
}

TEST_P(BuiltinEach, SkinWeightsNormalizedSortedAndEveryJointOwnsAConnectedRegion) {
  const Character& c = cached(GetParam());
  const SkinWeights& w = c.skin;
  const int V = c.mesh.vertexCount(), J = static_cast<int>(c.skeleton.joints.size());
  ASSERT_EQ(static_cast<int>(w.offsets.size()), V + 1);
  std::vector<int> dominant(V);
  for (int v = 0; v < V; ++v) {
    ASSERT_GE(w.influenceCount(v), 1);
    EXPECT_LE(w.influenceCount(v), 4);
    double sum = 0;
    for (int i = w.offsets[v]; i < w.offsets[v + 1]; ++i) {
      ASSERT_GE(w.joints[i], 0);
      ASSERT_LT(w.joints[i], J);
      EXPECT_GT(w.weights[i], 0.0f);
      if (i > w.offsets[v]) EXPECT_LE(w.weights[i], w.weights[i - 1]);
      sum += w.weights[i];
    }
    EXPECT_NEAR(sum, 1.0, 1e-5);
    dominant[v] = w.joints[w.offsets[v]];
  }
  // Connected pieces of each joint's dominant region (through mesh edges).
  std::vector<int> parent(V);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  for (const auto& t : c.mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (dominant[a] == dominant[b]) parent[find(a)] = find(b);
    }
  std::vector<std::set<int>> pieces(J);
  for (int v = 0; v < V; ++v) pieces[dominant[v]].insert(find(v));
  for (int j = 0; j < J; ++j) {
    EXPECT_GE(pieces[j].size(), 1u) << c.skeleton.jointName(j) << " dominates no vertex";
    EXPECT_LE(pieces[j].size(), 1u) << c.skeleton.jointName(j) << " region is not connected";
  }
}

TEST_P(BuiltinEach, CornerAttributesAndMaterial) {
  const Character& c = cached(GetParam());
  const int F = c.mesh.triangleCount();
  ASSERT_EQ(static_cast<int>(c.mesh.cornerNormals.size()), 3 * F);
  ASSERT_EQ(static_cast<int>(c.mesh.cornerUVs.size()), 3 * F);
  ASSERT_EQ(static_cast<int>(c.mesh.triangleMaterial.size()), F);
  for (int m : c.mesh.triangleMaterial) EXPECT_EQ(m, 0);
  for (const Vec3f& n : c.mesh.cornerNormals) EXPECT_NEAR(n.norm(), 1.0f, 1e-4f);
  for (const Vec2f& uv : c.mesh.cornerUVs) {
    EXPECT_GE(uv.x(), 0.0f);
    EXPECT_LE(uv.x(), 1.0f);
    EXPECT_GE(uv.y(), 0.0f);
    EXPECT_LE(uv.y(), 1.0f);
  }
  ASSERT_EQ(c.materials.size(), 1u);
  EXPECT_EQ(c.materials[0].baseColorTexture, 0);
  ASSERT_EQ(c.textures.size(), 1u);
  EXPECT_EQ(c.textures[0].image, 0);
  ASSERT_EQ(c.images.size(), 1u);
  EXPECT_EQ(c.images[0].mimeType, "image/png");
  const uint8_t sig[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  ASSERT_GT(c.images[0].bytes.size(), 8u);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(c.images[0].bytes[i], sig[i]);
}

TEST_P(BuiltinEach, WalkClipLoops) {
  const Character& c = cached(GetParam());
  ASSERT_EQ(c.clips.size(), 1u);
  const Clip& clip = c.clips[0];
  EXPECT_EQ(clip.name, "Walk");
  EXPECT_GE(clip.duration, 0.7);
  EXPECT_LE(clip.duration, 1.2);
  EXPECT_GE(clip.channels.size(), 12u);
  int rotations = 0;
  for (const Channel& ch : clip.channels) {
    ASSERT_GE(ch.node, 0);
    ASSERT_LT(ch.node, static_cast<int>(c.skeleton.nodes.size()));
    EXPECT_EQ(ch.interpolation, Interpolation::Linear);
    ASSERT_GE(ch.times.size(), 20u);
    EXPECT_EQ(ch.values.size(), ch.times.size() * ch.components());
    EXPECT_EQ(ch.times.front(), 0.0f);
    EXPECT_FLOAT_EQ(ch.times.back(), static_cast<float>(clip.duration));
    for (size_t i = 1; i < ch.times.size(); ++i) EXPECT_GT(ch.times[i], ch.times[i - 1]);
    const int k = ch.components();
    for (int i = 0; i < k; ++i) EXPECT_EQ(ch.values[i], ch.values[ch.values.size() - k + i]);
    if (ch.path == ChannelPath::Rotation) {
      ++rotations;
      // The channel moves.
      double spread = 0;
      for (size_t i = 0; i < ch.values.size(); i += 4)
        spread = std::max(spread, std::abs(double(ch.values[i + 3]) - ch.values[3]) +
                                      std::abs(double(ch.values[i]) - ch.values[0]) +
                                      std::abs(double(ch.values[i + 1]) - ch.values[1]) +
                                      std::abs(double(ch.values[i + 2]) - ch.values[2]));
      EXPECT_GT(spread, 1e-3);
    }
  }
  EXPECT_GE(rotations, 12);
}

TEST_P(BuiltinEach, Deterministic) {
  const Character& a = cached(GetParam());
  Character b;
  for (const BuiltinInfo& info : builtinCharacters())
    if (info.id == GetParam()) b = info.make();
  ASSERT_EQ(a.mesh.positions.size(), b.mesh.positions.size());
  ASSERT_EQ(a.mesh.triangles, b.mesh.triangles);
  for (size_t i = 0; i < a.mesh.positions.size(); ++i)
    ASSERT_EQ(a.mesh.positions[i], b.mesh.positions[i]);
  EXPECT_EQ(a.skin.offsets, b.skin.offsets);
  EXPECT_EQ(a.skin.joints, b.skin.joints);
  EXPECT_EQ(a.skin.weights, b.skin.weights);
  EXPECT_EQ(a.images[0].bytes, b.images[0].bytes);
  ASSERT_EQ(a.clips[0].channels.size(), b.clips[0].channels.size());
  for (size_t i = 0; i < a.clips[0].channels.size(); ++i)
    EXPECT_EQ(a.clips[0].channels[i].values, b.clips[0].channels[i].values);
}

INSTANTIATE_TEST_SUITE_P(Builtin, BuiltinEach,
                         ::testing::Values("biped", "quadruped", "hexapod"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace sm
