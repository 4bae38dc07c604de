#include "cli/sweep.h"
#include "util/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "util/input_error.h"
#include "util/json_text.h"
#include "util/yaml_input.h"

namespace raycross {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kManifestFormat = 1;
constexpr std::size_t kMaxPoints = 1000000;
const char* const kSceneScope = "scene.";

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

std::string hash_hex(const std::string& text) { return hex64(fnv1a64(text)); }

bool starts_with(const std::string& s, const char* prefix) {
  return s.compare(0, std::strlen(prefix), prefix) == 0;
}

// ---------------------------------------------------------------------------------------------
// The sweep definition

// One key=value handed to a point. A key with the "scene." prefix is a scene key
// (--scene-set without the prefix); any other key is a config key (--set).
struct Setting {
  std::string key, value;
};

struct Point {
  std::string id;
  std::vector<Setting> settings;  // swept and explicit keys, in the order written
  std::string label;              // "kpr=4 scene.objects.generate.faces=36"
};

struct Sweep {
  std::string file_abs;   // the sweep file (empty when merging from manifests only)
  std::string file_hash;  // of its text
  std::string config_written, scene_written;
  std::string config_path, scene_path;  // absolute
  std::vector<Setting> fixed;           // set and scene_set, scene keys prefixed
  std::vector<std::string> columns;     // swept keys, first seen first
  std::vector<Point> points;
  std::string definition_hash;  // what makes two sweeps the same: files as written, keys, points
};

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

// A directory's manifest, or nullopt when it has none; a manifest that cannot be read is an
// InputError.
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

// ---------------------------------------------------------------------------------------------
// sweep.csv

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string json_field(const json& parent, const char* key) {
  if (!parent.is_object() || !parent.contains(key)) return "";
  const json& v = parent[key];
  if (v.is_null()) return "";
  if (v.is_string()) return csv_field(v.get<std::string>());
  return csv_field(json_text(v));
}

const char* const kStatColumns =
    "cycles,cycles_per_ray,rays,objects,kpr,bottleneck,bottleneck_utilisation,wall_seconds,"
    "config_hash,version,seed,lanes_built,area_um2,energy_per_ray_pj,full_area_um2,"
    "full_energy_per_ray_pj,error_rays,hit_disagree_rate,object_disagree_rate,"
    "face_disagree_rate,t_rel_max,t_rel_rms,datapath_hit_disagree_rate,datapath_t_rel_max,"
    "time_per_ray_ns,rays_per_second,power_w,bottleneck_limiting,lane_imbalance";

std::string csv_header(const Sweep& s) {
  std::string h = "point";
  for (const std::string& c : s.columns) h += "," + csv_field(c);
  return h + "," + kStatColumns + "\n";
}

std::string csv_row(const Sweep& s, const Point& p, const json& stats) {
  std::string row = p.id;
  for (const std::string& c : s.columns) {
    row += ",";
    for (const Setting& st : p.settings)
      if (st.key == c) row += csv_field(st.value);
  }
  const json bottleneck = stats.contains("bottleneck") ? stats["bottleneck"] : json();
  row += "," + json_field(stats, "cycles") + "," + json_field(stats, "cycles_per_ray") + "," +
         json_field(stats, "rays") + "," + json_field(stats, "objects") + "," +
         json_field(stats, "kpr") + "," + json_field(bottleneck, "block") + "," +
         json_field(bottleneck, "utilisation") + "," + json_field(stats, "wall_seconds") + "," +
         (stats.contains("config") ? hash_hex(json_text(stats["config"])) : std::string()) + "," +
         json_field(stats, "raycross_version") + "," + json_field(stats, "scene_seed");
  // Resources of the built and of the full architecture (resources.h).
  const json resources = stats.contains("resources") ? stats["resources"] : json();
  const json built = resources.contains("built") ? resources["built"] : json();
  const json full = resources.contains("full") ? resources["full"] : json();
  row += "," + json_field(stats, "lanes_built") + "," + json_field(built, "area_um2") + "," +
         json_field(built, "energy_per_ray_pj") + "," + json_field(full, "area_um2") + "," +
         json_field(full, "energy_per_ray_pj");
  // The error report against the exact reference: total, then the datapath's share.
  const auto part = [&](const char* side) {
    return stats.contains("error") && stats["error"].contains(side) ? stats["error"][side] : json();
  };
  const json total = part("total"), datapath = part("datapath");
  const auto rate_of = [](const json& e, const char* key) {
    return e.contains(key) ? json_field(e[key], "rate") : std::string();
  };
  row += "," + json_field(total, "rays") + "," + rate_of(total, "hit_disagree") + "," +
         rate_of(total, "object_disagree") + "," + rate_of(total, "face_disagree") + "," +
         json_field(total, "t_rel_max") + "," + json_field(total, "t_rel_rms") + "," +
         rate_of(datapath, "hit_disagree") + "," + json_field(datapath, "t_rel_max");
  // Absolute figures at the point's clock, every resource at the limit, and the lanes' spread.
  std::string limiting;
  if (bottleneck.contains("limiting"))
    for (const json& r : bottleneck["limiting"])
      limiting += (limiting.empty() ? "" : "+") + r.get<std::string>();
  const json imbalance = stats.contains("lane_imbalance") ? stats["lane_imbalance"] : json();
  row += "," + json_field(stats, "time_per_ray_ns") + "," + json_field(stats, "rays_per_second") +
         "," + json_field(stats, "power_w") + "," + csv_field(limiting) + "," +
         json_field(imbalance, "ratio");
  return row + "\n";
}

// The row of a finished point (its stats.json parses), else nullopt.
std::optional<std::string> finished_row(const Sweep& s, const Point& p, const fs::path& dir) {
  const std::optional<json> stats = read_json(dir / "stats.json");
  if (!stats || !stats->is_object()) return std::nullopt;
  return csv_row(s, p, *stats);
}

void write_csv(const fs::path& path, const Sweep& s,
               const std::vector<std::optional<std::string>>& rows) {
  std::string text = csv_header(s);
  for (const auto& row : rows)
    if (row) text += *row;
  write_atomically(path, text);
}

// ---------------------------------------------------------------------------------------------
// Text helpers

std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of(
                                       "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789_./=:,+-@%") == std::string::npos;
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string duration_text(double seconds) {
  char buf[32];
  if (seconds < 0) seconds = 0;
  if (seconds < 60) {
    std::snprintf(buf, sizeof buf, "%.0fs", std::ceil(seconds));
  } else if (seconds < 3600) {
    const long s = std::lround(seconds);
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    const long m = std::lround(seconds / 60);
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", m / 60, m % 60);
  }
  return buf;
}

std::string seconds_text(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  return buf;
}

// The line of a point's log that says why it failed: the first error line after the command.
std::string failure_reason(const fs::path& log) {
  std::ifstream is(log);
  std::string line, last;
  bool first = true;
  while (std::getline(is, line)) {
    if (first) {  // the command line the log starts with
      first = false;
      if (starts_with(line, "$ ")) continue;
    }
    if (starts_with(line, "error") || starts_with(line, "internal error")) return line;
    if (!line.empty()) last = line;
  }
  return last;
}

std::string status_text(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by ") + strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

// ---------------------------------------------------------------------------------------------
// Running points

std::vector<std::string> point_args(const Sweep& s, const Point& p, const std::string& self,
                                    const fs::path& out) {
  std::vector<std::string> args = {self,      "run",        "--config", s.config_path,
                                   "--scene", s.scene_path, "--out",    out.string()};
  const auto add = [&args](const Setting& st) {
    if (starts_with(st.key, kSceneScope)) {
      args.push_back("--scene-set");
      args.push_back(st.key.substr(std::strlen(kSceneScope)) + "=" + st.value);
    } else {
      args.push_back("--set");
      args.push_back(st.key + "=" + st.value);
    }
  };
  // Fixed keys first: a point's own value of the same key comes later and wins.
  for (const Setting& st : s.fixed) add(st);
  for (const Setting& st : p.settings) add(st);
  return args;
}

struct Child {
  pid_t pid = -1;
  std::size_t slot = 0;  // index into the shard's point list
  Clock::time_point start;
};

// Starts `args` with stdout and stderr appended to `log_fd`. The child gets SIGTERM when the
// sweep dies, even by SIGKILL, so no orphan keeps writing into a point directory.
pid_t spawn(const std::vector<std::string>& args, int log_fd, int null_fd,
            const sigset_t& child_mask) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // Child: async-signal-safe calls only until exec.
  if (dup2(null_fd, STDIN_FILENO) < 0 || dup2(log_fd, STDOUT_FILENO) < 0 ||
      dup2(log_fd, STDERR_FILENO) < 0)
    _exit(127);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(127);
  sigprocmask(SIG_SETMASK, &child_mask, nullptr);
  execv(argv[0], argv.data());
  const char msg[] = "error: cannot execute the raycross binary\n";
  ssize_t ignored = write(STDERR_FILENO, msg, sizeof msg - 1);
  (void)ignored;
  _exit(127);
}

void noop_handler(int) {}

// Blocks SIGCHLD/SIGINT/SIGTERM for sigtimedwait while alive; restores everything after.
class SignalGuard {
 public:
  SignalGuard() {
    sigemptyset(&m_set);
    sigaddset(&m_set, SIGCHLD);
    sigaddset(&m_set, SIGINT);
    sigaddset(&m_set, SIGTERM);
    sigprocmask(SIG_BLOCK, &m_set, &m_old_mask);
    struct sigaction sa {};
    sa.sa_handler = noop_handler;
    sigemptyset(&sa.sa_mask);
    // A handler (not SIG_DFL) so that a blocked SIGCHLD is always queued for sigtimedwait.
    sigaction(SIGCHLD, &sa, &m_old[0]);
    sigaction(SIGINT, &sa, &m_old[1]);
    sigaction(SIGTERM, &sa, &m_old[2]);
  }
  ~SignalGuard() {
    sigaction(SIGCHLD, &m_old[0], nullptr);
    sigaction(SIGINT, &m_old[1], nullptr);
    sigaction(SIGTERM, &m_old[2], nullptr);
    sigprocmask(SIG_SETMASK, &m_old_mask, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

  // The signal that arrived within `seconds`, or 0.
  int wait(double seconds) const {
    timespec ts;
    ts.tv_sec = static_cast<time_t>(seconds);
    ts.tv_nsec = static_cast<long>((seconds - static_cast<double>(ts.tv_sec)) * 1e9);
    siginfo_t info;
    const int s = sigtimedwait(&m_set, &info, &ts);
    return s < 0 ? 0 : s;
  }
  const sigset_t& old_mask() const { return m_old_mask; }

 private:
  sigset_t m_set, m_old_mask;
  struct sigaction m_old[3];
};

struct Progress {
  std::ostream& err;
  bool bar;
  std::size_t total = 0, done = 0, failed = 0, to_run = 0, completed = 0;
  Clock::time_point start = Clock::now();
  std::size_t running = 0;

  double eta() const {
    if (completed == 0) return -1;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    return elapsed / static_cast<double>(completed) * static_cast<double>(to_run - completed);
  }
  std::string eta_text() const {
    const double e = eta();
    return e < 0 ? "?" : duration_text(e);
  }
  void draw() const {
    if (!bar) return;
    constexpr int kWidth = 30;
    const int filled = total ? static_cast<int>(kWidth * done / total) : kWidth;
    err << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
        << std::string(static_cast<std::size_t>(kWidth - filled), '.') << "] " << done << "/"
        << total << "  failed " << failed << "  running " << running << "  ETA " << eta_text()
        << "\033[K" << std::flush;
  }
  // A line that stays (a failure, or every point without a terminal).
  void line(const std::string& text) const {
    if (bar) err << "\r\033[K";
    err << text << "\n";
    draw();
    err << std::flush;
  }
  // The final state stays on screen above the summary.
  void end() const {
    if (!bar) return;
    draw();
    err << "\n" << std::flush;
  }
};

fs::path point_dir(const fs::path& out, const Point& p) { return out / "points" / p.id; }

// One sweep or merge per directory at a time; the kernel drops the lock when the process
// ends, however it ends.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec)
      throw InputError(dir.string(), 0, "cannot create the output directory: " + ec.message());
    const fs::path path = dir / ".sweep.lock";
    m_fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (m_fd < 0)
      throw InputError(path.string(), 0, std::string("cannot open: ") + std::strerror(errno));
    if (flock(m_fd, LOCK_EX | LOCK_NB) != 0) {
      close(m_fd);
      throw InputError(dir.string(), 0, "another raycross sweep is running in this directory");
    }
  }
  ~DirectoryLock() { close(m_fd); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int m_fd = -1;
};

std::string resolve_self(const std::string& self) {
  std::error_code ec;
  const fs::path target = fs::read_symlink(self, ec);
  return ec ? fs::absolute(self).string() : target.string();
}

// Refuses a directory that holds another sweep (or another slice of this one).
void check_existing_manifest(const fs::path& out, const Sweep& s, int index, int count) {
  const std::optional<json> m = read_manifest(out);
  if (!m) return;
  const std::string where = (out / "sweep.json").string();
  if ((*m)["definition_hash"] != s.definition_hash)
    throw InputError(where, 0,
                     "this directory holds a different sweep (of " +
                         m->value("sweep_file", std::string("?")) +
                         "); use another --out directory");
  if ((*m)["shard"]["index"] != index || (*m)["shard"]["count"] != count)
    throw InputError(where, 0,
                     "this directory holds shard " + shard_text(*m) + " of the sweep, not " +
                         std::to_string(index) + "/" + std::to_string(count));
}

int run_sweep(const SweepOptions& o, const Sweep& s, std::ostream& out, std::ostream& err) {
  const fs::path dir = fs::absolute(o.out_dir);
  check_existing_manifest(dir, s, o.shard_index, o.shard_count);
  const DirectoryLock lock(dir);
  check_existing_manifest(dir, s, o.shard_index, o.shard_count);  // as it is under the lock
  std::error_code ec;
  fs::create_directories(dir / "points", ec);
  if (ec) throw InputError(o.out_dir, 0, "cannot create the output directory: " + ec.message());
  write_atomically(dir / "sweep.json",
                   json_text(manifest_json(s, o.shard_index, o.shard_count), 2) + "\n");

  const std::string self = resolve_self(o.self_binary);
  const int jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  // This shard's points, in point order.
  std::vector<const Point*> mine;
  for (std::size_t i = 0; i < s.points.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(o.shard_count)) == o.shard_index)
      mine.push_back(&s.points[i]);

  std::vector<std::optional<std::string>> rows(mine.size());
  std::vector<std::size_t> queue;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    rows[k] = finished_row(s, *mine[k], point_dir(dir, *mine[k]));
    if (!rows[k]) queue.push_back(k);
  }
  const fs::path csv = dir / "sweep.csv";
  write_csv(csv, s, rows);

  Progress progress{err, o.progress_bar};
  progress.total = mine.size();
  progress.done = mine.size() - queue.size();
  progress.to_run = queue.size();
  const std::size_t skipped = progress.done;
  if (skipped > 0 && !queue.empty())
    progress.line("raycross sweep: " + std::to_string(skipped) + " of " +
                  std::to_string(mine.size()) + " points already done, running " +
                  std::to_string(queue.size()));

  const int null_fd = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (null_fd < 0) throw std::runtime_error("cannot open /dev/null");
  std::vector<Child> running;
  std::vector<std::pair<const Point*, std::string>> failures;
  std::size_t next = 0;
  int stop_signal = 0;
  Clock::time_point stop_time;
  {
    const SignalGuard signals;
    const auto launch = [&](std::size_t slot) {
      const Point& p = *mine[slot];
      const fs::path pdir = point_dir(dir, p);
      std::error_code e;
      fs::remove_all(pdir, e);  // leftovers of a failed or killed attempt
      fs::create_directories(pdir, e);
      const std::vector<std::string> args = point_args(s, p, self, pdir);
      const fs::path log = pdir / "log.txt";
      const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      pid_t pid = -1;
      if (log_fd >= 0) {
        std::string header = "$";
        for (const std::string& a : args) header += " " + shell_quote(a);
        header += "\n";
        ssize_t ignored = write(log_fd, header.data(), header.size());
        (void)ignored;
        pid = spawn(args, log_fd, null_fd, signals.old_mask());
        close(log_fd);
      }
      if (pid < 0) {
        ++progress.completed;
        ++progress.done;
        ++progress.failed;
        const std::string why = std::string("cannot start: ") + std::strerror(errno);
        failures.emplace_back(&p, why);
        progress.line("[" + std::to_string(progress.done) + "/" + std::to_string(progress.total) +
                      "] " + p.label + ": FAILED (" + why + ")");
        return;
      }
      running.push_back({pid, slot, Clock::now()});
    };

    while (true) {
      while (stop_signal == 0 && static_cast<int>(running.size()) < jobs && next < queue.size())
        launch(queue[next++]);
      progress.running = running.size();
      if (running.empty()) break;
      progress.draw();

      const int sig = signals.wait(0.5);
      if (sig == SIGINT || sig == SIGTERM) {
        // A second signal, or children slow to stop, escalate to SIGKILL.
        const int kill_with = stop_signal == 0 ? SIGTERM : SIGKILL;
        if (stop_signal == 0) {
          stop_signal = sig;
          stop_time = Clock::now();
          progress.line(std::string("raycross sweep: ") + strsignal(sig) +
                        ", stopping the running points");
        }
        for (const Child& c : running) kill(c.pid, kill_with);
      } else if (stop_signal != 0 && Clock::now() - stop_time > std::chrono::seconds(5)) {
        for (const Child& c : running) kill(c.pid, SIGKILL);
      }

      bool changed = false;
      for (auto it = running.begin(); it != running.end();) {
        int status = 0;
        const pid_t r = waitpid(it->pid, &status, WNOHANG);
        if (r == 0 || (r < 0 && errno == EINTR)) {
          ++it;
          continue;
        }
        const Child c = *it;
        it = running.erase(it);
        progress.running = running.size();
        changed = true;
        const Point& p = *mine[c.slot];
        const fs::path pdir = point_dir(dir, p);
        const double took = std::chrono::duration<double>(Clock::now() - c.start).count();
        const bool ok = r > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
        // Finished means stats.json, whatever the status: the same rule as resuming, so a
        // point stopped right after it published is kept.
        rows[c.slot] = finished_row(s, p, pdir);
        if (!rows[c.slot] && stop_signal != 0) continue;  // stopped by us: neither done nor failed
        ++progress.completed;
        ++progress.done;
        const std::string head = "[" + std::to_string(progress.done) + "/" +
                                 std::to_string(progress.total) + "] " + p.label + ": ";
        if (rows[c.slot]) {
          if (!progress.bar)
            progress.line(head + "done in " + seconds_text(took) + " (ETA " + progress.eta_text() +
                          ")");
        } else {
          ++progress.failed;
          std::string why = ok ? "finished without stats.json" : status_text(status);
          const std::string reason = failure_reason(pdir / "log.txt");
          if (!reason.empty()) why += ": " + reason;
          failures.emplace_back(&p, why);
          progress.line(head + "FAILED (" + why + "), log " + (pdir / "log.txt").string());
        }
      }
      if (changed) write_csv(csv, s, rows);
    }
  }
  close(null_fd);
  progress.end();
  write_csv(csv, s, rows);

  std::size_t finished = 0;
  for (const auto& row : rows) finished += row ? 1 : 0;
  const double wall = std::chrono::duration<double>(Clock::now() - progress.start).count();
  out << "raycross sweep: " << s.file_abs << ", " << s.points.size() << " points";
  if (o.shard_count > 1)
    out << " (shard " << o.shard_index << "/" << o.shard_count << ": " << mine.size() << ")";
  out << "\n  run " << progress.completed << ", skipped " << skipped << " (already done), failed "
      << failures.size();
  if (stop_signal != 0)
    out << ", not finished " << (queue.size() - progress.completed) << " ("
        << strsignal(stop_signal) << ")";
  out << "\n";
  for (const auto& [p, why] : failures)
    out << "  failed: " << p->label << ": " << why << " (log "
        << (point_dir(dir, *p) / "log.txt").string() << ")\n";
  out << "  wall " << (wall < 60 ? seconds_text(wall) : duration_text(wall)) << "\n";
  out << "  wrote " << csv.string() << " (" << finished << " of " << mine.size() << " points)\n";
  if (stop_signal != 0) return 128 + stop_signal;
  return failures.empty() ? 0 : 3;
}

// ---------------------------------------------------------------------------------------------
// Merging shard directories

int merge_sweep(const SweepOptions& o, const std::optional<Sweep>& from_file, std::ostream& out,
                std::ostream& err) {
  const fs::path dir = fs::absolute(o.out_dir);
  std::optional<Sweep> sweep = from_file;
  std::optional<json> reference;  // the manifest the others must agree with
  std::vector<fs::path> sources;
  for (const std::string& d : o.merge_dirs) {
    const fs::path src = fs::absolute(d);
    std::error_code ec;
    if (fs::exists(dir, ec) && fs::equivalent(src, dir, ec))
      throw InputError(d, 0, "the merge output must be a directory other than the shards");
    const std::optional<json> m = read_manifest(src);
    if (!m) throw InputError(d, 0, "not a sweep directory (no sweep.json)");
    if (!sweep) {
      try {
        sweep = sweep_from_manifest(*m);
      } catch (const json::exception& e) {
        throw InputError((src / "sweep.json").string(), 0, std::string("unreadable: ") + e.what());
      }
    }
    if ((*m)["definition_hash"] != sweep->definition_hash)
      throw InputError((src / "sweep.json").string(), 0,
                       from_file ? "holds a different sweep than " + from_file->file_abs
                                 : "holds a different sweep than " + o.merge_dirs.front());
    if (!reference) reference = m;
    sources.push_back(src);
  }
  const Sweep& s = *sweep;
  check_existing_manifest(dir, s, 0, 1);
  const DirectoryLock lock(dir);
  check_existing_manifest(dir, s, 0, 1);
  std::error_code ec;
  fs::create_directories(dir / "points", ec);
  if (ec) throw InputError(o.out_dir, 0, "cannot create the output directory: " + ec.message());
  write_atomically(dir / "sweep.json", json_text(manifest_json(s, 0, 1), 2) + "\n");

  std::vector<std::optional<std::string>> rows(s.points.size());
  std::size_t copied = 0, present = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Point& p = s.points[i];
    const fs::path target = point_dir(dir, p);
    rows[i] = finished_row(s, p, target);
    if (rows[i]) {
      ++present;
      continue;
    }
    for (const fs::path& src : sources) {
      const fs::path from = point_dir(src, p);
      if (!finished_row(s, p, from)) continue;
      // Copy beside the target, then rename: the point appears whole or not at all.
      const fs::path tmp = dir / "points" / ("." + p.id + ".merging");
      fs::remove_all(tmp);
      fs::copy(from, tmp, fs::copy_options::recursive);
      fs::remove_all(target);
      fs::rename(tmp, target);
      rows[i] = finished_row(s, p, target);
      ++copied;
      break;
    }
  }
  const fs::path csv = dir / "sweep.csv";
  write_csv(csv, s, rows);

  std::size_t finished = 0;
  for (const auto& row : rows) finished += row ? 1 : 0;
  out << "raycross sweep --merge: " << sources.size() << " directories, " << s.points.size()
      << " points\n  copied " << copied << ", already present " << present << ", missing "
      << (s.points.size() - finished) << "\n  wrote " << csv.string() << " (" << finished << " of "
      << s.points.size() << " points)\n";
  if (finished == s.points.size()) return 0;
  err << "error: " << (s.points.size() - finished)
      << " points are not finished in any merged directory (a failed point or a missing shard);"
         " run the sweep with --out "
      << o.out_dir << " to finish them\n";
  return 3;
}

// ---------------------------------------------------------------------------------------------
// Slurm

int emit_slurm(const SweepOptions& o, const Sweep& s, std::ostream& out) {
  if (o.shard_count > 1 && o.shard_index != 0)
    throw InputError("--shard", 0, "with --emit-slurm give --shard 0/N (N: the array size)");
  const int n = o.shard_count > 1 ? o.shard_count : o.slices;
  if (n < 1) throw InputError("--slices", 0, "must be at least 1");
  const std::string self = resolve_self(o.self_binary);
  const fs::path dir = fs::absolute(o.out_dir).lexically_normal();
  std::error_code ec;
  // Slurm does not create the directory of --output itself.
  fs::create_directories(dir, ec);
  if (ec) throw InputError(o.out_dir, 0, "cannot create the output directory: " + ec.message());

  const std::string cmd = shell_quote(self) + " sweep " + shell_quote(s.file_abs);
  std::string merge = cmd + " --out " + shell_quote(dir.string()) + " --merge";
  for (int i = 0; i < n; ++i)
    merge += " " + shell_quote((dir / ("shard_" + std::to_string(i))).string());
  std::string stem = fs::path(s.file_abs).stem().string();
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';

  std::ostringstream sh;
  sh << "#!/bin/bash\n"
     << "# raycross sweep " << s.file_abs << " as a Slurm job array: " << s.points.size()
     << " points in " << n << " shards, one per array task.\n"
     << "# Submit:  sbatch " << shell_quote(fs::absolute(o.emit_slurm).string()) << "\n"
     << "# When every task has finished, merge the shards into " << (dir / "sweep.csv").string()
     << ":\n"
     << "#   " << merge << "\n"
     << "#SBATCH --job-name=raycross-" << stem << "\n"
     << "#SBATCH --array=0-" << (n - 1) << "\n"
     << "#SBATCH --output=" << (dir / "slurm-%A_%a.out").string() << "\n";
  if (o.jobs > 0) sh << "#SBATCH --cpus-per-task=" << o.jobs << "\n";
  sh << "set -euo pipefail\n"
     << "exec " << cmd << " --out " << shell_quote(dir.string())
     << "/shard_${SLURM_ARRAY_TASK_ID} --shard ${SLURM_ARRAY_TASK_ID}/" << n
     << " --jobs ${SLURM_CPUS_PER_TASK:-1}\n";
  write_atomically(o.emit_slurm, sh.str());
  fs::permissions(o.emit_slurm,
                  fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add, ec);
  out << "raycross sweep: wrote " << o.emit_slurm << " (" << n << " array tasks, "
      << s.points.size() << " points)\n  submit: sbatch " << o.emit_slurm
      << "\n  then merge: " << merge << "\n";
  if (static_cast<std::size_t>(n) > s.points.size())
    out << "  note: " << n << " shards for " << s.points.size()
        << " points: the last shards have nothing to run\n";
  return 0;
}

}  // namespace

void check_sweep_text(const std::string& text, const std::string& file) {
  load_sweep_text(text, file);
}

int sweep_command(const SweepOptions& o, std::ostream& out, std::ostream& err) {
  try {
    std::optional<Sweep> sweep;
    if (!o.sweep_file.empty()) sweep = load_sweep(o.sweep_file);
    if (!o.emit_slurm.empty()) {
      if (!sweep) throw InputError("--emit-slurm", 0, "needs the sweep file");
      return emit_slurm(o, *sweep, out);
    }
    if (!o.merge_dirs.empty()) return merge_sweep(o, sweep, out, err);
    if (!sweep) throw InputError("sweep", 0, "give a sweep file, or --merge DIR...");
    return run_sweep(o, *sweep, out, err);
  } catch (const InputError& e) {
    err << e.message() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "internal error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace raycross
