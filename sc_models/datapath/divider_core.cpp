#include "datapath/divider_core.h"

#include <stdexcept>

namespace raycross {

namespace {

// x = m 2^e with m a 53-bit integer (|m| in [2^52, 2^53)), for finite non-zero x.
void split(double x, std::int64_t& m, int& e) {
  int ex = 0;
  const double f = std::frexp(x, &ex);  // normalised even for subnormal x
  m = static_cast<std::int64_t>(std::ldexp(f, 53));
  e = ex - 53;
}

// 1/|y| by Newton-Raphson from the seed table, sign applied.
double nr_reciprocal(const DividerConfig& c, const Arith& a, double y) {
  int e = 0;
  const double f = std::frexp(std::fabs(y), &e);  // |y| = (2 f) 2^(e-1), 2 f in [1, 2)
  const double m = a.in(2.0 * f);
  double x = a.in(nr_seed(c.seed_bits, m));
  for (int k = 0; k < c.iterations; ++k) x = a.mul(x, a.sub(2.0, a.mul(m, x)));
  const double r = a.in(std::ldexp(x, 1 - e));  // exponent adjust (a shift in fixed point)
  return std::signbit(y) ? a.neg(r) : r;
}

// |x| / |y| truncated to `bits` significant bits, sign applied.
double digit_recurrence(int bits, double x, double y) {
  std::int64_t mx = 0, my = 0;
  int ex = 0, ey = 0;
  split(std::fabs(x), mx, ex);
  split(std::fabs(y), my, ey);
  // The quotient of the mantissas lies in (1/2, 2): its leading bit is 2^0 or 2^-1.
  const int shift = mx >= my ? bits - 1 : bits;
  const unsigned __int128 q =
      (static_cast<unsigned __int128>(mx) << shift) / static_cast<unsigned __int128>(my);
  const double mag =
      std::ldexp(static_cast<double>(static_cast<std::uint64_t>(q)), ex - ey - shift);
  return std::signbit(x) != std::signbit(y) ? -mag : mag;
}

}  // namespace

namespace {
void check_range(int value, std::pair<int, int> range, const char* name) {
  if (value < range.first || value > range.second)
    throw std::invalid_argument("divider: " + std::string(name) + " must be in " +
                                std::to_string(range.first) + ".." + std::to_string(range.second));
}
}  // namespace

void validate(const DividerConfig& c) {
  check_range(c.seed_bits, kDividerSeedBits, "seed_bits");
  check_range(c.iterations, kDividerIterations, "iterations");
  check_range(c.quotient_bits, kDividerQuotientBits, "quotient_bits");
  check_range(c.bits_per_cycle, kDividerBitsPerCycle, "bits_per_cycle");
}

DividerKind parse_divider_kind(const std::string& name) {
  for (DividerKind k :
       {DividerKind::exact, DividerKind::newton_raphson, DividerKind::digit_recurrence})
    if (name == to_string(k)) return k;
  throw std::invalid_argument("unknown divider '" + name +
                              "' (expected exact, newton_raphson or digit_recurrence)");
}

const char* to_string(DividerKind k) {
  switch (k) {
    case DividerKind::exact: return "exact";
    case DividerKind::newton_raphson: return "newton_raphson";
    case DividerKind::digit_recurrence: return "digit_recurrence";
  }
  return "?";
}

std::uint64_t divider_latency(const DividerConfig& c, std::uint64_t mul, std::uint64_t add,
                              std::uint64_t exact_div) {
  switch (c.kind) {
    case DividerKind::exact: return exact_div;
    case DividerKind::newton_raphson:
      return 1 + static_cast<std::uint64_t>(c.iterations) * (2 * mul + add) + mul;
    case DividerKind::digit_recurrence: {
      const auto q = static_cast<std::uint64_t>(c.quotient_bits);
      const auto b = static_cast<std::uint64_t>(c.bits_per_cycle);
      return (q + b - 1) / b + 1;
    }
  }
  return exact_div;
}

double nr_seed(int seed_bits, double m) {
  const double cells = std::ldexp(1.0, seed_bits);
  const double i = std::floor((m - 1.0) * cells);  // exact: m has few enough bits to scale
  const double mid = 1.0 + (i + 0.5) / cells;
  const double word = std::ldexp(1.0, seed_bits + 2);
  return std::nearbyint(word / mid) / word;
}

double divide(const DividerConfig& c, const Arith& a, double x, double y) {
  if (c.kind == DividerKind::exact || y == 0.0 || !std::isfinite(x) || !std::isfinite(y))
    return a.div(x, y);
  if (x == 0.0) return a.div(x, y);  // a signed zero, exactly
  if (c.kind == DividerKind::newton_raphson) return a.mul(x, nr_reciprocal(c, a, y));
  return a.in(digit_recurrence(c.quotient_bits, x, y));
}

DividerArith::DividerArith(const NumberFormat& format, const DividerConfig& divider)
    : Arith(format), m_divider(divider) {
  validate(divider);
}

int product_difference_sign(double a, double b, double c, double d) {
  std::int64_t ma = 0, mb = 0, mc = 0, md = 0;
  int ea = 0, eb = 0, ec = 0, ed = 0;
  const bool zero1 = a == 0.0 || b == 0.0, zero2 = c == 0.0 || d == 0.0;
  if (!zero1) split(a, ma, ea), split(b, mb, eb);
  if (!zero2) split(c, mc, ec), split(d, md, ed);
  // Products of two 53-bit integers: |p| in [2^104, 2^106), exact in 128 bits.
  const __int128 p1 = zero1 ? 0 : static_cast<__int128>(ma) * mb;
  const __int128 p2 = zero2 ? 0 : static_cast<__int128>(mc) * md;
  const int s1 = (p1 > 0) - (p1 < 0), s2 = (p2 > 0) - (p2 < 0);
  if (s1 != s2 || s1 == 0) return s1 != 0 ? s1 : -s2;
  // Same sign: compare magnitudes |p1| 2^e1 and |p2| 2^e2.
  const int e1 = ea + eb, e2 = ec + ed;
  int mag = 0;  // sign of |P1| - |P2|
  if (e1 > e2 + 1) {
    mag = 1;
  } else if (e2 > e1 + 1) {
    mag = -1;
  } else {
    __int128 u1 = p1 < 0 ? -p1 : p1, u2 = p2 < 0 ? -p2 : p2;
    if (e1 > e2) u1 <<= 1;  // 2^107 at most: still exact
    if (e2 > e1) u2 <<= 1;
    mag = (u1 > u2) - (u1 < u2);
  }
  return s1 * mag;
}

bool fraction_greater(double n1, double d1, double n2, double d2) {
  if (!std::isfinite(n1) || !std::isfinite(d1) || !std::isfinite(n2) || !std::isfinite(d2))
    return n1 / d1 > n2 / d2;
  int s = product_difference_sign(n1, d2, n2, d1);
  if (std::signbit(d1) != std::signbit(d2)) s = -s;
  return s > 0;
}

}  // namespace raycross
