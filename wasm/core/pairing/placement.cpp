#include "pairing/placement.h"

#include <cmath>
#include <vector>

#include "common/error.h"

namespace sm {

std::vector<Vec3> Similarity::apply(std::span<const Vec3> points) const {
  std::vector<Vec3> out;
  out.reserve(points.size());
  for (const Vec3& p : points) out.push_back(apply(p));
  return out;
}

Similarity fitSimilarity(std::span<const Vec3> from, std::span<const Vec3> to) {
  if (from.size() != to.size() || from.empty()) throw InputError("placement: the joint sets differ in size or are empty");
  const double n = static_cast<double>(from.size());
  Vec3 mf = Vec3::Zero(), mt = Vec3::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) mf += from[i], mt += to[i];
  mf /= n, mt /= n;
  std::vector<Vec3> f, t;  // about the centroids
  double varFrom = 0, varTo = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    f.push_back(from[i] - mf);
    t.push_back(to[i] - mt);
    varFrom += f.back().squaredNorm();
    varTo += t.back().squaredNorm();
  }
  Similarity s;
  if (!(varFrom > 0) || !(varTo > 0)) {  // one point (or all at one point): a translation
    s.translation = mt - mf;
    return s;
  }
  // The rotation of Wahba's problem (the shortest turn of the line when the joints are on one);
  // then the least-squares scale for it (Umeyama's trace(DS) / σ²).
  s.rotation = chordRotation(t, f);
  double fit = 0;
  for (std::size_t i = 0; i < f.size(); ++i) fit += t[i].dot(s.rotation * f[i]);
  s.scale = fit / varFrom;
  s.translation = mt - s.scale * (s.rotation * mf);
  return s;
}

Similarity placementOfB(const MajorPairs& major, const Skeleton& a, const Skeleton& b) {
  std::vector<Vec3> from, to;
  for (const MajorPair& p : major.pairs) {
    from.push_back(b.joints.at(p.jointB).dressPose.topRightCorner<3, 1>());
    to.push_back(a.joints.at(p.jointA).dressPose.topRightCorner<3, 1>());
  }
  return fitSimilarity(from, to);
}

}  // namespace sm
