// `raycross sweep` refused: invalid sweep files with their file and line, bad command lines, and
// every point of the shipped sweeps loading.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "common/cli_util.h"
#include "common/sweep_util.h"
#include "input/config.h"
#include "input/scene.h"
#include "util/input_error.h"

namespace raycross {
namespace {

namespace fs = std::filesystem;
using tb::Outcome;
using tb::run_raycross;
using tb::source_path;
using tb::sweep_args;
using tb::TempDir;
using tb::write_sweep;

// One refused sweep file: its text after the config and scene lines (or all of it, `whole`), the
// line its error must name and the reason.
struct BadSweep {
  std::string name;  // the case's name in the test list
  std::string text;
  int line;
  std::string reason;
  bool whole = false;
};

std::ostream& operator<<(std::ostream& os, const BadSweep& c) { return os << c.name; }

class RefusedSweep : public ::testing::TestWithParam<BadSweep> {};

TEST_P(RefusedSweep, NamesFileAndLineAndRunsNothing) {
  const BadSweep& c = GetParam();
  TempDir tmp;
  const std::string cfg = source_path("configs/default.yaml");
  const std::string scene = source_path("scenes/cube.yaml");
  const fs::path file = tmp / "bad.yaml";
  tb::write_file(file, c.whole ? c.text : "config: " + cfg + "\nscene: " + scene + "\n" + c.text);
  EXPECT_REFUSED(run_raycross(sweep_args(file, tmp / "out"), tmp),
                 file.string() + ":" + std::to_string(c.line), c.reason, tmp / "out");
}

std::vector<BadSweep> bad_sweeps() {
  const std::string scene = source_path("scenes/cube.yaml");
  return {
      {"UnknownKey", "grid: {kpr: [1]}\nbogus: 1\n", 4, "unknown key 'bogus'"},
      {"MissingConfig", "scene: " + scene + "\ngrid: {kpr: [1]}\n", 1, "missing key 'config'",
       true},
      {"MissingConfigFile", "config: nope.yaml\nscene: " + scene + "\ngrid: {kpr: [1]}\n", 1,
       "config file nope.yaml not found", true},
      {"EmptyGrid", "grid: {}\n", 3, "grid is empty"},
      {"EmptyValueList", "grid:\n  kpr: []\n", 4, "grid.kpr is empty"},
      {"NothingToRun", "set: {kpr: 2}\n", 1, "nothing to run"},
      {"ListValue", "grid:\n  kpr: [[1, 2]]\n", 4, "grid.kpr[0] must be a single value"},
      {"RepeatedValue", "grid:\n  kpr: [1, 2, 1]\n", 4, "value 1 is listed twice"},
      {"RepeatedPoint", "grid: {kpr: [1, 2]}\npoints:\n  - {kpr: 2}\n", 5,
       "points[0] repeats point 1 (kpr=2)"},
      {"SweptAndFixed", "set: {kpr: 2}\ngrid:\n  kpr: [1, 2]\n", 5, "also fixed"},
      {"KeyWithEquals", "grid:\n  a=b: [1]\n", 4, "is not a key name"},
      {"ValueWithoutValue", "grid:\n  kpr:\n", 4, "grid.kpr has no value"},
      {"EmptyPoint", "points:\n  - {}\n", 4, "points[0] is empty"},
      {"SetWithoutValue", "set:\n  kpr:\ngrid: {kpr: [1]}\n", 4, "set.kpr has no value"},
      {"PointsNotAList", "points: {kpr: 1}\n", 3, "points must be a list"},
  };
}

INSTANTIATE_TEST_SUITE_P(Files, RefusedSweep, ::testing::ValuesIn(bad_sweeps()),
                         [](const ::testing::TestParamInfo<BadSweep>& info) {
                           return info.param.name;
                         });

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
