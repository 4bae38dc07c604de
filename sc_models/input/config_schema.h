// The configuration's schema: every key of configs/*.yaml, once, with its type, range, unit and
// one-line meaning. The loader reads keys through it, the resolved config is written to
// stats.json through it, `raycross keys` prints it and docs/configuration.md is checked
// against that print. A default is the value the Config struct starts with (config.h), so it
// too is stated once.
//
// Contract: every leaf of a configuration file is one ConfigKey; a key's `read` rejects what
// its type and range do not allow (an InputError at the value's line) and stores the rest; a
// key's `value` is what stats.json's `config` holds for it. Rules that tie keys together
// (a stage inherits arith's format, the latency row of the format) are applied after every key
// is read (resolve_config in config.cpp).
#pragma once

#include <array>
#include <bitset>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "input/config.h"
#include "util/yaml_input.h"

namespace raycross {

enum class KeyType {
  integer,          // a whole number in [min, max]
  number,           // a finite number, > min (or >= min when min_inclusive)
  boolean,          // true or false
  choice,           // one of `words`
  text,             // a non-empty string
  integer_or_word,  // a whole number in [min, max], or the single word in `words`
  lanes,            // a lane count N (lanes 0..N-1) or a list of lane indices
};

// What the loader keeps while reading, for the rules applied after every key.
struct ConfigReading {
  // Per datapath stage, which of its format keys the file gives (the rest are arith's).
  enum Field { kFormat, kIntBits, kFracBits, kRounding, kOverflow, kFieldCount };
  std::array<std::bitset<kFieldCount>, kStageCount> stage_given;
};

struct ConfigKey {
  std::string path;  // "cross.d1_latency"
  KeyType type = KeyType::integer;
  std::int64_t min = 0, max = 0;  // integer, integer_or_word: inclusive range
  double number_min = 0.0;        // number: lower bound
  bool min_inclusive = false;     // number: `>= number_min` rather than `>`
  std::vector<std::string> words;
  std::string unit;     // "cycles", "bytes", "" when the value has none
  std::string meaning;  // one line
  std::function<void(const YamlReader&, const YAML::Node&, Config&, ConfigReading&)> read;
  std::function<nlohmann::json(const Config&)> value;
  // Only in the resolved config when this is true for it (a latency.by_format row the file
  // gives); null: always.
  std::function<bool(const Config&)> present;
};

// Every key, in the order the loader reads them (a key may depend on one read before it).
const std::vector<ConfigKey>& config_schema();

// The key at `path`, or null.
const ConfigKey* find_config_key(const std::string& path);

// The keys directly under `section` ("" for the top level), in schema order, without repeats:
// what a map at that place may hold.
std::vector<std::string> config_children(const std::string& section);

// "integer 1..4096", "number > 0", "fp64 | fp32 | ...": the type and range as the docs give it.
std::string describe_type(const ConfigKey& key);

// The keys as a Markdown table (path, type and range, default, unit, meaning): what
// `raycross keys` prints and docs/configuration.md holds.
std::string config_reference_markdown();

}  // namespace raycross
