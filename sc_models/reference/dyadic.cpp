#include "reference/dyadic.h"

#include <cmath>

namespace raycross {

Dy from_double(double x) {
  Dy r;
  if (x == 0.0) return r;
  int ex = 0;
  std::int64_t m = static_cast<std::int64_t>(std::ldexp(std::frexp(x, &ex), 53));
  const int tz = __builtin_ctzll(static_cast<unsigned long long>(m < 0 ? -m : m));
  m /= static_cast<std::int64_t>(1) << tz;  // exact: keeps the integers short
  r.m = m;
  r.e = ex - 53 + tz;
  return r;
}

Dy from_high(const HighFloat& x) {
  Dy r;
  if (x == 0) return r;
  int ex = 0;
  const HighFloat f = frexp(x, &ex);
  r.m = ldexp(f, 400).convert_to<BigInt>();  // exact: 400 bits hold the 334-bit significand
  r.e = ex - 400;
  return r;
}

// 64+ quotient bits, the remainder folded into a sticky bit below the rounding position, and
// one hardware conversion.
double ratio_to_double(const Dy& n, const Dy& d) {
  if (n.m.is_zero()) return 0.0;
  const bool negative = (n.m.sign() < 0) != (d.m.sign() < 0);
  BigInt a = n.m.sign() < 0 ? BigInt(-n.m) : n.m;
  BigInt b = d.m.sign() < 0 ? BigInt(-d.m) : d.m;
  const long k = static_cast<long>(msb(b)) - static_cast<long>(msb(a)) + 65;
  if (k >= 0) {
    a <<= static_cast<unsigned>(k);
  } else {
    b <<= static_cast<unsigned>(-k);
  }
  BigInt q, r;
  divide_qr(a, b, q, r);  // q in [2^64, 2^66)
  const unsigned shift = static_cast<unsigned>(msb(q)) - 63;
  const bool sticky = !r.is_zero() || lsb(q) < shift;
  auto top = static_cast<std::uint64_t>(q >> shift);
  if (sticky) top |= 1;
  const double v = std::ldexp(static_cast<double>(top),
                              static_cast<int>(shift) - static_cast<int>(k) + n.e - d.e);
  return negative ? -v : v;
}

double to_double(const Dy& x) {
  Dy one;
  one.m = 1;
  return ratio_to_double(x, one);
}

}  // namespace raycross
