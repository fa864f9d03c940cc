#include "align/rbf_displacement.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "align/input_checks.h"
#include "common/error.h"
#include "sphere/spherical_geometry.h"

namespace sm {

void RbfOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("RBF displacement option out of range: ") + what);
  };
  require(supportRadius >= 0 && supportRadius <= std::numbers::pi, "support radius must be in [0, π]");
  require(supportSpacings > 0 && std::isfinite(supportSpacings), "support spacings must be > 0");
  require(minSpreadRatio >= 0 && minSpreadRatio <= 1, "minimum spread ratio must be in [0, 1]");
  require(distance == RbfDistance::Arc || distance == RbfDistance::Chord, "unknown distance");
}

double ctpsC2b(double r) {
  if (!(r < 1)) return 0;
  if (!(r > 0)) return 1;
  const double r2 = r * r, r3 = r2 * r, r4 = r3 * r;
  return 1 - 20 * r2 + 80 * r3 - 45 * r4 - 16 * r4 * r + 60 * r4 * std::log(r);
}

Vec3 tangentStepTo(const Vec3& v, const Vec3& q) { return q / q.dot(v) - v; }

double RbfDisplacement::basis(const Vec3& v, const Vec3& centre) const {
  if (options_.distance == RbfDistance::Chord) return ctpsC2b((v - centre).norm() / chordSupport_);
  return ctpsC2b(arcLength(v, centre) / support_);
}

RbfDisplacement::RbfDisplacement(std::span<const Vec3> centres, std::span<const Vec3> displacements,
                                 const RbfOptions& options)
    : options_(options) {
  static const char* where = "RBF displacement (Eq. 6.6)";
  options.validate();
  requireInput(!centres.empty(), where, "no centres");
  requireInput(centres.size() == displacements.size(), where,
               std::to_string(centres.size()) + " centres but " + std::to_string(displacements.size()) +
                   " displacements");
  requireUnitVectors(centres, "centre", where);
  for (size_t k = 0; k < displacements.size(); ++k)
    requireInput(displacements[k].allFinite(), where, "displacement " + std::to_string(k) + " is not finite");
  centres_.assign(centres.begin(), centres.end());
  const int m = static_cast<int>(centres_.size());

  // Nearest-neighbour arcs: the check for coincident centres and the automatic ρ.
  // Coincident centres leave the field unfitted: the saddle system is singular.
  std::vector<double> nearest(m, INFINITY);
  for (int j = 0; j < m; ++j)
    for (int k = j + 1; k < m; ++k) {
      const double arc = arcLength(centres_[j], centres_[k]);
      if (!(arc > 1e-9)) {  // evaluates to 0 everywhere
        centres_.clear();
        directions_.resize(3, 0);
        poly_ = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(1, 3);
        return;
      }
      nearest[j] = std::min(nearest[j], arc);
      nearest[k] = std::min(nearest[k], arc);
    }
  support_ = options.supportRadius;
  if (support_ == 0) {
    support_ = std::numbers::pi;
    if (m > 1) support_ = std::min(support_, options.supportSpacings * *std::max_element(nearest.begin(), nearest.end()));
  }
  chordSupport_ = 2 * std::sin(support_ / 2);

  // The polynomial's linear directions: where the centres spread.
  for (const Vec3& c : centres_) mean_ += c;
  mean_ /= m;
  Mat3 covariance = Mat3::Zero();
  for (const Vec3& c : centres_) covariance += (c - mean_) * (c - mean_).transpose();
  covariance /= m;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(covariance);
  const double largest = std::sqrt(std::max(eig.eigenvalues()[2], 0.0));
  std::vector<int> kept;
  for (int i = 2; i >= 0; --i) {
    const double spread = std::sqrt(std::max(eig.eigenvalues()[i], 0.0));
    if (spread > 1e-9 && spread >= options.minSpreadRatio * largest) kept.push_back(i);
  }
  directions_.resize(3, static_cast<int>(kept.size()));
  for (size_t i = 0; i < kept.size(); ++i) directions_.col(static_cast<int>(i)) = eig.eigenvectors().col(kept[i]);
  const int terms = polynomialTerms();

  const int n = m + terms;
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 3);
  for (int j = 0; j < m; ++j) {
    system(j, j) = 1;
    for (int k = j + 1; k < m; ++k) system(j, k) = system(k, j) = basis(centres_[j], centres_[k]);
    system(j, m) = system(m, j) = 1;
    for (int i = 1; i < terms; ++i)
      system(j, m + i) = system(m + i, j) = (centres_[j] - mean_).dot(directions_.col(i - 1));
    rhs.row(j) = displacements[j].transpose();
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
  gamma_.assign(m, Vec3::Zero());
  poly_ = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(terms, 3);
  if (!lu.isInvertible()) return;
  // Refinement steps: the residual of one solve grows with |γ|, which grows with ρ over the
  // centre spacing; a correction brings it back to rounding of the data.
  Eigen::MatrixXd x = lu.solve(rhs);
  for (int step = 0; step < 2; ++step) x += lu.solve(rhs - system * x);
  if (!x.allFinite()) return;
  for (int k = 0; k < m; ++k) gamma_[k] = x.row(k).transpose();
  poly_ = x.bottomRows(terms);
  fitted_ = true;
  for (int k = 0; k < m; ++k) residual_ = std::max(residual_, (evaluate(centres_[k]) - displacements[k]).norm());
}

Vec3 RbfDisplacement::radialPart(const Vec3& v) const {
  Vec3 sum = Vec3::Zero();
  for (size_t k = 0; k < centres_.size(); ++k) {
    const double phi = basis(v, centres_[k]);
    if (phi != 0) sum += phi * gamma_[k];
  }
  return sum;
}

Vec3 RbfDisplacement::polynomialPart(const Vec3& v) const {
  Vec3 p = poly_.row(0).transpose();
  const Vec3 offset = v - mean_;
  for (int i = 0; i < directions_.cols(); ++i) p += offset.dot(directions_.col(i)) * poly_.row(i + 1).transpose();
  return p;
}

Vec3 RbfDisplacement::displace(const Vec3& v) const {
  const Vec3 f = evaluate(v);
  return (v + f - f.dot(v) * v).normalized();
}

}  // namespace sm
