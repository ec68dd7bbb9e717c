// The exact predicates against exact integer arithmetic (__int128) on integer coordinates, in
// the near-degenerate cases where floating point gets the sign wrong, and against the known
// signs of simple configurations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "core/geometry/predicates.h"

using namespace polylab;

namespace {

__extension__ typedef __int128 i128;  // exact reference arithmetic (GCC and Clang)

int sign(i128 x) {
  return x > 0 ? 1 : (x < 0 ? -1 : 0);
}

i128 I(double x) {
  return i128(int64_t(x));
}

int orient2d_exact(const Vec2& a, const Vec2& b, const Vec2& c) {
  return sign((I(a.x()) - I(c.x())) * (I(b.y()) - I(c.y())) -
              (I(a.y()) - I(c.y())) * (I(b.x()) - I(c.x())));
}

int incircle_exact(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const i128 ax = I(a.x()) - I(d.x()), ay = I(a.y()) - I(d.y()), bx = I(b.x()) - I(d.x()),
             by = I(b.y()) - I(d.y()), cx = I(c.x()) - I(d.x()), cy = I(c.y()) - I(d.y());
  return sign((ax * ax + ay * ay) * (bx * cy - cx * by) +
              (bx * bx + by * by) * (cx * ay - ax * cy) +
              (cx * cx + cy * cy) * (ax * by - bx * ay));
}

i128 det3(const i128 m[3][3]) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

int orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3* p[3] = {&a, &b, &c};
  i128 m[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = I((*p[i])[j]) - I(d[j]);
  return sign(det3(m));
}

int insphere_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e) {
  // Expansion along the lifted column of the 4 x 4 determinant of the points relative to e.
  const Vec3* p[4] = {&a, &b, &c, &d};
  i128 rel[4][3], lift[4];
  for (int i = 0; i < 4; ++i) {
    lift[i] = 0;
    for (int j = 0; j < 3; ++j) {
      rel[i][j] = I((*p[i])[j]) - I(e[j]);
      lift[i] += rel[i][j] * rel[i][j];
    }
  }
  i128 det = 0;
  for (int skip = 0; skip < 4; ++skip) {
    i128 m[3][3];
    for (int i = 0, r = 0; i < 4; ++i) {
      if (i == skip) continue;
      for (int j = 0; j < 3; ++j) m[r][j] = rel[i][j];
      ++r;
    }
    // Row `skip` with its lift in the fourth column: cofactor sign (-1)^(skip + 3).
    det += ((skip + 3) % 2 == 0 ? 1 : -1) * lift[skip] * det3(m);
  }
  return sign(det);
}

}  // namespace

TEST(Predicates, SignsOfSimpleConfigurations) {
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orient2d({0, 0}, {0, 1}, {1, 0}), -1);
  EXPECT_EQ(orient2d({0, 0}, {1, 1}, {3, 3}), 0);
  EXPECT_EQ(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}), 1);
  EXPECT_EQ(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), -1);
  EXPECT_EQ(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 7, 0}), 0);
  EXPECT_EQ(incircle({1, 0}, {0, 1}, {-1, 0}, {0, 0}), 1);
  EXPECT_EQ(incircle({1, 0}, {0, 1}, {-1, 0}, {0, 2}), -1);
  EXPECT_EQ(incircle({1, 0}, {0, 1}, {-1, 0}, {0, -1}), 0);
  const Vec3 a(1, 0, 0), b(0, 1, 0), c(-1, 0, 0), d(0, 0, -1);
  ASSERT_EQ(orient3d(a, b, c, d), 1);
  EXPECT_EQ(insphere(a, b, c, d, {0, 0, 0}), 1);
  EXPECT_EQ(insphere_exact(a, b, c, d, {0, 0, 0}), 1);  // the reference's convention
  EXPECT_EQ(insphere(a, b, c, d, {0, 0, 2}), -1);
  EXPECT_EQ(insphere(a, b, c, d, {0, -1, 0}), 0);
}

TEST(Predicates, NearlyCollinearPointsGetTheExactSign) {
  // Points near the line through two far-apart lattice points, where the rounded determinant
  // is noise: every sign must be the integer one, and the fallback must have run.
  std::mt19937_64 rng(7);
  const double big = std::ldexp(1.0, 50);
  predicates_detail::exact_evaluations = 0;
  int wrong_in_floating_point = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 a(double(rng() % (1u << 20)), double(rng() % (1u << 20)));
    const Vec2 b(big - double(rng() % 1000), big - double(rng() % 3000));
    // c on or next to the line a b, far out.
    const double t = 0.25 + double(rng() % 1000) / 2000;
    const Vec2 c(std::round(a.x() + t * (b.x() - a.x())) + double(int(rng() % 3) - 1),
                 std::round(a.y() + t * (b.y() - a.y())));
    const int want = orient2d_exact(a, b, c);
    EXPECT_EQ(orient2d(a, b, c), want);
    EXPECT_EQ(orient2d(b, c, a), want);
    EXPECT_EQ(orient2d(b, a, c), -want);
    const double naive = (a.x() - c.x()) * (b.y() - c.y()) - (a.y() - c.y()) * (b.x() - c.x());
    wrong_in_floating_point += (naive > 0) - (naive < 0) != want;
  }
  EXPECT_GT(wrong_in_floating_point, 10);  // the cases are hard ones
  EXPECT_GT(predicates_detail::exact_evaluations, 500);
}

TEST(Predicates, CocircularAndCosphericalLatticesOffsetFarFromTheOrigin) {
  // Lattice points on the circle of radius 65 (x^2 + y^2 = 4225), moved by 2^30: on the circle
  // exactly, then one unit in or out.
  const double offset = std::ldexp(1.0, 30);
  const std::vector<Vec2> circle = {{16, 63},   {33, 56},  {39, 52}, {25, 60}, {-63, 16},
                                    {-52, -39}, {60, -25}, {0, 65},  {-65, 0}};
  auto at = [&](const Vec2& p) { return Vec2(p.x() + offset, p.y() + offset); };
  for (size_t i = 0; i + 3 < circle.size(); ++i) {
    const Vec2 a = at(circle[i]), b = at(circle[i + 1]), c = at(circle[i + 2]),
               d = at(circle[i + 3]);
    EXPECT_EQ(incircle(a, b, c, d), 0);
    for (const Vec2& step : {Vec2(1, 0), Vec2(-1, 0), Vec2(0, 1)}) {
      EXPECT_EQ(incircle(a, b, c, d + step), incircle_exact(a, b, c, d + step));
      EXPECT_NE(incircle(a, b, c, d + step), 0);
    }
  }
  // Many lattice points on one large circle, from the Gaussian integers (2 + i)^k (2 - i)^(16 - k)
  // of norm 5^16: their lifts are not exact in doubles, so only exact arithmetic sees the zero.
  std::vector<Vec2> big_circle;
  for (int k = 0; k <= 16; ++k) {
    i128 re = 1, im = 0;
    for (int j = 0; j < 16; ++j) {
      const i128 s = j < k ? 1 : -1;  // multiply by 2 + i or 2 - i
      const i128 r2 = 2 * re - s * im, i2 = 2 * im + s * re;
      re = r2, im = i2;
    }
    for (const auto& [x, y] : {std::pair{re, im}, std::pair{-im, re}, std::pair{-re, -im}})
      big_circle.emplace_back(double(int64_t(x)), double(int64_t(y)));
  }
  for (size_t i = 0; i + 3 < big_circle.size(); ++i) {
    const Vec2 &a = big_circle[i], &b = big_circle[i + 1], &c = big_circle[i + 2],
               &d = big_circle[i + 3];
    if (orient2d(a, b, c) == 0) continue;
    EXPECT_EQ(incircle(a, b, c, d), 0) << i;
    EXPECT_EQ(incircle(a, b, c, d + Vec2(1, 0)), incircle_exact(a, b, c, d + Vec2(1, 0)));
  }
  // Random near-cocircular integer sets.
  std::mt19937_64 rng(11);
  for (int i = 0; i < 3000; ++i) {
    Vec2 p[4];
    for (Vec2& q : p) {
      const double angle = double(rng() % 100000) * 6.283185307179586 / 100000;
      q = Vec2(std::round(1e5 * std::cos(angle)), std::round(1e5 * std::sin(angle)));
    }
    EXPECT_EQ(incircle(p[0], p[1], p[2], p[3]), incircle_exact(p[0], p[1], p[2], p[3]));
  }
  // Points on the sphere x^2 + y^2 + z^2 = 81 (lattice), and random near-cospherical sets.
  const std::vector<Vec3> sphere = {{1, 4, 8},   {4, 1, -8}, {-8, 4, 1}, {4, -7, 4},
                                    {-7, -4, 4}, {0, 0, -9}, {9, 0, 0}};
  for (size_t i = 0; i + 4 < sphere.size(); ++i) {
    Vec3 q[5];
    for (int k = 0; k < 5; ++k) q[k] = sphere[i + size_t(k)] + Vec3(offset, offset, offset);
    if (orient3d(q[0], q[1], q[2], q[3]) == 0) continue;
    EXPECT_EQ(insphere(q[0], q[1], q[2], q[3], q[4]), 0);
  }
  // Lattice points on a large sphere, from the quaternions (a, b, c, d) of norm n: the point
  // (a^2 + b^2 - c^2 - d^2, 2(bc - ad), 2(bd + ac)) has length n.
  const int n = 30011;
  std::vector<Vec3> big_sphere;
  for (int qa = 0; qa * qa <= n && big_sphere.size() < 40; qa += 7)
    for (int qb = 0; qa * qa + qb * qb <= n && big_sphere.size() < 40; qb += 5)
      for (int qc = 0; qa * qa + qb * qb + qc * qc <= n; ++qc) {
        const int rest = n - qa * qa - qb * qb - qc * qc;
        const int qd = int(std::lround(std::sqrt(double(rest))));
        if (qd * qd != rest) continue;
        big_sphere.emplace_back(double(qa * qa + qb * qb - qc * qc - qd * qd),
                                double(2 * (qb * qc - qa * qd)), double(2 * (qb * qd + qa * qc)));
        break;
      }
  ASSERT_GT(big_sphere.size(), 10u);
  size_t cospherical = 0;
  for (size_t i = 0; i + 4 < big_sphere.size(); ++i) {
    const Vec3* q = &big_sphere[i];
    if (orient3d(q[0], q[1], q[2], q[3]) == 0) continue;
    EXPECT_EQ(insphere(q[0], q[1], q[2], q[3], q[4]), 0) << i;
    const Vec3 out = q[4] + Vec3(0, 0, 1);
    EXPECT_EQ(insphere(q[0], q[1], q[2], q[3], out), insphere_exact(q[0], q[1], q[2], q[3], out));
    ++cospherical;
  }
  EXPECT_GT(cospherical, 5u);
  for (int i = 0; i < 3000; ++i) {
    Vec3 p[5];
    for (Vec3& q : p) {
      const double u = double(rng() % 10000) / 10000 * 2 - 1,
                   angle = double(rng() % 10000) * 6.283185307179586 / 10000;
      const double r = std::sqrt(1 - u * u);
      q = Vec3(std::round(3000 * r * std::cos(angle)), std::round(3000 * r * std::sin(angle)),
               std::round(3000 * u));
    }
    EXPECT_EQ(orient3d(p[0], p[1], p[2], p[3]), orient3d_exact(p[0], p[1], p[2], p[3]));
    EXPECT_EQ(insphere(p[0], p[1], p[2], p[3], p[4]), insphere_exact(p[0], p[1], p[2], p[3], p[4]));
  }
}

TEST(Predicates, NearlyCoplanarPointsGetTheExactSign) {
  std::mt19937_64 rng(13);
  const double big = std::ldexp(1.0, 28);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 a(double(rng() % 1000), double(rng() % 1000), double(rng() % 1000));
    const Vec3 b(big - double(rng() % 100), double(rng() % 1000), double(rng() % 1000));
    const Vec3 c(double(rng() % 1000), big - double(rng() % 100), double(rng() % 1000));
    // d on or next to the plane a b c (to the nearest integer), far out.
    const double s = double(rng() % 1000) / 1000, t = double(rng() % 1000) / 1000;
    Vec3 d = a + s * (b - a) + t * (c - a);
    d = Vec3(std::round(d.x()), std::round(d.y()), std::round(d.z()) + double(int(rng() % 3) - 1));
    const int want = orient3d_exact(a, b, c, d);
    EXPECT_EQ(orient3d(a, b, c, d), want);
    EXPECT_EQ(orient3d(b, c, a, d), want);
    EXPECT_EQ(orient3d(b, a, c, d), -want);
  }
}

TEST(Predicates, TheFilterDecidesEasyCasesAlone) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  predicates_detail::exact_evaluations = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng)),
        d(u(rng), u(rng), u(rng)), e(u(rng), u(rng), u(rng));
    orient2d(a.head<2>(), b.head<2>(), c.head<2>());
    incircle(a.head<2>(), b.head<2>(), c.head<2>(), d.head<2>());
    orient3d(a, b, c, d);
    insphere(a, b, c, d, e);
  }
  EXPECT_LT(predicates_detail::exact_evaluations, 10);
}

TEST(Predicates, SimulationOfSimplicityBreaksEveryTieConsistently) {
  // Collinear points, duplicates among them: never 0 for distinct indices, antisymmetric in
  // any two points, invariant under rotation, and equal to orient2d wherever that is not 0.
  std::vector<Vec2> p = {{0, 0}, {1, 1}, {2, 2}, {1, 1}, {3, 3}, {0, 1}, {2, 0}, {5, 5}, {-1, -1}};
  const uint32_t n = uint32_t(p.size());
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t k = 0; k < n; ++k) {
        if (i == j || j == k || i == k) continue;
        const int s = orient2d_sos(p[i], p[j], p[k], i, j, k);
        ASSERT_NE(s, 0);
        EXPECT_EQ(orient2d_sos(p[j], p[k], p[i], j, k, i), s);
        EXPECT_EQ(orient2d_sos(p[j], p[i], p[k], j, i, k), -s);
        EXPECT_EQ(orient2d_sos(p[i], p[k], p[j], i, k, j), -s);
        const int exact = orient2d(p[i], p[j], p[k]);
        if (exact != 0) {
          EXPECT_EQ(s, exact);
        }
      }
  // Three points on a horizontal line: the lowest index moves most, first in x (which changes
  // nothing here), then up, so the path through it and the other two turns left either way.
  EXPECT_EQ(orient2d_sos({0, 0}, {1, 0}, {2, 0}, 0, 1, 2), 1);
  EXPECT_EQ(orient2d_sos({0, 0}, {1, 0}, {2, 0}, 2, 1, 0), 1);
  // On a vertical line the x move decides: the lowest index goes right.
  EXPECT_EQ(orient2d_sos({0, 0}, {0, 1}, {0, 2}, 0, 1, 2), -1);
  // Two equal points level with the first: only the cross term -eps^6 is left, from
  // (p0 - p2) x (p1 - p2) = (-3, eps^2) x (eps^4, eps^8) to leading order.
  EXPECT_EQ(orient2d_sos({0, 1}, {3, 1}, {3, 1}, 0, 1, 2), -1);
  // Realizable: for any four points [abc] - [abd] + [acd] - [bcd] = 0 (signed areas), so the
  // four terms cannot all have one sign; the perturbed orientations must obey that too.
  for (uint32_t a = 0; a < 5; ++a)
    for (uint32_t b = a + 1; b < 5; ++b)
      for (uint32_t c = b + 1; c < 5; ++c)
        for (uint32_t d = c + 1; d < 5; ++d) {
          const int abc = orient2d_sos(p[a], p[b], p[c], a, b, c);
          const int abd = orient2d_sos(p[a], p[b], p[d], a, b, d);
          const int acd = orient2d_sos(p[a], p[c], p[d], a, c, d);
          const int bcd = orient2d_sos(p[b], p[c], p[d], b, c, d);
          EXPECT_FALSE(abc == -abd && abc == acd && abc == -bcd);
        }
}

namespace {

// The determinant of an n x n integer matrix by cofactors along the first row.
i128 det(const std::vector<std::vector<i128>>& m) {
  const size_t n = m.size();
  if (n == 1) return m[0][0];
  i128 out = 0;
  for (size_t c = 0; c < n; ++c) {
    std::vector<std::vector<i128>> minor;
    for (size_t r = 1; r < n; ++r) {
      std::vector<i128> row;
      for (size_t k = 0; k < n; ++k)
        if (k != c) row.push_back(m[r][k]);
      minor.push_back(row);
    }
    out += (c % 2 == 0 ? 1 : -1) * m[0][c] * det(minor);
  }
  return out;
}

// The sign of det [p, L |p|^2 + E^rank, 1] for small integer points: the lift perturbed for real
// by powers of E that grow with the index's rank, L far above them all, as the perturbation
// the SoS predicates simulate. The sign convention is incircle's and insphere's.
template <int D>
int perturbed_lift_sign(const std::vector<Eigen::Matrix<double, D, 1>>& p,
                        const std::vector<uint32_t>& id, int lift_shift, int rank_shift) {
  std::vector<std::vector<i128>> m;
  for (size_t r = 0; r < p.size(); ++r) {
    int rank = 0;
    for (uint32_t other : id) rank += other < id[r];
    std::vector<i128> row;
    i128 lift = 0;
    for (int k = 0; k < D; ++k) {
      row.push_back(I(p[r][k]));
      lift += I(p[r][k]) * I(p[r][k]);
    }
    row.push_back((lift << lift_shift) + (i128(1) << (rank_shift * rank)));
    row.push_back(1);
    m.push_back(row);
  }
  return sign(det(m));
}

}  // namespace

TEST(Predicates, PerturbedLiftingBreaksCocircularAndCosphericalTiesAsARealPerturbation) {
  // Points on the circle x^2 + y^2 = 25 and on the sphere of radius 3, with collinear and
  // coplanar ones among them, in every order and with indices in every order.
  const std::vector<Vec2> circle = {{5, 0},   {3, 4},  {0, 5}, {-4, 3}, {-5, 0},
                                    {-3, -4}, {4, -3}, {0, 0}, {0, -5}, {4, 3}};
  std::mt19937 random(7);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<Vec2> q;
    std::vector<uint32_t> id;
    std::vector<uint32_t> pick(circle.size());
    std::iota(pick.begin(), pick.end(), 0u);
    std::shuffle(pick.begin(), pick.end(), random);
    for (int k = 0; k < 4; ++k) {
      q.push_back(circle[pick[size_t(k)]]);
      id.push_back(uint32_t(random() % 1000) * 4 + uint32_t(k));  // distinct
    }
    if (orient2d(q[0], q[1], q[2]) == 0 && orient2d(q[0], q[1], q[3]) == 0) continue;
    const int sos = incircle_sos(q[0], q[1], q[2], q[3], id[0], id[1], id[2], id[3]);
    ASSERT_NE(sos, 0);
    ASSERT_EQ(sos, perturbed_lift_sign<2>(q, id, 60, 12)) << "trial " << trial;
    const int exact = incircle(q[0], q[1], q[2], q[3]);
    if (exact != 0) {
      ASSERT_EQ(sos, exact);
    }
  }
  std::vector<Vec3> sphere = {{3, 0, 0}, {0, 3, 0},  {0, 0, 3},  {-3, 0, 0}, {0, -3, 0}, {0, 0, -3},
                              {1, 2, 2}, {2, -1, 2}, {-2, 2, 1}, {2, 2, -1}, {0, 0, 0},  {1, 1, 1}};
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<Vec3> q;
    std::vector<uint32_t> id;
    std::vector<uint32_t> pick(sphere.size());
    std::iota(pick.begin(), pick.end(), 0u);
    std::shuffle(pick.begin(), pick.end(), random);
    for (int k = 0; k < 5; ++k) {
      q.push_back(sphere[pick[size_t(k)]]);
      id.push_back(uint32_t(random() % 1000) * 5 + uint32_t(k));
    }
    const int sos = insphere_sos(q[0], q[1], q[2], q[3], q[4], id[0], id[1], id[2], id[3], id[4]);
    ASSERT_EQ(sos, perturbed_lift_sign<3>(q, id, 90, 16)) << "trial " << trial;
    const int exact = insphere(q[0], q[1], q[2], q[3], q[4]);
    if (exact != 0) {
      ASSERT_EQ(sos, exact);
    }
  }
  // A cocircular square: of its two diagonals exactly one is Delaunay under the perturbation.
  const Vec2 a(0, 0), b(1, 0), c(1, 1), d(0, 1);
  for (uint32_t shift = 0; shift < 4; ++shift) {
    const uint32_t i[4] = {shift, (shift + 1) % 4, (shift + 2) % 4, (shift + 3) % 4};
    EXPECT_EQ(incircle_sos(a, b, c, d, i[0], i[1], i[2], i[3]),
              -incircle_sos(b, c, d, a, i[1], i[2], i[3], i[0]));
  }
}

TEST(Predicates, SimulationOfSimplicityIn3dBreaksEveryTieConsistently) {
  // Coplanar, collinear and repeated points: never 0 for distinct indices, antisymmetric in
  // any two points, equal to orient3d wherever that is not 0, and realizable: the five
  // orientations of five points obey sum (-1)^i [p without p_i] = 0, so they cannot all be
  // of the one alternating pattern.
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 2, 0},
                               {1, 1, 0}, {0, 0, 1}, {3, 0, 0}, {0, 0, 2}, {1, 0, 1}};
  const uint32_t n = uint32_t(p.size());
  auto o = [&](uint32_t i, uint32_t j, uint32_t k, uint32_t l) {
    return orient3d_sos(p[i], p[j], p[k], p[l], i, j, k, l);
  };
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t k = 0; k < n; ++k)
        for (uint32_t l = 0; l < n; ++l) {
          if (i == j || i == k || i == l || j == k || j == l || k == l) continue;
          const int s = o(i, j, k, l);
          ASSERT_NE(s, 0);
          ASSERT_EQ(o(j, i, k, l), -s);
          ASSERT_EQ(o(i, k, j, l), -s);
          ASSERT_EQ(o(i, j, l, k), -s);
          const int exact = orient3d(p[i], p[j], p[k], p[l]);
          if (exact != 0) {
            ASSERT_EQ(s, exact);
          }
        }
  for (uint32_t a = 0; a < n; ++a)
    for (uint32_t b = a + 1; b < n; ++b)
      for (uint32_t c = b + 1; c < n; ++c)
        for (uint32_t d = c + 1; d < n; ++d)
          for (uint32_t e = d + 1; e < n; ++e) {
            const int s0 = o(b, c, d, e), s1 = o(a, c, d, e), s2 = o(a, b, d, e),
                      s3 = o(a, b, c, e), s4 = o(a, b, c, d);
            EXPECT_FALSE(s0 == -s1 && s0 == s2 && s0 == -s3 && s0 == s4) << a << b << c << d << e;
          }
  // Four points in the plane z = 0: the lowest index, at the origin, moves most, in x first
  // and y (which leave b, c, d degenerate in the planes they span), then up in z, which
  // decides: det [[0, 0, eps, 1], [1, 0, 0, 1], [0, 1, 0, 1], [1, 1, 0, 1]] = -eps.
  EXPECT_EQ(orient3d_sos({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, 0, 1, 2, 3), -1);
  EXPECT_EQ(orient3d_sos({1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {1, 1, 0}, 1, 0, 2, 3), 1);
}
