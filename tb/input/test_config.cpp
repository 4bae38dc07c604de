// Configuration loading: defaults, every key and enum value, strict rejection with file and line,
// `--set` overrides (and how their errors are named), and the JSON form written to stats.json.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/expect_input_error.h"
#include "input/config.h"
#include "util/input_error.h"

namespace fs = std::filesystem;
using namespace raycross;

namespace {

std::optional<InputError> config_error(const std::string& text,
                                       const std::vector<ConfigOverride>& overrides = {}) {
  return tb::input_error_of([&] { load_config_text(text, "c.yaml", overrides); });
}

#define EXPECT_CONFIG_ERROR(text, expected_line, fragment) \
  EXPECT_INPUT_ERROR(config_error(text), text, "c.yaml", expected_line, fragment)

// An error caused by the override `label` ("--set key=value"): named by it, without a line.
#define EXPECT_OVERRIDE_ERROR(text, overrides, label, fragment) \
  EXPECT_INPUT_ERROR(config_error(text, overrides), label, label, 0, fragment)

std::vector<ConfigOverride> sets(std::initializer_list<const char*> texts) {
  std::vector<ConfigOverride> out;
  for (const char* t : texts) out.push_back(parse_override(t));
  return out;
}

// Every field differs from its default.
const char* const kFullConfig = R"(kpr: 64
clock_period_ns: 2.5
arith: {format: fp64}
latency: {mul: 4, add: 2, div: 20, cmp: 3}
rom:
  values: table
  entries: 1024
  word_frac_bits: 16
  latency: 2
  ports: 4
mtr2: {pipelined: true}
to: {pipelined: true}
cr: {timing: pipelined}
cross:
  d1_latency: 0
  distribution_width: 4
  group_overhead: 3
  groups_in_flight: 2
  comparator: tree
fifo: {depth: 16}
trace:
  enabled: true
  file: out.vcd
  lanes: [0, 3, 5]
  start_cycle: 100
  end_cycle: 2000
)";

}  // namespace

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

// ---- rejections ------------------------------------------------------------------------------

TEST(ConfigReject, WrongTypes) {
  EXPECT_CONFIG_ERROR("kpr: abc\n", 1, "kpr must be an integer");
  EXPECT_CONFIG_ERROR("kpr: 1.5\n", 1, "kpr must be an integer");
  EXPECT_CONFIG_ERROR("kpr: \"8\"\n", 1, "kpr must be an integer");
  EXPECT_CONFIG_ERROR("kpr: [8]\n", 1, "kpr must be an integer");
  EXPECT_CONFIG_ERROR("kpr:\nfifo: {depth: 2}\n", 1, "kpr has no value");
  EXPECT_CONFIG_ERROR("kpr: 2\nrom:\n", 2, "rom has no value");
  EXPECT_CONFIG_ERROR("# header\nclock_period_ns: fast\n", 2, "clock_period_ns must be a number");
  EXPECT_CONFIG_ERROR("mtr2: {pipelined: yes}\n", 1, "mtr2.pipelined must be true or false");
  EXPECT_CONFIG_ERROR("to: {pipelined: 1}\n", 1, "to.pipelined must be true or false");
  EXPECT_CONFIG_ERROR("trace:\n  file: [a, b]\n", 2, "trace.file must be a string");
  EXPECT_CONFIG_ERROR("trace:\n  lanes: {a: 1}\n", 2, "trace.lanes must be a lane count");
  EXPECT_CONFIG_ERROR("trace:\n  lanes: abc\n", 2, "trace.lanes must be an integer");
}

TEST(ConfigReject, BadEnumValues) {
  EXPECT_CONFIG_ERROR("cr: {timing: fast}\n", 1, "cr.timing must be one of: sequential, pipelined");
  EXPECT_CONFIG_ERROR("rom:\n  values: exact\n", 2, "rom.values must be one of: ideal, table");
  EXPECT_CONFIG_ERROR("cross:\n  comparator: heap\n", 2, "cross.comparator must be one of");
  EXPECT_CONFIG_ERROR("arith: {format: fp8}\n", 1,
                      "arith.format must be one of: fp64, fp32, fp16, bf16, fixed");
  EXPECT_CONFIG_ERROR("arith: {format: fixed, rounding: up}\n", 1, "arith.rounding");
  EXPECT_CONFIG_ERROR("divider:\n  kind: srt\n", 2, "divider.kind must be one of");
  EXPECT_CONFIG_ERROR("arith: {format: fixed, int_bits: 30, frac_bits: 30}\n", 1,
                      "int_bits + frac_bits must be at most 53");
  EXPECT_CONFIG_ERROR("arith: {format: fixed, int_bits: 2}\ndivider: {kind: newton_raphson}\n", 2,
                      "needs the divider stage's int_bits >= 3");
  EXPECT_CONFIG_ERROR("latency:\n  by_format:\n    fp8: {mul: 1}\n", 3, "latency.by_format");
}

TEST(ConfigReject, OutOfRange) {
  EXPECT_CONFIG_ERROR("kpr: 0\n", 1, "kpr must be between 1 and 4096");
  EXPECT_CONFIG_ERROR("kpr: 4097\n", 1, "kpr must be between 1 and 4096");
  EXPECT_CONFIG_ERROR("kpr: -3\n", 1, "kpr must be between 1 and 4096");
  EXPECT_CONFIG_ERROR("clock_period_ns: 0\n", 1, "clock_period_ns must be > 0");
  EXPECT_CONFIG_ERROR("clock_period_ns: -1\n", 1, "clock_period_ns must be > 0");
  EXPECT_CONFIG_ERROR("clock_period_ns: .inf\n", 1, "finite");
  EXPECT_CONFIG_ERROR("clock_period_ns: .nan\n", 1, "finite");
  for (const char* key : {"mul", "add", "div", "cmp"}) {
    EXPECT_CONFIG_ERROR(std::string("latency:\n  ") + key + ": 0\n", 2,
                        std::string("latency.") + key + " must be between 1");
    EXPECT_CONFIG_ERROR(std::string("latency:\n  ") + key + ": -1\n", 2,
                        std::string("latency.") + key + " must be between 1");
  }
  EXPECT_CONFIG_ERROR("rom: {entries: 3}\n", 1, "rom.entries must be between 4 and 1048576");
  EXPECT_CONFIG_ERROR("rom: {entries: 1048577}\n", 1, "rom.entries");
  EXPECT_CONFIG_ERROR("rom: {word_frac_bits: 53}\n", 1,
                      "rom.word_frac_bits must be between 0 and 52");
  EXPECT_CONFIG_ERROR("rom: {word_frac_bits: -1}\n", 1, "rom.word_frac_bits");
  EXPECT_CONFIG_ERROR("rom: {latency: 0}\n", 1, "rom.latency must be between 1");
  EXPECT_CONFIG_ERROR("rom: {ports: -1}\n", 1, "rom.ports must be between 0 and 4096");
  EXPECT_CONFIG_ERROR("rom: {ports: 4097}\n", 1, "rom.ports must be between 0 and 4096");
  EXPECT_CONFIG_ERROR("cross: {d1_latency: -1}\n", 1, "cross.d1_latency must be between 0");
  EXPECT_CONFIG_ERROR("cross: {distribution_width: 0}\n", 1, "cross.distribution_width");
  EXPECT_CONFIG_ERROR("cross: {group_overhead: -2}\n", 1, "cross.group_overhead");
  EXPECT_CONFIG_ERROR("cross: {groups_in_flight: -1}\n", 1, "cross.groups_in_flight");
  EXPECT_CONFIG_ERROR("fifo: {depth: 0}\n", 1, "fifo.depth must be between 1 and 1024");
  EXPECT_CONFIG_ERROR("fifo: {depth: 1025}\n", 1, "fifo.depth must be between 1 and 1024");
  EXPECT_CONFIG_ERROR("trace: {lanes: 0}\n", 1, "trace.lanes must be between 1");
  EXPECT_CONFIG_ERROR("trace:\n  lanes: [0, -1]\n", 2, "trace.lanes[1] must be between 0");
  EXPECT_CONFIG_ERROR("trace:\n  lanes: [0, 2, 2]\n", 2, "lane 2 twice");
  EXPECT_CONFIG_ERROR("trace: {start_cycle: -1}\n", 1, "trace.start_cycle");
  EXPECT_CONFIG_ERROR("trace:\n  start_cycle: 10\n  end_cycle: 9\n", 3,
                      "trace.end_cycle must be 0 or >= trace.start_cycle");
  EXPECT_CONFIG_ERROR("trace: {file: \"\"}\n", 1, "trace.file is empty");
}

TEST(ConfigReject, UnknownKeysAndShapes) {
  EXPECT_CONFIG_ERROR("kpr: 8\nspeed: 3\n", 2, "unknown key 'speed'");
  EXPECT_CONFIG_ERROR("kpr: 8\nspeed: 3\n", 2, "allowed: kpr, clock_period_ns, arith");
  EXPECT_CONFIG_ERROR("rom:\n  entries: 8\n  size: 3\n", 3, "unknown key 'size' in rom");
  EXPECT_CONFIG_ERROR("rom:\n  entries: 8\n  size: 3\n", 3,
                      "allowed: values, entries, word_frac_bits, latency, ports");
  EXPECT_CONFIG_ERROR("cross: {comparator: tree, lanes: 2}\n", 1, "unknown key 'lanes' in cross");
  EXPECT_CONFIG_ERROR("trace: {enable: true}\n", 1, "unknown key 'enable' in trace");
  EXPECT_CONFIG_ERROR("rom: 5\n", 1, "rom must be a map");
  EXPECT_CONFIG_ERROR("kpr: 8\nfifo: [2]\n", 2, "fifo must be a map");
  EXPECT_CONFIG_ERROR("- kpr\n", 1, "must be a map");
}

TEST(ConfigReject, DuplicateKeysAndSyntax) {
  EXPECT_CONFIG_ERROR("kpr: 8\nfifo: {depth: 2}\nkpr: 16\n", 3, "duplicate key 'kpr'");
  EXPECT_CONFIG_ERROR("rom: {ports: 1, ports: 2}\n", 1, "duplicate key 'ports'");
  const std::optional<InputError> e = config_error("kpr: 8\nrom: {ports: 1\nfifo: 3\n");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), "c.yaml");
  EXPECT_GE(e->line(), 2);
  EXPECT_NE(e->reason().find("YAML"), std::string::npos);
}

TEST(ConfigReject, MissingFile) {
  try {
    load_config("/nonexistent/c.yaml");
    FAIL() << "accepted a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/c.yaml");
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
  }
}

// ---- overrides -------------------------------------------------------------------------------

TEST(ConfigOverrides, ParseOverride) {
  const ConfigOverride a = parse_override("kpr=64");
  EXPECT_EQ(a.key, "kpr");
  EXPECT_EQ(a.value, "64");
  const ConfigOverride b = parse_override("trace.file=a=b.vcd");
  EXPECT_EQ(b.key, "trace.file");
  EXPECT_EQ(b.value, "a=b.vcd");
  const ConfigOverride c = parse_override("rom.values=");
  EXPECT_EQ(c.key, "rom.values");
  EXPECT_EQ(c.value, "");
  for (const char* bad : {"kpr", "=64", ""}) {
    try {
      parse_override(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "--set");
      EXPECT_EQ(e.line(), 0);
      EXPECT_EQ(e.message().rfind("error: --set: ", 0), 0u) << e.message();
    }
  }
}

TEST(ConfigOverrides, ScalarsNestedKeysAndLists) {
  const Config c = load_config_text(
      kFullConfig, "c.yaml",
      sets({"kpr=128", "rom.values=ideal", "trace.lanes=[1, 2]", "cross.comparator=sequential",
            "mtr2.pipelined=false", "clock_period_ns=0.5"}));
  EXPECT_EQ(c.kpr, 128);
  EXPECT_EQ(c.rom.values, RomValues::ideal);
  EXPECT_EQ(c.rom.entries, 1024);  // the rest of the section stays
  EXPECT_EQ(c.trace.lanes, (std::vector<int>{1, 2}));
  EXPECT_EQ(c.cross.comparator, ComparatorKind::sequential);
  EXPECT_EQ(c.cross.distribution_width, 4);
  EXPECT_FALSE(c.mtr2.pipelined);
  EXPECT_EQ(c.clock_period_ns, 0.5);
}

TEST(ConfigOverrides, CreateMissingSectionsAndLaterOverridesWin) {
  const Config c = load_config_text("kpr: 8\n", "c.yaml",
                                    sets({"rom.entries=16", "kpr=2", "kpr=4", "fifo.depth=9"}));
  EXPECT_EQ(c.rom.entries, 16);
  EXPECT_EQ(c.rom.ports, Config().rom.ports);
  EXPECT_EQ(c.kpr, 4);
  EXPECT_EQ(c.fifo_depth, 9);
  const Config d = load_config_text("", "c.yaml", sets({"rom={values: table, entries: 64}"}));
  EXPECT_EQ(d.rom.values, RomValues::table);
  EXPECT_EQ(d.rom.entries, 64);
}

TEST(ConfigOverrides, BadValuesNameTheOverride) {
  EXPECT_OVERRIDE_ERROR("kpr: 8\n", sets({"kpr=0"}), "--set kpr=0",
                        "kpr must be between 1 and 4096");
  EXPECT_OVERRIDE_ERROR("kpr: 8\n", sets({"kpr=abc"}), "--set kpr=abc", "kpr must be an integer");
  EXPECT_OVERRIDE_ERROR("kpr: 8\n", sets({"kpr=1.5"}), "--set kpr=1.5", "kpr must be an integer");
  EXPECT_OVERRIDE_ERROR("", sets({"cr.timing=fast"}), "--set cr.timing=fast", "cr.timing");
  EXPECT_OVERRIDE_ERROR("", sets({"fifo.depth=0"}), "--set fifo.depth=0", "fifo.depth");
  EXPECT_OVERRIDE_ERROR("", sets({"trace.lanes=[1, -2]"}), "--set trace.lanes=[1, -2]",
                        "trace.lanes[1]");
  EXPECT_OVERRIDE_ERROR("", sets({"rom={values: table, entries: 3}"}),
                        "--set rom={values: table, entries: 3}", "rom.entries");
  EXPECT_OVERRIDE_ERROR("", sets({"arith.format=fp8"}), "--set arith.format=fp8", "fp64");
  EXPECT_OVERRIDE_ERROR("", sets({"kpr="}), "--set kpr=", "kpr has no value");
  EXPECT_OVERRIDE_ERROR("", sets({"kpr=[1,"}), "--set kpr=[1,", "cannot parse the value");
  const std::optional<InputError> e = config_error("", sets({"kpr=0"}));
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message(), "error: --set kpr=0: kpr must be between 1 and 4096, not 0");
}

TEST(ConfigOverrides, UnknownKeysNameTheOverride) {
  EXPECT_OVERRIDE_ERROR("", sets({"speed=3"}), "--set speed=3", "unknown key 'speed'");
  EXPECT_OVERRIDE_ERROR("rom: {entries: 8}\n", sets({"rom.size=3"}), "--set rom.size=3",
                        "unknown key 'size' in rom");
  EXPECT_OVERRIDE_ERROR("", sets({"engine.speed=3"}), "--set engine.speed=3",
                        "unknown key 'engine'");
  EXPECT_OVERRIDE_ERROR("kpr: 8\n", sets({"kpr.lanes=3"}), "--set kpr.lanes=3", "kpr is not a map");
  EXPECT_OVERRIDE_ERROR("", sets({"rom..entries=3"}), "--set rom..entries=3", "malformed key");
  EXPECT_OVERRIDE_ERROR("", sets({"rom.=3"}), "--set rom.=3", "malformed key");
}

TEST(ConfigOverrides, ErrorsInTheFileStillNameTheFile) {
  const std::optional<InputError> e =
      config_error("kpr: 8\nrom:\n  ports: -2\n", sets({"kpr=16", "rom.entries=64"}));
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), "c.yaml");
  EXPECT_EQ(e->line(), 3);
  EXPECT_NE(e->reason().find("rom.ports"), std::string::npos);
  // an override fixes the file's bad value
  EXPECT_EQ(load_config_text("rom:\n  ports: -2\n", "c.yaml", sets({"rom.ports=2"})).rom.ports, 2);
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

TEST(ConfigStages, RejectedWithTheirLine) {
  EXPECT_CONFIG_ERROR("arith:\n  stages:\n    cr: {format: fp16}\n", 3, "arith.stages");
  EXPECT_CONFIG_ERROR("arith:\n  stages:\n    plane: {format: fp8}\n", 3,
                      "arith.stages.plane.format must be one of");
  EXPECT_CONFIG_ERROR("arith:\n  stages:\n    plane: {width: 3}\n", 3, "width");
  EXPECT_CONFIG_ERROR("arith:\n  stages:\n    plane: fp16\n", 3, "arith.stages.plane");
  EXPECT_CONFIG_ERROR(
      "arith:\n  stages:\n    divider: {format: fixed, int_bits: 40, frac_bits: 20}\n", 3,
      "int_bits + frac_bits must be at most 53");
  EXPECT_CONFIG_ERROR(
      "arith: {stages: {divider: {format: fixed, int_bits: 2}}}\ndivider: {kind: newton_raphson}\n",
      2, "needs the divider stage's int_bits >= 3");
  // The same word in another stage is fine.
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
