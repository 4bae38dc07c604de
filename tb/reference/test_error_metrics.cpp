// Error metrics: counts, rates, confidence bounds, t errors and margin bins on synthetic rays
// with known answers, and end to end on a shipped scene (fp64 agrees exactly, fp16 flips only
// near the decision boundary).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "reference/error_metrics.h"
#include "reference/reference.h"

namespace raycross {
namespace {

ExactNearestHit exact_hit(std::int64_t object, int face, double t, double margin = 0.5) {
  ExactNearestHit e;
  e.hit = true;
  e.object = object;
  e.face = face;
  e.t = t;
  e.hits = 1;
  e.margin = margin;
  return e;
}

ExactNearestHit exact_miss(double margin = 1.0) {
  ExactNearestHit e;
  e.margin = margin;
  return e;
}

NearestHit model_hit(std::int64_t object, int face, double t) {
  NearestHit h;
  h.hit = true;
  h.object = object;
  h.face = face;
  h.t = t;
  h.hits = 1;
  return h;
}

TEST(ErrorMetrics, UpperBoundsAreClopperPearson) {
  EXPECT_NEAR(upper_bound_95(0, 1000), 1 - std::pow(0.05, 1e-3), 1e-12);
  EXPECT_NEAR(upper_bound_95(0, 1000000) * 1e6, 2.9957, 1e-3);  // the rule of three
  EXPECT_NEAR(upper_bound_95(1, 10), 0.3942, 1e-3);             // tabulated one-sided bound
  EXPECT_NEAR(upper_bound_95(5, 100), 0.1024, 1e-3);
  EXPECT_EQ(upper_bound_95(0, 0), 1.0);
  EXPECT_EQ(upper_bound_95(7, 7), 1.0);
  EXPECT_LT(upper_bound_95(2, 100), upper_bound_95(3, 100));
}

TEST(ErrorMetrics, MarginBinsAreDecades) {
  EXPECT_EQ(ErrorMetrics::bin_of(0.0), 0);
  EXPECT_EQ(ErrorMetrics::bin_of(5e-17), 0);
  EXPECT_EQ(ErrorMetrics::bin_of(1e-16), 1);
  EXPECT_EQ(ErrorMetrics::bin_of(3e-8), 9);  // [1e-8, 1e-7)
  EXPECT_EQ(ErrorMetrics::bin_of(0.99), 16);
  EXPECT_EQ(ErrorMetrics::bin_of(1.0), 17);
  EXPECT_EQ(ErrorMetrics::bin_of(std::numeric_limits<double>::infinity()), 17);
}

TEST(ErrorMetrics, SyntheticRaysWithKnownAnswers) {
  ErrorMetrics m(NumberFormat::fp32());
  // 1000 rays: 980 agreeing misses at margin 1, 3 false hits at margin 3e-8, 2 false misses at
  // margin 2e-3, and 15 both-hit rays with known t, object and face outcomes.
  for (int i = 0; i < 980; ++i) m.add(NearestHit{}, exact_miss());
  for (int i = 0; i < 3; ++i) m.add(model_hit(0, 0, 1.0), exact_miss(3e-8));
  for (int i = 0; i < 2; ++i) m.add(NearestHit{}, exact_hit(0, 0, 1.0, 2e-3));
  const double two = 2.0, off = std::ldexp(1.0, -21);  // 2 ulps of fp32 at 2 (ulp 2^-22)
  for (int i = 0; i < 9; ++i) m.add(model_hit(1, 2, two), exact_hit(1, 2, two));  // exact t
  m.add(model_hit(1, 2, two + 4 * off), exact_hit(1, 2, two));                    // 8 ulps
  m.add(model_hit(1, 3, two), exact_hit(1, 2, two));                              // face
  ExactNearestHit tie = exact_hit(1, 2, two);
  tie.entry_tie = true;
  m.add(model_hit(1, 4, two), tie);  // a face differing at an exact tie: not an error
  m.add(model_hit(2, 0, two), exact_hit(1, 2, two));  // object
  ExactNearestHit otie = exact_hit(1, 2, two);
  otie.object_tie = true;
  m.add(model_hit(3, 0, two), otie);
  // t carried as t + t_lo: the model's 2 against an exact 2 + 2^-22 is 1 ulp.
  ExactNearestHit lo = exact_hit(1, 2, two);
  lo.t_lo = std::ldexp(1.0, -22);
  m.add(model_hit(1, 2, two), lo);

  EXPECT_EQ(m.rays(), 1000u);
  EXPECT_EQ(m.false_hits(), 3u);
  EXPECT_EQ(m.false_misses(), 2u);
  EXPECT_EQ(m.hit_disagree(), 5u);
  EXPECT_EQ(m.both_hit(), 15u);
  EXPECT_EQ(m.object_disagree(), 1u);
  EXPECT_EQ(m.object_tie_disagree(), 1u);
  EXPECT_EQ(m.same_object(), 13u);
  EXPECT_EQ(m.face_disagree(), 1u);
  EXPECT_EQ(m.face_tie_disagree(), 1u);
  EXPECT_EQ(m.t_compared(), 13u);
  EXPECT_EQ(m.t_ulps_max(), 8.0);
  EXPECT_EQ(m.t_ulps_median(), 0.0);
  EXPECT_DOUBLE_EQ(m.t_rel_max(), 4 * off / two);
  const double rms =
      std::sqrt((std::pow(4 * off / two, 2) + std::pow(std::ldexp(1.0, -23), 2)) / 13);
  EXPECT_DOUBLE_EQ(m.t_rel_rms(), rms);
  EXPECT_EQ(m.flip_band(), 2e-3);
  EXPECT_EQ(m.bin_flips(ErrorMetrics::bin_of(3e-8)), 3u);
  EXPECT_EQ(m.bin_flips(ErrorMetrics::bin_of(2e-3)), 2u);
  EXPECT_EQ(m.bin_rays(ErrorMetrics::bin_of(1.0)), 980u);
  EXPECT_EQ(m.bin_flips(ErrorMetrics::bin_of(1.0)), 0u);

  const nlohmann::json j = m.to_json();
  EXPECT_EQ(j["format"], "fp32");
  EXPECT_EQ(j["rays"], 1000);
  EXPECT_EQ(j["false_hits"]["count"], 3);
  EXPECT_DOUBLE_EQ(j["hit_disagree"]["rate"].get<double>(), 0.005);
  EXPECT_NEAR(j["hit_disagree"]["upper95"].get<double>(), 0.0105, 5e-4);
  EXPECT_EQ(j["face_disagree"]["of"], 13);
  EXPECT_EQ(j["t_ulps_max"], 8.0);
  ASSERT_EQ(j["margin_bins"].size(), 18u);
  EXPECT_EQ(j["margin_bins"][9]["flips"], 3);
  EXPECT_EQ(j["margin_bins"][9]["lo"], 1e-8);
  EXPECT_TRUE(j["margin_bins"][17]["hi"].is_null());
  EXPECT_DOUBLE_EQ(j["margin_bins"][9]["rate"].get<double>(), 1.0);
}

TEST(ErrorMetrics, NoDisagreementGivesTheRuleOfThreeBound) {
  ErrorMetrics m;
  for (int i = 0; i < 300; ++i) m.add(NearestHit{}, exact_miss());
  const nlohmann::json j = m.to_json();
  EXPECT_EQ(j["hit_disagree"]["count"], 0);
  EXPECT_NEAR(j["hit_disagree"]["upper95"].get<double>(), 3.0 / 300, 1e-4);
  EXPECT_EQ(j["flip_band"], 0.0);
  EXPECT_EQ(j["t_compared"], 0);
}

TEST(ErrorMetrics, MergeEqualsOneAccumulator) {
  ErrorMetrics all(NumberFormat::fp16()), a(NumberFormat::fp16()), b(NumberFormat::fp16());
  for (int i = 0; i < 50; ++i) {
    const NearestHit h = model_hit(0, i % 3, 1.0 + i * std::ldexp(1.0, -10));
    const ExactNearestHit e = i % 7 ? exact_hit(0, 0, 1.0) : exact_miss(1e-3);
    all.add(h, e);
    (i < 20 ? a : b).add(h, e);
  }
  a.merge(b);
  EXPECT_EQ(a.to_json(), all.to_json());
}

TEST(ErrorMetrics, EndToEndOnTheMixedScene) {
  const Scene s = load_scene(std::string(RAYCROSS_SOURCE_DIR) + "/scenes/mixed50.yaml");
  const std::vector<PoseSinCos> poses = rom_lookups(s, SinCosRom{RomConfig{}});
  const ExactReference exact(s, poses);
  ErrorMetrics fp64(NumberFormat::fp64()), fp16(NumberFormat::fp16()), bf16(NumberFormat::bf16());
  const Datapath a64 = uniform_datapath(NumberFormat::fp64()),
                 a16 = uniform_datapath(NumberFormat::fp16()),
                 ab16 = uniform_datapath(NumberFormat::bf16());
  for (std::size_t k = 0; k < s.rays.size(); k += 3) {
    const ExactNearestHit e = exact.trace(s.rays[k]);
    fp64.add(trace_in_datapath(a64, s, poses, s.rays[k]), e);
    fp16.add(trace_in_datapath(a16, s, poses, s.rays[k]), e);
    bf16.add(trace_in_datapath(ab16, s, poses, s.rays[k]), e);
  }
  for (std::size_t k = 0; k < s.rays.size(); k += 97) {  // fp64: the reference model
    const NearestHit want = ReferenceModel(s, poses).trace(s.rays[k]);
    const NearestHit got = trace_in_datapath(Stages<Fp64Arith>{}, s, poses, s.rays[k]);
    EXPECT_EQ(got.object, want.object);
    EXPECT_EQ(got.face, want.face);
    EXPECT_EQ(got.t, want.t);
    EXPECT_EQ(got.hits, want.hits);
  }
  EXPECT_EQ(fp64.hit_disagree(), 0u);
  EXPECT_EQ(fp64.object_disagree(), 0u);
  EXPECT_EQ(fp64.face_disagree(), 0u);
  EXPECT_LE(fp64.t_ulps_median(), 1.0);
  EXPECT_LT(fp64.t_rel_max(), 1e-13);
  // fp16 (u = 2^-11): t errors of a few ulps of fp16 typically, and hit flips only for rays
  // within a band of the decision boundary, never at margins near 1.
  EXPECT_GT(fp16.t_rel_max(), 1e-5);
  EXPECT_LT(fp16.t_rel_rms(), 0.05);
  EXPECT_LT(fp16.flip_band(), 0.5);
  EXPECT_EQ(fp16.bin_flips(ErrorMetrics::kMarginBins - 1), 0u);
  // bf16 (u = 2^-8) flips rays, more often the nearer they are to the boundary, and none with
  // a margin of 0.3 or more.
  EXPECT_GT(bf16.hit_disagree(), 0u);
  EXPECT_LT(bf16.flip_band(), 0.3);
  const int b3 = ErrorMetrics::bin_of(1e-3), b2 = ErrorMetrics::bin_of(1e-2);
  EXPECT_GT(static_cast<double>(bf16.bin_flips(b3)) / static_cast<double>(bf16.bin_rays(b3)),
            static_cast<double>(bf16.bin_flips(b2)) / static_cast<double>(bf16.bin_rays(b2)));
  EXPECT_GT(bf16.t_rel_max(), fp16.t_rel_max());
  std::printf("fp16 on mixed50: %s\n", fp16.to_json().dump().c_str());
  std::printf("bf16 on mixed50: %s\n", bf16.to_json().dump().c_str());
}

// The rotation stage alone: a nearest-node table keeps D a rotation (its error is an angle), a
// linear one keeps the angle and shortens (sin, cos) (D is not orthogonal), and a reduced
// matrix stage adds its own rounding to both.
TEST(RotationMetrics, SeparateTheRomFromTheMatrixStage) {
  const Scene s = load_scene(std::string(RAYCROSS_SOURCE_DIR) + "/scenes/mixed50.yaml");
  const auto measure = [&](const RomConfig& rc, const NumberFormat& f, std::uint64_t max) {
    return rotation_metrics(Arith(f), s, rom_lookups(s, SinCosRom(rc)), max);
  };
  const RotationMetrics ideal = measure(RomConfig{}, NumberFormat::fp64(), 1000);
  EXPECT_EQ(ideal.objects, 50u);
  EXPECT_EQ(ideal.sincos_error, 0.0);
  EXPECT_EQ(ideal.angle_error_rad, 0.0);
  EXPECT_EQ(ideal.matrix_error, 0.0);  // the same sin/cos, the same products
  EXPECT_LT(ideal.orthogonality, 1e-15);
  EXPECT_EQ(measure(RomConfig{}, NumberFormat::fp64(), 7).objects, 7u);

  RomConfig nearest;
  nearest.values = RomValues::table;
  nearest.entries = 1024;
  nearest.word_frac_bits = 30;
  const RotationMetrics n = measure(nearest, NumberFormat::fp64(), 1000);
  const double half_step = M_PI / 1024;
  EXPECT_GT(n.angle_error_rad, 0.2 * half_step);
  EXPECT_LE(n.angle_error_rad, half_step + 1e-8);
  EXPECT_LT(n.orthogonality, 1e-8);  // a rotation, up to the 30-bit words
  EXPECT_GT(n.matrix_error, 0.2 * half_step);

  RomConfig linear = nearest;
  linear.entries = 256;
  linear.linear = true;
  const RotationMetrics l = measure(linear, NumberFormat::fp64(), 1000);
  const double chord = std::pow(2 * M_PI / 256, 2) / 8;  // 7.5e-5
  EXPECT_LE(l.sincos_error, chord + 1e-8);
  // sin^2 + cos^2 = 1 - 2e with e <= chord between the nodes; D D^T's diagonal is the product of
  // the three angles' (sin^2 + cos^2): down to 1 - 6 chord.
  EXPECT_GT(l.orthogonality, 0.2 * chord);
  EXPECT_LE(l.orthogonality, 6 * chord + 1e-8);
  EXPECT_LT(l.angle_error_rad, 1e-6);  // the chord's point lies at nearly the right angle

  const RotationMetrics half = measure(RomConfig{}, NumberFormat::fp16(), 1000);
  EXPECT_GT(half.orthogonality, std::ldexp(1.0, -13));
  EXPECT_LT(half.orthogonality, std::ldexp(1.0, -7));
  EXPECT_EQ(half.sincos_error, 0.0);  // the ROM's words are exact; D is rounded after them
}

// ---- which rays the report compares ------------------------------------------------------------

ErrorConfig error_config(int rays, std::uint64_t max_pairs, bool all = false) {
  ErrorConfig e;
  e.rays = rays;
  e.max_pairs = max_pairs;
  e.all_rays = all;
  return e;
}

TEST(ErrorSample, EveryRayWithinThePairBudgetElseAnEvenSample) {
  const auto sample = [](const ErrorConfig& e, std::uint64_t rays, std::uint64_t objects) {
    const ErrorSample s = error_sample(e, rays, objects);
    return std::make_pair(s.rays, s.sampled);
  };
  using P = std::pair<std::uint64_t, bool>;
  // 3072 rays x 50 objects exceed 20000 pairs: 256 rays (12800 pairs), a sample.
  EXPECT_EQ(sample(error_config(256, 20000), 3072, 50), (P{256, true}));
  // Within the budget every ray is compared, more than error.rays asks for.
  EXPECT_EQ(sample(error_config(256, 20000), 400, 50), (P{400, false}));
  EXPECT_EQ(sample(error_config(256, 20000), 401, 50), (P{256, true}));
  EXPECT_EQ(sample(error_config(10, 20000), 3072, 1), (P{3072, false}));
  // Beyond it, fewer rays than error.rays when they would exceed it, none when one ray does.
  EXPECT_EQ(sample(error_config(256, 1000), 3072, 50), (P{20, true}));
  EXPECT_EQ(sample(error_config(256, 20000), 1, 5000000), (P{0, true}));
  // `all` ignores the budget; 0 turns the report off.
  EXPECT_EQ(sample(error_config(256, 1000, true), 3072, 50), (P{3072, false}));
  EXPECT_EQ(sample(error_config(0, 20000), 3, 1), (P{0, true}));
  EXPECT_EQ(sample(error_config(256, 20000), 0, 50), (P{0, false}));
}

// fp16 on mixed50 flips 7 of its 3072 rays; the default sample of 256 sees none of them, and
// says it is a sample.
TEST(ErrorReport, TheWholeSceneShowsTheFlipsASampleMisses) {
  const Scene s = load_scene(std::string(RAYCROSS_SOURCE_DIR) + "/scenes/mixed50.yaml");
  Config c;
  c.set_format(NumberFormat::fp16());
  const std::vector<PoseSinCos> poses = rom_lookups(s, SinCosRom{c.rom});
  const Datapath d = datapath(c);
  std::vector<NearestHit> model;
  for (const Ray& r : s.rays) model.push_back(trace_in_datapath(d, s, poses, r));

  const nlohmann::json sampled = error_report(c, s, RomLookups(poses), model);
  EXPECT_EQ(sampled["rays_sampled"], 256);
  EXPECT_EQ(sampled["of_rays"], 3072);
  EXPECT_EQ(sampled["sampled"], true);
  EXPECT_EQ(sampled["total"]["hit_disagree"]["count"], 0);

  c.error.all_rays = true;
  const nlohmann::json all = error_report(c, s, RomLookups(poses), model);
  EXPECT_EQ(all["rays_sampled"], 3072);
  EXPECT_EQ(all["sampled"], false);
  EXPECT_EQ(all["total"]["rays"], 3072);
  EXPECT_EQ(all["total"]["hit_disagree"]["count"], 7);
  EXPECT_EQ(all["datapath"]["hit_disagree"]["count"], 7);  // exact sin/cos: the ROM adds none
}

}  // namespace
}  // namespace raycross
