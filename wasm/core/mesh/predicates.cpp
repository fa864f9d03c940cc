#include "mesh/predicates.h"

#include <cfloat>
#include <cmath>

// The exact path needs IEEE double arithmetic with round-to-nearest-even, each operation rounded
// once, on its own: no x87 extended precision, no reassociation, and above all no contraction of
// a product and a following sum into one fused multiply-add, which would break two-product's
// error term. x86-64 (SSE2) and WebAssembly give the first. -ffast-math would break it:
#if defined(__FAST_MATH__)
#error "mesh/predicates.cpp must not be compiled with -ffast-math (exact arithmetic)"
#endif
static_assert(FLT_EVAL_METHOD == 0, "mesh/predicates.cpp needs double evaluated as double");
static_assert(DBL_MANT_DIG == 53, "mesh/predicates.cpp needs IEEE binary64");
// Contraction is switched off for this file by wasm/CMakeLists.txt (-ffp-contract=off, which both
// GCC and Clang accept); Clang also honours the pragma. (Today neither could contract anyway:
// baseline x86-64 has no FMA instruction and WebAssembly has no scalar one; the flag keeps it so
// under -march=native.) The filters below stay valid even under contraction: a fused operation
// rounds once where two would have rounded, so every term carries no more error factors than
// counted.
#if defined(__clang__)
#pragma clang fp contract(off)
#endif

namespace sm {
namespace {

thread_local std::uint64_t tExactCount = 0;

// ---------------------------------------------------------------------------------------------
// The filter's error bound.
//
// Let u = 2^-53, the unit roundoff of double. Within the header's precondition no operation
// underflows or overflows (every intermediate is 0 or a multiple of 2^-756 of magnitude below
// 2^610), so each operation obeys fl(x op y) = (x op y)(1 + d) with |d| <= u, and a computed
// value is 0 exactly when the real value it rounds is 0.
//
// Each determinant is a signed sum of monomials P_k: E = sum_k s_k P_k, with P_k a product of two
// (orient2d) or three input coordinates or coordinate differences. Evaluate it in a fixed
// order. Every rounding error multiplies the terms flowing through that operation by its own
// (1 + d), so the computed value is D = sum_k s_k P_k prod_{i<=n} (1 + d_ki), where n bounds the
// number of roundings a monomial goes through:
//   orient2d      (bx-ax)*(cy-ay) - (by-ay)*(cx-ax)
//                 2 differences + 1 product + 1 subtraction             n = 4
//   orientSphere  ax*(by*cz - bz*cy) + ay*(...) + az*(...)
//                 1 product + 1 subtraction + 1 product + 2 additions   n = 5
//   orient3d      adz*(bdx*cdy - bdy*cdx) + bdz*(...) + cdz*(...),  ad = a - d, ...
//                 3 differences + the 5 of orientSphere                 n = 8
// With |prod_{i<=n}(1 + d_i) - 1| <= g_n = nu / (1 - nu) (Higham, Accuracy and Stability of
// Numerical Algorithms, Lemma 3.1):
//   |D - E| <= g_n * P,   P = sum_k |P_k|.                                          (1)
// P is not known, but the permanent Q, computed with the same operations on absolute values
// (same order, same computed differences), has only nonnegative terms, each of them |P_k| times
// at most n factors (1 + d) >= 1 - u:
//   Q >= (1 - u)^n P.                                                               (2)
// The threshold T = fl(c * Q) >= c Q (1 - u). By (1) and (2), T >= |D - E| as soon as
//   c (1 - u)^(n+1) (1 - nu) >= nu.
// The product on the left is at least 1 - (2n + 1) u, so for c = n u + k u^2 the left side is at
// least nu + (k - n(2n + 1)) u^2 - (2n + 1) k u^3, which is >= nu whenever k > n(2n + 1) by more
// than (2n + 1) k u (a vanishing margin at u = 2^-53). Hence the constants
//   orient2d      n = 4, n(2n+1) = 36:   c = 4u + 64 u^2
//   orientSphere  n = 5, n(2n+1) = 55:   c = 5u + 128 u^2
//   orient3d      n = 8, n(2n+1) = 136:  c = 8u + 256 u^2
// (each exactly representable). If |D| > T then |D| > |D - E|, so E != 0 and sign(E) = sign(D).
// If Q = 0 every computed term is 0, hence every P_k is 0 and E = 0 exactly. Otherwise the
// filter cannot decide and the exact path runs. (Shewchuk's tighter 3u, 7u constants come from
// treating the last operation separately; the few more exact evaluations are not worth the
// longer argument.)
constexpr double kU = 0x1p-53;
constexpr double kBound2d = 4 * kU + 64 * kU * kU;
constexpr double kBoundSphere = 5 * kU + 128 * kU * kU;
constexpr double kBound3d = 8 * kU + 256 * kU * kU;
static_assert(kBound2d - 4 * kU == 64 * kU * kU, "the constant must be exactly representable");
static_assert(kBoundSphere - 5 * kU == 128 * kU * kU, "the constant must be exactly representable");
static_assert(kBound3d - 8 * kU == 256 * kU * kU, "the constant must be exactly representable");

// ---------------------------------------------------------------------------------------------
// Exact arithmetic on expansions (Shewchuk §2). An expansion is an array of n doubles of
// increasing magnitude, pairwise non-overlapping (the lowest set bit of each exceeds the highest
// of the one before) and without zero components; its value is their exact sum, and n = 0 means
// zero. Its sign is the sign of its last component, which exceeds the sum of all others in
// magnitude. The functions below return the length of their result and need round-to-nearest-
// even for the non-overlapping property (Shewchuk's Theorems 10, 13, 19); the exactness of the
// represented sum holds in any case, since every step is error-free.

// s + e = a + b exactly, s = fl(a + b) (Knuth's two-sum, valid for any magnitudes).
inline void twoSum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bVirtual = s - a;
  const double aVirtual = s - bVirtual;
  e = (a - aVirtual) + (b - bVirtual);
}

// p + e = a * b exactly, p = fl(a * b): the fused multiply-add rounds a*b - p once, and that
// value is representable.
inline void twoProduct(double a, double b, double& p, double& e) {
  p = a * b;
  e = std::fma(a, b, -p);
}

// h = e + f, for h with room for ne + nf components: merge both by magnitude, then carry a running
// sum through the merged sequence with two-sum, emitting the nonzero errors (Shewchuk's fast
// expansion sum with zero elimination, but with two-sum everywhere).
int sumExpansions(const double* e, int ne, const double* f, int nf, double* h) {
  const int total = ne + nf;
  if (total == 0) return 0;
  int i = 0, j = 0, n = 0;
  auto next = [&]() -> double {
    if (j == nf || (i < ne && std::abs(e[i]) < std::abs(f[j]))) return e[i++];
    return f[j++];
  };
  double q = next();
  for (int k = 1; k < total; ++k) {
    double s, err;
    twoSum(q, next(), s, err);
    if (err != 0) h[n++] = err;
    q = s;
  }
  if (q != 0) h[n++] = q;
  return n;
}

// h = b * e, for h with room for 2 ne components (Shewchuk's scale expansion with zero
// elimination).
int scaleExpansion(const double* e, int ne, double b, double* h) {
  if (ne == 0 || b == 0) return 0;
  int n = 0;
  double q, err;
  twoProduct(e[0], b, q, err);
  if (err != 0) h[n++] = err;
  for (int i = 1; i < ne; ++i) {
    double hi, lo, s;
    twoProduct(e[i], b, hi, lo);
    twoSum(q, lo, s, err);
    if (err != 0) h[n++] = err;
    twoSum(hi, s, q, err);
    if (err != 0) h[n++] = err;
  }
  if (q != 0) h[n++] = q;
  return n;
}

// h = -e.
int negateExpansion(const double* e, int ne, double* h) {
  for (int i = 0; i < ne; ++i) h[i] = -e[i];
  return ne;
}

int signOf(const double* e, int ne) { return ne == 0 ? 0 : (e[ne - 1] > 0 ? 1 : -1); }

// h = p*q - r*s exactly, at most 4 components.
int minor2(double p, double q, double r, double s, double* h) {
  double x[2], y[2];
  int nx = 0, ny = 0;
  double hi, lo;
  twoProduct(p, q, hi, lo);
  if (lo != 0) x[nx++] = lo;
  if (hi != 0) x[nx++] = hi;
  twoProduct(r, s, hi, lo);
  if (lo != 0) y[ny++] = -lo;
  if (hi != 0) y[ny++] = -hi;
  return sumExpansions(x, nx, y, ny, h);
}

// h = e + f + g, for h with room for ne + nf + ng components (at most 12 each here).
int sum3Expansions(const double* e, int ne, const double* f, int nf, const double* g, int ng,
                   double* h) {
  double ef[24];
  const int nef = sumExpansions(e, ne, f, nf, ef);
  return sumExpansions(ef, nef, g, ng, h);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Exact paths.

int orientSphereExact(const Vec3& a, const Vec3& b, const Vec3& c) {
  // a · (b × c) = ax (by cz - bz cy) + ay (bz cx - bx cz) + az (bx cy - by cx).
  double m[3][4], t[3][8], t01[16], det[24];
  int nm[3], nt[3];
  nm[0] = minor2(b.y(), c.z(), b.z(), c.y(), m[0]);
  nm[1] = minor2(b.z(), c.x(), b.x(), c.z(), m[1]);
  nm[2] = minor2(b.x(), c.y(), b.y(), c.x(), m[2]);
  for (int k = 0; k < 3; ++k) nt[k] = scaleExpansion(m[k], nm[k], a[k], t[k]);
  const int n01 = sumExpansions(t[0], nt[0], t[1], nt[1], t01);
  const int n = sumExpansions(t01, n01, t[2], nt[2], det);
  return signOf(det, n);
}

int orient3dExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // Nearby points (within a factor two of each other, coordinate by coordinate, by Sterbenz's
  // lemma) have exactly representable differences: then det[a-d, b-d, c-d] is orientSphere's
  // determinant of the computed differences, 4 times cheaper than the general case below.
  Vec3 rows[3];
  bool differencesExact = true;
  const Vec3* points[3] = {&a, &b, &c};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      double tail;
      twoSum((*points[r])[k], -d[k], rows[r][k], tail);
      differencesExact &= tail == 0;
    }
  if (differencesExact) return orientSphereExact(rows[0], rows[1], rows[2]);

  // Otherwise expand over the coordinates themselves: det[a-d, b-d, c-d] = det of the 4x4 matrix
  // with rows (p, 1), p = a, b, c, d,
  // = [abc] - [abd] + [acd] - [bcd] (expansion along the column of ones), and with
  // [pqr] = pz m(q,r) - qz m(p,r) + rz m(p,q), m(p,q) = px qy - py qx, grouped by z:
  //   az (m(b,c) - m(b,d) + m(c,d)) + bz (m(a,d) - m(a,c) - m(c,d))
  // + cz (m(a,b) - m(a,d) + m(b,d)) + dz (m(a,c) - m(a,b) - m(b,c)).
  double ab[4], ac[4], ad[4], bc[4], bd[4], cd[4];
  const int nab = minor2(a.x(), b.y(), a.y(), b.x(), ab);
  const int nac = minor2(a.x(), c.y(), a.y(), c.x(), ac);
  const int nad = minor2(a.x(), d.y(), a.y(), d.x(), ad);
  const int nbc = minor2(b.x(), c.y(), b.y(), c.x(), bc);
  const int nbd = minor2(b.x(), d.y(), b.y(), d.x(), bd);
  const int ncd = minor2(c.x(), d.y(), c.y(), d.x(), cd);
  double nAb[4], nAc[4], nAd[4], nBc[4], nBd[4], nCd[4];  // negations
  negateExpansion(ab, nab, nAb);
  negateExpansion(ac, nac, nAc);
  negateExpansion(ad, nad, nAd);
  negateExpansion(bc, nbc, nBc);
  negateExpansion(bd, nbd, nBd);
  negateExpansion(cd, ncd, nCd);

  double group[12], scaled[4][24];
  int ns[4];
  int ng = sum3Expansions(bc, nbc, nBd, nbd, cd, ncd, group);
  ns[0] = scaleExpansion(group, ng, a.z(), scaled[0]);
  ng = sum3Expansions(ad, nad, nAc, nac, nCd, ncd, group);
  ns[1] = scaleExpansion(group, ng, b.z(), scaled[1]);
  ng = sum3Expansions(ab, nab, nAd, nad, bd, nbd, group);
  ns[2] = scaleExpansion(group, ng, c.z(), scaled[2]);
  ng = sum3Expansions(ac, nac, nAb, nab, nBc, nbc, group);
  ns[3] = scaleExpansion(group, ng, d.z(), scaled[3]);

  double s01[48], s23[48], det[96];
  const int n01 = sumExpansions(scaled[0], ns[0], scaled[1], ns[1], s01);
  const int n23 = sumExpansions(scaled[2], ns[2], scaled[3], ns[3], s23);
  const int n = sumExpansions(s01, n01, s23, n23, det);
  return signOf(det, n);
}

int orient2dExact(const Vec2& a, const Vec2& b, const Vec2& c) {
  // With exactly representable differences (nearby points, as in orient3dExact), one minor.
  double bax, bay, cax, cay, t0, t1, t2, t3;
  twoSum(b.x(), -a.x(), bax, t0);
  twoSum(b.y(), -a.y(), bay, t1);
  twoSum(c.x(), -a.x(), cax, t2);
  twoSum(c.y(), -a.y(), cay, t3);
  if (t0 == 0 && t1 == 0 && t2 == 0 && t3 == 0) {
    double m[4];
    return signOf(m, minor2(bax, cay, bay, cax, m));
  }
  // Otherwise (b-a) x (c-a) = m(a,b) + m(b,c) + m(c,a), m(p,q) = px qy - py qx.
  double ab[4], bc[4], ca[4], det[12];
  const int nab = minor2(a.x(), b.y(), a.y(), b.x(), ab);
  const int nbc = minor2(b.x(), c.y(), b.y(), c.x(), bc);
  const int nca = minor2(c.x(), a.y(), c.y(), a.x(), ca);
  const int n = sum3Expansions(ab, nab, bc, nbc, ca, nca, det);
  return signOf(det, n);
}

// ---------------------------------------------------------------------------------------------
// Filtered predicates (bounds derived above).

// orientSphere is OrientSphereEdge for one query: one filter, the same computed terms either way.
OrientSphereEdge::OrientSphereEdge(const Vec3& b, const Vec3& c) : b_(b), c_(c) {
  // The minors m0 = m0a - m0b, … (b × c), and the permanent's |m0a| + |m0b|, …
  const double m0a = b.y() * c.z(), m0b = b.z() * c.y();
  const double m1a = b.z() * c.x(), m1b = b.x() * c.z();
  const double m2a = b.x() * c.y(), m2b = b.y() * c.x();
  cross_ = Vec3(m0a - m0b, m1a - m1b, m2a - m2b);
  permanent_ = Vec3(std::abs(m0a) + std::abs(m0b), std::abs(m1a) + std::abs(m1b), std::abs(m2a) + std::abs(m2b));
}

int OrientSphereEdge::orient(const Vec3& a) const {
  const double det = a.x() * cross_.x() + a.y() * cross_.y() + a.z() * cross_.z();
  const double perm = std::abs(a.x()) * permanent_.x() + std::abs(a.y()) * permanent_.y() + std::abs(a.z()) * permanent_.z();
  const double bound = kBoundSphere * perm;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  if (perm == 0) return 0;
  ++tExactCount;
  return orientSphereExact(a, b_, c_);
}

int orientSphere(const Vec3& a, const Vec3& b, const Vec3& c) { return OrientSphereEdge(b, c).orient(a); }

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double adx = a.x() - d.x(), ady = a.y() - d.y(), adz = a.z() - d.z();
  const double bdx = b.x() - d.x(), bdy = b.y() - d.y(), bdz = b.z() - d.z();
  const double cdx = c.x() - d.x(), cdy = c.y() - d.y(), cdz = c.z() - d.z();
  const double bdxcdy = bdx * cdy, bdycdx = bdy * cdx;
  const double cdxady = cdx * ady, cdyadx = cdy * adx;
  const double adxbdy = adx * bdy, adybdx = ady * bdx;
  const double det = adz * (bdxcdy - bdycdx) + bdz * (cdxady - cdyadx) + cdz * (adxbdy - adybdx);
  const double perm = std::abs(adz) * (std::abs(bdxcdy) + std::abs(bdycdx)) +
                      std::abs(bdz) * (std::abs(cdxady) + std::abs(cdyadx)) +
                      std::abs(cdz) * (std::abs(adxbdy) + std::abs(adybdx));
  const double bound = kBound3d * perm;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  if (perm == 0) return 0;
  ++tExactCount;
  return orient3dExact(a, b, c, d);
}

int orient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double left = (b.x() - a.x()) * (c.y() - a.y());
  const double right = (b.y() - a.y()) * (c.x() - a.x());
  const double det = left - right;
  const double perm = std::abs(left) + std::abs(right);
  const double bound = kBound2d * perm;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  if (perm == 0) return 0;
  ++tExactCount;
  return orient2dExact(a, b, c);
}

std::uint64_t exactPredicateCount() { return tExactCount; }
void resetExactPredicateCount() { tExactCount = 0; }

}  // namespace sm
