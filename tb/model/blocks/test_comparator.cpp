// CROSS's comparator: nearest-hit rules (kernel) and the sequential and tree timings, fed by
// one source per lane.
#include "common/bench.h"
#include "model/blocks/comparator.h"

namespace raycross {
namespace {

CrResult hit(double t, int face = 0) {
  CrResult r;
  r.cross = true;
  r.t0 = t;
  r.gin = face;
  return r;
}

TEST(ComparatorKernel, KeepsTheSmallestT) {
  NearestHit best;
  offer(best, 0, hit(5));
  offer(best, 1, hit(3, 2));
  offer(best, 2, hit(4));
  EXPECT_TRUE(best.hit);
  EXPECT_EQ(best.object, 1);
  EXPECT_EQ(best.face, 2);
  EXPECT_EQ(best.t, 3.0);
  EXPECT_EQ(best.hits, 3u);
}

TEST(ComparatorKernel, EqualTKeepsTheLowestIndex) {
  NearestHit best;
  offer(best, 4, hit(2));
  offer(best, 5, hit(2));
  EXPECT_EQ(best.object, 4);
  NearestHit later;
  offer(later, 9, hit(2));
  merge_later(best, later);
  EXPECT_EQ(best.object, 4);
  EXPECT_EQ(best.hits, 3u);
}

TEST(ComparatorKernel, MissesAndInsideAreCountedButNeverWin) {
  NearestHit best;
  CrResult inside;
  inside.inside = true;
  offer(best, 0, inside);
  offer(best, 1, CrResult{});
  EXPECT_FALSE(best.hit);
  EXPECT_EQ(best.object, -1);
  EXPECT_EQ(best.inside, 1u);
  EXPECT_EQ(best.hits, 0u);
  offer(best, 2, hit(0.0));
  EXPECT_EQ(best.object, 2);
}

TEST(ComparatorKernel, GroupCount) {
  EXPECT_EQ(group_count(10, 4), 3u);
  EXPECT_EQ(group_count(12, 4), 3u);
  EXPECT_EQ(group_count(3, 8), 1u);
  EXPECT_EQ(group_count(5000000, 512), 9766u);
  EXPECT_EQ(group_count(1, 1), 1u);
}

// --- SystemC module ----------------------------------------------------------------------

struct ComparatorHarness {
  ComparatorHarness(int kpr, ComparatorKind kind, std::size_t objects, int cmp,
                    unsigned max_gap = 0) {
    config.kpr = kpr;
    config.latency.cmp = cmp;
    config.cross.comparator = kind;
    scene = tb::cube_row_scene(objects);
    ctx = std::make_unique<ModelContext>(config, scene, values, tb::period());
    outcomes.results.resize(1);
    outcomes.resolved_at.resize(1);
    comparator = std::make_unique<Comparator>("comparator", *ctx, nullptr, outcomes);
    for (int j = 0; j < kpr; ++j) {
      std::vector<ObjectResult> items;
      for (std::size_t o = static_cast<std::size_t>(j); o < objects;
           o += static_cast<std::size_t>(kpr)) {
        // Object 5 and object 2 tie at t = 1; every other object is farther or a miss.
        ObjectResult r;
        r.job = {0, static_cast<std::uint32_t>(o), 0};
        if (o == 2 || o == 5)
          r.result = hit(1.0, static_cast<int>(o));
        else if (o % 3 == 0)
          r.result = hit(10.0 + static_cast<double>(o));
        items.push_back(r);
      }
      fifos.push_back(std::make_unique<sc_core::sc_fifo<ObjectResult>>(1));
      // Without gaps every result is available at once and the comparator's pace alone sets
      // the timing; with gaps each lane delivers late by its own random amounts.
      sources.push_back(std::make_unique<tb::Source<ObjectResult>>(
          ("src_" + std::to_string(j)).c_str(), *ctx, items,
          tb::Pacer(static_cast<unsigned>(j) + 1, max_gap)));
      sources.back()->out(*fifos.back());
      comparator->result_in[static_cast<std::size_t>(j)](*fifos.back());
    }
  }
  Config config = tb::timing_config();
  Scene scene;
  SinCosRom values{config.rom};
  std::unique_ptr<ModelContext> ctx;
  RayOutcomes outcomes;
  std::unique_ptr<Comparator> comparator;
  std::vector<std::unique_ptr<sc_core::sc_fifo<ObjectResult>>> fifos;
  std::vector<std::unique_ptr<tb::Source<ObjectResult>>> sources;
};

void expect_nearest(const RayOutcomes& o, std::size_t objects) {
  ASSERT_EQ(o.resolved, 1u);
  EXPECT_TRUE(o.results[0].hit);
  EXPECT_EQ(o.results[0].object, 2);  // ties with object 5, lower index wins
  EXPECT_EQ(o.results[0].face, 2);
  std::uint64_t hits = 0;
  for (std::size_t i = 0; i < objects; ++i) hits += (i == 2 || i == 5 || i % 3 == 0) ? 1 : 0;
  EXPECT_EQ(o.results[0].hits, hits);
}

TEST(ComparatorModule, SequentialTakesOneCompareLatencyPerResult) {
  ComparatorHarness h(4, ComparatorKind::sequential, 12, 3);
  sc_core::sc_start(sc_core::sc_time(1000, sc_core::SC_NS));
  expect_nearest(h.outcomes, 12);
  EXPECT_EQ(h.outcomes.last_cycle, 12u * 3);
  EXPECT_EQ(h.comparator->stats.busy, 36u);
  EXPECT_EQ(h.comparator->stats.items, 12u);
}

TEST(ComparatorModule, SequentialHandlesAPartialLastGroup) {
  ComparatorHarness h(4, ComparatorKind::sequential, 10, 1);
  sc_core::sc_start(sc_core::sc_time(1000, sc_core::SC_NS));
  expect_nearest(h.outcomes, 10);
  EXPECT_EQ(h.outcomes.last_cycle, 10u);
}

TEST(ComparatorModule, TreeResolvesOneGroupPerCycleAfterItsDepth) {
  ComparatorHarness h(4, ComparatorKind::tree, 12, 2);
  sc_core::sc_start(sc_core::sc_time(1000, sc_core::SC_NS));
  expect_nearest(h.outcomes, 12);
  // Groups enter at cycles 0, 1, 2; depth (ceil(log2 4) + 1) * 2 = 6.
  EXPECT_EQ(h.outcomes.last_cycle, 2u + 6);
  EXPECT_EQ(h.comparator->stats.busy, 3u);
}

TEST(ComparatorModule, TreeOverSevenLanesUsesThreeLevelsPlusTheMerge) {
  ComparatorHarness h(7, ComparatorKind::tree, 7, 1);
  sc_core::sc_start(sc_core::sc_time(1000, sc_core::SC_NS));
  expect_nearest(h.outcomes, 7);
  EXPECT_EQ(h.outcomes.last_cycle, 4u);
}

class ComparatorPacing : public ::testing::TestWithParam<ComparatorKind> {};

TEST_P(ComparatorPacing, LateLanesChangeOnlyTiming) {
  ComparatorHarness h(4, GetParam(), 23, 1, 40);
  sc_core::sc_start(sc_core::sc_time(100000, sc_core::SC_NS));
  expect_nearest(h.outcomes, 23);
  // The ray resolves no earlier than the last result arrives plus one compare.
  std::uint64_t last_sent = 0;
  for (const auto& src : h.sources) last_sent = std::max(last_sent, src->sent_at.back());
  EXPECT_GE(h.outcomes.last_cycle, last_sent + 1);
  EXPECT_GT(h.outcomes.last_cycle, 23u);
}

INSTANTIATE_TEST_SUITE_P(Kinds, ComparatorPacing,
                         ::testing::Values(ComparatorKind::sequential, ComparatorKind::tree),
                         [](const auto& info) {
                           return info.param == ComparatorKind::tree ? "tree" : "sequential";
                         });

}  // namespace
}  // namespace raycross
