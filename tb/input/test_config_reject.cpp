// Configuration rejections: every wrong type, enum value, range, key and shape refused with
// c.yaml, the line and the reason, one case per rule and variant.
#include <gtest/gtest.h>

#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "common/config_text.h"
#include "common/expect_input_error.h"
#include "input/config.h"
#include "util/input_error.h"

namespace raycross {
namespace {

using tb::Refusal;

class RefusedConfig : public ::testing::TestWithParam<Refusal> {};

TEST_P(RefusedConfig, ErrorNamesTheLineAndTheReason) {
  const Refusal& r = GetParam();
  EXPECT_CONFIG_ERROR(r.text, r.line, r.fragment);
}

INSTANTIATE_TEST_SUITE_P(
    Types, RefusedConfig,
    ::testing::Values(
        Refusal{"KprAWord", "kpr: abc\n", 1, "kpr must be an integer"},
        Refusal{"KprAFraction", "kpr: 1.5\n", 1, "kpr must be an integer"},
        Refusal{"KprAQuotedNumber", "kpr: \"8\"\n", 1, "kpr must be an integer"},
        Refusal{"KprAList", "kpr: [8]\n", 1, "kpr must be an integer"},
        Refusal{"KprWithoutValue", "kpr:\nfifo: {depth: 2}\n", 1, "kpr has no value"},
        Refusal{"SectionWithoutValue", "kpr: 2\nrom:\n", 2, "rom has no value"},
        Refusal{"ClockPeriodAWord", "# header\nclock_period_ns: fast\n", 2,
                "clock_period_ns must be a number"},
        Refusal{"Mtr2PipelinedYes", "mtr2: {pipelined: yes}\n", 1,
                "mtr2.pipelined must be true or false"},
        Refusal{"ToPipelinedOne", "to: {pipelined: 1}\n", 1, "to.pipelined must be true or false"},
        Refusal{"TraceFileAList", "trace:\n  file: [a, b]\n", 2, "trace.file must be a string"},
        Refusal{"TraceLanesAMap", "trace:\n  lanes: {a: 1}\n", 2,
                "trace.lanes must be a lane count"},
        Refusal{"TraceLanesAWord", "trace:\n  lanes: abc\n", 2, "trace.lanes must be an integer"}),
    tb::refusal_name);

INSTANTIATE_TEST_SUITE_P(
    Enums, RefusedConfig,
    ::testing::Values(
        Refusal{"CrTiming", "cr: {timing: fast}\n", 1,
                "cr.timing must be one of: sequential, pipelined"},
        Refusal{"RomValues", "rom:\n  values: exact\n", 2,
                "rom.values must be one of: ideal, table"},
        Refusal{"Comparator", "cross:\n  comparator: heap\n", 2, "cross.comparator must be one of"},
        Refusal{"ArithFormat", "arith: {format: fp8}\n", 1,
                "arith.format must be one of: fp64, fp32, fp16, bf16, fixed"},
        Refusal{"ArithRounding", "arith: {format: fixed, rounding: up}\n", 1, "arith.rounding"},
        Refusal{"DividerKind", "divider:\n  kind: srt\n", 2, "divider.kind must be one of"},
        Refusal{"FixedWordTooWide", "arith: {format: fixed, int_bits: 30, frac_bits: 30}\n", 1,
                "int_bits + frac_bits must be at most 53"},
        Refusal{"NewtonRaphsonNeedsThreeIntegerBits",
                "arith: {format: fixed, int_bits: 2}\ndivider: {kind: newton_raphson}\n", 2,
                "needs the divider stage's int_bits >= 3"},
        Refusal{"LatencyOfAnUnknownFormat", "latency:\n  by_format:\n    fp8: {mul: 1}\n", 3,
                "latency.by_format"}),
    tb::refusal_name);

std::vector<Refusal> ranges() {
  std::vector<Refusal> out = {
      {"KprZero", "kpr: 0\n", 1, "kpr must be between 1 and 4096"},
      {"KprAboveTheMaximum", "kpr: 4097\n", 1, "kpr must be between 1 and 4096"},
      {"KprNegative", "kpr: -3\n", 1, "kpr must be between 1 and 4096"},
      {"ClockPeriodZero", "clock_period_ns: 0\n", 1, "clock_period_ns must be > 0"},
      {"ClockPeriodNegative", "clock_period_ns: -1\n", 1, "clock_period_ns must be > 0"},
      {"ClockPeriodInfinite", "clock_period_ns: .inf\n", 1, "finite"},
      {"ClockPeriodNan", "clock_period_ns: .nan\n", 1, "finite"},
  };
  for (const auto& [key, name] : std::vector<std::pair<std::string, std::string>>{
           {"mul", "Mul"}, {"add", "Add"}, {"div", "Div"}, {"cmp", "Cmp"}}) {
    out.push_back({"Latency" + name + "Zero", "latency:\n  " + key + ": 0\n", 2,
                   "latency." + key + " must be between 1"});
    out.push_back({"Latency" + name + "Negative", "latency:\n  " + key + ": -1\n", 2,
                   "latency." + key + " must be between 1"});
  }
  const std::vector<Refusal> rest = {
      {"RomEntriesBelowTheMinimum", "rom: {entries: 3}\n", 1,
       "rom.entries must be between 4 and 1048576"},
      {"RomEntriesAboveTheMaximum", "rom: {entries: 1048577}\n", 1, "rom.entries"},
      {"RomWordFracBitsAboveTheMaximum", "rom: {word_frac_bits: 53}\n", 1,
       "rom.word_frac_bits must be between 0 and 52"},
      {"RomWordFracBitsNegative", "rom: {word_frac_bits: -1}\n", 1, "rom.word_frac_bits"},
      {"RomLatencyZero", "rom: {latency: 0}\n", 1, "rom.latency must be between 1"},
      {"RomPortsNegative", "rom: {ports: -1}\n", 1, "rom.ports must be between 0 and 4096"},
      {"RomPortsAboveTheMaximum", "rom: {ports: 4097}\n", 1,
       "rom.ports must be between 0 and 4096"},
      {"D1LatencyNegative", "cross: {d1_latency: -1}\n", 1, "cross.d1_latency must be between 0"},
      {"DistributionWidthZero", "cross: {distribution_width: 0}\n", 1, "cross.distribution_width"},
      {"GroupOverheadNegative", "cross: {group_overhead: -2}\n", 1, "cross.group_overhead"},
      {"GroupsInFlightNegative", "cross: {groups_in_flight: -1}\n", 1, "cross.groups_in_flight"},
      {"FifoDepthZero", "fifo: {depth: 0}\n", 1, "fifo.depth must be between 1 and 1024"},
      {"FifoDepthAboveTheMaximum", "fifo: {depth: 1025}\n", 1,
       "fifo.depth must be between 1 and 1024"},
      {"TraceLanesZero", "trace: {lanes: 0}\n", 1, "trace.lanes must be between 1"},
      {"TraceLaneNegative", "trace:\n  lanes: [0, -1]\n", 2, "trace.lanes[1] must be between 0"},
      {"TraceLaneTwice", "trace:\n  lanes: [0, 2, 2]\n", 2, "lane 2 twice"},
      {"TraceStartNegative", "trace: {start_cycle: -1}\n", 1, "trace.start_cycle"},
      {"TraceEndBeforeStart", "trace:\n  start_cycle: 10\n  end_cycle: 9\n", 3,
       "trace.end_cycle must be 0 or >= trace.start_cycle"},
      {"TraceFileEmpty", "trace: {file: \"\"}\n", 1, "trace.file is empty"},
  };
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

INSTANTIATE_TEST_SUITE_P(Ranges, RefusedConfig, ::testing::ValuesIn(ranges()), tb::refusal_name);

INSTANTIATE_TEST_SUITE_P(
    Keys, RefusedConfig,
    ::testing::Values(
        Refusal{"UnknownTopLevelKey", "kpr: 8\nspeed: 3\n", 2, "unknown key 'speed'"},
        Refusal{"UnknownTopLevelKeyListsTheAllowed", "kpr: 8\nspeed: 3\n", 2,
                "allowed: kpr, clock_period_ns, arith"},
        Refusal{"UnknownRomKey", "rom:\n  entries: 8\n  size: 3\n", 3, "unknown key 'size' in rom"},
        Refusal{"UnknownRomKeyListsTheAllowed", "rom:\n  entries: 8\n  size: 3\n", 3,
                "allowed: values, entries, word_frac_bits, latency, ports"},
        Refusal{"UnknownCrossKey", "cross: {comparator: tree, lanes: 2}\n", 1,
                "unknown key 'lanes' in cross"},
        Refusal{"UnknownTraceKey", "trace: {enable: true}\n", 1, "unknown key 'enable' in trace"},
        Refusal{"SectionAScalar", "rom: 5\n", 1, "rom must be a map"},
        Refusal{"SectionAList", "kpr: 8\nfifo: [2]\n", 2, "fifo must be a map"},
        Refusal{"DocumentAList", "- kpr\n", 1, "must be a map"},
        Refusal{"DuplicateTopLevelKey", "kpr: 8\nfifo: {depth: 2}\nkpr: 16\n", 3,
                "duplicate key 'kpr'"},
        Refusal{"DuplicateKeyInAFlowMap", "rom: {ports: 1, ports: 2}\n", 1,
                "duplicate key 'ports'"}),
    tb::refusal_name);

// Per-stage formats (arith.stages).
INSTANTIATE_TEST_SUITE_P(
    Stages, RefusedConfig,
    ::testing::Values(
        Refusal{"UnknownStage", "arith:\n  stages:\n    cr: {format: fp16}\n", 3, "arith.stages"},
        Refusal{"UnknownFormat", "arith:\n  stages:\n    plane: {format: fp8}\n", 3,
                "arith.stages.plane.format must be one of"},
        Refusal{"UnknownKey", "arith:\n  stages:\n    plane: {width: 3}\n", 3, "width"},
        Refusal{"StageAScalar", "arith:\n  stages:\n    plane: fp16\n", 3, "arith.stages.plane"},
        Refusal{"FixedWordTooWide",
                "arith:\n  stages:\n    divider: {format: fixed, int_bits: 40, frac_bits: 20}\n", 3,
                "int_bits + frac_bits must be at most 53"},
        Refusal{"NewtonRaphsonNeedsThreeIntegerBits",
                "arith: {stages: {divider: {format: fixed, int_bits: 2}}}\n"
                "divider: {kind: newton_raphson}\n",
                2, "needs the divider stage's int_bits >= 3"}),
    tb::refusal_name);

// ---- rejections whose line is not one number -------------------------------------------------

TEST(ConfigReject, YamlSyntaxError) {
  const std::optional<InputError> e = tb::config_error("kpr: 8\nrom: {ports: 1\nfifo: 3\n");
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

}  // namespace
}  // namespace raycross
