// Scene-driven elaboration: each rule on a scene that triggers it and on one that does not;
// pruned results equal the full architecture's bit for bit; cycles drop exactly where a removed
// block was on the critical path; the resource report matches the elaborated hierarchy.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <typeinfo>

#include "architecture/resources.h"
#include "common/bench.h"
#include "common/cli_util.h"
#include "engine/fast_engine.h"
#include "model/top.h"
#include "util/input_error.h"

namespace raycross {
namespace {

using tb::cube_row_scene;

Config pruned(Config c) {
  c.prune = true;
  return c;
}

ElaborationPlan plan_of(const Config& c, const Scene& s) {
  const SinCosRom rom(c.rom);
  return plan_elaboration(c, s, rom_lookups(s, rom));
}

bool has_rule(const ElaborationPlan& p, const std::string& rule) {
  for (const Elision& e : p.elided)
    if (e.rule == rule) return true;
  return false;
}

// A row of cubes along +z (cube_row_scene) with the angles of object i set by `angle(i)`.
Scene posed_row(std::size_t count, const std::function<glm::dvec3(std::size_t)>& angle) {
  Scene s = cube_row_scene(count);
  for (std::size_t i = 0; i < count; ++i) s.objects[i].angles_deg = angle(i);
  return s;
}

Scene distinct_poses(std::size_t count) {
  return posed_row(
      count, [](std::size_t i) { return glm::dvec3(7.0 * static_cast<double>(i + 1), 3.0, 5.0); });
}

// Objects at the origin with zero angles, seen by rays from -z.
Scene identity_scene(std::size_t count) {
  Scene s = cube_row_scene(count);
  for (Object& o : s.objects) o.position = {0, 0, 0};
  for (Ray& r : s.rays) r.origin.z = -20.0;
  return s;
}

// ---- the rules, decided on the scene alone ----------------------------------------------------

TEST(ElaborationRules, OnePoseForTheSceneDropsTheRomAndMtr2) {
  const Config c = pruned(tb::timing_config());
  const ElaborationPlan zero = plan_of(c, cube_row_scene(4));  // all angles zero
  EXPECT_FALSE(zero.rom);
  EXPECT_FALSE(zero.mtr2);
  ASSERT_TRUE(zero.constant_matrix.has_value());
  EXPECT_TRUE(has_rule(zero, "rom+mtr2"));
  // The same non-zero pose for every object: still one matrix, but TO keeps rotating.
  const ElaborationPlan same =
      plan_of(c, posed_row(4, [](std::size_t) { return glm::dvec3(30, 0, 45); }));
  EXPECT_FALSE(same.mtr2);
  EXPECT_EQ(same.to, ToForm::rotate);
  EXPECT_FALSE(has_rule(same, "to.rotate"));
  // Two poses: the ROM and MTR2 are needed.
  const ElaborationPlan two = plan_of(c, distinct_poses(2));
  EXPECT_TRUE(two.rom);
  EXPECT_TRUE(two.mtr2);
  EXPECT_FALSE(has_rule(two, "rom+mtr2"));
}

TEST(ElaborationRules, IdentityRotationLeavesTheTranslationOnly) {
  const Config c = pruned(tb::timing_config());
  const ElaborationPlan p = plan_of(c, cube_row_scene(3));
  EXPECT_EQ(p.to, ToForm::translate);
  EXPECT_TRUE(has_rule(p, "to.rotate"));
  // A -0.0 in a ray would come out of D V as +0.0: the rotation stays.
  Scene negative_zero = cube_row_scene(3);
  negative_zero.rays[0].direction.x = -0.0;
  EXPECT_EQ(plan_of(c, negative_zero).to, ToForm::rotate);
  // O - P overflowing to infinity would make w * 0 NaN in the full TO only.
  Scene far = cube_row_scene(3);
  far.rays[0].origin.x = 1.7e308;
  far.objects[0].position.x = -1.7e308;
  EXPECT_EQ(plan_of(c, far).to, ToForm::rotate);
}

TEST(ElaborationRules, IdentityPosesNeedNoTo) {
  const Config c = pruned(tb::timing_config());
  const ElaborationPlan p = plan_of(c, identity_scene(3));
  EXPECT_EQ(p.to, ToForm::none);
  EXPECT_TRUE(has_rule(p, "to"));
  Scene moved = identity_scene(3);
  moved.objects[2].position = {0, 0, 1};
  EXPECT_EQ(plan_of(c, moved).to, ToForm::translate);
}

TEST(ElaborationRules, FewerObjectsThanKprBuildOnlyThoseLanes) {
  Config c = pruned(tb::timing_config());
  c.kpr = 16;
  const ElaborationPlan few = plan_of(c, distinct_poses(5));
  EXPECT_EQ(few.lanes, 5u);
  EXPECT_TRUE(has_rule(few, "lanes"));
  const ElaborationPlan enough = plan_of(c, distinct_poses(16));
  EXPECT_EQ(enough.lanes, 16u);
  EXPECT_FALSE(has_rule(enough, "lanes"));
}

TEST(ElaborationRules, OneGroupPerRayNeedsNoMergeInTheTree) {
  Config c = pruned(tb::timing_config());
  c.kpr = 8;
  c.cross.comparator = ComparatorKind::tree;
  EXPECT_FALSE(plan_of(c, distinct_poses(8)).comparator_merge);
  EXPECT_TRUE(plan_of(c, distinct_poses(9)).comparator_merge);
  c.cross.comparator = ComparatorKind::sequential;
  EXPECT_FALSE(has_rule(plan_of(c, distinct_poses(8)), "merge"));
}

TEST(ElaborationRules, FaceStorageAndCountersFollowTheScene) {
  Config c = pruned(tb::timing_config());
  c.capacity.faces = 64;
  const ElaborationPlan p = plan_of(c, distinct_poses(3));  // 6-face boxes
  EXPECT_EQ(p.face_slots, 6u);
  EXPECT_TRUE(has_rule(p, "faces"));
  EXPECT_EQ(p.max_objects, 3u);
  EXPECT_EQ(p.prototypes, 1u);
  EXPECT_TRUE(has_rule(p, "counters"));
  c.capacity.faces = 6;
  EXPECT_FALSE(has_rule(plan_of(c, distinct_poses(3)), "faces"));
}

TEST(ElaborationRules, ATableRomKeepsOnlyTheNodesTheSceneReads) {
  Config c = pruned(tb::timing_config());
  c.rom.values = RomValues::table;
  c.rom.entries = 360;
  // Angles (7 (i+1), 3, 5): nodes 7, 14, 21 and the shared 3 and 5.
  const ElaborationPlan p = plan_of(c, distinct_poses(3));
  EXPECT_EQ(p.rom_entries, 5u);
  EXPECT_TRUE(has_rule(p, "rom.entries"));
  c.rom.entries = 4;  // every node read (0, 90, 180, 270 cover the angles' rounding)
  Scene all =
      posed_row(4, [](std::size_t i) { return glm::dvec3(90.0 * static_cast<double>(i), 0, 0); });
  all.objects[0].angles_deg.y = 1.0;  // two poses keep the ROM
  EXPECT_FALSE(has_rule(plan_of(c, all), "rom.entries"));
  // The ideal ROM has no nodes to drop.
  c.rom.values = RomValues::ideal;
  EXPECT_FALSE(has_rule(plan_of(c, distinct_poses(3)), "rom.entries"));
}

TEST(ElaborationRules, AnglesOnTableNodesNeedNoInterpolator) {
  Config c = pruned(tb::timing_config());
  c.rom.values = RomValues::table;
  c.rom.entries = 360;
  c.rom.linear = true;
  const ElaborationPlan on_nodes = plan_of(c, distinct_poses(3));  // whole degrees
  EXPECT_FALSE(on_nodes.rom_interpolation);
  EXPECT_TRUE(has_rule(on_nodes, "rom.interpolation"));
  Scene between = distinct_poses(3);
  between.objects[1].angles_deg.y = 3.5;
  EXPECT_TRUE(plan_of(c, between).rom_interpolation);
  EXPECT_FALSE(has_rule(plan_of(c, between), "rom.interpolation"));
}

TEST(ElaborationRules, AutoIntegerBitsFollowTheScenesValueRange) {
  Config c = pruned(tb::timing_config());
  c.rom.ports = 0;
  c.set_format(NumberFormat::fixed(33, 20), true);  // the widest word for 20 fractional bits
  const Scene near = distinct_poses(3);             // coordinates up to 30: a few integer bits
  const ElaborationPlan p = plan_of(c, near);
  EXPECT_TRUE(has_rule(p, "arith.int_bits"));
  // One format throughout: one word for every stage.
  for (int bits : p.int_bits) EXPECT_EQ(bits, p.int_bits[0]);
  EXPECT_LT(p.int_bits[0], 12);
  EXPECT_GE(p.int_bits[0], 6);  // |values| of 30 and more need 6 bits with the sign
  // The same results as the widest word, bit for bit.
  Config full = c;
  full.prune = false;
  const SinCosRom rom(c.rom);
  const ModelContext pc(c, near, rom, tb::period()), fc(full, near, rom, tb::period());
  EXPECT_EQ(pc.config.format(Stage::plane).int_bits, p.int_bits[0]);
  EXPECT_EQ(fc.config.format(Stage::plane).int_bits, 33);
  const Measurements a = run_fast_engine(pc), b = run_fast_engine(fc);
  for (std::size_t r = 0; r < near.rays.size(); ++r)
    EXPECT_TRUE(std::memcmp(&a.outcomes.results[r].t, &b.outcomes.results[r].t, sizeof(double)) ==
                    0 &&
                a.outcomes.results[r].face == b.outcomes.results[r].face);
  EXPECT_LT(architecture_resources(pc.config, pc.plan).register_bits,
            architecture_resources(fc.config, fc.plan).register_bits);
  // An explicit width, or a floating format, is kept.
  c.set_format(NumberFormat::fixed(33, 20), false);
  EXPECT_FALSE(has_rule(plan_of(c, near), "arith.int_bits"));
  c.set_format(NumberFormat::fp32(), true);
  EXPECT_FALSE(has_rule(plan_of(c, near), "arith.int_bits"));
}

TEST(ElaborationRules, WithoutPruningEverythingIsBuilt) {
  Config c = tb::timing_config();
  c.prune = false;
  c.kpr = 16;
  const ElaborationPlan p = plan_of(c, identity_scene(2));
  EXPECT_FALSE(p.pruned);
  EXPECT_TRUE(p.elided.empty());
  EXPECT_EQ(p.lanes, 16u);
  EXPECT_TRUE(p.rom && p.mtr2);
  EXPECT_EQ(p.to, ToForm::rotate);
  EXPECT_EQ(p.face_slots, static_cast<std::uint32_t>(c.capacity.faces));
}

TEST(ElaborationRules, ASceneBeyondTheCapacityIsAnInputError) {
  Config c = tb::timing_config();
  c.capacity.faces = 5;
  c.capacity.line = 12;
  try {
    check_capacity(c, cube_row_scene(2));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 12);
    EXPECT_NE(e.reason().find("capacity.faces = 5"), std::string::npos) << e.reason();
  }
  c.capacity.faces = 6;
  c.capacity.objects = 1;
  EXPECT_THROW(check_capacity(c, cube_row_scene(2)), InputError);
  c.capacity.objects = 2;
  EXPECT_NO_THROW(check_capacity(c, cube_row_scene(2)));
}

// ---- the pruned model against the full one --------------------------------------------------

bool same_bits(const NearestHit& a, const NearestHit& b) {
  return a.hit == b.hit && a.object == b.object && a.face == b.face && a.hits == b.hits &&
         a.inside == b.inside && std::memcmp(&a.t, &b.t, sizeof a.t) == 0;
}

// Both architectures elaborated side by side in one simulation. Shared-port ROMs arbitrate
// once nothing else is pending in a cycle, so two of them in one kernel would wait on each
// other: the ROMs here are private (rom.ports = 0), which the closed forms assume anyway.
struct SideBySide {
  SideBySide(const Config& c, const Scene& s)
      : pruned_config(private_rom(pruned(c))),
        full_config(private_rom(no_prune(c))),
        scene(s),
        built("built", pruned_config, scene),
        full("full", full_config, scene) {
    sc_core::sc_start();
  }
  static Config no_prune(Config c) {
    c.prune = false;
    return c;
  }
  static Config private_rom(Config c) {
    c.rom.ports = 0;
    return c;
  }
  Config pruned_config, full_config;
  Scene scene;
  Top built, full;
};

void expect_identical_results(const RayOutcomes& a, const RayOutcomes& b) {
  ASSERT_EQ(a.results.size(), b.results.size());
  for (std::size_t r = 0; r < a.results.size(); ++r)
    EXPECT_TRUE(same_bits(a.results[r], b.results[r])) << "ray " << r;
}

// Cycles of the fast engine on one architecture (several per process are fine).
Cycles fast_cycles(const Config& c, const Scene& s) {
  const SinCosRom rom(c.rom);
  const ModelContext ctx(c, s, rom, tb::period());
  return run_fast_engine(ctx).outcomes.last_cycle;
}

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

// ---- per-stage formats -------------------------------------------------------------------------

// TO removed hands CR the ray as it is: that keeps the bits only when rounding into TO's format
// first changes nothing CR's own rounding would not.
Config fp16_to_fp32_cr() {
  Config c = pruned(tb::timing_config());
  c.stages[index(Stage::transform)].format = NumberFormat::fp16();
  c.stages[index(Stage::plane)].format = NumberFormat::fp32();
  return c;
}

Scene fp16_exact_rays() {
  Scene s = identity_scene(3);                          // directions +z
  for (Ray& r : s.rays) r.origin = {0.5, 0.25, -20.0};  // fp16 values
  return s;
}

Scene fp16_inexact_rays() {
  Scene s = fp16_exact_rays();
  s.rays[0].origin.z = -20.1;  // fp16 and fp32 round -20.1 differently: t differs
  return s;
}

TEST(ElaborationStages, ToIsRemovedOnlyWhereItsRoundingChangesNothing) {
  const Config c = fp16_to_fp32_cr();
  EXPECT_EQ(plan_of(c, fp16_exact_rays()).to, ToForm::none);
  const ElaborationPlan kept = plan_of(c, fp16_inexact_rays());
  EXPECT_EQ(kept.to, ToForm::translate);
  EXPECT_FALSE(has_rule(kept, "to"));
  EXPECT_TRUE(has_rule(kept, "to.rotate"));
}

// Either way the pruned architecture computes what the full one does (one simulation per
// process, so one test each).
TEST(ElaborationStages, WithoutToTheResultsKeepTheirBits) {
  SideBySide run(fp16_to_fp32_cr(), fp16_exact_rays());
  EXPECT_EQ(run.built.context().plan.to, ToForm::none);
  expect_identical_results(run.built.outcomes(), run.full.outcomes());
}

TEST(ElaborationStages, TranslatingTheInexactRaysKeepsTheirBits) {
  SideBySide run(fp16_to_fp32_cr(), fp16_inexact_rays());
  EXPECT_EQ(run.built.context().plan.to, ToForm::translate);
  expect_identical_results(run.built.outcomes(), run.full.outcomes());
}

// A TO word that cannot hold 1 (fixed point with one integer bit) cannot pass D = I through.
TEST(ElaborationStages, TranslationOnlyNeedsTosFormatToHoldTheIdentity) {
  Config c = pruned(tb::timing_config());
  Scene s = identity_scene(2);
  s.objects[1].position = {0, 0, 0.5};
  EXPECT_EQ(plan_of(c, s).to, ToForm::translate);
  c.stages[index(Stage::transform)].format = NumberFormat::fixed(1, 20);
  EXPECT_EQ(plan_of(c, s).to, ToForm::rotate);
}

// int_bits: auto sizes each fixed stage by the values it holds: D and the ROM words lie in
// [-1, 1] (two integer bits), the plane sums and t reach the scene's coordinates.
TEST(ElaborationStages, AutoIntegerBitsPerStage) {
  Config c = pruned(tb::timing_config());
  c.rom.ports = 0;
  c.set_format(NumberFormat::fixed(33, 20), true);
  c.stages[index(Stage::divider)].format = NumberFormat::fixed(37, 16);  // another word: mixed
  const Scene near = distinct_poses(3);
  const ElaborationPlan p = plan_of(c, near);
  EXPECT_LE(p.int_bits[index(Stage::matrix)], 2);
  EXPECT_GE(p.int_bits[index(Stage::plane)], 6);  // |values| of 30 and more
  EXPECT_LT(p.int_bits[index(Stage::plane)], 33);
  EXPECT_LT(p.int_bits[index(Stage::divider)], 37);
  int stage_rules = 0;
  for (const Elision& e : p.elided)
    if (e.rule == "arith.int_bits") {
      ++stage_rules;
      EXPECT_NE(e.block.find("top.datapath."), std::string::npos);
      EXPECT_NE(e.block, "top.datapath.int_bits");  // named per stage
    }
  EXPECT_EQ(stage_rules, 4);
  // Bit for bit the widest words' results.
  Config full = c;
  full.prune = false;
  const SinCosRom rom(c.rom);
  const ModelContext pc(c, near, rom, tb::period()), fc(full, near, rom, tb::period());
  for (Stage st : kStages)
    EXPECT_EQ(pc.config.format(st).int_bits, p.int_bits[index(st)]) << stage_name(st);
  const Measurements a = run_fast_engine(pc), b = run_fast_engine(fc);
  for (std::size_t r = 0; r < near.rays.size(); ++r)
    EXPECT_TRUE(same_bits(a.outcomes.results[r], b.outcomes.results[r])) << "ray " << r;
  EXPECT_LT(architecture_resources(pc.config, pc.plan).register_bits,
            architecture_resources(fc.config, fc.plan).register_bits);
}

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
