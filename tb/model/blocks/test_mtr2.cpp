// Block MTR2: the rotation matrix (arithmetic core) and the module's timing with the ROM's latency
// and port contention, plain and pipelined, under random back-pressure.
#include <random>

#include <glm/mat3x3.hpp>

#include "common/bench.h"
#include "common/paced_stage.h"
#include "model/blocks/mtr2.h"

namespace raycross {
namespace {

PoseSinCos pose(double psi, double theta, double gamma) {
  return {sincos_degrees(psi), sincos_degrees(theta), sincos_degrees(gamma)};
}

// D = Rx(gamma) Ry(theta) Rz(psi) as frame (passive) rotations, built independently with GLM.
glm::dmat3 composed(double psi, double theta, double gamma) {
  const SinCos p = sincos_degrees(psi), t = sincos_degrees(theta), g = sincos_degrees(gamma);
  // glm is column-major: glm::dmat3(c0, c1, c2); rows are written out as transposes.
  const glm::dmat3 rz =
      glm::transpose(glm::dmat3({p.cos, p.sin, 0}, {-p.sin, p.cos, 0}, {0, 0, 1}));
  const glm::dmat3 ry =
      glm::transpose(glm::dmat3({t.cos, 0, -t.sin}, {0, 1, 0}, {t.sin, 0, t.cos}));
  const glm::dmat3 rx =
      glm::transpose(glm::dmat3({1, 0, 0}, {0, g.cos, g.sin}, {0, -g.sin, g.cos}));
  return rx * ry * rz;
}

TEST(Mtr2Core, IdentityForZeroAngles) {
  const RotationMatrix d = mtr2_matrix(pose(0, 0, 0));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(d.row[r][c], r == c ? 1.0 : 0.0) << r << c;
}

TEST(Mtr2Core, MatchesComposedAxisRotations) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> angle(-360, 360);
  for (int i = 0; i < 200; ++i) {
    const double p = angle(rng), t = angle(rng), g = angle(rng);
    const RotationMatrix d = mtr2_matrix(pose(p, t, g));
    const glm::dmat3 m = composed(p, t, g);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(d.row[r][c], m[c][r], 1e-15);
  }
}

TEST(Mtr2Core, RowsAreOrthonormal) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-180, 180);
  for (int i = 0; i < 200; ++i) {
    const RotationMatrix d = mtr2_matrix(pose(angle(rng), angle(rng), angle(rng)));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        EXPECT_NEAR(glm::dot(d.row[a], d.row[b]), a == b ? 1.0 : 0.0, 1e-15);
    EXPECT_NEAR(glm::dot(glm::cross(d.row[0], d.row[1]), d.row[2]), 1.0, 1e-15);
  }
}

TEST(Mtr2Core, QuarterTurnYawIsExact) {
  const RotationMatrix d = mtr2_matrix(pose(90, 0, 0));
  // Yaw 90: the world +y axis becomes the object's +x.
  EXPECT_EQ(d.row[0], glm::dvec3(0, 1, 0));
  EXPECT_EQ(d.row[1], glm::dvec3(-1, 0, 0));
  EXPECT_EQ(d.row[2], glm::dvec3(0, 0, 1));
}

TEST(Mtr2Core, GimbalLockEquivalentTriplesGiveTheSameMatrix) {
  // At theta = +90 only psi - gamma matters.
  const RotationMatrix a = mtr2_matrix(pose(30, 90, 10));
  const RotationMatrix b = mtr2_matrix(pose(50, 90, 30));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.row[r][c], b.row[r][c], 1e-15);
}

// --- SystemC module ----------------------------------------------------------------------

struct Mtr2Bench {
  explicit Mtr2Bench(int ports, bool pipelined) {
    config.rom.ports = ports;
    config.mtr2.pipelined = pipelined;
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
      scene.objects[i].angles_deg = {7.0 * static_cast<double>(i), 90.0 - static_cast<double>(i),
                                     -3.0};
  }
  std::vector<ObjectJob> jobs(std::size_t n) const {
    std::vector<ObjectJob> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back({0, static_cast<std::uint32_t>(i), 0});
    return out;
  }
  Config config = tb::timing_config();
  Scene scene = tb::cube_row_scene(32);
  SinCosRom values{config.rom};
  std::unique_ptr<ModelContext> ctx;
  ModelContext& context() {
    if (!ctx) ctx = std::make_unique<ModelContext>(config, scene, values, tb::period());
    return *ctx;
  }
};

struct Mtr2Harness {
  Mtr2Harness(Mtr2Bench& b, std::size_t n, tb::Pacer src_pace = {0, 0},
              tb::Pacer sink_pace = {0, 0})
      : rom("rom", b.context()),
        src("src", b.context(), b.jobs(n), src_pace),
        in_fifo("in_fifo", 1),
        out_fifo("out_fifo", 1),
        mtr2("mtr2", b.context(), 0, false),
        sink("sink", b.context(), sink_pace) {
    src.out(in_fifo);
    mtr2.rom(rom);
    mtr2.in(in_fifo);
    mtr2.out(out_fifo);
    sink.in(out_fifo);
  }
  void check_matrices(const ModelContext& ctx, std::size_t n) {
    ASSERT_EQ(sink.items.size(), n);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(sink.items[i].job.object, i);
      const RotationMatrix want = mtr2_matrix(ctx.lookups[i]);
      for (int r = 0; r < 3; ++r) EXPECT_EQ(sink.items[i].d.row[r], want.row[r]) << i;
    }
  }
  Rom rom;
  tb::Source<ObjectJob> src;
  sc_core::sc_fifo<ObjectJob> in_fifo;
  sc_core::sc_fifo<MatrixJob> out_fifo;
  Mtr2 mtr2;
  tb::Sink<MatrixJob> sink;
};

TEST(Mtr2Module, LatencyIsRomPlusTwoMultipliesAndAnAdd) {
  Mtr2Bench b(3, false);
  Mtr2Harness h(b, 3);
  sc_core::sc_start(sc_core::sc_time(1000, sc_core::SC_NS));
  h.check_matrices(b.context(), 3);
  // ROM latency 2 (three ports: all reads in the first cycle) + 2*3 + 2.
  EXPECT_EQ(h.sink.received_at, (std::vector<std::uint64_t>{10, 20, 30}));
  EXPECT_EQ(h.mtr2.stats.busy, 30u);
}

TEST(Mtr2Module, PipelinedAcceptsOneObjectPerCycle) {
  Mtr2Bench b(3, true);
  Mtr2Harness h(b, 4);
  sc_core::sc_start(sc_core::sc_time(1000, sc_core::SC_NS));
  h.check_matrices(b.context(), 4);
  EXPECT_EQ(h.sink.received_at, (std::vector<std::uint64_t>{10, 11, 12, 13}));
}

TEST(Mtr2Module, OneRomPortLimitsAPipelinedMtr2ToAnObjectEveryThreeCycles) {
  Mtr2Bench b(1, true);
  Mtr2Harness h(b, 4);
  sc_core::sc_start(sc_core::sc_time(1000, sc_core::SC_NS));
  h.check_matrices(b.context(), 4);
  // Object k asks in cycle k; its three reads take cycles 3k .. 3k+2.
  EXPECT_EQ(h.sink.received_at, (std::vector<std::uint64_t>{12, 15, 18, 21}));
  EXPECT_EQ(h.rom.stats.reads, 12u);
}

class Mtr2BackPressure : public ::testing::TestWithParam<bool> {};

TEST_P(Mtr2BackPressure, RandomPacingChangesOnlyTiming) {
  Mtr2Bench b(3, GetParam());
  const tb::Pacer source(3, 12), sink(5, 25);
  Mtr2Harness h(b, 30, source, sink);
  sc_core::sc_start(sc_core::sc_time(10000, sc_core::SC_NS));
  h.check_matrices(b.context(), 30);
  // Three ports serve an object's three reads at once: every object takes ROM 2 + 2*3 + 2, and
  // every transfer is at the cycle the fast engine's recurrences give for the same pacing.
  const BlockTiming& t = b.context().timing;
  tb::PacedStage stage;
  stage.pipelined = GetParam();
  stage.latency = t.mtr2_latency();
  ASSERT_EQ(stage.latency, 10u);
  stage.interval = GetParam() ? 1 : stage.latency;
  stage.slots =
      static_cast<std::size_t>(t.rom_latency + t.rom_reads_per_object + t.mtr2_compute()) + 1;
  const tb::PacedTimes want = tb::paced_times(30, stage, source, sink);
  EXPECT_EQ(h.src.sent_at, want.sent_at);
  EXPECT_EQ(h.sink.received_at, want.received_at);
  EXPECT_EQ(h.mtr2.stats.busy, want.stats.busy);
  EXPECT_EQ(h.mtr2.stats.stall_out, want.stats.stall_out);
  EXPECT_EQ(h.mtr2.stats.wait_rom, 0u);
  EXPECT_EQ(h.mtr2.stats.items, 30u);
  EXPECT_GT(want.stats.stall_out, 0u);  // the sink's pauses do back up into the block
}

INSTANTIATE_TEST_SUITE_P(Timings, Mtr2BackPressure, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "pipelined" : "sequential"; });

}  // namespace
}  // namespace raycross
