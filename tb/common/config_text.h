// Configuration texts for the loader's tests: a configuration with every field changed from its
// default, `--set` overrides from their text, and the checks that a text (or an override) is
// refused with the file and line (or the override's name) and a reason.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "common/expect_input_error.h"
#include "input/config.h"

namespace raycross::tb {

inline std::optional<InputError> config_error(const std::string& text,
                                              const std::vector<ConfigOverride>& overrides = {}) {
  return input_error_of([&] { load_config_text(text, "c.yaml", overrides); });
}

inline std::vector<ConfigOverride> sets(std::initializer_list<const char*> texts) {
  std::vector<ConfigOverride> out;
  for (const char* t : texts) out.push_back(parse_override(t));
  return out;
}

// Every field differs from its default.
inline const char* const kFullConfig = R"(kpr: 64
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

}  // namespace raycross::tb

// The error must name c.yaml, the given line and contain the fragment.
#define EXPECT_CONFIG_ERROR(text, expected_line, fragment) \
  EXPECT_INPUT_ERROR(::raycross::tb::config_error(text), text, "c.yaml", expected_line, fragment)

// An error caused by the override `label` ("--set key=value"): named by it, without a line.
#define EXPECT_OVERRIDE_ERROR(text, overrides, label, fragment) \
  EXPECT_INPUT_ERROR(::raycross::tb::config_error(text, overrides), label, label, 0, fragment)
