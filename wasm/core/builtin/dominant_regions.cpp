#include "builtin/dominant_regions.h"

#include <algorithm>
#include <map>
#include <numeric>

#include "mesh/disjoint_sets.h"

namespace sm::builtin {

namespace {

// Makes joint j dominant at vertex v (see the header).
void promote(SkinWeights& skin, int v, int j) {
  const int b = skin.offsets[v], e = skin.offsets[v + 1];
  std::vector<std::pair<float, int>> row;
  for (int i = b; i < e; ++i) row.push_back({skin.weights[i], skin.joints[i]});
  auto it = std::find_if(row.begin(), row.end(), [j](const auto& x) { return x.second == j; });
  if (it == row.end()) {
    row.back() = {0.0f, j};  // replace the weakest influence
    it = row.end() - 1;
  }
  it->first = row.front().first * 1.05f + 1e-3f;
  float sum = 0;
  for (const auto& x : row) sum += x.first;
  for (auto& x : row) x.first /= sum;
  std::sort(row.begin(), row.end(), [](const auto& x, const auto& y) {
    return x.first != y.first ? x.first > y.first : x.second < y.second;
  });
  for (int i = b; i < e; ++i) {
    skin.weights[i] = row[i - b].first;
    skin.joints[i] = row[i - b].second;
  }
}

}  // namespace

int connectDominantRegions(const std::vector<std::array<int, 3>>& triangles, int vertexCount,
                           SkinWeights& skin, int rounds) {
  int changed = 0;
  for (int round = 0; round < rounds; ++round) {
    std::vector<int> dom(vertexCount);
    for (int v = 0; v < vertexCount; ++v) dom[v] = skin.joints[skin.offsets[v]];
    DisjointSets sets(vertexCount);
    for (const auto& t : triangles)
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        if (dom[a] == dom[b]) {
          sets.unite(a, b);
        }
      }
    std::vector<int> size(vertexCount, 0);
    for (int v = 0; v < vertexCount; ++v) ++size[sets.find(v)];
    // Largest patch of every joint (ties: lowest root).
    std::map<int, int> best;  // joint -> root
    for (int v = 0; v < vertexCount; ++v) {
      const int r = sets.find(v);
      auto it = best.find(dom[v]);
      if (it == best.end() || size[r] > size[it->second] ||
          (size[r] == size[it->second] && r < it->second))
        best[dom[v]] = r;
    }
    // Votes of the surrounding vertices for every stray patch.
    std::map<int, std::map<int, int>> votes;  // stray root -> joint -> count
    for (const auto& t : triangles)
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        if (dom[a] == dom[b]) continue;
        for (int s : {a, b}) {
          const int o = s == a ? b : a;
          const int r = sets.find(s);
          if (best[dom[s]] != r) ++votes[r][dom[o]];
        }
      }
    if (votes.empty()) break;
    std::map<int, int> target;  // stray root -> joint
    for (const auto& [root, count] : votes) {
      int j = -1, n = -1;
      for (const auto& [joint, c] : count)
        if (c > n) {
          j = joint;
          n = c;
        }
      target[root] = j;
    }
    for (int v = 0; v < vertexCount; ++v) {
      auto it = target.find(sets.find(v));
      if (it == target.end()) continue;
      promote(skin, v, it->second);
      ++changed;
    }
  }
  return changed;
}

}  // namespace sm::builtin
