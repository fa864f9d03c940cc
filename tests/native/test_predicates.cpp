// Robust orientation predicates (mesh/predicates.h): hand-computed signs, exactly degenerate
// input answered 0, near-degenerate input on which plain double evaluation gets the sign wrong
// checked against an exact big-integer reference computed here independently, and the
// determinant's symmetries on millions of random near-degenerate cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "mesh/predicates.h"

namespace {

using sm::Vec2;
using sm::Vec3;

// ---------------------------------------------------------------------------------------------
// Exact reference: every double is m * 2^e with an integer |m| < 2^53, so a set of doubles scaled
// by a common power of two is a set of integers; the determinants are then polynomials in
// integers, evaluated here in fixed-width two's-complement big integers (no floating point).

struct BigInt {
  static constexpr int kLimbs = 24;  // 768 bits
  std::array<std::uint32_t, kLimbs> w{};

  static BigInt fromInt64(std::int64_t v) {
    BigInt r;
    const std::uint64_t u = static_cast<std::uint64_t>(v);
    r.w[0] = static_cast<std::uint32_t>(u);
    r.w[1] = static_cast<std::uint32_t>(u >> 32);
    const std::uint32_t fill = v < 0 ? 0xffffffffu : 0u;
    for (int i = 2; i < kLimbs; ++i) r.w[i] = fill;
    return r;
  }
  BigInt shiftedLeft(int k) const {
    BigInt r;
    const int limbs = k / 32, bits = k % 32;
    for (int i = kLimbs - 1; i >= 0; --i) {
      const int src = i - limbs;
      std::uint64_t v = src >= 0 ? (static_cast<std::uint64_t>(w[src]) << bits) : 0;
      if (bits != 0 && src - 1 >= 0) v |= static_cast<std::uint64_t>(w[src - 1]) >> (32 - bits);
      r.w[i] = static_cast<std::uint32_t>(v);
    }
    return r;
  }
  friend BigInt operator+(const BigInt& a, const BigInt& b) {
    BigInt r;
    std::uint64_t carry = 0;
    for (int i = 0; i < kLimbs; ++i) {
      const std::uint64_t s = static_cast<std::uint64_t>(a.w[i]) + b.w[i] + carry;
      r.w[i] = static_cast<std::uint32_t>(s);
      carry = s >> 32;
    }
    return r;
  }
  BigInt operator-() const {
    BigInt r;
    for (int i = 0; i < kLimbs; ++i) r.w[i] = ~w[i];
    return r + fromInt64(1);
  }
  friend BigInt operator-(const BigInt& a, const BigInt& b) { return a + (-b); }
  // Product modulo 2^(32 kLimbs), which is the two's-complement product while it fits.
  friend BigInt operator*(const BigInt& a, const BigInt& b) {
    BigInt r;
    for (int i = 0; i < kLimbs; ++i) {
      if (a.w[i] == 0) continue;
      std::uint64_t carry = 0;
      for (int j = 0; i + j < kLimbs; ++j) {
        const std::uint64_t t =
            static_cast<std::uint64_t>(a.w[i]) * b.w[j] + r.w[i + j] + carry;
        r.w[i + j] = static_cast<std::uint32_t>(t);
        carry = t >> 32;
      }
    }
    return r;
  }
  int sign() const {
    if (w[kLimbs - 1] & 0x80000000u) return -1;
    for (std::uint32_t x : w)
      if (x != 0) return 1;
    return 0;
  }
};

// Converts a list of doubles to integers x_i * 2^-shift, shift = the lowest binary exponent among
// them. `bits` receives the largest bit length of the integers.
std::vector<BigInt> toIntegers(const std::vector<double>& xs, int* bits) {
  int lowest = 1 << 30, highest = -(1 << 30);
  for (double x : xs) {
    if (x == 0) continue;
    int e;
    std::frexp(x, &e);  // x = f 2^e, 0.5 <= |f| < 1, so x = m 2^(e-53) with |m| < 2^53
    lowest = std::min(lowest, e - 53);
    highest = std::max(highest, e);
  }
  *bits = xs.empty() || lowest > highest ? 0 : highest - lowest;
  std::vector<BigInt> out;
  for (double x : xs) {
    if (x == 0) {
      out.push_back(BigInt{});
      continue;
    }
    int e;
    const double f = std::frexp(x, &e);
    const auto m = static_cast<std::int64_t>(std::ldexp(f, 53));  // exact
    out.push_back(BigInt::fromInt64(m).shiftedLeft(e - 53 - lowest));
  }
  return out;
}

// Terms of degree `degree` in integers of `bits` bits (plus one for differences), `terms` of them,
// must fit in the signed width.
void requireFits(int bits, int degree, int terms) {
  ASSERT_LT(degree * (bits + 1) + terms, 32 * BigInt::kLimbs - 1) << "reference too narrow";
}

int refOrientSphere(const Vec3& a, const Vec3& b, const Vec3& c) {
  int bits;
  const auto v = toIntegers({a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(), c.y(), c.z()}, &bits);
  requireFits(bits, 3, 6);
  const BigInt &ax = v[0], &ay = v[1], &az = v[2], &bx = v[3], &by = v[4], &bz = v[5],
               &cx = v[6], &cy = v[7], &cz = v[8];
  return (ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx)).sign();
}

int refOrient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  int bits;
  const auto v = toIntegers({a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(), c.y(), c.z(),
                             d.x(), d.y(), d.z()},
                            &bits);
  requireFits(bits, 3, 6);
  BigInt r[3][3];
  for (int row = 0; row < 3; ++row)
    for (int k = 0; k < 3; ++k) r[row][k] = v[3 * row + k] - v[9 + k];
  return (r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) +
          r[0][1] * (r[1][2] * r[2][0] - r[1][0] * r[2][2]) +
          r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]))
      .sign();
}

int refOrient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  int bits;
  const auto v = toIntegers({a.x(), a.y(), b.x(), b.y(), c.x(), c.y()}, &bits);
  requireFits(bits, 2, 2);
  return ((v[2] - v[0]) * (v[5] - v[1]) - (v[3] - v[1]) * (v[4] - v[0])).sign();
}

// Plain double evaluation, the way one would write it without predicates.
int sgn(double x) { return (x > 0) - (x < 0); }
int naiveOrientSphere(const Vec3& a, const Vec3& b, const Vec3& c) { return sgn(a.dot(b.cross(c))); }
int naiveOrient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return sgn((a - d).dot((b - d).cross(c - d)));
}
int naiveOrient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  return sgn((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
}

// x moved by k ulps (k may be negative).
double ulps(double x, int k) {
  for (; k > 0; --k) x = std::nextafter(x, INFINITY);
  for (; k < 0; ++k) x = std::nextafter(x, -INFINITY);
  return x;
}

struct Random {
  std::mt19937_64 engine;
  explicit Random(std::uint64_t seed) : engine(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine); }
  Vec3 unitVector() {
    Vec3 v;
    do v = Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    while (v.squaredNorm() > 1 || v.squaredNorm() < 1e-4);
    return v.normalized();
  }
  // A dyadic number k / 2^bits in [-1, 1]: sums of a few small multiples stay exact.
  double dyadic(int bits) { return std::ldexp(integer(-(1 << bits), 1 << bits), -bits); }
};

// ---------------------------------------------------------------------------------------------

TEST(Predicates, HandComputedSigns) {
  const Vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  EXPECT_EQ(sm::orientSphere(x, y, z), 1);  // det I = 1: the octant triangle seen from outside
  EXPECT_EQ(sm::orientSphere(x, z, y), -1);
  EXPECT_EQ(sm::orientSphere(x, y, -z), -1);
  // A small triangle around the north pole, counter-clockwise seen from +z: det = 30.
  EXPECT_EQ(sm::orientSphere(Vec3(1, 0, 10), Vec3(0, 1, 10), Vec3(-1, -1, 10)), 1);
  EXPECT_EQ(sm::orientSphere(Vec3(0, 1, 10), Vec3(1, 0, 10), Vec3(-1, -1, 10)), -1);

  EXPECT_EQ(sm::orient3d(x, y, z, Vec3(0, 0, 0)), 1);   // det I
  EXPECT_EQ(sm::orient3d(x, y, z, Vec3(1, 1, 1)), -1);  // det[(0,-1,-1),(-1,0,-1),(-1,-1,0)] = -2
  EXPECT_EQ(sm::orient3d(y, x, z, Vec3(0, 0, 0)), -1);
  // With a, b, c = x, y, z: det[a-d, b-d, c-d] = det(I - 1 d^T) = 1 - (dx + dy + dz).
  EXPECT_EQ(sm::orient3d(x, y, z, Vec3(0.25, 0.25, 0.5)), 0);
  EXPECT_EQ(sm::orient3d(x, y, z, Vec3(0.25, 0.25, 0.4)), 1);
  EXPECT_EQ(sm::orient3d(x, y, z, Vec3(0.25, 0.25, 0.6)), -1);
  EXPECT_EQ(sm::orient3d(x, y, z, Vec3(-3, 2, 2)), 0);

  EXPECT_EQ(sm::orient2d(Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)), 1);
  EXPECT_EQ(sm::orient2d(Vec2(0, 0), Vec2(0, 1), Vec2(1, 0)), -1);
  EXPECT_EQ(sm::orient2d(Vec2(0, 0), Vec2(1, 1), Vec2(2, 2)), 0);
  EXPECT_EQ(sm::orient2d(Vec2(1, 1), Vec2(3, 2), Vec2(-1, 0)), 0);  // on y = (x + 1) / 2
  // (b-a) x (c-a) = (2, 1) x (-2, -0.5) = -1 + 2: c lies left of a -> b.
  EXPECT_EQ(sm::orient2d(Vec2(1, 1), Vec2(3, 2), Vec2(-1, 0.5)), 1);
  EXPECT_EQ(sm::orient2d(Vec2(1, 1), Vec2(3, 2), Vec2(-1, -0.5)), -1);

  // Small integers: the determinant is exact in int64.
  Random rng(1);
  for (int t = 0; t < 20000; ++t) {
    std::int64_t v[12];
    for (auto& x : v) x = rng.integer(-1000, 1000);
    const Vec3 a(v[0], v[1], v[2]), b(v[3], v[4], v[5]), c(v[6], v[7], v[8]), d(v[9], v[10], v[11]);
    const std::int64_t sphere = v[0] * (v[4] * v[8] - v[5] * v[7]) +
                                v[1] * (v[5] * v[6] - v[3] * v[8]) +
                                v[2] * (v[3] * v[7] - v[4] * v[6]);
    std::int64_t r[3][3];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) r[i][k] = v[3 * i + k] - v[9 + k];
    const std::int64_t o3 = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) +
                            r[0][1] * (r[1][2] * r[2][0] - r[1][0] * r[2][2]) +
                            r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    const std::int64_t o2 = (v[2] - v[0]) * (v[5] - v[1]) - (v[3] - v[1]) * (v[4] - v[0]);
    const auto s64 = [](std::int64_t x) { return (x > 0) - (x < 0); };
    ASSERT_EQ(sm::orientSphere(a, b, c), s64(sphere));
    ASSERT_EQ(sm::orientSphereExact(a, b, c), s64(sphere));
    ASSERT_EQ(sm::orient3d(a, b, c, d), s64(o3));
    ASSERT_EQ(sm::orient3dExact(a, b, c, d), s64(o3));
    ASSERT_EQ(sm::orient2d(Vec2(v[0], v[1]), Vec2(v[2], v[3]), Vec2(v[4], v[5])), s64(o2));
    ASSERT_EQ(sm::orient2dExact(Vec2(v[0], v[1]), Vec2(v[2], v[3]), Vec2(v[4], v[5])), s64(o2));
  }
}

TEST(Predicates, ExactlyDegenerateInputIsZero) {
  Random rng(2);
  int naiveNonzero = 0, cases = 0;
  for (int t = 0; t < 20000; ++t) {
    // Coplanar with the origin: repeated, opposite and doubled points (exact scalings) and exact
    // integer combinations of dyadic points.
    const Vec3 a = rng.unitVector(), b = rng.unitVector();
    const Vec3 p(rng.dyadic(20), rng.dyadic(20), rng.dyadic(20));
    const Vec3 q(rng.dyadic(20), rng.dyadic(20), rng.dyadic(20));
    const Vec3 pq = rng.integer(-9, 9) * p + rng.integer(-9, 9) * q;  // exact: 25 bits
    const std::array<std::array<Vec3, 3>, 6> sphere = {{{a, a, b}, {a, b, -a}, {a, b, 2 * a},
                                                       {b, 0.5 * a, a}, {p, q, pq}, {pq, p, q}}};
    for (const auto& s : sphere) {
      ASSERT_EQ(sm::orientSphere(s[0], s[1], s[2]), 0);
      ASSERT_EQ(sm::orientSphereExact(s[0], s[1], s[2]), 0);
      naiveNonzero += naiveOrientSphere(s[0], s[1], s[2]) != 0;
      ++cases;
    }
    ASSERT_EQ(sm::orientSphere(Vec3(a.x(), a.y(), 0), Vec3(b.x(), b.y(), 0), Vec3(1, 2, 0)), 0);

    // Four points on the plane z = x/2 + y/4 - 1/8 (exact for 26-bit dyadic x, y), also shifted
    // far from the origin; collinear and repeated points with any fourth point.
    const Vec3 offset(rng.integer(-1024, 1024), rng.integer(-1024, 1024), rng.integer(-1024, 1024));
    std::array<Vec3, 4> plane;
    for (Vec3& v : plane) {
      const double x = rng.dyadic(26), y = rng.dyadic(26);
      v = Vec3(x, y, x / 2 + y / 4 - 0.125) + offset;
    }
    const Vec3 d = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Vec3 line = p + rng.integer(-9, 9) * (q - p);  // exact
    const std::array<std::array<Vec3, 4>, 4> space = {
        {plane, {p, q, line, d}, {a, b, d, a}, {d, a, b, b}}};
    for (const auto& s : space) {
      ASSERT_EQ(sm::orient3d(s[0], s[1], s[2], s[3]), 0);
      ASSERT_EQ(sm::orient3dExact(s[0], s[1], s[2], s[3]), 0);
      naiveNonzero += naiveOrient3d(s[0], s[1], s[2], s[3]) != 0;
      ++cases;
    }

    // Three points on y = x/2 + 1/4 (exact for 30-bit dyadic x), shifted.
    const Vec2 shift(rng.integer(-4096, 4096), rng.integer(-4096, 4096));
    std::array<Vec2, 3> flat;
    for (Vec2& v : flat) {
      const double x = rng.dyadic(30);
      v = Vec2(x, x / 2 + 0.25) + shift;
    }
    const Vec2 u(a.x(), a.y()), w(b.x(), b.y());
    const std::array<std::array<Vec2, 3>, 3> planar = {{flat, {u, w, u}, {u, u, w}}};
    for (const auto& s : planar) {
      ASSERT_EQ(sm::orient2d(s[0], s[1], s[2]), 0);
      ASSERT_EQ(sm::orient2dExact(s[0], s[1], s[2]), 0);
      naiveNonzero += naiveOrient2d(s[0], s[1], s[2]) != 0;
      ++cases;
    }
  }
  // Plain evaluation would have called a good share of these non-degenerate.
  EXPECT_GT(naiveNonzero, cases / 20) << naiveNonzero << " of " << cases;
  std::printf("[ info     ] naive evaluation nonzero on %d of %d exactly degenerate cases\n",
              naiveNonzero, cases);
}

// Near-degenerate families on which plain evaluation gets the sign wrong; each case is checked
// against the big-integer reference.
TEST(Predicates, NearDegenerateInputMatchesExactReference) {
  int naiveWrong2 = 0, naiveWrong3 = 0, naiveWrongS = 0, total2 = 0, total3 = 0, totalS = 0;
  // orient2d: p on a 256 x 256 grid of ulp steps around (0.5, 0.5), q, r on the line y = x.
  for (int i = 0; i < 256; ++i)
    for (int j = 0; j < 256; ++j) {
      const Vec2 p(0.5 + std::ldexp(i, -53), 0.5 + std::ldexp(j, -53)), q(12, 12), r(24, 24);
      const int ref = refOrient2d(p, q, r);
      ASSERT_EQ(sm::orient2d(p, q, r), ref) << i << " " << j;
      ASSERT_EQ(sm::orient2dExact(p, q, r), ref) << i << " " << j;
      naiveWrong2 += naiveOrient2d(p, q, r) != ref;
      ++total2;
    }
  Random rng(3);
  // orientSphere: c near the great circle through a and b, moved by a few ulps per coordinate.
  for (int t = 0; t < 60; ++t) {
    const Vec3 a = rng.unitVector(), b = rng.unitVector();
    const Vec3 c0 = (rng.uniform(-1, 1) * a + rng.uniform(-1, 1) * b).normalized();
    for (int i = -3; i <= 3; ++i)
      for (int j = -3; j <= 3; ++j)
        for (int k = -3; k <= 3; ++k) {
          const Vec3 c(ulps(c0.x(), i), ulps(c0.y(), j), ulps(c0.z(), k));
          const int ref = refOrientSphere(a, b, c);
          ASSERT_EQ(sm::orientSphere(a, b, c), ref);
          ASSERT_EQ(sm::orientSphereExact(a, b, c), ref);
          naiveWrongS += naiveOrientSphere(a, b, c) != ref;
          ++totalS;
        }
  }
  // orient3d: d near the plane of a, b, c, far from the origin (the differences lose the most).
  for (int t = 0; t < 60; ++t) {
    const Vec3 base(rng.uniform(100, 200), rng.uniform(100, 200), rng.uniform(100, 200));
    const Vec3 a = base + 4 * rng.unitVector(), b = base + 4 * rng.unitVector(),
               c = base + 4 * rng.unitVector();
    const Vec3 d0 = a + rng.uniform(-2, 2) * (b - a) + rng.uniform(-2, 2) * (c - a);
    for (int i = -3; i <= 3; ++i)
      for (int j = -3; j <= 3; ++j)
        for (int k = -3; k <= 3; ++k) {
          const Vec3 d(ulps(d0.x(), i), ulps(d0.y(), j), ulps(d0.z(), k));
          const int ref = refOrient3d(a, b, c, d);
          ASSERT_EQ(sm::orient3d(a, b, c, d), ref);
          ASSERT_EQ(sm::orient3dExact(a, b, c, d), ref);
          naiveWrong3 += naiveOrient3d(a, b, c, d) != ref;
          ++total3;
        }
  }
  std::printf("[ info     ] naive sign wrong: orient2d %d of %d, orientSphere %d of %d, "
              "orient3d %d of %d\n",
              naiveWrong2, total2, naiveWrongS, totalS, naiveWrong3, total3);
  // The families are degenerate enough that the filter matters.
  EXPECT_GT(naiveWrong2, 0);
  EXPECT_GT(naiveWrongS, 0);
  EXPECT_GT(naiveWrong3, 0);
}

// The kernel search's form: one (b, c) against many a. Same answers as orientSphere on near-
// degenerate and random cases, and b × c as Vec3::cross computes it.
TEST(Predicates, OrientSphereEdgeAnswersAsOrientSphere) {
  Random rng(11);
  int undecided = 0;
  for (int t = 0; t < 200; ++t) {
    const Vec3 b = rng.unitVector(), c = rng.unitVector();
    const sm::OrientSphereEdge edge(b, c);
    ASSERT_EQ(edge.cross(), b.cross(c));
    const Vec3 a0 = (rng.uniform(-1, 1) * b + rng.uniform(-1, 1) * c).normalized();
    for (int i = -3; i <= 3; ++i)
      for (int j = -3; j <= 3; ++j)
        for (int k = -3; k <= 3; ++k) {
          const Vec3 a(ulps(a0.x(), i), ulps(a0.y(), j), ulps(a0.z(), k));
          sm::resetExactPredicateCount();
          const int expected = sm::orientSphere(a, b, c);
          undecided += sm::exactPredicateCount() > 0;
          ASSERT_EQ(edge.orient(a), expected) << t << " " << i << " " << j << " " << k;
        }
    for (int r = 0; r < 100; ++r) {
      const Vec3 a = rng.unitVector();
      ASSERT_EQ(edge.orient(a), sm::orientSphere(a, b, c));
    }
  }
  EXPECT_GT(undecided, 0);  // the family reaches the exact path
  // Exactly degenerate: a repeated point, and the zero edge.
  const Vec3 b(0.6, 0.8, 0), c(0, 0, 1);
  EXPECT_EQ(sm::OrientSphereEdge(b, c).orient(b), 0);
  EXPECT_EQ(sm::OrientSphereEdge(b, b).orient(c), 0);
  EXPECT_EQ(sm::OrientSphereEdge(b, c).orient(Vec3(1, 0, 0)), sm::orientSphere(Vec3(1, 0, 0), b, c));
}

// Random cases over a wide range of magnitudes, signs and zeros (exercising expansions whose
// components span many exponents), near-degenerate and not, against the reference.
TEST(Predicates, RandomInputMatchesExactReference) {
  Random rng(4);
  auto coordinate = [&]() {
    if (rng.integer(0, 15) == 0) return 0.0;
    const double mantissa = rng.uniform(0.5, 1) * (rng.integer(0, 1) ? 1 : -1);
    return std::ldexp(mantissa, rng.integer(-60, 10));  // exponents -60..10: 124-bit integers
  };
  auto point = [&]() { return Vec3(coordinate(), coordinate(), coordinate()); };
  for (int t = 0; t < 20000; ++t) {
    const Vec3 a = point(), b = point(), c = point(), d = point();
    // Near-degenerate companions: c on the plane through the origin, a and b (rounded), d on the
    // plane of a, b, c (rounded), then nudged.
    const Vec3 ab = a + b;  // (nudging an exact 0 would leave the documented range)
    const Vec3 cNear(ab.x() == 0 ? 0 : ulps(ab.x(), rng.integer(-2, 2)), ab.y(), ab.z());
    const Vec3 dNear = a + 0.5 * (b - a) + 0.25 * (c - a);
    int ref = refOrientSphere(a, b, c);
    ASSERT_EQ(sm::orientSphere(a, b, c), ref);
    ASSERT_EQ(sm::orientSphereExact(a, b, c), ref);
    ref = refOrientSphere(a, b, cNear);
    ASSERT_EQ(sm::orientSphere(a, b, cNear), ref);
    ASSERT_EQ(sm::orientSphereExact(a, b, cNear), ref);
    ref = refOrient3d(a, b, c, d);
    ASSERT_EQ(sm::orient3d(a, b, c, d), ref);
    ASSERT_EQ(sm::orient3dExact(a, b, c, d), ref);
    ref = refOrient3d(a, b, c, dNear);
    ASSERT_EQ(sm::orient3d(a, b, c, dNear), ref);
    ASSERT_EQ(sm::orient3dExact(a, b, c, dNear), ref);
    const Vec2 p(a.x(), a.y()), q(b.x(), b.y()), r(c.x(), c.y());
    const Vec2 rNear = p + 0.75 * (q - p);
    ref = refOrient2d(p, q, r);
    ASSERT_EQ(sm::orient2d(p, q, r), ref);
    ASSERT_EQ(sm::orient2dExact(p, q, r), ref);
    ref = refOrient2d(p, q, rNear);
    ASSERT_EQ(sm::orient2d(p, q, rNear), ref);
    ASSERT_EQ(sm::orient2dExact(p, q, rNear), ref);
  }
}

// Scaling any argument of orientSphere by a power of two (exact) keeps the sign, down to the
// edges of the documented range [2^-200, 2^200].
TEST(Predicates, SphereSignIsScaleInvariantAcrossTheRange) {
  Random rng(5);
  for (int t = 0; t < 20000; ++t) {
    Vec3 a = rng.unitVector(), b = rng.unitVector();
    Vec3 c = (a + b).normalized();
    c.x() = ulps(c.x(), rng.integer(-2, 2));
    for (Vec3* v : {&a, &b, &c})
      for (int k = 0; k < 3; ++k)
        if (std::abs((*v)[k]) < 0x1p-40) (*v)[k] = 0;
    const int s = sm::orientSphere(a, b, c);
    ASSERT_EQ(s, refOrientSphere(a, b, c));
    const int ka = rng.integer(-150, 150), kb = rng.integer(-150, 150), kc = rng.integer(-150, 150);
    const Vec3 sa = std::ldexp(1.0, ka) * a, sb = std::ldexp(1.0, kb) * b, sc = std::ldexp(1.0, kc) * c;
    ASSERT_EQ(sm::orientSphere(sa, sb, sc), s) << ka << " " << kb << " " << kc;
    ASSERT_EQ(sm::orientSphereExact(sa, sb, sc), s) << ka << " " << kb << " " << kc;
  }
}

// Antisymmetry under a swap and invariance under cyclic permutation (for orient3d: the sign of
// the permutation of the four rows of its 4x4 form), on random near-degenerate cases.
TEST(Predicates, PermutationSymmetriesOnMillionsOfNearDegenerateCases) {
  Random rng(6);
  std::uniform_int_distribution<int> nudge(-4, 4);
  auto n = [&](double x) { return ulps(x, nudge(rng.engine)); };
  std::uint64_t calls = 0;
  sm::resetExactPredicateCount();
  int zeros = 0;
  for (int t = 0; t < 800000; ++t) {
    const Vec3 a = rng.unitVector(), b = rng.unitVector();
    const Vec3 m = (a + b).normalized();
    const Vec3 c(n(m.x()), n(m.y()), n(m.z()));
    const int s = sm::orientSphere(a, b, c);
    zeros += s == 0;
    ASSERT_EQ(sm::orientSphere(b, c, a), s);
    ASSERT_EQ(sm::orientSphere(c, a, b), s);
    ASSERT_EQ(sm::orientSphere(b, a, c), -s);
    ASSERT_EQ(sm::orientSphere(a, c, b), -s);
    ASSERT_EQ(sm::orientSphere(c, b, a), -s);
    calls += 6;
  }
  for (int t = 0; t < 400000; ++t) {
    const Vec3 base(rng.uniform(-100, 100), rng.uniform(-100, 100), rng.uniform(-100, 100));
    const Vec3 a = base + rng.unitVector(), b = base + rng.unitVector(), c = base + rng.unitVector();
    const Vec3 m = (a + b + c) / 3;
    const Vec3 d(n(m.x()), n(m.y()), n(m.z()));
    const int s = sm::orient3d(a, b, c, d);
    zeros += s == 0;
    ASSERT_EQ(sm::orient3d(b, a, c, d), -s);
    ASSERT_EQ(sm::orient3d(a, b, d, c), -s);
    ASSERT_EQ(sm::orient3d(b, c, a, d), s);
    ASSERT_EQ(sm::orient3d(b, c, d, a), -s);
    ASSERT_EQ(sm::orient3d(d, c, b, a), s);
    calls += 6;
  }
  for (int t = 0; t < 800000; ++t) {
    const Vec2 a(rng.uniform(-10, 10), rng.uniform(-10, 10)), b(rng.uniform(-10, 10), rng.uniform(-10, 10));
    const Vec2 m = 0.5 * (a + b);
    const Vec2 c(n(m.x()), n(m.y()));
    const int s = sm::orient2d(a, b, c);
    zeros += s == 0;
    ASSERT_EQ(sm::orient2d(b, c, a), s);
    ASSERT_EQ(sm::orient2d(c, a, b), s);
    ASSERT_EQ(sm::orient2d(b, a, c), -s);
    ASSERT_EQ(sm::orient2d(a, c, b), -s);
    ASSERT_EQ(sm::orient2d(c, b, a), -s);
    calls += 6;
  }
  const std::uint64_t exact = sm::exactPredicateCount();
  std::printf("[ info     ] %llu calls, %llu (%.1f%%) took the exact path, %d exact zeros\n",
              static_cast<unsigned long long>(calls), static_cast<unsigned long long>(exact),
              100.0 * exact / calls, zeros);
  EXPECT_GT(exact, calls / 10);  // the cases really are near-degenerate
}

TEST(Predicates, CounterCountsOnlyUndecidedCalls) {
  sm::resetExactPredicateCount();
  EXPECT_EQ(sm::orientSphere(Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)), 1);
  EXPECT_EQ(sm::orient3d(Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0, 0, 0)), 1);
  EXPECT_EQ(sm::orient2d(Vec2(0, 0), Vec2(0, 0), Vec2(1, 1)), 0);  // every term zero: filter
  EXPECT_EQ(sm::exactPredicateCount(), 0u);
  EXPECT_EQ(sm::orient2d(Vec2(0.5, 0.5), Vec2(12, 12), Vec2(24, 24)), 0);  // needs the exact path
  const Vec3 a = Vec3(1, 2, 3).normalized(), b = Vec3(-3, 1, 2).normalized();
  EXPECT_EQ(sm::orientSphere(a, b, 2 * a), 0);
  EXPECT_EQ(sm::exactPredicateCount(), 2u);
  EXPECT_EQ(sm::orientSphereExact(a, b, 2 * a), 0);  // the exact functions do not count
  EXPECT_EQ(sm::exactPredicateCount(), 2u);
  sm::resetExactPredicateCount();
  EXPECT_EQ(sm::exactPredicateCount(), 0u);
}

}  // namespace
