// The limit of a run: every resource within 1% of the largest bound, and the lanes' imbalance.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "architecture/bottleneck.h"
#include "architecture/dispatch_order.h"
#include "common/bench.h"

namespace raycross {
namespace {

std::vector<std::string> names(const std::vector<ResourceBound>& bounds) {
  std::vector<std::string> n;
  for (const ResourceBound& b : bounds) n.push_back(b.resource);
  return n;
}

TEST(LimitingSet, EveryBoundWithinOnePercentOfTheLargestLargestFirst) {
  const std::vector<ResourceBound> bounds = {{"lane CR", "cr", 989},
                                             {"distributor", "d", 990},
                                             {"comparator", "c", 1000},
                                             {"ROM ports", "rom", 990}};
  // 990 is exactly 1% below 1000; 989 is beyond. Equal bounds keep their order.
  EXPECT_EQ(names(limiting_set(bounds)),
            (std::vector<std::string>{"comparator", "distributor", "ROM ports"}));
  EXPECT_EQ(limiting_set(bounds).front().cycles, limiting(bounds).cycles);
  EXPECT_EQ(names(limiting_set(bounds, 0.0)), (std::vector<std::string>{"comparator"}));
  EXPECT_EQ(names(limiting_set(bounds, 0.02)),
            (std::vector<std::string>{"comparator", "distributor", "ROM ports", "lane CR"}));
  EXPECT_TRUE(limiting_set({}).empty());
}

TEST(LaneImbalance, BusiestLaneAgainstTheMean) {
  const LaneImbalance a = lane_imbalance({230, 115, 230});
  EXPECT_EQ(a.busiest_lane, 0u);  // the first of the busiest
  EXPECT_EQ(a.busiest, 230u);
  EXPECT_DOUBLE_EQ(a.mean, 575.0 / 3);
  EXPECT_DOUBLE_EQ(a.ratio, 230.0 * 3 / 575);
  EXPECT_EQ(lane_imbalance({7, 7}).ratio, 1.0);
  EXPECT_EQ(lane_imbalance({0, 0}).ratio, 1.0);  // no work: nothing is unbalanced
  EXPECT_EQ(lane_imbalance({}).ratio, 1.0);
}

// The lane and group bounds, object by object as the bounds' comment says them: lane j's CR
// work is the sum of its objects' intervals (object i goes to lane i mod kpr), a group's
// slowest lane the largest latency among its objects.
struct LaneAndGroupWork {
  Cycles busiest_cr = 0, serial = 0;
};
LaneAndGroupWork work_object_by_object(const Config& c, const Scene& s, const BlockTiming& t) {
  const std::uint64_t kpr = static_cast<std::uint64_t>(c.kpr), n = s.objects.size();
  std::vector<Cycles> lane(kpr, 0);
  LaneAndGroupWork w;
  for (std::uint64_t g = 0; g * kpr < n; ++g) {
    Cycles slowest = 0;
    const std::uint64_t first = g * kpr, in_group = std::min(kpr, n - first);
    for (std::uint64_t i = first; i < first + in_group; ++i) {
      const auto f = static_cast<std::uint32_t>(s.prototypes[s.objects[i].prototype].faces.size());
      lane[i % kpr] += t.cr_interval(f);
      slowest = std::max(slowest, t.cr_latency(f));
    }
    w.serial += static_cast<Cycles>(c.cross.group_overhead) + t.mtr2_latency() + t.to_latency() +
                slowest + in_group * t.cmp;
  }
  w.busiest_cr = *std::max_element(lane.begin(), lane.end());
  return w;
}

// With one face count the bounds come from the objects' counts per prototype alone; with
// several, from every object. Both against the object-by-object sums.
TEST(ResourceBounds, LaneAndGroupWorkEqualTheObjectByObjectSums) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const auto pick = [&](int lo, int hi) {
      return std::uniform_int_distribution<int>(lo, hi)(rng);
    };
    Config c = tb::timing_config();
    c.kpr = pick(1, 9);
    c.cross.groups_in_flight = pick(1, 3);
    c.cross.group_overhead = pick(0, 2);
    c.cr.timing = pick(0, 1) ? CrTiming::pipelined : CrTiming::sequential;
    Scene s;
    // Prototypes of 6, 6 and 9 faces: the first two alone have one face count between them.
    for (std::size_t f : {6u, 6u, 9u}) s.prototypes.push_back(tb::padded_box(f));
    const bool one_count = trial % 2 == 0;
    const int objects = pick(1, 40);
    for (int i = 0; i < objects; ++i) {
      Object o;
      o.prototype = static_cast<std::uint32_t>(pick(0, one_count ? 1 : 2));
      o.position = {0, 0, 5.0 + i};
      s.objects.push_back(o);
    }
    s.rays.push_back({{0, 0, 0}, {0, 0, 1}});
    const BlockTiming t(c);
    const LaneAndGroupWork want = work_object_by_object(c, s, t);
    const auto bound = [](const std::vector<ResourceBound>& b, const std::string& name) {
      for (const ResourceBound& r : b)
        if (r.resource == name) return r.cycles;
      ADD_FAILURE() << "no bound " << name;
      return Cycles{0};
    };
    for (const auto& b :
         {resource_bounds(c, s, t), resource_bounds(c, s, t, objects_per_prototype(s))}) {
      EXPECT_EQ(bound(b, "lane CR"), want.busiest_cr) << trial;
      EXPECT_EQ(bound(b, "group serialisation"),
                static_cast<Cycles>(c.cross.d1_latency) +
                    want.serial / static_cast<Cycles>(c.cross.groups_in_flight))
          << trial;
    }
  }
}

}  // namespace
}  // namespace raycross
