// The pruned architecture against the full one: results equal bit for bit, cycles drop exactly
// where a removed block was on the critical path, the resource report matches the elaborated
// hierarchy, and `--no-prune` on the command line.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "architecture/resources.h"
#include "common/cli_util.h"
#include "common/elaboration_bench.h"
#include "model/top.h"

namespace raycross {
namespace {

using tb::cube_row_scene;
using tb::distinct_poses;
using tb::expect_identical_results;
using tb::fast_cycles;
using tb::has_rule;
using tb::identity_scene;
using tb::plan_of;
using tb::posed_row;
using tb::pruned;
using tb::SideBySide;

// ---- the pruned model against the full one --------------------------------------------------

// The paper's way of working (one group at a time): the lane latency is paid once per group,
// so removing ROM + MTR2 and TO's rotation saves K_gr (ROM + MTR2 + P0BL) cycles.
TEST(ElaborationCycles, NoMtr2AndTranslationOnlyShortenEveryGroup) {
  Config c = tb::timing_config();
  c.kpr = 4;
  c.cross.groups_in_flight = 1;
  const Scene s = cube_row_scene(12, 6, 2);
  SideBySide run(c, s);
  EXPECT_FALSE(run.built.context().plan.mtr2);
  EXPECT_EQ(run.built.context().plan.to, ToForm::translate);
  expect_identical_results(run.built.outcomes(), run.full.outcomes());
  const BlockTiming& t = run.full.context().timing;
  const Cycles saved_per_group = t.rom_latency + t.mtr2_compute() + BlockTiming::p0bl(t.transform);
  const Cycles groups = 2 * 3;  // two rays, three groups each
  EXPECT_EQ(run.full.outcomes().last_cycle - run.built.outcomes().last_cycle,
            groups * saved_per_group);
  EXPECT_EQ(fast_cycles(run.pruned_config, s), run.built.outcomes().last_cycle);
}

// One lane, sequential CR the bottleneck, objects streaming through the FIFOs: MTR2 and TO's
// rotation are off the critical path except for the first object, so only the fill shrinks.
TEST(ElaborationCycles, OffTheCriticalPathOnlyTheFillShrinks) {
  Config c = tb::timing_config();
  c.kpr = 1;
  const Scene s = cube_row_scene(10);
  SideBySide run(c, s);
  expect_identical_results(run.built.outcomes(), run.full.outcomes());
  const BlockTiming& t = run.full.context().timing;
  EXPECT_EQ(run.full.outcomes().last_cycle - run.built.outcomes().last_cycle,
            t.rom_latency + t.mtr2_compute() + BlockTiming::p0bl(t.transform));
}

TEST(ElaborationCycles, IdentityPosesSkipTheWholeTo) {
  Config c = tb::timing_config();
  c.kpr = 3;
  c.cross.groups_in_flight = 1;
  const Scene s = identity_scene(6);
  SideBySide run(c, s);
  EXPECT_EQ(run.built.context().plan.to, ToForm::none);
  expect_identical_results(run.built.outcomes(), run.full.outcomes());
  const BlockTiming& t = run.full.context().timing;
  EXPECT_EQ(run.full.outcomes().last_cycle - run.built.outcomes().last_cycle,
            2 * (t.rom_latency + t.mtr2_compute() + t.to()));
  EXPECT_EQ(fast_cycles(run.pruned_config, s), run.built.outcomes().last_cycle);
}

// Unused lanes never held an object: with a sequential comparator nothing changes; a tree over
// fewer inputs, without the merge, is shallower.
TEST(ElaborationCycles, FewerLanesChangeCyclesOnlyThroughTheTreeDepth) {
  Config c = tb::timing_config();
  c.kpr = 64;
  c.rom.ports = 0;  // private ROMs: the fast engine's case
  const Scene s = distinct_poses(5);
  {
    SideBySide run(c, s);
    EXPECT_EQ(run.built.cross.lanes.size(), 5u);
    EXPECT_EQ(run.full.cross.lanes.size(), 64u);
    expect_identical_results(run.built.outcomes(), run.full.outcomes());
    EXPECT_EQ(run.built.outcomes().last_cycle, run.full.outcomes().last_cycle);
  }
  c.cross.comparator = ComparatorKind::tree;
  const Cycles full = fast_cycles(SideBySide::no_prune(c), s);
  const Cycles built = fast_cycles(pruned(c), s);
  // ceil(log2 64) + 1 merge = 7 levels against ceil(log2 5) = 3.
  EXPECT_EQ(full - built, 4 * static_cast<Cycles>(c.latency.cmp));
}

// Without interpolators the ROM answers after its own latency: kpr = 1 and a sequential CR
// leave only the first object's fill on the critical path, so the run is M1 + A1 shorter.
TEST(ElaborationCycles, NoInterpolatorShortensTheRomRead) {
  Config c = tb::timing_config();
  c.kpr = 1;
  c.rom.values = RomValues::table;
  c.rom.entries = 360;
  c.rom.linear = true;
  const Scene s = distinct_poses(4);
  SideBySide run(c, s);
  EXPECT_FALSE(run.built.context().plan.rom_interpolation);
  expect_identical_results(run.built.outcomes(), run.full.outcomes());
  EXPECT_EQ(run.full.outcomes().last_cycle - run.built.outcomes().last_cycle,
            static_cast<Cycles>(c.latency.mul + c.latency.add));
  EXPECT_EQ(run.built.rom->stats.reads, 3u * 4u);
  EXPECT_EQ(run.full.rom->stats.reads, 6u * 4u);
}

TEST(ElaborationCycles, SizingRulesChangeNoCycle) {
  Config c = tb::timing_config();
  c.kpr = 2;
  c.rom.values = RomValues::table;
  c.rom.entries = 360;
  const Scene s = distinct_poses(6);  // only faces, counters and ROM nodes can be trimmed
  SideBySide run(c, s);
  const ElaborationPlan& p = run.built.context().plan;
  EXPECT_TRUE(has_rule(p, "faces") && has_rule(p, "counters") && has_rule(p, "rom.entries"));
  EXPECT_TRUE(p.rom && p.mtr2);
  expect_identical_results(run.built.outcomes(), run.full.outcomes());
  EXPECT_EQ(run.built.outcomes().last_cycle, run.full.outcomes().last_cycle);
  const ResourceCount built = architecture_resources(run.pruned_config, p);
  const ResourceCount full = architecture_resources(run.full_config, run.full.context().plan);
  EXPECT_LT(built.rom_bits, full.rom_bits);
  EXPECT_LT(built.face_memory_bits, full.face_memory_bits);
  EXPECT_LT(built.register_bits, full.register_bits);
  EXPECT_EQ(built.total().mul, full.total().mul);
}

// ---- the report against the hierarchy --------------------------------------------------------

void walk(sc_core::sc_object* object, const std::function<void(sc_core::sc_object*)>& visit) {
  visit(object);
  for (sc_core::sc_object* child : object->get_child_objects()) walk(child, visit);
}

struct Census {
  ResourceCount sum;
  std::map<std::string, int> kinds;  // module class -> instances
};

Census census(Top& top) {
  Census c;
  walk(&top, [&](sc_core::sc_object* o) {
    if (auto* r = dynamic_cast<ResourceReporter*>(o)) c.sum += r->resources();
    if (dynamic_cast<Mtr2*>(o)) ++c.kinds["mtr2"];
    if (dynamic_cast<To*>(o) || dynamic_cast<ToConstant*>(o)) ++c.kinds["to"];
    if (dynamic_cast<Cr*>(o) || dynamic_cast<CrDirect*>(o)) ++c.kinds["cr"];
    if (dynamic_cast<Rom*>(o)) ++c.kinds["rom"];
    if (dynamic_cast<Lane*>(o)) ++c.kinds["lane"];
  });
  return c;
}

void expect_report_matches_hierarchy(Top& top) {
  const ModelContext& ctx = top.context();
  const Census c = census(top);
  EXPECT_EQ(c.sum, architecture_resources(ctx.config, ctx.plan)) << c.sum.to_json().dump();
  const int lanes = static_cast<int>(ctx.plan.lanes);
  EXPECT_EQ(c.kinds.count("lane") ? c.kinds.at("lane") : 0, lanes);
  EXPECT_EQ(c.kinds.count("mtr2") ? c.kinds.at("mtr2") : 0, ctx.plan.mtr2 ? lanes : 0);
  EXPECT_EQ(c.kinds.count("to") ? c.kinds.at("to") : 0, ctx.plan.to != ToForm::none ? lanes : 0);
  EXPECT_EQ(c.kinds.at("cr"), lanes);
  EXPECT_EQ(c.kinds.count("rom") ? c.kinds.at("rom") : 0, ctx.plan.rom ? 1 : 0);
}

TEST(ElaborationReport, CountsMatchTheElaboratedHierarchy) {
  Config c = SideBySide::private_rom(tb::timing_config());
  c.kpr = 6;
  c.cross.comparator = ComparatorKind::tree;
  // Four architectures in one elaboration: each rule's removal shows in the hierarchy.
  const Scene rotated = distinct_poses(4), translated = cube_row_scene(8),
              identity = identity_scene(3);
  const Config fc = SideBySide::no_prune(c), pc = pruned(c);  // Top keeps a reference
  Top full("full", fc, rotated);
  Top few_lanes("few_lanes", pc, rotated);
  Top no_mtr2("no_mtr2", pc, translated);
  Top no_to("no_to", pc, identity);
  EXPECT_EQ(sc_core::sc_find_object("no_mtr2.rom"), nullptr);
  EXPECT_EQ(sc_core::sc_find_object("no_mtr2.cross.lane_0.mtr2"), nullptr);
  EXPECT_NE(sc_core::sc_find_object("no_mtr2.cross.lane_0.to"), nullptr);
  EXPECT_EQ(sc_core::sc_find_object("no_to.cross.lane_0.to"), nullptr);
  EXPECT_NE(sc_core::sc_find_object("no_to.cross.lane_0.cr"), nullptr);
  EXPECT_EQ(sc_core::sc_find_object("few_lanes.cross.lane_4"), nullptr);
  EXPECT_NE(sc_core::sc_find_object("full.cross.lane_5.mtr2"), nullptr);
  for (Top* top : {&full, &few_lanes, &no_mtr2, &no_to}) {
    SCOPED_TRACE(top->name());
    expect_report_matches_hierarchy(*top);
  }
  sc_core::sc_start();
  // And the pruned tops still compute what the full architecture would.
  for (Top* top : {&few_lanes, &no_mtr2, &no_to})
    EXPECT_EQ(top->outcomes().resolved, top->outcomes().results.size()) << top->name();
}

TEST(ElaborationReport, ActionCountsMatchTheBlocksItems) {
  Config c = pruned(tb::timing_config());
  c.kpr = 3;
  const Scene s = cube_row_scene(7, 9, 2);
  Top top("top", c, s);
  top.simulate();
  const ActionCounts a = run_actions(c, top.context().plan, s);
  std::uint64_t to_items = 0, cr_items = 0;
  for (const Lane& lane : top.cross.lanes) {
    to_items += lane.to_stats().items;
    cr_items += lane.cr_stats().items;
  }
  // TO translates (3 adds per object); CR: 7 adds per face; MTR2 is not built.
  EXPECT_EQ(to_items, 14u);
  EXPECT_EQ(cr_items, 14u);
  const OperatorCount& to = a.operations[index(Stage::transform)];
  const OperatorCount& plane = a.operations[index(Stage::plane)];
  const OperatorCount& divider = a.operations[index(Stage::divider)];
  EXPECT_EQ(a.operations[index(Stage::matrix)], OperatorCount{});
  EXPECT_EQ(to.add, to_items * 3);
  EXPECT_EQ(plane.add, cr_items * 9 * 7);
  EXPECT_EQ(plane.mul, cr_items * 9 * 9);
  EXPECT_EQ(divider.div, cr_items * 9);
  EXPECT_EQ(a.total().add, to_items * 3 + cr_items * 9 * 7);
  EXPECT_EQ(a.rom_bits_read, 0u);
}

// ---- the command line --------------------------------------------------------------------------

TEST(ElaborationCli, NoPruneGivesTheSameResultsAndReportsBothArchitectures) {
  tb::TempDir tmp;
  for (const char* scene : {"scenes/mixed50.yaml", "scenes/checks/axis_cube.yaml"}) {
    SCOPED_TRACE(scene);
    const std::vector<std::string> base = {"run",
                                           "--config",
                                           tb::source_path("configs/default.yaml"),
                                           "--scene",
                                           tb::source_path(scene),
                                           "--out"};
    std::vector<std::string> a = base, b = base;
    a.push_back((tmp / "pruned").string());
    b.push_back((tmp / "full").string());
    b.push_back("--no-prune");
    ASSERT_EQ(tb::run_raycross(a, tmp).status, 0);
    ASSERT_EQ(tb::run_raycross(b, tmp).status, 0);
    EXPECT_EQ(tb::slurp(tmp / "pruned/results.csv"), tb::slurp(tmp / "full/results.csv"));
    const auto ps = nlohmann::json::parse(tb::slurp(tmp / "pruned/stats.json"));
    const auto fs = nlohmann::json::parse(tb::slurp(tmp / "full/stats.json"));
    EXPECT_EQ(fs["elided"].size(), 0u);
    EXPECT_GT(ps["elided"].size(), 0u);
    EXPECT_EQ(fs["config"]["elaboration"]["prune"], false);
    // The full side of both reports is the same architecture.
    EXPECT_EQ(ps["resources"]["full"], fs["resources"]["full"]);
    EXPECT_EQ(fs["resources"]["built"], fs["resources"]["full"]);
    EXPECT_LT(ps["resources"]["built"]["area_um2"].get<double>(),
              ps["resources"]["full"]["area_um2"].get<double>());
    EXPECT_LE(ps["cycles"].get<std::uint64_t>(), fs["cycles"].get<std::uint64_t>());
  }
}
}  // namespace
}  // namespace raycross
