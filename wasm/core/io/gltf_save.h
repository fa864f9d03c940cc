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

struct SaveOptions {
  std::string generator = "SphereMorph";
  bool accessories = true;  // write the rigid accessories
};

std::vector<uint8_t> saveGlb(const Character& character, const SaveOptions& options = {});

/// Writes saveGlb's bytes to a file; throws InputError if the file cannot be written.
void saveGlbFile(const Character& character, const std::string& path,
                 const SaveOptions& options = {});

/// Writes bytes to a file; throws InputError naming the path if it cannot be written.
void writeFileBytes(const std::vector<uint8_t>& bytes, const std::string& path);

}  // namespace sm
