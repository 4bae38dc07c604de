#include "input/config_schema.h"

#include "input/config_key_factories.h"

#include <algorithm>
#include <limits>
#include <sstream>
#include <type_traits>

#include "util/json_text.h"

namespace raycross {

namespace {

using namespace config_keys;

// The five keys of a number format at `prefix` (arith, or arith.stages.NAME); `choice(c)` is
// its FormatChoice.
template <class Choice>
void format_keys(std::vector<ConfigKey>& out, const std::string& prefix, int stage,
                 const std::string& what, Choice choice) {
  using F = ConfigReading::Field;
  out.push_back(
      marking(choice_key(
                  prefix + ".format", kFormatWords,
                  what + ": fp64, fp32, fp16, bf16 (IEEE, round to nearest even, the format's "
                         "range and subnormals) or fixed (two's complement, sc_fix)",
                  [choice](auto& c) -> auto& { return choice(c).format.kind; }),
              stage, F::kFormat));
  out.push_back(marking(
      integer_or_word_key(
          prefix + ".int_bits", 1, 52, "auto", "bits",
          "fixed: integer bits including the sign (int_bits + frac_bits <= 53); auto: as many "
          "as the scene's values need (docs/elaboration.md)",
          [choice](Config& c, ConfigReading&, bool is_auto, std::int64_t bits) {
            choice(c).int_bits_auto = is_auto;
            if (!is_auto) choice(c).format.int_bits = static_cast<int>(bits);
          },
          [choice](const Config& c) {
            return int_or_auto(choice(c).int_bits_auto, choice(c).format.int_bits);
          }),
      stage, F::kIntBits));
  out.push_back(marking(integer_key(
                            prefix + ".frac_bits", 0, 52, "bits", "fixed: fractional bits",
                            [choice](auto& c) -> auto& { return choice(c).format.frac_bits; }),
                        stage, F::kFracBits));
  out.push_back(
      marking(choice_key(
                  prefix + ".rounding", kRoundingWords,
                  "fixed: nearest_even, nearest (ties towards +inf), truncate (towards -inf) or "
                  "truncate_zero",
                  [choice](auto& c) -> auto& { return choice(c).format.rounding; }),
              stage, F::kRounding));
  out.push_back(marking(choice_key(
                            prefix + ".overflow", kOverflowWords, "fixed: saturate or wrap",
                            [choice](auto& c) -> auto& { return choice(c).format.overflow; }),
                        stage, F::kOverflow));
}

// The row of latency.by_format for `format`, made when the file first names it.
LatencyConfig::FormatRow& by_format_row(Config& c, const std::string& format) {
  for (LatencyConfig::FormatRow& row : c.latency.by_format)
    if (row.format == format) return row;
  c.latency.by_format.push_back({format, 0, 0, 0, 0});
  return c.latency.by_format.back();
}
const LatencyConfig::FormatRow* find_row(const Config& c, const std::string& format) {
  for (const LatencyConfig::FormatRow& row : c.latency.by_format)
    if (row.format == format) return &row;
  return nullptr;
}
int& unit_of(LatencyConfig::FormatRow& row, int unit) {
  int* slots[] = {&row.mul, &row.add, &row.div, &row.cmp};
  return *slots[unit];
}
int unit_of(const LatencyConfig::FormatRow& row, int unit) {
  const int slots[] = {row.mul, row.add, row.div, row.cmp};
  return slots[unit];
}

std::vector<ConfigKey> make_schema() {
  std::vector<ConfigKey> s;
  s.push_back(integer_key(
      "kpr", 1, kMaxLanes, "lanes", "parallel lanes (MTR2 + TO + CR each); any count, not only 2^n",
      [](auto& c) -> auto& { return c.kpr; }));
  {
    ConfigKey k = number_key(
        "clock_period_ns", 0.0, false, "ns",
        "length of one cycle: the VCD's time axis and the absolute figures "
        "(time_per_ray_ns, rays_per_second, power_w); no cycle count "
        "depends on it",
        [](auto& c) -> auto& { return c.clock_period_ns; });
    k.read = [r = k.read](const YamlReader& y, const YAML::Node& n, Config& c,
                          ConfigReading& reading) {
      r(y, n, c, reading);
      c.clock_period_at = y.where(n, "clock_period_ns");
    };
    s.push_back(k);
  }

  format_keys(
      s, "arith", -1, "the datapath's number format, rounded after every operation",
      [](auto& c) -> auto& { return c.arith; });
  for (Stage st : kStages) {
    const std::string name = stage_name(st);
    const std::size_t i = index(st);
    format_keys(
        s, "arith.stages." + name, static_cast<int>(i),
        "the " + name + " stage's own format (the keys not given are arith's)",
        [i](auto& c) -> auto& { return c.stages[i]; });
  }

  const char* const unit_meaning[] = {"M1, one multiplier", "A1, one adder",
                                      "the divider of t = -dev/div", "one comparator"};
  const auto unit = [](auto& l, int u) -> auto& {
    return u == 0 ? l.mul : u == 1 ? l.add : u == 2 ? l.div : l.cmp;
  };
  for (int u = 0; u < 4; ++u) {
    ConfigKey k = integer_key(
        std::string("latency.") + kUnits[u], 1, kMaxCycles, "cycles", unit_meaning[u],
        [ u, unit ](auto& c) -> auto& { return unit(c.latency, u); });
    // As written: the loader applies arith.format's row on top (config.h LatencyConfig).
    k.value = [u, unit](const Config& c) { return nlohmann::json(unit(c.latency.base, u)); };
    s.push_back(k);
  }
  for (const std::string& format : kFormatWords)
    for (int u = 0; u < 4; ++u) {
      ConfigKey k = key("latency.by_format." + format + "." + kUnits[u], KeyType::integer, "cycles",
                        std::string(unit_meaning[u]) + " when arith.format is " + format +
                            " (replaces latency." + kUnits[u] + ")");
      k.min = 1;
      k.max = kMaxCycles;
      k.read = [format, u, p = k.path](const YamlReader& r, const YAML::Node& n, Config& c,
                                       ConfigReading&) {
        unit_of(by_format_row(c, format), u) = static_cast<int>(r.integer(n, p, 1, kMaxCycles));
      };
      k.value = [format, u](const Config& c) {
        return nlohmann::json(unit_of(*find_row(c, format), u));
      };
      k.present = [format, u](const Config& c) {
        const LatencyConfig::FormatRow* row = find_row(c, format);
        return row && unit_of(*row, u) != 0;
      };
      s.push_back(k);
    }

  s.push_back(choice_key(
      "rom.values", {"ideal", "table"},
      "ideal: sin/cos exact to double precision; table: `entries` quantised "
      "words",
      [](auto& c) -> auto& { return c.rom.values; }));
  s.push_back(integer_key(
      "rom.entries", 4, 1048576, "entries",
      "table entries over the full circle (step 360/entries degrees)",
      [](auto& c) -> auto& { return c.rom.entries; }));
  s.push_back(integer_key(
      "rom.word_frac_bits", 0, 52, "bits", "fractional bits of a table word (0: full double)",
      [](auto& c) -> auto& { return c.rom.word_frac_bits; }));
  s.push_back(integer_key(
      "rom.latency", 1, kMaxCycles, "cycles", "cycles from a read's grant to its data",
      [](auto& c) -> auto& { return c.rom.latency; }));
  s.push_back(integer_key(
      "rom.ports", 0, kMaxLanes, "reads per cycle",
      "reads granted per cycle, shared by all lanes (an object needs 3, 6 "
      "with linear interpolation); 0: every lane has a private ROM",
      [](auto& c) -> auto& { return c.rom.ports; }));
  s.push_back(choice_key(
      "rom.interpolation", {"nearest", "linear"},
      "table: the nearest node, or linear between the two nearest (two reads "
      "per angle, then M1 + A1)",
      [](auto& c) -> auto& { return c.rom.linear; }));
  s.push_back(boolean_key(
      "mtr2.pipelined", "false: MTR2 takes one object at a time; true: one object per cycle",
      [](auto& c) -> auto& { return c.mtr2.pipelined; }));
  s.push_back(boolean_key(
      "to.pipelined", "false: TO (CC + CCV1) takes one object at a time; true: one per cycle",
      [](auto& c) -> auto& { return c.to.pipelined; }));
  s.push_back(choice_key(
      "cr.timing", {"sequential", "pipelined"},
      "sequential: each face takes the full P0BL + A1 + DIV + CMP latency in "
      "turn; pipelined: one face per cycle after that fill latency",
      [](auto& c) -> auto& { return c.cr.timing; }));
  s.push_back(integer_key(
      "cross.d1_latency", 0, kMaxCycles, "cycles",
      "division automaton D1 (K_gr = ceil(K_ob / kpr)), once per run",
      [](auto& c) -> auto& { return c.cross.d1_latency; }));
  s.push_back(integer_key(
      "cross.distribution_width", 1, kMaxLanes, "objects per cycle",
      "objects the distributor hands to the lanes per cycle",
      [](auto& c) -> auto& { return c.cross.distribution_width; }));
  s.push_back(integer_key(
      "cross.group_overhead", 0, kMaxCycles, "cycles",
      "cycles the distributor spends starting each group",
      [](auto& c) -> auto& { return c.cross.group_overhead; }));
  s.push_back(integer_key(
      "cross.groups_in_flight", 0, kMaxCycles, "groups",
      "groups dispatched but unresolved at once; 0: only the FIFOs limit",
      [](auto& c) -> auto& { return c.cross.groups_in_flight; }));
  s.push_back(choice_key(
      "cross.comparator", {"sequential", "tree"},
      "sequential: one result per `cmp` cycles; tree: a pipelined tree per "
      "group",
      [](auto& c) -> auto& { return c.cross.comparator; }));
  s.push_back(integer_key(
      "fifo.depth", 1, 1024, "transactions", "depth of every FIFO between blocks",
      [](auto& c) -> auto& { return c.fifo_depth; }));

  s.push_back(boolean_key(
      "trace.enabled", "write the VCD (also enabled by --vcd FILE)",
      [](auto& c) -> auto& { return c.trace.enabled; }));
  {
    ConfigKey k = key("trace.file", KeyType::text, "", "the VCD's file, relative to --out");
    k.read = [](const YamlReader& r, const YAML::Node& n, Config& c, ConfigReading&) {
      c.trace.file = r.string(n, "trace.file");
      if (c.trace.file.empty()) r.fail(n, "trace.file", "trace.file is empty");
    };
    k.value = [](const Config& c) { return nlohmann::json(c.trace.file); };
    s.push_back(k);
  }
  {
    ConfigKey k = key("trace.lanes", KeyType::lanes, "lanes",
                      "a count N traces lanes 0..N-1 (those built); a list names lanes, each of "
                      "which must exist (0..kpr-1)");
    k.min = 1;
    k.max = kMaxLanes;
    k.read = [](const YamlReader& r, const YAML::Node& l, Config& c, ConfigReading&) {
      c.trace.lanes.clear();
      c.trace.lanes_listed = false;
      if (l.IsScalar()) {
        const auto count = r.integer(l, "trace.lanes", 1, kMaxLanes);
        for (int i = 0; i < count; ++i) c.trace.lanes.push_back(i);
      } else if (l.IsSequence()) {
        // A listed lane must exist: a silent empty trace would look like an idle lane.
        c.trace.lanes = r.int_list(l, "trace.lanes", 0, c.kpr - 1);
        c.trace.lanes_listed = true;
        if (c.trace.lanes.empty())
          r.fail(l, "trace.lanes",
                 "trace.lanes lists no lane: give a count N or at least one lane");
        for (std::size_t i = 0; i < c.trace.lanes.size(); ++i)
          if (std::count(c.trace.lanes.begin(), c.trace.lanes.begin() + static_cast<long>(i),
                         c.trace.lanes[i]) > 0)
            r.fail(l[i], YamlReader::element("trace.lanes", i),
                   "trace.lanes lists lane " + std::to_string(c.trace.lanes[i]) + " twice");
      } else {
        r.fail(l, "trace.lanes", "trace.lanes must be a lane count N (lanes 0..N-1) or a list");
      }
    };
    k.value = [](const Config& c) { return nlohmann::json(c.trace.lanes); };
    s.push_back(k);
  }
  s.push_back(integer_key(
      "trace.start_cycle", 0, kMaxCycle, "cycles", "first cycle recorded",
      [](auto& c) -> auto& { return c.trace.start_cycle; }));
  {
    ConfigKey k = integer_key(
        "trace.end_cycle", 0, kMaxCycle, "cycles", "last cycle recorded; 0: to the end of the run",
        [](auto& c) -> auto& { return c.trace.end_cycle; });
    k.read = [read = k.read](const YamlReader& r, const YAML::Node& n, Config& c,
                             ConfigReading& reading) {
      read(r, n, c, reading);
      if (c.trace.end_cycle != 0 && c.trace.end_cycle < c.trace.start_cycle)
        r.fail(n, "trace.end_cycle", "trace.end_cycle must be 0 or >= trace.start_cycle");
    };
    s.push_back(k);
  }

  s.push_back(choice_key(
      "sim.engine", {"auto", "threads", "fast"},
      "threads: a SystemC process per block; fast: the same model as exact "
      "recurrences (no VCD); auto: fast unless tracing",
      [](auto& c) -> auto& { return c.sim_engine; }));
  s.push_back(boolean_key(
      "elaboration.prune",
      "build only the hardware the scene uses (docs/elaboration.md); false "
      "(or --no-prune): the full architecture",
      [](auto& c) -> auto& { return c.prune; }));
  s.push_back(integer_key(
      "capacity.objects", 1, std::int64_t{1} << 40, "objects",
      "objects per scene the full architecture is sized for",
      [](auto& c) -> auto& { return c.capacity.objects; }));
  s.push_back(integer_key(
      "capacity.faces", 4, 1 << 20, "faces",
      "faces of the largest prototype the full architecture holds",
      [](auto& c) -> auto& { return c.capacity.faces; }));
  s.push_back(integer_key(
      "capacity.prototypes", 1, 1 << 24, "prototypes",
      "distinct prototypes the full architecture holds",
      [](auto& c) -> auto& { return c.capacity.prototypes; }));
  memory_keys(s);
  cost_keys(s);

  s.push_back(choice_key(
      "divider.kind", {"exact", "newton_raphson", "digit_recurrence"},
      "exact: correctly rounded, latency.div cycles; newton_raphson: 1 + "
      "iterations x (2 mul + add) + mul cycles; digit_recurrence: "
      "ceil(quotient_bits / bits_per_cycle) + 1 cycles",
      [](auto& c) -> auto& { return c.divider.kind; }));
  s.push_back(integer_key(
      "divider.seed_bits", kDividerSeedBits.first, kDividerSeedBits.second, "bits",
      "newton_raphson: a seed table of 2^seed_bits entries",
      [](auto& c) -> auto& { return c.divider.seed_bits; }));
  s.push_back(integer_key(
      "divider.iterations", kDividerIterations.first, kDividerIterations.second, "steps",
      "newton_raphson: refinement steps", [](auto& c) -> auto& { return c.divider.iterations; }));
  s.push_back(integer_key(
      "divider.quotient_bits", kDividerQuotientBits.first, kDividerQuotientBits.second, "bits",
      "digit_recurrence: quotient bits produced (truncated)",
      [](auto& c) -> auto& { return c.divider.quotient_bits; }));
  s.push_back(integer_key(
      "divider.bits_per_cycle", kDividerBitsPerCycle.first, kDividerBitsPerCycle.second,
      "bits per cycle", "digit_recurrence: radix-2 stages evaluated per cycle",
      [](auto& c) -> auto& { return c.divider.bits_per_cycle; }));
  s.push_back(boolean_key(
      "divider.cross_multiply",
      "true: CR compares candidates by cross-multiplication (M1 instead of "
      "the divider per face) and divides once per object for t0",
      [](auto& c) -> auto& { return c.divider.cross_multiply; }));

  s.push_back(integer_or_word_key(
      "error.rays", 0, 1 << 30, "all", "rays",
      "rays compared with the exact reference, evenly spaced, when rays x objects exceeds "
      "max_pairs (within it every ray is); all: every ray; 0: no report",
      [](Config& c, ConfigReading&, bool all, std::int64_t rays) {
        c.error.all_rays = all;
        if (!all) c.error.rays = static_cast<int>(rays);
      },
      [](const Config& c) {
        return c.error.all_rays ? nlohmann::json("all") : nlohmann::json(c.error.rays);
      }));
  s.push_back(integer_key(
      "error.max_pairs", 1, std::int64_t{1} << 40, "ray-object pairs",
      "the error report's pair budget: fewer rays when rays x objects would "
      "exceed it",
      [](auto& c) -> auto& { return c.error.max_pairs; }));
  return s;
}

std::string default_text(const ConfigKey& k) {
  static const Config defaults;
  if (k.present && !k.present(defaults)) return "(none)";
  const nlohmann::json v = k.value(defaults);
  return v.is_string() ? v.get<std::string>() : json_text(v);
}

}  // namespace

const std::vector<ConfigKey>& config_schema() {
  static const std::vector<ConfigKey> schema = make_schema();
  return schema;
}

const ConfigKey* find_config_key(const std::string& path) {
  for (const ConfigKey& k : config_schema())
    if (k.path == path) return &k;
  return nullptr;
}

std::vector<std::string> config_children(const std::string& section) {
  const std::string prefix = section.empty() ? "" : section + ".";
  std::vector<std::string> out;
  for (const ConfigKey& k : config_schema()) {
    if (k.path.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = k.path.substr(prefix.size());
    const std::string child = rest.substr(0, rest.find('.'));
    if (std::find(out.begin(), out.end(), child) == out.end()) out.push_back(child);
  }
  return out;
}

std::string describe_type(const ConfigKey& k) {
  const auto join = [](const std::vector<std::string>& words) {
    std::string out;
    for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
    return out;
  };
  std::ostringstream o;
  switch (k.type) {
    case KeyType::integer: o << "integer " << k.min << ".." << k.max; break;
    case KeyType::number: o << "number " << (k.min_inclusive ? ">= " : "> ") << k.number_min; break;
    case KeyType::boolean: o << "true, false"; break;
    case KeyType::choice: o << join(k.words); break;
    case KeyType::text: o << "text"; break;
    case KeyType::integer_or_word:
      o << "integer " << k.min << ".." << k.max << ", or " << k.words[0];
      break;
    case KeyType::lanes: o << "count " << k.min << ".." << k.max << ", or a list of lanes"; break;
  }
  return o.str();
}

std::string config_reference_markdown() {
  std::ostringstream o;
  o << "| key | type and range | default | unit | meaning |\n|---|---|---|---|---|\n";
  for (const ConfigKey& k : config_schema())
    o << "| `" << k.path << "` | " << describe_type(k) << " | `" << default_text(k) << "` | "
      << k.unit << " | " << k.meaning << " |\n";
  return o.str();
}

}  // namespace raycross
