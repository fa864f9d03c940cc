#include "builtin/marching_tetrahedra.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "common/error.h"

namespace sm::builtin {

TriangleSoup marchingTetrahedra(const ImplicitSurface& surface,
                                const MarchingTetrahedraOptions& options) {
  SM_ASSERT(options.step > 0, "marching tetrahedra: the grid step must be positive");
  Vec3 lo, hi;
  surface.bounds(lo, hi);
  const double h = options.step;
  lo.array() -= options.margin * h;
  hi.array() += options.margin * h;
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / h)) + 1;
  const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / h)) + 1;
  const int nz = static_cast<int>(std::ceil((hi.z() - lo.z()) / h)) + 1;
  auto node = [&](int i, int j, int k) { return static_cast<int64_t>(i) + nx * (j + static_cast<int64_t>(ny) * k); };
  auto nodePos = [&](int64_t n) {
    const int i = static_cast<int>(n % nx);
    const int j = static_cast<int>((n / nx) % ny);
    const int k = static_cast<int>(n / (static_cast<int64_t>(nx) * ny));
    return Vec3(lo.x() + i * h, lo.y() + j * h, lo.z() + k * h);
  };

  // Coarse pass on every 4th node. A fine node whose nearest coarse node is farther than
  // kSkip * h from the surface takes that coarse value: with a field Lipschitz constant below
  // 1.5, the node and all its grid neighbours have the same sign, so no crossing edge uses it.
  constexpr int kC = 4;
  constexpr double kSkip = 10.0;
  std::vector<double> f(static_cast<size_t>(nx) * ny * nz);
  auto coarseIndex = [](int i, int n) { return std::min((i + kC / 2) / kC * kC, (n - 1) / kC * kC); };
  for (int k = 0; k < nz; k += kC)
    for (int j = 0; j < ny; j += kC)
      for (int i = 0; i < nx; i += kC)
        f[node(i, j, k)] = surface.value(Vec3(lo.x() + i * h, lo.y() + j * h, lo.z() + k * h));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (i % kC == 0 && j % kC == 0 && k % kC == 0) continue;
        const double fc = f[node(coarseIndex(i, nx), coarseIndex(j, ny), coarseIndex(k, nz))];
        f[node(i, j, k)] = std::abs(fc) > kSkip * h
                               ? fc
                               : surface.value(Vec3(lo.x() + i * h, lo.y() + j * h, lo.z() + k * h));
      }

  TriangleSoup out;
  std::unordered_map<int64_t, int> edgeVertex;
  const int64_t nodeCount = static_cast<int64_t>(f.size());
  // The vertex on grid edge (u inside, w outside), created on first use.
  auto vertexOn = [&](int64_t u, int64_t w) {
    const int64_t key = std::min(u, w) * nodeCount + std::max(u, w);
    auto it = edgeVertex.find(key);
    if (it != edgeVertex.end()) return it->second;
    const double t = f[u] / (f[u] - f[w]);
    const Vec3 pu = nodePos(u), pw = nodePos(w);
    out.positions.push_back(pu + t * (pw - pu));
    const int id = static_cast<int>(out.positions.size()) - 1;
    edgeVertex.emplace(key, id);
    return id;
  };

  // Kuhn tetrahedra: corner bit 1 = +x, 2 = +y, 4 = +z; one per permutation of the axes.
  static const int kTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                                  {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
  int64_t corner[8];
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          corner[c] = node(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          inside += f[corner[c]] < 0 ? 1 : 0;
        }
        if (inside == 0 || inside == 8) continue;
        for (const auto& tet : kTets) {
          int64_t in[4], outN[4];
          int ni = 0, no = 0;
          for (int c : tet) {
            if (f[corner[c]] < 0) in[ni++] = corner[c];
            else outN[no++] = corner[c];
          }
          if (ni == 0 || no == 0) continue;
          // Orientation is decided on the edge midpoints, where the piece is never degenerate
          // and has the orientation of the actual piece (see the header).
          if (ni == 1 || no == 1) {
            const bool single_in = ni == 1;
            const int64_t apex = single_in ? in[0] : outN[0];
            const int64_t* others = single_in ? outN : in;
            int v[3];
            Vec3 m[3];
            for (int e = 0; e < 3; ++e) {
              v[e] = single_in ? vertexOn(apex, others[e]) : vertexOn(others[e], apex);
              m[e] = 0.5 * (nodePos(apex) + nodePos(others[e]));
            }
            const Vec3 n = (m[1] - m[0]).cross(m[2] - m[0]);
            // Outward = from inside to outside.
            const Vec3 outward = single_in ? Vec3(m[0] - nodePos(apex)) : Vec3(nodePos(apex) - m[0]);
            if (n.dot(outward) > 0) out.triangles.push_back({v[0], v[1], v[2]});
            else out.triangles.push_back({v[0], v[2], v[1]});
          } else {
            const int q[4] = {vertexOn(in[0], outN[0]), vertexOn(in[0], outN[1]),
                              vertexOn(in[1], outN[1]), vertexOn(in[1], outN[0])};
            const Vec3 m0 = 0.5 * (nodePos(in[0]) + nodePos(outN[0]));
            const Vec3 m1 = 0.5 * (nodePos(in[0]) + nodePos(outN[1]));
            const Vec3 m2 = 0.5 * (nodePos(in[1]) + nodePos(outN[1]));
            const Vec3 n = (m1 - m0).cross(m2 - m0);
            const Vec3 outward =
                nodePos(outN[0]) + nodePos(outN[1]) - nodePos(in[0]) - nodePos(in[1]);
            int c[4] = {q[0], q[1], q[2], q[3]};
            if (n.dot(outward) < 0) std::swap(c[1], c[3]);
            // Split along the shorter diagonal.
            const auto& P = out.positions;
            if ((P[c[0]] - P[c[2]]).squaredNorm() <= (P[c[1]] - P[c[3]]).squaredNorm()) {
              out.triangles.push_back({c[0], c[1], c[2]});
              out.triangles.push_back({c[0], c[2], c[3]});
            } else {
              out.triangles.push_back({c[0], c[1], c[3]});
              out.triangles.push_back({c[1], c[2], c[3]});
            }
          }
        }
      }
  return out;
}

}  // namespace sm::builtin
