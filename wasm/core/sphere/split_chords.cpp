#include "sphere/split_chords.h"

#include <algorithm>
#include <map>
#include <set>
#include <type_traits>

#include "common/error.h"

namespace sm {

int splitEdgeAtMidpoint(Mesh& mesh, SkinWeights& skin, int a, int b,
                        const std::vector<std::vector<int>*>& perTriangle) {
  const int m = mesh.vertexCount();
  mesh.positions.push_back(0.5 * (mesh.positions[a] + mesh.positions[b]));
  appendBlendedSkinRow(skin, a, b, 0.5);
  const int F = mesh.triangleCount();
  int found = 0;
  for (int t = 0; t < F; ++t) {
    const auto tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int p = tri[k], q = tri[(k + 1) % 3];
      if (!((p == a && q == b) || (p == b && q == a))) continue;
      ++found;
      // Triangle (p, q, r) -> (p, m, r) in place and (m, q, r) appended.
      const int i = k, j = (k + 1) % 3, r = (k + 2) % 3;
      auto mid = [&](auto& corners) {
        auto x = corners[3 * t + i], y = corners[3 * t + j];
        return decltype(x)(0.5f * (x + y));
      };
      auto copyCorners = [&](auto& corners) {
        if (corners.empty()) return;
        const auto cm = mid(corners);
        const auto cq = corners[3 * t + j], cr = corners[3 * t + r];
        corners[3 * t + j] = cm;
        // New triangle corners in order (m, q, r) rotated to match (tri order with p -> m).
        std::array<std::decay_t<decltype(cm)>, 3> n;
        n[i] = cm;
        n[j] = cq;
        n[r] = cr;
        for (auto& c : n) corners.push_back(c);
      };
      copyCorners(mesh.cornerNormals);
      copyCorners(mesh.cornerUVs);
      copyCorners(mesh.cornerColors);
      std::array<int, 3> second = tri;
      second[i] = m;
      mesh.triangles[t][j] = m;
      mesh.triangles.push_back(second);
      if (!mesh.triangleMaterial.empty()) mesh.triangleMaterial.push_back(mesh.triangleMaterial[t]);
      for (auto* d : perTriangle) d->push_back((*d)[t]);
      break;
    }
  }
  SM_ASSERT(found == 2, "split edge must have exactly two triangles");
  return m;
}

int splitChords(Segmentation& seg) {
  int split = 0;
  for (std::size_t s = 1; s < seg.segments.size(); ++s) {
    const Segment& segment = seg.segments[s];
    if (segment.boundaries.empty()) continue;
    const std::vector<int>& loop = segment.boundaries[0].vertices;
    std::map<int, int> position;
    for (std::size_t i = 0; i < loop.size(); ++i) position[loop[i]] = static_cast<int>(i);
    const int n = static_cast<int>(loop.size());
    std::set<std::pair<int, int>> chords;
    for (int t = 0; t < seg.mesh.triangleCount(); ++t) {
      if (seg.triangleSegment[t] != static_cast<int>(s)) continue;
      for (int k = 0; k < 3; ++k) {
        const int a = seg.mesh.triangles[t][k], b = seg.mesh.triangles[t][(k + 1) % 3];
        auto ia = position.find(a), ib = position.find(b);
        if (ia == position.end() || ib == position.end()) continue;
        const int d = (ib->second - ia->second + n) % n;
        if (d != 1 && d != n - 1) chords.insert(std::minmax(a, b));
      }
    }
    for (auto [a, b] : chords) {
      splitEdgeAtMidpoint(seg.mesh, seg.skin, a, b, {&seg.triangleSegment, &seg.sourceTriangle});
      ++split;
    }
  }
  return split;
}

}  // namespace sm
