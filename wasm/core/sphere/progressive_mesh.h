// A closed triangle mesh under half-edge collapses and their exact inverses (vertex splits).
//
// Triangles live in fixed slots: a collapse deactivates the (two) triangles of the collapsed edge
// and rewrites the corners of the others from the removed vertex to the kept one; the record of
// the collapse says which slots, so that `split` restores the triangle array exactly, slot by
// slot (reference ch. 5.1: decimation; ch. 5.2: vertices inserted back in reverse order). The
// records are what later stages replay (sphere merging, remeshing).
//
// Adjacency: per vertex the slots of its active triangles, in one offset-based pool with spare
// capacity (no allocation per edit while a vertex's degree stays within its capacity).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace sm {

/// One half-edge collapse `from` -> `to`. The triangles in `changed` had `from` as a corner and
/// now have `to`; `removed` were the two triangles of the edge.
struct CollapseRecord {
  int from = -1;
  int to = -1;
  std::array<int, 2> removed{-1, -1};
  int changedBegin = 0, changedEnd = 0;  // range in ProgressiveMesh::changedSlots()
};

class ProgressiveMesh {
 public:
  /// A closed, manifold, oriented mesh (every edge in exactly two triangles, opposite directions;
  /// checked by validate()). Cost: O(V + F).
  ProgressiveMesh(int vertexCount, std::vector<std::array<int, 3>> triangles);
  ProgressiveMesh(const ProgressiveMesh&) = delete;
  ProgressiveMesh& operator=(const ProgressiveMesh&) = delete;
  ProgressiveMesh(ProgressiveMesh&&) = default;
  ProgressiveMesh& operator=(ProgressiveMesh&&) = default;

  int vertexSlots() const { return static_cast<int>(alive_.size()); }
  int triangleSlots() const { return static_cast<int>(triangles_.size()); }
  int activeVertices() const { return activeVertices_; }
  int activeTriangles() const { return activeTriangles_; }
  bool isVertexActive(int v) const { return alive_[v] != 0; }
  bool isTriangleActive(int t) const { return active_[t] != 0; }
  const std::array<int, 3>& triangle(int t) const { return triangles_[t]; }
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }

  /// The active triangles around v (slots, unordered).
  const int* vertexTrianglesBegin(int v) const { return &pool_[start_[v]]; }
  const int* vertexTrianglesEnd(int v) const { return &pool_[start_[v]] + count_[v]; }
  int degree(int v) const { return count_[v]; }
  /// The other two corners (p, q) of triangle t seen from its corner v: t = (v, p, q) up to
  /// rotation, so (p, q) runs counter-clockwise around v. Precondition: v is a corner of t.
  std::array<int, 2> oppositeEdge(int t, int v) const {
    const auto& tri = triangles_[t];
    const int k = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
    return {tri[(k + 1) % 3], tri[(k + 2) % 3]};
  }

  /// Appends the neighbours of v in counter-clockwise order (seen from outside) to `out`
  /// (cleared first). Precondition: v active. Cost: O(degree²) worst case, degree small.
  void ring(int v, std::vector<int>& out) const;

  /// True if `from` -> `to` can be collapsed keeping a closed manifold with at least 4 vertices:
  /// the edge exists and its endpoints share exactly the two neighbours opposite the edge (the
  /// link condition). Cost: O(degree(from) + degree(to)).
  bool isCollapseOk(int from, int to) const;

  /// Collapses `from` into `to` (asserts isCollapseOk) and returns the record, also appended to
  /// history(). `to` keeps its slot; `from` becomes inactive.
  const CollapseRecord& collapse(int from, int to);

  /// Undoes the most recent collapse not yet undone: restores the triangle slots exactly.
  /// Returns its record. Precondition: splitsLeft() > 0.
  const CollapseRecord& splitLast();
  int splitsLeft() const { return historyTop_; }
  /// Redoes the collapse that the last splitLast() undid (the mesh as it was before that split,
  /// slot by slot), so that the split can be tried again after its neighbourhood has moved.
  /// Precondition: a collapse has been undone (splitsLeft() < history().size()).
  const CollapseRecord& collapseAgain();

  const std::vector<CollapseRecord>& history() const { return history_; }
  const std::vector<int>& changedSlots() const { return changed_; }

  /// Every structural invariant (adjacency pools equal the active triangles, every edge in two
  /// opposite triangles, counts). Empty = valid. Cost: O(F log F).
  std::vector<const char*> validate() const;

 private:
  void attach(int v, int t);
  void detach(int v, int t);

  std::vector<std::array<int, 3>> triangles_;
  std::vector<uint8_t> active_;
  std::vector<uint8_t> alive_;
  std::vector<int> start_, count_, capacity_;
  std::vector<int> pool_;
  std::vector<CollapseRecord> history_;
  std::vector<int> changed_;
  int historyTop_ = 0;  // collapses not yet undone: history_[0, historyTop_)
  int activeVertices_ = 0, activeTriangles_ = 0;
  mutable std::vector<int> scratch_;
  // isCollapseOk's marks: neighbours of `to` carry the current stamp (no sort, no clearing).
  mutable std::vector<unsigned> linkMark_;
  mutable unsigned linkStamp_ = 0;
};

}  // namespace sm
