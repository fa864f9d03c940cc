#include "segment/push_relabel.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "common/error.h"

namespace sm {

PushRelabel::PushRelabel(int nodeCount) : n_(nodeCount), head_(nodeCount, -1) {
  SM_ASSERT(nodeCount >= 2, "a flow network needs a source and a sink");
}

int PushRelabel::addEdge(int from, int to, double capacity, double reverseCapacity) {
  SM_ASSERT(from >= 0 && from < n_ && to >= 0 && to < n_ && from != to, "arc between two distinct nodes");
  SM_ASSERT(capacity >= 0 && reverseCapacity >= 0 && std::isfinite(capacity) && std::isfinite(reverseCapacity),
            "capacities are finite and >= 0");
  const int a = static_cast<int>(to_.size());
  for (auto [u, v, c] : {std::tuple{from, to, capacity}, std::tuple{to, from, reverseCapacity}}) {
    to_.push_back(v);
    capacity_.push_back(c);
    next_.push_back(head_[u]);
    head_[u] = static_cast<int>(to_.size()) - 1;
  }
  return a;
}

void PushRelabel::globalRelabel(int source, int sink) {
  // Exact distance to the sink in the residual network: a node v gets d(v) = 1 + d(w) over arcs
  // v -> w with residual > 0, i.e. a backward search along reverse arcs w -> v.
  std::fill(height_.begin(), height_.end(), n_);
  std::fill(count_.begin(), count_.end(), 0);
  std::vector<int> queue{sink};
  height_[sink] = 0;
  for (std::size_t i = 0; i < queue.size(); ++i) {
    const int w = queue[i];
    for (int k = start_[w]; k < start_[w + 1]; ++k) {
      const int a = arcs_[k];       // w -> v
      const int v = to_[a];
      if (v == source || height_[v] < n_ || residual_[a ^ 1] <= 0) continue;  // need v -> w residual
      height_[v] = height_[w] + 1;
      queue.push_back(v);
    }
  }
  height_[source] = n_;
  for (int v = 0; v < n_; ++v) {
    if (height_[v] < n_) ++count_[height_[v]];
    current_[v] = start_[v];
  }
}

double PushRelabel::solve(int source, int sink) {
  SM_ASSERT(source != sink && source >= 0 && sink >= 0 && source < n_ && sink < n_, "distinct source and sink");
  // CSR of the arcs.
  const int m = static_cast<int>(to_.size());
  start_.assign(n_ + 1, 0);
  for (int v = 0; v < n_; ++v)
    for (int a = head_[v]; a >= 0; a = next_[a]) ++start_[v + 1];
  for (int v = 0; v < n_; ++v) start_[v + 1] += start_[v];
  arcs_.assign(m, 0);
  {
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (int v = 0; v < n_; ++v)
      for (int a = head_[v]; a >= 0; a = next_[a]) arcs_[fill[v]++] = a;
  }
  residual_ = capacity_;
  excess_.assign(n_, 0.0);
  height_.assign(n_, 0);
  current_.assign(n_, 0);
  count_.assign(n_ + 1, 0);

  // Saturate the source's arcs.
  for (int k = start_[source]; k < start_[source + 1]; ++k) {
    const int a = arcs_[k];
    const double c = residual_[a];
    if (c <= 0) continue;
    residual_[a] = 0;
    residual_[a ^ 1] += c;
    excess_[to_[a]] += c;
    excess_[source] -= c;
  }
  globalRelabel(source, sink);

  std::vector<int> fifo;
  std::vector<uint8_t> queued(n_, 0);
  std::size_t headIndex = 0;
  auto activate = [&](int v) {
    if (v != source && v != sink && !queued[v] && excess_[v] > 0 && height_[v] < n_) {
      queued[v] = 1;
      fifo.push_back(v);
    }
  };
  for (int v = 0; v < n_; ++v) activate(v);
  int relabels = 0;
  while (headIndex < fifo.size()) {
    const int v = fifo[headIndex++];
    queued[v] = 0;
    if (headIndex > 4096 && headIndex * 2 > fifo.size()) {  // compact the queue now and then
      fifo.erase(fifo.begin(), fifo.begin() + static_cast<long>(headIndex));
      headIndex = 0;
    }
    // Discharge v.
    while (excess_[v] > 0 && height_[v] < n_) {
      if (current_[v] == start_[v + 1]) {
        // Relabel: one above the lowest residual neighbour.
        const int old = height_[v];
        int h = 2 * n_;
        for (int k = start_[v]; k < start_[v + 1]; ++k) {
          const int a = arcs_[k];
          if (residual_[a] > 0) h = std::min(h, height_[to_[a]] + 1);
        }
        --count_[old];
        if (count_[old] == 0) {
          // Gap: nothing left at height `old`, so no node above it (and below n) reaches the sink.
          for (int u = 0; u < n_; ++u)
            if (height_[u] > old && height_[u] < n_) {
              --count_[height_[u]];
              height_[u] = n_;
            }
          h = n_;
        }
        height_[v] = std::min(h, n_);
        if (height_[v] < n_) ++count_[height_[v]];
        current_[v] = start_[v];
        if (++relabels >= n_) {
          relabels = 0;
          globalRelabel(source, sink);
          for (int u = 0; u < n_; ++u) activate(u);
        }
        continue;
      }
      const int a = arcs_[current_[v]];
      const int w = to_[a];
      if (residual_[a] > 0 && height_[v] == height_[w] + 1) {
        const double d = std::min(excess_[v], residual_[a]);
        residual_[a] -= d;  // exactly 0 when saturating
        residual_[a ^ 1] += d;
        excess_[v] -= d;    // exactly 0 when emptying
        excess_[w] += d;
        activate(w);
      } else {
        ++current_[v];
      }
    }
  }

  // Source side: nodes from which the sink cannot be reached in the residual network.
  side_.assign(n_, 1);
  std::vector<int> queue{sink};
  side_[sink] = 0;
  for (std::size_t i = 0; i < queue.size(); ++i) {
    const int w = queue[i];
    for (int k = start_[w]; k < start_[w + 1]; ++k) {
      const int a = arcs_[k];
      const int v = to_[a];
      if (side_[v] && residual_[a ^ 1] > 0) {
        side_[v] = 0;
        queue.push_back(v);
      }
    }
  }
  return excess_[sink];
}

}  // namespace sm
