// Block CR: the per-face plane test (arithmetic core) and the module's timing (sequential and
// pipelined), with random back-pressure changing only timing.
#include <cmath>
#include <cstring>
#include <limits>

#include "common/bench.h"
#include "common/paced_stage.h"
#include "input/scene.h"
#include "model/blocks/cr.h"
#include "reference/reference.h"

namespace raycross {
namespace {

using tb::box_prototype;

const Prototype kCube = box_prototype("cube", 1, 1, 1);  // faces +x -x +y -y +z -z

Crossing test(glm::dvec3 o, glm::dvec3 v) { return cr_test(kCube, LocalRay{o, v}); }

TEST(CrCore, AxisAlignedHitEntersThroughMinusX) {
  const Crossing r = test({-5, 0, 0}, {1, 0, 0});
  EXPECT_TRUE(r.cross);
  EXPECT_EQ(r.gin, 1);
  EXPECT_EQ(r.t0, 4.0);
  EXPECT_FALSE(r.inside);
}

TEST(CrCore, ParallelOutsideSlabMisses) { EXPECT_FALSE(test({-5, 2, 0}, {1, 0, 0}).cross); }

TEST(CrCore, RayInFacePlaneCountsAsInside) {
  const Crossing r = test({-5, 1, 0}, {1, 0, 0});
  EXPECT_TRUE(r.cross);
  EXPECT_EQ(r.t0, 4.0);
  EXPECT_EQ(r.gin, 1);
  // Variant where the face giving dev = 0, div = 0 is the last one tested (-z).
  const Crossing b = test({-5, 0, -1}, {1, 0, 0});
  EXPECT_TRUE(b.cross);
  EXPECT_EQ(b.t0, 4.0);
}

TEST(CrCore, RayAlongEdgeHits) {
  const Crossing r = test({-5, 1, 1}, {1, 0, 0});
  EXPECT_TRUE(r.cross);
  EXPECT_EQ(r.t0, 4.0);
}

TEST(CrCore, VertexTieKeepsFirstFaceInOrder) {
  const Crossing r = test({-5, -5, -5}, {1, 1, 1});
  EXPECT_TRUE(r.cross);
  EXPECT_EQ(r.t0, 4.0);
  EXPECT_EQ(r.gin, 1);                                     // -x comes before -y and -z
  const Crossing y_first = test({-5, -5, -6}, {1, 1, 1});  // -x and -y tie, -z is later
  EXPECT_EQ(y_first.gin, 5);                               // t = 5 through -z wins
}

TEST(CrCore, GrazingAnEdgeIsAMiss) {
  // t_in = t_out = 2 exactly: strict t_in < t_out rejects it.
  EXPECT_FALSE(test({-3, -1, 0}, {1, 1, 0}).cross);
}

TEST(CrCore, OriginOnEntryFaceHitsAtZero) {
  const Crossing r = test({-1, 0, 0}, {1, 0, 0});
  EXPECT_TRUE(r.cross);
  EXPECT_EQ(r.t0, 0.0);
  EXPECT_EQ(r.gin, 1);
}

TEST(CrCore, OriginInsideIsNotAHit) {
  const Crossing r = test({0, 0, 0}, {1, 0, 0});
  EXPECT_FALSE(r.cross);
  EXPECT_TRUE(r.inside);
  EXPECT_EQ(r.gin, -1);
}

TEST(CrCore, ObjectBehindTheRayMisses) {
  const Crossing r = test({5, 0, 0}, {1, 0, 0});
  EXPECT_FALSE(r.cross);
  EXPECT_FALSE(r.inside);
}

TEST(CrCore, NegativeZeroDirectionComponentsBehaveAsZero) {
  const Crossing r = test({-5, 0, 0}, {1, -0.0, -0.0});
  EXPECT_TRUE(r.cross);
  EXPECT_EQ(r.t0, 4.0);
  EXPECT_EQ(r.gin, 1);
}

TEST(CrCore, UnnormalisedDirectionScalesT) {
  const Crossing r = test({-5, 0, 0}, {4, 0, 0});
  EXPECT_TRUE(r.cross);
  EXPECT_EQ(r.t0, 1.0);
}

TEST(CrCore, NanInTheRayIsAMiss) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(test({-5, nan, 0}, {1, 0, 0}).cross);
  EXPECT_FALSE(test({-5, 0, 0}, {1, nan, 0}).cross);
}

TEST(CrCore, InfiniteOriginGivesNoHit) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(test({-inf, 0, 0}, {1, 0, 0}).cross);  // t = inf - inf style NaN or inf bounds
}

// --- SystemC module ----------------------------------------------------------------------

Config cr_config(CrTiming timing) {
  Config c = tb::timing_config();
  c.cr.timing = timing;
  return c;
}

std::vector<LocalRayJob> alternating_jobs(std::size_t n) {
  std::vector<LocalRayJob> jobs;
  for (std::size_t i = 0; i < n; ++i) {
    LocalRayJob j;
    j.job = {0, static_cast<std::uint32_t>(i), 0};
    // Alternate hits (t = 4 + i) and misses so results are distinguishable.
    j.ray = i % 2 == 0 ? LocalRay{{-5.0 - static_cast<double>(i), 0, 0}, {1, 0, 0}}
                       : LocalRay{{-5, 3, 0}, {1, 0, 0}};
    jobs.push_back(j);
  }
  return jobs;
}

// fp64 arithmetic that evaluates every face, as the word sizing needs (cr_core.h).
struct EveryFaceFp64 : Fp64Arith {
  static constexpr bool kSeesEveryFace = true;
};

// The face loop stops once t_in >= t_out: the same Crossing, bit for bit, as evaluating every
// face, on generated 36- and 8-face objects hit, missed, grazed and surrounded by random rays.
TEST(CrCore, StoppingAtADecidedMissGivesTheResultOfEveryFace) {
  for (int faces : {8, 36}) {
    const Scene s = load_scene_text(
        "objects:\n  generate: {count: 400, seed: " + std::to_string(faces) +
            ", faces: " + std::to_string(faces) +
            ", position: {min: [-3, -3, -3], max: [3, 3, 3]}, angles: {min: [0, 0, 0], max: "
            "[360, 360, 360]}}\n"
            "camera: {eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 1, 0], fov_deg: 60, width: 16, "
            "height: 16}\n",
        "gen.yaml");
    const SinCosRom rom{RomConfig{}};
    const std::vector<PoseSinCos> words = rom_lookups(s, rom);
    std::size_t crossed = 0, inside = 0;
    for (const Ray& ray : s.rays)
      for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const Stages<Fp64Arith> fast{};
        const Stages<EveryFaceFp64> every{};
        const Crossing a = crossing_of(fast, s, words[i], i, ray);
        const Crossing b = crossing_of(every, s, words[i], i, ray);
        ASSERT_EQ(a.cross, b.cross) << i;
        ASSERT_EQ(a.inside, b.inside) << i;
        ASSERT_EQ(a.gin, b.gin) << i;
        ASSERT_EQ(std::memcmp(&a.t0, &b.t0, sizeof(double)), 0) << i;
        crossed += a.cross;
        inside += a.inside;
      }
    EXPECT_GT(crossed, 100u);  // the comparison covers hits, not only misses
    EXPECT_GT(inside, 0u);
  }
}

// Source -> FIFO -> CR -> FIFO -> sink, over 64 cubes (the jobs name objects 0..n-1).
struct CrHarness {
  CrHarness(CrTiming timing, std::size_t n, int fifo_depth, tb::Pacer src_pace = {0, 0},
            tb::Pacer sink_pace = {0, 0})
      : config(cr_config(timing)),
        scene(tb::cube_row_scene(64)),
        rom(config.rom),
        ctx(config, scene, rom, tb::period()),
        src("src", ctx, alternating_jobs(n), src_pace),
        in_fifo("in_fifo", fifo_depth),
        out_fifo("out_fifo", fifo_depth),
        cr("cr", ctx, false),
        sink("sink", ctx, sink_pace) {
    src.out(in_fifo);
    cr.in(in_fifo);
    cr.out(out_fifo);
    sink.in(out_fifo);
  }

  void expect_results(std::size_t n) const {
    ASSERT_EQ(sink.items.size(), n);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(sink.items[i].job.object, i);
      EXPECT_EQ(sink.items[i].result.cross, i % 2 == 0) << i;
      if (i % 2 == 0) {
        EXPECT_EQ(sink.items[i].result.t0, 4.0 + static_cast<double>(i));
        EXPECT_EQ(sink.items[i].result.gin, 1);
      }
    }
  }

  Config config;
  Scene scene;
  SinCosRom rom;
  ModelContext ctx;
  tb::Source<LocalRayJob> src;
  sc_core::sc_fifo<LocalRayJob> in_fifo;
  sc_core::sc_fifo<CrossingJob> out_fifo;
  Cr cr;
  tb::Sink<CrossingJob> sink;
};

TEST(CrModule, SequentialTakesFacesTimesFaceLatencyPlusDecision) {
  CrHarness h(CrTiming::sequential, 3, 2);
  // Face: P0BL (3 + 2*2) + add 2 + div 7 + cmp 1 = 17; six faces, then one compare.
  ASSERT_EQ(h.ctx.timing.cr_face(), 17u);
  const std::uint64_t latency = 6 * 17 + 1;
  sc_core::sc_start(sc_core::sc_time(10000, sc_core::SC_NS));
  h.expect_results(3);
  EXPECT_EQ(h.sink.received_at, (std::vector<std::uint64_t>{latency, 2 * latency, 3 * latency}));
  EXPECT_EQ(h.cr.stats.busy, 3 * latency);
  EXPECT_EQ(h.cr.stats.items, 3u);
}

TEST(CrModule, PipelinedAcceptsAnObjectEveryFaceCountCycles) {
  CrHarness h(CrTiming::pipelined, 4, 2);
  const std::uint64_t latency = 17 + (6 - 1) + 1;
  sc_core::sc_start(sc_core::sc_time(10000, sc_core::SC_NS));
  h.expect_results(4);
  EXPECT_EQ(h.sink.received_at,
            (std::vector<std::uint64_t>{latency, latency + 6, latency + 12, latency + 18}));
  EXPECT_EQ(h.cr.stats.busy, 4u * 6u);
}

class CrBackPressure : public ::testing::TestWithParam<CrTiming> {};

TEST_P(CrBackPressure, RandomPacingChangesOnlyTiming) {
  const std::size_t n = 40;
  const tb::Pacer source(7, 60), sink(11, 300);
  CrHarness h(GetParam(), n, 1, source, sink);
  sc_core::sc_start(sc_core::sc_time(1e6, sc_core::SC_NS));
  h.expect_results(n);
  // Every transfer at the cycle the fast engine's recurrences give for the same pacing.
  tb::PacedStage stage;
  stage.pipelined = GetParam() == CrTiming::pipelined;
  stage.slots = cr_pipeline_slots(h.ctx);
  stage.latency = h.ctx.timing.cr_latency(6);
  stage.interval = h.ctx.timing.cr_interval(6);
  const tb::PacedTimes want = tb::paced_times(n, stage, source, sink);
  EXPECT_EQ(h.src.sent_at, want.sent_at);
  EXPECT_EQ(h.sink.received_at, want.received_at);
  EXPECT_EQ(h.cr.stats.busy, want.stats.busy);
  EXPECT_EQ(h.cr.stats.stall_out, want.stats.stall_out);
  EXPECT_EQ(h.cr.stats.items, n);
  // The sink's pauses exceed the block's pace: the block does stall on its output.
  EXPECT_GT(want.stats.stall_out, 0u);
}

INSTANTIATE_TEST_SUITE_P(Timings, CrBackPressure,
                         ::testing::Values(CrTiming::sequential, CrTiming::pipelined),
                         [](const auto& info) {
                           return info.param == CrTiming::pipelined ? "pipelined" : "sequential";
                         });

}  // namespace
}  // namespace raycross
