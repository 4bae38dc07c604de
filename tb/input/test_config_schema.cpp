// The configuration schema (config_schema.h) against configs/default.yaml key by key, and every
// key's declared type and range against what the loader accepts.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "common/expect_input_error.h"
#include "datapath/divider_config.h"
#include "input/config.h"
#include "input/config_schema.h"
#include "util/yaml_input.h"

namespace raycross {
namespace {

std::string source_path(const std::string& relative) {
  return std::string(RAYCROSS_SOURCE_DIR) + "/" + relative;
}

// Loading `text` is refused at `line` for a reason containing `fragment`.
void expect_refused(const std::string& text, int line, const std::string& fragment) {
  const auto e = tb::input_error_of([&] { load_config_text(text, "c.yaml"); });
  EXPECT_INPUT_ERROR(e, text, "c.yaml", line, fragment);
}

// Leaves of a YAML tree by dotted path; `sections` gets every map's path.
void leaves(const YAML::Node& n, const std::string& path, std::map<std::string, YAML::Node>& out,
            std::set<std::string>& sections) {
  if (n.IsMap()) {
    sections.insert(path);
    for (auto it = n.begin(); it != n.end(); ++it)
      leaves(it->second, YamlReader::child(path, it->first.Scalar()), out, sections);
    return;
  }
  out[path] = n;
}

// The section a key sits in ("arith.stages.plane" for "arith.stages.plane.format").
std::string parent(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

TEST(ConfigSchema, DefaultYamlListsEveryKeyAndOnlyKeysOfTheSchema) {
  const std::string file = source_path("configs/default.yaml");
  const YAML::Node root = yaml_load_text(read_text_file(file), file);
  std::map<std::string, YAML::Node> written;
  std::set<std::string> sections;
  leaves(root, "", written, sections);
  for (const auto& [path, node] : written)
    EXPECT_NE(find_config_key(path), nullptr) << path << " is in default.yaml but not a key";
  for (const ConfigKey& k : config_schema()) {
    // A stage's own format is an empty map there ({}: all of arith's keys).
    const bool listed = written.count(k.path) > 0 || sections.count(parent(k.path)) > 0;
    EXPECT_TRUE(listed) << k.path << " is a key that default.yaml does not list";
  }
}

TEST(ConfigSchema, DefaultYamlValuesAreWhatTheResolvedConfigHolds) {
  const std::string file = source_path("configs/default.yaml");
  const YAML::Node root = yaml_load_text(read_text_file(file), file);
  std::map<std::string, YAML::Node> written;
  std::set<std::string> sections;
  leaves(root, "", written, sections);
  const Config c = load_config(file);
  for (const auto& [path, node] : written) {
    const ConfigKey* k = find_config_key(path);
    ASSERT_NE(k, nullptr) << path;
    const nlohmann::json v = k->value(c);
    switch (k->type) {
      case KeyType::integer:
      case KeyType::number: EXPECT_EQ(v.get<double>(), std::stod(node.Scalar())) << path; break;
      case KeyType::boolean: EXPECT_EQ(v.get<bool>(), node.Scalar() == "true") << path; break;
      case KeyType::lanes: EXPECT_EQ(v.size(), std::stoul(node.Scalar())) << path; break;
      default: EXPECT_EQ(v.is_string() ? v.get<std::string>() : v.dump(), node.Scalar()) << path;
    }
  }
}

TEST(ConfigSchema, EveryKeyHasAMeaningAndKeysAreUnique) {
  std::set<std::string> seen;
  for (const ConfigKey& k : config_schema()) {
    EXPECT_TRUE(seen.insert(k.path).second) << k.path << " declared twice";
    EXPECT_FALSE(k.meaning.empty()) << k.path;
    EXPECT_TRUE(k.read && k.value) << k.path;
  }
  EXPECT_GT(seen.size(), 100u);
}

// The text of a file setting `path` to `value`, nested as the path says.
std::string one_key(const std::string& path, const std::string& value) {
  std::string text, indent;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    text += indent + path.substr(start, dot == std::string::npos ? dot : dot - start) + ":";
    if (dot == std::string::npos) break;
    text += "\n";
    indent += "  ";
    start = dot + 1;
  }
  return text + " " + value + "\n";
}

// Each key's declared range is what the loader enforces: its ends load, one past each end is
// refused at the value's line.
TEST(ConfigSchema, DeclaredRangesAreEnforcedAtBothEnds) {
  int checked = 0;
  for (const ConfigKey& k : config_schema()) {
    if (k.type != KeyType::integer && k.type != KeyType::integer_or_word) continue;
    // trace.start_cycle/end_cycle: both ends of int64 cannot be passed by one.
    const bool full_range = k.max == std::numeric_limits<std::int64_t>::max();
    const int line = static_cast<int>(std::count(k.path.begin(), k.path.end(), '.')) + 1;
    for (std::int64_t v : {k.min, k.max}) {
      // A fixed word's int_bits + frac_bits is at most 53, so the far end of one needs the
      // other lowered: refused for that reason alone.
      if (k.path.rfind("arith", 0) == 0 && v == k.max) continue;
      EXPECT_NO_THROW(load_config_text(one_key(k.path, std::to_string(v)), "c.yaml"))
          << k.path << " = " << v;
    }
    for (std::int64_t v : {k.min - 1, full_range ? k.min - 1 : k.max + 1}) {
      SCOPED_TRACE(k.path + " = " + std::to_string(v));
      expect_refused(one_key(k.path, std::to_string(v)), line,
                     "must be between " + std::to_string(k.min) + " and " + std::to_string(k.max));
    }
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

TEST(ConfigSchema, ChoicesAcceptTheirWordsAndRefuseOthers) {
  for (const ConfigKey& k : config_schema()) {
    if (k.type != KeyType::choice) continue;
    const int line = static_cast<int>(std::count(k.path.begin(), k.path.end(), '.')) + 1;
    for (const std::string& w : k.words) {
      const Config c = load_config_text(one_key(k.path, w), "c.yaml");
      EXPECT_EQ(k.value(c), w) << k.path;
    }
    SCOPED_TRACE(k.path);
    expect_refused(one_key(k.path, "bogus"), line, "must be one of: ");
  }
}

TEST(ConfigSchema, NumbersRefuseValuesBelowTheirBound) {
  for (const ConfigKey& k : config_schema()) {
    if (k.type != KeyType::number) continue;
    const int line = static_cast<int>(std::count(k.path.begin(), k.path.end(), '.')) + 1;
    const double below = k.min_inclusive ? k.number_min - 1 : k.number_min;
    SCOPED_TRACE(k.path);
    expect_refused(one_key(k.path, std::to_string(below)), line,
                   std::string("must be ") + (k.min_inclusive ? ">= " : "> "));
  }
}

// The divider model and the config agree on the divider's ranges (they are declared once).
TEST(ConfigSchema, DividerRangesMatchTheDividerModel) {
  for (const char* name : {"seed_bits", "iterations", "quotient_bits", "bits_per_cycle"}) {
    const ConfigKey* k = find_config_key(std::string("divider.") + name);
    ASSERT_NE(k, nullptr);
    DividerConfig d;
    int& field = std::string(name) == "seed_bits"       ? d.seed_bits
                 : std::string(name) == "iterations"    ? d.iterations
                 : std::string(name) == "quotient_bits" ? d.quotient_bits
                                                        : d.bits_per_cycle;
    field = static_cast<int>(k->max);
    EXPECT_NO_THROW(validate(d)) << name;
    field = static_cast<int>(k->max + 1);
    EXPECT_THROW(validate(d), std::invalid_argument) << name;
    field = static_cast<int>(k->min - 1);
    EXPECT_THROW(validate(d), std::invalid_argument) << name;
  }
}

// The resolved config written to stats.json loads back to itself, key for key.
TEST(ConfigSchema, ResolvedConfigReloadsToItself) {
  const Config c = load_config(source_path("configs/default.yaml"));
  nlohmann::json j = config_to_json(c);
  j.erase("file");
  const Config back = load_config_text(j.dump(), "c.yaml");
  for (const ConfigKey& k : config_schema()) EXPECT_EQ(k.value(back), k.value(c)) << k.path;
}

}  // namespace
}  // namespace raycross
