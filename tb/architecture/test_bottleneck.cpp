// The limit of a run: every resource within 1% of the largest bound, and the lanes' imbalance.
#include <gtest/gtest.h>

#include "architecture/bottleneck.h"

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

}  // namespace
}  // namespace raycross
