#include "mesh/weld.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace sm {
namespace {

struct CellKey {
  int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    uint64_t h = static_cast<uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

double boundingBoxDiagonal(const std::vector<Vec3>& points) {
  if (points.empty()) return 0.0;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

std::vector<int> weldPoints(const std::vector<Vec3>& points, double tolerance, int* uniqueCount) {
  std::vector<int> map(points.size());
  std::vector<int> representative;  // unique index -> point index
  if (!(tolerance > 0)) tolerance = 1e-300;
  const double cell = tolerance;
  std::unordered_map<CellKey, std::vector<int>, CellHash> grid;
  grid.reserve(points.size());
  const double tol2 = tolerance * tolerance;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    CellKey c{static_cast<int64_t>(std::floor(p.x() / cell)),
              static_cast<int64_t>(std::floor(p.y() / cell)),
              static_cast<int64_t>(std::floor(p.z() / cell))};
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find({c.x + dx, c.y + dy, c.z + dz});
          if (it == grid.end()) continue;
          for (int u : it->second)
            if ((points[representative[u]] - p).squaredNorm() <= tol2) {
              found = u;
              break;
            }
        }
    if (found < 0) {
      found = static_cast<int>(representative.size());
      representative.push_back(static_cast<int>(i));
      grid[c].push_back(found);
    }
    map[i] = found;
  }
  if (uniqueCount) *uniqueCount = static_cast<int>(representative.size());
  return map;
}

}  // namespace sm
