// The configured datapath in whole runs: number formats and dividers in the model, its golden
// model and the block timing; the error report against the exact reference.
#include <gtest/gtest.h>

#include <cstring>

#include "common/bench.h"
#include "common/cli_util.h"
#include "datapath/divider_core.h"
#include "engine/fast_engine.h"
#include "model/top.h"

namespace raycross {
namespace {

using nlohmann::json;
using tb::source_path;

json run_stats(const std::vector<std::string>& extra, const std::string& scene,
               const tb::TempDir& tmp) {
  std::vector<std::string> args = {"run",
                                   "--config",
                                   source_path("configs/default.yaml"),
                                   "--scene",
                                   source_path(scene),
                                   "--out",
                                   (tmp / "out").string(),
                                   "--strict"};
  args.insert(args.end(), extra.begin(), extra.end());
  const tb::Outcome o = tb::run_raycross(args, tmp);
  EXPECT_EQ(o.status, 0) << o.err;
  return json::parse(tb::slurp(tmp / "out/stats.json"));
}

class ReducedFormat : public ::testing::TestWithParam<const char*> {};

// The scoreboard's golden model computes in the same format: a reduced datapath still has no
// mismatch (--strict), and the error report measures it against the exact reference.
TEST_P(ReducedFormat, MatchesItsGoldenModelAndReportsItsError) {
  tb::TempDir tmp;
  const std::string format = GetParam();
  // mixed50 seen by a 24 x 18 camera: 432 rays, 256 of them compared.
  const json s = run_stats({"--set", "arith.format=" + format, "--scene-set", "camera.width=24",
                            "--scene-set", "camera.height=18"},
                           "scenes/mixed50.yaml", tmp);
  EXPECT_EQ(s["scoreboard"]["mismatches"], 0);
  EXPECT_EQ(s["rays"], 432);
  const json& e = s["error"];
  EXPECT_EQ(e["rays_sampled"], 256);
  EXPECT_EQ(e["total"]["rays"], 256);
  EXPECT_EQ(e["datapath"]["rays"], 256);
  EXPECT_EQ(e["total"]["format"].get<std::string>().rfind(format, 0), 0u);
  // A reduced format rounds: t is off by more than double rounding, less than a few percent.
  const double t_rel = e["datapath"]["t_rel_max"].get<double>();
  EXPECT_GT(t_rel, 1e-12);
  EXPECT_LT(t_rel, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Formats, ReducedFormat,
                         ::testing::Values("fp32", "fp16", "bf16", "fixed"));

// SystemC's fixed-point types are not safe in two threads: a fixed-point datapath ("fixed"
// above crashed when its reference ran beside the simulation) and a ROM that rounds its words
// when it interpolates both run the reference after the simulation, with the same answers.
TEST(RoundingRom, AnInterpolatingRomThatRoundsItsWordsMatchesItsGoldenModel) {
  tb::TempDir tmp;
  const json s = run_stats({"--set", "rom.values=table", "--set", "rom.entries=256", "--set",
                            "rom.word_frac_bits=12", "--set", "rom.interpolation=linear",
                            "--scene-set", "camera.width=24", "--scene-set", "camera.height=18"},
                           "scenes/mixed50.yaml", tmp);
  EXPECT_EQ(s["scoreboard"]["mismatches"], 0);
  EXPECT_EQ(s["rays"], 432);
}

TEST(Fp64Datapath, AgreesWithTheExactReferenceOnEveryShippedScene) {
  for (const char* scene :
       {"scenes/cube.yaml", "scenes/faces8.yaml", "scenes/faces36.yaml", "scenes/mixed50.yaml",
        "scenes/checks/axis_cube.yaml", "scenes/checks/nearest.yaml",
        "scenes/checks/rotated_box.yaml", "scenes/checks/ties.yaml"}) {
    SCOPED_TRACE(scene);
    tb::TempDir tmp;
    const json e = run_stats({}, scene, tmp)["error"]["total"];
    EXPECT_GT(e["rays"].get<int>(), 0);
    EXPECT_EQ(e["hit_disagree"]["count"], 0);
    EXPECT_EQ(e["object_disagree"]["count"], 0);
    EXPECT_EQ(e["face_disagree"]["count"], 0);
    EXPECT_LT(e["t_rel_max"].get<double>(), 1e-12);
  }
}

TEST(ErrorReport, SamplesWithinThePairBudgetOrSkips) {
  tb::TempDir tmp;
  // mixed50: 50 objects, so 1000 pairs allow 20 rays.
  EXPECT_EQ(run_stats({"--set", "error.max_pairs=1000"}, "scenes/mixed50.yaml",
                      tmp)["error"]["rays_sampled"],
            20);
  const json off = run_stats({"--set", "error.rays=0"}, "scenes/mixed50.yaml", tmp)["error"];
  EXPECT_EQ(off["rays_sampled"], 0);
  EXPECT_TRUE(off.contains("skipped"));
  EXPECT_FALSE(off.contains("total"));
}

// The unit latencies follow the format (latency.by_format) and the divider's from its model:
// the closed form of kpr = 1 with a sequential CR (docs/timing.md) holds with them.
// Each stage's units are its format's: M/A of MTR2 the matrix stage's, of TO the transform's,
// of the face sums the plane's, DIV and the compares the divider's.
Cycles kpr1_closed_form(const BlockTiming& t, const Config& c, std::uint64_t objects,
                        Cycles faces) {
  const StageCycles &m = t.matrix, &o = t.transform, &p = t.plane, &q = t.divider;
  const Cycles face = p.mul + 2 * p.add + p.add + q.div + q.cmp;
  return static_cast<Cycles>(c.cross.d1_latency) + t.rom_latency + 2 * m.mul + m.add +
         (o.add + o.mul + 2 * o.add) + objects * (faces * face + q.cmp) + q.cmp;
}

TEST(DatapathTiming, LatenciesFollowTheFormatAndTheDivider) {
  Config c = tb::timing_config();
  c.rom.ports = 0;
  c.set_format(NumberFormat::fp16());
  c.latency.by_format.push_back({"fp16", 2, 1, 0, 0});  // as the loader resolves it
  c.latency.mul = 2;
  c.latency.add = 1;
  c.divider.kind = DividerKind::newton_raphson;
  c.divider.iterations = 3;
  const BlockTiming t(c);
  EXPECT_EQ(t.plane.mul, 2u);
  EXPECT_EQ(t.divider.div, 1u + 3u * (2 * 2 + 1) + 2u);  // seed, 3 x (2 mul + add), final product
  const Scene s = tb::cube_row_scene(5);
  const SinCosRom rom(c.rom);
  const ModelContext ctx(c, s, rom, tb::period());
  EXPECT_EQ(run_fast_engine(ctx).outcomes.last_cycle, kpr1_closed_form(t, c, 5, 6));

  c.divider.kind = DividerKind::digit_recurrence;
  c.divider.quotient_bits = 11;
  c.divider.bits_per_cycle = 2;
  EXPECT_EQ(BlockTiming(c).divider.div, 6u + 1u);  // ceil(11 / 2) + 1
}

// Each stage takes its own format's unit latencies: four formats with four distinct rows give
// the closed form with each block's units, in the fast engine and in the SystemC model alike.
TEST(DatapathTiming, EachStageTakesItsFormatsLatencies) {
  Config c = tb::timing_config();
  c.rom.ports = 0;
  c.latency.by_format = {
      {"bf16", 1, 1, 4, 1}, {"fp32", 2, 1, 8, 1}, {"fp16", 4, 3, 5, 1}, {"fp64", 3, 2, 11, 2}};
  c.stages[index(Stage::matrix)].format = NumberFormat::bf16();
  c.stages[index(Stage::transform)].format = NumberFormat::fp32();
  c.stages[index(Stage::plane)].format = NumberFormat::fp16();
  c.stages[index(Stage::divider)].format = NumberFormat::fp64();
  c.arith.format = NumberFormat::fp64();
  c.latency.mul = 3;  // arith's format, as the loader leaves them: the fp64 row
  c.latency.add = 2;
  c.latency.div = 11;
  c.latency.cmp = 2;
  const BlockTiming t(c);
  EXPECT_EQ(t.matrix.mul, 1u);
  EXPECT_EQ(t.transform.mul, 2u);
  EXPECT_EQ(t.plane.mul, 4u);
  EXPECT_EQ(t.plane.add, 3u);
  EXPECT_EQ(t.divider.div, 11u);
  EXPECT_EQ(t.cmp, 2u);
  EXPECT_EQ(t.mtr2_compute(), 2u * 1 + 1);
  EXPECT_EQ(t.to(), 1u + (2 + 2 * 1));
  EXPECT_EQ(t.cr_face(), (4u + 2 * 3) + 3 + 11 + 2);
  const Scene s = tb::cube_row_scene(5);
  const SinCosRom rom(c.rom);
  const ModelContext ctx(c, s, rom, tb::period());
  EXPECT_EQ(run_fast_engine(ctx).outcomes.last_cycle, kpr1_closed_form(t, c, 5, 6));
  Top top("top", c, s);
  top.simulate();
  EXPECT_EQ(top.outcomes().last_cycle, kpr1_closed_form(t, c, 5, 6));
  EXPECT_EQ(top.outcomes().resolved, 1u);
}

// Cross-multiplication takes the divider out of the face loop: M1 per face instead of DIV, and
// M1 + CMP + DIV once for the decision and t0.
TEST(DatapathTiming, CrossMultiplicationDividesOncePerObject) {
  Config c = tb::timing_config();
  c.rom.ports = 0;
  c.divider.cross_multiply = true;
  const BlockTiming t(c);
  EXPECT_EQ(t.cr_face(), BlockTiming::p0bl(t.plane) + t.plane.add + t.divider.mul + t.cmp);
  EXPECT_EQ(t.cr_decision(), t.divider.mul + t.cmp + t.divider.div);
  const Scene s = tb::cube_row_scene(5);
  const SinCosRom rom(c.rom);
  const ModelContext ctx(c, s, rom, tb::period());
  const Cycles lane_fill = t.rom_latency + t.mtr2_compute() + t.to();
  EXPECT_EQ(run_fast_engine(ctx).outcomes.last_cycle,
            static_cast<Cycles>(c.cross.d1_latency) + lane_fill + 5 * t.cr_latency(6) + t.cmp);
  EXPECT_EQ(t.cr_latency(6), 6 * t.cr_face() + t.cr_decision());
}

TEST(DatapathResults, CrossMultiplicationAgreesWithTheExactReference) {
  tb::TempDir tmp;
  const json s = run_stats({"--set", "divider.cross_multiply=true"}, "scenes/mixed50.yaml", tmp);
  EXPECT_EQ(s["scoreboard"]["mismatches"], 0);
  const json& e = s["error"]["total"];
  EXPECT_EQ(e["hit_disagree"]["count"], 0);
  EXPECT_EQ(e["object_disagree"]["count"], 0);
  EXPECT_EQ(e["face_disagree"]["count"], 0);
  EXPECT_LT(e["t_rel_max"].get<double>(), 1e-12);
  EXPECT_EQ(s["resources"]["built"]["actions"]["div"],
            s["rays"].get<std::uint64_t>() * s["objects"].get<std::uint64_t>());
}

TEST(DatapathLoad, TheActiveFormatsLatencyRowApplies) {
  const Config c = load_config_text(
      "arith: {format: bf16}\nlatency: {mul: 3, div: 12, by_format: {bf16: {mul: 1, div: 4}}}\n",
      "c.yaml");
  EXPECT_EQ(c.format(Stage::plane), NumberFormat::bf16());
  EXPECT_EQ(c.latency.mul, 1);
  EXPECT_EQ(c.latency.div, 4);
  EXPECT_EQ(c.latency.add, 1);  // not in the row: the base value
  const Config other = load_config_text(
      "arith: {format: fp32}\nlatency: {mul: 3, by_format: {bf16: {mul: 1}}}\n", "c.yaml");
  EXPECT_EQ(other.latency.mul, 3);
  const Config fixed = load_config_text(
      "arith: {format: fixed, int_bits: 12, frac_bits: 20, rounding: truncate, overflow: wrap}\n",
      "c.yaml");
  EXPECT_EQ(fixed.format(Stage::divider),
            NumberFormat::fixed(12, 20, FixedRounding::truncate, FixedOverflow::wrap));
  // int_bits: auto: the widest word, narrowed by elaboration; it prints and reloads as auto.
  const Config autob =
      load_config_text("arith: {format: fixed, int_bits: auto, frac_bits: 20}\n", "c.yaml");
  EXPECT_TRUE(autob.arith.int_bits_auto);
  EXPECT_TRUE(autob.stages[index(Stage::transform)].int_bits_auto);
  EXPECT_EQ(autob.format(Stage::transform).int_bits, 33);
  json j = config_to_json(autob);
  EXPECT_EQ(j["arith"]["int_bits"], "auto");
  j.erase("file");
  EXPECT_EQ(config_to_json(load_config_text(j.dump(), "c.yaml")), config_to_json(autob));
}

bool same_bits(const NearestHit& a, const NearestHit& b) {
  return a.hit == b.hit && a.object == b.object && a.face == b.face && a.hits == b.hits &&
         std::memcmp(&a.t, &b.t, sizeof a.t) == 0;
}

// Elaboration's rules stay exact in reduced formats: the translating TO and the elided one
// give the full datapath's bits.
TEST(DatapathElaboration, PrunedResultsEqualTheFullArchitectureInEveryFormat) {
  for (const NumberFormat& f : {NumberFormat::fp32(), NumberFormat::fp16(), NumberFormat::bf16(),
                                NumberFormat::fixed(12, 20)}) {
    SCOPED_TRACE(f.name());
    Config c = tb::timing_config();
    c.rom.ports = 0;
    c.set_format(f);
    Scene translated = tb::cube_row_scene(6, 6, 5);
    Scene identity = translated;
    for (Object& o : identity.objects) o.position = {0, 0, 0};
    for (Ray& r : identity.rays) r.origin.z = -5.0;
    for (const Scene* s : {&translated, &identity}) {
      Config full = c, pruned = c;
      full.prune = false;
      pruned.prune = true;
      const SinCosRom rom(c.rom);
      const ModelContext fc(full, *s, rom, tb::period()), pc(pruned, *s, rom, tb::period());
      EXPECT_NE(pc.plan.to, ToForm::rotate);
      const Measurements a = run_fast_engine(fc), b = run_fast_engine(pc);
      for (std::size_t r = 0; r < s->rays.size(); ++r)
        EXPECT_TRUE(same_bits(a.outcomes.results[r], b.outcomes.results[r])) << "ray " << r;
    }
  }
}

}  // namespace
}  // namespace raycross
