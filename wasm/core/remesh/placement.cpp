#include "remesh/placement.h"

#include <cmath>
#include <vector>

#include <Eigen/SVD>

#include "common/error.h"

namespace sm {

Similarity fitSimilarity(std::span<const Vec3> from, std::span<const Vec3> to) {
  if (from.size() != to.size() || from.empty()) throw InputError("placement: the joint sets differ in size or are empty");
  const double n = static_cast<double>(from.size());
  Vec3 mf = Vec3::Zero(), mt = Vec3::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) mf += from[i], mt += to[i];
  mf /= n, mt /= n;
  Mat3 cov = Mat3::Zero();
  double varFrom = 0, varTo = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    cov += (to[i] - mt) * (from[i] - mf).transpose();
    varFrom += (from[i] - mf).squaredNorm();
    varTo += (to[i] - mt).squaredNorm();
  }
  Similarity s;
  if (!(varFrom > 0) || !(varTo > 0)) {  // one point (or all at one point): a translation
    s.translation = mt - mf;
    return s;
  }
  const Eigen::JacobiSVD<Mat3> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 sigma = svd.singularValues();
  if (sigma[1] <= 1e-9 * sigma[0]) {
    // Collinear: the shortest turn of B's line onto A's (the direction that fits, cov's first pair).
    const Vec3 a = svd.matrixV().col(0), b = svd.matrixU().col(0);  // B's direction, A's
    s.rotation = Quat::FromTwoVectors(a, b).toRotationMatrix();
    s.scale = sigma[0] / varFrom;
  } else {
    Mat3 d = Mat3::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1;
    s.rotation = svd.matrixU() * d * svd.matrixV().transpose();
    s.scale = (sigma.asDiagonal() * d).trace() / varFrom;
  }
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
