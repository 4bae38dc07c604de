// The raycross command line: outputs and their formats, overrides, exit codes, error
// messages with file and line, no partial results on failure, VCD tracing, determinism.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "common/cli_util.h"
#include "common/cube_prototype.h"

namespace raycross {
namespace {

using nlohmann::json;
using tb::Outcome;
using tb::run_raycross;
using tb::source_path;
using tb::TempDir;

const std::string kCubeScene = tb::kCubePrototype + R"(objects:
  - {prototype: cube, position: [0, 0, 10]}
  - {prototype: cube, position: [0, 0, 20], angles: [90, 0, 0]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}
  - {origin: [5, 0, 0], direction: [0, 0, 1]}
  - {origin: [0, 0, 10], direction: [1, 0, 0]}
)";

std::vector<std::string> run_args(const std::string& config, const std::string& scene,
                                  const std::string& out) {
  return {"run", "--config", config, "--scene", scene, "--out", out};
}

TEST(Cli, RunWritesResultsAndStats) {
  TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kCubeScene);
  const Outcome o = run_raycross(run_args(source_path("configs/default.yaml"),
                                          (tmp / "scene.yaml").string(), (tmp / "out").string()),
                                 tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(tb::slurp(tmp / "out/results.csv"),
            "ray,hit,object,face,t,hits\n"
            "0,1,0,1,9,2\n"     // enters cube 0 through -z (face 1) at t = 9; both cubes crossed
            "1,0,-1,-1,,0\n"    // passes beside both
            "2,0,-1,-1,,0\n");  // starts inside cube 0: not a hit
  const json s = json::parse(tb::slurp(tmp / "out/stats.json"));
  EXPECT_EQ(s["rays"], 3);
  EXPECT_EQ(s["objects"], 2);
  EXPECT_EQ(s["kpr"], 8);
  EXPECT_EQ(s["inside"], 1);
  EXPECT_GT(s["cycles"].get<long>(), 0);
  EXPECT_TRUE(s.contains("wall_seconds"));
  EXPECT_EQ(s["scoreboard"]["checked"], 3);
  EXPECT_EQ(s["scoreboard"]["mismatches"], 0);
  EXPECT_EQ(s["config"]["kpr"], 8);
  for (const char* block :
       {"top.cross.distributor", "top.cross.comparator", "top.cross.lane_*.mtr2",
        "top.cross.lane_*.to", "top.cross.lane_*.cr"}) {
    ASSERT_TRUE(s["blocks"].contains(block)) << block;
    const json& b = s["blocks"][block];
    EXPECT_EQ(b["busy"].get<long>() + b["stall_in"].get<long>() + b["stall_out"].get<long>(),
              s["cycles"].get<long>() * (std::string(block).find('*') != std::string::npos ? 2 : 1))
        << block;
  }
  // Two objects: the scene needs two of the eight lanes (elaboration.h).
  EXPECT_EQ(s["lanes_built"], 2);
  EXPECT_EQ(s["lanes"].size(), 2u);
  EXPECT_NE(o.out.find("cycles"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(tmp / "out/trace.vcd"));
}

TEST(Cli, SetOverridesAConfigKey) {
  TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kCubeScene);
  auto args = run_args(source_path("configs/default.yaml"), (tmp / "scene.yaml").string(),
                       (tmp / "out").string());
  args.insert(args.end(), {"--set", "kpr=1", "--set", "cr.timing=pipelined"});
  const Outcome o = run_raycross(args, tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  const json s = json::parse(tb::slurp(tmp / "out/stats.json"));
  EXPECT_EQ(s["kpr"], 1);
  EXPECT_EQ(s["config"]["cr"]["timing"], "pipelined");
  EXPECT_EQ(s["groups"], 2);
}

void expect_rejected(const Outcome& o, const TempDir& tmp, const std::string& prefix) {
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_EQ(o.err.rfind(prefix, 0), 0u) << o.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "out/results.csv"));
  EXPECT_FALSE(std::filesystem::exists(tmp / "out/stats.json"));
}

TEST(Cli, BadOverrideIsRejected) {
  TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kCubeScene);
  auto args = run_args(source_path("configs/default.yaml"), (tmp / "scene.yaml").string(),
                       (tmp / "out").string());
  for (const char* bad : {"kpr=0", "no_such_key=1", "kpr", "cr.timing=fast", "kpr=abc"}) {
    auto a = args;
    a.insert(a.end(), {"--set", bad});
    expect_rejected(run_raycross(a, tmp), tmp, "error: --set");
  }
}

TEST(Cli, InvalidConfigNamesFileAndLine) {
  TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kCubeScene);
  const std::string cfg = (tmp / "bad.yaml").string();
  const std::pair<const char*, int> cases[] = {
      {"kpr: 4\nlatency:\n  mul: -1\n", 3},
      {"kpr: 0\n", 1},
      {"kpr: 4\nfifo:\n  depth: 0\n", 3},
      {"kpr: 4\nbogus: 1\n", 2},
      {"kpr: [1, 2]\n", 1},
  };
  for (const auto& [text, line] : cases) {
    tb::write_file(cfg, text);
    const Outcome o =
        run_raycross(run_args(cfg, (tmp / "scene.yaml").string(), (tmp / "out").string()), tmp);
    expect_rejected(o, tmp, "error: " + cfg + ":" + std::to_string(line) + ":");
  }
}

TEST(Cli, InvalidSceneNamesFileAndLine) {
  TempDir tmp;
  const std::string scene = (tmp / "scene.yaml").string();
  std::string text = kCubeScene;
  text.replace(text.find("direction: [1, 0, 0]"), 20, "direction: [0, 0, 0]");
  tb::write_file(scene, text);
  const Outcome o = run_raycross(
      run_args(source_path("configs/default.yaml"), scene, (tmp / "out").string()), tmp);
  expect_rejected(o, tmp, "error: " + scene + ":18:");
}

TEST(Cli, MissingFilesAreInvalidInput) {
  TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kCubeScene);
  expect_rejected(run_raycross(run_args((tmp / "nope.yaml").string(), (tmp / "scene.yaml").string(),
                                        (tmp / "out").string()),
                               tmp),
                  tmp, "error: " + (tmp / "nope.yaml").string());
  expect_rejected(run_raycross(run_args(source_path("configs/default.yaml"),
                                        (tmp / "nope.yaml").string(), (tmp / "out").string()),
                               tmp),
                  tmp, "error: " + (tmp / "nope.yaml").string());
}

TEST(Cli, UsageErrorsExitTwo) {
  TempDir tmp;
  EXPECT_EQ(run_raycross({"run", "--config"}, tmp).status, 2);
  EXPECT_EQ(run_raycross({"frobnicate"}, tmp).status, 2);
  const Outcome o = run_raycross({"run", "--scene", "x"}, tmp);
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err.rfind("error:", 0), 0u);
  EXPECT_EQ(run_raycross({"--help"}, tmp).status, 0);
}

TEST(Cli, VcdHasTheClockAndTheTracedLanesOnly) {
  TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kCubeScene);
  auto args = run_args(source_path("configs/default.yaml"), (tmp / "scene.yaml").string(),
                       (tmp / "out").string());
  args.insert(args.end(), {"--vcd", (tmp / "wave.vcd").string(), "--set", "trace.lanes=[1]"});
  const Outcome o = run_raycross(args, tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  const std::string vcd = tb::slurp(tmp / "wave.vcd");
  for (const char* sig : {" clk ", " busy ", " object ", " fill ", " best_t ", " best_object ",
                          " hits ", " ports_in_use ", " group "})
    EXPECT_NE(vcd.find(sig), std::string::npos) << sig;
  EXPECT_NE(vcd.find("$scope module lane_1 $end"), std::string::npos);
  EXPECT_EQ(vcd.find("$scope module lane_0 $end"), std::string::npos);
  EXPECT_NE(vcd.find("#"), std::string::npos);  // time stamps were written
}

TEST(Cli, TraceEnabledInConfigWritesIntoTheOutputDirectory) {
  TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kCubeScene);
  auto args = run_args(source_path("configs/default.yaml"), (tmp / "scene.yaml").string(),
                       (tmp / "out").string());
  args.insert(args.end(), {"--set", "trace.enabled=true", "--set", "trace.end_cycle=50"});
  const Outcome o = run_raycross(args, tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  const std::string vcd = tb::slurp(tmp / "out/trace.vcd");
  ASSERT_FALSE(vcd.empty());
  // Nothing changes after the window: every time stamp with value changes after it is at
  // most cycle 51 (ps units); the file closes with a bare time stamp at the end of the run.
  std::istringstream lines(vcd);
  std::string line;
  std::uint64_t last_change_time = 0, stamp = 0;
  bool changes_after_stamp = false;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (changes_after_stamp) last_change_time = stamp;
      stamp = std::stoull(line.substr(1));
      changes_after_stamp = false;
    } else if (line[0] != '$') {
      changes_after_stamp = true;
    }
  }
  if (changes_after_stamp) last_change_time = stamp;
  EXPECT_GT(last_change_time, 0u);
  EXPECT_LE(last_change_time, 51u * 1000u);
}

json without_wall_time(json s) {
  s.erase("wall_seconds");
  s.erase("simulation_seconds");
  s.erase("reference_seconds");
  s.erase("scene_load_seconds");
  s.erase("error_seconds");
  return s;
}

TEST(Cli, RunsAreDeterministic) {
  TempDir tmp;
  const std::string scene = source_path("scenes/mixed50.yaml");
  auto a = run_args(source_path("configs/paper.yaml"), scene, (tmp / "a").string());
  auto b = run_args(source_path("configs/paper.yaml"), scene, (tmp / "b").string());
  a.insert(a.end(), {"--set", "kpr=5"});
  b.insert(b.end(), {"--set", "kpr=5"});
  ASSERT_EQ(run_raycross(a, tmp).status, 0);
  ASSERT_EQ(run_raycross(b, tmp).status, 0);
  EXPECT_EQ(tb::slurp(tmp / "a/results.csv"), tb::slurp(tmp / "b/results.csv"));
  json sa = without_wall_time(json::parse(tb::slurp(tmp / "a/stats.json")));
  json sb = without_wall_time(json::parse(tb::slurp(tmp / "b/stats.json")));
  EXPECT_EQ(sa, sb);
}

TEST(Cli, StrictPassesWhenModelAndReferenceAgree) {
  TempDir tmp;
  auto args = run_args(source_path("configs/paper.yaml"), source_path("scenes/cube.yaml"),
                       (tmp / "out").string());
  args.push_back("--strict");
  const Outcome o = run_raycross(args, tmp);
  EXPECT_EQ(o.status, 0) << o.err;
}

// ---- the run's figures -------------------------------------------------------------------------

json run_json(std::vector<std::string> args, const TempDir& tmp, Outcome* outcome = nullptr) {
  const Outcome o = run_raycross(args, tmp);
  EXPECT_EQ(o.status, 0) << o.err;
  if (outcome) *outcome = o;
  return json::parse(tb::slurp(std::filesystem::path(args[6]) / "stats.json"));  // --out
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// mixed50 seen by a 24 x 18 camera: 432 rays x 50 objects exceed the 20000 pairs of the budget.
TEST(CliFigures, TheErrorLineSaysHowManyRaysOfHowManyAndWhetherASample) {
  TempDir tmp;
  const auto args = with(run_args(source_path("configs/default.yaml"),
                                  source_path("scenes/mixed50.yaml"), (tmp / "out").string()),
                         {"--scene-set", "camera.width=24", "--scene-set", "camera.height=18"});
  Outcome o;
  json s = run_json(args, tmp, &o);
  EXPECT_EQ(s["error"]["rays_sampled"], 256);
  EXPECT_EQ(s["error"]["sampled"], true);
  EXPECT_NE(o.out.find("  error vs exact (256 of 432 rays, a sample, fp64): hits disagree 0"),
            std::string::npos)
      << o.out;
  s = run_json(with(args, {"--set", "error.rays=all"}), tmp, &o);
  EXPECT_EQ(s["error"]["rays_sampled"], 432);
  EXPECT_EQ(s["error"]["sampled"], false);
  EXPECT_EQ(s["error"]["total"]["rays"], 432);
  EXPECT_NE(o.out.find("  error vs exact (432 of 432 rays, fp64): "), std::string::npos) << o.out;

  // The wall time is the whole run: its parts, the error check included, fit inside it. The
  // reference model may run beside the simulation, so only the longer of the two counts.
  const double parts =
      s["scene_load_seconds"].get<double>() +
      std::max(s["simulation_seconds"].get<double>(), s["reference_seconds"].get<double>()) +
      s["error_seconds"].get<double>();
  EXPECT_GT(s["error_seconds"].get<double>(), 0.0);
  EXPECT_GE(s["wall_seconds"].get<double>(), parts);
  EXPECT_NE(o.out.find(" s (simulation "), std::string::npos) << o.out;
  EXPECT_NE(o.out.find(", error check "), std::string::npos) << o.out;
}

TEST(CliFigures, TimePowerAndRateAreTheCyclesAtTheClockPeriod) {
  TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kCubeScene);
  Outcome o;
  const json s = run_json(with(run_args(source_path("configs/default.yaml"),
                                        (tmp / "scene.yaml").string(), (tmp / "out").string()),
                               {"--set", "clock_period_ns=2.5"}),
                          tmp, &o);
  const double cycles_per_ray = s["cycles"].get<double>() / 3.0;
  EXPECT_DOUBLE_EQ(s["cycles_per_ray"].get<double>(), cycles_per_ray);
  EXPECT_DOUBLE_EQ(s["time_per_ray_ns"].get<double>(), cycles_per_ray * 2.5);
  EXPECT_DOUBLE_EQ(s["rays_per_second"].get<double>(), 1e9 / (cycles_per_ray * 2.5));
  EXPECT_DOUBLE_EQ(s["power_w"].get<double>(),
                   s["resources"]["built"]["energy_per_ray_pj"].get<double>() * 1e-12 * 1e9 /
                       (cycles_per_ray * 2.5));
  char line[160];
  std::snprintf(line, sizeof line, "  at 2.5 ns a cycle: %.1f ns per ray, %.4g rays/s, %.3g W\n",
                cycles_per_ray * 2.5, s["rays_per_second"].get<double>(),
                s["power_w"].get<double>());
  EXPECT_NE(o.out.find(line), std::string::npos) << o.out;
  // The area breakdown: one line, the built architecture's blocks in mm^2.
  const json& area = s["resources"]["built"]["area_by_block_um2"];
  std::snprintf(line, sizeof line,
                "  area by block (mm^2): ROM %.3f, MTR2 %.3f, TO %.3f, CR %.3f, ",
                area["rom"].get<double>() / 1e6, area["mtr2"].get<double>() / 1e6,
                area["to"].get<double>() / 1e6, area["cr"].get<double>() / 1e6);
  EXPECT_NE(o.out.find(line), std::string::npos) << o.out;
}

// Two cubes under kpr 8: lane CR limits alone.
TEST(CliFigures, OneResourceAtTheLimitIsNamedAlone) {
  TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kCubeScene);
  Outcome o;
  const json s = run_json(run_args(source_path("configs/default.yaml"),
                                   (tmp / "scene.yaml").string(), (tmp / "out").string()),
                          tmp, &o);
  EXPECT_EQ(s["bottleneck"]["limiting"], json::array({"lane CR"}));
  EXPECT_NE(o.out.find("  bottleneck: lane CR (its bound is "), std::string::npos) << o.out;
}

// 2560 four-face objects, one ray, kpr 256: the distributor hands out one object a cycle (16 +
// 2560 cycles with D1), the comparator takes one a cycle (2560), the three ROM ports serve one
// object a cycle (2560): all within 1% of the limit. A lane's CR needs 10 x (4 x 19 + 1).
TEST(CliFigures, ResourcesTiedAtTheLimitAreAllNamed) {
  TempDir tmp;
  Outcome o;
  const json s =
      run_json(with(run_args(source_path("configs/default.yaml"),
                             source_path("scenes/paper/fig7.yaml"), (tmp / "out").string()),
                    {"--set", "kpr=256", "--scene-set", "objects.generate.count=2560",
                     "--scene-set", "objects.generate.faces=4"}),
               tmp, &o);
  const json& bn = s["bottleneck"];
  EXPECT_EQ(bn["limiting"], json::array({"distributor", "comparator", "ROM ports"}));
  EXPECT_EQ(bn["block"], "distributor");
  std::map<std::string, std::uint64_t> bound;
  for (const json& b : bn["bounds"]) bound[b["resource"]] = b["cycles"];
  EXPECT_EQ(bound["distributor"], 2576u);
  EXPECT_EQ(bound["comparator"], 2560u);
  EXPECT_EQ(bound["ROM ports"], 2560u);
  EXPECT_EQ(bound["lane CR"], 770u);
  EXPECT_NE(o.out.find("  bottleneck: distributor, comparator, ROM ports (tied within 1%: bounds "),
            std::string::npos)
      << o.out;
  // Ten objects in every lane: no imbalance.
  EXPECT_DOUBLE_EQ(s["lane_imbalance"]["ratio"].get<double>(), 1.0);
}

// Three cubes on two lanes: lane 0 tests objects 0 and 2, lane 1 object 1. Sequential CR takes
// 6 x 19 + 1 = 115 cycles per cube, for each of the 3 rays.
TEST(CliFigures, LaneImbalanceIsTheBusiestLaneAgainstTheMean) {
  TempDir tmp;
  std::string scene = kCubeScene;
  const std::string second = "  - {prototype: cube, position: [0, 0, 20], angles: [90, 0, 0]}\n";
  scene.insert(scene.find(second) + second.size(),
               "  - {prototype: cube, position: [0, 0, 30], angles: [0, 45, 0]}\n");
  tb::write_file(tmp / "scene.yaml", scene);
  Outcome o;
  const json s = run_json(with(run_args(source_path("configs/default.yaml"),
                                        (tmp / "scene.yaml").string(), (tmp / "out").string()),
                               {"--set", "kpr=2"}),
                          tmp, &o);
  ASSERT_EQ(s["objects"], 3);
  const json& li = s["lane_imbalance"];
  EXPECT_EQ(li["busiest_lane"], 0);
  EXPECT_EQ(li["busiest_cycles"], 2 * 3 * 115);
  EXPECT_EQ(s["lanes"][0]["cr"]["busy"], 2 * 3 * 115);
  EXPECT_EQ(s["lanes"][1]["cr"]["busy"], 3 * 115);
  EXPECT_DOUBLE_EQ(li["mean_cycles"].get<double>(), 1.5 * 3 * 115);
  EXPECT_DOUBLE_EQ(li["ratio"].get<double>(), 4.0 / 3.0);
  EXPECT_NE(o.out.find("; lane 0, the busiest, works 1.33x the mean lane\n"), std::string::npos)
      << o.out;
}

// One ROM port for 256 lanes: each object's three reads wait their turn. MTR2 is busy only for
// its own work (the read after the grant, then 2 M1 + A1: 8 cycles an object); the cycles it
// holds an object until the grants come are waiting, shown apart.
TEST(CliFigures, WaitingForRomGrantsIsNotBusy) {
  TempDir tmp;
  Outcome o;
  const json s =
      run_json(with(run_args(source_path("configs/default.yaml"),
                             source_path("scenes/paper/fig7.yaml"), (tmp / "out").string()),
                    {"--set", "kpr=256", "--set", "rom.ports=1", "--scene-set",
                     "objects.generate.count=2560", "--scene-set", "objects.generate.faces=4"}),
               tmp, &o);
  const json& mtr2 = s["blocks"]["top.cross.lane_*.mtr2"];
  ASSERT_TRUE(mtr2.contains("wait_rom")) << mtr2.dump();
  EXPECT_EQ(mtr2["busy"], 2560 * 8);
  const double lane_cycles = s["cycles"].get<double>() * 256;
  const double waiting = mtr2["wait_rom"].get<double>() / lane_cycles;
  EXPECT_GT(waiting, 0.5);
  char line[80];
  std::snprintf(line, sizeof line, "  waiting for ROM grants: lane MTR2 %.1f%%\n", 100.0 * waiting);
  EXPECT_NE(o.out.find(line), std::string::npos) << o.out;
  std::snprintf(line, sizeof line, "lane MTR2 %.1f%%, TO ",
                100.0 * mtr2["utilisation"].get<double>());
  EXPECT_NE(o.out.find(line), std::string::npos) << o.out;
  // 7680 reads through one port bound the run alone.
  EXPECT_EQ(s["bottleneck"]["limiting"], json::array({"ROM ports"}));
  EXPECT_EQ(s["bottleneck"]["bound_cycles"], 7680);
}

}  // namespace
}  // namespace raycross
