#include "builtin/planar_uv_atlas.h"

#include <algorithm>
#include <cmath>

namespace sm::builtin {

namespace {
constexpr double kGutter = 0.02;  // fraction of the unit square around every cell
constexpr double kCellW = 1.0 / 3.0, kCellH = 0.5;
}  // namespace

Vec2f atlasUV(AtlasCell cell, double s, double t) {
  const int c = static_cast<int>(cell);
  const int col = c / 2, row = c % 2;
  const double u = col * kCellW + kGutter + s * (kCellW - 2 * kGutter);
  const double v = row * kCellH + kGutter + (1.0 - t) * (kCellH - 2 * kGutter);
  return Vec2f(static_cast<float>(u), static_cast<float>(v));
}

bool atlasCellAt(double u, double v, AtlasCell& cell, double& s, double& t) {
  const int col = std::clamp(static_cast<int>(u / kCellW), 0, 2);
  const int row = std::clamp(static_cast<int>(v / kCellH), 0, 1);
  cell = static_cast<AtlasCell>(col * 2 + row);
  s = (u - col * kCellW - kGutter) / (kCellW - 2 * kGutter);
  t = 1.0 - (v - row * kCellH - kGutter) / (kCellH - 2 * kGutter);
  return s >= 0 && s <= 1 && t >= 0 && t <= 1;
}

std::vector<Vec2f> planarAtlasUVs(const std::vector<Vec3>& positions,
                                  const std::vector<std::array<int, 3>>& triangles) {
  Vec3 lo = positions[0], hi = positions[0];
  for (const Vec3& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = std::max((hi - lo).maxCoeff(), 1e-9);
  const Vec3 centre = 0.5 * (lo + hi);
  // Cell-local coordinates centred in the cell: every axis fits since extent is the largest.
  auto local = [&](double x, double c) { return 0.5 + (x - c) / extent; };
  std::vector<Vec2f> uv;
  uv.reserve(3 * triangles.size());
  for (const auto& tri : triangles) {
    const Vec3 n = (positions[tri[1]] - positions[tri[0]]).cross(positions[tri[2]] - positions[tri[0]]);
    int axis = 0;
    n.cwiseAbs().maxCoeff(&axis);
    const bool pos = n[axis] >= 0;
    const AtlasCell cell = static_cast<AtlasCell>(axis * 2 + (pos ? 0 : 1));
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = positions[tri[k]];
      double s, t;
      if (axis == 1) {
        s = local(p.x(), centre.x());
        t = local(p.z(), centre.z());
      } else {
        // Seen from outside, so the texture is not mirrored.
        const double across = axis == 0 ? (pos ? -p.z() : p.z()) : (pos ? p.x() : -p.x());
        const double c = axis == 0 ? (pos ? -centre.z() : centre.z()) : (pos ? centre.x() : -centre.x());
        s = local(across, c);
        t = (p.y() - lo.y()) / extent;
      }
      uv.push_back(atlasUV(cell, s, t));
    }
  }
  return uv;
}

}  // namespace sm::builtin
