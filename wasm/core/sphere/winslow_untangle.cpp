#include "sphere/winslow_untangle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "mesh/predicates.h"
#include "sphere/sphere_check.h"
#include "sphere/spherical_geometry.h"

namespace sm {
namespace {

double chi(double d, double epsilon) { return 0.5 * (d + std::sqrt(epsilon * epsilon + d * d)); }

// An orthonormal tangent basis at the unit vector n (e2 = n × e1: counter-clockwise seen from
// outside).
void tangentBasis(const Vec3& n, Vec3& e1, Vec3& e2) {
  const Vec3 any = std::abs(n.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
  e1 = (any - any.dot(n) * n).normalized();
  e2 = n.cross(e1);
}

// The energy of triangle (a, b, c) with A = R⁻¹ (corner a first), adding its gradient in each
// corner to ga, gb, gc.
double triangleEnergy(const Vec3& a, const Vec3& b, const Vec3& c, const Eigen::Matrix2d& A, double restArea,
                      double lambda, double epsilon, Vec3& ga, Vec3& gb, Vec3& gc) {
  Eigen::Matrix<double, 3, 2> M;
  M << b - a, c - a;
  const Eigen::Matrix<double, 3, 2> G = M * A;
  const double s = G.squaredNorm();
  const double scale = 1 / (2 * restArea);
  const double det = a.dot(b.cross(c)) * scale;
  const double root = std::sqrt(epsilon * epsilon + det * det);
  const double chi = 0.5 * (det + root);
  const double N = s + lambda * (det * det + 1);
  const Eigen::Matrix<double, 3, 2> dM = 2 * G * A.transpose();
  // dE = restArea (dN / χ − N χ' dD / χ²), dN = ds + 2λD dD.
  const double kS = restArea / chi;
  const double kD = restArea * (2 * lambda * det / chi - N / (chi * root));
  ga += kS * -(dM.col(0) + dM.col(1)) + kD * scale * b.cross(c);
  gb += kS * dM.col(0) + kD * scale * c.cross(a);
  gc += kS * dM.col(1) + kD * scale * a.cross(b);
  return restArea * N / chi;
}

}  // namespace

void WinslowUntangleOptions::validate() const {
  if (!(areaWeight >= 0)) throw InputError("Winslow untangling option out of range: areaWeight must be >= 0");
  if (!(areaFloor >= 0 && areaFloor < 1)) throw InputError("Winslow untangling option out of range: areaFloor must be in [0, 1)");
  if (maxRounds < 1 || iterationsPerRound < 1)
    throw InputError("Winslow untangling option out of range: rounds and iterations must be >= 1");
  if (!(maxEpsilon > 0)) throw InputError("Winslow untangling option out of range: maxEpsilon must be > 0");
  if (!(epsilonDecay > 0 && epsilonDecay <= 1)) throw InputError("Winslow untangling option out of range: epsilonDecay must be in (0, 1]");
}

double winslowEnergy(const std::array<Vec3, 3>& rest, const std::array<Vec3, 3>& now, double areaWeight, double epsilon) {
  const Eigen::Matrix2d R = planarEdges(rest[0], rest[1], rest[2]);
  const double area = 0.5 * rest[0].dot(rest[1].cross(rest[2]));
  Vec3 ga = Vec3::Zero(), gb = Vec3::Zero(), gc = Vec3::Zero();
  return triangleEnergy(now[0], now[1], now[2], R.inverse(), area, areaWeight, epsilon, ga, gb, gc) / area;
}

WinslowUntangleResult untangleWinslow(SegmentSphere& sphere, const std::vector<Vec3>& rest,
                                      const std::vector<uint8_t>& held, const WinslowUntangleOptions& options) {
  options.validate();
  const int V = static_cast<int>(sphere.sphere.size());
  const int T = static_cast<int>(sphere.triangles.size());
  if (static_cast<int>(rest.size()) != V || static_cast<int>(held.size()) != V)
    throw InputError("Winslow untangling: rest positions and held flags must have one entry per vertex");
  const double lambda = options.areaWeight;

  // Rest shapes: each chord triangle as it was, slivers replaced by equilateral triangles.
  std::vector<Eigen::Matrix2d> restEdges(T);
  std::vector<double> restArea(T);
  double mean = 0;
  for (int t = 0; t < T; ++t) {
    const auto& tri = sphere.triangles[t];
    restEdges[t] = planarEdges(rest[tri[0]], rest[tri[1]], rest[tri[2]]);
    restArea[t] = 0.5 * rest[tri[0]].dot(rest[tri[1]].cross(rest[tri[2]]));
    mean += std::max(restArea[t], 0.0) / T;
  }
  const double floorArea = std::max(options.areaFloor * mean, 1e-300);
  for (int t = 0; t < T; ++t) {
    if (restArea[t] >= floorArea && std::abs(restEdges[t].determinant()) >= 2 * floorArea) continue;
    const double side = std::sqrt(4 * floorArea / std::sqrt(3.0));
    restEdges[t] << side, 0.5 * side, 0, 0.5 * std::sqrt(3.0) * side;
    restArea[t] = floorArea;
  }
  std::vector<std::array<Eigen::Matrix2d, 3>> cornerInverse(T);  // R⁻¹ with corner k first
  for (int t = 0; t < T; ++t) {
    const std::array<Vec2, 3> r{Vec2::Zero(), Vec2(restEdges[t].col(0)), Vec2(restEdges[t].col(1))};
    for (int k = 0; k < 3; ++k) {
      Eigen::Matrix2d R;
      R << r[(k + 1) % 3] - r[k], r[(k + 2) % 3] - r[k];
      cornerInverse[t][k] = R.inverse();
    }
  }

  auto folded = [&](int t) {
    const auto& tri = sphere.triangles[t];
    return orientSphere(sphere.sphere[tri[0]], sphere.sphere[tri[1]], sphere.sphere[tri[2]]) <= 0;
  };
  auto countFolded = [&] {
    int n = 0;
    for (int t = 0; t < T; ++t) n += folded(t);
    return n;
  };
  auto minDet = [&] {
    double least = std::numeric_limits<double>::infinity();
    for (int t = 0; t < T; ++t) {
      const auto& tri = sphere.triangles[t];
      least = std::min(least, sphere.sphere[tri[0]].dot(sphere.sphere[tri[1]].cross(sphere.sphere[tri[2]])) / (2 * restArea[t]));
    }
    return least;
  };

  WinslowUntangleResult result;
  result.invertedBefore = countFolded();
  // The free vertices' tangent coordinates: x_v = normalize(p_v + E_v u_v), re-based every round.
  std::vector<int> freeVertices;
  for (int v = 0; v < V; ++v)
    if (!held[v]) freeVertices.push_back(v);
  const int n = 2 * static_cast<int>(freeVertices.size());
  std::vector<Vec3> base(V), e1(V), e2(V), gradient3(V);
  std::vector<Vec3> x = sphere.sphere;
  auto place = [&](const Eigen::VectorXd& u) {
    for (std::size_t i = 0; i < freeVertices.size(); ++i) {
      const int v = freeVertices[i];
      x[v] = (base[v] + u[2 * i] * e1[v] + u[2 * i + 1] * e2[v]).normalized();
    }
  };
  auto evaluate = [&](const Eigen::VectorXd& u, double epsilon, Eigen::VectorXd& g) {
    place(u);
    std::fill(gradient3.begin(), gradient3.end(), Vec3::Zero());
    double e = 0;
    for (int t = 0; t < T; ++t) {
      const auto& tri = sphere.triangles[t];
      e += triangleEnergy(x[tri[0]], x[tri[1]], x[tri[2]], cornerInverse[t][0], restArea[t], lambda, epsilon,
                          gradient3[tri[0]], gradient3[tri[1]], gradient3[tri[2]]);
    }
    g.resize(n);
    for (std::size_t i = 0; i < freeVertices.size(); ++i) {
      const int v = freeVertices[i];
      const Vec3 y = base[v] + u[2 * i] * e1[v] + u[2 * i + 1] * e2[v];
      const Vec3 tangent = (gradient3[v] - x[v] * x[v].dot(gradient3[v])) / y.norm();
      g[2 * i] = tangent.dot(e1[v]);
      g[2 * i + 1] = tangent.dot(e2[v]);
    }
    return e;
  };
  // L-BFGS (two-loop recursion, Armijo backtracking) on E_ε from the current positions.
  auto minimize = [&](double epsilon, int iterations) {
    for (int v : freeVertices) {
      base[v] = sphere.sphere[v];
      tangentBasis(base[v], e1[v], e2[v]);
    }
    constexpr int kMemory = 8;
    std::vector<Eigen::VectorXd> S, Y;
    std::vector<double> rho;
    Eigen::VectorXd u = Eigen::VectorXd::Zero(n), g, gNext, uNext;
    double f = evaluate(u, epsilon, g);
    const double start = f;
    for (int it = 0; it < iterations; ++it) {
      ++result.iterations;
      Eigen::VectorXd d = -g;
      std::vector<double> alpha(S.size());
      for (int k = static_cast<int>(S.size()) - 1; k >= 0; --k) {
        alpha[k] = rho[k] * S[k].dot(d);
        d -= alpha[k] * Y[k];
      }
      if (!S.empty()) d *= S.back().dot(Y.back()) / Y.back().squaredNorm();
      else d *= 1e-3 / std::max(g.lpNorm<Eigen::Infinity>(), 1e-300);
      for (std::size_t k = 0; k < S.size(); ++k) d += S[k] * (alpha[k] - rho[k] * Y[k].dot(d));
      double slope = g.dot(d);
      if (!(slope < 0)) {
        S.clear(), Y.clear(), rho.clear();
        d = -g * (1e-3 / std::max(g.lpNorm<Eigen::Infinity>(), 1e-300));
        slope = g.dot(d);
      }
      double step = 1, fNext = f;
      bool accepted = false;
      for (int halving = 0; halving < 40; ++halving, step *= 0.5) {
        uNext = u + step * d;
        fNext = evaluate(uNext, epsilon, gNext);
        if (std::isfinite(fNext) && fNext <= f + 1e-4 * step * slope) {
          accepted = true;
          break;
        }
      }
      if (!accepted) break;
      const Eigen::VectorXd sk = uNext - u, yk = gNext - g;
      u = uNext, g = gNext;
      const double progress = f - fNext;
      f = fNext;
      if (sk.dot(yk) > 1e-12 * sk.norm() * yk.norm()) {
        if (static_cast<int>(S.size()) == kMemory) S.erase(S.begin()), Y.erase(Y.begin()), rho.erase(rho.begin());
        S.push_back(sk), Y.push_back(yk), rho.push_back(1 / sk.dot(yk));
      }
      if (progress < 1e-9 * std::abs(f)) break;
    }
    place(u);
    sphere.sphere = x;
    return std::pair(start, f);
  };

  // ε by Garanzha et al.'s rule: it shrinks with the energy's progress, and faster while the
  // most folded triangle is far from its barrier.
  double least = minDet();
  double epsilon = std::min(std::sqrt(1e-12 + 0.04 * least * least * (least < 0)), options.maxEpsilon);
  for (int round = 0; round < options.maxRounds; ++round) {
    if (countFolded() == 0 && isBijective(sphere)) break;
    ++result.rounds;
    const auto [before, after] = minimize(epsilon, options.iterationsPerRound);
    least = minDet();
    const double sigma = std::max(1 - after / before, 0.1);
    const double mu = (1 - sigma) * chi(least, epsilon);
    const double was = epsilon;
    epsilon = least < mu ? 2 * std::sqrt(mu * (mu - least)) : 1e-8;
    epsilon = std::max(epsilon, options.epsilonDecay * was);
  }
  result.invertedAfter = countFolded();
  result.bijective = result.invertedAfter == 0 && isBijective(sphere);
  return result;
}

}  // namespace sm
