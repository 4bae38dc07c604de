#include "cli/sweep_table.h"

#include <nlohmann/json.hpp>

#include "util/atomic_file.h"
#include "util/json_text.h"

namespace raycross::sweep_detail {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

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
    "time_per_ray_ns,rays_per_second,power_w,bottleneck_limiting,lane_imbalance,cycles_x_area,"
    "energy_x_delay,rays_per_joule";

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
  // The derived figures (stats_catalogue.h); the hit-flip rate is hit_disagree_rate above.
  row += "," + json_field(stats, "cycles_x_area") + "," + json_field(stats, "energy_x_delay") +
         "," + json_field(stats, "rays_per_joule");
  return row + "\n";
}

}  // namespace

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

}  // namespace raycross::sweep_detail
