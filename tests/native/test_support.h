// Shared helpers of the native tests: where the shared character corpus is, and a minimal
// skinned glTF made in memory so that loader tests run without any file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "character/character.h"
#include "pairing/major_pairs.h"
#include "segment/segmentation.h"
#include "sphere/sphere_param.h"

namespace smtest {

/// ../shared/characters (or $SPHEREMORPH_CHARACTERS); empty if the folder is absent.
std::string charactersDir();
/// Full path of a corpus file, or "" (and the caller skips) when the corpus is absent.
std::string corpusFile(const std::string& name);

/// A test character by name: a built-in id (biped, quadruped, hexapod) or the stem of a corpus
/// file ("fox" for fox.glb); nullopt when it names a corpus file and the corpus is absent.
std::optional<sm::Character> characterByStem(const std::string& stem);

/// Two built-in characters made ready for stages 3–5: segmented, their pairing `pairsJson`
/// validated, both parameterized hierarchically.
struct PreparedPair {
  sm::Character a, b;
  sm::Segmentation segA, segB;
  sm::MajorPairs major;
  sm::SphereParameterization pa, pb;
};
PreparedPair prepareBuiltinPair(const std::string& a, const std::string& b, const std::string& pairsJson);
/// A test pair of tests/pairs by its name ("deer-husky": A-B, each a built-in id or a corpus stem),
/// made ready as prepareBuiltinPair does with its pairing file; nullopt when the corpus is absent.
std::optional<PreparedPair> prepareTestPair(const std::string& name);

struct TinyGltfOptions {
  bool skin = true;
  bool nanPosition = false;
  int positionCountOverride = -1;  // an accessor count past the end of its bufferView
  bool unnamedSplitAnimations = false;  // two unnamed animations on disjoint nodes
};

/// A skinned tetrahedron on a two-joint skeleton with one clip, as .gltf JSON text with a
/// data-URI buffer.
std::string tinyGltf(const TinyGltfOptions& options = {});

std::vector<uint8_t> bytesOf(const std::string& s);

/// The six single-surface characters of the corpus that every stage is tested on.
#define SM_SURFACE_CHARACTERS "fox.glb", "cesium_man.glb", "horse.glb", "deer.glb", "alpaca.glb", "husky.glb"

/// A parameterized test's name from its file parameter: "fox.glb" -> "fox".
inline std::string fileStem(const std::string& file) { return file.substr(0, file.find('.')); }

}  // namespace smtest

#define SM_REQUIRE_CORPUS(path)                                                               \
  do {                                                                                        \
    if ((path).empty())                                                                       \
      GTEST_SKIP() << "../shared/characters is absent: the corpus tests need the shared "     \
                      "character folder beside the repository (or $SPHEREMORPH_CHARACTERS)";  \
  } while (0)
