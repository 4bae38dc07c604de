#include "cli/explore_space.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "architecture/stats_catalogue.h"
#include "cli/sweep_definition.h"
#include "input/config.h"
#include "input/config_schema.h"
#include "input/scene.h"
#include "util/input_error.h"
#include "util/json_text.h"
#include "util/yaml_input.h"

namespace raycross {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kScene = "scene.";

bool is_scene_key(const std::string& key) { return key.rfind(kScene, 0) == 0; }

// A dotted key name: no spaces, no '=', no empty part.
std::string key_name(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) r.fail(node, path, path + ": keys must be plain names");
  const std::string k = node.Scalar();
  bool ok = !k.empty() && k.front() != '.' && k.back() != '.' && k.find("..") == std::string::npos;
  for (char c : k)
    ok = ok && c != '=' && !std::isspace(static_cast<unsigned char>(c)) &&
         !std::iscntrl(static_cast<unsigned char>(c));
  if (!ok || k == "scene") r.fail(node, path, path + ": '" + k + "' is not a key name");
  return k;
}

std::string scalar(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar() || node.Scalar().empty())
    r.fail(node, path, path + " must be a single value (number, string or boolean)");
  if (node.Scalar().find_first_of("\n\r") != std::string::npos)
    r.fail(node, path, path + " must fit on one line");
  return node.Scalar();
}

std::string file_path(const YamlReader& r, const YAML::Node& node, const char* key,
                      const std::string& directory) {
  const std::string written = r.string(node, key);
  if (written.empty()) r.fail(node, key, std::string(key) + " is empty");
  const fs::path resolved = fs::absolute(path_join(directory, written)).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec))
    r.fail(node, key,
           std::string(key) + " file " + written + " not found (" + resolved.string() + ")");
  return resolved.string();
}

// Loads the configuration or the scene with the fixed keys and `key`=`value`: what a trial
// with that value runs, refused here rather than after the search has started.
class ValueCheck {
 public:
  ValueCheck(const ExploreSpace& s, std::string file) : m_s(s), m_file(std::move(file)) {}

  void check(const std::string& key, const std::string& value, int line,
             const std::string& what) const {
    std::vector<KeyOverride> config, scene;
    for (const auto& [k, v] : m_s.fixed)
      (is_scene_key(k) ? scene : config).push_back({strip(k), v});
    if (!key.empty()) (is_scene_key(key) ? scene : config).push_back({strip(key), value});
    try {
      if (key.empty() || !is_scene_key(key)) load_config(m_s.config_path, config);
      if (key.empty() || is_scene_key(key)) load_scene(m_s.scene_path, scene);
    } catch (const InputError& e) {
      throw InputError(m_file, line, what + ": " + e.reason() + " (in " + e.file() + ")");
    }
  }

 private:
  static std::string strip(const std::string& k) {
    return is_scene_key(k) ? k.substr(std::string(kScene).size()) : k;
  }
  const ExploreSpace& m_s;
  std::string m_file;
};

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void read_param(const YamlReader& r, const YAML::Node& key_node, const YAML::Node& spec,
                const std::string& path, ExploreParam& p) {
  if (!spec.IsMap())
    r.fail(key_node, path,
           path +
               " must be a map: {int: [LOW, HIGH]}, {float: [LOW, HIGH]} or "
               "{choice: [A, B, ...]}");
  r.require_map(spec, path, {"int", "float", "choice", "log", "step"});
  int kinds = 0;
  for (const char* k : {"int", "float", "choice"}) kinds += spec[k] ? 1 : 0;
  if (kinds != 1) r.fail(spec, path, path + ": give exactly one of int, float and choice");
  if (const YAML::Node n = r.optional(spec, path, "log")) p.log = r.boolean(n, path + ".log");
  const YAML::Node step = r.optional(spec, path, "step");
  if (const YAML::Node c = r.optional(spec, path, "choice")) {
    p.kind = "choice";
    r.require_sequence(c, path + ".choice");
    if (c.size() == 0) r.fail(c, path + ".choice", path + ".choice is empty");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const std::string where = YamlReader::element(path + ".choice", i);
      const std::string v = scalar(r, c[i], where);
      if (!seen.insert(v).second) r.fail(c[i], where, where + ": " + v + " is listed twice");
      p.choices.push_back(v);
    }
    if (p.log || step) r.fail(spec, path, path + ": log and step apply to int and float only");
    return;
  }
  p.kind = spec["int"] ? "int" : "float";
  const std::string bounds_path = path + "." + p.kind;
  const YAML::Node b = spec[p.kind];
  if (!b.IsSequence() || b.size() != 2)
    r.fail(b, bounds_path, bounds_path + " must be [LOW, HIGH]");
  if (p.kind == "int") {
    p.low = static_cast<double>(r.integer(b[0], bounds_path + "[0]", -(1LL << 53), 1LL << 53));
    p.high = static_cast<double>(r.integer(b[1], bounds_path + "[1]", -(1LL << 53), 1LL << 53));
    if (p.low > p.high) r.fail(b, bounds_path, bounds_path + ": LOW is above HIGH");
    if (step) p.step = r.integer(step, path + ".step", 1, 1LL << 53);
    if (p.log && p.step != 1) r.fail(step, path, path + ": a log range has no step");
    if (std::fmod(p.high - p.low, static_cast<double>(p.step)) != 0.0)
      r.fail(b, bounds_path, bounds_path + ": HIGH - LOW must be a multiple of step");
  } else {
    p.low = r.finite_double(b[0], bounds_path + "[0]");
    p.high = r.finite_double(b[1], bounds_path + "[1]");
    if (!(p.low < p.high)) r.fail(b, bounds_path, bounds_path + ": LOW must be below HIGH");
    if (step) r.fail(step, path, path + ": a float range has no step");
  }
  if (p.log && p.low <= 0.0) r.fail(b, bounds_path, bounds_path + ": a log range needs LOW > 0");
}

std::string stats_key(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  const std::string k = key_name(r, node, path);
  // A text (bottleneck.block) passes here and fails its trials, each with the reason.
  if (k.rfind("config.", 0) == 0 || k.find('[') != std::string::npos || !describe_stat(k))
    r.fail(node, path,
           path + ": " + k +
               " is not a number of stats.json (raycross keys --stats lists them, e.g. "
               "rays_per_second, resources.built.area_um2, hit_disagree_rate)");
  return k;
}

}  // namespace

ExploreSpace load_explore_space(const std::string& file) {
  const std::string text = read_text_file(file);
  const YAML::Node root = yaml_load_text(text, file);
  const YamlReader r(file);
  ExploreSpace s;
  s.file_abs = fs::absolute(file).lexically_normal().string();
  r.require_map(root, "",
                {"config", "scene", "set", "scene_set", "space", "objectives", "constraints",
                 "search", "spot_check"});
  const std::string directory = path_directory(file);
  s.config_path = file_path(r, r.required(root, "", "config"), "config", directory);
  s.scene_path = file_path(r, r.required(root, "", "scene"), "scene", directory);

  std::set<std::string> keys;
  const ValueCheck check(s, file);
  for (const char* section : {"set", "scene_set"}) {
    const YAML::Node map = r.optional(root, "", section);
    if (!map) continue;
    if (!map.IsMap()) r.fail(map, section, std::string(section) + " must be a map of key: value");
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string where = YamlReader::child(section, it->first.Scalar());
      std::string k = key_name(r, it->first, section);
      if (std::string(section) == "scene_set") k = kScene + k;
      if (it->second.IsNull()) r.fail(it->first, where, where + " has no value");
      const std::string v = scalar(r, it->second, where);
      if (!keys.insert(k).second) r.fail(it->first, where, "key " + k + " is set twice");
      s.fixed.emplace_back(k, v);
      check.check("", "", yaml_line(it->first), where + ": " + v);
    }
  }

  const YAML::Node space = r.required(root, "", "space");
  if (!space.IsMap() || space.size() == 0)
    r.fail(space, "space", "space must be a map of the keys to search: key: {int|float|choice}");
  for (auto it = space.begin(); it != space.end(); ++it) {
    ExploreParam p;
    p.key = key_name(r, it->first, "space");
    const std::string where = "space." + p.key;
    if (!keys.insert(p.key).second)
      r.fail(it->first, where, "key " + p.key + " is also fixed in set or scene_set");
    if (!is_scene_key(p.key) && !find_config_key(p.key))
      r.fail(it->first, where,
             where + ": " + p.key +
                 " is not a configuration key (raycross keys lists them; a scene key takes the "
                 "scene. prefix)");
    read_param(r, it->first, it->second, where, p);
    if (p.kind == "choice") {
      for (std::size_t i = 0; i < p.choices.size(); ++i)
        check.check(p.key, p.choices[i], yaml_line(it->second["choice"][i]),
                    where + ": " + p.choices[i]);
    } else {
      const YAML::Node b = it->second[p.kind];
      const bool whole = p.kind == "int";
      check.check(p.key, whole ? b[0].Scalar() : number_text(p.low), yaml_line(b[0]),
                  where + ": " + b[0].Scalar());
      check.check(p.key, whole ? b[1].Scalar() : number_text(p.high), yaml_line(b[1]),
                  where + ": " + b[1].Scalar());
    }
    s.params.push_back(std::move(p));
  }

  const YAML::Node objectives = r.required(root, "", "objectives");
  if (!objectives.IsMap() || objectives.size() == 0 || objectives.size() > 4)
    r.fail(objectives, "objectives",
           "objectives must be a map of one to four stats.json keys: min or max");
  for (auto it = objectives.begin(); it != objectives.end(); ++it) {
    const std::string k = stats_key(r, it->first, "objectives");
    s.objectives.push_back({k, r.choice(it->second, "objectives." + k, {"min", "max"})});
  }
  if (const YAML::Node cs = r.optional(root, "", "constraints")) {
    if (!cs.IsMap()) r.fail(cs, "constraints", "constraints must be a map of key: {min, max}");
    for (auto it = cs.begin(); it != cs.end(); ++it) {
      ExploreConstraint c;
      c.key = stats_key(r, it->first, "constraints");
      const std::string where = "constraints." + c.key;
      r.require_map(it->second, where, {"min", "max"});
      if (const YAML::Node n = r.optional(it->second, where, "min"))
        c.min = r.finite_double(n, where + ".min");
      if (const YAML::Node n = r.optional(it->second, where, "max"))
        c.max = r.finite_double(n, where + ".max");
      if (!c.min && !c.max) r.fail(it->first, where, where + ": give min, max or both");
      if (c.min && c.max && *c.min > *c.max)
        r.fail(it->second, where, where + ": min is above max");
      s.constraints.push_back(std::move(c));
    }
  }
  if (const YAML::Node search = r.optional(root, "", "search")) {
    r.require_map(search, "search", {"sampler", "trials", "seed", "batch", "population"});
    if (const YAML::Node n = r.optional(search, "search", "sampler"))
      s.sampler = r.choice(n, "search.sampler", {"nsga2", "tpe"});
    if (const YAML::Node n = r.optional(search, "search", "trials"))
      s.trials = r.integer(n, "search.trials", 1, 100000);
    if (const YAML::Node n = r.optional(search, "search", "seed"))
      s.seed = r.integer(n, "search.seed", 0, 4294967295LL);
    if (const YAML::Node n = r.optional(search, "search", "batch"))
      s.batch = r.integer(n, "search.batch", 1, 64);
    if (const YAML::Node n = r.optional(search, "search", "population")) {
      if (s.sampler != "nsga2")
        r.fail(n, "search.population", "search.population is NSGA-II's (sampler: nsga2)");
      s.population = r.integer(n, "search.population", 2, 100000);
    }
  }
  if (const YAML::Node n = r.optional(root, "", "spot_check"))
    s.spot_check = r.integer(n, "spot_check", 0, 1000);
  return s;
}

json explore_space_json(const ExploreSpace& s) {
  json j;
  j["space_file"] = s.file_abs;
  j["config"] = s.config_path;
  j["scene"] = s.scene_path;
  j["fixed"] = json::array();
  for (const auto& [k, v] : s.fixed) j["fixed"].push_back({k, v});
  j["params"] = json::array();
  for (const ExploreParam& p : s.params) {
    json q = {{"key", p.key}, {"kind", p.kind}};
    if (p.kind == "choice") {
      q["choices"] = p.choices;
    } else {
      q["low"] = p.low;
      q["high"] = p.high;
      q["log"] = p.log;
      if (p.kind == "int") q["step"] = p.step;
    }
    j["params"].push_back(q);
  }
  j["objectives"] = json::array();
  for (const ExploreObjective& o : s.objectives)
    j["objectives"].push_back({{"key", o.key}, {"sense", o.sense}});
  j["constraints"] = json::array();
  for (const ExploreConstraint& c : s.constraints)
    j["constraints"].push_back({{"key", c.key},
                                {"min", c.min ? json(*c.min) : json(nullptr)},
                                {"max", c.max ? json(*c.max) : json(nullptr)}});
  j["search"] = {
      {"sampler", s.sampler}, {"seed", s.seed}, {"batch", s.batch}, {"population", s.population}};
  j["spot_check"] = s.spot_check;
  j["definition_hash"] = sweep_detail::hash_hex(json_text(j));
  j["search"]["trials"] = s.trials;
  return j;
}

}  // namespace raycross
