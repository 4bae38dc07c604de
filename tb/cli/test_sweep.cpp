// `raycross sweep`: grid order, sweep.csv, explicit points, scene keys, resume, kill safety,
// shards and merge, the Slurm script, invalid sweep files and failing points.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "common/cli_util.h"
#include "input/config.h"
#include "input/scene.h"
#include "util/input_error.h"

namespace raycross {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using tb::Outcome;
using tb::run_raycross;
using tb::source_path;
using tb::TempDir;

using Row = std::vector<std::string>;

const std::vector<std::string> kStatColumns = {"cycles",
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

std::string fnv1a64_hex(const std::string& text) {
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
std::vector<Row> parse_csv(const std::string& text) {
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

std::vector<Row> read_csv(const fs::path& path) { return parse_csv(tb::slurp(path)); }

std::size_t column(const Row& header, const std::string& name, std::size_t from = 0) {
  for (std::size_t i = from; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// The header: point, the swept keys, the statistics.
Row expected_header(const std::vector<std::string>& swept) {
  Row h = {"point"};
  h.insert(h.end(), swept.begin(), swept.end());
  h.insert(h.end(), kStatColumns.begin(), kStatColumns.end());
  return h;
}

json point_stats(const fs::path& out, const std::string& id) {
  return json::parse(tb::slurp(out / "points" / id / "stats.json"));
}

std::string stat_text(const json& v) {
  if (v.is_null()) return "";
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// A sweep file over configs/default.yaml and `scene` (absolute), with `body` after it.
fs::path write_sweep(const TempDir& tmp, const std::string& body,
                     const std::string& scene = source_path("scenes/cube.yaml"),
                     const std::string& name = "sweep.yaml") {
  const fs::path path = tmp / name;
  tb::write_file(
      path, "config: " + source_path("configs/default.yaml") + "\nscene: " + scene + "\n" + body);
  return path;
}

std::vector<std::string> sweep_args(const fs::path& sweep, const fs::path& out,
                                    std::vector<std::string> more = {}) {
  std::vector<std::string> a = {"sweep", sweep.string(), "--out", out.string()};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

std::set<std::string> finished_points(const fs::path& out) {
  std::set<std::string> ids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "points", ec))
    if (fs::exists(e.path() / "stats.json")) ids.insert(e.path().filename().string());
  return ids;
}

// Starts raycross in the background with stdout/stderr into files under `tmp`.
pid_t start_raycross(const std::vector<std::string>& args, const TempDir& tmp,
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
bool wait_for_points(const fs::path& out, std::size_t count, pid_t pid) {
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

int wait_status(pid_t pid) {
  int raw = 0;
  if (waitpid(pid, &raw, 0) != pid) return -1;
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
}

// Every row of sweep.csv but without the wall_seconds column.
std::vector<Row> without_wall(std::vector<Row> rows) {
  if (rows.empty()) return rows;
  const std::size_t wall = column(rows[0], "wall_seconds");
  for (Row& r : rows)
    if (r.size() > wall) r.erase(r.begin() + static_cast<long>(wall));
  return rows;
}

TEST(Sweep, GridIsACartesianProductAndTheCsvCarriesEachPointsStatistics) {
  TempDir tmp;
  const fs::path sweep = write_sweep(tmp,
                                     "set: {cross.comparator: tree}\n"
                                     "grid:\n"
                                     "  kpr: [1, 2, 4]\n"
                                     "  cr.timing: [sequential, pipelined]\n");
  const fs::path out = tmp / "out";
  const Outcome o = run_raycross(sweep_args(sweep, out, {"--jobs", "2"}), tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  const std::vector<Row> rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0], expected_header({"kpr", "cr.timing"}));
  const Row& h = rows[0];
  // Last key fastest, values in the order written.
  const std::vector<std::pair<std::string, std::string>> order = {
      {"1", "sequential"}, {"1", "pipelined"},  {"2", "sequential"},
      {"2", "pipelined"},  {"4", "sequential"}, {"4", "pipelined"}};
  std::set<std::string> ids;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Row& r = rows[i + 1];
    ASSERT_EQ(r.size(), h.size());
    EXPECT_EQ(r[1], order[i].first);
    EXPECT_EQ(r[2], order[i].second);
    // The id hashes the keys sorted by name, so it does not depend on the grid's key order.
    EXPECT_EQ(r[0], fnv1a64_hex("cr.timing=" + order[i].second + ";kpr=" + order[i].first + ";"));
    ids.insert(r[0]);
    const json s = point_stats(out, r[0]);
    EXPECT_EQ(r[column(h, "cycles")], s["cycles"].dump());
    EXPECT_EQ(r[column(h, "cycles_per_ray")], s["cycles_per_ray"].dump());
    EXPECT_EQ(r[column(h, "rays")], "6");
    EXPECT_EQ(r[column(h, "objects")], "1");
    EXPECT_EQ(r[column(h, "kpr", 3)], order[i].first);
    EXPECT_EQ(r[column(h, "wall_seconds")], s["wall_seconds"].dump());
    EXPECT_EQ(r[column(h, "config_hash")], fnv1a64_hex(s["config"].dump()));
    EXPECT_EQ(r[column(h, "version")], s["raycross_version"].get<std::string>());
    EXPECT_EQ(r[column(h, "bottleneck")],
              s.contains("bottleneck") ? stat_text(s["bottleneck"]["block"]) : "");
    EXPECT_EQ(r[column(h, "seed")], s.contains("scene_seed") ? stat_text(s["scene_seed"]) : "");
    EXPECT_EQ(r[column(h, "time_per_ray_ns")], s["time_per_ray_ns"].dump());
    EXPECT_EQ(r[column(h, "rays_per_second")], s["rays_per_second"].dump());
    EXPECT_EQ(r[column(h, "power_w")], s["power_w"].dump());
    std::string limiting;
    for (const json& l : s["bottleneck"]["limiting"])
      limiting += (limiting.empty() ? "" : "+") + l.get<std::string>();
    EXPECT_EQ(r[column(h, "bottleneck_limiting")], limiting);
    EXPECT_FALSE(limiting.empty());
    EXPECT_EQ(r[column(h, "lane_imbalance")], s["lane_imbalance"]["ratio"].dump());
    EXPECT_EQ(r[column(h, "cycles_x_area")], s["cycles_x_area"].dump());
    EXPECT_EQ(r[column(h, "energy_x_delay")], s["energy_x_delay"].dump());
    EXPECT_EQ(r[column(h, "rays_per_joule")], s["rays_per_joule"].dump());
    EXPECT_EQ(r[column(h, "hit_disagree_rate")], stat_text(s["hit_disagree_rate"]));
    // Both the swept and the fixed keys reached the point.
    EXPECT_EQ(s["config"]["kpr"].dump(), order[i].first);
    EXPECT_EQ(s["config"]["cr"]["timing"], order[i].second);
    EXPECT_EQ(s["config"]["cross"]["comparator"], "tree");
    EXPECT_TRUE(fs::exists(out / "points" / r[0] / "results.csv"));
    const std::string log = tb::slurp(out / "points" / r[0] / "log.txt");
    EXPECT_EQ(log.rfind("$ ", 0), 0u) << log;  // the command that ran the point comes first
    EXPECT_NE(log.find("raycross run:"), std::string::npos) << log;
  }
  EXPECT_EQ(ids.size(), 6u);
  // Without a terminal: one line per point with its time and an estimate of what is left.
  EXPECT_NE(o.err.find("] kpr=2 cr.timing=pipelined: done in "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("[6/6] "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("(ETA "), std::string::npos) << o.err;
  EXPECT_NE(o.out.find("run 6, skipped 0 (already done), failed 0"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find((out / "sweep.csv").string()), std::string::npos) << o.out;
  const json manifest = json::parse(tb::slurp(out / "sweep.json"));
  EXPECT_EQ(manifest["sweep_file"], fs::absolute(sweep).string());
  EXPECT_EQ(manifest["points"].size(), 6u);
}

TEST(Sweep, ExplicitPointsFollowTheGridAndAddTheirKeys) {
  TempDir tmp;
  const fs::path sweep = write_sweep(tmp,
                                     "set: {cr.timing: sequential}\n"
                                     "grid: {kpr: [1, 2]}\n"
                                     "points:\n"
                                     "  - {kpr: 3, cr.timing: pipelined}\n"
                                     "  - {fifo.depth: 4}\n");
  const fs::path out = tmp / "out";
  const Outcome o = run_raycross(sweep_args(sweep, out), tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  const std::vector<Row> rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], expected_header({"kpr", "cr.timing", "fifo.depth"}));
  EXPECT_EQ(Row(rows[1].begin() + 1, rows[1].begin() + 4), (Row{"1", "", ""}));
  EXPECT_EQ(Row(rows[2].begin() + 1, rows[2].begin() + 4), (Row{"2", "", ""}));
  EXPECT_EQ(Row(rows[3].begin() + 1, rows[3].begin() + 4), (Row{"3", "pipelined", ""}));
  EXPECT_EQ(Row(rows[4].begin() + 1, rows[4].begin() + 4), (Row{"", "", "4"}));
  // A point's own value wins over the fixed one; the others keep the config's.
  EXPECT_EQ(point_stats(out, rows[3][0])["config"]["cr"]["timing"], "pipelined");
  EXPECT_EQ(point_stats(out, rows[1][0])["config"]["cr"]["timing"], "sequential");
  const json last = point_stats(out, rows[4][0]);
  EXPECT_EQ(last["config"]["fifo"]["depth"], 4);
  EXPECT_EQ(last["kpr"], 8);
  EXPECT_EQ(rows[4][column(rows[0], "kpr", 4)], "8");
}

TEST(Sweep, SceneKeysArePassedAsSceneOverrides) {
  TempDir tmp;
  tb::write_file(tmp / "gen.yaml",
                 "objects:\n  generate: {count: 2, seed: 1, faces: 8, position: {min: [-3, -3, 5], "
                 "max: [3, 3, 15]}}\nrays:\n  - {origin: [0, 0, 0], direction: [0, 0, 1]}\n");
  // Relative paths are resolved against the sweep file's directory.
  tb::write_file(tmp / "sweep.yaml", "config: " + source_path("configs/default.yaml") +
                                         "\nscene: gen.yaml\n"
                                         "scene_set: {objects.generate.seed: 7}\n"
                                         "grid:\n"
                                         "  scene.objects.generate.count: [1, 3]\n"
                                         "  kpr: [2]\n");
  const fs::path out = tmp / "out";
  const Outcome o = run_raycross(sweep_args(tmp / "sweep.yaml", out), tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  const std::vector<Row> rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], expected_header({"scene.objects.generate.count", "kpr"}));
  const Row& h = rows[0];
  EXPECT_EQ(rows[1][column(h, "objects")], "1");
  EXPECT_EQ(rows[2][column(h, "objects")], "3");
  const std::string log = tb::slurp(out / "points" / rows[2][0] / "log.txt");
  EXPECT_NE(log.find("--scene-set objects.generate.seed=7 --scene-set objects.generate.count=3 "
                     "--set kpr=2"),
            std::string::npos)
      << log;
  const json s = point_stats(out, rows[2][0]);
  EXPECT_EQ(rows[2][column(h, "seed")], s.contains("scene_seed") ? stat_text(s["scene_seed"]) : "");
}

TEST(Sweep, ASecondRunSkipsEveryFinishedPoint) {
  TempDir tmp;
  const fs::path sweep = write_sweep(tmp, "grid: {kpr: [1, 2, 3, 4]}\n");
  const fs::path out = tmp / "out";
  ASSERT_EQ(run_raycross(sweep_args(sweep, out), tmp).status, 0);
  const std::string csv = tb::slurp(out / "sweep.csv");
  std::map<std::string, std::pair<std::string, fs::file_time_type>> before;
  for (const std::string& id : finished_points(out)) {
    const fs::path p = out / "points" / id / "stats.json";
    before[id] = {tb::slurp(p), fs::last_write_time(p)};
  }
  ASSERT_EQ(before.size(), 4u);

  const Outcome again = run_raycross(sweep_args(sweep, out), tmp);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("run 0, skipped 4 (already done), failed 0"), std::string::npos)
      << again.out;
  EXPECT_EQ(tb::slurp(out / "sweep.csv"), csv);
  for (const auto& [id, content] : before) {
    const fs::path p = out / "points" / id / "stats.json";
    EXPECT_EQ(tb::slurp(p), content.first) << id;
    EXPECT_EQ(fs::last_write_time(p), content.second) << id;
  }

  // A point without stats.json is not finished: only it runs again.
  const std::string redo = before.begin()->first;
  fs::remove(out / "points" / redo / "stats.json");
  const Outcome third = run_raycross(sweep_args(sweep, out), tmp);
  ASSERT_EQ(third.status, 0) << third.err;
  EXPECT_NE(third.out.find("run 1, skipped 3"), std::string::npos) << third.out;
  EXPECT_EQ(without_wall(read_csv(out / "sweep.csv")), without_wall(parse_csv(csv)));
}

TEST(Sweep, ADifferentSweepIsRefusedInTheSameDirectory) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  ASSERT_EQ(run_raycross(sweep_args(write_sweep(tmp, "grid: {kpr: [1, 2]}\n"), out), tmp).status,
            0);
  const fs::path other =
      write_sweep(tmp, "grid: {kpr: [1, 3]}\n", source_path("scenes/cube.yaml"), "other.yaml");
  const Outcome o = run_raycross(sweep_args(other, out), tmp);
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err.rfind("error: " + (out / "sweep.json").string() + ": ", 0), 0u) << o.err;
  EXPECT_NE(o.err.find("different sweep"), std::string::npos) << o.err;
  EXPECT_EQ(finished_points(out).size(), 2u);
  // The same sweep as another shard is refused too: the directory holds all of it.
  const Outcome shard = run_raycross(
      sweep_args(write_sweep(tmp, "grid: {kpr: [1, 2]}\n"), out, {"--shard", "1/2"}), tmp);
  EXPECT_EQ(shard.status, 2);
  EXPECT_NE(shard.err.find("shard 0/1"), std::string::npos) << shard.err;
}

TEST(Sweep, AKilledSweepLosesNoFinishedPointAndResumes) {
  TempDir tmp;
  std::string kprs;
  for (int k = 1; k <= 12; ++k) kprs += (k > 1 ? ", " : "") + std::to_string(k);
  const fs::path sweep =
      write_sweep(tmp, "grid: {kpr: [" + kprs + "]}\n", source_path("scenes/mixed50.yaml"));
  const fs::path out = tmp / "out";
  const pid_t pid = start_raycross(sweep_args(sweep, out, {"--jobs", "1"}), tmp, "killed");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for_points(out, 2, pid)) << tb::slurp(tmp / "killed.err");
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_status(pid), 128 + SIGKILL);
  // The running point dies with the sweep: nothing finishes after the kill.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::set<std::string> done = finished_points(out);
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  EXPECT_EQ(finished_points(out), done);
  ASSERT_GE(done.size(), 2u);
  ASSERT_LT(done.size(), 12u) << "the sweep finished before it could be killed";

  // sweep.csv holds whole rows of finished points only.
  const std::vector<Row> rows = read_csv(out / "sweep.csv");
  ASSERT_GE(rows.size(), 1u);
  EXPECT_EQ(rows[0], expected_header({"kpr"}));
  EXPECT_LE(rows.size() - 1, done.size());
  EXPECT_GE(rows.size() - 1, done.size() - 1);  // the kill may fall between a point and its row
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), rows[0].size()) << i;
    ASSERT_TRUE(done.count(rows[i][0])) << rows[i][0];
    EXPECT_EQ(rows[i][column(rows[0], "cycles")], point_stats(out, rows[i][0])["cycles"].dump());
  }
  std::map<std::string, std::string> before;
  for (const std::string& id : done) before[id] = tb::slurp(out / "points" / id / "stats.json");

  const Outcome o = run_raycross(sweep_args(sweep, out, {"--jobs", "2"}), tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  // Each unfinished point ran once; the finished ones not again.
  EXPECT_NE(o.out.find("run " + std::to_string(12 - done.size()) + ", skipped " +
                       std::to_string(done.size()) + " (already done), failed 0"),
            std::string::npos)
      << o.out;
  for (const auto& [id, stats] : before)
    EXPECT_EQ(tb::slurp(out / "points" / id / "stats.json"), stats) << id;
  const std::vector<Row> all = read_csv(out / "sweep.csv");
  ASSERT_EQ(all.size(), 13u);
  for (int k = 1; k <= 12; ++k) EXPECT_EQ(all[static_cast<std::size_t>(k)][1], std::to_string(k));
  EXPECT_EQ(finished_points(out).size(), 12u);
}

TEST(Sweep, SigintStopsTheSweepAndItsPoints) {
  TempDir tmp;
  const fs::path sweep = write_sweep(tmp, "grid: {kpr: [1, 2, 3, 4, 5, 6, 7, 8]}\n",
                                     source_path("scenes/mixed50.yaml"));
  const fs::path out = tmp / "out";
  const pid_t pid = start_raycross(sweep_args(sweep, out, {"--jobs", "2"}), tmp, "stopped");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for_points(out, 1, pid)) << tb::slurp(tmp / "stopped.err");
  // One sweep at a time in a directory.
  const Outcome second = run_raycross(sweep_args(sweep, out), tmp);
  EXPECT_EQ(second.status, 2);
  EXPECT_NE(second.err.find("another raycross sweep is running"), std::string::npos) << second.err;
  kill(pid, SIGINT);
  EXPECT_EQ(wait_status(pid), 128 + SIGINT);
  // The sweep waited for its points to stop: nothing finishes afterwards.
  const std::set<std::string> done = finished_points(out);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(finished_points(out), done);
  ASSERT_LT(done.size(), 8u);
  // sweep.csv was rebuilt on the way out: exactly the finished points.
  const std::vector<Row> rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), done.size() + 1);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_TRUE(done.count(rows[i][0]));
  const std::string summary = tb::slurp(tmp / "stopped.out");
  EXPECT_NE(summary.find("skipped 0 (already done), failed 0, not finished"), std::string::npos)
      << summary;
}

TEST(Sweep, ShardsMergeIntoTheSingleMachineSweep) {
  TempDir tmp;
  const fs::path sweep =
      write_sweep(tmp,
                  "grid:\n  kpr: [1, 2, 3]\n  cr.timing: [sequential, pipelined]\n"
                  "points:\n  - {fifo.depth: 3}\n");
  const fs::path all = tmp / "all";
  ASSERT_EQ(run_raycross(sweep_args(sweep, all), tmp).status, 0);

  std::vector<pid_t> pids;
  for (int i = 0; i < 3; ++i)
    pids.push_back(start_raycross(sweep_args(sweep, tmp / ("shard_" + std::to_string(i)),
                                             {"--shard", std::to_string(i) + "/3", "--jobs", "1"}),
                                  tmp, "shard" + std::to_string(i)));
  for (pid_t pid : pids) EXPECT_EQ(wait_status(pid), 0);
  const std::vector<Row> single = read_csv(all / "sweep.csv");
  ASSERT_EQ(single.size(), 8u);
  for (int i = 0; i < 3; ++i) {
    // A shard holds the points whose index is i mod 3.
    const std::vector<Row> part = read_csv(tmp / ("shard_" + std::to_string(i)) / "sweep.csv");
    std::vector<Row> expected = {single[0]};
    for (std::size_t k = static_cast<std::size_t>(i); k + 1 < single.size(); k += 3)
      expected.push_back(single[k + 1]);
    EXPECT_EQ(without_wall(part), without_wall(expected)) << i;
  }

  const fs::path merged = tmp / "merged";
  const Outcome m =
      run_raycross({"sweep", "--merge", (tmp / "shard_0").string(), (tmp / "shard_1").string(),
                    (tmp / "shard_2").string(), "--out", merged.string()},
                   tmp);
  ASSERT_EQ(m.status, 0) << m.err << m.out;
  EXPECT_EQ(without_wall(read_csv(merged / "sweep.csv")), without_wall(single));
  EXPECT_EQ(finished_points(merged).size(), 7u);
  // The merged directory is a whole sweep: running the sweep there has nothing left to do.
  const Outcome resume = run_raycross(sweep_args(sweep, merged), tmp);
  EXPECT_EQ(resume.status, 0) << resume.err;
  EXPECT_NE(resume.out.find("run 0, skipped 7"), std::string::npos) << resume.out;

  // A missing shard leaves points unfinished: reported, exit 3.
  const Outcome partial =
      run_raycross({"sweep", sweep.string(), "--merge", (tmp / "shard_0").string(),
                    (tmp / "shard_2").string(), "--out", (tmp / "partial").string()},
                   tmp);
  EXPECT_EQ(partial.status, 3);
  EXPECT_NE(partial.err.find("2 points are not finished"), std::string::npos) << partial.err;
  EXPECT_EQ(read_csv(tmp / "partial/sweep.csv").size(), 6u);  // shard 1 held points 1 and 4

  // Shards of another sweep do not merge.
  const fs::path other =
      write_sweep(tmp, "grid: {kpr: [5]}\n", source_path("scenes/cube.yaml"), "other.yaml");
  ASSERT_EQ(run_raycross(sweep_args(other, tmp / "other"), tmp).status, 0);
  const Outcome bad = run_raycross({"sweep", "--merge", (tmp / "shard_0").string(),
                                    (tmp / "other").string(), "--out", (tmp / "bad").string()},
                                   tmp);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("different sweep"), std::string::npos) << bad.err;
}

TEST(Sweep, EmitSlurmWritesAJobArrayScriptAndRunsNothing) {
  TempDir tmp;
  const fs::path sweep = write_sweep(tmp, "grid: {kpr: [1, 2, 3, 4, 5]}\n");
  const fs::path out = tmp / "out", script = tmp / "job.sh";
  const Outcome o = run_raycross(
      sweep_args(sweep, out, {"--shard", "0/3", "--emit-slurm", script.string()}), tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_FALSE(fs::exists(out / "points"));
  const std::string text = tb::slurp(script);
  const std::string self = fs::canonical(RAYCROSS_BINARY).string();
  EXPECT_EQ(text.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(text.find("\n#SBATCH --array=0-2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nexec " + self + " sweep " + fs::absolute(sweep).string() + " --out " +
                      out.string() +
                      "/shard_${SLURM_ARRAY_TASK_ID} --shard "
                      "${SLURM_ARRAY_TASK_ID}/3 --jobs ${SLURM_CPUS_PER_TASK:-1}\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("#   " + self + " sweep " + fs::absolute(sweep).string() + " --out " +
                      out.string() + " --merge " + out.string() + "/shard_0 " + out.string() +
                      "/shard_1 " + out.string() + "/shard_2\n"),
            std::string::npos)
      << text;
  // Every #SBATCH line comes before the first command (sbatch stops reading at it).
  EXPECT_LT(text.rfind("#SBATCH"), text.find("\nset -euo pipefail"));
  EXPECT_TRUE(fs::status(script).permissions() != fs::perms::none &&
              (fs::status(script).permissions() & fs::perms::owner_exec) != fs::perms::none);
  EXPECT_EQ(std::system(("bash -n " + tb::quote(script.string())).c_str()), 0);

  // Without --shard: --slices N, 4 by default.
  ASSERT_EQ(run_raycross(sweep_args(sweep, out, {"--emit-slurm", script.string()}), tmp).status, 0);
  EXPECT_NE(tb::slurp(script).find("#SBATCH --array=0-3\n"), std::string::npos);
  ASSERT_EQ(
      run_raycross(sweep_args(sweep, out, {"--emit-slurm", script.string(), "--slices", "2"}), tmp)
          .status,
      0);
  EXPECT_NE(tb::slurp(script).find("#SBATCH --array=0-1\n"), std::string::npos);
  EXPECT_NE(tb::slurp(script).find("--shard ${SLURM_ARRAY_TASK_ID}/2 "), std::string::npos);
  // The array covers all shards: --shard must name shard 0.
  EXPECT_EQ(
      run_raycross(sweep_args(sweep, out, {"--shard", "1/3", "--emit-slurm", script.string()}), tmp)
          .status,
      2);
}

struct BadSweep {
  const char* name;
  std::string text;  // after the config and scene lines, unless `whole`
  int line;
  const char* reason;
  bool whole = false;
};

TEST(Sweep, InvalidSweepFilesNameFileAndLineAndRunNothing) {
  TempDir tmp;
  const std::string cfg = source_path("configs/default.yaml");
  const std::string scene = source_path("scenes/cube.yaml");
  const std::vector<BadSweep> cases = {
      {"unknown key", "grid: {kpr: [1]}\nbogus: 1\n", 4, "unknown key 'bogus'"},
      {"missing config", "scene: " + scene + "\ngrid: {kpr: [1]}\n", 1, "missing key 'config'",
       true},
      {"missing config file", "config: nope.yaml\nscene: " + scene + "\ngrid: {kpr: [1]}\n", 1,
       "config file nope.yaml not found", true},
      {"empty grid", "grid: {}\n", 3, "grid is empty"},
      {"empty value list", "grid:\n  kpr: []\n", 4, "grid.kpr is empty"},
      {"nothing to run", "set: {kpr: 2}\n", 1, "nothing to run"},
      {"list value", "grid:\n  kpr: [[1, 2]]\n", 4, "grid.kpr[0] must be a single value"},
      {"repeated value", "grid:\n  kpr: [1, 2, 1]\n", 4, "value 1 is listed twice"},
      {"repeated point", "grid: {kpr: [1, 2]}\npoints:\n  - {kpr: 2}\n", 5,
       "points[0] repeats point 1 (kpr=2)"},
      {"swept and fixed", "set: {kpr: 2}\ngrid:\n  kpr: [1, 2]\n", 5, "also fixed"},
      {"key with =", "grid:\n  a=b: [1]\n", 4, "is not a key name"},
      {"value without value", "grid:\n  kpr:\n", 4, "grid.kpr has no value"},
      {"empty point", "points:\n  - {}\n", 4, "points[0] is empty"},
      {"set without value", "set:\n  kpr:\ngrid: {kpr: [1]}\n", 4, "set.kpr has no value"},
      {"points not a list", "points: {kpr: 1}\n", 3, "points must be a list"},
  };
  for (const BadSweep& c : cases) {
    const fs::path file = tmp / "bad.yaml";
    tb::write_file(file, c.whole ? c.text : "config: " + cfg + "\nscene: " + scene + "\n" + c.text);
    const Outcome o = run_raycross(sweep_args(file, tmp / "out"), tmp);
    EXPECT_EQ(o.status, 2) << c.name;
    EXPECT_EQ(o.err.rfind("error: " + file.string() + ":" + std::to_string(c.line) + ": ", 0), 0u)
        << c.name << ": " << o.err;
    EXPECT_NE(o.err.find(c.reason), std::string::npos) << c.name << ": " << o.err;
    EXPECT_FALSE(fs::exists(tmp / "out")) << c.name;
  }
}

TEST(Sweep, BadCommandLinesAreUsageErrors) {
  TempDir tmp;
  const fs::path sweep = write_sweep(tmp, "grid: {kpr: [1]}\n");
  for (const char* shard : {"3/3", "x", "1/0", "-1/2", "1/", "99999999999/3"}) {
    const Outcome o = run_raycross(sweep_args(sweep, tmp / "out", {"--shard", shard}), tmp);
    EXPECT_EQ(o.status, 2) << shard;
    EXPECT_EQ(o.err.rfind("error: ", 0), 0u) << shard << ": " << o.err;
  }
  EXPECT_EQ(run_raycross({"sweep", "--out", (tmp / "out").string()}, tmp).status, 2);
  EXPECT_EQ(run_raycross(sweep_args(sweep, tmp / "out", {"--jobs", "0"}), tmp).status, 2);
  const Outcome missing = run_raycross(sweep_args(tmp / "nope.yaml", tmp / "out"), tmp);
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err.rfind("error: " + (tmp / "nope.yaml").string(), 0), 0u) << missing.err;
  const Outcome no_manifest =
      run_raycross({"sweep", "--merge", tmp.path().string(), "--out", (tmp / "m").string()}, tmp);
  EXPECT_EQ(no_manifest.status, 2);
  EXPECT_NE(no_manifest.err.find("no sweep.json"), std::string::npos) << no_manifest.err;
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(Sweep, AFailingPointIsReportedAndTheOthersFinish) {
  TempDir tmp;
  const fs::path sweep = write_sweep(tmp, "grid: {kpr: [1, 0, 2]}\n");
  const fs::path out = tmp / "out";
  const Outcome o = run_raycross(sweep_args(sweep, out, {"--jobs", "1"}), tmp);
  EXPECT_EQ(o.status, 3) << o.err;
  const std::vector<Row> rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][1], "1");
  EXPECT_EQ(rows[2][1], "2");
  const std::string bad_id = fnv1a64_hex("kpr=0;");
  const std::string log = (out / "points" / bad_id / "log.txt").string();
  EXPECT_NE(o.out.find("failed 1"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find(log), std::string::npos) << o.out;
  // The point's own message comes from its log.
  EXPECT_NE(o.err.find("kpr=0: FAILED (exit 2: error: --set kpr=0: kpr must be between"),
            std::string::npos)
      << o.err;
  EXPECT_NE(tb::slurp(log).find("kpr must be between"), std::string::npos);
  // A failed point is retried by the next run.
  const Outcome again = run_raycross(sweep_args(sweep, out), tmp);
  EXPECT_EQ(again.status, 3);
  EXPECT_NE(again.out.find("run 1, skipped 2 (already done), failed 1"), std::string::npos)
      << again.out;
}

TEST(Sweep, OnATerminalProgressIsOneRedrawnLine) {
  if (!fs::exists("/usr/bin/script")) GTEST_SKIP() << "util-linux script is not installed";
  TempDir tmp;
  const fs::path sweep = write_sweep(tmp, "grid: {kpr: [1, 2, 3]}\n");
  // script(1) gives the command a terminal; the typescript records what it drew.
  std::string cmd = tb::quote(RAYCROSS_BINARY) + " sweep " + tb::quote(sweep.string()) + " --out " +
                    tb::quote((tmp / "out").string()) + " --jobs 1";
  const std::string full = "script -qec " + tb::quote(cmd) + " " +
                           tb::quote((tmp / "typescript").string()) + " >/dev/null </dev/null";
  ASSERT_EQ(std::system(full.c_str()), 0);
  const std::string drawn = tb::slurp(tmp / "typescript");
  EXPECT_NE(drawn.find("\r["), std::string::npos) << drawn;
  EXPECT_NE(drawn.find("] 3/3"), std::string::npos) << drawn;
  EXPECT_NE(drawn.find("ETA"), std::string::npos) << drawn;
  EXPECT_EQ(drawn.find("done in"), std::string::npos) << drawn;  // no per-point lines
  EXPECT_EQ(read_csv(tmp / "out/sweep.csv").size(), 4u);
}

// ---- the shipped sweeps ----------------------------------------------------------------------

// Every point of every shipped sweep loads: its config keys through the config loader, its scene
// keys through the scene loader (a generated scene's object count capped at 100, which keeps the
// check fast and changes nothing the loader validates).
TEST(ShippedSweeps, EveryPointLoads) {
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(source_path("configs/sweeps"))) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    ++files;
    const YAML::Node sweep = YAML::LoadFile(entry.path().string());
    const fs::path dir = entry.path().parent_path();
    const std::string config = (dir / sweep["config"].as<std::string>()).string();
    const std::string scene = (dir / sweep["scene"].as<std::string>()).string();
    using Settings = std::vector<std::pair<std::string, std::string>>;
    Settings fixed;
    for (const char* section : {"set", "scene_set"})
      if (sweep[section])
        for (const auto& kv : sweep[section])
          fixed.emplace_back(
              (std::string(section) == "scene_set" ? "scene." : "") + kv.first.as<std::string>(),
              kv.second.as<std::string>());
    std::vector<Settings> points = {{}};
    if (sweep["grid"])
      for (const auto& kv : sweep["grid"]) {
        std::vector<Settings> next;
        for (const Settings& p : points)
          for (const auto& v : kv.second) {
            Settings q = p;
            q.emplace_back(kv.first.as<std::string>(), v.as<std::string>());
            next.push_back(q);
          }
        points = next;
      }
    if (!sweep["grid"]) points.clear();
    if (sweep["points"])
      for (const auto& point : sweep["points"]) {
        Settings p;
        for (const auto& kv : point)
          p.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
        points.push_back(p);
      }
    ASSERT_FALSE(points.empty());
    const YAML::Node scene_doc = YAML::LoadFile(scene);
    const YAML::Node objects = scene_doc["objects"];
    const bool generated = objects.IsMap() && objects["generate"];
    for (const Settings& point : points) {
      std::vector<KeyOverride> config_sets, scene_sets;
      if (generated) scene_sets.push_back({"objects.generate.count", "100"});
      Settings all = fixed;
      all.insert(all.end(), point.begin(), point.end());
      for (auto [key, value] : all) {
        if (key.rfind("scene.", 0) == 0) {
          key = key.substr(6);
          if (key == "objects.generate.count")
            value = std::to_string(std::min(std::stoll(value), 100ll));
          scene_sets.push_back({key, value});
        } else {
          config_sets.push_back({key, value});
        }
      }
      try {
        load_config(config, config_sets);
        load_scene(scene, scene_sets);
      } catch (const InputError& e) {
        ADD_FAILURE() << e.message();
      }
    }
  }
  EXPECT_GE(files, 6u);
}

}  // namespace
}  // namespace raycross
