// System tests: whole runs of the shipped scenes under both shipped configs agree with the
// reference model ray by ray, and the hand-checked scenes give the answers written beside them.
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "architecture/bottleneck.h"
#include "cli/run.h"
#include "common/cli_util.h"
#include "model/top.h"
#include "reference/reference.h"

namespace raycross {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string scene;
  std::string config;
};

std::string name_of(const ::testing::TestParamInfo<Case>& info) {
  std::string n = fs::path(info.param.scene).stem().string() + "_" +
                  fs::path(info.param.config).stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

std::vector<Case> shipped_cases() {
  std::vector<std::string> scenes;
  for (const auto& dir : {"scenes", "scenes/checks"})
    for (const auto& entry : fs::directory_iterator(tb::source_path(dir)))
      if (entry.path().extension() == ".yaml") scenes.push_back(entry.path().string());
  std::sort(scenes.begin(), scenes.end());
  std::vector<Case> cases;
  for (const std::string& s : scenes)
    for (const char* c : {"configs/default.yaml", "configs/paper.yaml"})
      cases.push_back({s, tb::source_path(c)});
  return cases;
}

class ShippedScene : public ::testing::TestWithParam<Case> {};

TEST_P(ShippedScene, ModelAgreesWithReferenceRayByRay) {
  const Config config = load_config(GetParam().config);
  const Scene scene = load_scene(GetParam().scene);
  ASSERT_FALSE(scene.rays.empty());
  Top top("top", config, scene);
  top.simulate();
  const SinCosRom rom(config.rom);
  const std::vector<NearestHit> expected = ReferenceModel(scene, rom).trace_all();
  const std::vector<NearestHit>& got = top.outcomes().results;
  ASSERT_EQ(got.size(), expected.size());
  std::size_t hits = 0;
  for (std::size_t r = 0; r < got.size(); ++r) {
    EXPECT_EQ(got[r].hit, expected[r].hit) << "ray " << r;
    EXPECT_EQ(got[r].object, expected[r].object) << "ray " << r;
    EXPECT_EQ(got[r].face, expected[r].face) << "ray " << r;
    EXPECT_EQ(got[r].t, expected[r].t) << "ray " << r;
    EXPECT_EQ(got[r].hits, expected[r].hits) << "ray " << r;
    hits += got[r].hit ? 1 : 0;
  }
  EXPECT_GT(hits, 0u) << "a shipped scene should hit something";
  // Every resource bound of the bottleneck report is a true lower bound on the cycles.
  for (const ResourceBound& b : resource_bounds(config, scene, top.context().timing))
    EXPECT_LE(b.cycles, top.outcomes().last_cycle) << b.resource;
  // And the upper bound the trace's time axis is sized by is above them.
  EXPECT_LE(top.outcomes().last_cycle, run_cycle_bound(top.context()));
  // The hand-checked scenes carry their answers; the ideal datapath must reproduce them.
  fs::path expected_csv = GetParam().scene;
  expected_csv.replace_extension(".expected.csv");
  if (fs::exists(expected_csv) && config.rom.values == RomValues::ideal) {
    EXPECT_EQ(results_csv(got), tb::slurp(expected_csv));
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedScene, ::testing::ValuesIn(shipped_cases()), name_of);

TEST(ShippedScenes, EveryCheckSceneHasItsAnswer) {
  std::size_t checks = 0;
  for (const auto& entry : fs::directory_iterator(tb::source_path("scenes/checks"))) {
    if (entry.path().extension() != ".yaml") continue;
    fs::path csv = entry.path();
    csv.replace_extension(".expected.csv");
    EXPECT_TRUE(fs::exists(csv)) << csv;
    ++checks;
  }
  EXPECT_GE(checks, 3u);
}

}  // namespace
}  // namespace raycross

namespace raycross {
namespace {

TEST(SystemScale, FourThousandLanesElaborateAndAgreeWithTheReference) {
  Config config =
      load_config(tb::source_path("configs/default.yaml"),
                  {{"kpr", "4096"}, {"cr.timing", "pipelined"}, {"elaboration.prune", "false"}});
  const Scene scene = load_scene(tb::source_path("scenes/mixed50.yaml"));
  Top top("top", config, scene);
  ASSERT_EQ(top.cross.lanes.size(), 4096u);
  EXPECT_STREQ(top.cross.lanes[4095].cr->name(), "top.cross.lane_4095.cr");
  top.simulate();
  const SinCosRom rom(config.rom);
  const std::vector<NearestHit> expected = ReferenceModel(scene, rom).trace_all();
  ASSERT_EQ(top.outcomes().results.size(), expected.size());
  for (std::size_t r = 0; r < expected.size(); ++r) {
    EXPECT_EQ(top.outcomes().results[r].object, expected[r].object) << r;
    EXPECT_EQ(top.outcomes().results[r].t, expected[r].t) << r;
  }
  // Only the first 50 lanes ever receive an object.
  EXPECT_EQ(top.cross.lanes[49].cr->stats.items, scene.rays.size());
  EXPECT_EQ(top.cross.lanes[50].cr->stats.items, 0u);
}

}  // namespace
}  // namespace raycross

namespace raycross {
namespace {

// A scene without objects is valid: every ray misses, in both engines, pruned or not, traced or
// not, however the empty object list is written. D1 alone runs: 16 cycles under both shipped
// configs. The thread engine deadlocked (exit 3) where the fast engine answered 0 cycles.
TEST(EmptyScene, EveryRayMissesInEveryEngineAndConfiguration) {
  tb::TempDir tmp;
  const std::string head = R"(prototypes:
  cube:
    vertices: [[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,1], [-1,1,1]]
    faces: [[4,5,6,7], [0,3,2,1], [1,2,6,5], [0,4,7,3], [2,3,7,6], [0,1,5,4]]
)";
  const std::string rays = R"(rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}
  - {origin: [5, 5, 0], direction: [0, 0, 1]}
)";
  tb::write_file(tmp / "list.yaml", head + "objects: []\n" + rays);
  tb::write_file(tmp / "objects.csv", "prototype,x,y,z,psi,theta,gamma\n");
  tb::write_file(tmp / "table.yaml", head + "objects: {file: objects.csv}\n" + rays);
  tb::write_file(tmp / "one.yaml",
                 head + "objects:\n  - {prototype: cube, position: [0, 0, 10]}\n" + rays);
  const std::vector<std::vector<std::string>> scenes = {
      {"--scene", (tmp / "list.yaml").string()},
      {"--scene", (tmp / "table.yaml").string()},
      {"--scene", (tmp / "one.yaml").string(), "--scene-set", "objects=[]"}};
  const std::vector<std::vector<std::string>> variants = {
      {},
      {"--no-prune"},
      {"--set", "trace.enabled=true"},
      {"--no-prune", "--set", "trace.enabled=true", "--set", "cross.comparator=tree"},
      {"--set", "sim.engine=threads", "--set", "rom.ports=0"},
      {"--set", "sim.engine=fast", "--set", "rom.ports=0", "--set", "cross.groups_in_flight=1"}};
  std::set<std::string> engines;
  int run = 0;
  for (const char* config : {"configs/default.yaml", "configs/paper.yaml"})
    for (const auto& scene : scenes)
      for (const auto& variant : variants) {
        const fs::path out = tmp / ("out" + std::to_string(run++));
        std::vector<std::string> args = {"run", "--config", tb::source_path(config), "--out",
                                         out.string()};
        args.insert(args.end(), scene.begin(), scene.end());
        args.insert(args.end(), variant.begin(), variant.end());
        std::string what = config;
        for (const std::string& a : args) what += " " + a;
        const tb::Outcome o = tb::run_raycross(args, tmp);
        ASSERT_EQ(o.status, 0) << what << "\n" << o.err;
        EXPECT_EQ(tb::slurp(out / "results.csv"),
                  "ray,hit,object,face,t,hits\n0,0,-1,-1,,0\n1,0,-1,-1,,0\n")
            << what;
        const nlohmann::json st = nlohmann::json::parse(tb::slurp(out / "stats.json"));
        EXPECT_EQ(st["cycles"], 16) << what;  // cross.d1_latency
        EXPECT_EQ(st["objects"], 0) << what;
        EXPECT_EQ(st["groups"], 0) << what;
        EXPECT_EQ(st["scoreboard"]["mismatches"], 0) << what;
        engines.insert(st["engine"].get<std::string>());
      }
  EXPECT_EQ(engines, (std::set<std::string>{"threads", "fast"}));
}

}  // namespace
}  // namespace raycross
