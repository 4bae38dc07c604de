// Configuration loading: defaults, every key and enum value, per-stage formats, and the JSON form
// written to stats.json. Rejections are in test_config_reject.cpp, `--set` overrides in
// test_config_overrides.cpp.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/config_text.h"
#include "input/config.h"
#include "util/input_error.h"

namespace fs = std::filesystem;
using namespace raycross;
using raycross::tb::kFullConfig;
using raycross::tb::sets;

// ---- values ----------------------------------------------------------------------------------

TEST(ConfigLoad, EmptyFileGivesTheDefaults) {
  const Config c = load_config_text("", "c.yaml");
  const Config d;
  EXPECT_EQ(c.file, "c.yaml");
  EXPECT_EQ(c.kpr, d.kpr);
  EXPECT_EQ(c.clock_period_ns, d.clock_period_ns);
  EXPECT_EQ(c.latency.div, d.latency.div);
  EXPECT_EQ(c.rom.entries, d.rom.entries);
  EXPECT_EQ(c.fifo_depth, d.fifo_depth);
  EXPECT_EQ(c.trace.lanes, d.trace.lanes);
  // the same through JSON, every key
  nlohmann::json expected = config_to_json(d);
  expected["file"] = "c.yaml";
  EXPECT_EQ(config_to_json(c), expected);
  EXPECT_EQ(config_to_json(load_config_text("# only a comment\n", "c.yaml")), expected);
  EXPECT_EQ(config_to_json(load_config_text("rom: {}\ntrace: {}\n", "c.yaml")), expected);
}

TEST(ConfigLoad, EveryFieldIsRead) {
  const Config c = load_config_text(kFullConfig, "c.yaml");
  EXPECT_EQ(c.kpr, 64);
  EXPECT_EQ(c.clock_period_ns, 2.5);
  EXPECT_EQ(c.arith.format, NumberFormat::fp64());
  EXPECT_EQ(c.latency.mul, 4);
  EXPECT_EQ(c.latency.add, 2);
  EXPECT_EQ(c.latency.div, 20);
  EXPECT_EQ(c.latency.cmp, 3);
  EXPECT_EQ(c.rom.values, RomValues::table);
  EXPECT_EQ(c.rom.entries, 1024);
  EXPECT_EQ(c.rom.word_frac_bits, 16);
  EXPECT_EQ(c.rom.latency, 2);
  EXPECT_EQ(c.rom.ports, 4);
  EXPECT_TRUE(c.mtr2.pipelined);
  EXPECT_TRUE(c.to.pipelined);
  EXPECT_EQ(c.cr.timing, CrTiming::pipelined);
  EXPECT_EQ(c.cross.d1_latency, 0);
  EXPECT_EQ(c.cross.distribution_width, 4);
  EXPECT_EQ(c.cross.group_overhead, 3);
  EXPECT_EQ(c.cross.groups_in_flight, 2);
  EXPECT_EQ(c.cross.comparator, ComparatorKind::tree);
  EXPECT_EQ(c.fifo_depth, 16);
  EXPECT_TRUE(c.trace.enabled);
  EXPECT_EQ(c.trace.file, "out.vcd");
  EXPECT_EQ(c.trace.lanes, (std::vector<int>{0, 3, 5}));
  EXPECT_EQ(c.trace.start_cycle, 100u);
  EXPECT_EQ(c.trace.end_cycle, 2000u);
}

TEST(ConfigLoad, MissingKeysInASectionKeepTheirDefaults) {
  const Config c = load_config_text("rom: {ports: 3}\nlatency: {div: 7}\n", "c.yaml");
  const Config d;
  EXPECT_EQ(c.rom.ports, 3);
  EXPECT_EQ(c.rom.entries, d.rom.entries);
  EXPECT_EQ(c.rom.values, d.rom.values);
  EXPECT_EQ(c.latency.div, 7);
  EXPECT_EQ(c.latency.mul, d.latency.mul);
}

TEST(ConfigLoad, EveryEnumValueIsAccepted) {
  EXPECT_EQ(load_config_text("rom: {values: ideal}", "c").rom.values, RomValues::ideal);
  EXPECT_EQ(load_config_text("rom: {values: table}", "c").rom.values, RomValues::table);
  EXPECT_EQ(load_config_text("cr: {timing: sequential}", "c").cr.timing, CrTiming::sequential);
  EXPECT_EQ(load_config_text("cr: {timing: pipelined}", "c").cr.timing, CrTiming::pipelined);
  EXPECT_EQ(load_config_text("cross: {comparator: sequential}", "c").cross.comparator,
            ComparatorKind::sequential);
  EXPECT_EQ(load_config_text("cross: {comparator: tree}", "c").cross.comparator,
            ComparatorKind::tree);
  EXPECT_EQ(load_config_text("arith: {format: fp64}", "c").arith.format, NumberFormat::fp64());
  EXPECT_EQ(load_config_text("arith: {format: \"fp64\"}", "c").arith.format, NumberFormat::fp64());
  EXPECT_TRUE(load_config_text("mtr2: {pipelined: true}", "c").mtr2.pipelined);
  EXPECT_FALSE(load_config_text("mtr2: {pipelined: false}", "c").mtr2.pipelined);
  EXPECT_TRUE(load_config_text("to: {pipelined: True}", "c").to.pipelined);
  EXPECT_FALSE(load_config_text("trace: {enabled: FALSE}", "c").trace.enabled);
}

TEST(ConfigLoad, RangeLimitsAreInclusive) {
  EXPECT_EQ(load_config_text("kpr: 1", "c").kpr, 1);
  EXPECT_EQ(load_config_text("kpr: 4096", "c").kpr, 4096);
  EXPECT_EQ(load_config_text("kpr: +12", "c").kpr, 12);
  EXPECT_EQ(load_config_text("fifo: {depth: 1}", "c").fifo_depth, 1);
  EXPECT_EQ(load_config_text("fifo: {depth: 1024}", "c").fifo_depth, 1024);
  EXPECT_EQ(load_config_text("rom: {entries: 4}", "c").rom.entries, 4);
  EXPECT_EQ(load_config_text("rom: {entries: 1048576}", "c").rom.entries, 1048576);
  EXPECT_EQ(load_config_text("rom: {word_frac_bits: 52}", "c").rom.word_frac_bits, 52);
  EXPECT_EQ(load_config_text("rom: {ports: 4096}", "c").rom.ports, 4096);
  EXPECT_EQ(load_config_text("rom: {ports: 0}", "c").rom.ports, 0);  // a private ROM per lane
  EXPECT_EQ(
      load_config_text("cross: {group_overhead: 0, groups_in_flight: 0}", "c").cross.group_overhead,
      0);
  EXPECT_EQ(load_config_text("clock_period_ns: 1e-3", "c").clock_period_ns, 1e-3);
  EXPECT_EQ(load_config_text("trace: {start_cycle: 5, end_cycle: 5}", "c").trace.end_cycle, 5u);
  EXPECT_EQ(load_config_text("trace: {start_cycle: 5, end_cycle: 0}", "c").trace.end_cycle, 0u);
  EXPECT_EQ(load_config_text("trace: {start_cycle: 9000000000}", "c").trace.start_cycle,
            9000000000u);
}

TEST(ConfigLoad, LanesAsACountMeanTheFirstNLanes) {
  EXPECT_EQ(load_config_text("trace: {lanes: 3}", "c").trace.lanes, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(load_config_text("trace: {lanes: [7]}", "c").trace.lanes, (std::vector<int>{7}));
  // An empty list would trace no lane silently.
  EXPECT_CONFIG_ERROR("trace:\n  lanes: []\n", 2, "lists no lane");
  EXPECT_EQ(load_config_text("kpr: 2", "c").trace.lanes,
            (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
}

TEST(ConfigLoad, ListedLanesMustExist) {
  EXPECT_CONFIG_ERROR("kpr: 8\ntrace:\n  lanes: [0, 8]\n", 3, "trace.lanes");
  EXPECT_EQ(load_config_text("kpr: 9\ntrace: {lanes: [0, 8]}", "c").trace.lanes,
            (std::vector<int>{0, 8}));
}

TEST(ConfigLoad, FromAFile) {
  const fs::path dir = fs::temp_directory_path() / ("raycross_config_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "c.yaml").string();
  std::ofstream(path) << "kpr: 16\nrom: {latency: 3}\n";
  const Config c = load_config(path, sets({"rom.latency=5"}));
  EXPECT_EQ(c.file, path);
  EXPECT_EQ(c.kpr, 16);
  EXPECT_EQ(c.rom.latency, 5);
  std::ofstream(path) << "kpr: 16\nrom: {latency: 0}\n";
  try {
    load_config(path);
    ADD_FAILURE() << "accepted rom.latency 0";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 2);
  }
  fs::remove_all(dir);
}

// ---- JSON ------------------------------------------------------------------------------------

TEST(ConfigJson, HasEveryKeyNestedLikeTheYaml) {
  const nlohmann::json j = config_to_json(load_config_text(kFullConfig, "c.yaml"));
  EXPECT_EQ(j.at("file"), "c.yaml");
  EXPECT_EQ(j.at("kpr"), 64);
  EXPECT_EQ(j.at("clock_period_ns"), 2.5);
  EXPECT_EQ(j.at("arith").at("format"), "fp64");
  EXPECT_EQ(j.at("latency"), (nlohmann::json{{"mul", 4},
                                             {"add", 2},
                                             {"div", 20},
                                             {"cmp", 3},
                                             {"by_format", nlohmann::json::object()}}));
  EXPECT_EQ(j.at("rom"), (nlohmann::json{{"values", "table"},
                                         {"entries", 1024},
                                         {"interpolation", "nearest"},
                                         {"word_frac_bits", 16},
                                         {"latency", 2},
                                         {"ports", 4}}));
  EXPECT_EQ(j.at("mtr2").at("pipelined"), true);
  EXPECT_EQ(j.at("to").at("pipelined"), true);
  EXPECT_EQ(j.at("cr").at("timing"), "pipelined");
  EXPECT_EQ(j.at("cross"), (nlohmann::json{{"d1_latency", 0},
                                           {"distribution_width", 4},
                                           {"group_overhead", 3},
                                           {"groups_in_flight", 2},
                                           {"comparator", "tree"}}));
  EXPECT_EQ(j.at("fifo").at("depth"), 16);
  EXPECT_EQ(j.at("trace"), (nlohmann::json{{"enabled", true},
                                           {"file", "out.vcd"},
                                           {"lanes", {0, 3, 5}},
                                           {"start_cycle", 100},
                                           {"end_cycle", 2000}}));
  EXPECT_EQ(j.at("sim").at("engine"), "auto");
  EXPECT_EQ(j.size(), 20u);
  const nlohmann::json d = config_to_json(Config());
  EXPECT_EQ(d.at("rom").at("values"), "ideal");
  EXPECT_EQ(d.at("cr").at("timing"), "sequential");
  EXPECT_EQ(d.at("cross").at("comparator"), "sequential");
  EXPECT_TRUE(d.at("trace").at("lanes").is_array());
}

TEST(ConfigLoad, SimEngine) {
  EXPECT_EQ(load_config_text("sim: {engine: threads}", "c").sim_engine, SimEngine::threads);
  EXPECT_EQ(load_config_text("sim: {engine: fast}", "c").sim_engine, SimEngine::fast);
  EXPECT_EQ(load_config_text("", "c").sim_engine, SimEngine::automatic);
  EXPECT_CONFIG_ERROR("sim:\n  engine: quick\n", 2, "sim.engine");
}

TEST(ConfigLoad, ErrorRaysAll) {
  const Config all = load_config_text("error: {rays: all, max_pairs: 10}", "c");
  EXPECT_TRUE(all.error.all_rays);
  EXPECT_EQ(config_to_json(all)["error"]["rays"], "all");
  // The JSON form loads back to the same choice.
  nlohmann::json body = config_to_json(all);
  body.erase("file");
  EXPECT_TRUE(load_config_text(body.dump(), "c").error.all_rays);
  const Config some = load_config_text("error: {rays: 17}", "c");
  EXPECT_FALSE(some.error.all_rays);
  EXPECT_EQ(some.error.rays, 17);
  EXPECT_CONFIG_ERROR("error:\n  rays: every\n", 2, "an integer or all, not 'every'");
  EXPECT_CONFIG_ERROR("error:\n  rays: '12'\n", 2, "error.rays");
  EXPECT_CONFIG_ERROR("error:\n  rays: -1\n", 2, "error.rays");
}

TEST(ConfigJson, RoundTripsThroughTheLoader) {
  // JSON is YAML: the resolved configuration, without its file name, loads back to itself.
  for (const char* text : {"", kFullConfig}) {
    SCOPED_TRACE(text);
    const nlohmann::json first = config_to_json(load_config_text(text, "a.yaml"));
    nlohmann::json body = first;
    body.erase("file");
    const nlohmann::json second = config_to_json(load_config_text(body.dump(), "a.yaml"));
    EXPECT_EQ(second, first);
  }
}

// ---- per-stage formats (arith.stages) -----------------------------------------------------------

TEST(ConfigStages, EachStageInheritsArithKeyByKey) {
  const Config c = load_config_text(
      "arith:\n"
      "  format: fixed\n"
      "  int_bits: 12\n"
      "  frac_bits: 20\n"
      "  stages:\n"
      "    plane: {format: fp16}\n"
      "    divider: {frac_bits: 16, overflow: wrap}\n",
      "c.yaml");
  EXPECT_EQ(c.format(Stage::matrix), NumberFormat::fixed(12, 20));
  EXPECT_EQ(c.format(Stage::transform), NumberFormat::fixed(12, 20));
  EXPECT_EQ(c.format(Stage::plane), NumberFormat::fp16());
  EXPECT_EQ(c.format(Stage::divider),
            NumberFormat::fixed(12, 16, FixedRounding::nearest_even, FixedOverflow::wrap));
  EXPECT_FALSE(c.uniform_format());
  EXPECT_EQ(
      c.format_name(),
      "matrix=fixed(12.20,nearest_even,saturate),transform=fixed(12.20,nearest_even,saturate),"
      "plane=fp16,divider=fixed(12.16,nearest_even,wrap)");
  // Without stages, or with stages that repeat arith, one format throughout.
  EXPECT_TRUE(load_config_text("arith: {format: fp32}\n", "c").uniform_format());
  const Config same =
      load_config_text("arith: {format: fp32, stages: {plane: {format: fp32}}}\n", "c");
  EXPECT_TRUE(same.uniform_format());
  EXPECT_EQ(same.format_name(), "fp32");
  // int_bits: auto is inherited, and sized from the stage's own fractional bits.
  const Config a = load_config_text(
      "arith: {format: fixed, int_bits: auto, frac_bits: 20, stages: {divider: {frac_bits: 10}}}\n",
      "c");
  EXPECT_TRUE(a.stages[index(Stage::divider)].int_bits_auto);
  EXPECT_EQ(a.format(Stage::divider).int_bits, 43);
  EXPECT_EQ(a.format(Stage::matrix).int_bits, 33);
}

TEST(ConfigStages, SetOverridesReachOneStage) {
  const Config c =
      load_config_text("arith: {format: fp64}\n", "c.yaml",
                       sets({"arith.stages.divider.format=fp32", "arith.format=bf16"}));
  EXPECT_EQ(c.format(Stage::matrix), NumberFormat::bf16());
  EXPECT_EQ(c.format(Stage::divider), NumberFormat::fp32());
}

// The divider's word rule (test_config_reject.cpp) binds the divider stage alone: the same word
// in another stage is fine.
TEST(ConfigStages, NewtonRaphsonsWordRuleLeavesTheOtherStagesAlone) {
  EXPECT_NO_THROW(load_config_text(
      "arith: {stages: {plane: {format: fixed, int_bits: 2}}}\ndivider: {kind: newton_raphson}\n",
      "c"));
}

TEST(ConfigStages, UnitLatenciesFollowEachStagesFormat) {
  const Config c = load_config_text(
      "arith: {format: fp32, stages: {plane: {format: fp16}, divider: {format: fp64}}}\n"
      "latency: {mul: 5, add: 2, div: 20, cmp: 1,\n"
      "          by_format: {fp32: {mul: 2, div: 8}, fp16: {mul: 1, add: 1}}}\n",
      "c.yaml");
  const UnitLatencies m = c.units(Stage::matrix), p = c.units(Stage::plane),
                      q = c.units(Stage::divider);
  EXPECT_EQ(m.mul, 2);  // fp32's row
  EXPECT_EQ(m.div, 8);
  EXPECT_EQ(m.add, 2);  // not in the row: latency.add
  EXPECT_EQ(p.mul, 1);
  EXPECT_EQ(p.add, 1);
  EXPECT_EQ(p.div, 20);
  EXPECT_EQ(q.mul, 5);  // fp64 has no row: the values as written
  EXPECT_EQ(q.div, 20);
  // The JSON form keeps the written values and reloads to the same stages.
  nlohmann::json j = config_to_json(c);
  EXPECT_EQ(j["latency"]["mul"], 5);
  EXPECT_EQ(j["arith"]["stages"]["plane"]["format"], "fp16");
  j.erase("file");
  const Config back = load_config_text(j.dump(), "c.yaml");
  for (Stage s : kStages) {
    EXPECT_EQ(back.format(s), c.format(s)) << stage_name(s);
    EXPECT_EQ(back.units(s).mul, c.units(s).mul) << stage_name(s);
  }
}

// ---- shipped configurations ------------------------------------------------------------------

TEST(ShippedConfigs, LoadAndListEveryKey) {
#ifdef RAYCROSS_SOURCE_DIR
  const std::string root = RAYCROSS_SOURCE_DIR;
#else
  const std::string root = ".";
#endif
  const fs::path dir = fs::path(root) / "configs";
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    try {
      load_config(entry.path().string());
    } catch (const InputError& e) {
      ADD_FAILURE() << e.message();
    }
    ++count;
  }
  EXPECT_GE(count, 1);
  // default.yaml documents every key (config.h): each key of the resolved form appears in it.
  const fs::path def = dir / "default.yaml";
  ASSERT_TRUE(fs::exists(def));
  const YAML::Node doc = YAML::LoadFile(def.string());
  const nlohmann::json keys = config_to_json(Config());
  for (const auto& [key, value] : keys.items()) {
    if (key == "file") continue;
    ASSERT_TRUE(doc[key]) << key;
    if (value.is_object())
      for (const auto& [sub, unused] : value.items()) {
        (void)unused;
        EXPECT_TRUE(doc[key][sub]) << key << "." << sub;
      }
  }
}
