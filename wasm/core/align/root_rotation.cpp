#include "align/root_rotation.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "align/input_checks.h"
#include "common/error.h"
#include "sphere/spherical_geometry.h"

namespace sm {

void RootRotationOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("root rotation option out of range: ") + what);
  };
  require(maxIterations >= 0, "max iterations must be >= 0");
  require(stepTolerance >= 0, "step tolerance must be >= 0");
}

double rootRotationCost(std::span<const Vec3> a, std::span<const Vec3> b, const Mat3& r) {
  if (a.empty()) return 0;
  double sum = 0;
  for (size_t j = 0; j < a.size(); ++j) {
    const double arc = arcLength(a[j], r * b[j]);
    sum += arc * arc;
  }
  return sum / static_cast<double>(a.size());
}

namespace {

constexpr double kParallel = 1e-12;  // |u × v| below which two unit vectors count as parallel

bool allParallel(std::span<const Vec3> v) {
  for (const Vec3& x : v)
    if (x.cross(v[0]).norm() > kParallel) return false;
  return true;
}

Mat3 expRotation(const Vec3& omega) {
  const double angle = omega.norm();
  if (!(angle > 0)) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

}  // namespace

RootRotation rootRotation(std::span<const Vec3> a, std::span<const Vec3> b, const RootRotationOptions& options) {
  static const char* where = "root rotation (Eq. 6.1)";
  options.validate();
  requireInput(a.size() == b.size(), where,
               "a has " + std::to_string(a.size()) + " vectors, b has " + std::to_string(b.size()));
  requireUnitVectors(a, "a", where);
  requireUnitVectors(b, "b", where);
  RootRotation out;
  if (a.empty()) return out;

  // Which direction, if any, the pairs leave free to twist about: A's common direction (fixed), or
  // B's common direction as rotated (it moves with R).
  const bool aParallel = allParallel(a), bParallel = allParallel(b);
  out.fit = aParallel || bParallel ? RotationFit::Minimal : RotationFit::Unique;

  Mat3 r = chordRotation(a, b);
  out.kabschCost = rootRotationCost(a, b, r);
  double cost = out.kabschCost;
  const int m = static_cast<int>(a.size());
  std::vector<Vec3> c(m);
  for (int it = 0; it < options.maxIterations && cost > 0; ++it) {
    // Gradient of (1/2) Σ arc² is −Σ c × e; the small-arc Hessian is Σ (I − c cᵀ).
    Mat3 hessian = Mat3::Zero();
    Vec3 rhs = Vec3::Zero();
    for (int j = 0; j < m; ++j) {
      c[j] = r * b[j];
      const Vec3 w = a[j] - a[j].dot(c[j]) * c[j];
      const double n = w.norm();
      if (n > 0) rhs += c[j].cross(std::atan2(n, a[j].dot(c[j])) / n * w);
      hessian += Mat3::Identity() - c[j] * c[j].transpose();
    }
    // Pseudo-inverse: the Hessian is singular exactly when all c_j are parallel.
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(hessian);
    const Vec3 lambda = eig.eigenvalues();
    Vec3 omega = Vec3::Zero();
    for (int i = 0; i < 3; ++i)
      if (lambda[i] > 1e-12 * lambda[2]) {
        const Vec3 e = eig.eigenvectors().col(i);
        omega += e.dot(rhs) / lambda[i] * e;
      }
    if (aParallel) omega -= omega.dot(a[0]) * a[0];
    else if (bParallel) omega -= omega.dot(c[0]) * c[0];
    if (!(omega.norm() > options.stepTolerance)) break;
    bool accepted = false;
    for (int halvings = 0; halvings < 40 && !accepted; ++halvings) {
      const Mat3 trial = orthonormalized(expRotation(omega) * r);
      const double trialCost = rootRotationCost(a, b, trial);
      if (trialCost < cost) r = trial, cost = trialCost, accepted = true;
      omega *= 0.5;
    }
    if (!accepted) break;
    ++out.iterations;
  }
  out.rotation = r;
  out.cost = cost;
  return out;
}

}  // namespace sm
