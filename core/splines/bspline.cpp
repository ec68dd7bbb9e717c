#include "core/splines/bspline.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <string>

namespace polylab {

namespace {

using Vec4 = Eigen::Vector4d;

// The span k with knots[k] <= t < knots[k + 1] among p..n-1 (the last one for t at the end).
size_t find_span(const std::vector<double>& knots, int p, size_t n, double t) {
  if (t >= knots[n]) {
    size_t k = n - 1;
    while (k > size_t(p) && knots[k] >= knots[k + 1]) --k;
    return k;
  }
  if (t <= knots[size_t(p)]) {
    size_t k = size_t(p);
    while (k + 1 < n && knots[k + 1] <= t) ++k;
    return k;
  }
  const auto it = std::upper_bound(knots.begin() + p, knots.begin() + long(n) + 1, t);
  return size_t(it - knots.begin()) - 1;
}

// The nonzero basis functions at t and their derivatives up to `order` (Piegl and Tiller's
// A2.3): ders[k][j] is the k-th derivative of N_{span - p + j, p}.
std::vector<std::vector<double>> basis_derivatives(const std::vector<double>& U, int p, size_t span,
                                                   double t, int order) {
  const size_t q = size_t(p);
  std::vector<std::vector<double>> ndu(q + 1, std::vector<double>(q + 1, 0.0));
  std::vector<double> left(q + 1), right(q + 1);
  ndu[0][0] = 1;
  for (size_t j = 1; j <= q; ++j) {
    left[j] = t - U[span + 1 - j];
    right[j] = U[span + j] - t;
    double saved = 0;
    for (size_t r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  const size_t n = size_t(std::min(order, p));
  std::vector<std::vector<double>> ders(size_t(order) + 1, std::vector<double>(q + 1, 0.0));
  for (size_t j = 0; j <= q; ++j) ders[0][j] = ndu[j][q];
  std::vector<std::vector<double>> a(2, std::vector<double>(q + 1, 0.0));
  for (size_t r = 0; r <= q; ++r) {
    size_t s1 = 0, s2 = 1;
    a[0][0] = 1;
    for (size_t k = 1; k <= n; ++k) {
      double d = 0;
      const long rk = long(r) - long(k), pk = long(q) - long(k);
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[size_t(pk + 1)][size_t(rk)];
        d = a[s2][0] * ndu[size_t(rk)][size_t(pk)];
      }
      const long j1 = rk >= -1 ? 1 : -rk;
      const long j2 = long(r) - 1 <= pk ? long(k) - 1 : long(q) - long(r);
      for (long j = j1; j <= j2; ++j) {
        a[s2][size_t(j)] =
            (a[s1][size_t(j)] - a[s1][size_t(j - 1)]) / ndu[size_t(pk + 1)][size_t(rk + j)];
        d += a[s2][size_t(j)] * ndu[size_t(rk + j)][size_t(pk)];
      }
      if (long(r) <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[size_t(pk + 1)][r];
        d += a[s2][k] * ndu[r][size_t(pk)];
      }
      ders[k][r] = d;
      std::swap(s1, s2);
    }
  }
  double factor = double(p);
  for (size_t k = 1; k <= n; ++k) {
    for (size_t j = 0; j <= q; ++j) ders[k][j] *= factor;
    factor *= double(p) - double(k);
  }
  return ders;
}

std::vector<Vec4> homogeneous(const std::vector<Vec3>& control, const std::vector<double>& w) {
  std::vector<Vec4> out(control.size());
  for (size_t i = 0; i < control.size(); ++i) {
    const double wi = w.empty() ? 1.0 : w[i];
    out[i] << wi * control[i], wi;
  }
  return out;
}

// De Boor's algorithm on homogeneous points pw (the curve's span `span`).
// `rounds`, if given, receives the points of every round: the p + 1 acting control points, then
// p, p - 1, ... down to the point.
Vec4 de_boor(const std::vector<double>& U, int p, size_t span, double t,
             const std::vector<Vec4>& pw, std::vector<std::vector<Vec4>>* rounds = nullptr) {
  std::vector<Vec4> d(size_t(p) + 1);
  for (size_t j = 0; j <= size_t(p); ++j) d[j] = pw[j + span - size_t(p)];
  if (rounds) rounds->push_back(d);
  for (size_t r = 1; r <= size_t(p); ++r) {
    for (size_t j = size_t(p); j >= r; --j) {
      const size_t i = j + span - size_t(p);
      const double denom = U[i + size_t(p) + 1 - r] - U[i];
      const double alpha = denom > 0 ? (t - U[i]) / denom : 0.0;
      d[j] = (1 - alpha) * d[j - 1] + alpha * d[j];
    }
    if (rounds) rounds->emplace_back(d.begin() + long(r), d.end());
  }
  return d[size_t(p)];
}

void check_knots(const std::vector<double>& knots, size_t n, int degree, const char* what) {
  if (degree < 1) throw InputError(std::string(what) + ": the degree must be at least 1");
  if (n <= size_t(degree))
    throw InputError(std::string(what) + ": degree " + std::to_string(degree) + " needs at least " +
                     std::to_string(degree + 1) + " control points, there are " +
                     std::to_string(n));
  if (knots.size() != n + size_t(degree) + 1)
    throw InputError(std::string(what) + ": " + std::to_string(n) + " control points of degree " +
                     std::to_string(degree) + " need " + std::to_string(n + size_t(degree) + 1) +
                     " knots, there are " + std::to_string(knots.size()));
  for (size_t i = 0; i + 1 < knots.size(); ++i)
    if (!(knots[i] <= knots[i + 1]) || !std::isfinite(knots[i]))
      throw InputError(std::string(what) + ": the knots must be finite and non-decreasing");
  if (!(knots[size_t(degree)] < knots[n]))
    throw InputError(std::string(what) + ": the knot range is empty");
}

void check_weights(const std::vector<double>& weights, size_t n, const char* what) {
  if (weights.empty()) return;
  if (weights.size() != n)
    throw InputError(std::string(what) + ": one weight per control point is needed");
  for (size_t i = 0; i < n; ++i)
    if (!(weights[i] > 0) || !std::isfinite(weights[i]))
      throw InputError(std::string(what) + ": weight " + std::to_string(i) + " is " +
                       std::to_string(weights[i]) + "; NURBS weights must be positive");
}

// Chord-length parameters in [0, 1] of the points.
std::vector<double> chord_parameters(const std::vector<Vec3>& q) {
  std::vector<double> t(q.size(), 0.0);
  double total = 0;
  for (size_t k = 1; k < q.size(); ++k) {
    const double d = (q[k] - q[k - 1]).norm();
    if (!(d > 0))
      throw InputError("the points to fit have two equal consecutive points (" +
                       std::to_string(k - 1) + " and " + std::to_string(k) + ")");
    total += d;
    t[k] = total;
  }
  for (double& x : t) x /= total;
  t.back() = 1;
  return t;
}

// Clamped knots whose interior ones average the parameters (Piegl and Tiller 9.8).
std::vector<double> averaged_knots(const std::vector<double>& t, int p) {
  const size_t n = t.size(), q = size_t(p);
  std::vector<double> knots(n + q + 1, 0.0);
  for (size_t i = n; i < knots.size(); ++i) knots[i] = 1;
  for (size_t j = 1; j + q < n; ++j) {
    double sum = 0;
    for (size_t i = j; i < j + q; ++i) sum += t[i];
    knots[j + q] = sum / double(q);
  }
  return knots;
}

// Control points of degree p with `knots` whose curve passes through q[k] at t[k].
std::vector<Vec3> solve_interpolation(const std::vector<Vec3>& q, int p,
                                      const std::vector<double>& t,
                                      const std::vector<double>& knots) {
  const size_t n = q.size();
  std::vector<Eigen::Triplet<double>> entries;
  for (size_t k = 0; k < n; ++k) {
    const size_t span = find_span(knots, p, n, t[k]);
    const auto ders = basis_derivatives(knots, p, span, t[k], 0);
    for (size_t j = 0; j <= size_t(p); ++j)
      if (ders[0][j] != 0) entries.emplace_back(int(k), int(span - size_t(p) + j), ders[0][j]);
  }
  Eigen::SparseMatrix<double> a{long(n), long(n)};
  a.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(a);
  if (lu.info() != Eigen::Success) throw InputError("the interpolation system is singular");
  Eigen::MatrixXd rhs(int(n), 3);
  for (size_t k = 0; k < n; ++k) rhs.row(int(k)) = q[k].transpose();
  const Eigen::MatrixXd x = lu.solve(rhs);
  std::vector<Vec3> control(n);
  for (size_t i = 0; i < n; ++i) control[i] = x.row(int(i)).transpose();
  return control;
}

size_t multiplicity(const std::vector<double>& knots, double t) {
  return size_t(std::count(knots.begin(), knots.end(), t));
}

}  // namespace

BasisAt basis_at(const std::vector<double>& knots, int degree, size_t n, double t) {
  t = std::clamp(t, knots[size_t(degree)], knots[n]);
  const size_t span = find_span(knots, degree, n, t);
  return {span - size_t(degree), basis_derivatives(knots, degree, span, t, 0)[0]};
}

void check_curve(const SplineCurve& c) {
  check_knots(c.knots, c.control.size(), c.degree, "spline curve");
  check_weights(c.weights, c.control.size(), "spline curve");
}

std::vector<double> clamped_uniform_knots(size_t n, int degree) {
  const size_t q = size_t(degree);
  if (n <= q)
    throw InputError("degree " + std::to_string(degree) + " needs at least " +
                     std::to_string(degree + 1) + " control points, there are " +
                     std::to_string(n));
  std::vector<double> knots(n + q + 1, 0.0);
  const size_t spans = n - q;
  for (size_t i = 1; i < spans; ++i) knots[q + i] = double(i) / double(spans);
  for (size_t i = n; i < knots.size(); ++i) knots[i] = 1;
  return knots;
}

SplineCurve bezier_curve(std::vector<Vec3> control) {
  SplineCurve c;
  c.degree = int(control.size()) - 1;
  if (c.degree < 1) throw InputError("a Bézier curve needs at least 2 control points");
  c.knots = clamped_uniform_knots(control.size(), c.degree);
  c.control = std::move(control);
  return c;
}

Vec3 de_casteljau(const std::vector<Vec3>& control, double t) {
  std::vector<Vec3> d = control;
  for (size_t r = 1; r < d.size(); ++r)
    for (size_t i = 0; i + r < d.size(); ++i) d[i] = (1 - t) * d[i] + t * d[i + 1];
  return d.empty() ? Vec3::Zero() : d[0];
}

Vec3 evaluate(const SplineCurve& c, double t) {
  check_curve(c);
  t = std::clamp(t, c.t_min(), c.t_max());
  const size_t span = find_span(c.knots, c.degree, c.control.size(), t);
  const Vec4 h = de_boor(c.knots, c.degree, span, t, homogeneous(c.control, c.weights));
  return h.head<3>() / h.w();
}

std::vector<std::vector<Vec3>> de_boor_construction(const SplineCurve& c, double t) {
  check_curve(c);
  t = std::clamp(t, c.t_min(), c.t_max());
  const size_t span = find_span(c.knots, c.degree, c.control.size(), t);
  std::vector<std::vector<Vec4>> rounds;
  de_boor(c.knots, c.degree, span, t, homogeneous(c.control, c.weights), &rounds);
  std::vector<std::vector<Vec3>> out;
  for (const auto& round : rounds) {
    out.emplace_back();
    for (const Vec4& h : round) out.back().push_back(h.head<3>() / h.w());
  }
  return out;
}

std::vector<Vec3> derivatives(const SplineCurve& c, double t, int order) {
  check_curve(c);
  t = std::clamp(t, c.t_min(), c.t_max());
  const size_t span = find_span(c.knots, c.degree, c.control.size(), t);
  const auto ders = basis_derivatives(c.knots, c.degree, span, t, order);
  const std::vector<Vec4> pw = homogeneous(c.control, c.weights);
  // Derivatives of the homogeneous curve (A, w), then the quotient rule (Piegl and Tiller 4.8).
  std::vector<Vec4> h(size_t(order) + 1, Vec4::Zero());
  for (size_t k = 0; k <= size_t(order); ++k)
    for (size_t j = 0; j <= size_t(c.degree); ++j)
      h[k] += ders[k][j] * pw[span - size_t(c.degree) + j];
  std::vector<Vec3> out(size_t(order) + 1);
  for (size_t k = 0; k <= size_t(order); ++k) {
    Vec3 v = h[k].head<3>();
    double binom = 1;
    for (size_t i = 1; i <= k; ++i) {
      binom = binom * double(k - i + 1) / double(i);
      v -= binom * h[i].w() * out[k - i];
    }
    out[k] = v / h[0].w();
  }
  return out;
}

SplineCurve insert_knot(const SplineCurve& c, double t) {
  check_curve(c);
  if (!(t > c.t_min() && t < c.t_max()))
    throw InputError("a knot can only be inserted inside the curve's range");
  const size_t p = size_t(c.degree), n = c.control.size();
  if (multiplicity(c.knots, t) >= p)
    throw InputError("the knot already has multiplicity " +
                     std::to_string(multiplicity(c.knots, t)));
  const size_t k = find_span(c.knots, c.degree, n, t);
  const std::vector<Vec4> pw = homogeneous(c.control, c.weights);
  std::vector<Vec4> q(n + 1);
  for (size_t i = 0; i <= n; ++i) {
    if (i + p <= k) {
      q[i] = pw[i];
    } else if (i > k) {
      q[i] = pw[i - 1];
    } else {
      const double a = (t - c.knots[i]) / (c.knots[i + p] - c.knots[i]);
      q[i] = (1 - a) * pw[i - 1] + a * pw[i];
    }
  }
  SplineCurve out;
  out.degree = c.degree;
  out.knots = c.knots;
  out.knots.insert(out.knots.begin() + long(k) + 1, t);
  out.control.resize(n + 1);
  if (!c.weights.empty()) out.weights.resize(n + 1);
  for (size_t i = 0; i <= n; ++i) {
    out.control[i] = q[i].head<3>() / q[i].w();
    if (!c.weights.empty()) out.weights[i] = q[i].w();
  }
  return out;
}

SplineCurve elevate_degree(const SplineCurve& curve) {
  check_curve(curve);
  const size_t p = size_t(curve.degree);
  for (size_t i = 0; i <= p; ++i)
    if (curve.knots[i] != curve.t_min() || curve.knots[curve.knots.size() - 1 - i] != curve.t_max())
      throw InputError(
          "degree elevation needs clamped end knots (the curve through its end points)");
  // Bézier segments: every interior knot to multiplicity p.
  SplineCurve c = curve;
  std::vector<double> interior;
  for (size_t i = p + 1; i < c.control.size(); ++i)
    if (interior.empty() || interior.back() != c.knots[i]) interior.push_back(c.knots[i]);
  for (double t : interior)
    while (multiplicity(c.knots, t) < p) c = insert_knot(c, t);
  const std::vector<Vec4> pw = homogeneous(c.control, c.weights);
  const size_t segments = (c.control.size() - 1) / p;
  std::vector<Vec4> q;
  for (size_t s = 0; s < segments; ++s) {
    // Each segment's p + 1 points become p + 2: Q_i = i/(p+1) P_{i-1} + (1 - i/(p+1)) P_i.
    const Vec4* b = &pw[s * p];
    for (size_t i = s == 0 ? 0 : 1; i <= p + 1; ++i) {
      const double a = double(i) / double(p + 1);
      q.push_back(i == 0 ? b[0] : i == p + 1 ? b[p] : Vec4(a * b[i - 1] + (1 - a) * b[i]));
    }
  }
  SplineCurve out;
  out.degree = curve.degree + 1;
  for (size_t i = 0; i < p + 2; ++i) out.knots.push_back(curve.t_min());
  for (double t : interior)
    for (size_t i = 0; i < p + 1; ++i) out.knots.push_back(t);
  for (size_t i = 0; i < p + 2; ++i) out.knots.push_back(curve.t_max());
  for (const Vec4& h : q) {
    out.control.push_back(h.head<3>() / h.w());
    if (!curve.weights.empty()) out.weights.push_back(h.w());
  }
  return out;
}

SplineCurve interpolate_curve(const std::vector<Vec3>& points, int degree,
                              std::vector<double>* parameters) {
  if (degree < 1) throw InputError("the degree must be at least 1");
  if (points.size() <= size_t(degree))
    throw InputError("interpolation of degree " + std::to_string(degree) + " needs at least " +
                     std::to_string(degree + 1) + " points, there are " +
                     std::to_string(points.size()));
  const std::vector<double> t = chord_parameters(points);
  SplineCurve c;
  c.degree = degree;
  c.knots = averaged_knots(t, degree);
  c.control = solve_interpolation(points, degree, t, c.knots);
  if (parameters) *parameters = t;
  return c;
}

SplineCurve approximate_curve(const std::vector<Vec3>& points, size_t n_control, int degree) {
  if (n_control <= size_t(degree) || n_control > points.size())
    throw InputError("a least-squares curve of degree " + std::to_string(degree) +
                     " needs between " + std::to_string(degree + 1) + " and " +
                     std::to_string(points.size()) + " control points");
  const std::vector<double> t = chord_parameters(points);
  SplineCurve c;
  c.degree = degree;
  c.knots = clamped_uniform_knots(n_control, degree);
  Eigen::MatrixXd n = Eigen::MatrixXd::Zero(long(points.size()), long(n_control));
  Eigen::MatrixXd q(long(points.size()), 3);
  for (size_t k = 0; k < points.size(); ++k) {
    const size_t span = find_span(c.knots, degree, n_control, t[k]);
    const auto ders = basis_derivatives(c.knots, degree, span, t[k], 0);
    for (size_t j = 0; j <= size_t(degree); ++j)
      n(long(k), long(span - size_t(degree) + j)) = ders[0][j];
    q.row(long(k)) = points[k].transpose();
  }
  const Eigen::MatrixXd x = (n.transpose() * n).ldlt().solve(n.transpose() * q);
  for (size_t i = 0; i < n_control; ++i) c.control.push_back(x.row(long(i)).transpose());
  return c;
}

void check_surface(const SplineSurface& s) {
  if (s.control.size() != s.rows * s.columns)
    throw InputError("spline surface: the net has " + std::to_string(s.control.size()) +
                     " control points, not rows x columns = " + std::to_string(s.rows * s.columns));
  check_knots(s.knots_u, s.rows, s.degree_u, "spline surface (u)");
  check_knots(s.knots_v, s.columns, s.degree_v, "spline surface (v)");
  check_weights(s.weights, s.control.size(), "spline surface");
}

namespace {

// The u-curve of the surface at v: control points (homogeneous) of the column curves at v.
SplineCurve u_curve_at(const SplineSurface& s, double v) {
  const std::vector<Vec4> pw = homogeneous(s.control, s.weights);
  v = std::clamp(v, s.knots_v[size_t(s.degree_v)], s.knots_v[s.columns]);
  const size_t span = find_span(s.knots_v, s.degree_v, s.columns, v);
  SplineCurve c;
  c.degree = s.degree_u;
  c.knots = s.knots_u;
  std::vector<Vec4> row(s.columns);
  for (size_t i = 0; i < s.rows; ++i) {
    for (size_t j = 0; j < s.columns; ++j) row[j] = pw[i * s.columns + j];
    const Vec4 h = de_boor(s.knots_v, s.degree_v, span, v, row);
    c.control.push_back(h.head<3>() / h.w());
    c.weights.push_back(h.w());
  }
  return c;
}

SplineSurface transposed(const SplineSurface& s) {
  SplineSurface t;
  t.degree_u = s.degree_v;
  t.degree_v = s.degree_u;
  t.knots_u = s.knots_v;
  t.knots_v = s.knots_u;
  t.rows = s.columns;
  t.columns = s.rows;
  t.control.resize(s.control.size());
  if (!s.weights.empty()) t.weights.resize(s.weights.size());
  for (size_t i = 0; i < s.rows; ++i)
    for (size_t j = 0; j < s.columns; ++j) {
      t.control[j * s.rows + i] = s.control[i * s.columns + j];
      if (!s.weights.empty()) t.weights[j * s.rows + i] = s.weights[i * s.columns + j];
    }
  return t;
}

}  // namespace

Vec3 evaluate(const SplineSurface& s, double u, double v) {
  check_surface(s);
  return evaluate(u_curve_at(s, v), u);
}

Vec3 surface_normal(const SplineSurface& s, double u, double v) {
  check_surface(s);
  const SplineSurface t = transposed(s);
  // The cross product of the derivatives, and whether it is too small against them to have a
  // direction (rounding decides it).
  bool degenerate = false;
  auto cross_at = [&](double a, double b) -> Vec3 {
    const Vec3 su = derivatives(u_curve_at(s, b), a, 1)[1];
    const Vec3 sv = derivatives(u_curve_at(t, a), b, 1)[1];
    const Vec3 n = su.cross(sv);
    degenerate = !(n.norm() > 1e-10 * (su.squaredNorm() + sv.squaredNorm()));
    return n;
  };
  Vec3 n = cross_at(u, v);
  // Where a row or column of the net collapses to a point (the teapot's lid and bottom) the
  // derivatives are parallel or zero: take the normal's limit from just inside the domain.
  if (degenerate) {
    const double u0 = s.knots_u[size_t(s.degree_u)], u1 = s.knots_u[s.rows];
    const double v0 = s.knots_v[size_t(s.degree_v)], v1 = s.knots_v[s.columns];
    const double step = 1e-6;
    n = cross_at(u + step * ((u0 + u1) / 2 - u), v + step * ((v0 + v1) / 2 - v));
  }
  return degenerate ? Vec3::Zero() : Vec3(n.normalized());
}

SplineSurface interpolate_surface(const std::vector<Vec3>& grid, size_t rows, size_t columns,
                                  int degree_u, int degree_v) {
  if (grid.size() != rows * columns) throw InputError("the grid of points is not rows x columns");
  if (rows <= size_t(degree_u) || columns <= size_t(degree_v))
    throw InputError("a surface of degree " + std::to_string(degree_u) + " x " +
                     std::to_string(degree_v) + " needs at least " + std::to_string(degree_u + 1) +
                     " x " + std::to_string(degree_v + 1) + " points");
  // Parameters averaged over the grid's columns (for u) and rows (for v).
  std::vector<double> tu(rows, 0.0), tv(columns, 0.0);
  for (size_t j = 0; j < columns; ++j) {
    std::vector<Vec3> column(rows);
    for (size_t i = 0; i < rows; ++i) column[i] = grid[i * columns + j];
    const std::vector<double> t = chord_parameters(column);
    for (size_t i = 0; i < rows; ++i) tu[i] += t[i] / double(columns);
  }
  for (size_t i = 0; i < rows; ++i) {
    const std::vector<double> t = chord_parameters(
        {grid.begin() + long(i * columns), grid.begin() + long((i + 1) * columns)});
    for (size_t j = 0; j < columns; ++j) tv[j] += t[j] / double(rows);
  }
  SplineSurface s;
  s.degree_u = degree_u;
  s.degree_v = degree_v;
  s.knots_u = averaged_knots(tu, degree_u);
  s.knots_v = averaged_knots(tv, degree_v);
  s.rows = rows;
  s.columns = columns;
  s.control.resize(grid.size());
  // Through the columns (along u), then through the rows of those control points (along v).
  std::vector<Vec3> r(grid.size());
  for (size_t j = 0; j < columns; ++j) {
    std::vector<Vec3> column(rows);
    for (size_t i = 0; i < rows; ++i) column[i] = grid[i * columns + j];
    const std::vector<Vec3> c = solve_interpolation(column, degree_u, tu, s.knots_u);
    for (size_t i = 0; i < rows; ++i) r[i * columns + j] = c[i];
  }
  for (size_t i = 0; i < rows; ++i) {
    const std::vector<Vec3> c =
        solve_interpolation({r.begin() + long(i * columns), r.begin() + long((i + 1) * columns)},
                            degree_v, tv, s.knots_v);
    for (size_t j = 0; j < columns; ++j) s.control[i * columns + j] = c[j];
  }
  return s;
}

}  // namespace polylab
