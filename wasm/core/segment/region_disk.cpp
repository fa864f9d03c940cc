#include "segment/region_disk.h"

#include <algorithm>

namespace sm {
namespace {

// Edge-connected components of the triangles with in[t] set; -1 elsewhere.
int components(const std::vector<std::array<int, 3>>& neighbors, const std::vector<uint8_t>& in,
               std::vector<int>& comp) {
  const int F = static_cast<int>(in.size());
  comp.assign(F, -1);
  int n = 0;
  std::vector<int> stack;
  for (int s = 0; s < F; ++s) {
    if (!in[s] || comp[s] >= 0) continue;
    comp[s] = n;
    stack.push_back(s);
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int u : neighbors[t])
        if (u >= 0 && in[u] && comp[u] < 0) {
          comp[u] = n;
          stack.push_back(u);
        }
    }
    ++n;
  }
  return n;
}

}  // namespace

std::vector<uint8_t> extractDisk(const DiskInput& in) {
  const auto& tris = *in.triangles;
  const auto& nb = *in.neighbors;
  const int F = static_cast<int>(tris.size());
  const std::vector<uint8_t> none(F, 0);
  // Border vertices of the available region.
  std::vector<uint8_t> usedAvail(in.vertexCount, 0), usedOther(in.vertexCount, 0), border(in.vertexCount, 0);
  bool allAvailable = true;
  for (int t = 0; t < F; ++t) {
    for (int v : tris[t]) (in.available[t] ? usedAvail : usedOther)[v] = 1;
    allAvailable &= in.available[t] != 0;
  }
  for (int v = 0; v < in.vertexCount; ++v) border[v] = usedAvail[v] && usedOther[v];
  auto touchesBorder = [&](int t) { return border[tris[t][0]] || border[tris[t][1]] || border[tris[t][2]]; };

  std::vector<uint8_t> cand(F, 0);
  for (int t = 0; t < F; ++t) cand[t] = in.candidate[t] && in.available[t];
  std::vector<int> comp, ccomp;
  for (int round = 0; round < in.maxRounds; ++round) {
    for (int t = 0; t < F; ++t)
      if (cand[t] && touchesBorder(t)) cand[t] = 0;
    const int n = components(nb, cand, comp);
    if (n == 0) return none;
    std::vector<double> score(n, 0.0);
    std::vector<int> size(n, 0);
    for (int t = 0; t < F; ++t)
      if (comp[t] >= 0) {
        score[comp[t]] += in.seedScore[t];
        ++size[comp[t]];
      }
    int best = 0;
    for (int c = 1; c < n; ++c)
      if (score[c] > score[best] || (score[c] == score[best] && size[c] > size[best])) best = c;
    std::vector<uint8_t> region(F, 0), rest(F, 0);
    for (int t = 0; t < F; ++t) {
      region[t] = comp[t] == best;
      rest[t] = !region[t];
    }
    // Complement pieces: the outside ones keep, the others are holes and are filled.
    const int m = components(nb, rest, ccomp);
    if (m == 0) return none;  // the candidate covers the whole surface
    std::vector<uint8_t> outside(m, 0);
    std::vector<double> oscore(m, 0.0);
    for (int t = 0; t < F; ++t)
      if (ccomp[t] >= 0) {
        if (!in.available[t] || touchesBorder(t)) outside[ccomp[t]] = 1;
        oscore[ccomp[t]] += in.outsideScore[t];
      }
    int mainOutside = -1;
    for (int c = 0; c < m; ++c)
      if ((allAvailable || outside[c]) && (mainOutside < 0 || oscore[c] > oscore[mainOutside])) mainOutside = c;
    if (allAvailable) outside[mainOutside] = 1;
    for (int t = 0; t < F; ++t)
      if (ccomp[t] >= 0 && !outside[ccomp[t]]) region[t] = 1;
    // Faults: another outside piece (R would have a second loop), border contact, pinches.
    std::vector<uint8_t> bad(F, 0), nearOtherOutside(in.vertexCount, 0);
    bool anyBad = false;
    for (int t = 0; t < F; ++t)
      if (ccomp[t] >= 0 && outside[ccomp[t]] && ccomp[t] != mainOutside)
        for (int v : tris[t]) nearOtherOutside[v] = 1;
    std::vector<int> outgoing(in.vertexCount, 0);
    for (int t = 0; t < F; ++t) {
      if (!region[t]) continue;
      for (int k = 0; k < 3; ++k) {
        const int u = nb[t][k];
        if (u < 0 || !region[u]) ++outgoing[tris[t][k]];
      }
    }
    for (int t = 0; t < F; ++t) {
      if (!region[t]) continue;
      bool b = touchesBorder(t);
      for (int v : tris[t]) b = b || nearOtherOutside[v] || outgoing[v] > 1;
      if (b) {
        bad[t] = 1;
        anyBad = true;
      }
    }
    if (!anyBad) return region;
    for (int t = 0; t < F; ++t) cand[t] = region[t] && !bad[t];
  }
  return none;
}

}  // namespace sm
