#include "character/character.h"

#include <algorithm>

namespace sm {

std::string Skeleton::jointName(int j) const {
  const Node& n = nodes[joints[j].node];
  if (!n.name.empty()) return n.name;
  return "#" + std::to_string(n.sourceIndex >= 0 ? n.sourceIndex : joints[j].node);
}

int Skeleton::jointByName(const std::string& name) const {
  for (int j = 0; j < static_cast<int>(joints.size()); ++j)
    if (jointName(j) == name) return j;
  return -1;
}

std::vector<int> Skeleton::roots() const {
  std::vector<int> r;
  for (int j = 0; j < static_cast<int>(joints.size()); ++j)
    if (joints[j].parent < 0) r.push_back(j);
  return r;
}

std::vector<std::vector<int>> Skeleton::children() const {
  std::vector<std::vector<int>> c(joints.size());
  for (int j = 0; j < static_cast<int>(joints.size()); ++j)
    if (joints[j].parent >= 0) c[joints[j].parent].push_back(j);
  return c;
}

int Skeleton::mainRoot() const {
  std::vector<int> size(joints.size(), 1);
  // Joints are not necessarily in topological order: accumulate along parent chains.
  for (int j = 0; j < static_cast<int>(joints.size()); ++j)
    for (int p = joints[j].parent; p >= 0; p = joints[p].parent) ++size[p];
  int best = -1;
  for (int r : roots())
    if (best < 0 || size[r] > size[best]) best = r;
  return best;
}

bool Skeleton::isAncestor(int a, int b) const {
  for (int p = joints[b].parent; p >= 0; p = joints[p].parent)
    if (p == a) return true;
  return false;
}

float SkinWeights::weight(int v, int j) const {
  for (int i = offsets[v]; i < offsets[v + 1]; ++i)
    if (joints[i] == j) return weights[i];
  return 0.0f;
}

Character Character::copy() const {
  Character c;
  c.name = name;
  c.mesh = mesh;
  c.skin = skin;
  c.skeleton = skeleton;
  c.clips = clips;
  c.materials = materials;
  c.textures = textures;
  c.images = images;
  c.accessories = accessories;
  c.report = report;
  return c;
}

void appendBlendedSkinRow(SkinWeights& skin, int a, int b, double s) {
  std::vector<std::pair<int, float>> row;
  auto add = [&](int v, double f) {
    for (int i = skin.offsets[v]; i < skin.offsets[v + 1]; ++i) {
      auto it = std::find_if(row.begin(), row.end(), [&](auto& p) { return p.first == skin.joints[i]; });
      const float w = static_cast<float>(f * skin.weights[i]);
      if (it == row.end()) row.emplace_back(skin.joints[i], w);
      else it->second += w;
    }
  };
  add(a, 1 - s);
  add(b, s);
  std::erase_if(row, [](auto& p) { return p.second <= 0.0f; });
  std::sort(row.begin(), row.end(), [](auto& x, auto& y) {
    return x.second != y.second ? x.second > y.second : x.first < y.first;
  });
  for (auto [j, w] : row) {
    skin.joints.push_back(j);
    skin.weights.push_back(w);
  }
  skin.offsets.push_back(static_cast<int>(skin.joints.size()));
}


}  // namespace sm
