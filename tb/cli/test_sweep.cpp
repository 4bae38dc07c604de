// `raycross sweep`: grid order, sweep.csv and each point's statistics, explicit points, scene
// keys, and the progress line. Resuming and interruption are in test_sweep_resume.cpp, shards in
// test_sweep_shards.cpp, refused sweeps in test_sweep_errors.cpp.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/cli_util.h"
#include "common/sweep_util.h"

namespace raycross {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using tb::column;
using tb::expected_header;
using tb::fnv1a64_hex;
using tb::Outcome;
using tb::point_stats;
using tb::read_csv;
using tb::Row;
using tb::run_raycross;
using tb::source_path;
using tb::stat_text;
using tb::sweep_args;
using tb::TempDir;
using tb::write_sweep;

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

// Points that differ only in the architecture run on the scene the sweep loaded once, with the
// results and statistics a `raycross run` of the point gives; a scene used by one point only, or
// one that does not load, is left to the point's own run.
TEST(Sweep, PointsSharingASceneRunOnItLoadedOnceWithTheSameResults) {
  TempDir tmp;
  tb::write_file(
      tmp / "gen.yaml",
      "objects:\n  generate: {count: 40, seed: 3, faces: 12, position: {min: [-4, -4, 5], "
      "max: [4, 4, 15]}, angles: {min: [0, 0, 0], max: [360, 360, 360]}}\n"
      "rays:\n  - {origin: [0, 0, 0], direction: [0, 0, 1]}\n"
      "  - {origin: [0.5, 0, 0], direction: [0, 0.1, 1]}\n");
  // kpr varies fastest, so the shared scenes interleave with the single one in point order.
  tb::write_file(tmp / "sweep.yaml", "config: " + source_path("configs/default.yaml") +
                                         "\nscene: gen.yaml\n"
                                         "grid:\n"
                                         "  kpr: [1, 4, 16]\n"
                                         "  scene.objects.generate.seed: [1, 2]\n"
                                         "points:\n"
                                         "  - {scene.objects.generate.seed: 9, kpr: 2}\n"
                                         "  - {scene.objects.generate.count: -1, kpr: 2}\n"
                                         "  - {scene.objects.generate.count: -1, kpr: 3}\n");
  const fs::path out = tmp / "out";
  const Outcome o = run_raycross(sweep_args(tmp / "sweep.yaml", out), tmp);
  EXPECT_EQ(o.status, 3) << o.err;  // the two points on a scene that does not load fail
  // count -1 is refused: each of its points reports it from its own load.
  int refused = 0;
  for (const fs::directory_entry& d : fs::directory_iterator(out / "points")) {
    const std::string log = tb::slurp(d.path() / "log.txt");
    if (log.find("count=-1") == std::string::npos) continue;
    ++refused;
    EXPECT_EQ(log.find("# on the scene the sweep loaded once"), std::string::npos) << log;
    EXPECT_NE(log.find("error: --scene-set objects.generate.count=-1"), std::string::npos) << log;
  }
  EXPECT_EQ(refused, 2);
  // The reference results and the datapath's crossings, one file each per scene and datapath
  // (seeds 1 and 2), read by the points that came after the first of their scene.
  std::size_t reference_files = 0, crossing_files = 0, other_files = 0;
  for (const fs::directory_entry& f : fs::directory_iterator(out / "shared")) {
    const std::string name = f.path().filename().string();
    if (name.rfind("reference-", 0) == 0 && f.path().extension() == ".json")
      ++reference_files;
    else if (name.rfind("crossings-", 0) == 0 && f.path().extension() == ".bin")
      ++crossing_files;
    else
      ++other_files;  // a temporary file left behind
  }
  EXPECT_EQ(reference_files, 2u);
  EXPECT_EQ(crossing_files, 2u);
  EXPECT_EQ(other_files, 0u);
  std::size_t reference_reads = 0, crossing_reads = 0;
  for (const fs::directory_entry& d : fs::directory_iterator(out / "points")) {
    const std::string log = tb::slurp(d.path() / "log.txt");
    reference_reads += log.find("reference results from the sweep's points") != std::string::npos;
    crossing_reads += log.find("datapath crossings from the sweep's points") != std::string::npos;
  }
  // Of the 6 grid points, at most the first two of a scene compute them.
  EXPECT_GE(reference_reads, 2u);
  EXPECT_GE(crossing_reads, 2u);
  const std::vector<Row> rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 8u);  // the header, the grid's 6 points, the seed-9 point
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::string log = tb::slurp(out / "points" / rows[r][0] / "log.txt");
    const bool shared = log.find("# on the scene the sweep loaded once") != std::string::npos;
    EXPECT_EQ(shared, r <= 6) << r << "\n" << log;  // the single seed-9 point loads its own
    const json got = point_stats(out, rows[r][0]);
    EXPECT_EQ(got["scene_load_seconds"].get<double>() == 0.0, shared) << r;
    // The same point as a run of its own.
    std::vector<std::string> args = {"run",
                                     "--config",
                                     source_path("configs/default.yaml"),
                                     "--scene",
                                     (tmp / "gen.yaml").string(),
                                     "--out",
                                     (tmp / ("alone" + std::to_string(r))).string()};
    const std::string header = log.substr(0, log.find('\n'));
    for (const char* flag : {"--scene-set", "--set"}) {
      for (std::size_t at = header.find(std::string(" ") + flag + " "); at != std::string::npos;
           at = header.find(std::string(" ") + flag + " ", at + 1)) {
        const std::size_t from = at + std::strlen(flag) + 2;
        args.push_back(flag);
        args.push_back(header.substr(from, header.find(' ', from) - from));
      }
    }
    const Outcome alone = run_raycross(args, tmp);
    ASSERT_EQ(alone.status, 0) << alone.err;
    const fs::path alone_dir = tmp / ("alone" + std::to_string(r));
    EXPECT_EQ(tb::slurp(out / "points" / rows[r][0] / "results.csv"),
              tb::slurp(alone_dir / "results.csv"))
        << r;
    json want = json::parse(tb::slurp(alone_dir / "stats.json"));
    json have = got;
    for (json* j : {&want, &have})
      for (auto it = j->begin(); it != j->end();)
        it = it.key().size() > 8 && it.key().rfind("_seconds") == it.key().size() - 8
                 ? j->erase(it)
                 : std::next(it);
    for (const char* k : {"config_path", "scene_path"}) {
      want.erase(k);
      have.erase(k);
    }
    EXPECT_EQ(have, want) << r;
  }
}

// The shared crossings are checked on a sample before a point uses them: a damaged file (or
// one a wrong hash let through) is computed again, with a warning, never used silently.
TEST(Sweep, DamagedSharedCrossingsAreComputedAgainWithTheSameResults) {
  TempDir tmp;
  const fs::path sweep = write_sweep(tmp, "grid: {kpr: [1, 2, 3]}\n");
  const fs::path out = tmp / "out";
  ASSERT_EQ(run_raycross(sweep_args(sweep, out, {"--jobs", "1"}), tmp).status, 0);
  std::vector<fs::path> files;
  for (const fs::directory_entry& f : fs::directory_iterator(out / "shared"))
    if (f.path().filename().string().rfind("crossings-", 0) == 0) files.push_back(f.path());
  ASSERT_EQ(files.size(), 1u);
  const std::set<std::string> ids = tb::finished_points(out);
  ASSERT_EQ(ids.size(), 3u);
  std::set<std::string> results_before;
  std::size_t read_before = 0;
  for (const std::string& id : ids) {
    results_before.insert(id + tb::slurp(out / "points" / id / "results.csv"));
    read_before += tb::slurp(out / "points" / id / "log.txt")
                       .find("datapath crossings from the sweep's points") != std::string::npos;
  }
  EXPECT_EQ(read_before, 2u);  // one job: the first point computes, the two after it read

  // The first pair's t0, one bit off: in the sample every point checks.
  std::string bytes = tb::slurp(files[0]);
  ASSERT_GT(bytes.size(), 24u);
  bytes[16] = static_cast<char>(bytes[16] ^ 1);
  tb::write_file(files[0], bytes);
  for (const std::string& id : ids) fs::remove(out / "points" / id / "stats.json");
  const Outcome again = run_raycross(sweep_args(sweep, out, {"--jobs", "1"}), tmp);
  ASSERT_EQ(again.status, 0) << again.err;
  std::size_t warned = 0, read_after = 0;
  std::set<std::string> results_after;
  for (const std::string& id : ids) {
    const std::string log = tb::slurp(out / "points" / id / "log.txt");
    warned +=
        log.find("the shared crossings differ from this point's datapath") != std::string::npos;
    read_after += log.find("datapath crossings from the sweep's points") != std::string::npos;
    results_after.insert(id + tb::slurp(out / "points" / id / "results.csv"));
  }
  EXPECT_EQ(warned, 1u);      // the first point, which then stores them again
  EXPECT_EQ(read_after, 2u);  // and the two after it read the repaired file
  EXPECT_EQ(results_after, results_before);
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

}  // namespace
}  // namespace raycross
