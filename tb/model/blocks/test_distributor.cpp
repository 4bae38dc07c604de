// CROSS's distributor: its timing contract (distributor.h) cycle for cycle. D1 once, then per
// group `group_overhead` and `distribution_width` objects per cycle; in-order dispatch that a
// full lane FIFO stalls; `groups_in_flight` slots freed as groups resolve.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "common/bench.h"
#include "model/blocks/distributor.h"
#include "model/systemc.h"

namespace raycross {
namespace {

// Frees a group slot `resolve` cycles after the group's last object reached its lane (the
// comparator's part, at a fixed pace).
class GroupResolver : public sc_core::sc_module {
 public:
  GroupResolver(sc_core::sc_module_name name, const ModelContext& ctx, sc_core::sc_semaphore& slots,
                Cycles resolve)
      : sc_core::sc_module(name),
        m_ctx(ctx),
        m_slots(slots),
        m_resolve(resolve),
        m_resolved("resolved") {
    RAYCROSS_THREAD(GroupResolver, free_slots);
  }

  // One more object reached its lane. A group's objects all arrive before the next group's
  // (which leave at least a cycle later), so counting them finds each group's last.
  void arrived() {
    const std::uint64_t kpr = static_cast<std::uint64_t>(m_ctx.config.kpr);
    const std::uint64_t objects = m_ctx.scene.objects.size();
    const std::uint64_t in_ray = m_arrived++ % objects;
    if (in_ray + 1 == objects || in_ray % kpr == kpr - 1)
      m_resolved.notify(m_ctx.cycles(m_resolve));
  }

 private:
  void free_slots() {
    for (;;) {
      wait(m_resolved.default_event());
      m_slots.post();
    }
  }

  const ModelContext& m_ctx;
  sc_core::sc_semaphore& m_slots;
  Cycles m_resolve;
  std::uint64_t m_arrived = 0;
  sc_core::sc_event_queue m_resolved;
};

// Reads one lane's jobs from cycle `start` on, at once when they arrive, recording when (and
// telling the resolver, if any).
class LaneReader : public sc_core::sc_module {
 public:
  sc_core::sc_fifo_in<ObjectJob> in;
  std::vector<ObjectJob> items;
  std::vector<Cycles> received_at;

  LaneReader(sc_core::sc_module_name name, const ModelContext& ctx, Cycles start,
             GroupResolver* resolver)
      : sc_core::sc_module(name), in("in"), m_ctx(ctx), m_start(start), m_resolver(resolver) {
    RAYCROSS_THREAD(LaneReader, thread);
  }

 private:
  void thread() {
    if (m_start > 0) wait(m_ctx.until(m_start));
    for (;;) {
      items.push_back(in.read());
      received_at.push_back(m_ctx.now());
      if (m_resolver) m_resolver->arrived();
    }
  }
  const ModelContext& m_ctx;
  Cycles m_start;
  GroupResolver* m_resolver;
};

// The distributor over `objects` cubes and `rays` rays, each lane's FIFO read by a LaneReader
// from its `start` cycle (0 unless given).
struct DistributorHarness {
  DistributorHarness(const Config& c, std::size_t objects, std::size_t rays,
                     std::vector<Cycles> lane_start = {}, Cycles resolve = 0)
      : config(c),
        scene(tb::cube_row_scene(objects, 6, rays)),
        values(config.rom),
        ctx(config, scene, values, tb::period()) {
    if (config.cross.groups_in_flight > 0)
      slots = std::make_unique<sc_core::sc_semaphore>("group_slots", config.cross.groups_in_flight);
    distributor = std::make_unique<Distributor>("distributor", ctx, slots.get());
    if (slots) resolver = std::make_unique<GroupResolver>("resolver", ctx, *slots, resolve);
    for (std::size_t j = 0; j < ctx.plan.lanes; ++j) {
      fifos.push_back(std::make_unique<sc_core::sc_fifo<ObjectJob>>(
          ("fifo_" + std::to_string(j)).c_str(), config.fifo_depth));
      readers.push_back(std::make_unique<LaneReader>(("reader_" + std::to_string(j)).c_str(), ctx,
                                                     j < lane_start.size() ? lane_start[j] : 0,
                                                     resolver.get()));
      distributor->job_out[j](*fifos.back());
      readers.back()->in(*fifos.back());
    }
  }

  void run() { sc_core::sc_start(sc_core::sc_time(100000, sc_core::SC_NS)); }

  std::vector<Cycles> received(std::size_t lane) const { return readers[lane]->received_at; }

  Config config;
  Scene scene;
  SinCosRom values;
  ModelContext ctx;
  std::unique_ptr<sc_core::sc_semaphore> slots;
  std::unique_ptr<Distributor> distributor;
  std::vector<std::unique_ptr<sc_core::sc_fifo<ObjectJob>>> fifos;
  std::vector<std::unique_ptr<LaneReader>> readers;
  std::unique_ptr<GroupResolver> resolver;
};

Config distributor_config(int kpr, int width, int overhead, int d1) {
  Config c = tb::timing_config();
  c.kpr = kpr;
  c.cross.distribution_width = width;
  c.cross.group_overhead = overhead;
  c.cross.d1_latency = d1;
  c.cross.groups_in_flight = 0;
  return c;
}

// ---- by hand ---------------------------------------------------------------------------------

TEST(DistributorModule, D1OnceThenEachGroupsOverheadAndWidthObjectsPerCycle) {
  // 10 objects in groups of 4, 4, 2; two objects per cycle after 3 cycles of overhead.
  DistributorHarness h(distributor_config(4, 2, 3, 5), 10, 2);
  h.run();
  // Ray 0: group 0 leaves at 5 + 3 = 8 (lanes 0, 1) and 9 (lanes 2, 3) and ends at 10; group 1
  // at 13, 14; group 2 (objects 8, 9) at 18, ending at 19. Ray 1 repeats from 19.
  EXPECT_EQ(h.received(0), (std::vector<Cycles>{8, 13, 18, 22, 27, 32}));
  EXPECT_EQ(h.received(1), (std::vector<Cycles>{8, 13, 18, 22, 27, 32}));
  EXPECT_EQ(h.received(2), (std::vector<Cycles>{9, 14, 23, 28}));
  EXPECT_EQ(h.received(3), (std::vector<Cycles>{9, 14, 23, 28}));
  // D1 5, six groups of 3 overhead cycles, and 2 + 2 + 1 dispatch cycles per ray.
  EXPECT_EQ(h.distributor->stats.busy, 5u + 6 * 3 + 2 * (2 + 2 + 1));
  EXPECT_EQ(h.distributor->stats.stall_out, 0u);
  EXPECT_EQ(h.distributor->stats.items, 20u);
  EXPECT_EQ(h.distributor->groups, 3u);
  // Object j of each group goes to lane j, ray after ray, with the global group number.
  const std::vector<ObjectJob>& lane1 = h.readers[1]->items;
  ASSERT_EQ(lane1.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(lane1[k].ray, k / 3) << k;
    EXPECT_EQ(lane1[k].object, 1 + 4 * (k % 3)) << k;
    EXPECT_EQ(lane1[k].group, k) << k;
  }
}

TEST(DistributorModule, AFullLaneFifoStallsTheDispatchInOrder) {
  // FIFOs of one: lane 1 still holds object 1 when object 5 comes, until its reader starts at
  // cycle 10. Objects 6 and 7 wait behind it; 6 leaves with 5 (the count of the cycle restarts
  // when an object leaves late), 7 one cycle after.
  Config c = distributor_config(4, 2, 0, 0);
  c.fifo_depth = 1;
  DistributorHarness h(c, 8, 1, {0, 10, 0, 0});
  h.run();
  EXPECT_EQ(h.received(0), (std::vector<Cycles>{0, 2}));
  EXPECT_EQ(h.received(1), (std::vector<Cycles>{10, 10}));
  EXPECT_EQ(h.received(2), (std::vector<Cycles>{1, 10}));
  EXPECT_EQ(h.received(3), (std::vector<Cycles>{1, 11}));
  EXPECT_EQ(h.distributor->stats.stall_out, 10u - 2);
  EXPECT_EQ(h.distributor->stats.busy, 2u + 2);  // each group's two dispatch cycles
  EXPECT_EQ(h.distributor->stats.items, 8u);
}

TEST(DistributorModule, OneGroupInFlightWaitsForEachGroupToResolve) {
  // Groups of two in one cycle after 1 cycle of overhead; each resolves 5 cycles after its
  // objects arrive. Group 0 leaves at D1 2 + 1 = 3 and resolves at 8; group 1 waits from 4 to 8,
  // leaves at 9 and resolves at 14; group 2 waits from 10 to 14 and leaves at 15.
  Config c = distributor_config(2, 2, 1, 2);
  c.cross.groups_in_flight = 1;
  DistributorHarness h(c, 6, 1, {}, 5);
  h.run();
  EXPECT_EQ(h.received(0), (std::vector<Cycles>{3, 9, 15}));
  EXPECT_EQ(h.received(1), (std::vector<Cycles>{3, 9, 15}));
  EXPECT_EQ(h.distributor->stats.stall_out, 4u + 4);
  EXPECT_EQ(h.distributor->stats.busy, 2u + 3 * (1 + 1));
}

TEST(DistributorModule, TwoGroupsInFlightOverlapOneGroup) {
  // Group 1 starts at once (4, leaving at 5); group 2 waits from 6 for group 0's slot, freed
  // at 8, and leaves at 9.
  Config c = distributor_config(2, 2, 1, 2);
  c.cross.groups_in_flight = 2;
  DistributorHarness h(c, 6, 1, {}, 5);
  h.run();
  EXPECT_EQ(h.received(0), (std::vector<Cycles>{3, 5, 9}));
  EXPECT_EQ(h.received(1), (std::vector<Cycles>{3, 5, 9}));
  EXPECT_EQ(h.distributor->stats.stall_out, 2u);
  EXPECT_EQ(h.distributor->stats.busy, 2u + 3 * (1 + 1));
}

// ---- the closed form over configurations -----------------------------------------------------

struct Shape {
  const char* name;
  int kpr, width, overhead, d1;
  std::size_t objects, rays;
};

std::ostream& operator<<(std::ostream& os, const Shape& s) { return os << s.name; }

class DistributorClosedForm : public ::testing::TestWithParam<Shape> {};

// Without back-pressure or slots: object j of a group leaves floor(j / width) cycles after the
// group's overhead, and a group of n takes overhead + ceil(n / width) cycles, after D1 once.
TEST_P(DistributorClosedForm, EveryObjectLeavesWhenTheContractSays) {
  const Shape& s = GetParam();
  Config c = distributor_config(s.kpr, s.width, s.overhead, s.d1);
  c.fifo_depth = 1;  // readers never fall behind, so even the smallest FIFO never fills
  DistributorHarness h(c, s.objects, s.rays);
  h.run();
  const std::uint64_t kpr = static_cast<std::uint64_t>(s.kpr);
  const std::uint64_t width = static_cast<std::uint64_t>(s.width);
  std::vector<std::vector<Cycles>> expected(static_cast<std::size_t>(s.kpr));
  Cycles t = static_cast<Cycles>(s.d1);
  for (std::size_t r = 0; r < s.rays; ++r)
    for (std::uint64_t first = 0; first < s.objects; first += kpr) {
      const std::uint64_t n = std::min<std::uint64_t>(kpr, s.objects - first);
      t += static_cast<Cycles>(s.overhead);
      for (std::uint64_t j = 0; j < n; ++j) expected[j].push_back(t + j / width);
      t += (n + width - 1) / width;
    }
  for (std::size_t j = 0; j < expected.size(); ++j) EXPECT_EQ(h.received(j), expected[j]) << j;
  EXPECT_EQ(h.distributor->stats.busy, t);
  EXPECT_EQ(h.distributor->stats.stall_out, 0u);
  EXPECT_EQ(h.distributor->stats.items, s.objects * s.rays);
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, DistributorClosedForm,
    ::testing::Values(Shape{"TwoPerCycleWithOverhead", 4, 2, 3, 5, 10, 2},
                      Shape{"OnePerCycleFewerObjectsThanLanes", 8, 1, 0, 0, 5, 1},
                      Shape{"WholeGroupInOneCycle", 3, 8, 2, 1, 7, 3},
                      Shape{"WidthNotDividingKpr", 5, 2, 0, 0, 13, 2},
                      Shape{"NoD1NoOverheadOneLane", 1, 1, 0, 0, 4, 2}),
    [](const ::testing::TestParamInfo<Shape>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace raycross
