#include "sphere/distortion_relax.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include "mesh/predicates.h"
#include "sphere/spherical_geometry.h"

namespace sm {
namespace {

using Rest = std::array<Vec2, 3>;
using Role = SegmentSphere::TriangleRole;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The vertices a relaxation moves: active, movable by their role, and not held.
bool movesIn(const SegmentSphere& sphere, const ProgressiveMesh& mesh, const std::vector<uint8_t>& held, int v) {
  return mesh.isVertexActive(v) && sphere.isMovable(v) && (static_cast<std::size_t>(v) >= held.size() || !held[v]);
}

// A 3D triangle in a frame of its plane: a at the origin, b on the x axis, c above it.
Rest flatten(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Eigen::Matrix2d E = planarEdges(a, b, c);
  return {Vec2::Zero(), E.col(0), E.col(1)};
}

Rest equilateral(double area) {
  const double l = std::sqrt(4 * area / std::sqrt(3.0));
  return {Vec2::Zero(), Vec2(l, 0), Vec2(0.5 * l, 0.5 * std::sqrt(3.0) * l)};
}

double restArea(const Rest& r) {
  const Vec2 e1 = r[1] - r[0], e2 = r[2] - r[0];
  return 0.5 * (e1.x() * e2.y() - e1.y() * e2.x());
}

// One triangle seen from its moving corner x, the other two corners p, q fixed. The chord map is
// J(x) = [p − x, q − x]·M = P − x·cᵀ (M the inverse rest edge matrix at that corner).
struct Term {
  Eigen::Matrix<double, 3, 2> P;
  Vec2 c;
  Vec3 pq;           // p × q: det(x, p, q) = x · pq
  Vec3 pPlusQ;       // 1 + x·p + p·q + q·x = x · pPlusQ + onePlusPQ
  double onePlusPQ;
  double areaScale;  // 1 / (s · rest area)
  double lambda;

  // Energy at x and, if `gradient`, its 3D gradient added there. +inf if degenerate.
  double evaluate(const Vec3& x, Vec3* gradient) const {
    const double det = x.dot(pq);
    if (!(det > 0)) return kInf;
    const Eigen::Matrix<double, 3, 2> J = P - x * c.transpose();
    const Vec3 j1 = J.col(0), j2 = J.col(1);
    const Vec3 n = j1.cross(j2);
    const double F = J.squaredNorm(), D = n.squaredNorm();
    if (!(D > 0)) return kInf;
    const double rootD = std::sqrt(D);
    // 4·tan(E/4) = 4·det / (den + √(den² + det²)), with tan(E/2) = det / den.
    const double den = x.dot(pPlusQ) + onePlusPQ;
    const double r = std::sqrt(den * den + det * det), g = den + r;
    if (!(g > 0)) return kInf;
    const double a = 4 * det / g * areaScale;
    if (gradient) {
      const Vec3 gradF = -2 * (J * c);
      const Vec3 gradD = 2 * (c.y() * j1 - c.x() * j2).cross(n);
      const Vec3 gradG = pPlusQ + (den * pPlusQ + det * pq) / r;
      const Vec3 gradA = (4 * areaScale / (g * g)) * (g * pq - det * gradG);
      *gradient += gradF / (2 * rootD) - (F / (4 * D * rootD)) * gradD + lambda * (1 - 1 / (a * a)) * gradA;
    }
    return F / (2 * rootD) + lambda * (a + 1 / a);
  }
};

Term makeTerm(const Rest& rest, double s, double lambda, int k, const Vec3& p, const Vec3& q) {
  Eigen::Matrix2d E;
  E.col(0) = rest[(k + 1) % 3] - rest[k];
  E.col(1) = rest[(k + 2) % 3] - rest[k];
  const Eigen::Matrix2d M = E.inverse();
  Term t;
  t.P = p * M.row(0) + q * M.row(1);
  t.c = (M.row(0) + M.row(1)).transpose();
  t.pq = p.cross(q);
  t.pPlusQ = p + q;
  t.onePlusPQ = 1 + p.dot(q);
  t.areaScale = 1 / (s * restArea(rest));
  t.lambda = lambda;
  return t;
}


using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

// E of one triangle with its gradient and Hessian in its three corners' coordinates (R⁹, corner
// k at rows 3k…3k+2). False (and nothing set) where E is +inf.
//  - MIPS: J = Σ_k x_k·C_k (C_k the rows of the rest edges' inverse, corner 0 taking minus their
//    sum), f = F / (2√D), F = ‖J‖², D = ‖j1 × j2‖²: a function of J (6 numbers), linear in x.
//  - Area: a = 4κ·det / (den + r), r = √(den² + det²), det = x0·(x1 × x2), den = 1 + Σ x_i·x_j:
//    λ(a + 1/a) through the two scalars det and den, whose own Hessians are constant blocks.
bool triangleEnergyHessian(const Rest& rest, double s, double lambda, const std::array<Vec3, 3>& x, double& energy,
                           Vec9& gradient, Mat9& hessian) {
  Eigen::Matrix2d E;
  E.col(0) = rest[1] - rest[0];
  E.col(1) = rest[2] - rest[0];
  const Eigen::Matrix2d M = E.inverse();
  // j_c = Σ_k C(k, c)·x_k.
  Eigen::Matrix<double, 3, 2> C;
  C.row(1) = M.row(0);
  C.row(2) = M.row(1);
  C.row(0) = -(M.row(0) + M.row(1));
  const Vec3 j1 = C(0, 0) * x[0] + C(1, 0) * x[1] + C(2, 0) * x[2];
  const Vec3 j2 = C(0, 1) * x[0] + C(1, 1) * x[1] + C(2, 1) * x[2];
  const double det = x[0].dot(x[1].cross(x[2]));
  const double F = j1.squaredNorm() + j2.squaredNorm();
  const double a11 = j1.squaredNorm(), a22 = j2.squaredNorm(), a12 = j1.dot(j2);
  const double D = a11 * a22 - a12 * a12;
  const double den = 1 + x[0].dot(x[1]) + x[1].dot(x[2]) + x[2].dot(x[0]);
  const double r = std::sqrt(den * den + det * det), g = den + r;
  if (!(det > 0) || !(D > 0) || !(g > 0)) return false;
  const double kappa = 1 / (s * restArea(rest));
  const double a = 4 * kappa * det / g;
  const double rootD = std::sqrt(D);
  energy = F / (2 * rootD) + lambda * (a + 1 / a);

  // MIPS in J: ∇f = f_F ∇F + f_D ∇D, ∇²f = f_F ∇²F + f_D ∇²D + f_FD (∇F∇Dᵀ + ∇D∇Fᵀ) + f_DD ∇D∇Dᵀ.
  const double fF = 1 / (2 * rootD), fD = -F / (4 * D * rootD);
  const double fFD = -1 / (4 * D * rootD), fDD = 3 * F / (8 * D * D * rootD);
  Eigen::Matrix<double, 6, 1> dF, dD;
  dF << 2 * j1, 2 * j2;
  dD << 2 * a22 * j1 - 2 * a12 * j2, 2 * a11 * j2 - 2 * a12 * j1;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 6, 6> hD;
  hD.block<3, 3>(0, 0) = 2 * a22 * I - 2 * j2 * j2.transpose();
  hD.block<3, 3>(3, 3) = 2 * a11 * I - 2 * j1 * j1.transpose();
  hD.block<3, 3>(0, 3) = 4 * j1 * j2.transpose() - 2 * j2 * j1.transpose() - 2 * a12 * I;
  hD.block<3, 3>(3, 0) = hD.block<3, 3>(0, 3).transpose();
  const Eigen::Matrix<double, 6, 1> gJ = fF * dF + fD * dD;
  const Eigen::Matrix<double, 6, 6> hJ = 2 * fF * Eigen::Matrix<double, 6, 6>::Identity() + fD * hD +
                                         fFD * (dF * dD.transpose() + dD * dF.transpose()) + fDD * dD * dD.transpose();
  for (int k = 0; k < 3; ++k) {
    gradient.segment<3>(3 * k) = C(k, 0) * gJ.head<3>() + C(k, 1) * gJ.tail<3>();
    for (int l = 0; l < 3; ++l)
      hessian.block<3, 3>(3 * k, 3 * l) = C(k, 0) * C(l, 0) * hJ.block<3, 3>(0, 0) + C(k, 0) * C(l, 1) * hJ.block<3, 3>(0, 3) +
                                          C(k, 1) * C(l, 0) * hJ.block<3, 3>(3, 0) + C(k, 1) * C(l, 1) * hJ.block<3, 3>(3, 3);
  }

  // Area through (det, den): a_det = 4κ·den/(r g), a_den = −4κ·det/(r g), and their derivatives.
  const double q = r * g;
  const double aDet = 4 * kappa * den / q, aDen = -4 * kappa * det / q;
  const double qDet = det * (g + r) / r, qDen = g * g / r;
  const double aDetDet = -4 * kappa * den * qDet / (q * q);
  const double aDetDen = 4 * kappa * (q - den * qDen) / (q * q);
  const double aDenDen = 4 * kappa * det * qDen / (q * q);
  const double hA = lambda * (1 - 1 / (a * a)), hAA = 2 * lambda / (a * a * a);
  const double hDet = hA * aDet, hDen = hA * aDen;
  Eigen::Matrix2d h2;
  h2 << hAA * aDet * aDet + hA * aDetDet, hAA * aDet * aDen + hA * aDetDen,
        hAA * aDet * aDen + hA * aDetDen, hAA * aDen * aDen + hA * aDenDen;
  Eigen::Matrix<double, 9, 2> d2;  // ∇det, ∇den
  for (int k = 0; k < 3; ++k) {
    const Vec3& p = x[(k + 1) % 3];
    const Vec3& q3 = x[(k + 2) % 3];
    d2.block<3, 1>(3 * k, 0) = p.cross(q3);
    d2.block<3, 1>(3 * k, 1) = p + q3;
  }
  gradient += hDet * d2.col(0) + hDen * d2.col(1);
  hessian += d2 * h2 * d2.transpose();
  for (int k = 0; k < 3; ++k) {
    const int l = (k + 1) % 3, m = (k + 2) % 3;
    // ∂²det/∂x_k∂x_l = −[x_m]×, ∂²den/∂x_k∂x_l = I (k ≠ l).
    hessian.block<3, 3>(3 * k, 3 * l) += -hDet * crossMatrix(x[m]) + hDen * I;
    hessian.block<3, 3>(3 * l, 3 * k) += hDet * crossMatrix(x[m]) + hDen * I;
  }
  return true;
}

}  // namespace

double areaMeasure(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double det = std::abs(a.dot(b.cross(c)));
  const double den = 1 + a.dot(b) + b.dot(c) + c.dot(a);
  const double g = den + std::sqrt(den * den + det * det);
  return g > 0 ? 4 * det / g : kInf;
}

bool relaxEnergyHessian(const std::array<Vec2, 3>& rest, double s, double areaWeight, const std::array<Vec3, 3>& x,
                        double& energy, Eigen::Matrix<double, 9, 1>& gradient, Eigen::Matrix<double, 9, 9>& hessian) {
  if (!(restArea(rest) > 0) || !(s > 0)) return false;
  return triangleEnergyHessian(rest, s, areaWeight, x, energy, gradient, hessian);
}

double relaxEnergy(const Rest& rest, double s, double areaWeight, const std::array<Vec3, 3>& x) {
  if (!(restArea(rest) > 0) || !(s > 0)) return kInf;
  return makeTerm(rest, s, areaWeight, 0, x[1], x[2]).evaluate(x[0], nullptr);
}

namespace {

// s: the spherical area (areaMeasure) of the counted triangles per unit rest area.
double sphereScaleOf(const ProgressiveMesh& mesh, const std::vector<Vec3>& X, const std::vector<uint8_t>& counted,
                     double restTotal) {
  double area = 0;
  for (int t = 0; t < mesh.triangleSlots(); ++t)
    if (counted[t]) {
      const auto& tri = mesh.triangle(t);
      area += areaMeasure(X[tri[0]], X[tri[1]], X[tri[2]]);
    }
  return area / restTotal;
}

// Solver::GlobalNewton (see the header): projected Newton steps over every movable vertex at
// once, at most `limit` of them. `stalled` when a step found no descent that keeps every triangle
// counter-clockwise with its shape margin (one triangle at its margin blocks the whole step).
int relaxGlobalNewton(SegmentSphere& sphere, const ProgressiveMesh& mesh, const DistortionRelaxOptions& options,
                      const std::vector<uint8_t>& held, const std::vector<Rest>& rest,
                      const std::vector<uint8_t>& counted, double restTotal, const std::function<void()>& afterSweep,
                      int limit, bool& stalled) {
  stalled = false;
  std::vector<Vec3>& X = sphere.sphere;
  const int T = mesh.triangleSlots();
  std::vector<int> index(mesh.vertexSlots(), -1);
  int M = 0;
  for (int v = 0; v < mesh.vertexSlots(); ++v)
    if (movesIn(sphere, mesh, held, v)) index[v] = M++;
  if (M == 0) return 0;
  std::vector<int> active;   // counted triangles with a movable corner: the energy that changes
  std::vector<int> checked;  // all triangles with a movable corner: orientation and margin kept
  for (int t = 0; t < T; ++t) {
    if (!mesh.isTriangleActive(t)) continue;
    const auto& tri = mesh.triangle(t);
    if (index[tri[0]] < 0 && index[tri[1]] < 0 && index[tri[2]] < 0) continue;
    checked.push_back(t);
    if (counted[t]) active.push_back(t);
  }
  auto sphereScale = [&] { return sphereScaleOf(mesh, X, counted, restTotal); };
  auto energyOf = [&](const std::vector<Vec3>& Y, double s) {
    double e = 0;
    for (int t : active) {
      const auto& tri = mesh.triangle(t);
      e += relaxEnergy(rest[t], s, options.areaWeight, {Y[tri[0]], Y[tri[1]], Y[tri[2]]});
    }
    return e;
  };
  std::vector<Vec3> e1(M), e2(M);
  std::vector<Vec3> Y = X;
  Eigen::VectorXd g(2 * M), d(2 * M);
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseMatrix<double> H(2 * M, 2 * M);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  bool analyzed = false;
  std::vector<double> floorOf(T, 0.0);
  Vec9 g9;
  Mat9 H9;
  std::array<Eigen::Matrix<double, 3, 2>, 3> basis;

  double s = sphereScale();
  double energy = energyOf(X, s);
  int iterations = 0;
  while (iterations < limit) {
    for (int v = 0; v < mesh.vertexSlots(); ++v)
      if (index[v] >= 0) e1[index[v]] = X[v].unitOrthogonal(), e2[index[v]] = X[v].cross(e1[index[v]]);
    g.setZero();
    triplets.clear();
    for (int t : active) {
      const auto& tri = mesh.triangle(t);
      // The triangle's gradient and Hessian in its movable corners' tangent coordinates: corner k
      // at y_k(u) = normalize(x_k + u1·e1 + u2·e2), so ∂y/∂u = (e1 e2) and ∂²y/∂u_a∂u_b = −δ_ab·x_k.
      double et = 0;
      if (!triangleEnergyHessian(rest[t], s, options.areaWeight, {X[tri[0]], X[tri[1]], X[tri[2]]}, et, g9, H9)) continue;
      Eigen::Matrix<double, 6, 1> g0 = Eigen::Matrix<double, 6, 1>::Zero();
      Eigen::Matrix<double, 6, 6> Ht = Eigen::Matrix<double, 6, 6>::Identity();
      for (int k = 0; k < 3; ++k) {
        const int i = index[tri[k]];
        if (i < 0) continue;
        basis[k] << e1[i], e2[i];
        g0.segment<2>(2 * k) = basis[k].transpose() * g9.segment<3>(3 * k);
      }
      for (int k = 0; k < 3; ++k) {
        if (index[tri[k]] < 0) continue;
        for (int l = 0; l < 3; ++l) {
          if (index[tri[l]] < 0) continue;
          Ht.block<2, 2>(2 * k, 2 * l) = basis[k].transpose() * H9.block<3, 3>(3 * k, 3 * l) * basis[l];
        }
        Ht.block<2, 2>(2 * k, 2 * k) -= g9.segment<3>(3 * k).dot(X[tri[k]]) * Eigen::Matrix2d::Identity();
      }
      if (!Ht.allFinite() || !g0.allFinite()) continue;
      // Projected to positive semi-definite where it is not already (a 6×6 Cholesky is far
      // cheaper than the eigensolver). Fixed corners' rows stay the identity and are not assembled.
      if (Eigen::LLT<Eigen::Matrix<double, 6, 6>>(Ht).info() != Eigen::Success) {
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(Ht);
        Ht = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() * eig.eigenvectors().transpose();
      }
      for (int a = 0; a < 3; ++a) {
        const int ia = index[tri[a]];
        if (ia < 0) continue;
        g[2 * ia] += g0[2 * a];
        g[2 * ia + 1] += g0[2 * a + 1];
        for (int b = 0; b < 3; ++b) {
          const int ib = index[tri[b]];
          if (ib < 0) continue;
          for (int p = 0; p < 2; ++p)
            for (int q = 0; q < 2; ++q) triplets.emplace_back(2 * ia + p, 2 * ib + q, Ht(2 * a + p, 2 * b + q));
        }
      }
    }
    // A small multiple of the mean diagonal keeps the system definite (fixed corners pin it
    // only where they touch).
    double trace = 0;
    for (const auto& tr : triplets) if (tr.row() == tr.col()) trace += tr.value();
    const double mu = 1e-6 * trace / (2 * M) + 1e-12;
    for (int i = 0; i < 2 * M; ++i) triplets.emplace_back(i, i, mu);
    H.setFromTriplets(triplets.begin(), triplets.end());
    if (!analyzed) solver.analyzePattern(H), analyzed = true;
    solver.factorize(H);
    if (solver.info() == Eigen::Success) d = solver.solve(-g);
    if (solver.info() != Eigen::Success || !d.allFinite() || !(d.dot(g) < 0)) d = -g;
    // The step: no vertex moves more than a quarter radian (or half its triangles' shortest chord
    // where that is longer: the coarsest levels), then halving until the energy falls enough
    // (Armijo) and every triangle keeps its orientation and shape margin. Every triangle
    // counter-clockwise with the sphere covered once is an embedding; with steps this short the
    // cover cannot change, and requireBijective (sphere_check.h) checks both at the end.
    double alpha = 1;
    for (int t : checked) {
      const auto& tri = mesh.triangle(t);
      floorOf[t] = std::max(0.0, std::min(options.margin, shapeMargin(X[tri[0]], X[tri[1]], X[tri[2]])));
      const double shortest = std::sqrt(std::min({(X[tri[0]] - X[tri[1]]).squaredNorm(),
                                                  (X[tri[1]] - X[tri[2]]).squaredNorm(),
                                                  (X[tri[2]] - X[tri[0]]).squaredNorm()}));
      for (int k = 0; k < 3; ++k) {
        const int i = index[tri[k]];
        if (i < 0) continue;
        const double len = std::hypot(d[2 * i], d[2 * i + 1]);
        if (len > 0) alpha = std::min(alpha, std::max(0.5 * shortest, 0.25) / len);
      }
    }
    bool accepted = false;
    const double slope = d.dot(g);
    for (int halving = 0; halving < 30 && !accepted; ++halving, alpha *= 0.5) {
      for (int v = 0; v < mesh.vertexSlots(); ++v) {
        const int i = index[v];
        if (i >= 0) Y[v] = (X[v] + alpha * (d[2 * i] * e1[i] + d[2 * i + 1] * e2[i])).normalized();
      }
      bool ok = true;
      for (int t : checked) {
        const auto& tri = mesh.triangle(t);
        if (orientSphere(Y[tri[0]], Y[tri[1]], Y[tri[2]]) <= 0 ||
            shapeMargin(Y[tri[0]], Y[tri[1]], Y[tri[2]]) < floorOf[t]) { ok = false; break; }
      }
      if (!ok) continue;
      const double trial = energyOf(Y, s);
      if (trial < energy + 1e-4 * alpha * slope) {
        for (int v = 0; v < mesh.vertexSlots(); ++v)
          if (index[v] >= 0) X[v] = Y[v];
        accepted = true;
      }
    }
    ++iterations;
    if (!accepted) {
      stalled = true;
      break;
    }
    if (afterSweep) afterSweep();
    s = sphereScale();
    const double next = energyOf(X, s);
    const bool converged = !(energy - next > options.tolerance * energy);
    energy = next;
    if (converged) break;
  }
  return iterations;
}

}  // namespace

int relaxDistortion(SegmentSphere& sphere, const ProgressiveMesh& mesh, const DistortionRelaxOptions& options,
                    const std::vector<uint8_t>& held, const std::function<void()>& afterSweep) {
  if (options.maxSweeps <= 0) return 0;
  std::vector<Vec3>& X = sphere.sphere;
  // Rest positions: a shield's representative copy sits at the centre of the child's loop.
  std::vector<Vec3> restPosition = sphere.position;
  for (const auto& shield : sphere.shields) {
    if (shield.loop.empty()) continue;
    Vec3 centre = Vec3::Zero();
    for (int v : shield.loop) centre += sphere.position[v];
    restPosition[shield.representative] = centre / double(shield.loop.size());
  }
  // Rest shapes of the active own and shield triangles.
  const int T = mesh.triangleSlots();
  std::vector<Rest> rest(T);
  std::vector<uint8_t> counted(T, 0);
  double ownArea = 0;
  int own = 0;
  for (int t = 0; t < T; ++t) {
    if (!mesh.isTriangleActive(t) || sphere.triangleRole[t] == Role::Cap) continue;
    const auto& tri = mesh.triangle(t);
    rest[t] = flatten(restPosition[tri[0]], restPosition[tri[1]], restPosition[tri[2]]);
    if (sphere.triangleRole[t] == Role::Shield && options.shieldArea != 1)
      for (Vec2& corner : rest[t]) corner *= std::sqrt(options.shieldArea);
    counted[t] = 1;
    if (sphere.triangleRole[t] == Role::Own) ownArea += restArea(rest[t]), ++own;
  }
  const double floorArea = std::max(options.areaFloor * ownArea / std::max(1, own), 1e-300);
  double restTotal = 0;
  for (int t = 0; t < T; ++t) {
    if (!counted[t]) continue;
    if (!(restArea(rest[t]) > floorArea)) rest[t] = equilateral(floorArea);
    restTotal += restArea(rest[t]);
  }

  // The global solver hands over to a few vertex sweeps where one triangle blocks its step, then
  // takes over again.
  const bool global = options.solver == DistortionRelaxOptions::Solver::GlobalNewton;
  constexpr int kSweepsAfterStall = 3;
  int sweeps = 0, handBack = options.maxSweeps;
  auto newton = [&] {
    bool stalled = false;
    sweeps += relaxGlobalNewton(sphere, mesh, options, held, rest, counted, restTotal, afterSweep,
                                options.maxSweeps - sweeps, stalled);
    handBack = sweeps + kSweepsAfterStall;
    return stalled;
  };
  if (global && !newton()) return sweeps;
  std::vector<int> movable;
  for (int v = 0; v < mesh.vertexSlots(); ++v)
    if (movesIn(sphere, mesh, held, v)) movable.push_back(v);
  std::vector<double> step(mesh.vertexSlots(), 0.0);  // last accepted step per vertex (rad)
  std::vector<uint8_t> dirty(mesh.vertexSlots(), 0);  // to visit in the next sweep
  for (int v : movable) dirty[v] = 1;
  std::vector<Term> terms;
  std::vector<std::array<int, 2>> corners;

  // s: spherical area per unit rest area over the counted triangles; E at that s.
  auto sphereScale = [&] { return sphereScaleOf(mesh, X, counted, restTotal); };
  auto totalEnergy = [&](double s) {
    double e = 0;
    for (int t = 0; t < T; ++t)
      if (counted[t]) {
        const auto& tri = mesh.triangle(t);
        e += relaxEnergy(rest[t], s, options.areaWeight, {X[tri[0]], X[tri[1]], X[tri[2]]});
      }
    return e;
  };

  double s = sphereScale();
  double energy = totalEnergy(s);
  while (sweeps < options.maxSweeps) {
    bool anyDirty = false;
    for (int v : movable) {
      if (!dirty[v]) continue;
      dirty[v] = 0;
      terms.clear();
      corners.clear();
      double shortest = kInf;
      for (const int* it = mesh.vertexTrianglesBegin(v); it != mesh.vertexTrianglesEnd(v); ++it) {
        const auto& tri = mesh.triangle(*it);
        const int k = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
        const auto [p, q] = mesh.oppositeEdge(*it, v);
        corners.push_back({p, q});
        shortest = std::min(shortest, (X[v] - X[p]).norm());
        if (counted[*it]) terms.push_back(makeTerm(rest[*it], s, options.areaWeight, k, X[p], X[q]));
      }
      if (terms.empty()) continue;
      auto energyAt = [&](const Vec3& x, Vec3* gradient) {
        double e = 0;
        for (const Term& term : terms) e += term.evaluate(x, gradient);
        return e;
      };
      // Shape margin as in kernel_search.h: det >= margin · (longest chord)², or no worse than
      // now where a triangle is already below it.
      double floor = options.margin;
      for (const auto& [p, q] : corners) floor = std::min(floor, shapeMargin(X[v], X[p], X[q]));
      floor = std::max(floor, 0.0);
      auto inKernel = [&](const Vec3& x) {
        for (const auto& [p, q] : corners)
          if (orientSphere(x, X[p], X[q]) <= 0 || shapeMargin(x, X[p], X[q]) < floor) return false;
        return true;
      };
      // The energy's gradient in the chart y(u) = normalize(x + u1·e1 + u2·e2) around x.
      auto chartGradient = [&](const Vec3& x, const Vec3& e1, const Vec3& e2, const Vec2& u, double* e) -> Vec2 {
        const Vec3 z = x + u.x() * e1 + u.y() * e2;
        const double r = z.norm();
        const Vec3 y = z / r;
        Vec3 g = Vec3::Zero();
        const double value = energyAt(y, &g);
        if (e) *e = value;
        g -= g.dot(y) * y;
        return Vec2(g.dot(e1), g.dot(e2)) / r;
      };
      const Vec3 start = X[v];
      for (int iteration = 0; iteration < options.stepsPerVertex; ++iteration) {
        const Vec3 x = X[v];
        const Vec3 e1 = x.unitOrthogonal(), e2 = x.cross(e1);
        double e0 = 0;
        const Vec2 g = chartGradient(x, e1, e2, Vec2::Zero(), &e0);
        const double gn = g.norm();
        if (!(gn > 0) || !std::isfinite(e0)) break;
        // Newton direction from a finite-difference Hessian of the chart gradient; the gradient
        // where that Hessian is not positive definite.
        const double h = 1e-4 * shortest;
        Eigen::Matrix2d H;
        H.col(0) = (chartGradient(x, e1, e2, Vec2(h, 0), nullptr) - g) / h;
        H.col(1) = (chartGradient(x, e1, e2, Vec2(0, h), nullptr) - g) / h;
        H = 0.5 * (H + H.transpose()).eval();
        Vec2 d = -g;
        if (H.allFinite() && H.determinant() > 0 && H.trace() > 0) d = -H.inverse() * g;
        if (!(d.dot(g) < 0)) d = -g;
        // Full step first, at most half the shortest arc at v; Armijo backtracking.
        double alpha = std::min(options.overRelaxation, 0.5 * shortest / d.norm());
        if (d == -g) alpha = std::min(0.5 * shortest, step[v] > 0 ? 2 * step[v] : 0.1 * shortest) / gn;
        bool accepted = false;
        for (int halving = 0; halving < 24 && !accepted; ++halving, alpha *= 0.5) {
          const Vec3 y = (x + alpha * (d.x() * e1 + d.y() * e2)).normalized();
          if (energyAt(y, nullptr) < e0 + 1e-4 * alpha * d.dot(g) && inKernel(y)) {
            X[v] = y;
            step[v] = alpha * d.norm();
            accepted = true;
          }
        }
        if (!accepted) {
          step[v] = 0;
          break;
        }
      }
      // A move that matters changes the optimum of the neighbours: they (and v) go again.
      if ((start - X[v]).norm() > options.settled * shortest) {
        dirty[v] = 1;
        for (const auto& corner : corners) dirty[corner[0]] = 1;
        anyDirty = true;
      }
    }
    ++sweeps;
    if (afterSweep) afterSweep();
    s = sphereScale();
    const double next = totalEnergy(s);
    const bool converged = !(energy - next > options.tolerance * energy);
    energy = next;
    if (converged || !anyDirty) break;
    if (global && sweeps >= handBack && sweeps < options.maxSweeps) {
      if (!newton()) break;
      s = sphereScale();
      energy = totalEnergy(s);
      for (int v : movable) dirty[v] = 1;
    }
  }
  return sweeps;
}

}  // namespace sm
