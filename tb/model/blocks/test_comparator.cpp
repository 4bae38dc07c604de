// CROSS's comparator: nearest-hit rules (arithmetic core) and the sequential and tree timings, fed
// by one source per lane.
#include "common/bench.h"
#include "model/blocks/comparator.h"

namespace raycross {
namespace {

Crossing hit(double t, int face = 0) {
  Crossing r;
  r.cross = true;
  r.t0 = t;
  r.gin = face;
  return r;
}

TEST(ComparatorCore, KeepsTheSmallestT) {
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

TEST(ComparatorCore, EqualTKeepsTheLowestIndex) {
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

TEST(ComparatorCore, MissesAndInsideAreCountedButNeverWin) {
  NearestHit best;
  Crossing inside;
  inside.inside = true;
  offer(best, 0, inside);
  offer(best, 1, Crossing{});
  EXPECT_FALSE(best.hit);
  EXPECT_EQ(best.object, -1);
  EXPECT_EQ(best.inside, 1u);
  EXPECT_EQ(best.hits, 0u);
  offer(best, 2, hit(0.0));
  EXPECT_EQ(best.object, 2);
}

TEST(ComparatorCore, GroupCount) {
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
      std::vector<CrossingJob> items;
      for (std::size_t o = static_cast<std::size_t>(j); o < objects;
           o += static_cast<std::size_t>(kpr)) {
        // Object 5 and object 2 tie at t = 1; every other object is farther or a miss.
        CrossingJob r;
        r.job = {0, static_cast<std::uint32_t>(o), 0};
        if (o == 2 || o == 5)
          r.result = hit(1.0, static_cast<int>(o));
        else if (o % 3 == 0)
          r.result = hit(10.0 + static_cast<double>(o));
        items.push_back(r);
      }
      fifos.push_back(std::make_unique<sc_core::sc_fifo<CrossingJob>>(1));
      // Without gaps every result is available at once and the comparator's pace alone sets
      // the timing; with gaps each lane delivers late by its own random amounts.
      sources.push_back(std::make_unique<tb::Source<CrossingJob>>(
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
  std::vector<std::unique_ptr<sc_core::sc_fifo<CrossingJob>>> fifos;
  std::vector<std::unique_ptr<tb::Source<CrossingJob>>> sources;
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

// The comparator's contract (comparator.h) over paced lanes, as the fast engine chains it: each
// lane's source writes its k-th result `gap` cycles after its (k - 1)-th, or once the comparator
// took that one (FIFOs of one); the comparator takes a group's results in lane order.
struct PacedComparator {
  std::vector<std::vector<Cycles>> sent;  // per lane, as the sources record it
  Cycles last_cycle = 0;
  BlockStats stats;
};

PacedComparator paced_comparator(const ComparatorHarness& h, unsigned max_gap) {
  const std::size_t kpr = static_cast<std::size_t>(h.config.kpr);
  const std::size_t objects = h.scene.objects.size();
  const bool tree = h.config.cross.comparator == ComparatorKind::tree;
  const Cycles cmp = h.ctx->timing.cmp, depth = h.ctx->timing.tree_latency();
  std::vector<tb::Pacer> pacers;
  for (std::size_t j = 0; j < kpr; ++j) pacers.emplace_back(static_cast<unsigned>(j) + 1, max_gap);
  PacedComparator p;
  p.sent.resize(kpr);
  std::vector<Cycles> taken_last(kpr, 0);
  Cycles free = 0;  // when the comparator takes its next result (tree: its collector)
  // The tree's FIFO of groups (depth + 1) and its merge: when it took each group, when done.
  std::vector<Cycles> merge_took(static_cast<std::size_t>(depth) + 1, 0);
  Cycles merge_done = 0;
  for (std::size_t first = 0, q = 0; first < objects; first += kpr, ++q) {
    const std::size_t n = std::min(kpr, objects - first);
    for (std::size_t j = 0; j < n; ++j) {
      const Cycles previous = p.sent[j].empty() ? 0 : p.sent[j].back();
      const Cycles sent = std::max(previous + pacers[j].next(), taken_last[j]);
      const Cycles taken = std::max(free, sent);
      p.sent[j].push_back(sent);
      taken_last[j] = taken;
      free = tree ? taken : taken + cmp;
      p.stats.busy += tree ? 0 : cmp;
      ++p.stats.items;
    }
    if (!tree) {
      p.last_cycle = free;
      continue;
    }
    const Cycles ready = free + depth;
    const std::size_t slot = q % merge_took.size();
    const Cycles entered = std::max(free, q >= merge_took.size() ? merge_took[slot] : 0);
    p.stats.stall_out += entered - free;
    free = entered + 1;  // one group enters the tree per cycle
    ++p.stats.busy;
    merge_took[slot] = std::max(entered, merge_done);
    merge_done = std::max(merge_took[slot], ready);
    p.last_cycle = merge_done;
  }
  return p;
}

class ComparatorPacing : public ::testing::TestWithParam<ComparatorKind> {};

TEST_P(ComparatorPacing, LateLanesChangeOnlyTiming) {
  const unsigned max_gap = 40;
  ComparatorHarness h(4, GetParam(), 23, 1, max_gap);
  sc_core::sc_start(sc_core::sc_time(100000, sc_core::SC_NS));
  expect_nearest(h.outcomes, 23);
  // Every result leaves its lane, and the ray resolves, at the cycle the contract gives.
  const PacedComparator want = paced_comparator(h, max_gap);
  for (std::size_t j = 0; j < h.sources.size(); ++j)
    EXPECT_EQ(h.sources[j]->sent_at, want.sent[j]) << "lane " << j;
  EXPECT_EQ(h.outcomes.last_cycle, want.last_cycle);
  EXPECT_EQ(h.comparator->stats.busy, want.stats.busy);
  EXPECT_EQ(h.comparator->stats.stall_out, want.stats.stall_out);
  EXPECT_EQ(h.comparator->stats.items, 23u);
  // The lanes' gaps, not the comparator's pace, set the time: 23 results would take 23 cycles.
  EXPECT_GT(want.last_cycle, 23u);
}

INSTANTIATE_TEST_SUITE_P(Kinds, ComparatorPacing,
                         ::testing::Values(ComparatorKind::sequential, ComparatorKind::tree),
                         [](const auto& info) {
                           return info.param == ComparatorKind::tree ? "tree" : "sequential";
                         });

}  // namespace
}  // namespace raycross
