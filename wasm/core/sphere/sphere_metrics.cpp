#include "sphere/sphere_metrics.h"

#include <algorithm>
#include <cmath>

#include "sphere/sphere_check.h"
#include "sphere/spherical_geometry.h"

namespace sm {
namespace {

struct Samples {
  std::vector<double> areaAbs;
  double angleSum = 0;
  long angleCount = 0;
};

void collect(const SegmentSphere& s, Samples& out) {
  for (double d : areaDistortions(s)) out.areaAbs.push_back(std::abs(d));
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    if (s.triangleRole[t] != SegmentSphere::TriangleRole::Own) continue;
    const auto& tri = s.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int a = tri[k], b = tri[(k + 1) % 3], c = tri[(k + 2) % 3];
      const double d = angleDistortion(sphericalCornerAngle(s.sphere[a], s.sphere[b], s.sphere[c]),
                                       planarCornerAngle(s.position[a], s.position[b], s.position[c]));
      if (std::isfinite(d)) {  // a corner of a degenerate 3D triangle has no angle to compare
        out.angleSum += std::abs(d);
        ++out.angleCount;
      }
    }
  }
}

void summarize(const Samples& s, SphereFigures& f) {
  const std::size_t n = s.areaAbs.size();
  f.ownTriangles = static_cast<int>(n);
  if (n == 0) return;
  std::size_t within2 = 0, within1 = 0;
  for (double d : s.areaAbs) {
    within2 += d <= 2;
    within1 += d <= 1;
  }
  f.areaWithin2 = double(within2) / n;
  f.areaWithin1 = double(within1) / n;
  std::vector<double> sorted = s.areaAbs;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  double median = sorted[n / 2];
  if (n % 2 == 0) median = 0.5 * (median + *std::max_element(sorted.begin(), sorted.begin() + n / 2));
  f.areaMedianAbs = median;
  f.angleMeanAbs = s.angleCount ? s.angleSum / s.angleCount : 0;
}

}  // namespace

std::vector<double> areaDistortions(const SegmentSphere& s) {
  double total3d = 0, totalS = 0;
  std::vector<double> a3, as;
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    if (s.triangleRole[t] != SegmentSphere::TriangleRole::Own) continue;
    const auto& tri = s.triangles[t];
    a3.push_back(planarArea(s.position[tri[0]], s.position[tri[1]], s.position[tri[2]]));
    as.push_back(sphericalArea(s.sphere[tri[0]], s.sphere[tri[1]], s.sphere[tri[2]]));
    total3d += a3.back();
    totalS += as.back();
  }
  std::vector<double> d(a3.size());
  for (std::size_t i = 0; i < a3.size(); ++i) d[i] = areaDistortion(as[i], totalS, a3[i], total3d);
  return d;
}

void measureSphere(SegmentSphere& sphere) {
  Samples s;
  collect(sphere, s);
  SphereFigures& f = sphere.figures;
  summarize(s, f);
  f.inverted = countInverted(sphere);
}

SphereFigures totalFigures(const std::vector<SegmentSphere>& spheres) {
  Samples s;
  SphereFigures f;
  for (const SegmentSphere& sphere : spheres) {
    collect(sphere, s);
    f.inverted += sphere.figures.inverted;
    f.fallbackInsertions += sphere.figures.fallbackInsertions;
    f.ringsMovedAside += sphere.figures.ringsMovedAside;
    f.shieldTwistBefore = std::max(f.shieldTwistBefore, sphere.figures.shieldTwistBefore);
    f.shieldTwistAfter = std::max(f.shieldTwistAfter, sphere.figures.shieldTwistAfter);
    f.seconds += sphere.figures.seconds;
    f.phases += sphere.figures.phases;
  }
  summarize(s, f);
  return f;
}

}  // namespace sm
