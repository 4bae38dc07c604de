// The `raycross sweep` tests' tools: sweep files around the shipped config, sweep.csv read back,
// point ids, and a sweep started in the background to be killed or interrupted. System tests only.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli_util.h"

namespace raycross::tb {

using Row = std::vector<std::string>;

using Row = std::vector<std::string>;

inline const std::vector<std::string> kStatColumns = {"cycles",
                                                      "cycles_per_ray",
                                                      "rays",
                                                      "objects",
                                                      "kpr",
                                                      "bottleneck",
                                                      "bottleneck_utilisation",
                                                      "wall_seconds",
                                                      "config_hash",
                                                      "version",
                                                      "seed",
                                                      "lanes_built",
                                                      "area_um2",
                                                      "energy_per_ray_pj",
                                                      "full_area_um2",
                                                      "full_energy_per_ray_pj",
                                                      "error_rays",
                                                      "hit_disagree_rate",
                                                      "object_disagree_rate",
                                                      "face_disagree_rate",
                                                      "t_rel_max",
                                                      "t_rel_rms",
                                                      "datapath_hit_disagree_rate",
                                                      "datapath_t_rel_max",
                                                      "time_per_ray_ns",
                                                      "rays_per_second",
                                                      "power_w",
                                                      "bottleneck_limiting",
                                                      "lane_imbalance",
                                                      "cycles_x_area",
                                                      "energy_x_delay",
                                                      "rays_per_joule"};

inline std::string fnv1a64_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The test CSVs hold no quoted fields.
inline std::vector<Row> parse_csv(const std::string& text) {
  std::vector<Row> rows;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    Row row;
    std::string field;
    std::istringstream fields(line);
    while (std::getline(fields, field, ',')) row.push_back(field);
    if (!line.empty() && line.back() == ',') row.push_back("");
    rows.push_back(row);
  }
  return rows;
}

inline std::vector<Row> read_csv(const fs::path& path) { return parse_csv(tb::slurp(path)); }

inline std::size_t column(const Row& header, const std::string& name, std::size_t from = 0) {
  for (std::size_t i = from; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// The header: point, the swept keys, the statistics.
inline Row expected_header(const std::vector<std::string>& swept) {
  Row h = {"point"};
  h.insert(h.end(), swept.begin(), swept.end());
  h.insert(h.end(), kStatColumns.begin(), kStatColumns.end());
  return h;
}

inline nlohmann::json point_stats(const fs::path& out, const std::string& id) {
  return nlohmann::json::parse(tb::slurp(out / "points" / id / "stats.json"));
}

inline std::string stat_text(const nlohmann::json& v) {
  if (v.is_null()) return "";
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// A sweep file over configs/default.yaml and `scene` (absolute), with `body` after it.
inline fs::path write_sweep(const TempDir& tmp, const std::string& body,
                            const std::string& scene = source_path("scenes/cube.yaml"),
                            const std::string& name = "sweep.yaml") {
  const fs::path path = tmp / name;
  tb::write_file(
      path, "config: " + source_path("configs/default.yaml") + "\nscene: " + scene + "\n" + body);
  return path;
}

inline std::vector<std::string> sweep_args(const fs::path& sweep, const fs::path& out,
                                           std::vector<std::string> more = {}) {
  std::vector<std::string> a = {"sweep", sweep.string(), "--out", out.string()};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

inline std::set<std::string> finished_points(const fs::path& out) {
  std::set<std::string> ids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "points", ec))
    if (fs::exists(e.path() / "stats.json")) ids.insert(e.path().filename().string());
  return ids;
}

// Starts raycross in the background with stdout/stderr into files under `tmp`.
inline pid_t start_raycross(const std::vector<std::string>& args, const TempDir& tmp,
                            const std::string& tag) {
  std::vector<std::string> full = {RAYCROSS_BINARY};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : full) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = (tmp / (tag + ".out")).string(), err = (tmp / (tag + ".err")).string();
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int n = open("/dev/null", O_RDONLY);
    if (o < 0 || e < 0 || n < 0 || dup2(n, 0) < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Waits until `out` has `count` finished points; false if the process ended first or a minute
// passed.
inline bool wait_for_points(const fs::path& out, std::size_t count, pid_t pid) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (finished_points(out).size() < count) {
    int raw = 0;
    if (waitpid(pid, &raw, WNOHANG) == pid) return false;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &raw, 0);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

inline int wait_status(pid_t pid) {
  int raw = 0;
  if (waitpid(pid, &raw, 0) != pid) return -1;
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
}

// Every row of sweep.csv but without the wall_seconds column.
inline std::vector<Row> without_wall(std::vector<Row> rows) {
  if (rows.empty()) return rows;
  const std::size_t wall = column(rows[0], "wall_seconds");
  for (Row& r : rows)
    if (r.size() > wall) r.erase(r.begin() + static_cast<long>(wall));
  return rows;
}

}  // namespace raycross::tb
