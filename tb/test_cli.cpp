// The raycross command line (SPEC §3): outputs and their formats, overrides, exit codes, error
// messages with file and line, no partial results on failure, VCD tracing, determinism.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>

#include "cli_util.h"

namespace raycross {
namespace {

using nlohmann::json;
using tb::Outcome;
using tb::TempDir;
using tb::run_raycross;
using tb::source_path;

const std::string kCubeScene = R"(prototypes:
  cube:
    vertices: [[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1],
               [-1,-1, 1], [1,-1, 1], [1,1, 1], [-1,1, 1]]
    faces:
      - [4, 5, 6, 7]
      - [0, 3, 2, 1]
      - [1, 2, 6, 5]
      - [0, 4, 7, 3]
      - [2, 3, 7, 6]
      - [0, 1, 5, 4]
objects:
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
  const Outcome o = run_raycross(
      run_args(source_path("configs/default.yaml"), (tmp / "scene.yaml").string(),
               (tmp / "out").string()),
      tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(tb::slurp(tmp / "out/results.csv"),
            "ray,hit,object,face,t,hits\n"
            "0,1,0,1,9,2\n"   // enters cube 0 through -z (face 1) at t = 9; both cubes crossed
            "1,0,-1,-1,,0\n"  // passes beside both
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
  for (const char* block : {"top.cross.distributor", "top.cross.comparator",
                            "top.cross.lane_*.mtr2", "top.cross.lane_*.to", "top.cross.lane_*.cr"}) {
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
    const Outcome o = run_raycross(run_args(cfg, (tmp / "scene.yaml").string(), (tmp / "out").string()), tmp);
    expect_rejected(o, tmp, "error: " + cfg + ":" + std::to_string(line) + ":");
  }
}

TEST(Cli, InvalidSceneNamesFileAndLine) {
  TempDir tmp;
  const std::string scene = (tmp / "scene.yaml").string();
  std::string text = kCubeScene;
  text.replace(text.find("direction: [1, 0, 0]"), 20, "direction: [0, 0, 0]");
  tb::write_file(scene, text);
  const Outcome o = run_raycross(run_args(source_path("configs/default.yaml"), scene, (tmp / "out").string()), tmp);
  expect_rejected(o, tmp, "error: " + scene + ":18:");
}

TEST(Cli, MissingFilesAreInvalidInput) {
  TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kCubeScene);
  expect_rejected(run_raycross(run_args((tmp / "nope.yaml").string(), (tmp / "scene.yaml").string(),
                                        (tmp / "out").string()), tmp),
                  tmp, "error: " + (tmp / "nope.yaml").string());
  expect_rejected(run_raycross(run_args(source_path("configs/default.yaml"), (tmp / "nope.yaml").string(),
                                        (tmp / "out").string()), tmp),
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

}  // namespace
}  // namespace raycross
