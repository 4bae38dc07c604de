// The fast engine against the thread-per-block SystemC model: on randomised configurations and
// scenes (private or shared ROM ports, one port for all lanes up to more than they ask, table
// ROMs with interpolation, every block sequential or pipelined, FIFO depths 1..4, records from
// DRAM, object-stationary rays), both must give the same results and the same cycles, block and
// ROM statistics and FIFO high-water marks, down to the last cycle.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "common/bench.h"
#include "engine/fast_engine.h"
#include "model/top.h"

namespace raycross {
namespace {

Config random_config(std::mt19937& rng) {
  auto pick = [&rng](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  Config c = tb::timing_config();
  c.kpr = pick(1, 9);
  c.fifo_depth = pick(1, 3);
  c.latency.mul = pick(1, 4);
  c.latency.add = pick(1, 3);
  c.latency.div = pick(1, 12);
  c.latency.cmp = pick(1, 3);
  c.rom.latency = pick(1, 3);
  // Private ROMs, or ports shared by the lanes: from one port for all up to more than they ask.
  c.rom.ports = pick(0, 2) == 0 ? 0 : pick(1, c.kpr + 3);
  if (pick(0, 2) == 0) {
    c.rom.values = RomValues::table;
    c.rom.linear = pick(0, 1) == 1;  // two reads per angle and the interpolator's cycles
  }
  c.mtr2.pipelined = pick(0, 1) == 1;
  c.to.pipelined = pick(0, 1) == 1;
  c.cr.timing = pick(0, 1) ? CrTiming::pipelined : CrTiming::sequential;
  c.cross.comparator = pick(0, 1) ? ComparatorKind::tree : ComparatorKind::sequential;
  c.cross.distribution_width = pick(1, 4);
  c.cross.group_overhead = pick(0, 3);
  c.cross.groups_in_flight = pick(0, 3);
  c.cross.d1_latency = pick(0, 5);
  c.prune = pick(0, 1) == 1;  // both the full and the scene-driven architecture
  c.divider.cross_multiply = pick(0, 3) == 0;
  c.fifo_depth = pick(1, 4);
  // Records from DRAM, and object-stationary rays that reuse the lanes' matrices (no ROM reads).
  if (pick(0, 3) == 0) {
    c.memory.kind = MemoryKind::dram;
    c.memory.bandwidth = pick(0, 1) ? 2.0 : 32.0;
    c.memory.latency = pick(0, 40);
    c.memory.max_outstanding = pick(1, 8);
    c.memory.buffer = 1 << 16;
  }
  if (pick(0, 2) == 0) {
    c.dataflow.kind = DataflowKind::object_stationary;
    c.dataflow.ray_batch = pick(1, 4);
  }
  return c;
}

Scene random_scene(std::mt19937& rng) {
  auto pick = [&rng](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  Scene s;
  s.file = "random";
  for (int faces : {6, 7, 9, 14})
    s.prototypes.push_back(tb::padded_box(static_cast<std::size_t>(faces)));
  const int objects = pick(1, 40);
  // Scenes that let elaboration drop blocks: one pose for all (no ROM, no MTR2), and
  // identity poses (no TO either).
  const int kind = pick(0, 2);
  const bool zero_angles = kind >= 1, at_origin = kind == 2;
  for (int i = 0; i < objects; ++i) {
    Object o;
    o.prototype = static_cast<std::uint32_t>(pick(0, 3));
    o.position = {pick(-2, 2) * 0.5, pick(-2, 2) * 0.5, 4.0 + 3.0 * i};
    o.angles_deg = {15.0 * pick(0, 23), 15.0 * pick(0, 23), 15.0 * pick(0, 23)};
    if (zero_angles) o.angles_deg = {0, 0, 0};
    if (at_origin) o.position = {0, 0, 0};
    s.objects.push_back(o);
  }
  const int rays = pick(1, 4);
  for (int r = 0; r < rays; ++r)
    s.rays.push_back(
        {{0.1 * r, 0.05 * r, at_origin ? -20.0 : 0.0}, {0.02 * pick(-2, 2), 0.01 * r, 1}});
  return s;
}

void expect_same_stats(const BlockStats& fast, const BlockStats& threads, const std::string& what) {
  EXPECT_EQ(fast.busy, threads.busy) << what;
  EXPECT_EQ(fast.stall_out, threads.stall_out) << what;
  EXPECT_EQ(fast.wait_rom, threads.wait_rom) << what;
  EXPECT_EQ(fast.items, threads.items) << what;
}

class FastEngine : public ::testing::TestWithParam<int> {};

TEST_P(FastEngine, AgreesWithTheThreadModelCycleForCycle) {
  std::mt19937 rng(static_cast<unsigned>(GetParam()) * 7919u + 1u);
  Config config = random_config(rng);
  const Scene scene = random_scene(rng);
  ASSERT_EQ(fast_engine_unsupported(config, false), "");

  SCOPED_TRACE(::testing::Message()
               << "kpr " << config.kpr << " fifo " << config.fifo_depth << " mtr2p "
               << config.mtr2.pipelined << " top " << config.to.pipelined << " crp "
               << (config.cr.timing == CrTiming::pipelined) << " tree "
               << (config.cross.comparator == ComparatorKind::tree) << " ports " << config.rom.ports
               << " rom_latency " << config.rom.latency << " linear " << config.rom.linear
               << " dram " << (config.memory.kind == MemoryKind::dram) << " bandwidth "
               << config.memory.bandwidth << " memory_latency " << config.memory.latency
               << " outstanding " << config.memory.max_outstanding << " batch "
               << (config.dataflow.kind == DataflowKind::object_stationary
                       ? config.dataflow.ray_batch
                       : 0)
               << " width " << config.cross.distribution_width << " overhead "
               << config.cross.group_overhead << " in_flight " << config.cross.groups_in_flight
               << " objects " << scene.objects.size() << " rays " << scene.rays.size());
  Top top("top", config, scene);
  ASSERT_NO_THROW(top.simulate());
  const Measurements threads = top.measurements();
  const Measurements fast = run_fast_engine(top.context());

  EXPECT_EQ(fast.outcomes.last_cycle, threads.outcomes.last_cycle);
  EXPECT_EQ(fast.outcomes.resolved_at, threads.outcomes.resolved_at);
  EXPECT_EQ(fast.groups, threads.groups);
  // The upper bound that sizes the trace's time axis holds on every configuration.
  EXPECT_LE(threads.outcomes.last_cycle, run_cycle_bound(top.context()));
  ASSERT_EQ(fast.outcomes.results.size(), threads.outcomes.results.size());
  for (std::size_t r = 0; r < fast.outcomes.results.size(); ++r) {
    const NearestHit& a = fast.outcomes.results[r];
    const NearestHit& b = threads.outcomes.results[r];
    EXPECT_EQ(a.hit, b.hit) << r;
    EXPECT_EQ(a.object, b.object) << r;
    EXPECT_EQ(a.face, b.face) << r;
    EXPECT_EQ(a.t, b.t) << r;
    EXPECT_EQ(a.hits, b.hits) << r;
    EXPECT_EQ(a.inside, b.inside) << r;
  }
  expect_same_stats(fast.distributor, threads.distributor, "distributor");
  expect_same_stats(fast.comparator, threads.comparator, "comparator");
  EXPECT_EQ(fast.rom.reads, threads.rom.reads);
  EXPECT_EQ(fast.rom.port_cycles_used, threads.rom.port_cycles_used);
  EXPECT_EQ(fast.rom.wait_cycles, threads.rom.wait_cycles);
  EXPECT_EQ(fast.rom.max_wait, threads.rom.max_wait);
  EXPECT_EQ(fast.fetch.requests, threads.fetch.requests);
  EXPECT_EQ(fast.fetch.bytes_read, threads.fetch.bytes_read);
  EXPECT_EQ(fast.fetch.records, threads.fetch.records);
  EXPECT_EQ(fast.fetch.stall_cycles, threads.fetch.stall_cycles);
  EXPECT_EQ(fast.fetch.last_response, threads.fetch.last_response);
  ASSERT_EQ(fast.lanes.size(), threads.lanes.size());
  for (std::size_t j = 0; j < fast.lanes.size(); ++j) {
    const std::string lane = "lane " + std::to_string(j);
    expect_same_stats(fast.lanes[j].mtr2, threads.lanes[j].mtr2, lane + " mtr2");
    expect_same_stats(fast.lanes[j].to, threads.lanes[j].to, lane + " to");
    expect_same_stats(fast.lanes[j].cr, threads.lanes[j].cr, lane + " cr");
    EXPECT_EQ(fast.lanes[j].job_fifo_high_water, threads.lanes[j].job_fifo_high_water) << lane;
    EXPECT_EQ(fast.lanes[j].matrix_fifo_high_water, threads.lanes[j].matrix_fifo_high_water)
        << lane;
    EXPECT_EQ(fast.lanes[j].local_ray_fifo_high_water, threads.lanes[j].local_ray_fifo_high_water)
        << lane;
    EXPECT_EQ(fast.lanes[j].result_fifo_high_water, threads.lanes[j].result_fifo_high_water)
        << lane;
  }
}

INSTANTIATE_TEST_SUITE_P(RandomConfigurations, FastEngine, ::testing::Range(0, 300));

// A sweep's points share the datapath's crossings (fast_engine.h): the engine fills the table at
// every pair's place, whatever the dataflow's order, and a run on the table is the same run.
class FastEngineSharedCrossings : public ::testing::TestWithParam<int> {};

TEST_P(FastEngineSharedCrossings, AreEveryPairsCrossingAndGiveTheSameRun) {
  std::mt19937 rng(static_cast<unsigned>(GetParam()) * 104729u + 5u);
  const Config config = random_config(rng);
  const Scene scene = random_scene(rng);
  const SinCosRom rom(config.rom);
  const ModelContext ctx(config, scene, rom, simulation_period());
  const Measurements plain = run_fast_engine(ctx);

  std::vector<CrossingRecord> table;
  const Measurements writing = run_fast_engine(ctx, SharedCrossings{nullptr, &table});
  ASSERT_EQ(table.size(), scene.rays.size() * scene.objects.size());
  // Stride 1: every pair against the datapath's arithmetic.
  EXPECT_TRUE(crossings_agree_on_sample(ctx, table.data(), 1));
  const Measurements reading = run_fast_engine(ctx, SharedCrossings{table.data(), nullptr});
  for (const Measurements* m : {&writing, &reading}) {
    EXPECT_EQ(m->outcomes.last_cycle, plain.outcomes.last_cycle);
    EXPECT_EQ(m->outcomes.resolved_at, plain.outcomes.resolved_at);
    ASSERT_EQ(m->outcomes.results.size(), plain.outcomes.results.size());
    for (std::size_t r = 0; r < plain.outcomes.results.size(); ++r) {
      const NearestHit& a = m->outcomes.results[r];
      const NearestHit& b = plain.outcomes.results[r];
      EXPECT_EQ(a.hit, b.hit) << r;
      EXPECT_EQ(a.object, b.object) << r;
      EXPECT_EQ(a.face, b.face) << r;
      EXPECT_EQ(std::memcmp(&a.t, &b.t, sizeof a.t), 0) << r;
      EXPECT_EQ(a.hits, b.hits) << r;
      EXPECT_EQ(a.inside, b.inside) << r;
    }
    expect_same_stats(m->comparator, plain.comparator, "comparator");
  }
}

INSTANTIATE_TEST_SUITE_P(RandomConfigurations, FastEngineSharedCrossings, ::testing::Range(0, 60));

// A table made for another datapath, or damaged, differs from the arithmetic on the sample: the
// first pair, the last object, or any pair of a sampled object.
TEST(FastEngineSharedCrossingsSample, ATableThatDiffersOnASampledPairIsRefused) {
  Config config = tb::timing_config();
  config.kpr = 4;
  Scene scene = tb::cube_row_scene(130, 6, 2);
  // Off the integers, where fp16's t differs from fp64's.
  for (Object& o : scene.objects) o.position.z *= 1.037;
  const SinCosRom rom(config.rom);
  const ModelContext ctx(config, scene, rom, simulation_period());
  std::vector<CrossingRecord> table;
  run_fast_engine(ctx, SharedCrossings{nullptr, &table});
  ASSERT_EQ(table.size(), 260u);
  EXPECT_TRUE(crossings_agree_on_sample(ctx, table.data()));
  const auto refused_with = [&](std::size_t pair, auto&& change) {
    std::vector<CrossingRecord> damaged = table;
    change(damaged[pair]);
    return !crossings_agree_on_sample(ctx, damaged.data());
  };
  const auto later_t = [](CrossingRecord& r) { r.t0 = std::nextafter(r.t0, 1e300); };
  const auto flipped = [](CrossingRecord& r) { r.cross ^= 1; };
  EXPECT_TRUE(refused_with(0, later_t));
  EXPECT_TRUE(refused_with(129, flipped));        // ray 0's last object
  EXPECT_TRUE(refused_with(130 + 61, later_t));   // ray 1, a sampled object
  EXPECT_TRUE(refused_with(130 + 122, flipped));  // ray 1, another
  // A pair off the sample is the engine's to read as it is.
  EXPECT_FALSE(refused_with(1, flipped));
  // Crossings of another datapath: fp16 against fp64.
  Config fp16 = config;
  fp16.set_format(NumberFormat::fp16());
  const ModelContext other(fp16, scene, rom, simulation_period());
  std::vector<CrossingRecord> theirs;
  run_fast_engine(other, SharedCrossings{nullptr, &theirs});
  ASSERT_EQ(theirs.size(), table.size());
  EXPECT_NE(std::memcmp(theirs.data(), table.data(), table.size() * sizeof table[0]), 0);
  EXPECT_FALSE(crossings_agree_on_sample(ctx, theirs.data()));
}

// No objects, no groups: both engines resolve every ray when D1 is done. The fast engine
// answered 0 cycles where the threads deadlocked.
void expect_engines_agree_without_objects(const Config& config) {
  Scene scene = tb::cube_row_scene(0, 6, 4);
  Top top("top", config, scene);
  top.simulate();
  const Measurements threads = top.measurements();
  const Measurements fast = run_fast_engine(top.context());
  const Cycles d1 = static_cast<Cycles>(config.cross.d1_latency);
  EXPECT_EQ(threads.outcomes.last_cycle, d1);
  EXPECT_EQ(fast.outcomes.last_cycle, d1);
  EXPECT_EQ(fast.outcomes.resolved, 4u);
  EXPECT_EQ(fast.outcomes.resolved_at, threads.outcomes.resolved_at);
  EXPECT_EQ(fast.groups, 0u);
  expect_same_stats(fast.distributor, threads.distributor, "distributor");
  expect_same_stats(fast.comparator, threads.comparator, "comparator");
  ASSERT_EQ(fast.lanes.size(), threads.lanes.size());
  for (std::size_t j = 0; j < fast.lanes.size(); ++j)
    expect_same_stats(fast.lanes[j].cr, threads.lanes[j].cr, "cr");
}

TEST(FastEngineEmptyScene, SequentialComparatorAgreesWithTheThreads) {
  Config c = tb::timing_config();
  c.rom.ports = 0;
  c.kpr = 3;
  expect_engines_agree_without_objects(c);
}

TEST(FastEngineEmptyScene, TreeComparatorOneGroupInFlightAgreesWithTheThreads) {
  Config c = tb::timing_config();
  c.rom.ports = 0;
  c.kpr = 5;
  c.prune = true;
  c.cross.comparator = ComparatorKind::tree;
  c.cross.groups_in_flight = 1;
  expect_engines_agree_without_objects(c);
}

TEST(FastEngineSupport, OnlyTracingNeedsThreads) {
  Config c = tb::timing_config();
  for (int ports : {0, 1, 3}) {
    c.rom.ports = ports;
    EXPECT_EQ(fast_engine_unsupported(c, false), "") << ports;
    EXPECT_EQ(fast_engine_unsupported(c, true), "tracing needs the thread engine") << ports;
  }
}

}  // namespace
}  // namespace raycross
