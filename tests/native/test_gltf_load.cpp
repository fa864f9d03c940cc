// The glTF loader on the shared corpus (counts checked against the files, as surveyed in
// ../shared/characters/MANIFEST.md) and on broken inputs made in memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "common/error.h"
#include "io/gltf_load.h"
#include "io/gltf_save.h"
#include "io/summary.h"
#include "mesh/topology.h"
#include "test_support.h"

namespace {

struct CorpusEntry {
  const char* file;
  int storedTriangles;  // all triangles of all primitives (MANIFEST), props included
  int joints;           // unique joints across skins
  int clips;            // after grouping
  int welded;           // welded vertices of the skinned surface; -1: not a single surface
};

// From MANIFEST.md. Triangles there include rigid props; for files with props the skinned part
// is checked against the sum with the accessories.
const CorpusEntry kCorpus[] = {
    {"fox.glb", 576, 24, 3, 290},
    {"cesium_man.glb", 4672, 19, 1, 2338},
    {"horse.glb", 2182, 50, 13, 1093},
    {"deer.glb", 2098, 46, 13, 1051},
    {"alpaca.glb", 2060, 46, 13, 1030},
    {"husky.glb", 1920, 49, 12, 962},
    {"stag.glb", 3670, 38, 13, -1},
    {"spider.glb", 2712, 39, 5, -1},
    {"crab.glb", 1820, 8, 10, -1},
    {"squidle.glb", 4880, 43, 8, -1},
    {"barbarian.glb", 6543, 41, 76, -1},
    {"kenney_mini_male.glb", 723, 7, 32, -1},
    {"robot_expressive.glb", 3237, 43, 14, -1},
};

class Corpus : public ::testing::TestWithParam<CorpusEntry> {};

TEST_P(Corpus, CountsMatchTheFile) {
  const CorpusEntry& e = GetParam();
  const std::string path = smtest::corpusFile(e.file);
  SM_REQUIRE_CORPUS(path);
  sm::Character c = sm::loadGltfFile(path);
  const sm::LoadReport& r = c.report;
  int accessoryTriangles = 0;
  for (const auto& a : c.accessories) accessoryTriangles += a.mesh.triangleCount();
  // Every stored triangle is either kept, dropped as degenerate/duplicate, or in an accessory.
  EXPECT_EQ(c.mesh.triangleCount() + r.degenerateTrianglesDropped + accessoryTriangles +
                r.accessoryTrianglesDropped,
            e.storedTriangles);
  EXPECT_EQ(r.sourceTriangles, c.mesh.triangleCount() + r.degenerateTrianglesDropped);
  EXPECT_EQ(static_cast<int>(c.skeleton.joints.size()), e.joints);
  EXPECT_EQ(static_cast<int>(c.clips.size()), e.clips);
  for (const auto& clip : c.clips) {
    EXPECT_GE(clip.duration, 0.0) << clip.name;  // single-key poses last 0 s
    EXPECT_FALSE(clip.channels.empty()) << clip.name;
  }
  // Skin weights normalized, all influences kept, valid joints.
  ASSERT_EQ(static_cast<int>(c.skin.offsets.size()), c.mesh.vertexCount() + 1);
  for (int v = 0; v < c.mesh.vertexCount(); ++v) {
    double sum = 0;
    ASSERT_GT(c.skin.influenceCount(v), 0);
    for (int k = c.skin.offsets[v]; k < c.skin.offsets[v + 1]; ++k) {
      ASSERT_GE(c.skin.joints[k], 0);
      ASSERT_LT(c.skin.joints[k], static_cast<int>(c.skeleton.joints.size()));
      if (k > c.skin.offsets[v]) ASSERT_LE(c.skin.weights[k], c.skin.weights[k - 1]);
      sum += c.skin.weights[k];
    }
    ASSERT_NEAR(sum, 1.0, 1e-5) << "vertex " << v;
  }
  // Dress poses are the inverses of the inverse bind matrices.
  for (const auto& j : c.skeleton.joints)
    EXPECT_TRUE((j.dressPose * j.inverseBind).isIdentity(1e-4));
  // Corner attributes and materials are per triangle.
  if (c.mesh.hasUVs()) EXPECT_EQ(c.mesh.cornerUVs.size(), 3 * c.mesh.triangles.size());
  if (c.mesh.hasNormals()) EXPECT_EQ(c.mesh.cornerNormals.size(), 3 * c.mesh.triangles.size());
  ASSERT_EQ(c.mesh.triangleMaterial.size(), c.mesh.triangles.size());
  for (int m : c.mesh.triangleMaterial) ASSERT_LT(m, static_cast<int>(c.materials.size()));

  const sm::TopologyReport topo = sm::analyzeTopology(c.mesh.vertexCount(), c.mesh.triangles);
  if (e.welded >= 0) {
    EXPECT_EQ(c.mesh.vertexCount(), e.welded);
    EXPECT_EQ(topo.pieces, 1);
    EXPECT_EQ(topo.holes, 0);
    EXPECT_EQ(topo.nonManifoldEdges, 0);
    EXPECT_EQ(topo.genus, 0);
    EXPECT_TRUE(topo.isSphere());
  } else {
    EXPECT_FALSE(topo.isSphere());
  }
}

std::string corpusName(const ::testing::TestParamInfo<CorpusEntry>& info) {
  std::string n = info.param.file;
  n = n.substr(0, n.find('.'));
  return n;
}

INSTANTIATE_TEST_SUITE_P(Loader, Corpus, ::testing::ValuesIn(kCorpus), corpusName);

TEST(LoaderCorpus, CesiumManGroupsItsNineteenAnimationsIntoOneWalk) {
  const std::string path = smtest::corpusFile("cesium_man.glb");
  SM_REQUIRE_CORPUS(path);
  sm::Character c = sm::loadGltfFile(path);
  ASSERT_EQ(c.clips.size(), 1u);
  EXPECT_EQ(c.clips[0].sourceAnimations.size(), 19u);
  EXPECT_NEAR(c.clips[0].duration, 2.0, 0.05);
  EXPECT_EQ(c.report.animationsGrouped, 18);
  // Unnamed joints are named by their node index.
  EXPECT_EQ(c.skeleton.jointName(0).front(), '#');
  EXPECT_TRUE(c.mesh.hasUVs());
  EXPECT_EQ(c.textures.size(), 1u);
  EXPECT_EQ(c.images.size(), 1u);
  EXPECT_EQ(c.images[0].mimeType, "image/jpeg");
}

TEST(LoaderCorpus, AlpacaReportsItsWeldedWeightConflicts) {
  const std::string path = smtest::corpusFile("alpaca.glb");
  SM_REQUIRE_CORPUS(path);
  sm::Character c = sm::loadGltfFile(path);
  // Two welded positions, each with flat-shaded copies in two weight groups (32 differing pairs
  // of copies; MANIFEST.md counts 8 pairs of its own kind).
  EXPECT_EQ(c.report.weightConflicts, 2);
  EXPECT_EQ(c.report.weightConflictPairs, 32);
  EXPECT_NEAR(c.report.maxWeightConflict, 0.22, 0.02);
}

TEST(LoaderCorpus, StagAntlersAreARigidAccessoryOnTheHead) {
  const std::string path = smtest::corpusFile("stag.glb");
  SM_REQUIRE_CORPUS(path);
  sm::Character c = sm::loadGltfFile(path);
  ASSERT_EQ(c.accessories.size(), 1u);
  EXPECT_EQ(c.accessories[0].name, "Stag_Horns");
  ASSERT_GE(c.accessories[0].joint, 0);
  EXPECT_NE(c.skeleton.jointName(c.accessories[0].joint).find("Head"), std::string::npos);
  const sm::TopologyReport topo = sm::analyzeTopology(c.mesh.vertexCount(), c.mesh.triangles);
  EXPECT_EQ(topo.holes, 1);
  EXPECT_EQ(topo.nonManifoldEdges, 7);
}

TEST(LoaderCorpus, SpiderIsFifteenClosedPieces) {
  const std::string path = smtest::corpusFile("spider.glb");
  SM_REQUIRE_CORPUS(path);
  sm::Character c = sm::loadGltfFile(path);
  const sm::TopologyReport topo = sm::analyzeTopology(c.mesh.vertexCount(), c.mesh.triangles);
  EXPECT_EQ(topo.pieces, 15);
  EXPECT_EQ(topo.holes, 0);
  EXPECT_EQ(c.mesh.vertexCount(), 1386);
}

// ---------------------------------------------------------------------------------------------
// Made in memory: the same tiny character, whole and broken.

sm::Character loadText(const std::string& text, const std::string& name = "tiny.gltf") {
  const std::vector<uint8_t> bytes = smtest::bytesOf(text);
  return sm::loadGltf(bytes, name);
}

std::string errorOf(const std::vector<uint8_t>& bytes, const std::string& name) {
  try {
    sm::loadGltf(bytes, name);
  } catch (const sm::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Loader, ReadsAnEmbeddedGltf) {
  sm::Character c = loadText(smtest::tinyGltf());
  EXPECT_EQ(c.mesh.vertexCount(), 4);
  EXPECT_EQ(c.mesh.triangleCount(), 4);
  ASSERT_EQ(c.skeleton.joints.size(), 2u);
  EXPECT_EQ(c.skeleton.jointName(0), "Root");
  EXPECT_EQ(c.skeleton.joints[1].parent, 0);
  EXPECT_TRUE(c.skeleton.dressPosition(1).isApprox(sm::Vec3(0, 1, 0)));
  EXPECT_NEAR(c.skin.weight(1, 0), 0.5f, 1e-6);
  ASSERT_EQ(c.clips.size(), 1u);
  EXPECT_EQ(c.clips[0].name, "Wave");
  EXPECT_DOUBLE_EQ(c.clips[0].duration, 1.0);
  EXPECT_TRUE(sm::analyzeTopology(4, c.mesh.triangles).isSphere());
}

TEST(Loader, GroupsUnnamedAnimationsOnDisjointNodes) {
  smtest::TinyGltfOptions o;
  o.unnamedSplitAnimations = true;
  sm::Character c = loadText(smtest::tinyGltf(o));
  ASSERT_EQ(c.clips.size(), 1u);
  EXPECT_EQ(c.clips[0].channels.size(), 2u);
  EXPECT_EQ(c.clips[0].name, "#0");
}

TEST(Loader, RoundTripsThroughGlb) {
  sm::Character c = loadText(smtest::tinyGltf());
  const std::vector<uint8_t> glb = sm::saveGlb(c);
  sm::Character d = sm::loadGltf(glb, "tiny.glb");
  EXPECT_EQ(d.mesh.vertexCount(), c.mesh.vertexCount());
  EXPECT_EQ(d.mesh.triangleCount(), c.mesh.triangleCount());
  EXPECT_EQ(d.skeleton.joints.size(), c.skeleton.joints.size());
  EXPECT_EQ(d.clips.size(), c.clips.size());
  auto sorted = [](std::vector<sm::Vec3> p) {
    std::sort(p.begin(), p.end(), [](const sm::Vec3& a, const sm::Vec3& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    return p;
  };
  const auto pc = sorted(c.mesh.positions), pd = sorted(d.mesh.positions);
  for (std::size_t v = 0; v < pc.size(); ++v) EXPECT_LT((pc[v] - pd[v]).norm(), 1e-6);
}

TEST(LoaderErrors, WrongMagic) {
  std::vector<uint8_t> bytes = {'P', 'K', 3, 4, 0, 0, 0, 0};
  const std::string e = errorOf(bytes, "archive.glb");
  EXPECT_NE(e.find("not glTF"), std::string::npos) << e;
  EXPECT_NE(e.find("archive.glb"), std::string::npos) << e;
}

TEST(LoaderErrors, EmptyFile) {
  const std::string e = errorOf({}, "empty.glb");
  EXPECT_NE(e.find("not glTF"), std::string::npos) << e;
}

TEST(LoaderErrors, TruncatedGlb) {
  sm::Character c = loadText(smtest::tinyGltf());
  std::vector<uint8_t> glb = sm::saveGlb(c);
  for (std::size_t keep : {std::size_t(12), glb.size() / 2, glb.size() - 1}) {
    std::vector<uint8_t> cut(glb.begin(), glb.begin() + keep);
    const std::string e = errorOf(cut, "cut.glb");
    EXPECT_NE(e.find("truncated GLB"), std::string::npos) << keep << ": " << e;
  }
}

TEST(LoaderErrors, AccessorOutOfBounds) {
  smtest::TinyGltfOptions o;
  o.positionCountOverride = 1000;
  const std::string e = errorOf(smtest::bytesOf(smtest::tinyGltf(o)), "oob.gltf");
  EXPECT_NE(e.find("accessor 0"), std::string::npos) << e;
  EXPECT_NE(e.find("POSITION"), std::string::npos) << e;
  EXPECT_NE(e.find("past the end"), std::string::npos) << e;
}

TEST(LoaderErrors, NoSkin) {
  smtest::TinyGltfOptions o;
  o.skin = false;
  const std::string e = errorOf(smtest::bytesOf(smtest::tinyGltf(o)), "static.gltf");
  EXPECT_NE(e.find("no skin"), std::string::npos) << e;
}

TEST(LoaderErrors, NanPosition) {
  smtest::TinyGltfOptions o;
  o.nanPosition = true;
  const std::string e = errorOf(smtest::bytesOf(smtest::tinyGltf(o)), "nan.gltf");
  EXPECT_NE(e.find("POSITION"), std::string::npos) << e;
  EXPECT_NE(e.find("element 1"), std::string::npos) << e;
  EXPECT_NE(e.find("NaN"), std::string::npos) << e;
}

TEST(LoaderErrors, BrokenJson) {
  std::string text = smtest::tinyGltf();
  text.resize(text.size() / 2);
  const std::string e = errorOf(smtest::bytesOf(text), "half.gltf");
  EXPECT_NE(e.find("cannot parse glTF half.gltf"), std::string::npos) << e;
}

TEST(LoaderErrors, AbsurdSize) {
  sm::LoadOptions o;
  o.maxTriangles = 2;
  const std::vector<uint8_t> bytes = smtest::bytesOf(smtest::tinyGltf());
  try {
    sm::loadGltf(bytes, "tiny.gltf", o);
    FAIL() << "expected an error";
  } catch (const sm::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("absurd size"), std::string::npos) << e.what();
  }
}

TEST(LoaderErrors, RandomBytesNeverCrash) {
  // A fixed pseudo-random corruption sweep over a valid GLB: every outcome is a load or an
  // InputError, never a crash or another exception type.
  sm::Character c = loadText(smtest::tinyGltf());
  const std::vector<uint8_t> glb = sm::saveGlb(c);
  uint32_t state = 12345;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> bytes = glb;
    for (int k = 0; k < 4; ++k) {
      state = state * 1664525u + 1013904223u;
      bytes[20 + state % (bytes.size() - 20)] = static_cast<uint8_t>(state >> 24);
    }
    try {
      sm::loadGltf(bytes, "corrupt.glb");
    } catch (const sm::InputError&) {
    }
  }
}

}  // namespace

namespace {

TEST(LoaderCorpus, CorruptedRealFilesNeverCrash) {
  // The same sweep over real files: JSON and binary chunks both get hit.
  for (const char* name : {"fox.glb", "cesium_man.glb"}) {
    const std::string path = smtest::corpusFile(name);
    SM_REQUIRE_CORPUS(path);
    std::ifstream in(path, std::ios::binary);
    const std::vector<uint8_t> original(std::istreambuf_iterator<char>(in), {});
    uint32_t state = 777;
    int failures = 0;
    for (int trial = 0; trial < 150; ++trial) {
      std::vector<uint8_t> bytes = original;
      for (int k = 0; k < 8; ++k) {
        state = state * 1664525u + 1013904223u;
        // Half of the hits land in the first 4 KiB (the JSON chunk), half anywhere.
        const std::size_t span = (k % 2 == 0) ? std::min<std::size_t>(4096, bytes.size()) : bytes.size();
        bytes[state % span] = static_cast<uint8_t>(state >> 24);
      }
      try {
        sm::loadGltf(bytes, name);
      } catch (const sm::InputError&) {
        ++failures;
      }
    }
    EXPECT_GT(failures, 0) << name << ": corruption was never noticed";
  }
}

}  // namespace
