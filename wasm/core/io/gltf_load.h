// glTF 2.0 (.glb, or .gltf with embedded / data-URI buffers) -> Character.
//
// Every skinned primitive of every mesh node is merged into one welded mesh (all skins must
// share joints through the node hierarchy; a primitive's skin is re-expressed in the character's
// joint set). Unskinned mesh nodes become rigid accessories of their nearest joint. Clips that
// only together make one motion are grouped. Materials, textures and encoded images are kept
// for export. Throws InputError naming the problem and the place for anything it cannot read:
// not glTF, no skin, accessors out of bounds, NaN or infinite positions, absurd sizes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "character/character.h"
#include "common/progress.h"

namespace sm {

struct LoadOptions {
  /// Stored vertices closer than this fraction of the bounding-box diagonal are one vertex.
  double weldTolerance = 1e-5;
  /// Inputs larger than these are refused as absurd rather than exhausting memory.
  std::size_t maxBytes = std::size_t(512) << 20;
  std::size_t maxTriangles = 4'000'000;
  std::size_t maxJoints = 4096;
};

/// Parses glTF bytes. `name` is used in messages and as Character::name (a file name).
/// Cost: linear in the file size (welding uses a spatial hash).
Character loadGltf(std::span<const uint8_t> bytes, const std::string& name,
                   const LoadOptions& options = {}, const ProgressFn& progress = {});

/// The bytes of a file; throws InputError if it cannot be read or is larger than maxBytes.
std::vector<uint8_t> readFileBytes(const std::string& path, std::size_t maxBytes);

/// Reads a file and parses it with loadGltf. Throws InputError if it cannot be read.
Character loadGltfFile(const std::string& path, const LoadOptions& options = {},
                       const ProgressFn& progress = {});

}  // namespace sm
