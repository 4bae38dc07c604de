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
