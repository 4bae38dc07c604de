// `--set key=value` overrides of the configuration: how they parse, what they change, and how
// their errors are named (by the override, without a line) while the file's stay the file's.
#include <gtest/gtest.h>

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "common/config_text.h"
#include "input/config.h"
#include "util/input_error.h"

namespace raycross {
namespace {

using tb::config_error;
using tb::kFullConfig;
using tb::sets;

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

// One refused override: the file text it applies to, the override and a fragment of the reason.
struct OverrideRefusal {
  std::string name;  // the case's name in the test list
  std::string text;
  std::string set;  // key=value
  std::string fragment;
};

std::ostream& operator<<(std::ostream& os, const OverrideRefusal& r) { return os << r.name; }

class RefusedOverride : public ::testing::TestWithParam<OverrideRefusal> {};

// Named "--set key=value", without a line.
TEST_P(RefusedOverride, ErrorNamesTheOverride) {
  const OverrideRefusal& r = GetParam();
  const std::string label = "--set " + r.set;
  EXPECT_OVERRIDE_ERROR(r.text, sets({r.set.c_str()}), label, r.fragment);
}

std::string override_case_name(const ::testing::TestParamInfo<OverrideRefusal>& info) {
  return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(
    Values, RefusedOverride,
    ::testing::Values(
        OverrideRefusal{"KprZero", "kpr: 8\n", "kpr=0", "kpr must be between 1 and 4096"},
        OverrideRefusal{"KprAWord", "kpr: 8\n", "kpr=abc", "kpr must be an integer"},
        OverrideRefusal{"KprAFraction", "kpr: 8\n", "kpr=1.5", "kpr must be an integer"},
        OverrideRefusal{"CrTimingUnknown", "", "cr.timing=fast", "cr.timing"},
        OverrideRefusal{"FifoDepthZero", "", "fifo.depth=0", "fifo.depth"},
        OverrideRefusal{"TraceLaneNegative", "", "trace.lanes=[1, -2]", "trace.lanes[1]"},
        OverrideRefusal{"RomMapWithTooFewEntries", "", "rom={values: table, entries: 3}",
                        "rom.entries"},
        OverrideRefusal{"ArithFormatUnknown", "", "arith.format=fp8", "fp64"},
        OverrideRefusal{"KprWithoutValue", "", "kpr=", "kpr has no value"},
        OverrideRefusal{"ValueNotYaml", "", "kpr=[1,", "cannot parse the value"}),
    override_case_name);

INSTANTIATE_TEST_SUITE_P(
    Keys, RefusedOverride,
    ::testing::Values(
        OverrideRefusal{"UnknownTopLevelKey", "", "speed=3", "unknown key 'speed'"},
        OverrideRefusal{"UnknownRomKey", "rom: {entries: 8}\n", "rom.size=3",
                        "unknown key 'size' in rom"},
        OverrideRefusal{"UnknownSection", "", "engine.speed=3", "unknown key 'engine'"},
        OverrideRefusal{"KeyUnderAScalar", "kpr: 8\n", "kpr.lanes=3", "kpr is not a map"},
        OverrideRefusal{"EmptyKeyPart", "", "rom..entries=3", "malformed key"},
        OverrideRefusal{"TrailingDot", "", "rom.=3", "malformed key"}),
    override_case_name);

TEST(ConfigOverrides, TheMessageNamesTheOverride) {
  const std::optional<InputError> e = config_error("", sets({"kpr=0"}));
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message(), "error: --set kpr=0: kpr must be between 1 and 4096, not 0");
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

}  // namespace
}  // namespace raycross
