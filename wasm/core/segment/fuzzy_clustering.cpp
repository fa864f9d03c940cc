#include "segment/fuzzy_clustering.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

#include "common/error.h"

namespace sm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Dijkstra from one triangle that stops once every marked triangle is settled. Scratch arrays are
// kept between calls and reset only where touched.
class BoundedDijkstra {
 public:
  explicit BoundedDijkstra(const DualGraph& g) : g_(g), dist_(g.neighbor.size(), kInf), mark_(g.neighbor.size(), -1) {}

  // Distances from `from` to targets[i], written to out[i] (+inf if unreachable).
  void run(int from, const std::vector<int>& targets, std::vector<double>& out) {
    out.assign(targets.size(), kInf);
    search(from, targets, nullptr, kInf, &out);
  }

  // Σ_i weights[i] · Dist(from, targets[i]), or +inf as soon as it must exceed `bound` (targets
  // settle in increasing distance, so the unsettled weight times the current distance is a lower
  // bound on the rest). Unreachable targets count as +inf.
  double weightedSum(int from, const std::vector<int>& targets, const std::vector<double>& weights, double bound) {
    return search(from, targets, &weights, bound, nullptr);
  }

 private:
  double search(int from, const std::vector<int>& targets, const std::vector<double>* weights, double bound,
                std::vector<double>* out) {
    double restWeight = 0, sum = 0;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      mark_[targets[i]] = static_cast<int>(i);
      if (weights) restWeight += (*weights)[i];
    }
    std::size_t left = targets.size();
    dist_[from] = 0;
    touched_.push_back(from);
    heap_.emplace(0.0, from);
    while (!heap_.empty() && left > 0 && !(weights && restWeight <= 0)) {
      auto [d, t] = heap_.top();
      heap_.pop();
      if (d > dist_[t]) continue;
      if (weights && sum + restWeight * d > bound) break;
      if (mark_[t] >= 0) {
        const int i = mark_[t];
        mark_[t] = -1;
        --left;
        if (out) (*out)[i] = d;
        if (weights) {
          sum += (*weights)[i] * d;
          restWeight -= (*weights)[i];
        }
      }
      for (int k = 0; k < 3; ++k) {
        const int u = g_.neighbor[t][k];
        if (u < 0) continue;
        const double nd = d + g_.distance[t][k];
        if (nd < dist_[u]) {
          if (dist_[u] == kInf) touched_.push_back(u);
          dist_[u] = nd;
          heap_.emplace(nd, u);
        }
      }
    }
    const bool complete = left == 0 || (weights && restWeight <= 0);
    while (!heap_.empty()) heap_.pop();
    for (int t : touched_) dist_[t] = kInf;
    touched_.clear();
    for (int t : targets) mark_[t] = -1;
    return complete && sum <= bound ? sum : kInf;
  }

  const DualGraph& g_;
  std::vector<double> dist_;
  std::vector<int> mark_, touched_;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap_;
};

}  // namespace

FuzzyClustering fuzzyClusterKWay(const DualGraph& graph, const SparseTriangleValues& compliance, int k,
                                 const FuzzyClusteringOptions& options) {
  const int F = static_cast<int>(graph.neighbor.size());
  SM_ASSERT(compliance.triangleCount() == F, "one compliance row per triangle");
  SM_ASSERT(k >= 1, "at least one cluster");
  // Supports: per cluster its triangles and their entries in the compliance rows.
  std::vector<std::vector<int>> support(k), entry(k);
  std::vector<int> position(compliance.group.size(), -1);  // per entry, index in its cluster's support
  for (int t = 0; t < F; ++t)
    for (int i = compliance.offsets[t]; i < compliance.offsets[t + 1]; ++i) {
      const int j = compliance.group[i];
      SM_ASSERT(j >= 0 && j < k, "compliance groups are clusters 0 .. k-1");
      if (!(compliance.value[i] > 0)) continue;
      position[i] = static_cast<int>(support[j].size());
      support[j].push_back(t);
      entry[j].push_back(i);
    }

  FuzzyClustering out;
  out.representative.assign(k, -1);
  for (int j = 0; j < k; ++j) {
    double best = -1;
    for (std::size_t s = 0; s < support[j].size(); ++s)
      if (compliance.value[entry[j][s]] > best) {
        best = compliance.value[entry[j][s]];
        out.representative[j] = support[j][s];
      }
  }
  // c^γ per entry.
  std::vector<double> cg(compliance.value.size());
  for (std::size_t i = 0; i < cg.size(); ++i)
    cg[i] = compliance.value[i] > 0 ? std::pow(compliance.value[i], options.complianceExponent) : 0.0;

  BoundedDijkstra dijkstra(graph);
  std::vector<std::vector<double>> dist(k);  // per cluster, Dist(support[j][s], rep_j)
  out.probability.offsets = compliance.offsets;
  out.probability.group = compliance.group;
  out.probability.value.assign(compliance.value.size(), 0.0);
  auto probabilities = [&] {
    for (int j = 0; j < k; ++j)
      if (out.representative[j] >= 0) dijkstra.run(out.representative[j], support[j], dist[j]);
    for (int t = 0; t < F; ++t) {
      double sum = 0, plain = 0;
      for (int i = compliance.offsets[t]; i < compliance.offsets[t + 1]; ++i) {
        if (position[i] < 0) continue;
        const double d = dist[compliance.group[i]][position[i]];
        out.probability.value[i] = std::isfinite(d) ? cg[i] / (d + options.distanceOffset) : 0.0;
        sum += out.probability.value[i];
        plain += cg[i];
      }
      for (int i = compliance.offsets[t]; i < compliance.offsets[t + 1]; ++i) {
        if (position[i] < 0) continue;
        // No representative reachable: fall back on the compliance alone.
        out.probability.value[i] = sum > 0 ? out.probability.value[i] / sum : plain > 0 ? cg[i] / plain : 0.0;
      }
    }
  };
  probabilities();

  std::vector<double> weights;
  std::vector<int> order;
  for (int it = 0; it < options.maxIterations; ++it) {
    bool changed = false;
    std::vector<int> next = out.representative;
    for (int j = 0; j < k; ++j) {
      if (support[j].empty()) continue;
      const int n = static_cast<int>(support[j].size());
      auto P = [&](int s) { return out.probability.value[entry[j][s]]; };
      weights.resize(n);
      double best = 0;
      for (int s = 0; s < n; ++s) {
        weights[s] = P(s);
        if (weights[s] > 0) best += weights[s] * dist[j][s];
      }
      if (!std::isfinite(best)) best = std::numeric_limits<double>::max();
      // The `candidates` support triangles of largest P_j (ties: lower triangle index).
      order.resize(n);
      std::iota(order.begin(), order.end(), 0);
      const int m = std::min(n, options.candidates + 1);
      std::partial_sort(order.begin(), order.begin() + m, order.end(), [&](int a, int b) {
        return P(a) != P(b) ? P(a) > P(b) : support[j][a] < support[j][b];
      });
      int tried = 0;
      for (int r = 0; r < m && tried < options.candidates; ++r) {
        const int x = support[j][order[r]];
        if (x == out.representative[j]) continue;
        ++tried;
        const double c = dijkstra.weightedSum(x, support[j], weights, best);
        if (c < best * (1 - 1e-12)) {  // strictly better: ties keep the current representative
          best = c;
          next[j] = x;
        }
      }
      changed |= next[j] != out.representative[j];
    }
    out.iterations = it + 1;
    if (!changed) {
      out.converged = true;
      break;
    }
    out.representative = next;
    probabilities();
  }
  if (options.maxIterations == 0) out.converged = false;

  out.label.assign(F, -1);
  for (int t = 0; t < F; ++t) {
    double best = 0;
    for (int i = out.probability.offsets[t]; i < out.probability.offsets[t + 1]; ++i)
      if (out.probability.value[i] > best) {  // groups increase within a row: ties keep the lower
        best = out.probability.value[i];
        out.label[t] = out.probability.group[i];
      }
  }
  return out;
}

}  // namespace sm
