// Scene-driven elaboration: each rule on a scene that triggers it and on one that does not, per
// stage too. The pruned model's cycles and results against the full one are in
// test_elaboration_cycles.cpp; what the blocks cost in test_resource_cost.cpp.
#include <gtest/gtest.h>

#include <cstring>

#include "architecture/resources.h"
#include "common/elaboration_bench.h"
#include "engine/fast_engine.h"
#include "util/input_error.h"

namespace raycross {
namespace {

using tb::cube_row_scene;
using tb::distinct_poses;
using tb::expect_identical_results;
using tb::has_rule;
using tb::identity_scene;
using tb::plan_of;
using tb::posed_row;
using tb::pruned;
using tb::same_bits;
using tb::SideBySide;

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
  // Objects after the ones that read every node change nothing (the count stops there).
  Scene more = posed_row(
      9, [](std::size_t i) { return glm::dvec3(90.0 * static_cast<double>(i % 4), 45.0, 0); });
  EXPECT_EQ(plan_of(c, more).rom_entries, 4u);
  more.objects.resize(2);  // 0, 90 and 45 degrees (a tie, to the even node 0): nodes 0 and 1
  EXPECT_EQ(plan_of(c, more).rom_entries, 2u);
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
}  // namespace
}  // namespace raycross
