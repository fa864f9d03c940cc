#include "segment/segment_tree.h"

#include <algorithm>
#include <map>

#include "common/error.h"

namespace sm {

SegmentTree decideSegmentTree(const Skeleton& skeleton, const Mesh& mesh,
                              const std::vector<int>& largestJoint,
                              const std::vector<std::array<int, 3>>& neighbors, double keepShare) {
  const int J = static_cast<int>(skeleton.joints.size());
  const int F = mesh.triangleCount();
  std::vector<int> owned(J, 0);
  for (int t = 0; t < F; ++t)
    if (largestJoint[t] >= 0) ++owned[largestJoint[t]];

  SegmentTree tree;
  std::vector<int> segOfOwner(J, -1);
  // Root segment: the main root if it owns, otherwise the owning top joint under it with most
  // triangles, otherwise the owning joint with most triangles.
  const int mainRoot = skeleton.mainRoot();
  auto nearestOwner = [&](int j) {  // nearest owning ancestor-or-self
    for (int p = j; p >= 0; p = skeleton.joints[p].parent)
      if (owned[p]) return p;
    return -1;
  };
  int rootJoint = -1;
  for (int j = 0; j < J; ++j) {
    const int pj = skeleton.joints[j].parent;
    if (!owned[j] || (pj >= 0 && nearestOwner(pj) >= 0))
      continue;  // not a top owner
    const bool underMain = j == mainRoot || skeleton.isAncestor(mainRoot, j);
    const bool bestUnderMain = rootJoint >= 0 && (rootJoint == mainRoot || skeleton.isAncestor(mainRoot, rootJoint));
    if (rootJoint < 0 || (underMain && !bestUnderMain) ||
        (underMain == bestUnderMain && owned[j] > owned[rootJoint]))
      rootJoint = j;
  }
  if (rootJoint < 0) throw InputError("no joint owns any triangle (the skin weights are empty)");
  tree.joint.push_back(rootJoint);
  segOfOwner[rootJoint] = 0;
  for (int j = 0; j < J; ++j)
    if (owned[j] && j != rootJoint) {
      segOfOwner[j] = static_cast<int>(tree.joint.size());
      tree.joint.push_back(j);
    }
  const int S = static_cast<int>(tree.joint.size());
  tree.jointSegment.assign(J, 0);
  for (int j = 0; j < J; ++j) {
    const int o = nearestOwner(j);
    tree.jointSegment[j] = o >= 0 ? segOfOwner[o] : 0;
  }
  // Contracted skeleton parent of every segment (-1: a top owner).
  std::vector<int> skeletonParent(S, -1);
  for (int s = 1; s < S; ++s) {
    const int p = skeleton.joints[tree.joint[s]].parent;
    const int o = p >= 0 ? nearestOwner(p) : -1;
    skeletonParent[s] = o >= 0 ? segOfOwner[o] : -1;
  }
  tree.triangleLabel.assign(F, 0);
  for (int t = 0; t < F; ++t)
    tree.triangleLabel[t] = largestJoint[t] >= 0 ? segOfOwner[largestJoint[t]] : 0;

  // Contact lengths between labels.
  std::vector<std::map<int, double>> contact(S);
  for (int t = 0; t < F; ++t)
    for (int k = 0; k < 3; ++k) {
      const int u = neighbors[t][k];
      if (u < 0 || tree.triangleLabel[u] == tree.triangleLabel[t]) continue;
      const double len = (mesh.positions[mesh.triangles[t][k]] - mesh.positions[mesh.triangles[t][(k + 1) % 3]]).norm();
      contact[tree.triangleLabel[t]][tree.triangleLabel[u]] += 0.5 * len;  // each edge seen twice
    }

  tree.parent = skeletonParent;
  tree.parent[0] = -1;
  for (int s = 1; s < S; ++s)
    if (tree.parent[s] < 0) tree.parent[s] = 0;  // provisional
  auto isInSubtree = [&](int x, int s) {  // x == s or x below s
    for (int p = x; p >= 0; p = tree.parent[p])
      if (p == s) return true;
    return false;
  };
  // Depth order (skeleton order of segments is fine: decisions look at the current tree).
  for (int s = 1; s < S; ++s) {
    int best = -1;
    double bestLen = 0;
    for (auto [o, len] : contact[s])
      if (!isInSubtree(o, s) && len > bestLen) {
        best = o;
        bestLen = len;
      }
    const int sp = skeletonParent[s];
    const double parentLen = sp >= 0 && contact[s].count(sp) ? contact[s].at(sp) : 0;
    std::string reason;
    int target = -1;
    if (sp < 0) {
      target = best >= 0 ? best : 0;
      reason = "its joint is a skeleton root other than the main root; hung under the segment it touches most";
    } else if (best >= 0 && best != sp && parentLen < keepShare * bestLen) {
      target = best;
      reason = parentLen == 0 ? "it does not touch its skeleton parent's part; hung under the segment it touches most"
                              : "it touches another segment much more than its skeleton parent's part";
    }
    if (target < 0 || (target == tree.parent[s] && sp >= 0)) continue;
    tree.parent[s] = target;
    tree.reparented.push_back({tree.joint[s], sp >= 0 ? tree.joint[sp] : -1, tree.joint[target], reason});
  }
  return tree;
}

}  // namespace sm
