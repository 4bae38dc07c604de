#include "input/config.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "input/config_schema.h"
#include "util/input_error.h"
#include "util/yaml_input.h"

namespace raycross {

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

// The node at a key's dotted path, or an undefined node when the file does not give it. Each
// section on the way is checked, once, to be a map of the keys the schema has there.
YAML::Node lookup(const YamlReader& r, const YAML::Node& root, const std::string& path,
                  std::vector<std::string>& checked) {
  YAML::Node node = root;
  std::string section;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (std::find(checked.begin(), checked.end(), section) == checked.end()) {
      r.require_map(node, section, config_children(section));
      checked.push_back(section);
    }
    const YAML::Node next = r.optional(node, section, part.c_str());
    if (!next || dot == std::string::npos) return next;
    node.reset(next);  // rebinds (operator= would copy into the tree)
    section = YamlReader::child(section, part);
    start = dot + 1;
  }
}

// A fixed word's int_bits under `auto`: the widest word for these fractional bits (elaboration
// narrows it), and the word's length limit.
void finish_format(const YamlReader& r, const YAML::Node& root, const std::string& path,
                   FormatChoice& f) {
  if (f.int_bits_auto) f.format.int_bits = std::max(1, 53 - f.format.frac_bits);
  if (f.format.int_bits + f.format.frac_bits <= 53) return;
  YAML::Node n = root;
  std::size_t start = 0;
  while (start <= path.size()) {  // the format's own map, where the message points
    const std::size_t dot = path.find('.', start);
    n.reset(n[path.substr(start, dot == std::string::npos ? dot : dot - start)]);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  r.fail(n, path, path + ": int_bits + frac_bits must be at most 53 (a word is held in a double)");
}

// A memory preset sets the bandwidth (at the clock) and the channels, whatever memory.bandwidth
// and memory.channels say: a file may list both (configs/default.yaml does), and the resolved
// config, which lists both, reloads to itself.
void resolve_preset(Config& c) {
  if (c.memory.preset == MemoryPreset::none) return;
  const MemoryPresetValues p = memory_preset_values(c.memory.preset);
  c.memory.bandwidth = p.gigabytes_per_second * c.clock_period_ns;  // bytes per cycle
  c.memory.channels = p.channels;
}

// The rules that tie keys together, once every key is read.
void resolve_config(const YamlReader& r, const YAML::Node& root, Config& c,
                    const ConfigReading& reading) {
  finish_format(r, root, "arith", c.arith);
  using F = ConfigReading::Field;
  for (Stage s : kStages) {
    // A stage is arith's format with the keys the file gives for it.
    const std::bitset<F::kFieldCount>& given = reading.stage_given[index(s)];
    const FormatChoice& own = c.stages[index(s)];
    FormatChoice f = c.arith;
    if (given[F::kFormat]) f.format.kind = own.format.kind;
    if (given[F::kIntBits]) {
      f.int_bits_auto = own.int_bits_auto;
      f.format.int_bits = own.format.int_bits;
    }
    if (given[F::kFracBits]) f.format.frac_bits = own.format.frac_bits;
    if (given[F::kRounding]) f.format.rounding = own.format.rounding;
    if (given[F::kOverflow]) f.format.overflow = own.format.overflow;
    if (given.any()) finish_format(r, root, std::string("arith.stages.") + stage_name(s), f);
    c.stages[index(s)] = f;
  }
  // latency.* as written, then arith.format's row.
  c.latency.base = c.latency;
  static_cast<UnitLatencies&>(c.latency) = with_row(c.latency, c.arith.format.kind);
  if (c.format(Stage::divider).kind == FormatKind::fixed &&
      c.divider.kind == DividerKind::newton_raphson && c.format(Stage::divider).int_bits < 3)
    r.fail(root["divider"], "divider.kind",
           "divider.kind newton_raphson in fixed point needs the divider stage's int_bits >= 3 "
           "(it holds 2)");
  if (const YAML::Node n = root["capacity"]) c.capacity.line = yaml_line(n);
  resolve_preset(c);
}

Config read_config(const YamlReader& r, const YAML::Node& root, const std::string& file) {
  Config c;
  c.file = file;
  ConfigReading reading;
  std::vector<std::string> checked;
  for (const ConfigKey& key : config_schema())
    if (const YAML::Node n = lookup(r, root, key.path, checked)) key.read(r, n, c, reading);
  resolve_config(r, root, c, reading);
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

MemoryPresetValues memory_preset_values(MemoryPreset preset) {
  // JEDEC JESD79-4 DDR4-3200: 3200 MT/s x 8 bytes on one 64-bit channel. GDDR6 as on a
  // mid-range GPU (AMD Radeon RX 5700 XT, NVIDIA GeForce RTX 2070): 14 Gb/s per pin x 256 bits,
  // eight 32-bit channels. HBM2E: one stack of 1024 bits at 3.6 Gb/s per pin (SK hynix HBM2E,
  // 2019), eight 128-bit channels.
  switch (preset) {
    case MemoryPreset::ddr4_3200: return {"ddr4_3200", 25.6, 1};
    case MemoryPreset::gddr6: return {"gddr6", 448.0, 8};
    case MemoryPreset::hbm2e: return {"hbm2e", 460.8, 8};
    case MemoryPreset::none: break;
  }
  return {"none", 0.0, 1};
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
  return read_config(reader, root, file);
}

nlohmann::json config_to_json(const Config& c) {
  nlohmann::json j;
  j["file"] = c.file;
  for (const ConfigKey& key : config_schema()) {
    if (key.present && !key.present(c)) continue;
    std::string pointer = "/" + key.path;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    j[nlohmann::json::json_pointer(pointer)] = key.value(c);
  }
  // The rows the file gives, even one that sets nothing.
  nlohmann::json& by_format = j["latency"]["by_format"];
  if (by_format.is_null()) by_format = nlohmann::json::object();
  for (const LatencyConfig::FormatRow& row : c.latency.by_format)
    if (!by_format.contains(row.format)) by_format[row.format] = nlohmann::json::object();
  return j;
}

}  // namespace raycross
