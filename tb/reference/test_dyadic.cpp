// The exact reference's dyadic numbers (reference/dyadic.h): from_double and to_double, which
// read and build the doubles' bits directly, against the library-call and division forms they
// replace, bit for bit, over significands of 1 to 400 bits and exponents from the subnormals to
// beyond the largest double.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "common/double_bits.h"
#include "reference/dyadic.h"

namespace raycross {
namespace {

using tb::bits;

// from_double as frexp and ldexp give it: the odd significand and its exponent.
Dy from_double_by_frexp(double x) {
  Dy r;
  if (x == 0.0) return r;
  int ex = 0;
  std::int64_t m = static_cast<std::int64_t>(std::ldexp(std::frexp(x, &ex), 53));
  const int tz = __builtin_ctzll(static_cast<unsigned long long>(m < 0 ? -m : m));
  m /= static_cast<std::int64_t>(1) << tz;
  r.m = m;
  r.e = ex - 53 + tz;
  return r;
}

// to_double as the division by one rounds it, and exactness as a round trip tells it.
double to_double_by_division(const Dy& x) {
  Dy one;
  one.m = 1;
  return ratio_to_double(x, one);
}

bool exactly_a_double(const Dy& x, double r) {
  return std::isfinite(r) && sign(sub(from_double(r), x)) == 0;
}

std::vector<double> sample_doubles() {
  std::vector<double> xs = {0.0,
                            -0.0,
                            1.0,
                            -1.0,
                            0.1,
                            std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(),
                            std::numeric_limits<double>::min(),
                            std::numeric_limits<double>::denorm_min(),
                            -std::numeric_limits<double>::denorm_min(),
                            3 * std::numeric_limits<double>::denorm_min(),
                            0x1.fffffffffffffp-1023,
                            0x1p-1022 - 0x1p-1074};
  std::mt19937_64 rng(11);
  for (int k = 0; k < 20000; ++k) {
    double x;
    const std::uint64_t b = rng();
    std::memcpy(&x, &b, sizeof x);
    if (std::isfinite(x)) xs.push_back(x);
  }
  return xs;
}

TEST(Dyadic, FromDoubleIsTheFrexpDecomposition) {
  for (double x : sample_doubles()) {
    const Dy got = from_double(x), want = from_double_by_frexp(x);
    ASSERT_EQ(got.m, want.m) << x;
    if (x != 0.0) {
      ASSERT_EQ(got.e, want.e) << x;
    }
    ASSERT_EQ(bits(to_double(got)), bits(x == 0.0 ? 0.0 : x)) << x;  // and back
  }
}

TEST(Dyadic, ToDoubleRoundsAsTheDivisionDoes) {
  std::mt19937_64 rng(12);
  std::uniform_int_distribution<int> bits_of(1, 400), exponent(-1500, 1100), limbs(1, 7);
  std::size_t exact = 0, inexact = 0;
  auto check = [&](const Dy& x) {
    bool is_exact = false;
    const double got = to_double(x, &is_exact);
    const double want = to_double_by_division(x);
    ASSERT_EQ(bits(got), bits(want)) << x.m << " 2^" << x.e;
    ASSERT_EQ(to_double(x), got);
    ASSERT_EQ(is_exact, exactly_a_double(x, want)) << x.m << " 2^" << x.e;
    ++(is_exact ? exact : inexact);
  };
  for (int k = 0; k < 30000; ++k) {
    BigInt m = 0;
    for (int l = limbs(rng); l > 0; --l) m = (m << 64) + BigInt(rng());
    const int keep = bits_of(rng);
    if (msb(m) + 1 > static_cast<unsigned>(keep)) m >>= msb(m) + 1 - keep;
    if (m == 0) m = 1;
    if (k % 3 == 0) m <<= (k % 70);  // trailing zeros: exact values of many bits
    Dy x;
    x.m = rng() % 2 ? m : BigInt(-m);
    // Exponents placing the value anywhere from below the subnormals to beyond the largest double.
    x.e = exponent(rng) - static_cast<int>(msb(m));
    check(x);
  }
  // Rounding boundaries: halfway cases (ties to even), one above and below, near the largest
  // double and in the subnormals.
  for (int e : {-1130, -1100, -1075, -1074, -1060, -1023, -1022, 0, 900, 971, 972})
    for (int lead : {54, 55, 64, 65, 120})
      for (int delta : {-1, 0, 1}) {
        Dy x;
        x.m = (BigInt(1) << lead) + (BigInt(1) << (lead - 54)) + delta;  // just about a tie
        x.e = e;
        check(x);
        x.m = (BigInt(1) << lead) - 1 + delta;  // all ones: rounds up a binade
        check(x);
      }
  EXPECT_GT(exact, 1000u);
  EXPECT_GT(inexact, 1000u);
}

}  // namespace
}  // namespace raycross
