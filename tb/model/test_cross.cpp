// Block CROSS with its lanes, end to end through Top: total cycles against the closed forms the
// timing configuration implies, and results against the reference model.
#include "architecture/bottleneck.h"
#include "common/bench.h"
#include "engine/fast_engine.h"
#include "model/top.h"
#include "reference/reference.h"

namespace raycross {
namespace {

// Latencies of timing_config(): MTR2 = ROM 2 + (2*3 + 2) = 10, TO = 2 + 7 = 9,
// CR face = 7 + 2 + 7 + 1 = 17.
constexpr std::uint64_t kD1 = 5, kMtr2 = 10, kTo = 9, kFace = 17;

Config closed_form_config() {
  Config c = tb::timing_config();
  c.rom.ports = 0;  // private ROMs: no contention in the closed forms
  return c;
}

std::uint64_t run_cycles(const Config& config, const Scene& scene) {
  Top top("top", config, scene);
  top.simulate();
  const SinCosRom rom(config.rom);
  const std::vector<NearestHit> expected = ReferenceModel(scene, rom).trace_all();
  const auto& got = top.outcomes().results;
  EXPECT_EQ(got.size(), expected.size());
  for (std::size_t r = 0; r < got.size() && r < expected.size(); ++r) {
    EXPECT_EQ(got[r].hit, expected[r].hit) << "ray " << r;
    EXPECT_EQ(got[r].object, expected[r].object) << "ray " << r;
    EXPECT_EQ(got[r].face, expected[r].face) << "ray " << r;
    EXPECT_EQ(got[r].t, expected[r].t) << "ray " << r;
    EXPECT_EQ(got[r].hits, expected[r].hits) << "ray " << r;
  }
  return top.outcomes().last_cycle;
}

TEST(CrossClosedForm, OneLaneIsLimitedBySequentialCr) {
  Config c = closed_form_config();
  const Scene s = tb::cube_row_scene(7);
  const std::uint64_t l_cr = 6 * kFace + 1;
  EXPECT_EQ(run_cycles(c, s), kD1 + kMtr2 + kTo + 7 * l_cr + 1);
}

TEST(CrossClosedForm, OneLaneSeveralRaysStreamThroughCr) {
  Config c = closed_form_config();
  const Scene s = tb::cube_row_scene(5, 6, 3);
  const std::uint64_t l_cr = 6 * kFace + 1;
  EXPECT_EQ(run_cycles(c, s), kD1 + kMtr2 + kTo + 3 * 5 * l_cr + 1);
}

TEST(CrossClosedForm, ObjectsAMultipleOfKprShareTheCrTimeOverLanes) {
  Config c = closed_form_config();
  c.kpr = 4;
  const Scene s = tb::cube_row_scene(12, 8);
  const std::uint64_t l_cr = 8 * kFace + 1;
  // Lane j starts one cycle after lane j-1; the comparator keeps pace (kpr * cmp <= l_cr).
  EXPECT_EQ(run_cycles(c, s), kD1 + (4 - 1) + kMtr2 + kTo + (12 / 4) * l_cr + 1);
}

TEST(CrossClosedForm, MoreLanesThanObjectsUsesOneGroup) {
  Config c = closed_form_config();
  c.kpr = 16;
  const Scene s = tb::cube_row_scene(5);
  const std::uint64_t l_cr = 6 * kFace + 1;
  EXPECT_EQ(run_cycles(c, s), kD1 + (5 - 1) + kMtr2 + kTo + l_cr + 1);
}

TEST(CrossClosedForm, PipelinedCrBehindSequentialMtr2IsLimitedByMtr2) {
  Config c = closed_form_config();
  c.cr.timing = CrTiming::pipelined;
  const Scene s = tb::cube_row_scene(6);
  const std::uint64_t l_crp = kFace + (6 - 1) + 1;
  EXPECT_EQ(run_cycles(c, s), kD1 + 6 * kMtr2 + kTo + l_crp + 1);
}

TEST(CrossClosedForm, FullyPipelinedLaneIsLimitedByCrInterval) {
  Config c = closed_form_config();
  c.cr.timing = CrTiming::pipelined;
  c.mtr2.pipelined = true;
  c.to.pipelined = true;
  const std::size_t k = 9;
  const Scene s = tb::cube_row_scene(k);
  const std::uint64_t l_crp = kFace + (6 - 1) + 1;
  EXPECT_EQ(run_cycles(c, s), kD1 + kMtr2 + kTo + (k - 1) * 6 + l_crp + 1);
}

TEST(CrossClosedForm, OneGroupInFlightSerialisesGroups) {
  Config c = closed_form_config();
  c.kpr = 4;
  c.latency.cmp = 2;  // also changes the CR face latency
  c.cross.groups_in_flight = 1;
  c.cross.group_overhead = 3;
  const Scene s = tb::cube_row_scene(12, 6, 2);
  const std::uint64_t face = 7 + 2 + 7 + 2;
  const std::uint64_t lane = kMtr2 + kTo + 6 * face + 2;
  // Per group: overhead, the lane latency, then kpr compares of 2 cycles.
  EXPECT_EQ(run_cycles(c, s), kD1 + 2 * 3 * (3 + lane + 4 * 2));
}

TEST(CrossClosedForm, OneGroupInFlightWithPartialLastGroup) {
  Config c = closed_form_config();
  c.kpr = 4;
  c.cross.groups_in_flight = 1;
  const Scene s = tb::cube_row_scene(10);  // groups of 4, 4, 2
  const std::uint64_t lane = kMtr2 + kTo + 6 * kFace + 1;
  EXPECT_EQ(run_cycles(c, s), kD1 + 2 * (lane + 4) + (lane + 2));
}

TEST(CrossClosedForm, WideDistributionDoesNotChangeOneGroupInFlight) {
  Config c = closed_form_config();
  c.kpr = 4;
  c.cross.groups_in_flight = 1;
  c.cross.distribution_width = 4;
  const Scene s = tb::cube_row_scene(8);
  const std::uint64_t lane = kMtr2 + kTo + 6 * kFace + 1;
  EXPECT_EQ(run_cycles(c, s), kD1 + 2 * (lane + 4));
}

TEST(CrossClosedForm, TreeComparatorAddsItsDepthOnce) {
  Config c = closed_form_config();
  c.kpr = 4;
  c.cross.comparator = ComparatorKind::tree;
  c.cross.groups_in_flight = 1;
  const Scene s = tb::cube_row_scene(8);
  const std::uint64_t lane = kMtr2 + kTo + 6 * kFace + 1;
  // The tree starts when lane 3's result arrives (3 cycles after lane 0's) and takes
  // (ceil(log2 4) + 1) * cmp = 3 cycles.
  EXPECT_EQ(run_cycles(c, s), kD1 + 2 * (3 + lane + 3));
}

TEST(CrossClosedForm, DistributionBoundWhenLanesAreFast) {
  // Pipelined lanes with a wide kpr: the distributor's one object per cycle is the limit.
  Config c = closed_form_config();
  c.kpr = 8;
  c.cr.timing = CrTiming::pipelined;
  c.mtr2.pipelined = true;
  c.to.pipelined = true;
  c.cross.comparator = ComparatorKind::tree;
  const std::size_t k = 64;
  const Scene s = tb::cube_row_scene(k);
  const std::uint64_t l_crp = kFace + (6 - 1) + 1;
  // Object i leaves the distributor at d1 + i; the last (lane 7 of group 7) completes its lane
  // latency, then the tree (3 + 1 levels).
  EXPECT_EQ(run_cycles(c, s), kD1 + (k - 1) + kMtr2 + kTo + l_crp + 4);
}

TEST(CrossFifos, FillLevelsReturnToZeroAndHighWaterMarksShowTheBottleneck) {
  Config c = closed_form_config();
  c.kpr = 2;
  const Scene s = tb::cube_row_scene(12);
  Top top("top", c, s);
  top.simulate();
  const Measurements fast = run_fast_engine(top.context());
  ASSERT_EQ(fast.lanes.size(), top.cross.lanes.size());
  for (std::size_t j = 0; j < top.cross.lanes.size(); ++j) {
    const Lane& lane = top.cross.lanes[j];
    // CR is the slowest block: everything in front of it fills up, nothing behind it does.
    EXPECT_EQ(lane.job_fifo.high_water(), 2);
    EXPECT_EQ(lane.matrix_fifo->high_water(), 2);
    EXPECT_EQ(lane.local_ray_fifo->high_water(), 2);
    EXPECT_EQ(lane.result_fifo.high_water(), 1);
    EXPECT_EQ(lane.job_fifo.fill() + lane.matrix_fifo->fill() + lane.local_ray_fifo->fill() +
                  lane.result_fifo.fill(),
              0);
    EXPECT_EQ(lane.cr->stats.items, 6u);
    EXPECT_EQ(lane.cr->stats.busy, 6u * (6 * kFace + 1));
    // Six objects per lane: CR holds one, TO one (stalled), the FIFOs between them four, so
    // MTR2 never waits for space. TO's object 3 finds the FIFO to CR full (objects 1 and 2)
    // until CR takes object 1, l_cr after object 0, which TO finished 3 MTR2 latencies earlier
    // than object 3; each later object then waits l_cr less its own TO latency.
    const std::uint64_t l_cr = 6 * kFace + 1;
    EXPECT_EQ(lane.to->stats.stall_out, (l_cr - 3 * kMtr2) + 2 * (l_cr - kTo)) << j;
    EXPECT_EQ(lane.to->stats.stall_out, fast.lanes[j].to.stall_out) << j;
    EXPECT_EQ(lane.mtr2->stats.stall_out, 0u);
    EXPECT_EQ(fast.lanes[j].mtr2.stall_out, 0u);
  }
}

// Untraced lanes read ahead of the kernel's time (lane_block.h), and so does the comparator
// without group slots: the kernel's time stays at D1's latency while the lanes' cycles run to
// the end, in a few delta cycles, with the threads' cycles, statistics and results those of the
// fast engine and the reference model. With shared ROM ports as well (rom.h).
struct KernelRun {
  Cycles end = 0, kernel_end = 0;
  std::uint64_t deltas = 0;
};

KernelRun run_untraced_lanes(int rom_ports) {
  Config c = closed_form_config();
  c.rom.ports = rom_ports;
  c.kpr = 4;
  c.cross.groups_in_flight = 0;
  const Scene s = tb::cube_row_scene(40);
  const std::uint64_t deltas_before = sc_core::sc_delta_count();
  Top top("top", c, s);
  top.simulate();
  KernelRun run;
  run.deltas = sc_core::sc_delta_count() - deltas_before;
  run.end = top.outcomes().last_cycle;
  run.kernel_end = top.context().now();
  const Measurements fast = run_fast_engine(top.context());
  EXPECT_EQ(run.end, fast.outcomes.last_cycle);
  for (std::size_t j = 0; j < top.cross.lanes.size(); ++j) {
    EXPECT_EQ(top.cross.lanes[j].cr->stats.busy, fast.lanes[j].cr.busy);
    EXPECT_EQ(top.cross.lanes[j].to->stats.stall_out, fast.lanes[j].to.stall_out);
    EXPECT_EQ(top.cross.lanes[j].local_ray_fifo->high_water(),
              fast.lanes[j].local_ray_fifo_high_water);
  }
  const SinCosRom rom(c.rom);
  const std::vector<NearestHit> expected = ReferenceModel(s, rom).trace_all();
  EXPECT_EQ(top.outcomes().results.size(), expected.size());
  for (std::size_t r = 0; r < expected.size() && r < top.outcomes().results.size(); ++r) {
    EXPECT_EQ(top.outcomes().results[r].object, expected[r].object);
    EXPECT_EQ(top.outcomes().results[r].hits, expected[r].hits);
  }
  return run;
}

TEST(CrossKernel, UntracedLanesOfPrivateRomsRunAheadOfTheKernel) {
  const KernelRun run = run_untraced_lanes(0);
  EXPECT_EQ(run.kernel_end, kD1) << "end " << run.end;
  EXPECT_GT(run.end, 10 * kD1);
  EXPECT_LT(run.deltas, 10u);
}

// The ROM books the requests asked ahead in batches of the cycles before the earliest one's
// MTR2 latency is over, a delta cycle each: the kernel's time does not move either.
TEST(CrossKernel, UntracedLanesOfSharedRomPortsRunAheadOfTheKernel) {
  const KernelRun run = run_untraced_lanes(3);
  EXPECT_EQ(run.kernel_end, kD1) << "end " << run.end;
  EXPECT_GT(run.end, 10 * kD1);
  EXPECT_LT(run.deltas, 40u);  // fewer than one an object
}

TEST(CrossRom, SharedPortsDelayContendingLanes) {
  // One shared port: a group of 4 dispatched in one cycle needs 12 reads, one per cycle.
  Config c = closed_form_config();
  c.kpr = 4;
  c.rom.ports = 1;
  c.cross.groups_in_flight = 1;
  c.cross.distribution_width = 4;
  const Scene s = tb::cube_row_scene(4);
  Top top("top", c, s);
  top.simulate();
  EXPECT_EQ(top.rom->stats.reads, 12u);
  // Waits 0+1+2 (first lane) ... 9+10+11 (last lane) = 66.
  EXPECT_EQ(top.rom->stats.wait_cycles, 66u);
  const std::uint64_t lane_tail = kTo + 6 * kFace + 1;
  // The last lane's data arrives at d1 + 11 + rom latency; results then reach the comparator
  // in lane order, 3 cycles apart, the last compare ending one cycle after it.
  EXPECT_EQ(top.outcomes().last_cycle, kD1 + 11 + 2 + 8 + lane_tail + 1);
}

TEST(CrossRom, WaitingForPortsIsNotBusy) {
  // The contention above: lane j's three reads are granted in cycles 3j .. 3j + 2 after the
  // request, so MTR2 waits 3j + 2 cycles for its ports and then works its latency of 10.
  Config c = closed_form_config();
  c.kpr = 4;
  c.rom.ports = 1;
  c.cross.groups_in_flight = 1;
  c.cross.distribution_width = 4;
  const Scene s = tb::cube_row_scene(4);
  Top top("top", c, s);
  top.simulate();
  const std::uint64_t cycles = top.outcomes().last_cycle;
  for (std::size_t j = 0; j < 4; ++j) {
    const BlockStats& m = top.cross.lanes[j].mtr2->stats;
    EXPECT_EQ(m.busy, kMtr2) << j;  // was 12, 15, 18, 21: the wait counted as work
    EXPECT_EQ(m.wait_rom, 3 * j + 2) << j;
    EXPECT_EQ(m.busy + m.wait_rom + m.stall_out + m.stall_in(cycles), cycles) << j;
    EXPECT_EQ(top.cross.lanes[j].to->stats.wait_rom, 0u);
  }
  EXPECT_LE(cycles, run_cycle_bound(top.context()));
}

// A scene without objects: no group, every ray a miss once D1 has found K_gr = 0, so
// T = D1 (the closed form of one group in flight with no groups). Used to deadlock.
void expect_empty_scene_resolves_after_d1(const Config& c) {
  const Scene s = tb::cube_row_scene(0, 6, 3);
  Top top("top", c, s);
  top.simulate();
  EXPECT_EQ(top.cross.distributor.groups, 0u);
  EXPECT_EQ(top.outcomes().last_cycle, static_cast<std::uint64_t>(c.cross.d1_latency));
  EXPECT_EQ(top.outcomes().resolved_at,
            std::vector<Cycles>(3, static_cast<Cycles>(c.cross.d1_latency)));
  for (const NearestHit& h : top.outcomes().results) {
    EXPECT_FALSE(h.hit);
    EXPECT_EQ(h.object, -1);
    EXPECT_EQ(h.hits, 0u);
  }
  EXPECT_EQ(top.cross.distributor.stats.busy, static_cast<std::uint64_t>(c.cross.d1_latency));
  EXPECT_EQ(top.cross.comparator.stats.items, 0u);
}

TEST(CrossEmptyScene, SequentialComparatorResolvesEveryRayAfterD1) {
  expect_empty_scene_resolves_after_d1(closed_form_config());
}

TEST(CrossEmptyScene, TreeComparatorWithOneGroupInFlightResolvesEveryRayAfterD1) {
  Config c = closed_form_config();
  c.kpr = 4;
  c.cross.comparator = ComparatorKind::tree;
  c.cross.groups_in_flight = 1;
  c.rom.ports = 3;  // the shared ROM is built (no pruning) and never asked
  expect_empty_scene_resolves_after_d1(c);
}

TEST(CrossEmptyScene, WithoutD1LatencyEveryRayIsResolvedAtCycleZero) {
  Config c = closed_form_config();
  c.cross.d1_latency = 0;
  c.prune = true;
  expect_empty_scene_resolves_after_d1(c);
}

// Every resource bound is a true lower bound, and the named limit is the one expected.
void expect_bottleneck(const Config& c, const Scene& s, const std::string& resource,
                       double min_utilisation) {
  Top top("top", c, s);
  top.simulate();
  const std::uint64_t cycles = top.outcomes().last_cycle;
  const std::vector<ResourceBound> bounds = resource_bounds(c, s, top.context().timing);
  for (const ResourceBound& b : bounds) EXPECT_LE(b.cycles, cycles) << b.resource;
  EXPECT_LE(cycles, run_cycle_bound(top.context()));  // and the upper bound above them
  const ResourceBound& limit = limiting(bounds);
  EXPECT_EQ(limit.resource, resource);
  EXPECT_GE(static_cast<double>(limit.cycles) / static_cast<double>(cycles), min_utilisation);
}

TEST(CrossBottleneck, SequentialCrLimitsOneLane) {
  expect_bottleneck(closed_form_config(), tb::cube_row_scene(20), "lane CR", 0.98);
}

TEST(CrossBottleneck, DistributorLimitsFastLanes) {
  Config c = closed_form_config();
  c.kpr = 8;
  c.cr.timing = CrTiming::pipelined;
  c.mtr2.pipelined = true;
  c.to.pipelined = true;
  c.cross.comparator = ComparatorKind::tree;
  expect_bottleneck(c, tb::cube_row_scene(400), "distributor", 0.85);
}

TEST(CrossBottleneck, OneGroupInFlightIsGroupSerialisation) {
  Config c = closed_form_config();
  c.kpr = 4;
  c.cross.groups_in_flight = 1;
  const Scene s = tb::cube_row_scene(12);
  expect_bottleneck(c, s, "group serialisation", 0.97);
}

TEST(CrossBottleneck, OneSharedRomPortLimitsWideDistribution) {
  Config c = closed_form_config();
  c.kpr = 16;
  c.rom.ports = 1;
  c.cr.timing = CrTiming::pipelined;
  c.mtr2.pipelined = true;
  c.to.pipelined = true;
  c.cross.distribution_width = 16;
  c.cross.comparator = ComparatorKind::tree;
  expect_bottleneck(c, tb::cube_row_scene(256), "ROM ports", 0.9);
}

TEST(CrossBottleneck, SequentialComparatorLimitsWhenComparesAreSlow) {
  Config c = closed_form_config();
  c.kpr = 16;
  c.latency.cmp = 40;
  expect_bottleneck(c, tb::cube_row_scene(256), "comparator", 0.95);
}

TEST(CrossResults, NearestObjectWinsAndHitsAreCounted) {
  Config c = closed_form_config();
  c.kpr = 3;
  const Scene s = tb::cube_row_scene(8, 6, 4);  // every ray runs through all 8 cubes
  Top top("top", c, s);
  top.simulate();
  ASSERT_EQ(top.outcomes().results.size(), 4u);
  for (const NearestHit& h : top.outcomes().results) {
    EXPECT_TRUE(h.hit);
    EXPECT_EQ(h.object, 0);
    EXPECT_EQ(h.face, 5);  // -z
    EXPECT_EQ(h.t, 9.0);
    EXPECT_EQ(h.hits, 8u);
  }
}

}  // namespace
}  // namespace raycross
