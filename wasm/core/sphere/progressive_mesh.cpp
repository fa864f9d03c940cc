#include "sphere/progressive_mesh.h"

#include <algorithm>
#include <map>

#include "common/error.h"

namespace sm {

ProgressiveMesh::ProgressiveMesh(int vertexCount, std::vector<std::array<int, 3>> triangles)
    : triangles_(std::move(triangles)),
      active_(triangles_.size(), 1),
      alive_(vertexCount, 0),
      start_(vertexCount, 0),
      count_(vertexCount, 0),
      capacity_(vertexCount, 0),
      linkMark_(vertexCount, 0) {
  for (const auto& t : triangles_)
    for (int v : t) {
      SM_ASSERT(v >= 0 && v < vertexCount, "triangle corner out of range");
      ++capacity_[v];
    }
  int offset = 0;
  for (int v = 0; v < vertexCount; ++v) {
    start_[v] = offset;
    capacity_[v] += 4;  // room for growth by collapses before relocating
    offset += capacity_[v];
    if (capacity_[v] > 4) alive_[v] = 1, ++activeVertices_;
  }
  pool_.assign(offset, -1);
  for (int t = 0; t < triangleSlots(); ++t)
    for (int v : triangles_[t]) pool_[start_[v] + count_[v]++] = t;
  activeTriangles_ = triangleSlots();
}

void ProgressiveMesh::attach(int v, int t) {
  if (count_[v] == capacity_[v]) {  // relocate to the end of the pool with twice the room
    const int newStart = static_cast<int>(pool_.size());
    pool_.resize(pool_.size() + 2 * capacity_[v], -1);
    std::copy_n(pool_.begin() + start_[v], count_[v], pool_.begin() + newStart);
    start_[v] = newStart;
    capacity_[v] *= 2;
  }
  pool_[start_[v] + count_[v]++] = t;
}

void ProgressiveMesh::detach(int v, int t) {
  int* b = &pool_[start_[v]];
  int* e = b + count_[v];
  int* it = std::find(b, e, t);
  SM_ASSERT(it != e, "triangle missing from its vertex's adjacency");
  *it = *(e - 1);
  --count_[v];
}

void ProgressiveMesh::ring(int v, std::vector<int>& out) const {
  out.clear();
  const int n = count_[v];
  if (n == 0) return;
  // next[a] = b for each triangle (v, a, b) in counter-clockwise order.
  auto nextOf = [&](int a) {
    for (const int* t = vertexTrianglesBegin(v); t != vertexTrianglesEnd(v); ++t) {
      const auto [p, q] = oppositeEdge(*t, v);
      if (p == a) return q;
    }
    return -1;
  };
  int a = oppositeEdge(*vertexTrianglesBegin(v), v)[0];
  for (int i = 0; i < n && a >= 0; ++i) {
    out.push_back(a);
    a = nextOf(a);
    if (a == out.front()) break;
  }
}

bool ProgressiveMesh::isCollapseOk(int from, int to) const {
  if (from == to || !alive_[from] || !alive_[to] || activeVertices_ <= 4) return false;
  int edgeTriangles = 0;
  std::array<int, 2> opposite{-1, -1};
  for (const int* t = vertexTrianglesBegin(from); t != vertexTrianglesEnd(from); ++t) {
    const auto& tri = triangles_[*t];
    if (tri[0] != to && tri[1] != to && tri[2] != to) continue;
    if (edgeTriangles == 2) return false;
    for (int c : tri)
      if (c != from && c != to) opposite[edgeTriangles] = c;
    ++edgeTriangles;
  }
  if (edgeTriangles != 2 || opposite[0] == opposite[1]) return false;
  // Link condition: the common neighbours of from and to are exactly the two opposite vertices.
  if (++linkStamp_ == 0) {  // wrapped: old marks could match again
    std::fill(linkMark_.begin(), linkMark_.end(), 0u);
    linkStamp_ = 1;
  }
  for (const int* t = vertexTrianglesBegin(to); t != vertexTrianglesEnd(to); ++t)
    for (int c : triangles_[*t])
      if (c != to) linkMark_[c] = linkStamp_;
  for (const int* t = vertexTrianglesBegin(from); t != vertexTrianglesEnd(from); ++t)
    for (int c : triangles_[*t]) {
      if (c == from || c == to || c == opposite[0] || c == opposite[1]) continue;
      if (linkMark_[c] == linkStamp_) return false;
    }
  return true;
}

const CollapseRecord& ProgressiveMesh::collapse(int from, int to) {
  SM_ASSERT(historyTop_ == static_cast<int>(history_.size()), "collapse after a split: history would fork");
  SM_ASSERT(isCollapseOk(from, to), "collapse violates the link condition");
  CollapseRecord r;
  r.from = from;
  r.to = to;
  r.changedBegin = static_cast<int>(changed_.size());
  int nRemoved = 0;
  // Copy: the adjacency of `from` is edited while walking it.
  std::vector<int>& around = scratch_;
  around.assign(vertexTrianglesBegin(from), vertexTrianglesEnd(from));
  for (int t : around) {
    auto& tri = triangles_[t];
    if (tri[0] == to || tri[1] == to || tri[2] == to) {
      r.removed[nRemoved++] = t;
      active_[t] = 0;
      --activeTriangles_;
      for (int c : tri) detach(c, t);
    } else {
      for (int& c : tri)
        if (c == from) c = to;
      detach(from, t);
      attach(to, t);
      changed_.push_back(t);
    }
  }
  r.changedEnd = static_cast<int>(changed_.size());
  SM_ASSERT(count_[from] == 0, "collapsed vertex keeps triangles");
  alive_[from] = 0;
  --activeVertices_;
  history_.push_back(r);
  ++historyTop_;
  return history_.back();
}

const CollapseRecord& ProgressiveMesh::splitLast() {
  SM_ASSERT(historyTop_ > 0, "no collapse left to undo");
  const CollapseRecord& r = history_[--historyTop_];
  alive_[r.from] = 1;
  ++activeVertices_;
  for (int i = r.changedBegin; i < r.changedEnd; ++i) {
    const int t = changed_[i];
    for (int& c : triangles_[t])
      if (c == r.to) c = r.from;
    detach(r.to, t);
    attach(r.from, t);
  }
  for (int t : r.removed) {
    active_[t] = 1;
    ++activeTriangles_;
    for (int c : triangles_[t]) attach(c, t);
  }
  return r;
}

const CollapseRecord& ProgressiveMesh::collapseAgain() {
  SM_ASSERT(historyTop_ < static_cast<int>(history_.size()), "no undone collapse to redo");
  const CollapseRecord& r = history_[historyTop_++];
  for (int t : r.removed) {
    active_[t] = 0;
    --activeTriangles_;
    for (int c : triangles_[t]) detach(c, t);
  }
  for (int i = r.changedBegin; i < r.changedEnd; ++i) {
    const int t = changed_[i];
    for (int& c : triangles_[t])
      if (c == r.from) c = r.to;
    detach(r.from, t);
    attach(r.to, t);
  }
  SM_ASSERT(count_[r.from] == 0, "collapsed vertex keeps triangles");
  alive_[r.from] = 0;
  --activeVertices_;
  return r;
}

std::vector<const char*> ProgressiveMesh::validate() const {
  std::vector<const char*> problems;
  int nt = 0, nv = 0;
  std::vector<int> expected(vertexSlots(), 0);
  std::map<std::pair<int, int>, int> directed;
  for (int t = 0; t < triangleSlots(); ++t) {
    if (!active_[t]) continue;
    ++nt;
    const auto& tri = triangles_[t];
    for (int k = 0; k < 3; ++k) {
      const int a = tri[k], b = tri[(k + 1) % 3];
      if (!alive_[a]) problems.push_back("active triangle on an inactive vertex");
      if (a == b) problems.push_back("degenerate triangle");
      ++expected[a];
      if (++directed[{a, b}] > 1) problems.push_back("directed edge in two triangles");
      const int* vb = vertexTrianglesBegin(a);
      if (std::find(vb, vertexTrianglesEnd(a), t) == vertexTrianglesEnd(a))
        problems.push_back("triangle missing from a corner's adjacency");
    }
  }
  for (const auto& [e, n] : directed)
    if (!directed.count({e.second, e.first})) problems.push_back("edge without its twin: mesh not closed");
  for (int v = 0; v < vertexSlots(); ++v) {
    nv += alive_[v];
    if (count_[v] != expected[v]) problems.push_back("adjacency count differs from the active triangles");
    if (alive_[v] && count_[v] < 3) problems.push_back("active vertex of degree below 3");
  }
  if (nt != activeTriangles_) problems.push_back("active triangle count is off");
  if (nv != activeVertices_) problems.push_back("active vertex count is off");
  if (nv - static_cast<int>(directed.size()) / 2 + nt != 2) problems.push_back("Euler characteristic is not 2");
  return problems;
}

}  // namespace sm
