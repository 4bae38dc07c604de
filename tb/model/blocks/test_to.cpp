// Block TO (CC + CCV1): the transform into object coordinates (arithmetic core) and the module's
// timing.
#include <random>

#include "common/bench.h"
#include "common/paced_stage.h"
#include "model/blocks/to.h"

namespace raycross {
namespace {

TEST(ToCore, TranslatesThenRotates) {
  const RotationMatrix yaw90 =
      mtr2_matrix({sincos_degrees(90), sincos_degrees(0), sincos_degrees(0)});
  const LocalRay l = to_transform(yaw90, {1, 2, 3}, {0, 1, 0}, {1, 0, 0});
  EXPECT_EQ(l.origin, glm::dvec3(2, 0, 3));     // O - P = (0, 2, 3), rotated by yaw 90
  EXPECT_EQ(l.direction, glm::dvec3(1, 0, 0));  // world +y is the object's +x
}

TEST(ToCore, PreservesLengthsAndTheRayParameter) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-100, 100), angle(-180, 180);
  for (int i = 0; i < 100; ++i) {
    const RotationMatrix d = mtr2_matrix(
        {sincos_degrees(angle(rng)), sincos_degrees(angle(rng)), sincos_degrees(angle(rng))});
    const glm::dvec3 o{u(rng), u(rng), u(rng)}, v{u(rng), u(rng), u(rng)},
        p{u(rng), u(rng), u(rng)};
    const LocalRay l = to_transform(d, o, v, p);
    EXPECT_NEAR(glm::length(l.direction), glm::length(v), 1e-12);
    EXPECT_NEAR(glm::length(l.origin), glm::length(o - p), 1e-12);
    // The point at t = 2.5 maps to the transformed ray's point at the same t.
    const glm::dvec3 w = o + 2.5 * v - p;
    const glm::dvec3 mapped{p0bl(d.row[0], w), p0bl(d.row[1], w), p0bl(d.row[2], w)};
    const glm::dvec3 local = l.origin + 2.5 * l.direction;
    EXPECT_NEAR(glm::length(mapped - local), 0.0, 1e-11);
  }
}

struct ToHarness {
  explicit ToHarness(bool pipelined, std::size_t n, tb::Pacer src_pace = {0, 0},
                     tb::Pacer sink_pace = {0, 0}) {
    config.to.pipelined = pipelined;
    ctx = std::make_unique<ModelContext>(config, scene, values, tb::period());
    std::vector<MatrixJob> jobs;
    for (std::size_t i = 0; i < n; ++i)
      jobs.push_back({{0, static_cast<std::uint32_t>(i), 0}, mtr2_matrix(ctx->lookups[i])});
    src = std::make_unique<tb::Source<MatrixJob>>("src", *ctx, jobs, src_pace);
    to = std::make_unique<To>("to", *ctx, false);
    sink = std::make_unique<tb::Sink<LocalRayJob>>("sink", *ctx, sink_pace);
    src->out(in_fifo);
    to->in(in_fifo);
    to->out(out_fifo);
    sink->in(out_fifo);
  }
  void check(std::size_t n) {
    ASSERT_EQ(sink->items.size(), n);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(sink->items[i].job.object, i);
      // Cubes at z = 10 (i + 1), ray from the origin along +z, no rotation.
      EXPECT_EQ(sink->items[i].ray.origin, glm::dvec3(0, 0, -10.0 * static_cast<double>(i + 1)));
      EXPECT_EQ(sink->items[i].ray.direction, glm::dvec3(0, 0, 1));
    }
  }
  Config config = tb::timing_config();
  Scene scene = tb::cube_row_scene(32);
  SinCosRom values{config.rom};
  std::unique_ptr<ModelContext> ctx;
  sc_core::sc_fifo<MatrixJob> in_fifo{"in_fifo", 1};
  sc_core::sc_fifo<LocalRayJob> out_fifo{"out_fifo", 1};
  std::unique_ptr<tb::Source<MatrixJob>> src;
  std::unique_ptr<To> to;
  std::unique_ptr<tb::Sink<LocalRayJob>> sink;
};

TEST(ToModule, LatencyIsAnAddThenAP0bl) {
  ToHarness h(false, 3);
  sc_core::sc_start(sc_core::sc_time(1000, sc_core::SC_NS));
  h.check(3);
  // A1 (2) + M1 (3) + 2 * A1 (4) = 9 per object, one at a time.
  EXPECT_EQ(h.sink->received_at, (std::vector<std::uint64_t>{9, 18, 27}));
}

TEST(ToModule, PipelinedAcceptsOneObjectPerCycle) {
  ToHarness h(true, 3);
  sc_core::sc_start(sc_core::sc_time(1000, sc_core::SC_NS));
  h.check(3);
  EXPECT_EQ(h.sink->received_at, (std::vector<std::uint64_t>{9, 10, 11}));
  EXPECT_EQ(h.to->stats.busy, 3u);
}

class ToBackPressure : public ::testing::TestWithParam<bool> {};

TEST_P(ToBackPressure, RandomPacingChangesOnlyTiming) {
  const tb::Pacer source(9, 10), sink(4, 30);
  ToHarness h(GetParam(), 30, source, sink);
  sc_core::sc_start(sc_core::sc_time(10000, sc_core::SC_NS));
  h.check(30);
  // Every transfer at the cycle the fast engine's recurrences give for the same pacing.
  tb::PacedStage stage;
  stage.pipelined = GetParam();
  stage.latency = h.ctx->timing.to_latency();
  ASSERT_EQ(stage.latency, 9u);
  stage.interval = GetParam() ? 1 : stage.latency;
  stage.slots = static_cast<std::size_t>(stage.latency) + 1;
  const tb::PacedTimes want = tb::paced_times(30, stage, source, sink);
  EXPECT_EQ(h.src->sent_at, want.sent_at);
  EXPECT_EQ(h.sink->received_at, want.received_at);
  EXPECT_EQ(h.to->stats.busy, want.stats.busy);
  EXPECT_EQ(h.to->stats.stall_out, want.stats.stall_out);
  EXPECT_EQ(h.to->stats.items, 30u);
  EXPECT_GT(want.stats.stall_out, 0u);  // the sink's pauses do back up into the block
}

INSTANTIATE_TEST_SUITE_P(Timings, ToBackPressure, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "pipelined" : "sequential"; });

}  // namespace
}  // namespace raycross
