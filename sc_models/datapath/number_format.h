// Datapath number formats (kernel-free): the value set a configurable datapath holds and the
// rounding applied after every operation. IEEE binary formats (fp64, fp32, fp16, bf16) round to
// nearest even with the format's exponent range (overflow to infinity, gradual underflow down to
// the format's minimum subnormal); `fixed` is a two's-complement word of int_bits + frac_bits
// bits, quantised and overflowed by SystemC's own sc_fix.
//
// Every value of every format is held in a double (a fixed word has at most 53 bits), so the
// cores keep their double-typed interfaces and a format is an arithmetic policy:
// Fp64Arith is plain double (the shipped datapath, no overhead), Arith is any format chosen at
// run time, with an inline fp64 fast path.
#pragma once

#include <cmath>
#include <string>

namespace raycross {

enum class FormatKind { fp64, fp32, fp16, bf16, fixed };

// Quantisation of a fixed word (SystemC's q_mode).
enum class FixedRounding {
  nearest_even,  // SC_RND_CONV: to nearest, ties to even
  nearest,       // SC_RND: to nearest, ties towards +infinity
  truncate,      // SC_TRN: drop the low bits of the two's-complement word (towards -infinity)
  truncate_zero  // SC_TRN_ZERO: towards zero
};

// Overflow of a fixed word (SystemC's o_mode).
enum class FixedOverflow {
  saturate,  // SC_SAT: clamp to the largest or smallest word
  wrap       // SC_WRAP: keep the low int_bits + frac_bits bits (two's complement)
};

struct NumberFormat {
  FormatKind kind = FormatKind::fp64;
  // fixed only. int_bits counts the sign bit (SystemC's iwl): the range is
  // [-2^(int_bits-1), 2^(int_bits-1) - 2^-frac_bits] in steps of 2^-frac_bits.
  int int_bits = 20;
  int frac_bits = 24;
  FixedRounding rounding = FixedRounding::nearest_even;
  FixedOverflow overflow = FixedOverflow::saturate;

  static NumberFormat fp64() { return {}; }
  static NumberFormat fp32() { return of(FormatKind::fp32); }
  static NumberFormat fp16() { return of(FormatKind::fp16); }
  static NumberFormat bf16() { return of(FormatKind::bf16); }
  static NumberFormat fixed(int int_bits, int frac_bits,
                            FixedRounding rounding = FixedRounding::nearest_even,
                            FixedOverflow overflow = FixedOverflow::saturate);

  bool is_float() const { return kind != FormatKind::fixed; }
  // Significand bits p including the hidden bit (53, 24, 11, 8); for fixed the word length.
  int precision() const;
  // Exponent of the smallest and largest normal binade (floats only): -1022/1023, -126/127,
  // -14/15, -126/127.
  int min_exponent() const;
  int max_exponent() const;
  // "fp32", or "fixed(20.24,nearest_even,saturate)".
  std::string name() const;

  friend bool operator==(const NumberFormat& a, const NumberFormat& b);
  friend bool operator!=(const NumberFormat& a, const NumberFormat& b) { return !(a == b); }

 private:
  static NumberFormat of(FormatKind k) {
    NumberFormat f;
    f.kind = k;
    return f;
  }
};

// Throws std::invalid_argument for a fixed format with int_bits < 1, frac_bits < 0 or a word
// longer than 53 bits (its values would no longer all be doubles).
void validate(const NumberFormat& format);

// "fp64", "fp32", "fp16", "bf16" or "fixed" (the default fixed layout, Q20.24, nearest even,
// saturating; the layout keys are set separately). Throws std::invalid_argument otherwise.
NumberFormat parse_number_format(const std::string& name);
// "nearest_even", "nearest", "truncate", "truncate_zero" / "saturate", "wrap".
FixedRounding parse_fixed_rounding(const std::string& name);
FixedOverflow parse_fixed_overflow(const std::string& name);
// "fp64", "fp32", "fp16", "bf16" or "fixed": the kind alone, as arith.format spells it.
const char* to_string(FormatKind k);
const char* to_string(FixedRounding r);
const char* to_string(FixedOverflow o);

// The format value nearest x under the format's rounding: exact for fp64 (identity, NaN and -0
// kept); NaN stays NaN in the float formats. A fixed word has no NaN or infinity: +-inf
// saturates (or wraps to 0) and NaN gives 0 -- neither can arise in the cores, which test
// div == 0 before dividing.
double round_to(const NumberFormat& format, double x);

// Unit roundoff: 2^-p for the floats (relative); for fixed the absolute worst-case rounding
// error, 2^-(frac_bits+1) for the nearest modes and 2^-frac_bits for truncation.
double unit_roundoff(const NumberFormat& format);
// Largest finite value: (2 - 2^(1-p)) 2^emax (fp16 65504); fixed 2^(int_bits-1) - 2^-frac_bits.
double max_finite(const NumberFormat& format);
// Smallest positive normal 2^emin and subnormal 2^(emin-p+1) (fp16: 2^-14, 2^-24); both are
// 2^-frac_bits for fixed.
double min_normal(const NumberFormat& format);
double min_subnormal(const NumberFormat& format);
// Spacing of the format's values at |x| (the ulp of the binade |x| lies in, never below the
// subnormal spacing); 2^-frac_bits for fixed.
double ulp(const NumberFormat& format, double x);
// |a - b| in ulps of the format at the reference value b: ulp(format, b) units. For two values
// of one binade of the format this is the number of format values between them; b need not be
// a format value (an exact t). NaN if either is NaN, +inf if exactly one is infinite.
double ulps_between(const NumberFormat& format, double a, double b);

// The identity datapath: plain double, every call inlined away. The shipped cores instantiate
// their templates with it, so their results are bit for bit those of plain double code.
struct Fp64Arith {
  double in(double x) const { return x; }  // a stored input (scene value, ROM word) entering
  double add(double a, double b) const { return a + b; }
  double sub(double a, double b) const { return a - b; }
  double mul(double a, double b) const { return a * b; }
  double div(double a, double b) const { return a / b; }
  double neg(double a) const { return -a; }
  bool identity() const { return true; }
};

// A datapath in any NumberFormat: each operation is computed exactly (or correctly rounded to
// double) and then rounded to the format once.
//
// Why one rounding from double is enough for the floats: for + - * / the double result is the
// exact result rounded to 53 bits, and rounding that again to p bits gives the correctly
// rounded p-bit result whenever 53 >= 2p + 2 (Figueroa, "When is double rounding innocuous?",
// 1995): p = 24, 11, 8 all qualify. The double result never overflows or underflows for
// operands of these formats (|a op b| stays within 2^-300..2^300), and products of two p-bit
// significands are even exact in double. fp64 itself is the identity.
//
// For fixed, add/sub/mul are computed exactly in sc_fxval (arbitrary precision) and division
// exactly in integers (quotient plus a sticky bit); the exact result is then quantised and
// overflowed once by an sc_fix with the format's parameters, as a hardware unit with a wide
// internal result would. x / 0 saturates to the largest word with the sign of x (0 / 0 gives 0);
// the cores never divide by zero.
class Arith {
 public:
  explicit Arith(const NumberFormat& format = NumberFormat{});

  const NumberFormat& format() const { return m_format; }
  bool identity() const { return m_fp64; }

  double in(double x) const { return m_fp64 ? x : round_to(m_format, x); }
  double add(double a, double b) const { return m_fp64 ? a + b : add_slow(a, b); }
  double sub(double a, double b) const { return m_fp64 ? a - b : sub_slow(a, b); }
  double mul(double a, double b) const { return m_fp64 ? a * b : mul_slow(a, b); }
  double div(double a, double b) const { return m_fp64 ? a / b : div_slow(a, b); }
  // Exact in the floats; in fixed -min overflows (saturates or wraps back to min).
  double neg(double a) const { return m_fp64 ? -a : neg_slow(a); }

 private:
  double add_slow(double a, double b) const;
  double sub_slow(double a, double b) const;
  double mul_slow(double a, double b) const;
  double div_slow(double a, double b) const;
  double neg_slow(double a) const;

  NumberFormat m_format;
  bool m_fp64;
};

}  // namespace raycross
