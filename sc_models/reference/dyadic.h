// Exact dyadic arithmetic for the exact reference (exact_reference.h): a value m 2^e with m a
// big integer. Sums and products of dyadics are dyadic, so every value before the division is
// one of these, exact; this is much cheaper than a general rational, which would reduce by a gcd
// after every operation. Internal to the reference layer (it pulls in Boost.Multiprecision).
#pragma once

#include <cstdint>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/multiprecision/cpp_int.hpp>

namespace raycross {

using BigInt = boost::multiprecision::cpp_int;
using HighFloat = boost::multiprecision::cpp_bin_float_100;  // 334 significand bits

struct Dy {
  BigInt m;
  int e = 0;
};

Dy from_double(double x);
Dy from_high(const HighFloat& x);

inline Dy add(const Dy& a, const Dy& b) {
  if (a.m.is_zero()) return b;
  if (b.m.is_zero()) return a;
  Dy r;
  if (a.e <= b.e) {
    r.m = a.m + (b.m << (b.e - a.e));
    r.e = a.e;
  } else {
    r.m = b.m + (a.m << (a.e - b.e));
    r.e = b.e;
  }
  return r;
}

inline Dy neg(Dy a) {
  a.m = -a.m;
  return a;
}

inline Dy sub(const Dy& a, const Dy& b) { return add(a, neg(b)); }

inline Dy mul(const Dy& a, const Dy& b) {
  Dy r;
  if (a.m.is_zero() || b.m.is_zero()) return r;
  r.m = a.m * b.m;
  r.e = a.e + b.e;
  return r;
}

inline Dy abs(Dy a) {
  if (a.m.sign() < 0) a.m = -a.m;
  return a;
}

inline int sign(const Dy& a) { return a.m.sign(); }

inline Dy dot(const Dy x[3], const Dy y[3]) {
  return add(add(mul(x[0], y[0]), mul(x[1], y[1])), mul(x[2], y[2]));
}

// The double nearest n / d (d != 0), ties to even.
double ratio_to_double(const Dy& n, const Dy& d);
// The double nearest x; *exact, when given: whether it equals x.
double to_double(const Dy& x, bool* exact = nullptr);

// t = num / den with den > 0.
struct Frac {
  Dy num, den;
};

inline int compare(const Frac& a, const Frac& b) {
  return sign(sub(mul(a.num, b.den), mul(b.num, a.den)));
}

}  // namespace raycross
