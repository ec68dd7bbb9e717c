#include "core/geometry/predicates.h"

#include <algorithm>
#include <cmath>
#include <vector>

// The error-free transformations below rely on every operation being rounded on its own: a
// fused multiply-add would break them, so this file is built with -ffp-contract=off.

namespace polylab {

namespace predicates_detail {
thread_local long exact_evaluations = 0;
}  // namespace predicates_detail

namespace {

// An expansion: a sum of doubles, nonoverlapping, in increasing magnitude, no zeros; its sign
// is its largest component's.
using Expansion = std::vector<double>;

constexpr double kEpsilon = 1.1102230246251565e-16;  // 2^-53, half an ulp of 1
constexpr double kSplitter = 134217729.0;            // 2^27 + 1

inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a, av = x - bv;
  y = (a - av) + (b - bv);
}

inline void fast_two_sum(double a, double b, double& x, double& y) {  // |a| >= |b|
  x = a + b;
  y = b - (x - a);
}

inline void split(double a, double& hi, double& lo) {
  const double c = kSplitter * a;
  hi = c - (c - a);
  lo = a - hi;
}

inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  double ahi, alo, bhi, blo;
  split(a, ahi, alo);
  split(b, bhi, blo);
  const double err1 = x - ahi * bhi, err2 = err1 - alo * bhi, err3 = err2 - ahi * blo;
  y = alo * blo - err3;
}

// e + b (Shewchuk's GROW-EXPANSION with zero elimination).
Expansion grow(const Expansion& e, double b) {
  Expansion h;
  h.reserve(e.size() + 1);
  double q = b;
  for (double component : e) {
    double sum, error;
    two_sum(q, component, sum, error);
    if (error != 0) h.push_back(error);
    q = sum;
  }
  if (q != 0 || h.empty()) h.push_back(q);
  return h;
}

// e + f in one merge by magnitude (Shewchuk's LINEAR-EXPANSION-SUM with zero elimination).
Expansion sum(const Expansion& e, const Expansion& f) {
  if (e.size() < 2 || f.size() < 2) return e.size() < f.size() ? grow(f, e[0]) : grow(e, f[0]);
  size_t i = 0, j = 0;
  // The next component of smaller magnitude, from either.
  auto next = [&]() {
    if (i < e.size() && (j >= f.size() || (f[j] > e[i]) == (f[j] > -e[i]))) return e[i++];
    return f[j++];
  };
  Expansion h;
  h.reserve(e.size() + f.size());
  const double g0 = next();
  double big, q;
  fast_two_sum(next(), g0, big, q);
  for (size_t count = 2; count < e.size() + f.size(); ++count) {
    double r, low;
    fast_two_sum(next(), q, r, low);
    two_sum(big, r, big, q);
    if (low != 0) h.push_back(low);
  }
  if (q != 0) h.push_back(q);
  if (big != 0 || h.empty()) h.push_back(big);
  return h;
}

Expansion negate(Expansion e) {
  for (double& component : e) component = -component;
  return e;
}

// e * b (SCALE-EXPANSION with zero elimination).
Expansion scale(const Expansion& e, double b) {
  Expansion h;
  h.reserve(2 * e.size());
  double q, low;
  two_product(e[0], b, q, low);
  if (low != 0) h.push_back(low);
  for (size_t i = 1; i < e.size(); ++i) {
    double product, product_low, sum, sum_low;
    two_product(e[i], b, product, product_low);
    two_sum(q, product_low, sum, sum_low);
    if (sum_low != 0) h.push_back(sum_low);
    fast_two_sum(product, sum, q, low);
    if (low != 0) h.push_back(low);
  }
  if (q != 0 || h.empty()) h.push_back(q);
  return h;
}

Expansion product(const Expansion& e, const Expansion& f) {
  Expansion h{0.0};
  for (double component : f) h = sum(h, scale(e, component));
  return h;
}

// a - b exactly.
Expansion difference(double a, double b) {
  double x, y;
  two_sum(a, -b, x, y);
  return y != 0 ? Expansion{y, x} : Expansion{x};
}

int sign_of(const Expansion& e) {
  for (size_t i = e.size(); i-- > 0;)
    if (e[i] != 0) return e[i] > 0 ? 1 : -1;
  return 0;
}

int sign_of(double x) {
  return x > 0 ? 1 : (x < 0 ? -1 : 0);
}

// The 2 x 2 minor a_x b_y - a_y b_x of exact expansions.
Expansion minor2(const Expansion& ax, const Expansion& ay, const Expansion& bx,
                 const Expansion& by) {
  return sum(product(ax, by), negate(product(ay, bx)));
}

}  // namespace

int orient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double left = (a.x() - c.x()) * (b.y() - c.y());
  const double right = (a.y() - c.y()) * (b.x() - c.x());
  const double det = left - right;
  const double bound = (3 + 16 * kEpsilon) * kEpsilon * (std::abs(left) + std::abs(right));
  if (std::abs(det) > bound) return sign_of(det);
  ++predicates_detail::exact_evaluations;
  return sign_of(minor2(difference(a.x(), c.x()), difference(a.y(), c.y()),
                        difference(b.x(), c.x()), difference(b.y(), c.y())));
}

namespace {

// Sorts the points by their indices (a bubble sort: at most four), returning the parity of the
// swaps: a determinant of their rows changes sign with each.
template <int N, typename Point>
int sort_by_index(const Point* (&p)[N], uint32_t (&id)[N]) {
  int parity = 1;
  for (int pass = 0; pass + 1 < N; ++pass)
    for (int k = 0; k + 1 < N - pass; ++k)
      if (id[k] > id[k + 1]) {
        std::swap(id[k], id[k + 1]);
        std::swap(p[k], p[k + 1]);
        parity = -parity;
      }
  return parity;
}

}  // namespace

int orient2d_sos(const Vec2& a, const Vec2& b, const Vec2& c, uint32_t ia, uint32_t ib,
                 uint32_t ic) {
  const int exact = orient2d(a, b, c);
  if (exact != 0) return exact;
  // Sort the rows of det [p 1] by index (i < j < k), counting the swaps: the perturbation
  // p_i + (eps^(2^(2i)), eps^(2^(2i+1))) expands the determinant in powers of eps whose
  // coefficients, from the largest term down, are d/dx_i = y_j - y_k, d/dy_i = x_k - x_j,
  // d/dx_j = y_k - y_i, and d2/dx_j dy_i = -1, which never vanishes.
  const Vec2* p[3] = {&a, &b, &c};
  uint32_t id[3] = {ia, ib, ic};
  const int parity = sort_by_index(p, id);
  const Vec2 &pi = *p[0], &pj = *p[1], &pk = *p[2];
  for (const double term : {pj.y() - pk.y(), pk.x() - pj.x(), pk.y() - pi.y()})
    if (term != 0) return parity * sign_of(term);
  return -parity;
}

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 ad = a - d, bd = b - d, cd = c - d;
  const double bc = bd.x() * cd.y() - cd.x() * bd.y();
  const double ca = cd.x() * ad.y() - ad.x() * cd.y();
  const double ab = ad.x() * bd.y() - bd.x() * ad.y();
  const double det = ad.z() * bc + bd.z() * ca + cd.z() * ab;
  const double permanent =
      (std::abs(bd.x() * cd.y()) + std::abs(cd.x() * bd.y())) * std::abs(ad.z()) +
      (std::abs(cd.x() * ad.y()) + std::abs(ad.x() * cd.y())) * std::abs(bd.z()) +
      (std::abs(ad.x() * bd.y()) + std::abs(bd.x() * ad.y())) * std::abs(cd.z());
  if (std::abs(det) > (7 + 56 * kEpsilon) * kEpsilon * permanent) return sign_of(det);
  ++predicates_detail::exact_evaluations;
  Expansion x[3], y[3], z[3];
  const Vec3* p[3] = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) {
    x[i] = difference(p[i]->x(), d.x());
    y[i] = difference(p[i]->y(), d.y());
    z[i] = difference(p[i]->z(), d.z());
  }
  const Expansion exact = sum(sum(product(z[0], minor2(x[1], y[1], x[2], y[2])),
                                  product(z[1], minor2(x[2], y[2], x[0], y[0]))),
                              product(z[2], minor2(x[0], y[0], x[1], y[1])));
  return sign_of(exact);
}

int incircle(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const Vec2 ad = a - d, bd = b - d, cd = c - d;
  const double bc = bd.x() * cd.y() - cd.x() * bd.y();
  const double ca = cd.x() * ad.y() - ad.x() * cd.y();
  const double ab = ad.x() * bd.y() - bd.x() * ad.y();
  const double alift = ad.squaredNorm(), blift = bd.squaredNorm(), clift = cd.squaredNorm();
  const double det = alift * bc + blift * ca + clift * ab;
  const double permanent = (std::abs(bd.x() * cd.y()) + std::abs(cd.x() * bd.y())) * alift +
                           (std::abs(cd.x() * ad.y()) + std::abs(ad.x() * cd.y())) * blift +
                           (std::abs(ad.x() * bd.y()) + std::abs(bd.x() * ad.y())) * clift;
  if (std::abs(det) > (10 + 96 * kEpsilon) * kEpsilon * permanent) return sign_of(det);
  ++predicates_detail::exact_evaluations;
  Expansion x[3], y[3], lift[3];
  const Vec2* p[3] = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) {
    x[i] = difference(p[i]->x(), d.x());
    y[i] = difference(p[i]->y(), d.y());
    lift[i] = sum(product(x[i], x[i]), product(y[i], y[i]));
  }
  const Expansion exact = sum(sum(product(lift[0], minor2(x[1], y[1], x[2], y[2])),
                                  product(lift[1], minor2(x[2], y[2], x[0], y[0]))),
                              product(lift[2], minor2(x[0], y[0], x[1], y[1])));
  return sign_of(exact);
}

int insphere(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e) {
  // Shewchuk's expansion by 2 x 2 minors of the points relative to e, and his bound.
  const Vec3 ae = a - e, be = b - e, ce = c - e, de = d - e;
  auto m2 = [](const Vec3& p, const Vec3& q) { return p.x() * q.y() - q.x() * p.y(); };
  auto p2 = [](const Vec3& p, const Vec3& q) {
    return std::abs(p.x() * q.y()) + std::abs(q.x() * p.y());
  };
  const double ab = m2(ae, be), bc = m2(be, ce), cd = m2(ce, de), da = m2(de, ae), ac = m2(ae, ce),
               bd = m2(be, de);
  const double abc = ae.z() * bc - be.z() * ac + ce.z() * ab;
  const double bcd = be.z() * cd - ce.z() * bd + de.z() * bc;
  const double cda = ce.z() * da + de.z() * ac + ae.z() * cd;
  const double dab = de.z() * ab + ae.z() * bd + be.z() * da;
  const double alift = ae.squaredNorm(), blift = be.squaredNorm(), clift = ce.squaredNorm(),
               dlift = de.squaredNorm();
  const double det = (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
  const double pab = p2(ae, be), pbc = p2(be, ce), pcd = p2(ce, de), pda = p2(de, ae),
               pac = p2(ae, ce), pbd = p2(be, de);
  const double permanent =
      ((pcd * std::abs(be.z()) + pbd * std::abs(ce.z()) + pbc * std::abs(de.z())) * alift +
       (pda * std::abs(ce.z()) + pac * std::abs(de.z()) + pcd * std::abs(ae.z())) * blift) +
      ((pab * std::abs(de.z()) + pbd * std::abs(ae.z()) + pda * std::abs(be.z())) * clift +
       (pbc * std::abs(ae.z()) + pac * std::abs(be.z()) + pab * std::abs(ce.z())) * dlift);
  if (std::abs(det) > (16 + 224 * kEpsilon) * kEpsilon * permanent) return sign_of(det);
  ++predicates_detail::exact_evaluations;
  Expansion x[4], y[4], z[4], lift[4];
  const Vec3* p[4] = {&a, &b, &c, &d};
  for (int i = 0; i < 4; ++i) {
    x[i] = difference(p[i]->x(), e.x());
    y[i] = difference(p[i]->y(), e.y());
    z[i] = difference(p[i]->z(), e.z());
    lift[i] = sum(sum(product(x[i], x[i]), product(y[i], y[i])), product(z[i], z[i]));
  }
  auto minor = [&](int i, int j) { return minor2(x[i], y[i], x[j], y[j]); };
  const Expansion eab = minor(0, 1), ebc = minor(1, 2), ecd = minor(2, 3), eda = minor(3, 0),
                  eac = minor(0, 2), ebd = minor(1, 3);
  auto combine3 = [](const Expansion& p1, const Expansion& q1, const Expansion& p2,
                     const Expansion& q2, const Expansion& p3, const Expansion& q3) {
    return sum(sum(product(p1, q1), product(p2, q2)), product(p3, q3));
  };
  const Expansion eabc = combine3(z[0], ebc, negate(z[1]), eac, z[2], eab);
  const Expansion ebcd = combine3(z[1], ecd, negate(z[2]), ebd, z[3], ebc);
  const Expansion ecda = combine3(z[2], eda, z[3], eac, z[0], ecd);
  const Expansion edab = combine3(z[3], eab, z[0], ebd, z[1], eda);
  const Expansion exact = sum(sum(product(lift[3], eabc), negate(product(lift[2], edab))),
                              sum(product(lift[1], ecda), negate(product(lift[0], ebcd))));
  return sign_of(exact);
}

// The determinant of the rows [p, |p|^2, 1] is linear in each lift, so raising point r's lift by
// its infinitesimal adds that times the cofactor: (-1)^(r + k) times the orientation of the
// other points, in their order (k the lift's column). The largest infinitesimal, the highest
// index's, decides unless its cofactor vanishes; then the next.
namespace {

template <int N, typename Point, typename Orient>
int lifted_sos(const Point* const (&p)[N], const uint32_t (&id)[N], Orient orient) {
  int order[N];
  for (int i = 0; i < N; ++i) order[i] = i;
  std::sort(order, order + N, [&](int u, int w) { return id[u] > id[w]; });
  for (int r : order) {
    const Point* others[N - 1];
    for (int k = 0, n = 0; k < N; ++k)
      if (k != r) others[n++] = p[k];
    const int o = orient(others);
    // Raising the last point's lift (r = N - 1) moves it out: the sign is -orient there.
    if (o != 0) return (N - 1 - r) % 2 == 0 ? -o : o;
  }
  return 0;
}

}  // namespace

int incircle_sos(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, uint32_t ia,
                 uint32_t ib, uint32_t ic, uint32_t id) {
  const int exact = incircle(a, b, c, d);
  if (exact != 0) return exact;
  const Vec2* const p[4] = {&a, &b, &c, &d};
  return lifted_sos<4>(p, {ia, ib, ic, id},
                       [](const Vec2* const(&q)[3]) { return orient2d(*q[0], *q[1], *q[2]); });
}

int insphere_sos(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e,
                 uint32_t ia, uint32_t ib, uint32_t ic, uint32_t id, uint32_t ie) {
  const int exact = insphere(a, b, c, d, e);
  if (exact != 0) return exact;
  const Vec3* const p[5] = {&a, &b, &c, &d, &e};
  return lifted_sos<5>(p, {ia, ib, ic, id, ie}, [](const Vec3* const(&q)[4]) {
    return orient3d(*q[0], *q[1], *q[2], *q[3]);
  });
}

namespace {

// The terms of det [p_r + e_r, 1] (rows r = 0..3, e_r the perturbation of row r) in the order
// of their size: a term perturbs rows r_1.. in columns c_1.. (distinct both), and its power of
// eps is the sum of 2^(3 rank(r_i) + c_i), distinct for distinct terms. Its coefficient is
// the complementary minor with the Laplace sign.
struct SosTerm {
  int count;           // perturbed entries, 1 to 3
  int row[3], col[3];  // by rank of the row's index (0: lowest index, moved most)
  uint32_t power;
};

std::vector<SosTerm> orient3d_terms() {
  std::vector<SosTerm> terms;
  for (int mask = 1; mask < (1 << 12); ++mask) {  // a subset of the 4 x 3 entries
    SosTerm t{0, {0, 0, 0}, {0, 0, 0}, 0};
    int rows = 0, cols = 0;
    bool valid = true;
    for (int e = 0; e < 12 && valid; ++e)
      if (mask & (1 << e)) {
        const int r = e / 3, c = e % 3;
        if ((rows & (1 << r)) || (cols & (1 << c)) || t.count == 3) {
          valid = false;
          break;
        }
        rows |= 1 << r, cols |= 1 << c;
        t.row[t.count] = r, t.col[t.count] = c, ++t.count;
        t.power += 1u << (3 * r + c);
      }
    if (valid) terms.push_back(t);
  }
  std::sort(terms.begin(), terms.end(),
            [](const SosTerm& x, const SosTerm& y) { return x.power < y.power; });
  return terms;
}

}  // namespace

int orient3d_sos(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, uint32_t ia,
                 uint32_t ib, uint32_t ic, uint32_t id) {
  const int exact = orient3d(a, b, c, d);
  if (exact != 0) return exact;
  static const std::vector<SosTerm> terms = orient3d_terms();
  // Rows sorted by index; the sort's parity multiplies every coefficient.
  const Vec3* p[4] = {&a, &b, &c, &d};
  uint32_t idx[4] = {ia, ib, ic, id};
  const int parity = sort_by_index(p, idx);
  for (const SosTerm& t : terms) {
    // The rows and columns left, in order (column 3 is the column of ones).
    int rows[4], cols[4], nr = 0, nc = 0;
    for (int r = 0; r < 4; ++r)
      if (std::find(t.row, t.row + t.count, r) == t.row + t.count) rows[nr++] = r;
    for (int col = 0; col < 4; ++col)
      if (std::find(t.col, t.col + t.count, col) == t.col + t.count) cols[nc++] = col;
    int minor;
    if (t.count == 1) {  // a 3 x 3 minor: two coordinates and the ones, an orient2d
      const auto at = [&](int r) { return Vec2((*p[rows[r]])[cols[0]], (*p[rows[r]])[cols[1]]); };
      minor = orient2d(at(0), at(1), at(2));
    } else if (t.count == 2) {  // [[x_p, 1], [x_q, 1]]: x_p - x_q
      const double xp = (*p[rows[0]])[cols[0]], xq = (*p[rows[1]])[cols[0]];
      minor = xp > xq ? 1 : (xp < xq ? -1 : 0);
    } else {
      minor = 1;
    }
    if (minor == 0) continue;
    // Laplace's sign: (-1)^(sum of rows and columns) times the parity of the columns taken
    // in the order of their rows.
    int sign = 1;
    for (int i = 0; i < t.count; ++i) {
      if ((t.row[i] + t.col[i]) % 2) sign = -sign;
      for (int j = i + 1; j < t.count; ++j)
        if ((t.row[i] < t.row[j]) != (t.col[i] < t.col[j])) sign = -sign;
    }
    return parity * sign * minor;
  }
  return 0;  // not reached: the terms of three entries have coefficient +-1
}

}  // namespace polylab
