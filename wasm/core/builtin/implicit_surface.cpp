#include "builtin/implicit_surface.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace sm::builtin {

Primitive Primitive::cone(const Vec3& a, const Vec3& b, double ra, double rb, int joint,
                          double blend) {
  Primitive p;
  p.kind = Kind::RoundCone;
  p.a = a;
  p.b = b;
  p.ra = ra;
  p.rb = rb;
  p.joint = joint;
  p.blend = blend;
  return p;
}

Primitive Primitive::ellipsoid(const Vec3& centre, const Vec3& radii, int joint, double blend) {
  Primitive p;
  p.kind = Kind::Ellipsoid;
  p.a = centre;
  p.b = centre;
  p.radii = radii;
  p.ra = p.rb = radii.maxCoeff();
  p.joint = joint;
  p.blend = blend;
  return p;
}

namespace {

// Exact signed distance to a round cone (Quilez, "sdRoundCone" with arbitrary end points).
double sdRoundCone(const Vec3& p, const Vec3& a, const Vec3& b, double r1, double r2) {
  const Vec3 ba = b - a;
  const double l2 = ba.squaredNorm();
  if (l2 < 1e-16) return (p - a).norm() - std::max(r1, r2);
  const double rr = r1 - r2;
  const double a2 = l2 - rr * rr;
  const double il2 = 1.0 / l2;
  const Vec3 pa = p - a;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = (rr > 0 ? 1.0 : (rr < 0 ? -1.0 : 0.0)) * rr * rr * x2;
  const double sz = z > 0 ? 1.0 : (z < 0 ? -1.0 : 0.0);
  const double sy = y > 0 ? 1.0 : (y < 0 ? -1.0 : 0.0);
  if (sz * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - r2;
  if (sy * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - r1;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - r1;
}

// First-order distance bound to an axis-aligned ellipsoid (Quilez, "sdEllipsoid").
double sdEllipsoid(const Vec3& p, const Vec3& r) {
  const double k0 = p.cwiseQuotient(r).norm();
  const double k1 = p.cwiseQuotient(r.cwiseProduct(r)).norm();
  if (k1 < 1e-12) return -r.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}

}  // namespace

double Primitive::distance(const Vec3& p) const {
  if (kind == Kind::Ellipsoid) return sdEllipsoid(p - a, radii);
  return sdRoundCone(p, a, b, ra, rb);
}

void Primitive::bounds(Vec3& lo, Vec3& hi) const {
  if (kind == Kind::Ellipsoid) {
    lo = a - radii;
    hi = a + radii;
    return;
  }
  lo = (a.array() - ra).min(b.array() - rb).matrix();
  hi = (a.array() + ra).max(b.array() + rb).matrix();
}

double smoothMin(double a, double b, double k) {
  if (k <= 0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

ImplicitSurface::ImplicitSurface(std::vector<Primitive> primitives)
    : primitives_(std::move(primitives)) {
  SM_ASSERT(!primitives_.empty(), "an implicit surface needs at least one primitive");
  for (Primitive& p : primitives_) {
    p.boundCentre = 0.5 * (p.a + p.b);
    p.boundRadius = p.kind == Primitive::Kind::Ellipsoid
                        ? p.radii.maxCoeff()
                        : 0.5 * (p.b - p.a).norm() + std::max(p.ra, p.rb);
  }
}

double ImplicitSurface::value(const Vec3& p) const {
  double f = primitives_[0].distance(p);
  for (size_t i = 1; i < primitives_.size(); ++i) {
    const Primitive& s = primitives_[i];
    // A round cone lies inside its bounding sphere, so its exact distance is at least the
    // sphere's; beyond f + k it leaves the smooth union unchanged (exact culling).
    if (s.kind == Primitive::Kind::RoundCone &&
        (p - s.boundCentre).norm() - s.boundRadius >= f + s.blend)
      continue;
    f = smoothMin(f, s.distance(p), s.blend);
  }
  return f;
}

Vec3 ImplicitSurface::gradient(const Vec3& p, double fp) const {
  const double e = 1e-5;
  return Vec3(value(p + Vec3(e, 0, 0)) - fp, value(p + Vec3(0, e, 0)) - fp,
              value(p + Vec3(0, 0, e)) - fp) / e;
}

Vec3 ImplicitSurface::project(const Vec3& p, Vec3* normal) const {
  Vec3 q = p, g(0, 1, 0);
  for (int it = 0; it < 3; ++it) {
    const double f = value(q);
    g = gradient(q, f);
    const double g2 = g.squaredNorm();
    if (std::abs(f) < 1e-7 || g2 < 1e-12) break;
    q -= (f / g2) * g;
  }
  if (normal) {
    const double n = g.norm();
    *normal = n > 1e-12 ? Vec3(g / n) : Vec3(0, 1, 0);
  }
  return q;
}

void ImplicitSurface::bounds(Vec3& lo, Vec3& hi) const {
  primitives_[0].bounds(lo, hi);
  for (const Primitive& p : primitives_) {
    Vec3 l, h;
    p.bounds(l, h);
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(h);
  }
}

}  // namespace sm::builtin
