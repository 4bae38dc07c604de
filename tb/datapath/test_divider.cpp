// Divider models (exact, Newton-Raphson, digit recurrence): their quotients, error bounds and
// latencies; the exact product comparison; and CR by cross-multiplication against cr_test.
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "common/bench.h"
#include "datapath/divider_core.h"

namespace raycross {
namespace {

DividerConfig nr(int seed_bits, int iterations) {
  DividerConfig c;
  c.kind = DividerKind::newton_raphson;
  c.seed_bits = seed_bits;
  c.iterations = iterations;
  return c;
}

DividerConfig serial(int bits, int per_cycle = 1) {
  DividerConfig c;
  c.kind = DividerKind::digit_recurrence;
  c.quotient_bits = bits;
  c.bits_per_cycle = per_cycle;
  return c;
}

// Largest relative error of a divider over random operands.
double max_rel_error(const DividerConfig& c, const NumberFormat& f) {
  const Arith a(f);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> mant(1.0, 2.0);
  std::uniform_int_distribution<int> ex(-20, 20);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = a.in(std::ldexp(mant(rng), ex(rng))) * (i % 2 ? -1 : 1);
    const double y = a.in(std::ldexp(mant(rng), ex(rng))) * (i % 3 ? 1 : -1);
    const double q = divide(c, a, x, y);
    worst = std::max(worst, std::fabs(q - x / y) / std::fabs(x / y));
  }
  return worst;
}

TEST(Divider, ExactIsTheFormatsDivision) {
  const Arith a(NumberFormat::fp32());
  EXPECT_EQ(divide(DividerConfig{}, a, 1.0, 3.0), static_cast<double>(1.0f / 3.0f));
  EXPECT_EQ(divide(DividerConfig{}, Arith(), 1.0, 3.0), 1.0 / 3.0);
}

TEST(Divider, NewtonRaphsonErrorSquaresEachIteration) {
  const NumberFormat d = NumberFormat::fp64();
  const double k0 = max_rel_error(nr(8, 0), d), k1 = max_rel_error(nr(8, 1), d),
               k2 = max_rel_error(nr(8, 2), d), k3 = max_rel_error(nr(8, 3), d);
  // The seed's error is about 2^-(p+1); each step squares it, down to the fp64 floor.
  EXPECT_LT(k0, std::ldexp(1.0, -8));
  EXPECT_GT(k0, std::ldexp(1.0, -11));
  EXPECT_LT(k1, std::ldexp(1.0, -16));
  EXPECT_GT(k1, std::ldexp(1.0, -22));
  EXPECT_LT(k2, std::ldexp(1.0, -32));
  EXPECT_LT(k3, std::ldexp(8.0, -53));
  EXPECT_LT(max_rel_error(nr(4, 0), d), std::ldexp(1.0, -4));
  // In fp32 the floor is a few ulps of the format.
  EXPECT_LT(max_rel_error(nr(8, 2), NumberFormat::fp32()), std::ldexp(4.0, -24));
  // The seed table: 1/m at the middle of m's cell.
  EXPECT_EQ(nr_seed(8, 1.0), std::nearbyint(1024 / (1 + 0.5 / 256)) / 1024);
  EXPECT_NEAR(nr_seed(8, 1.999), 0.5, 0.002);
}

TEST(Divider, NewtonRaphsonKeepsSignsAndSpecialCases) {
  const Arith a(NumberFormat::fp32());
  EXPECT_LT(divide(nr(8, 1), a, 3.0, -7.0), 0.0);
  EXPECT_GT(divide(nr(8, 1), a, -3.0, -7.0), 0.0);
  EXPECT_EQ(divide(nr(8, 1), a, 1.0, 0.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(divide(nr(8, 1), a, 0.0, 5.0), 0.0);
  EXPECT_TRUE(std::isnan(divide(nr(8, 1), a, std::nan(""), 5.0)));
  // Powers of two: the seed cell of m = 1 and exact scaling. 8 / 2 = 4 within the seed error.
  EXPECT_NEAR(divide(nr(8, 2), Arith(), 8.0, 2.0), 4.0, 1e-9);
  // Fixed point: the iterations run in Q8.20 and the result is a word of the format.
  const NumberFormat q = NumberFormat::fixed(8, 20);
  const double r = divide(nr(8, 2), Arith(q), 1.0, 3.0);
  EXPECT_EQ(round_to(q, r), r);
  EXPECT_NEAR(r, 1.0 / 3.0, 4e-6);
}

TEST(Divider, DigitRecurrenceTruncatesToItsQuotientBits) {
  const Arith d;
  for (int bits : {8, 11, 16, 24}) {
    const double bound = std::ldexp(1.0, 1 - bits);
    EXPECT_LT(max_rel_error(serial(bits), NumberFormat::fp64()), bound) << bits;
    EXPECT_GT(max_rel_error(serial(bits), NumberFormat::fp64()), bound / 4) << bits;
  }
  // Truncation: never above the exact magnitude, exact when the quotient has few bits.
  EXPECT_EQ(divide(serial(8), d, 3.0, 2.0), 1.5);
  EXPECT_EQ(divide(serial(8), d, -1.0, 4.0), -0.25);
  EXPECT_EQ(divide(serial(4), d, 1.0, 3.0), 0.3125);    // 0.0101|0101... -> 0.0101 (4 bits)
  EXPECT_EQ(divide(serial(4), d, -1.0, 3.0), -0.3125);  // towards zero
  EXPECT_EQ(divide(serial(4), d, 2.0, 3.0), 0.625);     // 0.1010|10...
  EXPECT_EQ(divide(serial(53), d, 1.0, 3.0), 0x1.5555555555555p-2);  // truncated, not rounded
  EXPECT_EQ(divide(serial(53), d, 1.0, 5.0), 0x1.9999999999999p-3);  // nearest is ...a
  // 24 bits into fp32: the truncated quotient is already a float.
  const Arith s(NumberFormat::fp32());
  EXPECT_EQ(divide(serial(24), s, 2.0, 3.0), static_cast<double>(0x1.555554p-1f));
}

TEST(Divider, LatenciesFollowTheirParameters) {
  // NR: seed 1 + k (2 mul + add) + final mul.
  EXPECT_EQ(divider_latency(nr(8, 2), 3, 1, 12), 1u + 2u * 7u + 3u);
  EXPECT_EQ(divider_latency(nr(8, 0), 3, 1, 12), 4u);
  EXPECT_EQ(divider_latency(nr(12, 1), 4, 2, 12), 1u + 10u + 4u);
  // Digit recurrence: ceil(q / bits per cycle) + 1.
  EXPECT_EQ(divider_latency(serial(24), 3, 1, 12), 25u);
  EXPECT_EQ(divider_latency(serial(24, 2), 3, 1, 12), 13u);
  EXPECT_EQ(divider_latency(serial(11, 4), 3, 1, 12), 4u);
  EXPECT_EQ(divider_latency(DividerConfig{}, 3, 1, 12), 12u);
  EXPECT_THROW(validate(nr(0, 1)), std::invalid_argument);
  EXPECT_THROW(validate(serial(54)), std::invalid_argument);
  EXPECT_EQ(parse_divider_kind("newton_raphson"), DividerKind::newton_raphson);
  EXPECT_THROW(parse_divider_kind("srt4"), std::invalid_argument);
}

TEST(Divider, ProductDifferenceSignIsExact) {
  const double e = std::ldexp(1.0, -30);
  // (1 + e)(1 - e) = 1 - e^2: a double product rounds it to 1, the exact sign is -1.
  EXPECT_EQ((1 + e) * (1 - e), 1.0);
  EXPECT_EQ(product_difference_sign(1 + e, 1 - e, 1.0, 1.0), -1);
  EXPECT_EQ(product_difference_sign(1.0, 1.0, 1 + e, 1 - e), 1);
  EXPECT_EQ(product_difference_sign(3.0, 5.0, 15.0, 1.0), 0);
  EXPECT_EQ(product_difference_sign(-3.0, 5.0, 15.0, -1.0), 0);
  EXPECT_EQ(product_difference_sign(0.0, 5.0, -1e-300, 1e-300), 1);
  EXPECT_EQ(product_difference_sign(1e300, 1e300, 1e-300, 1e-300), 1);  // no overflow
  EXPECT_EQ(product_difference_sign(-1e300, 1e300, 1e-300, 1e-300), -1);
  EXPECT_EQ(product_difference_sign(2.0, 3.0, 1.5, 4.0), 0);  // exponents differ
  EXPECT_EQ(product_difference_sign(2.0, 3.0, 1.5, std::nextafter(4.0, 5.0)), -1);
  EXPECT_TRUE(fraction_greater(1.0, -3.0, -1.0, 2.0));                 // -1/3 > -1/2
  EXPECT_FALSE(fraction_greater(1.0, -3.0, -1.0, 3.0));                // -1/3 == -1/3
  EXPECT_TRUE(fraction_greater(1.0, 3.0, 0x1.5555555555555p-2, 1.0));  // 1/3 > fl(1/3)
}

void expect_same(const Crossing& a, const Crossing& b) {
  ASSERT_EQ(a.cross, b.cross);
  ASSERT_EQ(a.inside, b.inside);
  ASSERT_EQ(a.gin, b.gin);
  ASSERT_EQ(a.t0, b.t0);
  ASSERT_EQ(std::signbit(a.t0), std::signbit(b.t0));
}

TEST(CrossMultiply, SameAsCrTestInFp64OnRandomRays) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> pos(-6.0, 6.0), jitter(-1.5, 1.5);
  int hits = 0, inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const Prototype proto = tb::random_polyhedron(rng);
    const glm::dvec3 o{pos(rng), pos(rng), pos(rng)};
    const glm::dvec3 v = glm::dvec3{jitter(rng), jitter(rng), jitter(rng)} - o * 0.3;
    const LocalRay ray{o, v};
    const Crossing want = cr_test(proto, ray);
    expect_same(cr_test_cross_multiply(Fp64Arith{}, proto, ray), want);
    hits += want.cross;
    inside += want.inside;
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(inside, 50);
}

TEST(CrossMultiply, SameAsCrTestOnTheStiffCubeCases) {
  const Prototype cube = tb::box_prototype("cube", 1, 1, 1);
  const glm::dvec3 cases[][2] = {
      {{-5, 0, 0}, {1, 0, 0}},  {{-5, 2, 0}, {1, 0, 0}},    {{-5, 1, 0}, {1, 0, 0}},
      {{-5, 0, -1}, {1, 0, 0}}, {{-5, 1, 1}, {1, 0, 0}},    {{-5, -5, -5}, {1, 1, 1}},
      {{-3, -1, 0}, {1, 1, 0}}, {{-1, 0, 0}, {1, 0, 0}},    {{0, 0, 0}, {1, 0, 0}},
      {{5, 0, 0}, {1, 0, 0}},   {{-5, 0, 0}, {1, -0.0, 0}}, {{-5, 0.5, 0}, {1, 1e-30, 0}},
      {{-1e7, 0, 0}, {1, 0, 0}}};
  for (const auto& c : cases) {
    const LocalRay ray{c[0], c[1]};
    for (const NumberFormat& f : {NumberFormat::fp64(), NumberFormat::fp32(), NumberFormat::fp16(),
                                  NumberFormat::fixed(20, 16)}) {
      SCOPED_TRACE(f.name());
      const Arith a(f);
      expect_same(cr_test_cross_multiply(a, cube, ray), cr_test(a, cube, ray));
    }
  }
}

// Faces whose t are 1/3 exactly and fl(1/3) (< 1/3): the division rounds them into a tie.
Prototype tie_prototype(bool entering_tie) {
  auto face = [](glm::dvec3 n, glm::dvec3 p0) {
    Face f;
    f.normal = n;
    f.p0 = p0;
    f.d = plane_offset(n, p0);
    return f;
  };
  const double third = 1.0 / 3.0;
  Prototype p;
  p.name = "tie";
  // With o = 0 and v = (3, 1, 0): t = third through -y (exact), t = 1/3 through -x or +x.
  p.faces.push_back(face({0, -1, 0}, {0, third, 0}));
  if (entering_tie) {
    p.faces.push_back(face({-1, 0, 0}, {1, 0, 0}));  // dev = 1, div = -3
    p.faces.push_back(face({1, 0, 0}, {10, 0, 0}));
  } else {
    p.faces.push_back(face({1, 0, 0}, {1, 0, 0}));  // exit at 1/3
  }
  p.faces.push_back(face({0, 1, 0}, {0, 10, 0}));
  return p;
}

TEST(CrossMultiply, DiffersOnlyWhereTheDivisionRoundsToATie) {
  const LocalRay ray{{0, 0, 0}, {3, 1, 0}};
  // Entering faces: cr_test sees two equal t and keeps the first; the exact order picks -x.
  const Crossing div_entry = cr_test(tie_prototype(true), ray);
  const Crossing mul_entry = cr_test_cross_multiply(Fp64Arith{}, tie_prototype(true), ray);
  EXPECT_TRUE(div_entry.cross && mul_entry.cross);
  EXPECT_EQ(div_entry.gin, 0);
  EXPECT_EQ(mul_entry.gin, 1);
  EXPECT_EQ(mul_entry.t0, div_entry.t0);  // both round to fl(1/3)
  // t_in = fl(1/3) < t_out = 1/3 exactly: cr_test's rounded t_out ties and misses.
  EXPECT_FALSE(cr_test(tie_prototype(false), ray).cross);
  EXPECT_TRUE(cr_test_cross_multiply(Fp64Arith{}, tie_prototype(false), ray).cross);
}

TEST(CrossMultiply, DividesOnceThroughTheConfiguredDivider) {
  const Prototype cube = tb::box_prototype("cube", 1, 1, 1);
  const LocalRay ray{{-5, 0.2, 0.1}, {3, 0.1, 0.05}};
  const DividerArith rough(NumberFormat::fp32(), nr(8, 0));
  const Crossing exact = cr_test(Arith(NumberFormat::fp32()), cube, ray);
  const Crossing r = cr_test_cross_multiply(rough, cube, ray);
  ASSERT_TRUE(exact.cross && r.cross);
  EXPECT_EQ(r.gin, exact.gin);
  EXPECT_NE(r.t0, exact.t0);
  EXPECT_NEAR(r.t0, exact.t0, exact.t0 * std::ldexp(1.0, -8));
  // The same divider inside cr_test's face loop.
  const Crossing in_loop = cr_test(rough, cube, ray);
  EXPECT_EQ(in_loop.gin, exact.gin);
  EXPECT_EQ(in_loop.t0, r.t0);
}

}  // namespace
}  // namespace raycross
