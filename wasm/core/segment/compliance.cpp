#include "segment/compliance.h"

#include <algorithm>

namespace sm {

std::vector<std::pair<int, double>> triangleCompliance(const Mesh& mesh, const SkinWeights& skin, int t) {
  std::vector<std::pair<int, double>> c;
  for (int k = 0; k < 3; ++k) {
    const int v = mesh.triangles[t][k];
    for (int i = skin.offsets[v]; i < skin.offsets[v + 1]; ++i) {
      auto it = std::find_if(c.begin(), c.end(), [&](auto& p) { return p.first == skin.joints[i]; });
      if (it == c.end()) c.emplace_back(skin.joints[i], skin.weights[i]);
      else it->second += skin.weights[i];
    }
  }
  std::sort(c.begin(), c.end(), [](auto& a, auto& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  return c;
}

std::vector<int> largestComplianceJoints(const Mesh& mesh, const SkinWeights& skin) {
  std::vector<int> label(mesh.triangleCount(), -1);
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    auto c = triangleCompliance(mesh, skin, t);
    if (!c.empty()) label[t] = c.front().first;
  }
  return label;
}

double SparseTriangleValues::at(int t, int g) const {
  for (int i = offsets[t]; i < offsets[t + 1]; ++i)
    if (group[i] == g) return value[i];
  return 0.0;
}

SparseTriangleValues groupCompliance(const Mesh& mesh, const SkinWeights& skin, const std::vector<int>& jointGroup) {
  SparseTriangleValues out;
  out.offsets.reserve(mesh.triangleCount() + 1);
  std::vector<std::pair<int, double>> row;
  for (int t = 0; t < mesh.triangleCount(); ++t) {
    row.clear();
    for (auto [j, c] : triangleCompliance(mesh, skin, t)) {
      const int g = jointGroup[j];
      auto it = std::find_if(row.begin(), row.end(), [&](auto& p) { return p.first == g; });
      if (it == row.end()) row.emplace_back(g, c);
      else it->second += c;
    }
    std::sort(row.begin(), row.end());
    for (auto [g, c] : row)
      if (c > 0) {
        out.group.push_back(g);
        out.value.push_back(c);
      }
    out.offsets.push_back(static_cast<int>(out.group.size()));
  }
  return out;
}

std::vector<double> groupWeight(const SkinWeights& skin, int vertexCount, const std::vector<uint8_t>& group) {
  std::vector<double> w(vertexCount, 0.0);
  for (int v = 0; v < vertexCount; ++v)
    for (int i = skin.offsets[v]; i < skin.offsets[v + 1]; ++i)
      if (group[skin.joints[i]]) w[v] += skin.weights[i];
  return w;
}

}  // namespace sm
