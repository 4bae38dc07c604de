#include "cli/sweep_definition.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <set>
#include <unordered_map>

#include "util/input_error.h"
#include "util/json_text.h"
#include "util/yaml_input.h"

namespace raycross::sweep_detail {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kManifestFormat = 1;
constexpr std::size_t kMaxPoints = 1000000;

std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex64(std::uint64_t value) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value));
  return buf;
}

}  // namespace

std::string hash_hex(const std::string& text) { return hex64(fnv1a64(text)); }

// ---------------------------------------------------------------------------------------------
// The sweep definition

namespace {

std::string setting_list(const std::vector<Setting>& settings, const char* separator) {
  std::string out;
  for (const Setting& s : settings) out += (out.empty() ? "" : separator) + s.key + "=" + s.value;
  return out;
}

// Sorted by key, so the id does not depend on how the grid's keys were ordered.
std::string canonical(std::vector<Setting> settings) {
  std::sort(settings.begin(), settings.end(),
            [](const Setting& a, const Setting& b) { return a.key < b.key; });
  std::string out;
  for (const Setting& s : settings) out += s.key + "=" + s.value + ";";
  return out;
}

json settings_json(const std::vector<Setting>& settings) {
  json a = json::array();
  for (const Setting& s : settings) a.push_back({s.key, s.value});
  return a;
}

std::vector<Setting> settings_from_json(const json& a) {
  std::vector<Setting> out;
  for (const json& kv : a)
    out.push_back({kv.at(0).get<std::string>(), kv.at(1).get<std::string>()});
  return out;
}

void finish_definition(Sweep& s) {
  json d;
  d["config"] = s.config_written;
  d["scene"] = s.scene_written;
  d["fixed"] = settings_json(s.fixed);
  json points = json::array();
  for (const Point& p : s.points) points.push_back({p.id, settings_json(p.settings)});
  d["points"] = points;
  s.definition_hash = hash_hex(json_text(d));
}

class SweepReader {
 public:
  explicit SweepReader(const std::string& file) : m_r(file) {}

  std::string key(const YAML::Node& key_node, const std::string& path) const {
    if (!key_node.IsScalar()) m_r.fail(key_node, path, path + ": keys must be plain names");
    const std::string k = key_node.Scalar();
    const std::string where = YamlReader::child(path, k);
    bool ok = !k.empty() && k != "scene." && k.back() != '.';
    for (char c : k)
      ok = ok && c != '=' && !std::isspace(static_cast<unsigned char>(c)) &&
           !std::iscntrl(static_cast<unsigned char>(c));
    if (!ok) m_r.fail(key_node, where, path + ": '" + k + "' is not a key name (key.subkey...)");
    return k;
  }

  std::string value(const YAML::Node& node, const std::string& path) const {
    if (node.IsNull()) m_r.fail(node, path, path + " has no value");
    if (!node.IsScalar())
      m_r.fail(node, path, path + " must be a single value (number, string or boolean)");
    const std::string& v = node.Scalar();
    for (char c : v)
      if (c == '\n' || c == '\r') m_r.fail(node, path, path + " must fit on one line");
    return v;
  }

  // A map of key: value. `scope` is prepended to every key (the scene_set section).
  void settings(const YAML::Node& map, const std::string& path, const std::string& scope,
                std::vector<Setting>& out, std::vector<int>& lines) const {
    if (!map.IsMap()) m_r.fail(map, path, path + " must be a map of key: value");
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string k = scope + key(it->first, path);
      const std::string where = YamlReader::child(path, it->first.Scalar());
      // yaml-cpp marks an empty value at the next token: report it at its key.
      if (it->second.IsNull()) m_r.fail(it->first, where, where + " has no value");
      out.push_back({k, value(it->second, where)});
      lines.push_back(yaml_line(it->first));
    }
  }

  const YamlReader& r() const { return m_r; }

 private:
  YamlReader m_r;
};

std::string file_path(const YamlReader& r, const YAML::Node& node, const char* key,
                      const std::string& directory, std::string& written) {
  written = r.string(node, key);
  if (written.empty()) r.fail(node, key, std::string(key) + " is empty");
  const fs::path resolved = fs::absolute(path_join(directory, written)).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec))
    r.fail(node, key,
           std::string(key) + " file " + written + " not found (" + resolved.string() + ")");
  return resolved.string();
}
}  // namespace

Sweep load_sweep_text(const std::string& text, const std::string& file) {
  Sweep s;
  s.file_abs = fs::absolute(file).lexically_normal().string();
  s.file_hash = hash_hex(text);
  const YAML::Node root = yaml_load_text(text, file);
  const SweepReader reader(file);
  const YamlReader& r = reader.r();
  r.require_map(root, "", {"config", "scene", "set", "scene_set", "grid", "points"});
  const std::string directory = path_directory(file);
  s.config_path =
      file_path(r, r.required(root, "", "config"), "config", directory, s.config_written);
  s.scene_path = file_path(r, r.required(root, "", "scene"), "scene", directory, s.scene_written);

  std::vector<int> fixed_lines;
  if (const YAML::Node set = r.optional(root, "", "set"))
    reader.settings(set, "set", "", s.fixed, fixed_lines);
  if (const YAML::Node set = r.optional(root, "", "scene_set"))
    reader.settings(set, "scene_set", kSceneScope, s.fixed, fixed_lines);
  std::set<std::string> fixed_keys;
  for (std::size_t i = 0; i < s.fixed.size(); ++i)
    if (!fixed_keys.insert(s.fixed[i].key).second)
      throw InputError(file, fixed_lines[i], "key " + s.fixed[i].key + " is set twice");

  const YAML::Node grid = r.optional(root, "", "grid");
  const YAML::Node points = r.optional(root, "", "points");
  if (!grid && !points) r.fail(root, "", "nothing to run: give a grid, points, or both");

  std::unordered_map<std::string, std::size_t> seen;  // canonical list -> point index
  const auto add_point = [&](std::vector<Setting> settings, const YAML::Node& node,
                             const std::string& path) {
    std::string c = canonical(settings);
    const auto [it, fresh] = seen.emplace(c, s.points.size());
    if (!fresh)
      r.fail(node, path,
             path + " repeats point " + std::to_string(it->second) + " (" +
                 setting_list(s.points[it->second].settings, " ") + ")");
    Point p;
    p.id = hash_hex(c);
    p.settings = std::move(settings);
    p.label = setting_list(p.settings, " ");
    s.points.push_back(std::move(p));
  };
  const auto add_column = [&s](const std::string& key) {
    if (std::find(s.columns.begin(), s.columns.end(), key) == s.columns.end())
      s.columns.push_back(key);
  };

  if (grid) {
    if (!grid.IsMap()) r.fail(grid, "grid", "grid must be a map of key: [values...]");
    if (grid.size() == 0) r.fail(grid, "grid", "grid is empty");
    std::vector<std::string> keys;
    std::vector<std::vector<std::string>> values;
    std::size_t total = 1;
    for (auto it = grid.begin(); it != grid.end(); ++it) {
      const std::string k = reader.key(it->first, "grid");
      const std::string path = YamlReader::child("grid", k);
      if (fixed_keys.count(k))
        r.fail(it->first, path, path + " is also fixed in set/scene_set: sweep it or fix it");
      const YAML::Node list = it->second;
      if (list.IsNull()) r.fail(it->first, path, path + " has no value");
      if (!list.IsSequence()) r.fail(list, path, path + " must be a list of values");
      if (list.size() == 0) r.fail(list, path, path + " is empty");
      std::vector<std::string> vs;
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string v = reader.value(list[i], YamlReader::element(path, i));
        if (std::find(vs.begin(), vs.end(), v) != vs.end())
          r.fail(list[i], YamlReader::element(path, i),
                 YamlReader::element(path, i) + ": value " + v + " is listed twice");
        vs.push_back(v);
      }
      if (total > kMaxPoints / vs.size())
        r.fail(list, path, "the grid has more than " + std::to_string(kMaxPoints) + " points");
      total *= vs.size();
      keys.push_back(k);
      values.push_back(std::move(vs));
      add_column(k);
    }
    // Cartesian product, last key fastest: count in mixed radix.
    std::vector<std::size_t> digit(keys.size(), 0);
    for (std::size_t n = 0; n < total; ++n) {
      std::vector<Setting> settings;
      for (std::size_t k = 0; k < keys.size(); ++k)
        settings.push_back({keys[k], values[k][digit[k]]});
      add_point(std::move(settings), grid, "grid");
      for (std::size_t k = keys.size(); k-- > 0;) {
        if (++digit[k] < values[k].size()) break;
        digit[k] = 0;
      }
    }
  }

  if (points) {
    if (!points.IsSequence())
      r.fail(points, "points", "points must be a list of {key: value} maps");
    if (points.size() == 0) r.fail(points, "points", "points is empty");
    if (s.points.size() + points.size() > kMaxPoints)
      r.fail(points, "points", "the sweep has more than " + std::to_string(kMaxPoints) + " points");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string path = YamlReader::element("points", i);
      const YAML::Node p = points[i];
      if (p.IsMap() && p.size() == 0) r.fail(p, path, path + " is empty");
      std::vector<Setting> settings;
      std::vector<int> lines;
      reader.settings(p, path, "", settings, lines);
      for (const Setting& st : settings) add_column(st.key);
      add_point(std::move(settings), p, path);
    }
  }

  std::unordered_map<std::string, std::size_t> ids;
  for (std::size_t i = 0; i < s.points.size(); ++i)
    if (!ids.emplace(s.points[i].id, i).second)
      throw InputError(file, 0,
                       "points " + std::to_string(ids[s.points[i].id]) + " and " +
                           std::to_string(i) + " have the same id " + s.points[i].id);
  finish_definition(s);
  return s;
}

fs::path point_dir(const fs::path& out, const Point& p) { return out / "points" / p.id; }

// ---------------------------------------------------------------------------------------------
// The manifest (DIR/sweep.json)

json manifest_json(const Sweep& s, int shard_index, int shard_count) {
  json m;
  m["raycross_sweep"] = kManifestFormat;
  m["raycross_version"] = RAYCROSS_VERSION;
  m["sweep_file"] = s.file_abs;
  m["sweep_file_hash"] = s.file_hash;
  m["definition_hash"] = s.definition_hash;
  m["config"] = s.config_written;
  m["scene"] = s.scene_written;
  m["config_path"] = s.config_path;
  m["scene_path"] = s.scene_path;
  m["fixed"] = settings_json(s.fixed);
  m["columns"] = s.columns;
  json points = json::array();
  for (const Point& p : s.points)
    points.push_back({{"id", p.id}, {"set", settings_json(p.settings)}});
  m["points"] = points;
  m["shard"] = {{"index", shard_index}, {"count", shard_count}};
  return m;
}

Sweep load_sweep(const std::string& file) { return load_sweep_text(read_text_file(file), file); }

Sweep sweep_from_manifest(const json& m) {
  Sweep s;
  s.file_abs = m.at("sweep_file").get<std::string>();
  s.file_hash = m.at("sweep_file_hash").get<std::string>();
  s.config_written = m.at("config").get<std::string>();
  s.scene_written = m.at("scene").get<std::string>();
  s.config_path = m.at("config_path").get<std::string>();
  s.scene_path = m.at("scene_path").get<std::string>();
  s.fixed = settings_from_json(m.at("fixed"));
  s.columns = m.at("columns").get<std::vector<std::string>>();
  for (const json& p : m.at("points")) {
    Point point;
    point.id = p.at("id").get<std::string>();
    point.settings = settings_from_json(p.at("set"));
    point.label = setting_list(point.settings, " ");
    s.points.push_back(std::move(point));
  }
  finish_definition(s);
  return s;
}

std::optional<json> read_json(const fs::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) return std::nullopt;
  try {
    return json::parse(is);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

std::optional<json> read_manifest(const fs::path& dir) {
  const fs::path path = dir / "sweep.json";
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  const std::optional<json> m = read_json(path);
  if (!m || !m->is_object() || !m->contains("definition_hash") || !m->contains("shard"))
    throw InputError(path.string(), 0, "not a raycross sweep manifest");
  return m;
}

std::string shard_text(const json& m) {
  return std::to_string(m["shard"]["index"].get<int>()) + "/" +
         std::to_string(m["shard"]["count"].get<int>());
}

}  // namespace raycross::sweep_detail
