// Stage 3, sphere merging: every non-major segment's sphere goes into its parent's shield region
// by replaying its vertex splits there; the merged spheres stay bijective and carry every own
// triangle exactly once.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <numeric>
#include <set>

#include "builtin/builtin.h"
#include "common/error.h"
#include "io/gltf_load.h"
#include "merge/sphere_merge.h"
#include "pairing/major_pairs.h"
#include "pairing/suggest_pairs.h"
#include "segment/segment.h"
#include "sphere/parameterize.h"
#include "sphere/sphere_check.h"
#include "sphere/spherical_geometry.h"
#include "test_support.h"

namespace {

using TR = sm::SegmentSphere::TriangleRole;

int ownTriangles(const sm::SegmentSphere& s) {
  return static_cast<int>(std::count(s.triangleRole.begin(), s.triangleRole.end(), TR::Own));
}

// Merges with the given major flags and checks the invariants: one sphere per major segment,
// bijective, shields only for major children, own triangles partitioned among the spheres.
void expectMerged(const sm::SphereParameterization& p, const std::vector<uint8_t>& major, bool checkEveryStep) {
  sm::EmbedOptions options;
  options.checkEveryStep = checkEveryStep;
  const std::vector<sm::MergedSphere> merged = sm::mergeSpheres(p, major, options);
  ASSERT_EQ(static_cast<int>(merged.size()), std::accumulate(major.begin(), major.end(), 0));
  std::set<int> sources;
  int total = 0;
  for (const sm::MergedSphere& m : merged) {
    SCOPED_TRACE("segment " + std::to_string(m.sphere.segment));
    EXPECT_TRUE(major[m.sphere.segment]);
    EXPECT_EQ(m.inverted, 0);
    EXPECT_EQ(sm::countInverted(m.sphere), 0);
    EXPECT_NEAR(sm::coverage(m.sphere), 1.0, 1e-9);
    for (const auto& sh : m.sphere.shields) EXPECT_TRUE(major[sh.child]) << sh.child;
    EXPECT_EQ(m.vertexSegment.size(), m.sphere.vertexSource.size());
    for (std::size_t t = 0; t < m.sphere.triangles.size(); ++t)
      if (m.sphere.triangleRole[t] == TR::Own) EXPECT_TRUE(sources.insert(m.sphere.triangleSource[t]).second);
    total += ownTriangles(m.sphere);
    for (const auto& v : m.sphere.sphere) EXPECT_NEAR(v.norm(), 1.0, 1e-12);
  }
  EXPECT_EQ(total, p.totals.ownTriangles);
}

TEST(MergeBuiltin, EverySubsetOfMajorJointsGivesBijectiveSpheres) {
  for (const sm::BuiltinInfo& b : sm::builtinCharacters()) {
    SCOPED_TRACE(b.id);
    const sm::Character c = b.make();
    const sm::SphereParameterization p = sm::parameterizeHierarchical(c, sm::segmentCharacter(c));
    const int S = static_cast<int>(p.spheres.size());
    std::vector<uint8_t> all(S, 1), rootOnly(S, 0), alternate(S, 0);
    for (int s = 0; s < S; ++s) {
      if (p.spheres[s].parentLoop.empty()) rootOnly[s] = alternate[s] = 1;
      if (s % 2 == 0) alternate[s] = 1;
    }
    expectMerged(p, all, false);
    expectMerged(p, alternate, true);
    expectMerged(p, rootOnly, false);
  }
}

// On real characters: everything merged into the root (the hardest case: the whole body's
// vertices replayed into shields), and every other segment major.
class MergeCorpus : public testing::TestWithParam<const char*> {};

TEST_P(MergeCorpus, MergedSpheresAreBijective) {
  const std::string path = smtest::corpusFile(GetParam());
  SM_REQUIRE_CORPUS(path);
  const sm::Character c = sm::loadGltfFile(path);
  const sm::SphereParameterization p = sm::parameterizeHierarchical(c, sm::segmentCharacter(c));
  const int S = static_cast<int>(p.spheres.size());
  std::vector<uint8_t> rootOnly(S, 0), alternate(S, 0);
  for (int s = 0; s < S; ++s) {
    if (p.spheres[s].parentLoop.empty()) rootOnly[s] = alternate[s] = 1;
    if (s % 2 == 1) alternate[s] = 1;
  }
  expectMerged(p, rootOnly, false);
  expectMerged(p, alternate, false);
}

INSTANTIATE_TEST_SUITE_P(Merge, MergeCorpus,
                         testing::Values(SM_SURFACE_CHARACTERS),
                         [](const auto& info) { return smtest::fileStem(info.param); });

// The hand-made pairings of tests/pairs/: after merging, both characters have the same tree of
// major spheres (each major sphere's shields are exactly its pair's child pairs), bijective.
struct Parameterized {
  sm::Character c;
  sm::Segmentation seg;
  sm::SphereParameterization p;
};

const Parameterized* parameterized(const std::string& stem) {
  static std::map<std::string, Parameterized> cache;
  if (auto it = cache.find(stem); it != cache.end()) return &it->second;
  std::optional<sm::Character> c = smtest::characterByStem(stem);
  if (!c) return nullptr;
  Parameterized x;
  x.c = std::move(*c);
  x.seg = sm::segmentCharacter(x.c);
  x.p = sm::parameterizeHierarchical(x.c, x.seg);
  return &cache.emplace(stem, std::move(x)).first->second;
}

// Per major sphere (by pair index), the set of its child pairs as its shields say.
std::map<int, std::set<int>> majorTree(const std::vector<sm::MergedSphere>& merged, const std::vector<int>& majorOf) {
  std::map<int, std::set<int>> tree;
  for (const sm::MergedSphere& m : merged) {
    std::set<int>& children = tree[majorOf[m.sphere.segment]];
    for (const auto& sh : m.sphere.shields) children.insert(majorOf[sh.child]);
  }
  return tree;
}

class MergePairFile : public testing::TestWithParam<const char*> {};

TEST_P(MergePairFile, BothCharactersGetTheSameTreeOfMajorSpheres) {
  const std::string name = GetParam();
  const std::size_t dash = name.find('-');
  const Parameterized* a = parameterized(name.substr(0, dash));
  const Parameterized* b = a ? parameterized(name.substr(dash + 1)) : nullptr;
  if (!a || !b) SM_REQUIRE_CORPUS(std::string());
  std::ifstream in(std::string(SM_PAIRS_DIR) + "/" + name + ".json");
  ASSERT_TRUE(in);
  const sm::Pairing pairing = sm::pairingFromJson(nlohmann::json::parse(in), a->c.skeleton, b->c.skeleton);
  const sm::MajorPairs majors = sm::validateMajorPairs(pairing, a->c, a->seg, b->c, b->seg);
  std::vector<uint8_t> majorA(a->p.spheres.size(), 0), majorB(b->p.spheres.size(), 0);
  for (const sm::MajorPair& m : majors.pairs) majorA[m.segmentA] = majorB[m.segmentB] = 1;
  const auto mergedA = sm::mergeSpheres(a->p, majorA), mergedB = sm::mergeSpheres(b->p, majorB);
  ASSERT_EQ(mergedA.size(), majors.pairs.size());
  ASSERT_EQ(mergedB.size(), majors.pairs.size());
  for (const auto* merged : {&mergedA, &mergedB})
    for (const sm::MergedSphere& m : *merged) {
      EXPECT_EQ(m.inverted, 0);
      EXPECT_NEAR(sm::coverage(m.sphere), 1.0, 1e-9);
    }
  std::map<int, std::set<int>> expected;
  for (int i = 0; i < static_cast<int>(majors.pairs.size()); ++i) {
    expected[i];
    if (majors.pairs[i].parent >= 0) expected[majors.pairs[i].parent].insert(i);
  }
  EXPECT_EQ(majorTree(mergedA, majors.majorOfSegmentA), expected);
  EXPECT_EQ(majorTree(mergedB, majors.majorOfSegmentB), expected);
}

INSTANTIATE_TEST_SUITE_P(Merge, MergePairFile,
                         testing::Values("fox-husky", "horse-deer", "alpaca-horse", "deer-husky", "fox-cesium_man",
                                         "cesium_man-biped", "quadruped-fox", "quadruped-hexapod"),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// The replay leaves what its insertions made, and on stage 2's spheres that is not good enough:
// the built-in quadruped's Spine2, merged into Spine1, came out as a band of spikes (thinness
// 1e-7, half-radian arcs for 3D edges of 0.02) around Chest's shield, which got a third of its
// share of Spine2's region by 3D area. Relaxed afterwards (mergedSphereRelax, the loop between
// Spine1 and Spine2 held), the sphere has neither.
TEST(MergeBuiltin, AMergedSphereIsRelaxedAsAWhole) {
  const sm::Character c = sm::builtinCharacter("quadruped").make();
  const sm::SphereParameterization p = sm::parameterizeHierarchical(c, sm::segmentCharacter(c));
  const int S = static_cast<int>(p.spheres.size());
  int spine1 = -1, spine2 = -1, chest = -1;
  for (int s = 0; s < S; ++s) {
    const std::string name = c.skeleton.jointName(p.spheres[s].joint);
    (name == "Spine1" ? spine1 : name == "Spine2" ? spine2 : name == "Chest" ? chest : s) = s;
  }
  ASSERT_GE(spine1, 0);
  ASSERT_GE(spine2, 0);
  ASSERT_GE(chest, 0);
  std::vector<uint8_t> major(S, 1);
  major[spine2] = 0;
  // Within Spine2's region (its own triangles and Chest's shield), Chest's shield's share of the
  // sphere's area against its share of the 3D area.
  auto chestShare = [&](const sm::MergedSphere& m) {
    const sm::SegmentSphere& s = m.sphere;
    double sphere = 0, sphereChest = 0, flat = 0, flatChest = 0;
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
      const auto& [i, j, k] = s.triangles[t];
      const bool isChest = s.triangleRole[t] == TR::Shield && s.triangleSource[t] == chest;
      const bool inSpine2 = s.triangleRole[t] == TR::Own && (m.vertexSegment[i] == spine2 || m.vertexSegment[j] == spine2 ||
                                                             m.vertexSegment[k] == spine2);
      if (!isChest && !inSpine2) continue;
      const double a = sm::sphericalArea(s.sphere[i], s.sphere[j], s.sphere[k]);
      const double r = 0.5 * (s.position[j] - s.position[i]).cross(s.position[k] - s.position[i]).norm();
      sphere += a, flat += r;
      if (isChest) sphereChest += a, flatChest += r;
    }
    return (sphereChest / sphere) / (flatChest / flat);
  };
  sm::DistortionRelaxOptions off = sm::mergedSphereRelax();
  off.maxSweeps = 0;
  const auto sphereOf = [&](const std::vector<sm::MergedSphere>& merged) -> const sm::MergedSphere& {
    return *std::find_if(merged.begin(), merged.end(), [&](const auto& m) { return m.sphere.segment == spine1; });
  };
  const std::vector<sm::MergedSphere> replayed = sm::mergeSpheres(p, major, sm::mergeEmbedOptions(), off);
  const std::vector<sm::MergedSphere> relaxed = sm::mergeSpheres(p, major);
  const sm::MergedSphere &mergedBefore = sphereOf(replayed), &mergedAfter = sphereOf(relaxed);
  const sm::SegmentSphere &before = mergedBefore.sphere, &after = mergedAfter.sphere;
  EXPECT_EQ(sm::countInverted(after), 0);
  EXPECT_NEAR(sm::coverage(after), 1.0, 1e-9);
  EXPECT_LT(sm::thinnestTriangle(before), 1e-5);  // what the relaxation is for
  EXPECT_GT(sm::thinnestTriangle(after), 1e-3);
  EXPECT_LT(chestShare(mergedBefore), 0.45);  // measured 0.36
  EXPECT_GT(chestShare(mergedAfter), 0.55);   // measured 0.60
  EXPECT_LT(after.figures.angleMeanAbs, before.figures.angleMeanAbs);
}

TEST(MergeErrors, TheRootMustBeMajor) {
  const sm::Character c = sm::builtinCharacters().front().make();
  const sm::SphereParameterization p = sm::parameterizeHierarchical(c, sm::segmentCharacter(c));
  std::vector<uint8_t> none(p.spheres.size(), 0);
  EXPECT_THROW(sm::mergeSpheres(p, none), sm::InputError);
  EXPECT_THROW(sm::mergeSpheres(p, {1}), sm::InputError);
}

}  // namespace
