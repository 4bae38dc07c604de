// The SystemC hierarchy names its blocks as stats.json does (architecture/block_names.h): the
// keys the fast engine, the bounds and the elaboration use are the modules' own names.
#include <gtest/gtest.h>

#include "architecture/block_names.h"
#include "common/bench.h"
#include "model/top.h"

namespace raycross {
namespace {

TEST(BlockNames, ModulesAreNamedAsTheirStatsKeys) {
  Config c = tb::timing_config();
  c.kpr = 2;
  c.rom.ports = 1;  // a shared ROM, so it is built
  const Scene s = tb::cube_row_scene(2);
  Top top(block_names::kTop, c, s);
  ASSERT_TRUE(top.rom);
  EXPECT_STREQ(top.name(), block_names::kTop);
  EXPECT_STREQ(top.rom->name(), block_names::kRom);
  EXPECT_STREQ(top.cross.name(), block_names::kCross);
  EXPECT_STREQ(top.cross.distributor.name(), block_names::kDistributor);
  EXPECT_STREQ(top.cross.comparator.name(), block_names::kComparator);
  ASSERT_EQ(top.cross.lanes.size(), 2u);
  for (std::size_t j = 0; j < top.cross.lanes.size(); ++j) {
    const Lane& lane = top.cross.lanes[j];
    const std::string prefix = block_names::kLanePrefix + std::to_string(j);
    EXPECT_EQ(lane.name(), prefix);
    // The summed keys are the lane's names with the index as `*`.
    const auto summed = [&](const char* module) {
      std::string n = module;
      return n.replace(n.find(prefix), prefix.size(), std::string(block_names::kLanePrefix) + "*");
    };
    EXPECT_EQ(summed(lane.mtr2->name()), block_names::kLaneMtr2);
    EXPECT_EQ(summed(lane.to->name()), block_names::kLaneTo);
    EXPECT_EQ(summed(lane.cr->name()), block_names::kLaneCr);
  }
}

}  // namespace
}  // namespace raycross
