#include "sphere/distortion_relax.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh/predicates.h"
#include "sphere/spherical_geometry.h"

namespace sm {
namespace {

using Rest = std::array<Vec2, 3>;
using Role = SegmentSphere::TriangleRole;
constexpr double kInf = std::numeric_limits<double>::infinity();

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

}  // namespace

double areaMeasure(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double det = std::abs(a.dot(b.cross(c)));
  const double den = 1 + a.dot(b) + b.dot(c) + c.dot(a);
  const double g = den + std::sqrt(den * den + det * det);
  return g > 0 ? 4 * det / g : kInf;
}

double relaxEnergy(const Rest& rest, double s, double areaWeight, const std::array<Vec3, 3>& x) {
  if (!(restArea(rest) > 0) || !(s > 0)) return kInf;
  return makeTerm(rest, s, areaWeight, 0, x[1], x[2]).evaluate(x[0], nullptr);
}

int relaxDistortion(SegmentSphere& sphere, const ProgressiveMesh& mesh, const DistortionRelaxOptions& options,
                    const std::function<void()>& afterSweep) {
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

  std::vector<int> movable;
  for (int v = 0; v < mesh.vertexSlots(); ++v)
    if (mesh.isVertexActive(v) && sphere.isMovable(v)) movable.push_back(v);
  std::vector<double> step(mesh.vertexSlots(), 0.0);  // last accepted step per vertex (rad)
  std::vector<uint8_t> dirty(mesh.vertexSlots(), 0);  // to visit in the next sweep
  for (int v : movable) dirty[v] = 1;
  std::vector<Term> terms;
  std::vector<std::array<int, 2>> corners;

  // s: spherical area per unit rest area over the counted triangles; E at that s.
  auto sphereScale = [&] {
    double area = 0;
    for (int t = 0; t < T; ++t)
      if (counted[t]) {
        const auto& tri = mesh.triangle(t);
        area += areaMeasure(X[tri[0]], X[tri[1]], X[tri[2]]);
      }
    return area / restTotal;
  };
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
  int sweeps = 0;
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
  }
  return sweeps;
}

}  // namespace sm
