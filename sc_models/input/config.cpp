#include "input/config.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "util/input_error.h"
#include "util/yaml_input.h"

namespace raycross {

namespace {

// Upper bound for latencies and cycle counts: far beyond any real design, and it keeps sums of
// latencies over thousands of lanes well inside 64-bit cycle counters.
constexpr std::int64_t kMaxCycles = 1000000;
constexpr std::int64_t kMaxLanes = 4096;

const char* rom_values_name(RomValues v) { return v == RomValues::ideal ? "ideal" : "table"; }
const char* cr_timing_name(CrTiming t) {
  return t == CrTiming::sequential ? "sequential" : "pipelined";
}
const char* comparator_name(ComparatorKind k) {
  return k == ComparatorKind::sequential ? "sequential" : "tree";
}

int read_int(const YamlReader& r, const YAML::Node& map, const std::string& path, const char* key,
             std::int64_t lo, std::int64_t hi, int fallback) {
  const YAML::Node n = r.optional(map, path, key);
  return n ? static_cast<int>(r.integer(n, YamlReader::child(path, key), lo, hi)) : fallback;
}

bool read_bool(const YamlReader& r, const YAML::Node& map, const std::string& path, const char* key,
               bool fallback) {
  const YAML::Node n = r.optional(map, path, key);
  return n ? r.boolean(n, YamlReader::child(path, key)) : fallback;
}

// A section: absent is all defaults, present must be a map with only the listed keys.
YAML::Node section(const YamlReader& r, const YAML::Node& root, const char* key,
                   std::initializer_list<const char*> allowed) {
  const YAML::Node n = r.optional(root, "", key);
  if (n) r.require_map(n, key, allowed);
  return n;
}

StageConfig read_stage(const YamlReader& r, const YAML::Node& root, const char* key) {
  StageConfig stage;
  if (const YAML::Node n = section(r, root, key, {"pipelined"}))
    stage.pipelined = read_bool(r, n, key, "pipelined", stage.pipelined);
  return stage;
}

// One {area_um2, energy_pj} entry; absent keys keep the default.
OperatorCost read_cost(const YamlReader& r, const YAML::Node& n, const std::string& path,
                       OperatorCost cost) {
  r.require_map(n, path, {"area_um2", "energy_pj"});
  for (const char* key : {"area_um2", "energy_pj"}) {
    const YAML::Node v = r.optional(n, path, key);
    if (!v) continue;
    const std::string where = YamlReader::child(path, key);
    const double x = r.finite_double(v, where);
    if (!(x >= 0.0)) r.fail(v, where, where + " must be >= 0");
    (std::string(key) == "area_um2" ? cost.area_um2 : cost.energy_pj) = x;
  }
  return cost;
}

void read_cost_table(const YamlReader& r, const YAML::Node& n, CostConfig& cost) {
  if (const YAML::Node f = r.optional(n, "cost", "formats")) {
    r.require_map(f, "cost.formats", {"fp64", "fp32", "fp16", "bf16", "fixed"});
    for (auto& [name, table] : cost.formats) {
      const YAML::Node t = r.optional(f, "cost.formats", name.c_str());
      if (!t) continue;
      const std::string path = "cost.formats." + name;
      r.require_map(t, path, {"mul", "add", "div", "cmp"});
      const std::pair<const char*, OperatorCost*> ops[] = {
          {"mul", &table.mul}, {"add", &table.add}, {"div", &table.div}, {"cmp", &table.cmp}};
      for (const auto& [op, slot] : ops)
        if (const YAML::Node o = r.optional(t, path, op))
          *slot = read_cost(r, o, YamlReader::child(path, op), *slot);
    }
  }
  if (const YAML::Node b = r.optional(n, "cost", "register_bit"))
    cost.register_bit = read_cost(r, b, "cost.register_bit", cost.register_bit);
  if (const YAML::Node b = r.optional(n, "cost", "memory_bit"))
    cost.memory_bit = read_cost(r, b, "cost.memory_bit", cost.memory_bit);
}

// A number format at `path` (arith, or one of arith.stages): the keys it lists replace those of
// `inherited`.
FormatChoice read_format(const YamlReader& r, const YAML::Node& n, const std::string& path,
                         FormatChoice inherited) {
  FormatChoice c = inherited;
  NumberFormat& fmt = c.format;
  if (const YAML::Node f = r.optional(n, path, "format")) {
    const NumberFormat kind = parse_number_format(
        r.choice(f, YamlReader::child(path, "format"), {"fp64", "fp32", "fp16", "bf16", "fixed"}));
    fmt.kind = kind.kind;
  }
  fmt.frac_bits = read_int(r, n, path, "frac_bits", 0, 52, fmt.frac_bits);
  const YAML::Node ib = r.optional(n, path, "int_bits");
  if (ib && ib.IsScalar() && ib.Scalar() == "auto") {
    c.int_bits_auto = true;
  } else if (ib) {
    c.int_bits_auto = false;
    fmt.int_bits = static_cast<int>(r.integer(ib, YamlReader::child(path, "int_bits"), 1, 52));
  }
  // auto: the widest word for these fractional bits, narrowed by elaboration.
  if (c.int_bits_auto) fmt.int_bits = std::max(1, 53 - fmt.frac_bits);
  if (const YAML::Node m = r.optional(n, path, "rounding"))
    fmt.rounding =
        parse_fixed_rounding(r.choice(m, YamlReader::child(path, "rounding"),
                                      {"nearest_even", "nearest", "truncate", "truncate_zero"}));
  if (const YAML::Node m = r.optional(n, path, "overflow"))
    fmt.overflow = parse_fixed_overflow(
        r.choice(m, YamlReader::child(path, "overflow"), {"saturate", "wrap"}));
  if (fmt.int_bits + fmt.frac_bits > 53)
    r.fail(n, path,
           path + ": int_bits + frac_bits must be at most 53 (a word is held in a double)");
  return c;
}

}  // namespace

namespace {

// Unit latencies `u` with the by_format row of `kind` applied.
UnitLatencies with_row(const LatencyConfig& l, const UnitLatencies& u, FormatKind kind) {
  UnitLatencies out = u;
  for (const LatencyConfig::FormatRow& f : l.by_format) {
    if (f.format != to_string(kind)) continue;
    if (f.mul) out.mul = f.mul;
    if (f.add) out.add = f.add;
    if (f.div) out.div = f.div;
    if (f.cmp) out.cmp = f.cmp;
  }
  return out;
}
UnitLatencies with_row(const LatencyConfig& l, FormatKind kind) {
  return with_row(l, l.base, kind);
}

}  // namespace

bool Config::uniform_format() const {
  for (const FormatChoice& s : stages)
    if (s.format != arith.format || s.int_bits_auto != arith.int_bits_auto) return false;
  return true;
}

std::string Config::format_name() const {
  if (uniform_format()) return arith.format.name();
  std::string out;
  for (Stage s : kStages)
    out += (out.empty() ? "" : ",") + std::string(stage_name(s)) + "=" + format(s).name();
  return out;
}

void Config::set_format(const NumberFormat& f, bool int_bits_auto) {
  arith = {f, int_bits_auto};
  for (FormatChoice& s : stages) s = arith;
}

UnitLatencies Config::units(Stage s) const {
  // A stage in arith's format has latency.* as set (a test or a sweep may change them after
  // loading); another format the written values with its own row.
  if (format(s).kind == arith.format.kind) return latency;
  return with_row(latency, format(s).kind);
}

namespace {

Config validate(const YamlReader& r, const YAML::Node& root, const std::string& file) {
  Config c;
  c.file = file;
  r.require_map(root, "",
                {"kpr", "clock_period_ns", "arith", "latency", "rom", "mtr2", "to", "cr", "cross",
                 "fifo", "trace", "sim", "elaboration", "capacity", "cost", "divider", "error"});

  c.kpr = read_int(r, root, "", "kpr", 1, kMaxLanes, c.kpr);
  if (const YAML::Node n = r.optional(root, "", "clock_period_ns")) {
    c.clock_period_ns = r.finite_double(n, "clock_period_ns");
    c.clock_period_at = r.where(n, "clock_period_ns");
    if (!(c.clock_period_ns > 0.0)) r.fail(n, "clock_period_ns", "clock_period_ns must be > 0");
  }

  if (const YAML::Node n = section(r, root, "sim", {"engine"})) {
    if (const YAML::Node e = r.optional(n, "sim", "engine")) {
      const std::string engine = r.choice(e, "sim.engine", {"auto", "threads", "fast"});
      c.sim_engine = engine == "threads" ? SimEngine::threads
                     : engine == "fast"  ? SimEngine::fast
                                         : SimEngine::automatic;
    }
  }

  if (const YAML::Node n =
          section(r, root, "arith",
                  {"format", "int_bits", "frac_bits", "rounding", "overflow", "stages"})) {
    c.arith = read_format(r, n, "arith", c.arith);
    c.stages = {c.arith, c.arith, c.arith, c.arith};
    if (const YAML::Node st = r.optional(n, "arith", "stages")) {
      r.require_map(st, "arith.stages", {"matrix", "transform", "plane", "divider"});
      for (Stage s : kStages) {
        const std::string path = std::string("arith.stages.") + stage_name(s);
        if (const YAML::Node one = r.optional(st, "arith.stages", stage_name(s))) {
          r.require_map(one, path, {"format", "int_bits", "frac_bits", "rounding", "overflow"});
          c.stages[index(s)] = read_format(r, one, path, c.arith);
        }
      }
    }
  } else {
    c.stages = {c.arith, c.arith, c.arith, c.arith};
  }

  const char* const kUnits[] = {"mul", "add", "div", "cmp"};
  if (const YAML::Node n = section(r, root, "latency", {"mul", "add", "div", "cmp", "by_format"})) {
    c.latency.mul = read_int(r, n, "latency", "mul", 1, kMaxCycles, c.latency.mul);
    c.latency.add = read_int(r, n, "latency", "add", 1, kMaxCycles, c.latency.add);
    c.latency.div = read_int(r, n, "latency", "div", 1, kMaxCycles, c.latency.div);
    c.latency.cmp = read_int(r, n, "latency", "cmp", 1, kMaxCycles, c.latency.cmp);
    if (const YAML::Node t = r.optional(n, "latency", "by_format")) {
      r.require_map(t, "latency.by_format", {"fp64", "fp32", "fp16", "bf16", "fixed"});
      for (const char* name : {"fp64", "fp32", "fp16", "bf16", "fixed"}) {
        const YAML::Node row = r.optional(t, "latency.by_format", name);
        if (!row) continue;
        const std::string path = std::string("latency.by_format.") + name;
        r.require_map(row, path, {"mul", "add", "div", "cmp"});
        LatencyConfig::FormatRow f;
        f.format = name;
        int* slots[] = {&f.mul, &f.add, &f.div, &f.cmp};
        for (int u = 0; u < 4; ++u) *slots[u] = read_int(r, row, path, kUnits[u], 1, kMaxCycles, 0);
        c.latency.by_format.push_back(f);
      }
    }
  }
  // arith.format's row.
  c.latency.base = c.latency;
  static_cast<UnitLatencies&>(c.latency) = with_row(c.latency, c.arith.format.kind);

  if (const YAML::Node n = section(r, root, "divider",
                                   {"kind", "seed_bits", "iterations", "quotient_bits",
                                    "bits_per_cycle", "cross_multiply"})) {
    DividerConfig& d = c.divider;
    if (const YAML::Node k = r.optional(n, "divider", "kind"))
      d.kind = parse_divider_kind(
          r.choice(k, "divider.kind", {"exact", "newton_raphson", "digit_recurrence"}));
    d.seed_bits = read_int(r, n, "divider", "seed_bits", 1, 16, d.seed_bits);
    d.iterations = read_int(r, n, "divider", "iterations", 0, 8, d.iterations);
    d.quotient_bits = read_int(r, n, "divider", "quotient_bits", 1, 53, d.quotient_bits);
    d.bits_per_cycle = read_int(r, n, "divider", "bits_per_cycle", 1, 53, d.bits_per_cycle);
    d.cross_multiply = read_bool(r, n, "divider", "cross_multiply", d.cross_multiply);
  }

  if (c.format(Stage::divider).kind == FormatKind::fixed &&
      c.divider.kind == DividerKind::newton_raphson && c.format(Stage::divider).int_bits < 3)
    r.fail(root["divider"], "divider.kind",
           "divider.kind newton_raphson in fixed point needs the divider stage's int_bits >= 3 "
           "(it holds 2)");

  if (const YAML::Node n = section(r, root, "error", {"rays", "max_pairs"})) {
    const YAML::Node rays = r.optional(n, "error", "rays");
    if (rays && rays.IsScalar() && rays.Scalar() == "all") {  // a string, as every choice
      c.error.all_rays = true;
    } else if (rays) {
      std::int64_t count = 0;
      const std::string& text = rays.IsScalar() ? rays.Scalar() : std::string();
      if (rays.IsScalar() && !parse_int_text(text.data(), text.data() + text.size(), count))
        r.fail(rays, "error.rays", "error.rays must be an integer or all, not '" + text + "'");
      c.error.all_rays = false;
      c.error.rays = static_cast<int>(r.integer(rays, "error.rays", 0, 1 << 30));
    }
    if (const YAML::Node m = r.optional(n, "error", "max_pairs"))
      c.error.max_pairs =
          static_cast<std::uint64_t>(r.integer(m, "error.max_pairs", 1, std::int64_t{1} << 40));
  }

  if (const YAML::Node n =
          section(r, root, "rom",
                  {"values", "entries", "word_frac_bits", "latency", "ports", "interpolation"})) {
    if (const YAML::Node v = r.optional(n, "rom", "values"))
      c.rom.values = r.choice(v, "rom.values", {"ideal", "table"}) == "ideal" ? RomValues::ideal
                                                                              : RomValues::table;
    c.rom.entries = read_int(r, n, "rom", "entries", 4, 1048576, c.rom.entries);
    c.rom.word_frac_bits = read_int(r, n, "rom", "word_frac_bits", 0, 52, c.rom.word_frac_bits);
    c.rom.latency = read_int(r, n, "rom", "latency", 1, kMaxCycles, c.rom.latency);
    // 0: every lane has a private ROM (no contention), as configs/default.yaml documents.
    c.rom.ports = read_int(r, n, "rom", "ports", 0, kMaxLanes, c.rom.ports);
    if (const YAML::Node i = r.optional(n, "rom", "interpolation"))
      c.rom.linear = r.choice(i, "rom.interpolation", {"nearest", "linear"}) == "linear";
  }

  c.mtr2 = read_stage(r, root, "mtr2");
  c.to = read_stage(r, root, "to");

  if (const YAML::Node n = section(r, root, "cr", {"timing"})) {
    if (const YAML::Node t = r.optional(n, "cr", "timing"))
      c.cr.timing = r.choice(t, "cr.timing", {"sequential", "pipelined"}) == "sequential"
                        ? CrTiming::sequential
                        : CrTiming::pipelined;
  }

  if (const YAML::Node n = section(r, root, "cross",
                                   {"d1_latency", "distribution_width", "group_overhead",
                                    "groups_in_flight", "comparator"})) {
    c.cross.d1_latency = read_int(r, n, "cross", "d1_latency", 0, kMaxCycles, c.cross.d1_latency);
    c.cross.distribution_width =
        read_int(r, n, "cross", "distribution_width", 1, kMaxLanes, c.cross.distribution_width);
    c.cross.group_overhead =
        read_int(r, n, "cross", "group_overhead", 0, kMaxCycles, c.cross.group_overhead);
    c.cross.groups_in_flight =
        read_int(r, n, "cross", "groups_in_flight", 0, kMaxCycles, c.cross.groups_in_flight);
    if (const YAML::Node k = r.optional(n, "cross", "comparator"))
      c.cross.comparator = r.choice(k, "cross.comparator", {"sequential", "tree"}) == "sequential"
                               ? ComparatorKind::sequential
                               : ComparatorKind::tree;
  }

  if (const YAML::Node n = section(r, root, "fifo", {"depth"}))
    c.fifo_depth = read_int(r, n, "fifo", "depth", 1, 1024, c.fifo_depth);

  if (const YAML::Node n =
          section(r, root, "trace", {"enabled", "file", "lanes", "start_cycle", "end_cycle"})) {
    c.trace.enabled = read_bool(r, n, "trace", "enabled", c.trace.enabled);
    if (const YAML::Node f = r.optional(n, "trace", "file")) {
      c.trace.file = r.string(f, "trace.file");
      if (c.trace.file.empty()) r.fail(f, "trace.file", "trace.file is empty");
    }
    if (const YAML::Node l = r.optional(n, "trace", "lanes")) {
      c.trace.lanes.clear();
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
          if (std::count(c.trace.lanes.begin(), c.trace.lanes.begin() + i, c.trace.lanes[i]) > 0)
            r.fail(l[i], YamlReader::element("trace.lanes", i),
                   "trace.lanes lists lane " + std::to_string(c.trace.lanes[i]) + " twice");
      } else {
        r.fail(l, "trace.lanes", "trace.lanes must be a lane count N (lanes 0..N-1) or a list");
      }
    }
    constexpr std::int64_t kMaxCycle = std::numeric_limits<std::int64_t>::max();
    if (const YAML::Node s = r.optional(n, "trace", "start_cycle"))
      c.trace.start_cycle =
          static_cast<std::uint64_t>(r.integer(s, "trace.start_cycle", 0, kMaxCycle));
    if (const YAML::Node e = r.optional(n, "trace", "end_cycle")) {
      c.trace.end_cycle = static_cast<std::uint64_t>(r.integer(e, "trace.end_cycle", 0, kMaxCycle));
      if (c.trace.end_cycle != 0 && c.trace.end_cycle < c.trace.start_cycle)
        r.fail(e, "trace.end_cycle", "trace.end_cycle must be 0 or >= trace.start_cycle");
    }
  }

  if (const YAML::Node n = section(r, root, "elaboration", {"prune"}))
    c.prune = read_bool(r, n, "elaboration", "prune", c.prune);

  if (const YAML::Node n = section(r, root, "capacity", {"objects", "faces", "prototypes"})) {
    c.capacity.line = yaml_line(n);
    if (const YAML::Node o = r.optional(n, "capacity", "objects"))
      c.capacity.objects =
          static_cast<std::uint64_t>(r.integer(o, "capacity.objects", 1, std::int64_t{1} << 40));
    c.capacity.faces = read_int(r, n, "capacity", "faces", 4, 1 << 20, c.capacity.faces);
    c.capacity.prototypes =
        read_int(r, n, "capacity", "prototypes", 1, 1 << 24, c.capacity.prototypes);
  }

  if (const YAML::Node n = section(r, root, "cost", {"formats", "register_bit", "memory_bit"}))
    read_cost_table(r, n, c.cost);
  return c;
}

}  // namespace

CostConfig cost_defaults() {
  // 45 nm, 0.9 V. fp16/fp32 adders and multipliers: M. Horowitz, "Computing's energy problem
  // (and what we can do about it)", ISSCC 2014, pp. 10-14. fp64 scaled from fp32 (multiplier
  // by the significand width squared, (53/24)^2; adder by the width, 2x), bf16 from fp16 (8- vs
  // 11-bit significand). Divider: the area of one radix-2 stage, a (p+2)-bit integer subtractor
  // (resources.h DividerShape sets how many stages and registers a latency needs); energy of a
  // division, (p+2) subtractions. Comparator: an integer subtraction of the word width
  // (Horowitz: 32-bit add 137 um^2, 0.1 pJ). Register bit:
  // Nangate 45 nm Open Cell Library DFF_X1 (4.522 um^2). Memory bit: 45 nm 6T SRAM cell
  // (0.346 um^2, Mistry et al., IEDM 2007); energy per bit accessed from Horowitz's 8 KB SRAM,
  // 10 pJ per 64-bit read.
  CostConfig c;
  c.formats = {
      {"fp64", {{37552, 18.04}, {8368, 1.8}, {235.46875, 9.45}, {274, 0.2}}},
      {"fp32", {{7700, 3.7}, {4184, 0.9}, {111.3125, 2.11}, {137, 0.1}}},
      {"fp16", {{1640, 1.1}, {1360, 0.4}, {55.65625, 0.53}, {67, 0.05}}},
      {"bf16", {{867, 0.58}, {1360, 0.4}, {42.8125, 0.31}, {67, 0.05}}},
      // Integer units of 32 bits (Horowitz), scaled to the word: multiplier by (bits/32)^2,
      // adder, comparator and divider stage by bits/32 (resources.cpp).
      {"fixed", {{3495, 3.1}, {137, 0.1}, {145.5625, 3.61}, {137, 0.1}}},
  };
  c.register_bit = {4.522, 0.0};
  c.memory_bit = {0.346, 10.0 / 64.0};
  return c;
}

Config load_config(const std::string& path, const std::vector<ConfigOverride>& overrides) {
  return load_config_text(read_text_file(path), path, overrides);
}

Config load_config_text(const std::string& yaml_text, const std::string& file,
                        const std::vector<ConfigOverride>& overrides) {
  YAML::Node root = yaml_load_text(yaml_text, file);
  YamlReader reader(file);
  if (root.IsNull()) root.reset(YAML::Node(YAML::NodeType::Map));  // an empty file: all defaults
  if (!root.IsMap()) reader.fail(root, "", "the configuration must be a map of keys");
  for (const ConfigOverride& ov : overrides)
    apply_override(root, ov, "--set " + ov.key + "=" + ov.value, reader);
  return validate(reader, root, file);
}

namespace {
nlohmann::json format_json(const FormatChoice& f) {
  return {
      {"format", to_string(f.format.kind)},
      {"int_bits", f.int_bits_auto ? nlohmann::json("auto") : nlohmann::json(f.format.int_bits)},
      {"frac_bits", f.format.frac_bits},
      {"rounding", to_string(f.format.rounding)},
      {"overflow", to_string(f.format.overflow)}};
}
}  // namespace

nlohmann::json config_to_json(const Config& c) {
  nlohmann::json j;
  j["file"] = c.file;
  j["kpr"] = c.kpr;
  j["clock_period_ns"] = c.clock_period_ns;
  j["sim"] = {{"engine", c.sim_engine == SimEngine::threads ? "threads"
                         : c.sim_engine == SimEngine::fast  ? "fast"
                                                            : "auto"}};
  j["arith"] = format_json(c.arith);
  nlohmann::json stages = nlohmann::json::object();
  for (Stage s : kStages) stages[stage_name(s)] = format_json(c.stages[index(s)]);
  j["arith"]["stages"] = stages;
  nlohmann::json by_format = nlohmann::json::object();
  for (const LatencyConfig::FormatRow& f : c.latency.by_format) {
    nlohmann::json row = nlohmann::json::object();
    if (f.mul) row["mul"] = f.mul;
    if (f.add) row["add"] = f.add;
    if (f.div) row["div"] = f.div;
    if (f.cmp) row["cmp"] = f.cmp;
    by_format[f.format] = row;
  }
  j["latency"] = {{"mul", c.latency.base.mul},
                  {"add", c.latency.base.add},
                  {"div", c.latency.base.div},
                  {"cmp", c.latency.base.cmp},
                  {"by_format", by_format}};
  j["divider"] = {
      {"kind", to_string(c.divider.kind)},          {"seed_bits", c.divider.seed_bits},
      {"iterations", c.divider.iterations},         {"quotient_bits", c.divider.quotient_bits},
      {"bits_per_cycle", c.divider.bits_per_cycle}, {"cross_multiply", c.divider.cross_multiply}};
  j["error"] = {{"rays", c.error.all_rays ? nlohmann::json("all") : nlohmann::json(c.error.rays)},
                {"max_pairs", c.error.max_pairs}};
  j["rom"] = {{"values", rom_values_name(c.rom.values)},
              {"entries", c.rom.entries},
              {"word_frac_bits", c.rom.word_frac_bits},
              {"latency", c.rom.latency},
              {"ports", c.rom.ports},
              {"interpolation", c.rom.linear ? "linear" : "nearest"}};
  j["mtr2"] = {{"pipelined", c.mtr2.pipelined}};
  j["to"] = {{"pipelined", c.to.pipelined}};
  j["cr"] = {{"timing", cr_timing_name(c.cr.timing)}};
  j["cross"] = {{"d1_latency", c.cross.d1_latency},
                {"distribution_width", c.cross.distribution_width},
                {"group_overhead", c.cross.group_overhead},
                {"groups_in_flight", c.cross.groups_in_flight},
                {"comparator", comparator_name(c.cross.comparator)}};
  j["fifo"] = {{"depth", c.fifo_depth}};
  j["trace"] = {{"enabled", c.trace.enabled},
                {"file", c.trace.file},
                {"lanes", c.trace.lanes},
                {"start_cycle", c.trace.start_cycle},
                {"end_cycle", c.trace.end_cycle}};
  j["elaboration"] = {{"prune", c.prune}};
  j["capacity"] = {{"objects", c.capacity.objects},
                   {"faces", c.capacity.faces},
                   {"prototypes", c.capacity.prototypes}};
  const auto cost_json = [](const OperatorCost& o) {
    return nlohmann::json{{"area_um2", o.area_um2}, {"energy_pj", o.energy_pj}};
  };
  nlohmann::json formats = nlohmann::json::object();
  for (const auto& [name, f] : c.cost.formats)
    formats[name] = {{"mul", cost_json(f.mul)},
                     {"add", cost_json(f.add)},
                     {"div", cost_json(f.div)},
                     {"cmp", cost_json(f.cmp)}};
  j["cost"] = {{"formats", formats},
               {"register_bit", cost_json(c.cost.register_bit)},
               {"memory_bit", cost_json(c.cost.memory_bit)}};
  return j;
}

}  // namespace raycross
