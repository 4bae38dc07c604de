// Per-stage number formats (arith.stages): each stage rounds what enters it, a reduced stage
// shows its own error law, the SystemC model matches its golden model in a mixed datapath, and
// operators, area and energy are counted per stage at each stage's format.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "architecture/resources.h"
#include "common/bench.h"
#include "common/cli_util.h"
#include "input/configured_datapath.h"
#include "reference/error_metrics.h"
#include "reference/exact_reference.h"
#include "reference/reference.h"

namespace raycross {
namespace {

using nlohmann::json;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

glm::dvec3 rounded(const NumberFormat& f, const glm::dvec3& v) {
  return {round_to(f, v.x), round_to(f, v.y), round_to(f, v.z)};
}

// ---- cores -----------------------------------------------------------------------------------

TEST(StageCores, EachStageRoundsWhatEntersIt) {
  const Arith fp16(NumberFormat::fp16()), fp64(NumberFormat::fp64());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int crossed = 0;
  for (int k = 0; k < 300; ++k) {
    const Prototype proto = tb::random_polyhedron(rng);
    const LocalRay ray{{3 * u(rng), 3 * u(rng), -6 + u(rng)}, {0.3 * u(rng), 0.3 * u(rng), 1.0}};
    // CR rounds the local ray into its format on entry.
    const LocalRay pre{rounded(NumberFormat::fp16(), ray.origin),
                       rounded(NumberFormat::fp16(), ray.direction)};
    const Crossing a = cr_test(fp16, fp16, proto, ray), b = cr_test(fp16, fp16, proto, pre);
    EXPECT_EQ(a.cross, b.cross);
    EXPECT_TRUE(same_bits(a.t0, b.t0));
    // A divider stage in fp16 after fp64 sums: every t it gives is an fp16 value, within three
    // roundings (-dev, div and the quotient) of the fp64 datapath's t.
    const Crossing mixed = cr_test(fp64, fp16, proto, ray), wide = cr_test(fp64, fp64, proto, ray);
    if (mixed.cross && wide.cross) {
      ++crossed;
      EXPECT_EQ(round_to(NumberFormat::fp16(), mixed.t0), mixed.t0);
      EXPECT_LE(std::fabs(mixed.t0 - wide.t0), 3.01 * std::ldexp(1.0, -11) * std::fabs(wide.t0));
    }
  }
  EXPECT_GT(crossed, 30);
  // TO rounds MTR2's matrix into its format on entry.
  RotationMatrix d;
  d.row[0] = {0.1, 0.2, 0.3};
  d.row[1] = {-0.7, 0.6, 0.1};
  d.row[2] = {0.3, -0.2, 0.9};
  const RotationMatrix held = matrix_in(fp16, d);
  const glm::dvec3 o{1.3, -2.1, 0.4}, v{0.2, 0.1, 1.0}, p{0.5, 0.5, 0.5};
  const LocalRay a = to_transform(fp16, d, o, v, p), b = to_transform(fp16, held, o, v, p);
  for (int c = 0; c < 3; ++c) {
    EXPECT_TRUE(same_bits(a.origin[c], b.origin[c]));
    EXPECT_TRUE(same_bits(a.direction[c], b.direction[c]));
    EXPECT_EQ(round_to(NumberFormat::fp16(), held.row[0][c]), held.row[0][c]);
  }
  EXPECT_NE(held.row[0].x, d.row[0].x);  // 0.1 is not an fp16 value
}

// ---- one reduced stage at a time on the mixed scene ---------------------------------------------

struct StageError {
  double t_rel_max = 0.0;
  bool all_t_in_fp16 = true;
  std::uint64_t compared = 0;
};

StageError error_with(const Datapath& d) {
  const Scene s = load_scene(tb::source_path("scenes/mixed50.yaml"));
  const std::vector<PoseSinCos> poses = rom_lookups(s, SinCosRom{RomConfig{}});
  const ExactReference exact(s, poses);
  ErrorMetrics m(d.divider.format());
  StageError out;
  for (std::size_t k = 0; k < s.rays.size(); k += 7) {
    const NearestHit got = trace_in_datapath(d, s, poses, s.rays[k]);
    m.add(got, exact.trace(s.rays[k]));
    if (got.hit && round_to(NumberFormat::fp16(), got.t) != got.t) out.all_t_in_fp16 = false;
  }
  out.t_rel_max = m.t_rel_max();
  out.compared = m.t_compared();
  return out;
}

Datapath one_stage(Stage reduced, const NumberFormat& f) {
  Datapath d = uniform_datapath(NumberFormat::fp64());
  stage_of(d, reduced) = DividerArith(f, DividerConfig{});
  return d;
}

TEST(StageErrors, EachReducedStageShowsItsOwnError) {
  const NumberFormat fp16 = NumberFormat::fp16();
  const StageError all = error_with(uniform_datapath(fp16));
  const StageError divider = error_with(one_stage(Stage::divider, fp16));
  const StageError matrix = error_with(one_stage(Stage::matrix, fp16));
  const StageError plane = error_with(one_stage(Stage::plane, fp16));
  ASSERT_GT(divider.compared, 50u);
  // The divider alone: t is an fp16 value within three roundings of the exact t.
  EXPECT_TRUE(divider.all_t_in_fp16);
  EXPECT_LE(divider.t_rel_max, 3.01 * std::ldexp(1.0, -11));
  // The matrix alone: a pose error of a few fp16 units; t itself stays fp64.
  EXPECT_FALSE(matrix.all_t_in_fp16);
  EXPECT_GT(matrix.t_rel_max, 1e-6);
  EXPECT_LT(matrix.t_rel_max, 2e-2);
  EXPECT_FALSE(plane.all_t_in_fp16);
  EXPECT_GT(plane.t_rel_max, 1e-6);
  // Every stage in fp16 is worse than its divider alone.
  EXPECT_TRUE(all.all_t_in_fp16);
  EXPECT_GT(all.t_rel_max, divider.t_rel_max);
}

// ---- the SystemC model in a mixed datapath ----------------------------------------------------

tb::Outcome run(const std::vector<std::string>& extra, const tb::TempDir& tmp, const char* out) {
  std::vector<std::string> args = {"run",
                                   "--config",
                                   tb::source_path("configs/default.yaml"),
                                   "--scene",
                                   tb::source_path("scenes/mixed50.yaml"),
                                   "--scene-set",
                                   "camera.width=16",
                                   "--scene-set",
                                   "camera.height=12",
                                   "--set",
                                   "rom.ports=0",
                                   "--out",
                                   (tmp / out).string(),
                                   "--strict"};
  args.insert(args.end(), extra.begin(), extra.end());
  return tb::run_raycross(args, tmp);
}

TEST(StageModel, MatchesItsGoldenModelInBothEngines) {
  tb::TempDir tmp;
  const std::vector<std::string> mixed = {"--set", "arith.stages.plane.format=fp16", "--set",
                                          "arith.stages.divider.format=fp32"};
  std::vector<std::string> threads = mixed, fast = mixed;
  threads.insert(threads.end(), {"--set", "sim.engine=threads"});
  fast.insert(fast.end(), {"--set", "sim.engine=fast"});
  for (const auto& [args, dir] : {std::pair{threads, "threads"}, std::pair{fast, "fast"}}) {
    const tb::Outcome o = run(args, tmp, dir);
    ASSERT_EQ(o.status, 0) << o.err;
  }
  ASSERT_EQ(run({}, tmp, "fp64").status, 0);
  ASSERT_EQ(run({"--set", "arith.format=fp16"}, tmp, "fp16").status, 0);
  const std::string results = tb::slurp(tmp / "threads/results.csv");
  EXPECT_EQ(results, tb::slurp(tmp / "fast/results.csv"));
  EXPECT_NE(results, tb::slurp(tmp / "fp64/results.csv"));
  EXPECT_NE(results, tb::slurp(tmp / "fp16/results.csv"));
  const json s = json::parse(tb::slurp(tmp / "threads/stats.json"));
  EXPECT_EQ(s["scoreboard"]["mismatches"], 0);
  EXPECT_EQ(s["error"]["datapath_format"], "matrix=fp64,transform=fp64,plane=fp16,divider=fp32");
  EXPECT_EQ(s["error"]["total"]["format"], "fp32");  // t's ulps are the divider's
  const json& built = s["resources"]["built"];
  EXPECT_EQ(built["stage_word_bits"]["plane"], 16);
  EXPECT_EQ(built["stage_word_bits"]["divider"], 32);
  EXPECT_EQ(built["word_bits"], 64);
  EXPECT_EQ(s["block_timing"]["units"]["plane"]["mul"], 1);    // default.yaml's fp16 row
  EXPECT_EQ(s["block_timing"]["units"]["divider"]["div"], 8);  // and fp32's
  EXPECT_EQ(s["block_timing"]["units"]["matrix"]["mul"], 3);
}

// ---- resources per stage ----------------------------------------------------------------------

TEST(StageResources, OperatorsBelongToTheirStagesAndCostAtTheirFormats) {
  Config c = load_config(tb::source_path("configs/default.yaml"));
  c.kpr = 4;
  const ElaborationPlan full = full_architecture(c);
  const ResourceCount r = architecture_resources(c, full);
  const auto ops = [&](Stage s) { return r.operators[index(s)]; };
  EXPECT_EQ(ops(Stage::matrix), (OperatorCount{4 * 14, 4 * 4, 0, 0}));
  EXPECT_EQ(ops(Stage::transform), (OperatorCount{4 * 18, 4 * 15, 0, 0}));
  EXPECT_EQ(ops(Stage::plane), (OperatorCount{4 * 9, 4 * 7, 0, 0}));
  EXPECT_EQ(ops(Stage::divider), (OperatorCount{0, 0, 4, 4 * 4 + 1}));  // + the comparator

  // The plane stage in fp16: its operators and the face memory (n and d in its words) shrink.
  Config half = c;
  half.stages[index(Stage::plane)].format = NumberFormat::fp16();
  const ResourceCount rh = architecture_resources(half, full);
  EXPECT_EQ(rh.operators, r.operators);
  EXPECT_EQ(r.face_memory_bits - rh.face_memory_bits, 4ull * full.face_slots * 4 * (64 - 16));
  const FormatCost f64 = stage_cost(c, Stage::plane), f16 = stage_cost(half, Stage::plane);
  const double expected =
      4 * (9 * (f64.mul.area_um2 - f16.mul.area_um2) + 7 * (f64.add.area_um2 - f16.add.area_um2)) +
      static_cast<double>(r.face_memory_bits - rh.face_memory_bits) * c.cost.memory_bit.area_um2;
  EXPECT_NEAR(area_um2(c, r) - area_um2(half, rh), expected, 1e-6 * expected);
  EXPECT_EQ(stage_cost(half, Stage::matrix).mul.area_um2, f64.mul.area_um2);
}

TEST(StageResources, DividerCostFollowsItsKind) {
  Config c = load_config(tb::source_path("configs/default.yaml"));
  const FormatCost table = stage_cost(c, Stage::divider);
  const double stage = c.cost.find("fp64")->div.area_um2;  // one radix-2 stage
  // The exact divider in 12 cycles retires 55 quotient bits in 11: 5 stages.
  EXPECT_DOUBLE_EQ(table.div.area_um2, 5 * stage);
  EXPECT_EQ(table.div.energy_pj, c.cost.find("fp64")->div.energy_pj);

  c.divider.kind = DividerKind::digit_recurrence;
  c.divider.quotient_bits = 24;
  c.divider.bits_per_cycle = 2;
  const FormatCost dr24 = stage_cost(c, Stage::divider);
  EXPECT_DOUBLE_EQ(dr24.div.area_um2, 2 * stage);  // two radix-2 stages
  c.divider.quotient_bits = 12;
  EXPECT_DOUBLE_EQ(stage_cost(c, Stage::divider).div.energy_pj, dr24.div.energy_pj / 2);
  EXPECT_DOUBLE_EQ(dr24.div.energy_pj, table.div.energy_pj * 24 / 55);  // of p + 2 = 55 steps

  c.divider.kind = DividerKind::newton_raphson;
  c.divider.seed_bits = 8;
  c.divider.iterations = 2;
  const FormatCost nr2 = stage_cost(c, Stage::divider);
  c.divider.iterations = 3;
  const FormatCost nr3 = stage_cost(c, Stage::divider);
  EXPECT_DOUBLE_EQ(nr3.div.energy_pj - nr2.div.energy_pj,
                   2 * table.mul.energy_pj + table.add.energy_pj);
  EXPECT_DOUBLE_EQ(nr3.div.area_um2, nr2.div.area_um2);  // the same unit, iterated
  c.divider.seed_bits = 9;
  EXPECT_NEAR(stage_cost(c, Stage::divider).div.area_um2 - nr3.div.area_um2,
              (512.0 * 11 - 256.0 * 10) * c.cost.memory_bit.area_um2, 1e-9);
  // The other stages have no divider of this kind.
  EXPECT_EQ(stage_cost(c, Stage::plane).div.area_um2, stage);
}

}  // namespace
}  // namespace raycross
