// Divider models for t = -dev / div (kernel-free), each with the latency its parameters imply,
// and the division-free alternative: CR deciding entry and exit by cross-multiplication and
// dividing once per object.
//
// - exact: the quotient correctly rounded in the datapath's format (Arith::div); its latency is
//   the configured divider latency.
// - newton_raphson: |y| = m 2^E with m in [1, 2); a seed x0 ~ 1/m read from a table indexed by
//   the top seed_bits fraction bits of m (each entry 1 / (interval midpoint), rounded to
//   seed_bits + 2 fraction bits: relative error about 2^-(seed_bits+1)); `iterations` steps
//   x <- x (2 - m x), every multiply and subtract rounded in the format (the error squares
//   each step down to the format's floor); then 1/y = +-x 2^-E and q = x_dividend * (1/y), both
//   rounded in the format.
//   Latency: 1 (seed read) + iterations * (2 mul + 1 add) + 1 mul (the final product).
// - digit_recurrence: radix 2, one quotient bit per stage; `quotient_bits` significant bits of
//   |x| / |y| counted from the leading one, truncated (the remainder is dropped), sign applied,
//   then held in the format (rounded only if quotient_bits exceeds its precision).
//   Latency: ceil(quotient_bits / bits_per_cycle) + 1 (the final sign and normalisation).
//
// Both approximate dividers hand exceptional operands (y == 0, infinities, NaN) to the format's
// own division, so x / 0 stays +-inf (or the saturated word) and NaN stays NaN.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "datapath/cr_core.h"
#include "datapath/divider_config.h"
#include "datapath/number_format.h"

namespace raycross {

// Cycles of one division: exact_div for the exact divider, the formulas above otherwise.
std::uint64_t divider_latency(const DividerConfig& config, std::uint64_t mul, std::uint64_t add,
                              std::uint64_t exact_div);

// The seed table's entry for m in [1, 2).
double nr_seed(int seed_bits, double m);
// x / y by the configured divider in the datapath `a`.
double divide(const DividerConfig& config, const Arith& a, double x, double y);

// A datapath whose division goes through a divider model; everything else is Arith's. The
// cores are templates over the arithmetic type, so cr_test(DividerArith, ...) uses it.
class DividerArith : public Arith {
 public:
  DividerArith(const NumberFormat& format, const DividerConfig& divider);
  const DividerConfig& divider() const { return m_divider; }
  double div(double x, double y) const {
    return m_divider.kind == DividerKind::exact ? Arith::div(x, y) : divide(m_divider, *this, x, y);
  }

 private:
  DividerConfig m_divider;
};

// The sign of a*b - c*d, exactly (finite operands): the double-width products of a
// multiplier that keeps all 106 bits. -1, 0 or 1.
int product_difference_sign(double a, double b, double c, double d);

// n1/d1 > n2/d2 (d1, d2 non-zero), decided without dividing: multiplying by d1 d2 keeps the
// inequality when d1 d2 > 0 and flips it otherwise. With an infinite operand (an overflowed
// reduced format) the quotients are compared instead, NaN comparing false, as cr_test would.
bool fraction_greater(double n1, double d1, double n2, double d2);

// CR without a divider in the face loop: every candidate t = -dev/div is kept as the pair
// (-dev, div), t > t_in and t < t_out are decided by fraction_greater (two exact products per
// comparison), t_in >= 0 by the sign of -dev, and t0 = -dev/div is divided once, for the entry
// face, by a.div. dev and div are computed exactly as cr_test computes them.
//
// Same results as cr_test, bit for bit, except where cr_test's rounded quotients differ in
// order from the exact ones. Rounding is monotonic, so it never reverses two candidates; it can
// only merge them into a tie: two entering faces whose t round to one value (cr_test keeps the
// first face, this variant the larger exact t), t_in and t_out rounding equal (cr_test misses,
// this variant hits when t_in < t_out exactly), and a tiny negative t_in rounding to -0
// (cr_test hits at t = 0, this variant calls the origin inside). In a reduced format a quotient
// that overflows or underflows also merges values; the cross-multiplication never does.
template <class P, class Q>
inline Crossing cr_test_cross_multiply(const P& p, const Q& q, const Prototype& proto,
                                       const LocalRay& ray) {
  bool has_in = false, has_out = false;
  double n_in = 0, d_in = 0, n_out = 0, d_out = 0;  // t_in = n_in / d_in, t_out = n_out / d_out
  int gin = -1;
  const bool missed = !each_face_plane(p, q, proto, ray, [&](double dev, double div, int f) {
    // The inf / inf that cr_test's division would turn into NaN.
    if (std::isinf(dev) && std::isinf(div)) return false;
    if (div == 0.0) return !(dev > 0.0);
    const double num = q.neg(dev);
    if (div < 0.0) {
      if (!has_in || fraction_greater(num, div, n_in, d_in)) {
        has_in = true;
        n_in = num;
        d_in = div;
        gin = f;
      }
    } else if (!has_out || fraction_greater(n_out, d_out, num, div)) {
      has_out = true;
      n_out = num;
      d_out = div;
    }
    return true;
  });
  if (missed) return {};
  // No entering face: t_in = -inf; no exiting face: t_out = +inf.
  const bool interval = !has_in || !has_out || fraction_greater(n_out, d_out, n_in, d_in);
  if (!interval) return {};
  Crossing res;
  // d_in < 0, so t_in >= 0 exactly when -dev <= 0 (and t_out > 0 when -dev > 0 for d_out > 0).
  if (has_in && n_in <= 0.0) {
    res.cross = true;
    res.gin = gin;
    res.t0 = q.div(n_in, d_in);
  } else if (!has_out || n_out > 0.0) {
    res.inside = true;
  }
  return res;
}
// One format for both.
template <class A>
inline Crossing cr_test_cross_multiply(const A& a, const Prototype& proto, const LocalRay& ray) {
  return cr_test_cross_multiply(a, a, proto, ray);
}

}  // namespace raycross
