// sin, cos and log in plain IEEE arithmetic, so that the CLI and the browser compute the same
// bits: glibc and Emscripten's musl round std::sin, std::cos and std::log differently in the
// last place, and a seeded sample (a noisy scan, a torus) then differs between them, and with
// it every count that a near-tie decides downstream (issue 18). Accurate to a few ulps; used
// where inputs are made, not where speed matters.
#pragma once

#include <cmath>

namespace polylab {

namespace detail {

// sin and cos of r, |r| <= pi/4, by their Taylor series.
inline double sin_kernel(double r) {
  const double r2 = r * r;
  double term = r, sum = r;
  for (int k = 1; k < 12; ++k) {
    term *= -r2 / double((2 * k) * (2 * k + 1));
    sum += term;
  }
  return sum;
}
inline double cos_kernel(double r) {
  const double r2 = r * r;
  double term = 1, sum = 1;
  for (int k = 1; k < 12; ++k) {
    term *= -r2 / double((2 * k - 1) * (2 * k));
    sum += term;
  }
  return sum;
}

// x = quadrant * pi/2 + r with |r| <= pi/4 (Cody and Waite: pi/2 in three parts, so the
// reduction is exact enough for |x| up to about 1e6).
inline double reduce_quarter_turns(double x, long& quadrant) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPiOver2Hi = 1.5707963267341256e+00;  // 33 bits
  constexpr double kPiOver2Mid = 6.0771005065061922e-11;
  constexpr double kPiOver2Lo = 2.0222662487959506e-21;
  const double q = std::nearbyint(x * kTwoOverPi);
  quadrant = long(q);
  return ((x - q * kPiOver2Hi) - q * kPiOver2Mid) - q * kPiOver2Lo;
}

}  // namespace detail

inline double portable_sin(double x) {
  long quadrant;
  const double r = detail::reduce_quarter_turns(x, quadrant);
  switch (quadrant & 3) {
    case 0:
      return detail::sin_kernel(r);
    case 1:
      return detail::cos_kernel(r);
    case 2:
      return -detail::sin_kernel(r);
    default:
      return -detail::cos_kernel(r);
  }
}

inline double portable_cos(double x) {
  long quadrant;
  const double r = detail::reduce_quarter_turns(x, quadrant);
  switch (quadrant & 3) {
    case 0:
      return detail::cos_kernel(r);
    case 1:
      return -detail::sin_kernel(r);
    case 2:
      return -detail::cos_kernel(r);
    default:
      return detail::sin_kernel(r);
  }
}

/// Natural logarithm of x > 0: x = m 2^e with m in [sqrt(1/2), sqrt(2)), and
/// log m = 2 atanh((m - 1) / (m + 1)) by its series.
inline double portable_log(double x) {
  if (!(x > 0)) return x == 0 ? -INFINITY : NAN;
  if (std::isinf(x)) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // [0.5, 1)
  if (m < 0.70710678118654752) {
    m *= 2;
    --e;
  }
  const double s = (m - 1) / (m + 1), s2 = s * s;
  double term = s, sum = 0;
  for (int k = 0; k < 20; ++k) {
    sum += term / double(2 * k + 1);
    term *= s2;
  }
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  return (double(e) * kLn2Hi + 2 * sum) + double(e) * kLn2Lo;
}

}  // namespace polylab
