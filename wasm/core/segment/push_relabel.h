// Maximum flow and minimum s-t cut by push-relabel (Goldberg & Tarjan, "A new approach to the
// maximum-flow problem", J. ACM 1988): FIFO selection, the gap heuristic and global relabelling
// (exact distance labels by a backward breadth-first search from the sink, at the start and after
// every n relabels). Only the first phase runs (a maximum preflow): it already fixes the minimum
// cut, which is all the segmentation needs (Katz & Tal's exact boundary, fuzzy_min_cut.h).
//
// Capacities are doubles >= 0. Every push either saturates its arc (the residual set to exactly
// 0) or empties the node's excess (exactly 0), so the usual bounds hold in floating point: at most
// O(n²) relabels and O(n²·m) pushes for n nodes and m arcs (FIFO: O(n³) overall). The networks
// here are fuzzy regions of a dual graph (hundreds to a few thousand nodes).
#pragma once

#include <cstdint>
#include <vector>

namespace sm {

/// A flow network built once, solved once. Nodes are 0 .. nodeCount-1.
class PushRelabel {
 public:
  explicit PushRelabel(int nodeCount);

  /// Adds an arc from -> to of capacity `capacity` and the reverse arc of capacity
  /// `reverseCapacity` (an undirected edge: both equal). Capacities must be finite and >= 0.
  /// Returns the arc index (the reverse arc is index ^ 1). Cost: O(1) amortized.
  int addEdge(int from, int to, double capacity, double reverseCapacity = 0);

  /// Computes a maximum flow from `source` to `sink` (source != sink) and returns its value,
  /// which equals the capacity of the minimum cut. Cost: see above.
  double solve(int source, int sink);

  /// After solve(): true if `node` lies on the source side of a minimum cut (the sink cannot be
  /// reached from it in the residual network). Of all minimum cuts this is the one with the
  /// smallest sink side. Cost: O(1).
  bool sourceSide(int node) const { return side_[node] != 0; }

  /// After solve(): the flow on arc `arc` (capacity minus residual). Cost: O(1).
  double flow(int arc) const { return capacity_[arc] - residual_[arc]; }

  int nodeCount() const { return n_; }

 private:
  void globalRelabel(int source, int sink);

  int n_;
  std::vector<int> head_, next_, to_;      // arcs as linked lists, built into CSR by solve()
  std::vector<double> capacity_, residual_;
  std::vector<int> start_, arcs_;          // CSR: arcs of node v are arcs_[start_[v] .. start_[v+1])
  std::vector<int> height_, current_, count_;
  std::vector<double> excess_;
  std::vector<uint8_t> side_;
};

}  // namespace sm
