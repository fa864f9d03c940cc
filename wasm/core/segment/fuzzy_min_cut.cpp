#include "segment/fuzzy_min_cut.h"

#include <cmath>

#include "common/error.h"
#include "segment/push_relabel.h"

namespace sm {

FuzzyCut minCutInFuzzyRegion(const FuzzyCutInput& in, const FuzzyCutOptions& options) {
  const Mesh& mesh = *in.mesh;
  const DualGraph& g = *in.graph;
  const auto& avail = *in.available;
  const auto& q = *in.childProbability;
  const auto& f = *in.field;
  const int F = mesh.triangleCount();
  SM_ASSERT(static_cast<int>(avail.size()) == F && static_cast<int>(q.size()) == F &&
                static_cast<int>(in.crossingDistance->size()) == F && static_cast<int>(g.neighbor.size()) == F,
            "one entry per triangle");
  FuzzyCut out;
  out.fuzzy.assign(F, 0);
  out.childSide.assign(F, 0);
  std::vector<int> node(F, -1);
  int n = 0;
  for (int t = 0; t < F; ++t) {
    if (!avail[t]) continue;
    const auto& tri = mesh.triangles[t];
    const bool byWeight = f[tri[0]] + f[tri[1]] + f[tri[2]] > 0;
    const bool byProbability = q[t] > 0.5;
    const bool fuzzy = std::abs(2 * q[t] - 1) <= options.epsilon || (*in.crossingDistance)[t] <= options.crossingRadius ||
                       byWeight != byProbability;
    if (fuzzy) {
      out.fuzzy[t] = 1;
      node[t] = n++;
    } else {
      out.childSide[t] = byProbability;
    }
  }
  out.fuzzyTriangles = n;
  if (n == 0) {
    out.solved = true;
    return out;
  }
  auto mean = [&](int x) {
    const auto& r = mesh.triangles[x];
    return (f[r[0]] + f[r[1]] + f[r[2]]) / 3;
  };
  const int S = n, T = n + 1;
  PushRelabel flow(n + 2);
  bool toSource = false, toSink = false;
  double total = 0;  // of every capacity added: more than any cut can pay
  for (int t = 0; t < F; ++t) {
    if (node[t] < 0) continue;
    for (int k = 0; k < 3; ++k) {
      const int u = g.neighbor[t][k];
      if (u < 0 || (node[u] >= 0 && u < t)) continue;  // each fuzzy-fuzzy arc once
      const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      const double length = (mesh.positions[a] - mesh.positions[b]).norm();
      const double ang = g.meanAngular > 0 ? g.angular[t][k] / g.meanAngular : 0.0;
      const double cap = length / (1 + options.crease * ang) * (options.crossingFloor + 0.5 * std::abs(mean(t) + mean(u)));
      total += cap;
      if (node[u] >= 0) {
        flow.addEdge(node[t], node[u], cap, cap);
      } else if (avail[u] && out.childSide[u]) {
        flow.addEdge(S, node[t], cap);
        toSource = true;
      } else {
        flow.addEdge(node[t], T, cap);
        toSink = true;
      }
    }
  }
  if (in.childCore) {
    for (int t = 0; t < F; ++t) {
      if (node[t] < 0 || !(*in.childCore)[t]) continue;
      if (mean(t) <= 0) continue;
      flow.addEdge(S, node[t], 2 * total + 1);
      toSource = true;
    }
  }
  if (!toSource || !toSink) return out;  // solved = false
  out.cutCapacity = flow.solve(S, T);
  for (int t = 0; t < F; ++t)
    if (node[t] >= 0) out.childSide[t] = flow.sourceSide(node[t]);
  out.solved = true;
  return out;
}

}  // namespace sm
