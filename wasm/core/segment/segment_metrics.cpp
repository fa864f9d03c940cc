#include "segment/segment_metrics.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <set>

#include "segment/compliance.h"
#include "segment/dual_graph.h"

namespace sm {

double segmentWeightAt(const SkinWeights& skin, const std::vector<int>& jointSegment, int v, int s) {
  double w = 0;
  for (int i = skin.offsets[v]; i < skin.offsets[v + 1]; ++i)
    if (jointSegment[skin.joints[i]] == s) w += skin.weights[i];
  return w;
}

namespace {
double balanceTerm(double a, double b) { return a + b > 0 ? std::abs(a - b) / (a + b) : 1.0; }
}  // namespace

double loopBalance(const Segmentation& seg, const BoundaryLoop& loop) {
  double sum = 0;
  for (int v : loop.vertices)
    sum += balanceTerm(segmentWeightAt(seg.skin, seg.jointSegment, v, loop.segment),
                       segmentWeightAt(seg.skin, seg.jointSegment, v, loop.otherSegment));
  return loop.vertices.empty() ? 0.0 : sum / loop.vertices.size();
}

double boundaryBalance(const Segmentation& seg) {
  double sum = 0;
  long n = 0;
  for (std::size_t s = 0; s < seg.segments.size(); ++s) {
    const Segment& c = seg.segments[s];
    if (c.parent < 0 || c.boundaries.empty()) continue;
    for (int v : c.boundaries.front().vertices) {
      sum += balanceTerm(segmentWeightAt(seg.skin, seg.jointSegment, v, c.parent),
                         segmentWeightAt(seg.skin, seg.jointSegment, v, static_cast<int>(s)));
      ++n;
    }
  }
  return n ? sum / n : 0.0;
}

double naiveBoundaryBalance(const Mesh& mesh, const SkinWeights& skin, const std::vector<int>* jointGroup) {
  std::vector<int> label = largestComplianceJoints(mesh, skin);
  if (jointGroup)
    for (int& l : label)
      if (l >= 0) l = (*jointGroup)[l];
  const auto nb = triangleNeighbors(mesh.triangles);
  std::set<std::tuple<int, int, int>> seen;  // vertex, lo label, hi label
  for (int t = 0; t < mesh.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int u = nb[t][k];
      if (u < 0 || label[u] == label[t] || label[u] < 0 || label[t] < 0) continue;
      const auto [lo, hi] = std::minmax(label[t], label[u]);
      seen.emplace(mesh.triangles[t][k], lo, hi);
      seen.emplace(mesh.triangles[t][(k + 1) % 3], lo, hi);
    }
  double sum = 0;
  auto weight = [&](int v, int g) {
    return jointGroup ? segmentWeightAt(skin, *jointGroup, v, g) : static_cast<double>(skin.weight(v, g));
  };
  for (auto [v, a, b] : seen) sum += balanceTerm(weight(v, a), weight(v, b));
  return seen.empty() ? 0.0 : sum / seen.size();
}

double loopZigzag(const std::vector<int>& loop, const std::vector<Vec3>& positions) {
  const std::size_t n = loop.size();
  if (n < 3) return 1.0;
  Vec3 mean = Vec3::Zero();
  for (int v : loop) mean += positions[v];
  mean /= static_cast<double>(n);
  Eigen::MatrixXd A(n, 3);
  for (std::size_t i = 0; i < n; ++i) A.row(i) = (positions[loop[i]] - mean).transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinV);
  const Vec3 e1 = svd.matrixV().col(0), e2 = svd.matrixV().col(1);
  std::vector<Vec2> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = Vec2(A.row(i).dot(e1), A.row(i).dot(e2));
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vec2> hull(2 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = n - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  double perimeter = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) perimeter += (hull[(i + 1) % hull.size()] - hull[i]).norm();
  double length = 0;
  for (std::size_t i = 0; i < n; ++i) length += (positions[loop[(i + 1) % n]] - positions[loop[i]]).norm();
  return perimeter > 0 ? length / perimeter : 1.0;
}

double medianZigzag(const Segmentation& seg) {
  std::vector<double> z;
  for (const Segment& c : seg.segments)
    if (c.parent >= 0 && !c.boundaries.empty()) z.push_back(loopZigzag(c.boundaries.front().vertices, seg.mesh.positions));
  if (z.empty()) return 0.0;
  std::sort(z.begin(), z.end());
  const std::size_t m = z.size() / 2;
  return z.size() % 2 ? z[m] : 0.5 * (z[m - 1] + z[m]);
}

}  // namespace sm
