// Character -> binary glTF (.glb).
//
// Writes the kept node hierarchy (rest transforms), one skinned mesh node at the scene root with
// one primitive per material (corners re-split where normal or UV differ), the skin (joints in
// Character order, inverse bind matrices), the clips as animations, materials, textures and the
// original encoded images, and every accessory as a mesh on its node. The result passes the
// Khronos glTF validator.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "character/character.h"

namespace sm {

/// An application-specific vertex attribute of the skinned mesh, given per corner.
struct CornerAttribute {
  std::string semantic;        // "_NAME" (glTF: application-specific semantics start with "_")
  int components = 1;          // 1 to 4 (SCALAR, VEC2, VEC3, VEC4)
  bool unsignedShort = false;  // UNSIGNED_SHORT components (integers below 65536), else FLOAT
  std::vector<float> values;   // corner 3·t + k's components at (3·t + k)·components
};

struct SaveOptions {
  std::string generator = "SphereMorph";
  bool accessories = true;  // write the rigid accessories
  /// Written on the skinned mesh's primitives; vertices are split where these differ too.
  std::vector<CornerAttribute> cornerAttributes;
  /// asset.extras.spheremorph: these numbers, and per attachment the index of the bufferView
  /// that holds its bytes (e.g. a second character's whole GLB).
  std::vector<std::pair<std::string, double>> extras;
  std::vector<std::pair<std::string, std::vector<uint8_t>>> attachments;
};

std::vector<uint8_t> saveGlb(const Character& character, const SaveOptions& options = {});

/// Writes saveGlb's bytes to a file; throws InputError if the file cannot be written.
void saveGlbFile(const Character& character, const std::string& path,
                 const SaveOptions& options = {});

/// Writes bytes to a file; throws InputError naming the path if it cannot be written.
void writeFileBytes(const std::vector<uint8_t>& bytes, const std::string& path);

}  // namespace sm
