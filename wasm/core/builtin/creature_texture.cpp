#include "builtin/creature_texture.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "builtin/planar_uv_atlas.h"

namespace sm::builtin {

namespace {

uint32_t hash(uint32_t x, uint32_t y, uint32_t seed) {
  uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return h;
}

double unit(uint32_t h) { return (h & 0xffffffu) / double(0x1000000); }

// Cellular "spots": distance to the nearest jittered feature point, in feature units.
double spotDistance(double x, double y, uint32_t seed) {
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  double best = 10;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const uint32_t h = hash(static_cast<uint32_t>(ix + dx), static_cast<uint32_t>(iy + dy), seed);
      const double fx = ix + dx + 0.2 + 0.6 * unit(h);
      const double fy = iy + dy + 0.2 + 0.6 * unit(h >> 7 ^ h * 31u);
      best = std::min(best, std::hypot(x - fx, y - fy));
    }
  return best;
}

}  // namespace

std::vector<uint8_t> creatureTexturePng(const CreatureTextureStyle& style) {
  const int n = style.size;
  std::vector<uint8_t> px(static_cast<size_t>(n) * n * 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double u = (x + 0.5) / n, v = (y + 0.5) / n;
      AtlasCell cell;
      double s, t;
      atlasCellAt(u, v, cell, s, t);
      s = std::clamp(s, 0.0, 1.0);
      t = std::clamp(t, 0.0, 1.0);
      // Belly: the underside cell, and the low part of the side cells (smooth step).
      double belly = 0;
      if (cell == AtlasCell::NegY) belly = 1;
      else if (cell != AtlasCell::PosY)
        belly = std::clamp((style.bellyHeight - t) / 0.08 + 0.5, 0.0, 1.0);
      Vec3 c = style.base + belly * (style.belly - style.base);
      // Markings fade out on the belly.
      double mark = 0;
      const double fs = s * style.markScale, ft = t * style.markScale;
      if (style.pattern == CreatureTextureStyle::Pattern::Spots) {
        const double d = spotDistance(fs, ft, style.seed + static_cast<uint32_t>(cell));
        mark = std::clamp((0.3 - d) / 0.06, 0.0, 1.0);
      } else if (style.pattern == CreatureTextureStyle::Pattern::Stripes) {
        const double wave = std::sin(2 * std::numbers::pi * (ft * 0.5 + 0.15 * std::sin(fs * 0.7)));
        mark = std::clamp((wave - 0.55) / 0.15, 0.0, 1.0);
      }
      c += mark * (1 - belly) * (style.mark - c);
      // A faint grid to show stretching.
      if (style.gridAlpha > 0) {
        const double gs = s * 16, gt = t * 16;
        const double ds = std::abs(gs - std::round(gs)), dt = std::abs(gt - std::round(gt));
        if (std::min(ds, dt) < 0.04) c *= 1 - style.gridAlpha;
      }
      // A little fixed-seed grain.
      c *= 0.96 + 0.08 * unit(hash(static_cast<uint32_t>(x), static_cast<uint32_t>(y), style.seed ^ 0x9e37u));
      for (int k = 0; k < 3; ++k)
        px[(static_cast<size_t>(y) * n + x) * 3 + k] =
            static_cast<uint8_t>(std::lround(std::clamp(c[k], 0.0, 1.0) * 255));
    }
  return encodePng(n, n, 3, px);
}

}  // namespace sm::builtin
