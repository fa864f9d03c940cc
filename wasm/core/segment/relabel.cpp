#include "segment/relabel.h"

namespace sm {
namespace {

bool isProperAncestor(const std::vector<int>& parent, int a, int b) {
  for (int p = parent[b]; p >= 0; p = parent[p])
    if (p == a) return true;
  return false;
}

// Makes `next` (one pass's result, computed from the old labelling) the labelling and returns
// how many triangles changed.
int adoptLabels(std::vector<int>& next, std::vector<int>& labels) {
  int changed = 0;
  for (std::size_t t = 0; t < labels.size(); ++t) changed += next[t] != labels[t];
  labels.swap(next);
  return changed;
}

}  // namespace

LabelRelation labelRelation(const std::vector<int>& parent, int a, int b) {
  if (a == b) return LabelRelation::Same;
  if (parent[b] == a || parent[a] == b) return LabelRelation::ParentChild;
  if (isProperAncestor(parent, a, b)) return LabelRelation::Descendant;
  if (isProperAncestor(parent, b, a)) return LabelRelation::Ancestor;
  return LabelRelation::Sibling;
}

int ancestorChild(const std::vector<int>& parent, int a, int b) {
  int c = b;
  while (c >= 0 && parent[c] != a) c = parent[c];
  return c;
}

int nearestCommonAncestor(const std::vector<int>& parent, int a, int b) {
  for (int x = a; x >= 0; x = parent[x])
    if (x == b || isProperAncestor(parent, x, b)) return x;
  return -1;
}

int fixAncestral(const std::vector<std::array<int, 3>>& neighbors, const std::vector<int>& parent,
                 std::vector<int>& labels) {
  std::vector<int> next = labels;
  for (std::size_t t1 = 0; t1 < labels.size(); ++t1)
    for (int k = 0; k < 3; ++k) {
      const int t2 = neighbors[t1][k];
      if (t2 < 0) continue;
      if (labelRelation(parent, labels[t1], labels[t2]) == LabelRelation::Descendant) {
        next[t1] = next[t2] = ancestorChild(parent, labels[t1], labels[t2]);
        break;
      }
    }
  return adoptLabels(next, labels);
}

int fixInosculation(const std::vector<std::array<int, 3>>& neighbors, const std::vector<int>& parent,
                    std::vector<int>& labels) {
  std::vector<int> next = labels;
  for (std::size_t t1 = 0; t1 < labels.size(); ++t1)
    for (int k = 0; k < 3; ++k) {
      const int t2 = neighbors[t1][k];
      if (t2 < 0) continue;
      if (labelRelation(parent, labels[t1], labels[t2]) == LabelRelation::Sibling) {
        const int nca = nearestCommonAncestor(parent, labels[t1], labels[t2]);
        if (nca >= 0) next[t1] = nca;
        break;
      }
    }
  return adoptLabels(next, labels);
}

int relabelUntilValid(const std::vector<std::array<int, 3>>& neighbors, const std::vector<int>& parent,
                      std::vector<int>& labels, int maxPasses) {
  int passes = 0;
  while (passes < maxPasses) {
    ++passes;
    const int a = fixAncestral(neighbors, parent, labels);
    const int b = fixInosculation(neighbors, parent, labels);
    if (a == 0 && b == 0) break;
  }
  return passes;
}

}  // namespace sm
