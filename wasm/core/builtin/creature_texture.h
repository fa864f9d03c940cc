// A procedural skin texture for the planar UV atlas (planar_uv_atlas.h), encoded as PNG.
#pragma once

#include <cstdint>
#include <vector>

#include "common/math.h"

namespace sm::builtin {

struct CreatureTextureStyle {
  enum class Pattern { None, Spots, Stripes };
  Vec3 base = Vec3(0.6, 0.5, 0.4);   // linear-ish RGB in [0,1]: back and sides
  Vec3 belly = Vec3(0.9, 0.85, 0.75);  // underside (the -Y cell) and low on the sides
  Vec3 mark = Vec3(0.3, 0.25, 0.2);  // spots or stripes
  Pattern pattern = Pattern::Spots;
  double markScale = 12.0;   // features per atlas cell
  double bellyHeight = 0.2;  // side-cell height fraction (of the largest extent) below which
                             // the colour turns to the belly colour
  double gridAlpha = 0.06;   // faint grid lines (0 = none), 16 per cell
  int size = 256;            // width = height in pixels
  uint32_t seed = 1;         // fixed seed of the integer-hash noise
};

/// RGB PNG bytes (starting with the 8-byte PNG signature). Deterministic. Cost O(size^2).
std::vector<uint8_t> creatureTexturePng(const CreatureTextureStyle& style);

/// Encodes 8-bit pixels (rows top to bottom, `channels` per pixel) as PNG with stb_image_write.
std::vector<uint8_t> encodePng(int width, int height, int channels,
                               const std::vector<uint8_t>& pixels);

}  // namespace sm::builtin
