#include "builtin/largest_piece.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

#include "mesh/disjoint_sets.h"

namespace sm::builtin {

int keepLargestPiece(TriangleSoup& soup) {
  const int F = static_cast<int>(soup.triangles.size());
  if (F == 0) return 0;
  // Pair up the directed half-edges (a,b) and (b,a) by sorting.
  std::vector<std::array<int64_t, 2>> half;  // key, triangle
  half.reserve(3 * F);
  const int64_t V = static_cast<int64_t>(soup.positions.size());
  for (int t = 0; t < F; ++t)
    for (int k = 0; k < 3; ++k) {
      const int64_t a = soup.triangles[t][k], b = soup.triangles[t][(k + 1) % 3];
      half.push_back({std::min(a, b) * V + std::max(a, b), t});
    }
  std::sort(half.begin(), half.end());
  DisjointSets sets(F);
  for (size_t i = 0; i + 1 < half.size(); ++i)
    if (half[i][0] == half[i + 1][0]) {
      sets.unite(static_cast<int>(half[i][1]), static_cast<int>(half[i + 1][1]));
    }
  std::vector<int> size(F, 0);
  for (int t = 0; t < F; ++t) ++size[sets.find(t)];
  int best = 0;
  for (int t = 0; t < F; ++t)
    if (size[t] > size[best]) best = t;

  std::vector<int> remap(soup.positions.size(), -1);
  TriangleSoup kept;
  for (int t = 0; t < F; ++t) {
    if (sets.find(t) != best) continue;
    std::array<int, 3> tri;
    for (int k = 0; k < 3; ++k) {
      int& r = remap[soup.triangles[t][k]];
      if (r < 0) {
        r = static_cast<int>(kept.positions.size());
        kept.positions.push_back(soup.positions[soup.triangles[t][k]]);
      }
      tri[k] = r;
    }
    kept.triangles.push_back(tri);
  }
  const int dropped = F - static_cast<int>(kept.triangles.size());
  soup = std::move(kept);
  return dropped;
}

}  // namespace sm::builtin
