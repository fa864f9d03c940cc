#include "remesh/morph_metrics.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace sm {

MorphFigures measureMorph(std::span<const Vec3> a, std::span<const Vec3> b, std::span<const std::array<int, 3>> triangles) {
  if (a.size() != b.size()) throw InputError("morph figures: the two sides differ in vertex count");
  MorphFigures out;
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& p : a) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (const Vec3& p : b) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double floor = 1e-14 * (a.empty() ? 1.0 : (hi - lo).squaredNorm());
  std::vector<int> kept;
  std::vector<Vec3> normalA, normalB;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const auto& [i, j, k] = triangles[f];
    const Vec3 na = (a[j] - a[i]).cross(a[k] - a[i]), nb = (b[j] - b[i]).cross(b[k] - b[i]);
    if (!(na.norm() > 2 * floor) || !(nb.norm() > 2 * floor)) continue;
    kept.push_back(static_cast<int>(f));
    normalA.push_back(na.normalized());
    normalB.push_back(nb.normalized());
  }
  out.measuredTriangles = static_cast<int>(kept.size());
  out.invertedAtSomeU.assign(triangles.size(), 0);
  out.sizeShapeU05.assign(triangles.size(), 0);
  std::vector<Vec3> x(a.size()), normalX(kept.size()), aboutVertex(a.size());
  for (int step = 0; step <= 10; ++step) {
    const double u = step / 10.0;
    for (std::size_t v = 0; v < a.size(); ++v) x[v] = u * a[v] + (1 - u) * b[v];
    // The surface about each triangle at u: its corners' area-weighted normals, its own left out.
    std::fill(aboutVertex.begin(), aboutVertex.end(), Vec3::Zero());
    for (std::size_t n = 0; n < kept.size(); ++n) {
      const auto& [i, j, k] = triangles[kept[n]];
      normalX[n] = (x[j] - x[i]).cross(x[k] - x[i]);
      for (int v : {i, j, k}) aboutVertex[v] += normalX[n];
    }
    double sum = 0;
    int inverted = 0, folded = 0;
    for (std::size_t n = 0; n < kept.size(); ++n) {
      const auto& [i, j, k] = triangles[kept[n]];
      const Vec3& nx = normalX[n];
      folded += nx.dot(aboutVertex[i] + aboutVertex[j] + aboutVertex[k] - 3 * nx) < 0;
      const bool turned = nx.dot(u * normalA[n] + (1 - u) * normalB[n]) < 0;
      inverted += turned;
      out.invertedAtSomeU[kept[n]] |= turned;
      if (step == 0 || step == 10) continue;  // ε is 0 at both ends
      const double e = u * sizeShapeDistortion(a[i], a[j], a[k], x[i], x[j], x[k]) +
                       (1 - u) * sizeShapeDistortion(b[i], b[j], b[k], x[i], x[j], x[k]);
      sum += e;
      if (step == 5) out.sizeShapeU05[kept[n]] = e;
    }
    const double mean = kept.empty() ? 0 : sum / double(kept.size());
    out.u.push_back(u);
    out.sizeShapeMean.push_back(mean);
    out.inverted.push_back(inverted);
    out.folded.push_back(folded);
    out.foldedMorphedMax = std::max(out.foldedMorphedMax, folded);
    if (step == 5) out.sizeShapeMeanU05 = mean;
    if (step > 0 && step < 10) out.sizeShapeMax = std::max(out.sizeShapeMax, mean);
    out.invertedMorphedMax = std::max(out.invertedMorphedMax, inverted);
  }
  for (std::size_t n = 0; n < kept.size(); ++n)
    if (out.invertedAtSomeU[kept[n]]) {
      ++out.invertedAnyU;
      out.invertedAnyUOpposite += normalA[n].dot(normalB[n]) < 0;
    }
  return out;
}

}  // namespace sm
