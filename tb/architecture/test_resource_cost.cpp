// What the architecture costs: the registers and area that pipelining and the divider's latency
// add, and the area by block.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "architecture/resources.h"
#include "common/cli_util.h"
#include "common/elaboration_bench.h"
#include "input/config.h"

namespace raycross {
namespace {

using tb::cube_row_scene;
using tb::plan_of;
using tb::pruned;

// ---- what pipelining and the divider's latency cost ---------------------------------------------

// configs/default.yaml (fp64: M1 3, A1 1, DIV 12, CMP 1; register bit 4.522 um^2, divider
// stage 235.46875 um^2) with `sets` applied; the full architecture: 8 lanes, 4096 face slots.
Config default_with(const std::vector<std::string>& sets) {
  std::vector<ConfigOverride> o;
  for (const std::string& s : sets) o.push_back(parse_override(s));
  return load_config(tb::source_path("configs/default.yaml"), o);
}

std::uint64_t register_bits(const Config& c) {
  return architecture_resources(c, full_architecture(c)).register_bits;
}

double block_area(const Config& c, const std::string& block) {
  for (const auto& [name, um2] : area_by_block_um2(c, full_architecture(c)))
    if (name == block) return um2;
  ADD_FAILURE() << "no block " << block;
  return 0.0;
}

TEST(PipelineCost, PipelinedCrHoldsAStageRegisterSetPerCycleAndAFullyPipelinedDivider) {
  const Config seq = default_with({}), pipe = default_with({"cr.timing=pipelined"});
  // Per lane: the face loop outside the divider is P0BL + A1 + CMP = 5 + 1 + 1 = 7 cycles of
  // (dev, div: 2 x 64 bits, face index: 12 bits); the divider goes from one register set to one
  // per cycle of its 12, each 3 x (53 + 2) bits.
  const std::uint64_t per_lane = 7 * (2 * 64 + 12) + (12 - 1) * 3 * 55;
  EXPECT_EQ(per_lane, 2795u);
  EXPECT_EQ(register_bits(pipe) - register_bits(seq), 8 * per_lane);
  EXPECT_DOUBLE_EQ(block_area(pipe, "registers") - block_area(seq, "registers"), 8 * 2795 * 4.522);
  // Its divider starts one division per cycle: all 55 radix-2 stages, against 5 iterated
  // (ceil(55 / (12 - 1))).
  EXPECT_DOUBLE_EQ(block_area(pipe, "cr") - block_area(seq, "cr"), 8 * (55 - 5) * 235.46875);
  // Nothing else changes.
  for (const char* block : {"rom", "mtr2", "to", "distributor", "comparator", "fifos"})
    EXPECT_EQ(block_area(pipe, block), block_area(seq, block)) << block;
  // (The totals are 17 mm^2: their difference keeps about 10 significant digits.)
  EXPECT_NEAR(area_um2(pipe, architecture_resources(pipe, full_architecture(pipe))) -
                  area_um2(seq, architecture_resources(seq, full_architecture(seq))),
              8 * 2795 * 4.522 + 8 * 50 * 235.46875, 1e-6);
}

TEST(PipelineCost, PipelinedMtr2AndToHoldOneOutputSetPerCycleOfTheirLatency) {
  const Config seq = default_with({});
  // MTR2: 2 M1 + A1 = 7 sets of D (9 x 64 bits) instead of one; TO: A1 + P0BL = 6 sets of its
  // six output words.
  EXPECT_EQ(register_bits(default_with({"mtr2.pipelined=true"})) - register_bits(seq),
            8u * (7 - 1) * 9 * 64);
  EXPECT_EQ(register_bits(default_with({"to.pipelined=true"})) - register_bits(seq),
            8u * (6 - 1) * 6 * 64);
  // The stage count follows the units: M1 = 1 gives MTR2 3 stages.
  EXPECT_EQ(register_bits(default_with({"mtr2.pipelined=true", "latency.by_format.fp64.mul=1"})) -
                register_bits(default_with({"latency.by_format.fp64.mul=1"})),
            8u * (3 - 1) * 9 * 64);
}

TEST(PipelineCost, AnIterativeDividersAreaFollowsItsLatency) {
  // Latency L leaves L - 1 cycles for 55 quotient bits: ceil(55 / (L - 1)) stages.
  const std::pair<int, std::uint64_t> cases[] = {{12, 5}, {6, 11}, {2, 55},
                                                 {1, 55}, {56, 1}, {100, 1}};
  for (const auto& [latency, stages] : cases) {
    SCOPED_TRACE(latency);
    const Config c = default_with({"latency.by_format.fp64.div=" + std::to_string(latency)});
    const DividerShape d = divider_shape(c);
    EXPECT_FALSE(d.pipelined);
    EXPECT_EQ(d.latency, static_cast<std::uint64_t>(latency));
    EXPECT_EQ(d.stages, stages);
    EXPECT_EQ(d.register_bits(), 3u * 55);
    EXPECT_DOUBLE_EQ(stage_cost(c, Stage::divider).div.area_um2, stages * 235.46875);
  }
  // The same divider 6 cycles faster: 6 stages more in every lane's CR.
  EXPECT_DOUBLE_EQ(block_area(default_with({"latency.by_format.fp64.div=6"}), "cr") -
                       block_area(default_with({}), "cr"),
                   8 * (11 - 5) * 235.46875);
  // A digit recurrence evaluates bits_per_cycle stages; energy per division does not change
  // with the latency.
  const Config dr = default_with({"divider.kind=digit_recurrence", "divider.bits_per_cycle=4"});
  EXPECT_EQ(divider_shape(dr).stages, 4u);
  EXPECT_EQ(divider_shape(dr).register_bits(), 2u * 55 + 24);
  EXPECT_DOUBLE_EQ(
      stage_cost(default_with({"latency.by_format.fp64.div=6"}), Stage::divider).div.energy_pj,
      stage_cost(default_with({}), Stage::divider).div.energy_pj);
}

TEST(PipelineCost, AFullyPipelinedDividersRegistersFollowItsLatency) {
  for (int latency : {4, 12, 20}) {
    SCOPED_TRACE(latency);
    const Config c = default_with(
        {"cr.timing=pipelined", "latency.by_format.fp64.div=" + std::to_string(latency)});
    const DividerShape d = divider_shape(c);
    EXPECT_TRUE(d.pipelined);
    EXPECT_EQ(d.stages, 55u);
    EXPECT_EQ(d.register_bits(), static_cast<std::uint64_t>(latency) * 3 * 55);
    EXPECT_DOUBLE_EQ(stage_cost(c, Stage::divider).div.area_um2, 55 * 235.46875);
  }
  // Newton-Raphson unrolls its iterations: 2 x 2 + 1 multipliers and 2 adders, against the
  // iterated 2 and 1.
  const Config nr = default_with({"divider.kind=newton_raphson"});
  const Config nr_pipe = default_with({"divider.kind=newton_raphson", "cr.timing=pipelined"});
  const FormatCost f = stage_cost(nr, Stage::plane);  // the fp64 row itself
  EXPECT_DOUBLE_EQ(stage_cost(nr_pipe, Stage::divider).div.area_um2 -
                       stage_cost(nr, Stage::divider).div.area_um2,
                   3 * f.mul.area_um2 + 1 * f.add.area_um2);
  // Its latency 1 + 2 (2 M1 + A1) + M1 = 18 cycles of three 64-bit words.
  EXPECT_EQ(divider_shape(nr_pipe).register_bits(), 18u * 3 * 64);
  EXPECT_EQ(divider_shape(nr).register_bits(), 3u * 64);
}

TEST(AreaByBlock, BlocksSumToTheAreaAndRegistersAndFifosAreTheirBits) {
  const Config c = default_with({"cr.timing=pipelined", "mtr2.pipelined=true"});
  const ElaborationPlan full = full_architecture(c);
  const ResourceCount total = architecture_resources(c, full);
  const auto blocks = area_by_block_um2(c, full);
  std::vector<std::string> names;
  double sum = 0.0;
  for (const auto& [name, um2] : blocks) {
    names.push_back(name);
    sum += um2;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"rom", "mtr2", "to", "cr", "distributor", "comparator",
                                             "fifos", "registers", "fetch", "ray_buffer"}));
  EXPECT_NEAR(sum, area_um2(c, total), 1e-9 * sum);
  EXPECT_DOUBLE_EQ(block_area(c, "registers"), static_cast<double>(total.register_bits) * 4.522);
  EXPECT_DOUBLE_EQ(block_area(c, "fifos"), static_cast<double>(total.fifo_bits) * 4.522);
  EXPECT_DOUBLE_EQ(block_area(c, "rom"), static_cast<double>(total.rom_bits) * 0.346);
  // MTR2: 8 lanes x (14 multipliers + 4 adders) of fp64.
  EXPECT_DOUBLE_EQ(block_area(c, "mtr2"), 8 * (14 * 37552.0 + 4 * 8368.0));
  EXPECT_DOUBLE_EQ(block_area(c, "comparator"), 274.0);
  EXPECT_EQ(block_area(c, "distributor"), 0.0);  // counters only: registers
  // A block the scene does not need is 0: one pose leaves no ROM and no MTR2.
  const Config pc = pruned(tb::timing_config());
  const ElaborationPlan p = plan_of(pc, cube_row_scene(3));
  ASSERT_FALSE(p.mtr2);
  for (const auto& [name, um2] : area_by_block_um2(pc, p)) {
    if (name == "rom" || name == "mtr2") {
      EXPECT_EQ(um2, 0.0) << name;
    }
  }
}

}  // namespace
}  // namespace raycross