// Exact reference: against the double reference on every shipped scene, against an independent
// cpp_rational evaluation of docs/format.md §1, on hand-made cases where double rounding decides
// wrongly, its ties and margins, and the high-precision sin/cos.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <future>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

// GCC 12 reports a false -Wmaybe-uninitialized inside Boost's rational-from-double conversion.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/multiprecision/cpp_int.hpp>
#pragma GCC diagnostic pop
#include <gtest/gtest.h>

#include "common/bench.h"
#include "common/double_bits.h"
#include "reference/exact_reference.h"
#include "reference/reference.h"

namespace raycross {
namespace {

namespace mp = boost::multiprecision;

std::string scene_path(const std::string& name) {
  return std::string(RAYCROSS_SOURCE_DIR) + "/scenes/" + name;
}

class ShippedScene : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScene, SameObjectFaceAndTWithinUlpsOfTheDoubleReference) {
  const Scene scene = load_scene(scene_path(GetParam()));
  const SinCosRom rom{RomConfig{}};
  const std::vector<PoseSinCos> lookups = rom_lookups(scene, rom);
  const ReferenceModel reference(scene, lookups);
  const ExactReference exact(scene, lookups);
  int hits = 0;
  std::vector<double> ulps;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < scene.rays.size(); ++k) {
    const NearestHit d = reference.trace(scene.rays[k]);
    const ExactNearestHit e = exact.trace(scene.rays[k]);
    ASSERT_EQ(d.hit, e.hit) << "ray " << k;
    ASSERT_EQ(d.hits, e.hits) << "ray " << k;
    ASSERT_EQ(d.inside, e.inside) << "ray " << k;
    if (!e.hit) continue;
    ++hits;
    ASSERT_EQ(d.object, e.object) << "ray " << k;
    ASSERT_EQ(d.face, e.face) << "ray " << k;
    // |t_double - t_exact| in ulps of t, the exact value carried as t + t_lo.
    const double err = std::fabs((d.t - e.t) - e.t_lo);
    ulps.push_back(err / ulp(NumberFormat::fp64(), e.t));
    // The double model rounds ~40 times on the way to t; at grazing incidence (|div| small
    // against the terms summed into it) that error is amplified, so no ulp bound holds for
    // every ray, but no ray may be off by more than 1e-12 relative on these scenes.
    EXPECT_LE(err, 1e-12 * std::fabs(e.t)) << "ray " << k << " t " << d.t;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double pairs = static_cast<double>(scene.rays.size() * scene.objects.size());
  // Printed, not asserted: speed is for benchmarks, not for unit tests on a shared machine.
  ASSERT_GT(hits, 0);
  std::sort(ulps.begin(), ulps.end());
  EXPECT_LE(ulps[ulps.size() / 2], 2.0) << "median error in ulps";
  EXPECT_LE(ulps[ulps.size() * 9 / 10], 8.0) << "90th percentile in ulps";
  std::printf("%s: %d hits, t error median %.2f ulp, p90 %.2f, max %.2f; %.1f us per pair\n",
              GetParam().c_str(), hits, ulps[ulps.size() / 2], ulps[ulps.size() * 9 / 10],
              ulps.back(), 1e6 * seconds / pairs);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedScene,
                         ::testing::Values("cube.yaml", "faces4.yaml", "faces8.yaml",
                                           "faces12.yaml", "faces24.yaml", "faces36.yaml",
                                           "mixed50.yaml", "checks/axis_cube.yaml",
                                           "checks/nearest.yaml", "checks/rotated_box.yaml",
                                           "checks/ties.yaml"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '/' || c == '.') c = '_';
                           return n;
                         });

// docs/format.md §1 written out directly in cpp_rational: no shortcuts, no shared code.
struct RationalResult {
  bool cross = false, inside = false;
  int gin = -1;
  mp::cpp_rational t0;
};

RationalResult rational_cr(const Prototype& proto, const Object& obj, const PoseSinCos& p,
                           const Ray& ray) {
  using Q = mp::cpp_rational;
  const Q sp(p.psi.sin), cp(p.psi.cos), st(p.theta.sin), ct(p.theta.cos), sg(p.gamma.sin),
      cg(p.gamma.cos);
  const Q D[3][3] = {{ct * cp, ct * sp, -st},
                     {sg * st * cp - cg * sp, sg * st * sp + cg * cp, sg * ct},
                     {cg * st * cp + sg * sp, cg * st * sp - sg * cp, cg * ct}};
  const Q w[3] = {Q(ray.origin.x) - Q(obj.position.x), Q(ray.origin.y) - Q(obj.position.y),
                  Q(ray.origin.z) - Q(obj.position.z)};
  const Q V[3] = {Q(ray.direction.x), Q(ray.direction.y), Q(ray.direction.z)};
  Q o[3], v[3];
  for (int r = 0; r < 3; ++r) {
    o[r] = D[r][0] * w[0] + D[r][1] * w[1] + D[r][2] * w[2];
    v[r] = D[r][0] * V[0] + D[r][1] * V[1] + D[r][2] * V[2];
  }
  bool has_in = false, has_out = false, missed = false;
  Q t_in, t_out;
  int gin = -1;
  for (std::size_t f = 0; f < proto.faces.size(); ++f) {
    const Face& face = proto.faces[f];
    const Q n[3] = {Q(face.normal.x), Q(face.normal.y), Q(face.normal.z)};
    const Q d = -(n[0] * Q(face.p0.x) + n[1] * Q(face.p0.y) + n[2] * Q(face.p0.z));
    const Q dev = n[0] * o[0] + n[1] * o[1] + n[2] * o[2] + d;
    const Q div = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
    if (div == 0) {
      if (dev > 0) missed = true;
      continue;
    }
    const Q t = -dev / div;
    if (div < 0) {
      if (!has_in || t > t_in) t_in = t, gin = static_cast<int>(f), has_in = true;
    } else if (!has_out || t < t_out) {
      t_out = t, has_out = true;
    }
  }
  RationalResult r;
  if (missed) return r;
  if (!has_in || !has_out || t_in < t_out) {
    if (has_in && t_in >= 0) {
      r.cross = true, r.gin = gin, r.t0 = t_in;
    } else if (!has_out || t_out > 0) {
      r.inside = true;
    }
  }
  return r;
}

TEST(ExactReference, AgreesWithAPlainRationalEvaluation) {
  // Random poses and rays against a 12-face prototype; the two exact evaluations must agree
  // on everything, and t0 + t0_lo must be the exact t to ~106 bits.
  const Scene base = load_scene(scene_path("faces12.yaml"));
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> angle(-180, 180), pos(-3, 3), far(-12, 12);
  Scene s;
  s.prototypes = base.prototypes;
  for (int i = 0; i < 20; ++i) {
    Object o;
    o.position = {pos(rng), pos(rng), pos(rng)};
    o.angles_deg = {angle(rng), angle(rng), angle(rng)};
    s.objects.push_back(o);
  }
  for (int k = 0; k < 40; ++k) {
    Ray r;
    r.origin = {far(rng), far(rng), far(rng)};
    r.direction = glm::dvec3{pos(rng), pos(rng), pos(rng)} / 3.0 - r.origin;
    s.rays.push_back(r);
  }
  const std::vector<PoseSinCos> lookups = rom_lookups(s, SinCosRom{RomConfig{}});
  const ExactReference exact(s, lookups);
  int crossed = 0;
  for (const Ray& ray : s.rays) {
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const RationalResult want = rational_cr(s.prototypes[0], s.objects[i], lookups[i], ray);
      const ExactCrossing got = exact.object(i, ray);
      ASSERT_EQ(got.cross, want.cross);
      ASSERT_EQ(got.inside, want.inside);
      ASSERT_EQ(got.gin, want.gin);
      if (!want.cross) continue;
      ++crossed;
      const mp::cpp_rational rest = want.t0 - mp::cpp_rational(got.t0);
      EXPECT_LE(abs(rest - mp::cpp_rational(got.t0_lo)),
                mp::cpp_rational(ulp(NumberFormat::fp64(), got.t0_lo)));
      EXPECT_LE(std::fabs(got.t0_lo), ulp(NumberFormat::fp64(), got.t0) / 2);  // t0 is nearest
    }
  }
  EXPECT_GT(crossed, 20);
}

Face face(glm::dvec3 n, glm::dvec3 p0) {
  Face f;
  f.normal = n;
  f.p0 = p0;
  f.d = plane_offset(n, p0);
  return f;
}

// One object of `proto` at the origin, unrotated, and one ray.
Scene one_object(const Prototype& proto, glm::dvec3 origin, glm::dvec3 direction,
                 std::size_t copies = 1) {
  Scene s;
  s.prototypes.push_back(proto);
  for (std::size_t i = 0; i < copies; ++i) s.objects.push_back(Object{});
  s.rays.push_back(Ray{origin, direction});
  return s;
}

// With o = 0 and v = (3, 1, 0): face 0 enters at fl(1/3) (exact), the -x face at exactly 1/3,
// which the double division rounds to fl(1/3) as well.
Prototype rounding_tie(bool entering) {
  const double third = 1.0 / 3.0;
  Prototype p;
  p.name = "tie";
  p.faces.push_back(face({0, -1, 0}, {0, third, 0}));
  if (entering) {
    p.faces.push_back(face({-1, 0, 0}, {1, 0, 0}));
    p.faces.push_back(face({1, 0, 0}, {10, 0, 0}));
  } else {
    p.faces.push_back(face({1, 0, 0}, {1, 0, 0}));  // exits at exactly 1/3
  }
  p.faces.push_back(face({0, 1, 0}, {0, 10, 0}));
  return p;
}

std::vector<PoseSinCos> identity_poses(const Scene& s) {
  return std::vector<PoseSinCos>(s.objects.size(), PoseSinCos{{0, 1}, {0, 1}, {0, 1}});
}

TEST(ExactReference, EntryFaceWhereTheDoubleDivisionTies) {
  const Scene s = one_object(rounding_tie(true), {0, 0, 0}, {3, 1, 0});
  const std::vector<PoseSinCos> poses = identity_poses(s);
  const NearestHit d = ReferenceModel(s, poses).trace(s.rays[0]);
  const ExactNearestHit e = ExactReference(s, poses).trace(s.rays[0]);
  ASSERT_TRUE(d.hit && e.hit);
  EXPECT_EQ(d.face, 0);  // the double model sees a tie and keeps the first face
  EXPECT_EQ(e.face, 1);  // exactly, 1/3 > fl(1/3)
  EXPECT_FALSE(e.entry_tie);
  EXPECT_EQ(e.t, 1.0 / 3.0);
  EXPECT_GT(e.t_lo, 1.8e-17);  // 1/3 - fl(1/3) = 1/(3 2^54)
  EXPECT_LT(e.t_lo, 1.9e-17);
}

TEST(ExactReference, HitWhereTheDoubleIntervalCloses) {
  const Scene s = one_object(rounding_tie(false), {0, 0, 0}, {3, 1, 0});
  const std::vector<PoseSinCos> poses = identity_poses(s);
  EXPECT_FALSE(ReferenceModel(s, poses).trace(s.rays[0]).hit);  // t_in == t_out after rounding
  const ExactReference exact(s, poses);
  const ExactNearestHit e = exact.trace(s.rays[0]);
  EXPECT_TRUE(e.hit);
  EXPECT_LT(e.margin, 1e-16);  // the interval is 1.85e-17 wide
  EXPECT_GT(e.margin, 1e-17);
}

TEST(ExactReference, PlaneOffsetIsExactNotTheRoundedStoredOne) {
  // n = (-0.6, -0.8, 0) is not exactly unit, and d = -(n . p0) rounds in double: the exact
  // reference uses the exact product, so its t differs from fl-based t in the last bits only.
  Prototype p = tb::box_prototype("box", 1, 1, 1);
  p.faces[1] = face({-0.6, -0.8, 0}, {-0.7, -0.3, 0.1});
  const Scene s = one_object(p, {-5, -0.1, 0.2}, {1, 0.01, 0});
  const ExactNearestHit e = ExactReference(s, identity_poses(s)).trace(s.rays[0]);
  const NearestHit d = ReferenceModel(s, identity_poses(s)).trace(s.rays[0]);
  ASSERT_TRUE(e.hit && d.hit);
  EXPECT_EQ(e.face, 1);
  EXPECT_LE(std::fabs((d.t - e.t) - e.t_lo), 8 * ulp(NumberFormat::fp64(), e.t));
}

TEST(ExactReference, ExactTiesAndTheirRules) {
  const Prototype cube = tb::box_prototype("cube", 1, 1, 1);  // +x -x +y -y +z -z
  {
    const Scene s = one_object(cube, {-5, -5, -5}, {1, 1, 1});
    const ExactNearestHit e = ExactReference(s, identity_poses(s)).trace(s.rays[0]);
    EXPECT_TRUE(e.hit);
    EXPECT_EQ(e.face, 1);  // three-way vertex tie: -x is first in order
    EXPECT_TRUE(e.entry_tie);
    EXPECT_EQ(e.t, 4.0);
    EXPECT_EQ(e.t_lo, 0.0);
  }
  {
    const Scene s = one_object(cube, {-5, 0, 0}, {1, 0, 0}, 3);  // three identical objects
    const ExactNearestHit e = ExactReference(s, identity_poses(s)).trace(s.rays[0]);
    EXPECT_EQ(e.object, 0);
    EXPECT_TRUE(e.object_tie);
    EXPECT_EQ(e.hits, 3u);
  }
  {
    const Scene s = one_object(cube, {-3, -1, 0}, {1, 1, 0});  // grazing an edge
    const ExactNearestHit e = ExactReference(s, identity_poses(s)).trace(s.rays[0]);
    EXPECT_FALSE(e.hit);
    EXPECT_EQ(e.margin, 0.0);
  }
  {
    const Scene s = one_object(cube, {0, 0, 0}, {1, 0, 0});  // origin inside
    const ExactNearestHit e = ExactReference(s, identity_poses(s)).trace(s.rays[0]);
    EXPECT_FALSE(e.hit);
    EXPECT_EQ(e.inside, 1u);
  }
}

TEST(ExactReference, MarginsOfSimpleCases) {
  const Prototype cube = tb::box_prototype("cube", 1, 1, 1);
  auto margin = [&](glm::dvec3 o, glm::dvec3 v) {
    const Scene s = one_object(cube, o, v);
    return ExactReference(s, identity_poses(s)).object(0, s.rays[0]).margin;
  };
  // Hit at 4, exit at 6: min((6 - 4) / 6, 4 / 6, parallel faces |dev| / |d| = 1).
  EXPECT_DOUBLE_EQ(margin({-5, 0, 0}, {1, 0, 0}), 1.0 / 3.0);
  // Parallel to +y and outside it by 1: |dev| / (|n . o| + |d|) = 1 / 3.
  EXPECT_DOUBLE_EQ(margin({-5, 2, 0}, {1, 0, 0}), 1.0 / 3.0);
  // Behind: only t_in >= 0 fails, by |t_in| / max(|t_in|, |t_out|) = 1.
  EXPECT_DOUBLE_EQ(margin({5, 0, 0}, {1, 0, 0}), 1.0);
  // In a face plane: that face has margin 0.
  EXPECT_EQ(margin({-5, 1, 0}, {1, 0, 0}), 0.0);
}

TEST(ExactReference, HighPrecisionSinCos) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> angle(-1000, 1000);
  for (int i = 0; i < 2000; ++i) {
    const double a = angle(rng);
    const SinCos want = sincos_degrees_nearest(a), got = sincos_degrees(a);
    // The double evaluation rounds its argument r * (pi / 180): an absolute error of a few
    // 1e-17 per radian, not a relative one.
    EXPECT_LE(std::fabs(got.sin - want.sin), 2.5e-16) << a;
    EXPECT_LE(std::fabs(got.cos - want.cos), 2.5e-16) << a;
  }
  EXPECT_EQ(sincos_degrees_nearest(90).cos, 0.0);
  EXPECT_EQ(sincos_degrees_nearest(-270).sin, 1.0);
  EXPECT_EQ(sincos_degrees_nearest(180).cos, -1.0);
  EXPECT_EQ(sincos_degrees_nearest(30).sin, 0.5);  // within 1e-100 of 1/2: rounds to it
  // The total-error reference on a rotated scene sees the same hits as the given-values one.
  const Scene s = load_scene(scene_path("checks/rotated_box.yaml"));
  const ExactReference total(s);
  const ExactReference datapath(s, rom_lookups(s, SinCosRom{RomConfig{}}));
  for (const Ray& ray : s.rays) {
    const ExactNearestHit a = total.trace(ray), b = datapath.trace(ray);
    EXPECT_EQ(a.hit, b.hit);
    EXPECT_EQ(a.object, b.object);
    EXPECT_EQ(a.face, b.face);
    if (a.hit) {
      EXPECT_NEAR(a.t, b.t, 1e-12 * std::fabs(a.t));
    }
  }
}

TEST(ExactReference, SharedPrototypesGiveTheSameResults) {
  // The error report's arrangement: the prototypes made on another thread while both
  // references compute their objects, against references that make their own.
  const Scene s = load_scene(scene_path("mixed50.yaml"));
  ASSERT_GT(s.prototypes.size(), 1u);
  const std::vector<PoseSinCos> words = rom_lookups(s, SinCosRom{RomConfig{}});
  const ExactReference::SharedPrototypes shared =
      std::async(std::launch::async, [&] { return exact_prototypes(s); }).share();
  const ExactReference total(s, shared), datapath(s, words, shared);
  const ExactReference own_total(s), own_datapath(s, words);
  using tb::bits;
  for (const auto& [got_ref, want_ref] :
       {std::pair<const ExactReference*, const ExactReference*>{&total, &own_total},
        {&datapath, &own_datapath}})
    for (std::size_t r = 0; r < s.rays.size(); r += 7) {
      const ExactNearestHit got = got_ref->trace(s.rays[r]), want = want_ref->trace(s.rays[r]);
      SCOPED_TRACE("ray " + std::to_string(r));
      EXPECT_EQ(got.hit, want.hit);
      EXPECT_EQ(got.object, want.object);
      EXPECT_EQ(got.face, want.face);
      EXPECT_EQ(bits(got.t), bits(want.t));
      EXPECT_EQ(bits(got.t_lo), bits(want.t_lo));
      EXPECT_EQ(got.hits, want.hits);
      EXPECT_EQ(got.inside, want.inside);
      EXPECT_EQ(got.object_tie, want.object_tie);
      EXPECT_EQ(got.entry_tie, want.entry_tie);
      EXPECT_EQ(bits(got.margin), bits(want.margin));
      const ExactCrossing a = got_ref->object(r % s.objects.size(), s.rays[r]);
      const ExactCrossing b = want_ref->object_unfiltered(r % s.objects.size(), s.rays[r]);
      EXPECT_EQ(a.cross, b.cross);
      EXPECT_EQ(bits(a.t_in), bits(b.t_in));
      EXPECT_EQ(bits(a.margin), bits(b.margin));
    }
  // Prototypes of another scene are refused.
  const Scene other = load_scene(scene_path("cube.yaml"));
  ASSERT_NE(other.prototypes.size(), s.prototypes.size());
  const ExactReference::SharedPrototypes wrong =
      std::async(std::launch::deferred, [&] { return exact_prototypes(other); }).share();
  EXPECT_THROW(ExactReference(s, wrong), std::logic_error);
}

}  // namespace
}  // namespace raycross
