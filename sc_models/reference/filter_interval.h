// Double intervals for the exact reference's filter (exact_filter.h): Boost.Interval with a
// rounding policy that needs no change of the FPU rounding mode. Each bound is computed in the
// default round-to-nearest and then moved one ulp outward; a correctly rounded result is within
// half an ulp of the exact one, so the exact result lies inside. This holds whatever the
// compiler does with rounding-mode changes (none are made), at the price of one ulp per step.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <boost/numeric/interval.hpp>

namespace raycross {

// The next double towards +inf (-inf); NaN and the infinity in that direction stay.
inline double next_up(double x) {
  if (!(x < std::numeric_limits<double>::infinity())) return x;
  if (x == 0.0) return std::numeric_limits<double>::denorm_min();
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  b = x > 0.0 ? b + 1 : b - 1;
  std::memcpy(&x, &b, sizeof b);
  return x;
}
inline double next_down(double x) { return -next_up(-x); }

// Boost.Interval's rounding interface (the members rounded_arith_exact has).
struct OutwardRounding {
  static bool zero_product(double x, double y) {
    return (x == 0.0 && std::isfinite(y)) || (y == 0.0 && std::isfinite(x));
  }
  void init() {}
  template <class U>
  double conv_down(const U& v) {
    return next_down(static_cast<double>(v));
  }
  template <class U>
  double conv_up(const U& v) {
    return next_up(static_cast<double>(v));
  }
  // Adding 0 and multiplying by 0 are exact: kept so, axis-aligned data stays tight.
  double add_down(double x, double y) { return y == 0.0 ? x : x == 0.0 ? y : next_down(x + y); }
  double add_up(double x, double y) { return y == 0.0 ? x : x == 0.0 ? y : next_up(x + y); }
  double sub_down(double x, double y) { return y == 0.0 ? x : next_down(x - y); }
  double sub_up(double x, double y) { return y == 0.0 ? x : next_up(x - y); }
  double mul_down(double x, double y) { return zero_product(x, y) ? 0.0 : next_down(x * y); }
  double mul_up(double x, double y) { return zero_product(x, y) ? 0.0 : next_up(x * y); }
  double div_down(double x, double y) { return next_down(x / y); }
  double div_up(double x, double y) { return next_up(x / y); }
  double median(double x, double y) { return (x + y) / 2; }
  double sqrt_down(double x);  // not used: left undefined so that a use fails to link
  double sqrt_up(double x);
  double int_down(double x);
  double int_up(double x);
};

using Interval = boost::numeric::interval<
    double, boost::numeric::interval_lib::policies<
                OutwardRounding, boost::numeric::interval_lib::checking_base<double>>>;

}  // namespace raycross

namespace raycross {

// CR's per-face dot products with a forward error bound, where the per-face cost is: a plain
// double evaluation and a bound on its distance from the exact value, with no rounding
// switches and no branches. For n . c + d summed in that order (four terms), the rounding
// error is at most gamma_4 (|n| . |c| + |d|), gamma_4 = 4u / (1 - 4u) < 5u (Higham, Accuracy
// and Stability of Numerical Algorithms, 3.1), provided no product underflows or overflows;
// the values' own uncertainty (c within r of the exact vector, d within r_d) adds
// |n| . r + r_d. The bound itself is computed in doubles and then scaled by 1 + 2^-45 (far
// more than its few roundings lose) plus a few subnormal steps (products of a radius that
// underflow). Valid only when every nonzero magnitude is within kBallRange (see in_ball_range):
// products then stay between 2^-851 and 2^800.
constexpr double kBallGamma = 5.0 * 0x1p-53;
constexpr double kBallRangeLo = 0x1p-400, kBallRangeHi = 0x1p400;

inline bool in_ball_range(double x) {
  const double a = std::fabs(x);
  return a == 0.0 || (a >= kBallRangeLo && a <= kBallRangeHi);
}

inline double safe_bound(double e) {
  return e * (1.0 + 0x1p-45) + 8.0 * std::numeric_limits<double>::denorm_min();
}

// A vector known to within a radius: centre c, |exact - c| <= r componentwise; a = gamma |c| + r
// is what a face's bound needs of it.
struct BallVector {
  double c[3], a[3];
  bool in_range = true;
};

// From intervals: the midpoint and a radius rounded up.
inline BallVector ball_vector(const Interval v[3]) {
  BallVector b;
  for (int k = 0; k < 3; ++k) {
    const double lo = v[k].lower(), hi = v[k].upper();
    const double c = lo == hi ? lo : lo + (hi - lo) / 2;  // within [lo, hi]: no overflow
    const double r = lo == hi ? 0.0 : next_up(std::max(hi - c, c - lo));
    b.c[k] = c;
    b.a[k] = std::fabs(c) * kBallGamma + r;
    b.in_range = b.in_range && in_ball_range(c) && r <= kBallRangeHi && std::isfinite(lo) &&
                 std::isfinite(hi);
  }
  return b;
}

}  // namespace raycross
