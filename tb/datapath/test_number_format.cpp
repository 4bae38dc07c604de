// Number formats: rounding to fp32/fp16/bf16 against known values and against value tables
// decoded from the bit patterns, fixed-point quantisation and overflow modes through sc_fix, the
// arithmetic policy's per-operation rounding, and the format constants.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "common/bench.h"
#include "common/double_bits.h"
#include "datapath/cr_core.h"
#include "datapath/number_format.h"

namespace raycross {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using tb::bits;

// Every positive finite value of a 16-bit format, ascending, decoded from its bit pattern.
std::vector<double> fp16_values() {
  std::vector<double> v;
  for (int b = 0; b < 0x7C00; ++b) {
    const int e = (b >> 10) & 0x1F, m = b & 0x3FF;
    v.push_back(e == 0 ? std::ldexp(m, -24) : std::ldexp(1024 + m, e - 25));
  }
  return v;
}

std::vector<double> bf16_values() {
  std::vector<double> v;
  for (std::uint32_t b = 0; b < 0x7F80; ++b) {
    const std::uint32_t word = b << 16;
    float f = 0;
    std::memcpy(&f, &word, sizeof f);
    v.push_back(f);
  }
  return v;
}

// Nearest table value, ties to the even pattern (even index), beyond the last value the IEEE
// overflow threshold (max + half an ulp) decides between max and infinity.
double nearest_in(const std::vector<double>& table, double x, double overflow_at) {
  if (x >= overflow_at) return kInf;
  auto it = std::lower_bound(table.begin(), table.end(), x);
  if (it == table.end()) return table.back();
  if (*it == x || it == table.begin()) return *it;
  const auto hi = static_cast<std::size_t>(it - table.begin());
  const double below = table[hi - 1], above = table[hi];
  if (x - below < above - x) return below;
  if (above - x < x - below) return above;
  return hi % 2 == 0 ? above : below;
}

void check_against_table(const NumberFormat& f, const std::vector<double>& table) {
  const double overflow_at = max_finite(f) + ulp(f, max_finite(f)) / 2;
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, table.size() - 2);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const std::size_t k = pick(rng);
    const double lo = table[k], hi = table[k + 1];
    // Midpoints (exact in double) test ties; random points test the rest.
    const double x = i % 2 ? (lo + hi) / 2 : lo + (hi - lo) * frac(rng);
    ASSERT_EQ(round_to(f, x), nearest_in(table, x, overflow_at)) << f.name() << " x=" << x;
    ASSERT_EQ(round_to(f, -x), -nearest_in(table, x, overflow_at)) << f.name() << " x=" << -x;
  }
}

TEST(NumberFormat, Fp16KnownValues) {
  const NumberFormat h = NumberFormat::fp16();
  EXPECT_EQ(max_finite(h), 65504.0);
  EXPECT_EQ(round_to(h, 65504.0), 65504.0);
  EXPECT_EQ(round_to(h, 65519.99), 65504.0);
  EXPECT_EQ(round_to(h, 65520.0), kInf);  // the tie rounds to the even "65536", which overflows
  EXPECT_EQ(round_to(h, -65520.0), -kInf);
  EXPECT_EQ(min_subnormal(h), std::ldexp(1.0, -24));
  EXPECT_EQ(min_normal(h), std::ldexp(1.0, -14));
  EXPECT_EQ(round_to(h, std::ldexp(1.0, -24)), std::ldexp(1.0, -24));
  EXPECT_EQ(round_to(h, std::ldexp(1.0, -25)), 0.0);  // tie to even: 0
  EXPECT_EQ(round_to(h, std::ldexp(1.0, -25) * 1.0001), std::ldexp(1.0, -24));
  EXPECT_EQ(round_to(h, std::ldexp(3.0, -25)), std::ldexp(2.0, -24));  // 1.5 quanta: even
  EXPECT_TRUE(std::signbit(round_to(h, -std::ldexp(1.0, -26))));       // underflow keeps -0
  EXPECT_EQ(round_to(h, 1.0 + std::ldexp(1.0, -11)), 1.0);
  EXPECT_EQ(round_to(h, 1.0 + std::ldexp(3.0, -11)), 1.0 + std::ldexp(1.0, -9));
  EXPECT_EQ(round_to(h, 0.1), 0.0999755859375);
  EXPECT_TRUE(std::isnan(round_to(h, std::nan(""))));
  EXPECT_EQ(round_to(h, kInf), kInf);
}

TEST(NumberFormat, Bf16KnownValues) {
  const NumberFormat b = NumberFormat::bf16();
  EXPECT_EQ(round_to(b, 1.0 + std::ldexp(1.0, -8)), 1.0);  // tie to even
  EXPECT_EQ(round_to(b, 1.0 + std::ldexp(3.0, -8)), 1.0 + std::ldexp(1.0, -6));
  EXPECT_EQ(max_finite(b), std::ldexp(255.0, 120));
  EXPECT_EQ(round_to(b, std::ldexp(511.0, 119)), kInf);  // max + half an ulp ties to overflow
  EXPECT_EQ(min_subnormal(b), std::ldexp(1.0, -133));
  EXPECT_EQ(round_to(b, std::ldexp(1.0, -134)), 0.0);
}

TEST(NumberFormat, Fp32IsTheHardwareConversion) {
  const NumberFormat s = NumberFormat::fp32();
  EXPECT_EQ(round_to(s, 0.1), static_cast<double>(0.1f));
  EXPECT_EQ(min_subnormal(s), std::ldexp(1.0, -149));
  EXPECT_EQ(round_to(s, std::ldexp(1.0, -150)), 0.0);
  EXPECT_EQ(round_to(s, std::ldexp(3.0, -151)), std::ldexp(1.0, -149));
  EXPECT_EQ(max_finite(s), static_cast<double>(std::numeric_limits<float>::max()));
  EXPECT_EQ(round_to(s, 3.5e38), kInf);
}

TEST(NumberFormat, SixteenBitFormatsMatchTheirDecodedValueTables) {
  check_against_table(NumberFormat::fp16(), fp16_values());
  check_against_table(NumberFormat::bf16(), bf16_values());
}

TEST(NumberFormat, Fp64IsTheIdentityBitForBit) {
  const Arith a(NumberFormat::fp64());
  std::mt19937_64 rng(3);
  for (int i = 0; i < 10000; ++i) {
    std::uint64_t b1 = rng(), b2 = rng();
    double x = 0, y = 0;
    std::memcpy(&x, &b1, sizeof x);
    std::memcpy(&y, &b2, sizeof y);
    if (std::isnan(x) || std::isnan(y)) continue;
    ASSERT_EQ(bits(round_to(NumberFormat::fp64(), x)), bits(x));
    ASSERT_EQ(bits(a.add(x, y)), bits(x + y));
    ASSERT_EQ(bits(a.sub(x, y)), bits(x - y));
    ASSERT_EQ(bits(a.mul(x, y)), bits(x * y));
    ASSERT_EQ(bits(a.div(x, y)), bits(x / y));
    ASSERT_EQ(bits(a.neg(x)), bits(-x));
  }
  EXPECT_TRUE(std::signbit(a.in(-0.0)));
  EXPECT_TRUE(std::isnan(a.in(std::nan(""))));
}

TEST(NumberFormat, Fp32OperationsRoundOnceLikeFloat) {
  // Rounding the double result again to float is correct because 53 >= 2 * 24 + 2.
  const Arith a(NumberFormat::fp32());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> mant(-2.0, 2.0);
  std::uniform_int_distribution<int> ex(-60, 60);
  for (int i = 0; i < 50000; ++i) {
    const float x = static_cast<float>(std::ldexp(mant(rng), ex(rng)));
    const float y = static_cast<float>(std::ldexp(mant(rng), ex(rng)));
    ASSERT_EQ(a.add(x, y), static_cast<double>(x + y));
    ASSERT_EQ(a.sub(x, y), static_cast<double>(x - y));
    ASSERT_EQ(a.mul(x, y), static_cast<double>(x * y));
    if (y != 0) {
      ASSERT_EQ(a.div(x, y), static_cast<double>(x / y));
    }
  }
}

TEST(NumberFormat, Fp16QuotientsAreNearest) {
  // Independent of the implementation: r is the nearest fp16 value to a / b when no neighbour
  // has a smaller |a - r' b| (products of two 11-bit values and their differences are exact).
  const NumberFormat h = NumberFormat::fp16();
  const Arith a(h);
  const std::vector<double> table = fp16_values();
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::size_t> pick(8000, 22000);  // 2^-8 .. 2^6: no under/overflow
  for (int i = 0; i < 20000; ++i) {
    const double x = table[pick(rng)], y = table[pick(rng)];
    const double r = a.div(x, y);
    ASSERT_EQ(round_to(h, r), r);
    auto it = std::lower_bound(table.begin(), table.end(), r);
    ASSERT_TRUE(it != table.begin() && it + 1 != table.end());
    const double err = std::fabs(x - r * y);
    EXPECT_LE(err, std::fabs(x - *(it - 1) * y)) << x << " / " << y;
    EXPECT_LE(err, std::fabs(x - *(it + 1) * y)) << x << " / " << y;
  }
  EXPECT_EQ(a.mul(300.0, 300.0), kInf);  // 90000 overflows fp16
  EXPECT_EQ(a.add(65504.0, 15.0), 65504.0);
  EXPECT_EQ(a.add(65504.0, 16.0), kInf);  // 65520 ties to the even 65536
}

TEST(NumberFormat, FixedSaturateAndWrap) {
  const NumberFormat sat = NumberFormat::fixed(4, 4);  // [-8, 8 - 1/16]
  const NumberFormat wrap =
      NumberFormat::fixed(4, 4, FixedRounding::nearest_even, FixedOverflow::wrap);
  EXPECT_EQ(round_to(sat, 100.0), 7.9375);
  EXPECT_EQ(round_to(sat, -100.0), -8.0);
  EXPECT_EQ(round_to(wrap, 100.0), 4.0);  // 100 - 6 * 16
  EXPECT_EQ(round_to(wrap, 9.0), -7.0);   // 9 - 16
  EXPECT_EQ(round_to(wrap, -8.0), -8.0);
  EXPECT_EQ(max_finite(sat), 7.9375);
  EXPECT_EQ(Arith(sat).neg(-8.0), 7.9375);  // -min overflows
  EXPECT_EQ(Arith(wrap).neg(-8.0), -8.0);
  EXPECT_EQ(Arith(sat).mul(3.0, 3.0), 7.9375);
  EXPECT_EQ(Arith(wrap).mul(3.0, 3.0), -7.0);
  EXPECT_EQ(Arith(wrap).add(7.0, 2.0), -7.0);
  EXPECT_EQ(round_to(sat, kInf), 7.9375);
}

TEST(NumberFormat, FixedRoundingModes) {
  auto q = [](FixedRounding r, double x) { return round_to(NumberFormat::fixed(4, 4, r), x); };
  const double half = 1.0 / 32, lsb = 1.0 / 16;
  EXPECT_EQ(q(FixedRounding::nearest_even, half), 0.0);
  EXPECT_EQ(q(FixedRounding::nearest, half), lsb);
  EXPECT_EQ(q(FixedRounding::truncate, half), 0.0);
  EXPECT_EQ(q(FixedRounding::nearest_even, 3 * half), 2 * lsb);
  EXPECT_EQ(q(FixedRounding::nearest, 3 * half), 2 * lsb);
  EXPECT_EQ(q(FixedRounding::truncate, 3 * half), lsb);
  EXPECT_EQ(q(FixedRounding::nearest_even, -half), 0.0);
  EXPECT_EQ(q(FixedRounding::nearest, -half), 0.0);    // ties towards +infinity
  EXPECT_EQ(q(FixedRounding::truncate, -half), -lsb);  // two's complement: towards -inf
  EXPECT_EQ(q(FixedRounding::truncate_zero, -half), 0.0);
  EXPECT_EQ(q(FixedRounding::nearest_even, 0.3), 0.3125);  // 4.8 LSB
  EXPECT_EQ(unit_roundoff(NumberFormat::fixed(4, 4)), half);
  EXPECT_EQ(unit_roundoff(NumberFormat::fixed(4, 4, FixedRounding::truncate)), lsb);
}

// Rounds n / d (integers, d != 0) to an integer as the mode does, by integer arithmetic alone.
std::int64_t round_quotient(std::int64_t n, std::int64_t d, FixedRounding r) {
  if (d < 0) n = -n, d = -d;
  std::int64_t fl = n / d, rem = n % d;
  if (rem < 0) --fl, rem += d;  // floor and a remainder in [0, d)
  switch (r) {
    case FixedRounding::truncate: return fl;
    case FixedRounding::truncate_zero: return (n < 0 && rem != 0) ? fl + 1 : fl;
    case FixedRounding::nearest: return 2 * rem >= d ? fl + 1 : fl;
    case FixedRounding::nearest_even:
      if (2 * rem != d) return 2 * rem > d ? fl + 1 : fl;
      return fl % 2 == 0 ? fl : fl + 1;
  }
  return fl;
}

TEST(NumberFormat, FixedDivisionIsExactlyRounded) {
  std::mt19937_64 rng(9);
  for (FixedRounding mode : {FixedRounding::nearest_even, FixedRounding::nearest,
                             FixedRounding::truncate, FixedRounding::truncate_zero}) {
    const NumberFormat f = NumberFormat::fixed(12, 8, mode);  // words of 20 bits
    const Arith a(f);
    std::uniform_int_distribution<std::int64_t> word(-(1 << 19), (1 << 19) - 1);
    for (int i = 0; i < 20000; ++i) {
      const std::int64_t x = word(rng) >> (i % 12), y = word(rng) >> (i % 17);
      if (y == 0) continue;
      const std::int64_t q =
          std::clamp<std::int64_t>(round_quotient(x * 256, y, mode), -(1 << 19), (1 << 19) - 1);
      ASSERT_EQ(a.div(std::ldexp(x, -8), std::ldexp(y, -8)), std::ldexp(q, -8))
          << to_string(mode) << " " << x << "/" << y;
    }
  }
  const Arith q48(NumberFormat::fixed(4, 8));
  EXPECT_EQ(q48.div(1.0, 3.0), 85.0 / 256);
  EXPECT_EQ(Arith(NumberFormat::fixed(4, 8, FixedRounding::truncate)).div(-1.0, 3.0), -86.0 / 256);
  EXPECT_EQ(q48.div(1.0, 0.0), max_finite(NumberFormat::fixed(4, 8)));
  // Wrapping keeps the low bits of the exact quotient: 7 / (1/256) = 1792 = 112 * 16 + 0.
  EXPECT_EQ(Arith(NumberFormat::fixed(4, 8, FixedRounding::nearest_even, FixedOverflow::wrap))
                .div(7.0, 1.0 / 256),
            0.0);
}

TEST(NumberFormat, FixedProductsRoundTheExactProduct) {
  const Arith a(NumberFormat::fixed(8, 8));
  EXPECT_EQ(a.mul(1.5, 1.0 / 256), 2.0 / 256);  // 1.5 LSB: to even
  EXPECT_EQ(a.mul(2.5, 1.0 / 256), 2.0 / 256);  // 2.5 LSB: to even
  EXPECT_EQ(a.add(0.5, 1.0 / 256), 0.5 + 1.0 / 256);
  // A 40-bit word: the 80-bit product is not a double, sc_fxval keeps it exact.
  const Arith w(NumberFormat::fixed(20, 20));
  const double x = 1.0 + std::ldexp(1.0, -20), y = 1.0 - std::ldexp(1.0, -20);
  EXPECT_EQ(w.mul(x, y), 1.0);  // 1 - 2^-40 rounds to 1 at 2^-20
  EXPECT_EQ(w.mul(x, x), 1.0 + std::ldexp(2.0, -20));
}

TEST(NumberFormat, UlpsAndConstants) {
  EXPECT_EQ(ulps_between(NumberFormat::fp16(), 1.0 + std::ldexp(1.0, -10), 1.0), 1.0);
  EXPECT_EQ(ulps_between(NumberFormat::fp32(), 1.0 + std::ldexp(3.0, -23), 1.0), 3.0);
  EXPECT_EQ(ulp(NumberFormat::fp32(), 1.0), std::ldexp(1.0, -23));
  EXPECT_EQ(ulp(NumberFormat::fp16(), 0.0), std::ldexp(1.0, -24));
  EXPECT_EQ(ulp(NumberFormat::fp16(), 1e-7), std::ldexp(1.0, -24));  // subnormal spacing
  EXPECT_EQ(ulp(NumberFormat::fixed(8, 8), 100.0), 1.0 / 256);
  EXPECT_EQ(ulps_between(NumberFormat::fp64(), kInf, kInf), 0.0);
  EXPECT_EQ(ulps_between(NumberFormat::fp64(), 1.0, kInf), kInf);
  EXPECT_EQ(unit_roundoff(NumberFormat::fp64()), std::ldexp(1.0, -53));
  EXPECT_EQ(unit_roundoff(NumberFormat::bf16()), std::ldexp(1.0, -8));
  EXPECT_EQ(NumberFormat::fp16().precision(), 11);
  EXPECT_EQ(NumberFormat::fixed(20, 16).precision(), 36);
}

TEST(NumberFormat, ParseNamesAndRejectBadLayouts) {
  EXPECT_EQ(parse_number_format("fp16"), NumberFormat::fp16());
  EXPECT_EQ(parse_number_format("bf16").kind, FormatKind::bf16);
  EXPECT_EQ(parse_number_format("fixed").kind, FormatKind::fixed);
  EXPECT_THROW(parse_number_format("fp8"), std::invalid_argument);
  EXPECT_EQ(parse_fixed_rounding("truncate"), FixedRounding::truncate);
  EXPECT_EQ(parse_fixed_overflow("wrap"), FixedOverflow::wrap);
  EXPECT_THROW(parse_fixed_overflow("clip"), std::invalid_argument);
  EXPECT_THROW(NumberFormat::fixed(30, 30), std::invalid_argument);
  EXPECT_THROW(NumberFormat::fixed(0, 8), std::invalid_argument);
  EXPECT_EQ(NumberFormat::fixed(20, 16).name(), "fixed(20.16,nearest_even,saturate)");
  EXPECT_NE(NumberFormat::fixed(20, 16), NumberFormat::fixed(20, 17));
}

// The cores as they were written for plain double, kept here verbatim as the fixed point the
// generic cores must reproduce in fp64.
namespace plain {

RotationMatrix mtr2_matrix(const PoseSinCos& a) {
  const double sp = a.psi.sin, cp = a.psi.cos;
  const double st = a.theta.sin, ct = a.theta.cos;
  const double sg = a.gamma.sin, cg = a.gamma.cos;
  RotationMatrix d;
  d.row[0] = {ct * cp, ct * sp, -st};
  d.row[1] = {sg * st * cp - cg * sp, sg * st * sp + cg * cp, sg * ct};
  d.row[2] = {cg * st * cp + sg * sp, cg * st * sp - sg * cp, cg * ct};
  return d;
}

double p0bl(const glm::dvec3& a, const glm::dvec3& b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}

LocalRay to_transform(const RotationMatrix& d, const glm::dvec3& origin,
                      const glm::dvec3& direction, const glm::dvec3& position) {
  const glm::dvec3 w = origin - position;
  return {{p0bl(d.row[0], w), p0bl(d.row[1], w), p0bl(d.row[2], w)},
          {p0bl(d.row[0], direction), p0bl(d.row[1], direction), p0bl(d.row[2], direction)}};
}

Crossing cr_test(const Prototype& proto, const LocalRay& ray) {
  double t_in = -std::numeric_limits<double>::infinity();
  double t_out = std::numeric_limits<double>::infinity();
  int gin = -1;
  bool missed = false;
  const int faces = static_cast<int>(proto.faces.size());
  for (int f = 0; f < faces && !missed; ++f) {
    const Face& face = proto.faces[static_cast<std::size_t>(f)];
    const double dev = p0bl(face.normal, ray.origin) + face.d;
    const double div = p0bl(face.normal, ray.direction);
    if (std::isnan(dev) || std::isnan(div)) {
      missed = true;
    } else if (div == 0.0) {
      if (dev > 0.0) missed = true;
    } else {
      const double t = -dev / div;
      if (std::isnan(t)) {
        missed = true;
      } else if (div < 0.0) {
        if (t > t_in) {
          t_in = t;
          gin = f;
        }
      } else if (t < t_out) {
        t_out = t;
      }
    }
  }
  Crossing r;
  if (missed) return r;
  if (t_in < t_out) {
    if (t_in >= 0.0) {
      r.cross = true;
      r.gin = gin;
      r.t0 = t_in;
    } else if (t_out > 0.0) {
      r.inside = true;
    }
  }
  return r;
}

}  // namespace plain

void expect_same_bits(const glm::dvec3& a, const glm::dvec3& b) {
  ASSERT_EQ(bits(a.x), bits(b.x));
  ASSERT_EQ(bits(a.y), bits(b.y));
  ASSERT_EQ(bits(a.z), bits(b.z));
}

TEST(GenericCores, Fp64IsBitIdenticalToThePlainDoubleCores) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> angle(-720.0, 720.0), pos(-20.0, 20.0), dir(-1.0, 1.0);
  const Arith runtime_fp64(NumberFormat::fp64());
  int crossed = 0;
  for (int i = 0; i < 20000; ++i) {
    const PoseSinCos pose{sincos_degrees(angle(rng)), sincos_degrees(angle(rng)),
                          sincos_degrees(angle(rng))};
    const RotationMatrix want = plain::mtr2_matrix(pose);
    const RotationMatrix got = mtr2_matrix(pose);
    const RotationMatrix got_rt = mtr2_matrix(runtime_fp64, pose);
    for (int r = 0; r < 3; ++r) {
      expect_same_bits(got.row[r], want.row[r]);
      expect_same_bits(got_rt.row[r], want.row[r]);
    }
    const glm::dvec3 o{pos(rng), pos(rng), pos(rng)}, p{pos(rng) / 4, pos(rng) / 4, pos(rng) / 4};
    // Aim near the object so that a good share of the rays hit.
    const glm::dvec3 v = (p - o) + glm::dvec3{dir(rng), dir(rng), dir(rng)} * 2.0;
    const LocalRay lw = plain::to_transform(want, o, v, p);
    const LocalRay l = to_transform(got, o, v, p);
    const LocalRay l_rt = to_transform(runtime_fp64, got_rt, o, v, p);
    expect_same_bits(l.origin, lw.origin);
    expect_same_bits(l.direction, lw.direction);
    expect_same_bits(l_rt.origin, lw.origin);
    expect_same_bits(l_rt.direction, lw.direction);
    const Prototype proto = tb::random_polyhedron(rng);
    const Crossing cw = plain::cr_test(proto, lw);
    for (const Crossing& c : {cr_test(proto, l), cr_test(runtime_fp64, proto, l_rt),
                              cr_test(Arith(NumberFormat::fp64()), proto, lw)}) {
      ASSERT_EQ(c.cross, cw.cross);
      ASSERT_EQ(c.inside, cw.inside);
      ASSERT_EQ(c.gin, cw.gin);
      ASSERT_EQ(bits(c.t0), bits(cw.t0));
    }
    crossed += cw.cross;
  }
  EXPECT_GT(crossed, 2000);  // the comparison covered hits, not only misses
}

const Prototype kCube = tb::box_prototype("cube", 1, 1, 1);  // +x -x +y -y +z -z

Crossing local_test(const NumberFormat& f, glm::dvec3 o, glm::dvec3 v,
                    const Prototype& proto = kCube) {
  const Arith a(f);
  const RotationMatrix d =
      mtr2_matrix(a, {sincos_degrees(0), sincos_degrees(0), sincos_degrees(0)});
  return cr_test(a, proto, to_transform(a, d, o, v, {0, 0, 0}));
}

TEST(GenericCores, ReducedFormatsKeepExactCasesExact) {
  for (const NumberFormat& f : {NumberFormat::fp32(), NumberFormat::fp16(), NumberFormat::bf16(),
                                NumberFormat::fixed(20, 16)}) {
    const Crossing r = local_test(f, {-5, 0, 0}, {1, 0, 0});
    EXPECT_TRUE(r.cross) << f.name();
    EXPECT_EQ(r.gin, 1) << f.name();
    EXPECT_EQ(r.t0, 4.0) << f.name();
    EXPECT_FALSE(local_test(f, {-3, -1, 0}, {1, 1, 0}).cross) << f.name();  // grazing an edge
  }
}

TEST(GenericCores, OverflowInAReducedFormatIsAMissNeverAHit) {
  // o = (-1e7, 0, 0) overflows fp16 to -inf; 0 * inf in the transform is NaN: a miss.
  EXPECT_FALSE(local_test(NumberFormat::fp16(), {-1e7, 0, 0}, {1, 0, 0}).cross);
  EXPECT_FALSE(local_test(NumberFormat::fp16(), {-1e7, 0, 0}, {1, 0, 0}).inside);
  EXPECT_TRUE(local_test(NumberFormat::fp32(), {-1e7, 0, 0}, {1, 0, 0}).cross);
  // Saturating fixed point has no NaN: the origin clamps to -2^19, n . o = 2^19 clamps to the
  // largest word, and t comes out wrong but as a hit.
  const Crossing q = local_test(NumberFormat::fixed(20, 16), {-1e7, 0, 0}, {1, 0, 0});
  EXPECT_TRUE(q.cross);
  EXPECT_EQ(q.t0, 524287.0 - std::ldexp(1.0, -16));
}

TEST(GenericCores, Fp32MissesAThinSlabFarAway) {
  // Slab 2e-6 thick seen from 1000 units: fp32 rounds both planes' t to 1000 (t_in == t_out).
  const Prototype slab = tb::box_prototype("slab", 1e-6, 1, 1);
  EXPECT_TRUE(local_test(NumberFormat::fp64(), {-1e3, 0.3, 0.2}, {1, 0, 0}, slab).cross);
  EXPECT_FALSE(local_test(NumberFormat::fp32(), {-1e3, 0.3, 0.2}, {1, 0, 0}, slab).cross);
  EXPECT_TRUE(local_test(NumberFormat::fp32(), {-10, 0.3, 0.2}, {1, 0, 0}, slab).cross);
}

}  // namespace
}  // namespace raycross
