#include <cstdio>
#include <iomanip>
#include <sstream>

#include "architecture/block_names.h"
#include "cli/run_stats.h"

namespace raycross {

using nlohmann::json;

void print_summary(std::ostream& out, const json& s, const RunOptions& o,
                   const std::filesystem::path& dir, const std::string& vcd) {
  const auto pct = [](double x) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(1) << 100.0 * x << "%";
    return os.str();
  };
  out << "raycross run: " << o.scene_path << " on " << o.config_path << "\n";
  out << "  rays " << s["rays"] << ", objects " << s["objects"] << ", kpr " << s["kpr"]
      << ", groups " << s["groups"] << "\n";
  out << "  cycles " << s["cycles"] << " (" << std::fixed << std::setprecision(1)
      << s["cycles_per_ray"].get<double>() << " per ray)\n";
  {
    char line[160];
    std::snprintf(line, sizeof line, "  at %g ns a cycle: %.1f ns per ray, %.4g rays/s, %.3g W\n",
                  s["config"]["clock_period_ns"].get<double>(), s["time_per_ray_ns"].get<double>(),
                  s["rays_per_second"].get<double>(), s["power_w"].get<double>());
    out << line;
  }
  out << "  rays hit " << s["rays_hit"] << ", objects crossed " << s["objects_crossed"]
      << ", origin inside " << s["inside"] << "\n";
  const json& b = s["blocks"];
  // An elided block is named as such rather than shown idle.
  const auto busy = [&](const char* key) {
    return b.contains(key) ? pct(b[key]["utilisation"].get<double>()) : std::string("not built");
  };
  out << "  busy: distributor " << busy(block_names::kDistributor) << ", lane MTR2 "
      << busy(block_names::kLaneMtr2) << ", TO " << busy(block_names::kLaneTo) << ", CR "
      << busy(block_names::kLaneCr) << ", comparator " << busy(block_names::kComparator)
      << ", ROM ports " << busy(block_names::kRom) << "\n";
  // Cycles a block holds an object but waits for ROM grants are not busy (block_stats.h):
  // shown apart, for the blocks that wait at all.
  std::string waiting;
  const std::pair<const char*, const char*> waiters[] = {{"distributor", block_names::kDistributor},
                                                         {"lane MTR2", block_names::kLaneMtr2},
                                                         {"TO", block_names::kLaneTo},
                                                         {"CR", block_names::kLaneCr},
                                                         {"comparator", block_names::kComparator}};
  for (const auto& [name, key] : waiters) {
    if (!b.contains(key) || !b[key].contains("wait_rom") || b[key]["wait_rom"] == 0) continue;
    // The lane blocks are summed over the lanes built.
    const double total =
        s["cycles"].get<double>() *
        (std::string(key).find('*') != std::string::npos ? s["lanes_built"].get<double>() : 1.0);
    const double share = b[key]["wait_rom"].get<double>() / total;
    waiting += std::string(waiting.empty() ? "" : ", ") + name + " " +
               (share < 0.0005 ? std::string("<0.1%") : pct(share));  // not shown as none
  }
  if (!waiting.empty()) out << "  waiting for ROM grants: " << waiting << "\n";
  const json& res = s["resources"];
  out << "  built: " << res["built"]["lanes"] << " lanes, " << s["elided"].size()
      << " elisions; area " << std::setprecision(3) << res["built"]["area_um2"].get<double>() / 1e6
      << " mm^2 (full " << res["full"]["area_um2"].get<double>() / 1e6 << "), energy "
      << std::setprecision(1) << res["built"]["energy_per_ray_pj"].get<double>() / 1e3
      << " nJ per ray (full " << res["full"]["energy_per_ray_pj"].get<double>() / 1e3 << ")\n";
  {
    const json& area = res["built"]["area_by_block_um2"];
    const std::pair<const char*, const char*> parts[] = {{"ROM", "rom"},
                                                         {"MTR2", "mtr2"},
                                                         {"TO", "to"},
                                                         {"CR", "cr"},
                                                         {"distributor", "distributor"},
                                                         {"comparator", "comparator"},
                                                         {"FIFOs", "fifos"},
                                                         {"registers", "registers"}};
    out << "  area by block (mm^2):" << std::setprecision(3);
    const char* sep = " ";
    for (const auto& [name, key] : parts) {
      out << sep << name << " " << area[key].get<double>() / 1e6;
      sep = ", ";
    }
    out << "\n";
  }
  const json& er = s["error"];
  if (er.contains("total")) {
    const json& t = er["total"];
    out << "  error vs exact (" << er["rays_sampled"] << " of " << er["of_rays"] << " rays, "
        << (er["sampled"].get<bool>() ? "a sample, " : "")
        << er["datapath_format"].get<std::string>() << "): hits disagree "
        << t["hit_disagree"]["count"] << " (95% bound "
        << pct(t["hit_disagree"]["upper95"].get<double>()) << "), objects "
        << t["object_disagree"]["count"] << ", faces " << t["face_disagree"]["count"]
        << ", t_rel_max " << std::scientific << std::setprecision(2)
        << (t["t_rel_max"].is_number() ? t["t_rel_max"].get<double>() : 0.0) << std::fixed << "\n";
  }
  const json& bn = s["bottleneck"];
  std::string names, shares;
  for (const json& r : bn["limiting"]) {
    const std::string name = r.get<std::string>();
    for (const json& bound : bn["bounds"])
      if (bound["resource"] == name) {
        names += (names.empty() ? "" : ", ") + name;
        shares += (shares.empty() ? "" : ", ") + pct(bound["utilisation"].get<double>());
      }
  }
  const json& li = s["lane_imbalance"];
  out << "  bottleneck: " << names
      << (bn["limiting"].size() > 1 ? " (tied within 1%: bounds " : " (its bound is ") << shares
      << " of the cycles); lane " << li["busiest_lane"] << ", the busiest, works "
      << std::setprecision(2) << li["ratio"].get<double>() << "x the mean lane\n";
  out << "  scoreboard: " << s["scoreboard"]["checked"] << " rays checked, "
      << s["scoreboard"]["mismatches"] << " mismatches against the reference model\n";
  out << "  wall " << std::setprecision(3) << s["wall_seconds"].get<double>() << " s (simulation "
      << s["simulation_seconds"].get<double>() << ", reference "
      << s["reference_seconds"].get<double>() << ", error check "
      << s["error_seconds"].get<double>() << ")\n";
  out << "  wrote " << (dir / "results.csv").string() << ", " << (dir / "stats.json").string();
  if (!vcd.empty()) out << ", " << vcd;
  out << "\n";
}

}  // namespace raycross
