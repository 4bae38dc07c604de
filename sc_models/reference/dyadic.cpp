#include "reference/dyadic.h"

#include <cmath>
#include <cstring>

namespace raycross {

// From the bits: the significand with its trailing zeros removed (so the integers stay short)
// and the exponent; the same odd significand as frexp would give, without the library calls.
Dy from_double(double x) {
  Dy r;
  if (x == 0.0) return r;
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  std::uint64_t m = bits & ((std::uint64_t{1} << 52) - 1);
  int e = -1074;
  if (biased != 0) {
    m |= std::uint64_t{1} << 52;
    e = biased - 1075;
  }
  const int tz = __builtin_ctzll(m);
  m >>= tz;
  const auto sm = static_cast<std::int64_t>(m);
  r.m = (bits >> 63) != 0 ? -sm : sm;
  r.e = e + tz;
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

namespace {

// 2^e for e within the normal exponents, exact.
double power_of_two(int e) {
  const std::uint64_t bits = static_cast<std::uint64_t>(e + 1023) << 52;
  double p;
  std::memcpy(&p, &bits, sizeof p);
  return p;
}

}  // namespace

// As ratio_to_double(x, 1) rounds, without the division: the top 64 bits with a sticky bit,
// rounded to 53 by the conversion and scaled by 2^e (exactly where the result is normal, by
// ldexp otherwise, as ratio_to_double does).
double to_double(const Dy& x, bool* exact) {
  if (x.m.is_zero()) {
    if (exact != nullptr) *exact = true;
    return 0.0;
  }
  const bool negative = x.m.sign() < 0;
  std::uint64_t top;
  unsigned shift = 0;
  bool sticky = false;
  static_assert(sizeof(*x.m.backend().limbs()) == sizeof(std::uint64_t), "64-bit limbs");
  if (x.m.backend().size() == 1) {  // the magnitude is one limb
    top = x.m.backend().limbs()[0];
  } else {
    const BigInt a = negative ? BigInt(-x.m) : x.m;
    const unsigned top_bit = static_cast<unsigned>(msb(a));
    shift = top_bit < 64 ? 0 : top_bit - 63;
    top = static_cast<std::uint64_t>(shift == 0 ? a : BigInt(a >> shift));
    sticky = shift > 0 && lsb(a) < shift;
    if (sticky) top |= 1;
  }
  const double rounded = static_cast<double>(top);
  const int e = x.e + static_cast<int>(shift);
  const int top_exponent = 63 - __builtin_clzll(top) + e;
  const bool normal = e >= -1022 && e <= 1023 && top_exponent >= -1022 && top_exponent <= 1022;
  const double v = normal ? rounded * power_of_two(e) : std::ldexp(rounded, e);
  if (exact != nullptr)
    *exact = !sticky && rounded < 0x1p64 && static_cast<std::uint64_t>(rounded) == top &&
             (normal || (std::isfinite(v) && std::ldexp(v, -e) == rounded));
  return negative ? -v : v;
}

}  // namespace raycross
