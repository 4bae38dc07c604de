// The building blocks of the configuration schema (config_schema.h): a key of each type, made
// from its path, range, unit, meaning and the Config member it stores into. Shared by the
// files that declare the keys.
#pragma once

#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "input/config_schema.h"

namespace raycross::config_keys {

// Upper bound for latencies and cycle counts: far beyond any real design, and it keeps sums of
// latencies over thousands of lanes well inside 64-bit cycle counters.
constexpr std::int64_t kMaxCycles = 1000000;
constexpr std::int64_t kMaxLanes = 4096;
constexpr std::int64_t kMaxCycle = std::numeric_limits<std::int64_t>::max();

inline const std::vector<std::string> kFormatWords = {"fp64", "fp32", "fp16", "bf16", "fixed"};
inline const std::vector<std::string> kRoundingWords = {"nearest_even", "nearest", "truncate",
                                                        "truncate_zero"};
inline const std::vector<std::string> kOverflowWords = {"saturate", "wrap"};
inline const char* const kUnits[] = {"mul", "add", "div", "cmp"};

inline ConfigKey key(std::string path, KeyType type, std::string unit, std::string meaning) {
  ConfigKey k;
  k.path = std::move(path);
  k.type = type;
  k.unit = std::move(unit);
  k.meaning = std::move(meaning);
  return k;
}

// `field` is a generic lambda giving the key's member of a Config (const or not).
template <class Field>
ConfigKey integer_key(std::string path, std::int64_t lo, std::int64_t hi, std::string unit,
                      std::string meaning, Field field) {
  ConfigKey k = key(std::move(path), KeyType::integer, std::move(unit), std::move(meaning));
  k.min = lo;
  k.max = hi;
  k.read = [lo, hi, field, p = k.path](const YamlReader& r, const YAML::Node& n, Config& c,
                                       ConfigReading&) {
    using T = std::remove_reference_t<decltype(field(c))>;
    field(c) = static_cast<T>(r.integer(n, p, lo, hi));
  };
  k.value = [field](const Config& c) { return nlohmann::json(field(c)); };
  return k;
}

template <class Field>
ConfigKey boolean_key(std::string path, std::string meaning, Field field) {
  ConfigKey k = key(std::move(path), KeyType::boolean, "", std::move(meaning));
  k.read = [field, p = k.path](const YamlReader& r, const YAML::Node& n, Config& c,
                               ConfigReading&) { field(c) = r.boolean(n, p); };
  k.value = [field](const Config& c) { return nlohmann::json(field(c)); };
  return k;
}

// A key whose words name the values of an enum (or bool) in declaration order.
template <class Field>
ConfigKey choice_key(std::string path, std::vector<std::string> words, std::string meaning,
                     Field field) {
  ConfigKey k = key(std::move(path), KeyType::choice, "", std::move(meaning));
  k.words = std::move(words);
  k.read = [field, p = k.path, w = k.words](const YamlReader& r, const YAML::Node& n, Config& c,
                                            ConfigReading&) {
    using T = std::remove_reference_t<decltype(field(c))>;
    field(c) = static_cast<T>(r.choice_index(n, p, w));
  };
  k.value = [field, w = k.words](const Config& c) {
    return nlohmann::json(w[static_cast<std::size_t>(field(c))]);
  };
  return k;
}

template <class Field>
ConfigKey number_key(std::string path, double lo, bool inclusive, std::string unit,
                     std::string meaning, Field field) {
  ConfigKey k = key(std::move(path), KeyType::number, std::move(unit), std::move(meaning));
  k.number_min = lo;
  k.min_inclusive = inclusive;
  k.read = [lo, inclusive, field, p = k.path](const YamlReader& r, const YAML::Node& n, Config& c,
                                              ConfigReading&) {
    const double x = r.finite_double(n, p);
    if (inclusive ? !(x >= lo) : !(x > lo)) {
      std::ostringstream bound;
      bound << (inclusive ? ">= " : "> ") << lo;
      r.fail(n, p, p + " must be " + bound.str());
    }
    field(c) = x;
  };
  k.value = [field](const Config& c) { return nlohmann::json(field(c)); };
  return k;
}

// A whole number in [lo, hi] or `word`; `store(c, word_given, number)` keeps it.
template <class Store, class Value>
ConfigKey integer_or_word_key(std::string path, std::int64_t lo, std::int64_t hi, std::string word,
                              std::string unit, std::string meaning, Store store, Value value) {
  ConfigKey k = key(std::move(path), KeyType::integer_or_word, std::move(unit), std::move(meaning));
  k.min = lo;
  k.max = hi;
  k.words = {word};
  k.read = [lo, hi, word, store, p = k.path](const YamlReader& r, const YAML::Node& n, Config& c,
                                             ConfigReading& reading) {
    if (n.IsScalar() && n.Scalar() == word) return store(c, reading, true, 0);
    std::int64_t x = 0;
    const std::string& text = n.IsScalar() ? n.Scalar() : std::string();
    if (n.IsScalar() && !parse_int_text(text.data(), text.data() + text.size(), x))
      r.fail(n, p, p + " must be an integer or " + word + ", not '" + text + "'");
    store(c, reading, false, r.integer(n, p, lo, hi));
  };
  k.value = value;
  return k;
}

inline nlohmann::json int_or_auto(bool is_auto, int bits) {
  return is_auto ? nlohmann::json("auto") : nlohmann::json(bits);
}

// `k`, also recording that the file gives this field of stage `stage` (none when < 0).
inline ConfigKey marking(ConfigKey k, int stage, ConfigReading::Field field) {
  if (stage < 0) return k;
  k.read = [read = k.read, stage, field](const YamlReader& r, const YAML::Node& n, Config& c,
                                         ConfigReading& reading) {
    read(r, n, c, reading);
    reading.stage_given[static_cast<std::size_t>(stage)].set(field);
  };
  return k;
}

// `k` also records where the file gives it, for messages about the scene it meets later.
template <class At>
ConfigKey locating(ConfigKey k, At at) {
  k.read = [read = k.read, at, p = k.path](const YamlReader& r, const YAML::Node& n, Config& c,
                                           ConfigReading& reading) {
    read(r, n, c, reading);
    at(c) = r.where(n, p);
  };
  return k;
}

// The cost table's keys and the memory system's (config_schema_system.cpp).
void cost_keys(std::vector<ConfigKey>& out);
void memory_keys(std::vector<ConfigKey>& out);

}  // namespace raycross::config_keys
