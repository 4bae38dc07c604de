#include "datapath/number_format.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <sysc/datatypes/fx/fx.h>

namespace raycross {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct BinaryLayout {
  int p;     // significand bits, hidden bit included
  int emin;  // exponent of the smallest normal binade
  int emax;  // exponent of the largest binade
};

BinaryLayout layout(FormatKind k) {
  switch (k) {
    case FormatKind::fp64: return {53, -1022, 1023};
    case FormatKind::fp32: return {24, -126, 127};
    case FormatKind::fp16: return {11, -14, 15};
    case FormatKind::bf16: return {8, -126, 127};
    case FormatKind::fixed: break;
  }
  throw std::logic_error("layout of a fixed format");
}

double binary_max(const BinaryLayout& l) {
  return std::ldexp(2.0 - std::ldexp(1.0, 1 - l.p), l.emax);
}

// Rounds a double to p bits with exponent range [emin, emax], ties to even. The quantum of x's
// binade (never below the subnormal quantum 2^(emin-p+1)) is a power of two, so scaling by it is
// exact and nearbyint (ties to even in the default rounding mode) does the one rounding.
double round_binary(double x, const BinaryLayout& l) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  int e = 0;
  std::frexp(x, &e);  // |x| in [2^(e-1), 2^e)
  const int quantum = std::max(e - 1, l.emin) - (l.p - 1);
  const double y = std::ldexp(std::nearbyint(std::ldexp(x, -quantum)), quantum);
  // Rounding up past the largest finite value overflows to infinity, as IEEE's nearest does.
  if (std::fabs(y) > binary_max(l)) return std::copysign(kInf, x);
  return y;  // nearbyint keeps the sign of a result that rounds to zero
}

sc_dt::sc_q_mode q_mode(FixedRounding r) {
  switch (r) {
    case FixedRounding::nearest_even: return sc_dt::SC_RND_CONV;
    case FixedRounding::nearest: return sc_dt::SC_RND;
    case FixedRounding::truncate: return sc_dt::SC_TRN;
    case FixedRounding::truncate_zero: return sc_dt::SC_TRN_ZERO;
  }
  return sc_dt::SC_RND_CONV;
}

sc_dt::sc_o_mode o_mode(FixedOverflow o) {
  return o == FixedOverflow::wrap ? sc_dt::SC_WRAP : sc_dt::SC_SAT;
}

// The one quantisation and overflow of an exact value into a fixed word.
double to_fixed(const NumberFormat& f, const sc_dt::sc_fxval& exact) {
  const sc_dt::sc_fxtype_params params(f.int_bits + f.frac_bits, f.int_bits, q_mode(f.rounding),
                                       o_mode(f.overflow));
  sc_dt::sc_fix word(params);
  word = exact;
  return word.to_double();
}

double fixed_max(const NumberFormat& f) {
  return std::ldexp(1.0, f.int_bits - 1) - std::ldexp(1.0, -f.frac_bits);
}

// A double outside the value set (NaN, infinity) mapped to what a fixed word holds.
double fixed_non_finite(const NumberFormat& f, double x) {
  if (std::isnan(x)) return 0.0;
  if (f.overflow == FixedOverflow::wrap) return 0.0;  // 2^k mod 2^int_bits for huge k
  return x > 0 ? fixed_max(f) : -std::ldexp(1.0, f.int_bits - 1);
}

double fixed_min(const NumberFormat& f) { return -std::ldexp(1.0, f.int_bits - 1); }

// x is a word of the format: a multiple of 2^-frac_bits within its range.
bool is_fixed_word(const NumberFormat& f, double x) {
  if (!(x >= fixed_min(f) && x <= fixed_max(f))) return false;
  const double scaled = std::ldexp(x, f.frac_bits);
  return scaled == std::trunc(scaled);
}

double round_fixed(const NumberFormat& f, double x) {
  if (!std::isfinite(x)) return fixed_non_finite(f, x);
  // A word already (a value crossing between stages of one format): sc_fix would return it.
  // (A word has no -0.)
  if (is_fixed_word(f, x)) return x == 0.0 ? 0.0 : x;
  return to_fixed(f, sc_dt::sc_fxval(x));
}

// a + b or a - b of two words is exact in double (both are multiples of 2^-frac_bits below
// 2^52 in magnitude); within the range it is the word itself, and sc_fix is only needed to
// overflow it.
bool fixed_exact_sum(const NumberFormat& f, double a, double b, double s, double& out) {
  if (!is_fixed_word(f, a) || !is_fixed_word(f, b) || !(s >= fixed_min(f) && s <= fixed_max(f)))
    return false;
  out = s == 0.0 ? 0.0 : s;  // a word has no -0
  return true;
}

// The word as an integer count of 2^-frac_bits, when x is one (|word| < 2^53).
bool fixed_integer(const NumberFormat& f, double x, std::int64_t& out) {
  const double scaled = std::ldexp(x, f.frac_bits);
  if (!(std::fabs(scaled) < 0x1p53) || scaled != std::trunc(scaled)) return false;
  out = static_cast<std::int64_t>(scaled);
  return true;
}

// a / b exactly rounded into the fixed format: with A = a 2^F and B = b 2^F integers, the
// quotient in units of 2^-(F+1) is Q = floor(A 2^(F+1) / B) (one guard bit) and s = 1 when the
// remainder is not zero (sticky). (2Q + s) 2^-(F+2) rounds exactly as a / b does in every mode:
// it has the same floor, the same guard bit, and lies strictly above the tie when a / b does.
double fixed_divide(const NumberFormat& f, double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b)) return round_fixed(f, a / b);
  if (b == 0.0) return a == 0.0 ? 0.0 : fixed_non_finite(f, a > 0 ? kInf : -kInf);
  std::int64_t ia = 0, ib = 0;
  if (!fixed_integer(f, a, ia) || !fixed_integer(f, b, ib)) {
    // Operands that are not words of the format (direct calls only): round the double quotient.
    return round_fixed(f, a / b);
  }
  const __int128 n = static_cast<__int128>(ia) * (static_cast<__int128>(1) << (f.frac_bits + 1));
  __int128 q = n / ib;
  const __int128 rem = n - q * ib;
  if (rem != 0 && ((rem < 0) != (ib < 0))) --q;  // floor, not truncation towards zero
  const int sticky = rem != 0 ? 1 : 0;
  const int wl = f.int_bits + f.frac_bits;
  const __int128 span = static_cast<__int128>(1) << (wl + 1);  // 2^I in units of 2^-(F+1)
  if (f.overflow == FixedOverflow::saturate) {
    // Anything beyond 2^(I+1) saturates the same way; clamping keeps the number in 64 bits.
    q = std::clamp<__int128>(q, -2 * span, 2 * span);
  } else {
    // Wrapping is modulo 2^I, and rounding commutes with subtracting multiples of 2^I.
    q %= span;
    if (q < 0) q += span;
  }
  const sc_dt::sc_fxval scaled(static_cast<sc_dt::int64>(2 * q + sticky));
  return to_fixed(f, scaled >> (f.frac_bits + 2));
}

}  // namespace

NumberFormat NumberFormat::fixed(int int_bits, int frac_bits, FixedRounding rounding,
                                 FixedOverflow overflow) {
  NumberFormat f;
  f.kind = FormatKind::fixed;
  f.int_bits = int_bits;
  f.frac_bits = frac_bits;
  f.rounding = rounding;
  f.overflow = overflow;
  validate(f);
  return f;
}

int NumberFormat::precision() const {
  return kind == FormatKind::fixed ? int_bits + frac_bits : layout(kind).p;
}

int NumberFormat::min_exponent() const { return layout(kind).emin; }
int NumberFormat::max_exponent() const { return layout(kind).emax; }

std::string NumberFormat::name() const {
  switch (kind) {
    case FormatKind::fp64: return "fp64";
    case FormatKind::fp32: return "fp32";
    case FormatKind::fp16: return "fp16";
    case FormatKind::bf16: return "bf16";
    case FormatKind::fixed: break;
  }
  return "fixed(" + std::to_string(int_bits) + "." + std::to_string(frac_bits) + "," +
         to_string(rounding) + "," + to_string(overflow) + ")";
}

bool operator==(const NumberFormat& a, const NumberFormat& b) {
  if (a.kind != b.kind) return false;
  if (a.kind != FormatKind::fixed) return true;  // the fixed fields mean nothing for floats
  return a.int_bits == b.int_bits && a.frac_bits == b.frac_bits && a.rounding == b.rounding &&
         a.overflow == b.overflow;
}

void validate(const NumberFormat& f) {
  if (f.kind != FormatKind::fixed) return;
  if (f.int_bits < 1) throw std::invalid_argument("fixed format: int_bits must be at least 1");
  if (f.frac_bits < 0) throw std::invalid_argument("fixed format: frac_bits must not be negative");
  if (f.int_bits + f.frac_bits > 53)
    throw std::invalid_argument("fixed format: int_bits + frac_bits must be at most 53");
}

const char* to_string(FormatKind k) {
  switch (k) {
    case FormatKind::fp64: return "fp64";
    case FormatKind::fp32: return "fp32";
    case FormatKind::fp16: return "fp16";
    case FormatKind::bf16: return "bf16";
    case FormatKind::fixed: return "fixed";
  }
  return "fixed";
}

NumberFormat parse_number_format(const std::string& name) {
  if (name == "fp64") return NumberFormat::fp64();
  if (name == "fp32") return NumberFormat::fp32();
  if (name == "fp16") return NumberFormat::fp16();
  if (name == "bf16") return NumberFormat::bf16();
  if (name == "fixed") {
    NumberFormat f;
    f.kind = FormatKind::fixed;
    return f;
  }
  throw std::invalid_argument("unknown number format '" + name +
                              "' (expected fp64, fp32, fp16, bf16 or fixed)");
}

FixedRounding parse_fixed_rounding(const std::string& name) {
  for (FixedRounding r : {FixedRounding::nearest_even, FixedRounding::nearest,
                          FixedRounding::truncate, FixedRounding::truncate_zero})
    if (name == to_string(r)) return r;
  throw std::invalid_argument("unknown fixed rounding '" + name +
                              "' (expected nearest_even, nearest, truncate or truncate_zero)");
}

FixedOverflow parse_fixed_overflow(const std::string& name) {
  if (name == "saturate") return FixedOverflow::saturate;
  if (name == "wrap") return FixedOverflow::wrap;
  throw std::invalid_argument("unknown fixed overflow '" + name + "' (expected saturate or wrap)");
}

const char* to_string(FixedRounding r) {
  switch (r) {
    case FixedRounding::nearest_even: return "nearest_even";
    case FixedRounding::nearest: return "nearest";
    case FixedRounding::truncate: return "truncate";
    case FixedRounding::truncate_zero: return "truncate_zero";
  }
  return "?";
}

const char* to_string(FixedOverflow o) { return o == FixedOverflow::wrap ? "wrap" : "saturate"; }

double round_to(const NumberFormat& f, double x) {
  switch (f.kind) {
    case FormatKind::fp64: return x;
    // The hardware conversion rounds to nearest even with float's range and subnormals.
    case FormatKind::fp32: return static_cast<double>(static_cast<float>(x));
    case FormatKind::fp16:
    case FormatKind::bf16: return round_binary(x, layout(f.kind));
    case FormatKind::fixed: return round_fixed(f, x);
  }
  return x;
}

double unit_roundoff(const NumberFormat& f) {
  if (f.is_float()) return std::ldexp(1.0, -layout(f.kind).p);
  const bool nearest =
      f.rounding == FixedRounding::nearest_even || f.rounding == FixedRounding::nearest;
  return std::ldexp(1.0, -f.frac_bits - (nearest ? 1 : 0));
}

double max_finite(const NumberFormat& f) {
  return f.is_float() ? binary_max(layout(f.kind)) : fixed_max(f);
}

double min_normal(const NumberFormat& f) {
  return f.is_float() ? std::ldexp(1.0, layout(f.kind).emin) : std::ldexp(1.0, -f.frac_bits);
}

double min_subnormal(const NumberFormat& f) {
  if (!f.is_float()) return std::ldexp(1.0, -f.frac_bits);
  const BinaryLayout l = layout(f.kind);
  return std::ldexp(1.0, l.emin - l.p + 1);
}

double ulp(const NumberFormat& f, double x) {
  if (!f.is_float()) return std::ldexp(1.0, -f.frac_bits);
  const BinaryLayout l = layout(f.kind);
  if (std::isnan(x)) return x;
  int e = l.emax + 1;  // infinity: the spacing of the last binade
  if (std::isfinite(x) && x != 0.0) std::frexp(x, &e);
  if (x == 0.0) e = l.emin;
  return std::ldexp(1.0, std::max(e - 1, l.emin) - l.p + 1);
}

double ulps_between(const NumberFormat& f, double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<double>::quiet_NaN();
  if (a == b) return 0.0;
  if (std::isinf(a) || std::isinf(b)) return kInf;
  return std::fabs(a - b) / ulp(f, b);
}

Arith::Arith(const NumberFormat& format)
    : m_format(format), m_fp64(format.kind == FormatKind::fp64) {
  validate(format);
}

double Arith::add_slow(double a, double b) const {
  if (m_format.is_float()) return round_to(m_format, a + b);
  if (!std::isfinite(a) || !std::isfinite(b)) return round_fixed(m_format, a + b);
  double s = 0.0;
  if (fixed_exact_sum(m_format, a, b, a + b, s)) return s;
  return to_fixed(m_format, sc_dt::sc_fxval(a) + sc_dt::sc_fxval(b));
}

double Arith::sub_slow(double a, double b) const {
  if (m_format.is_float()) return round_to(m_format, a - b);
  if (!std::isfinite(a) || !std::isfinite(b)) return round_fixed(m_format, a - b);
  double s = 0.0;
  if (fixed_exact_sum(m_format, a, b, a - b, s)) return s;
  return to_fixed(m_format, sc_dt::sc_fxval(a) - sc_dt::sc_fxval(b));
}

double Arith::mul_slow(double a, double b) const {
  if (m_format.is_float()) return round_to(m_format, a * b);
  if (!std::isfinite(a) || !std::isfinite(b)) return round_fixed(m_format, a * b);
  return to_fixed(m_format, sc_dt::sc_fxval(a) * sc_dt::sc_fxval(b));
}

double Arith::div_slow(double a, double b) const {
  if (m_format.is_float()) return round_to(m_format, a / b);
  return fixed_divide(m_format, a, b);
}

double Arith::neg_slow(double a) const {
  if (m_format.is_float()) return -a;
  return round_fixed(m_format, -a);
}

}  // namespace raycross
