// `raycross explore`'s own part: the space file is checked (every mistake at its line, exit 2,
// nothing written or run), and a valid one is recorded in DIR/space.json and handed to the
// driver, whose status the command returns. The search itself: tb/cli/test_explore.py.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/cli_util.h"

namespace raycross {
namespace {

using nlohmann::json;
using tb::Outcome;
using tb::run_raycross;
using tb::source_path;
using tb::TempDir;

// Line numbers below count from this text's first line.
std::string space_text() {
  return "config: " + source_path("configs/default.yaml") +  // 1
         "\nscene: " + source_path("scenes/cube.yaml") +     // 2
         "\nset: {rom.ports: 0}\n"                           // 3
         "space:\n"                                          // 4
         "  kpr: {int: [1, 8]}\n"                            // 5
         "  arith.format: {choice: [fp64, fp16]}\n"          // 6
         "objectives:\n"                                     // 7
         "  cycles: min\n"                                   // 8
         "  rays_per_second: max\n"                          // 9
         "search: {trials: 2}\n";                            // 10
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// Runs `raycross explore` with RAYCROSS_PYTHON set to `python` for this call only.
Outcome explore(const TempDir& tmp, const std::string& text, const std::string& python,
                std::vector<std::string> extra = {}) {
  tb::write_file(tmp / "space.yaml", text);
  setenv("RAYCROSS_PYTHON", python.c_str(), 1);
  std::vector<std::string> args = {"explore", (tmp / "space.yaml").string(), "--out",
                                   (tmp / "out").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const Outcome o = run_raycross(args, tmp);
  unsetenv("RAYCROSS_PYTHON");
  return o;
}

TEST(ExploreSpace, EveryMistakeIsAnErrorAtItsLine) {
  struct Case {
    std::string from, to;
    int line;
    std::string fragment;
  };
  const std::vector<Case> cases = {
      {"search: {trials: 2}\n", "search: {trials: 2}\nbudget: 3\n", 11, "unknown key 'budget'"},
      {"[1, 8]", "[8, 1]", 5, "space.kpr.int: LOW is above HIGH"},
      {"{int: [1, 8]}", "{range: [1, 8]}", 5, "unknown key 'range'"},
      {"{int: [1, 8]}", "{int: [1, 8], choice: [2]}", 5, "give exactly one of int, float"},
      {"[fp64, fp16]", "[fp64, fp17]", 6, "space.arith.format: fp17: "},
      {"[fp64, fp16]", "[fp64, fp64]", 6, "fp64 is listed twice"},
      {"[1, 8]", "[0, 8]", 5, "space.kpr: 0: kpr must be between 1 and 4096"},
      {"  kpr: {int: [1, 8]}", "  kpr.lanes: {int: [1, 8]}", 5, "is not a configuration key"},
      {"  kpr: {int: [1, 8]}", "  clock_period_ns: {float: [0, 2], log: true}", 5,
       "a log range needs LOW > 0"},
      {"  kpr: {int: [1, 8]}", "  kpr: {int: [1, 8], step: 3}", 5,
       "HIGH - LOW must be a multiple of step"},
      {"  kpr: {int: [1, 8]}", "  scene.objects: {choice: [3]}", 5, "space.scene.objects: 3: "},
      {"  cycles: min", "  speed: min", 8, "speed is not a number of stats.json"},
      {"  cycles: min", "  config.kpr: min", 8, "is not a number of stats.json"},
      {"  cycles: min", "  cycles: least", 8, "objectives.cycles"},
      {"set: {rom.ports: 0}", "set: {rom.ports: x}", 3, "set.rom.ports: x: "},
      {"set: {rom.ports: 0}", "set: {kpr: 2}", 5, "key kpr is also fixed in set or scene_set"},
      {"search: {trials: 2}", "search: {trials: 2}\nconstraints: {cycles: {}}", 11,
       "constraints.cycles: give min, max or both"},
      {"search: {trials: 2}", "search: {trials: 2}\nconstraints: {cycles: {min: 3, max: 2}}", 11,
       "min is above max"},
      {"search: {trials: 2}", "search: {sampler: tpe, population: 4}", 10,
       "search.population is NSGA-II's"},
      {"search: {trials: 2}", "search: {trials: 0}", 10, "search.trials"},
      {"objectives:\n  cycles: min\n  rays_per_second: max\n", "", 1, "missing key 'objectives'"},
  };
  for (const Case& c : cases) {
    TempDir tmp;
    SCOPED_TRACE(c.to);
    EXPECT_REFUSED(explore(tmp, replaced(space_text(), c.from, c.to), "/bin/true"),
                   (tmp / "space.yaml").string() + ":" + std::to_string(c.line), c.fragment,
                   tmp / "out");
  }
}

TEST(ExploreSpace, WithoutPythonItSaysHowToGetIt) {
  TempDir tmp;
  const Outcome o = explore(tmp, space_text(), (tmp / "none").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("there is no interpreter at " + (tmp / "none").string() +
                       ": run tools/setup-python.sh"),
            std::string::npos)
      << o.err;
  EXPECT_FALSE(tb::fs::exists(tmp / "out" / "space.json"));
}

TEST(ExploreSpace, ValidSpaceIsRecordedAndHandedToTheDriver) {
  TempDir tmp;
  // A stand-in interpreter: records its arguments, exits 5.
  tb::write_file(tmp / "python", "#!/bin/sh\nprintf '%s\\n' \"$@\" > \"" +
                                     (tmp / "args.txt").string() + "\"\nexit 5\n");
  tb::fs::permissions(tmp / "python", tb::fs::perms::owner_all);
  const Outcome o = explore(tmp, space_text(), (tmp / "python").string(), {"--trials", "7"});
  EXPECT_EQ(o.status, 5) << o.err;
  const std::string args = tb::slurp(tmp / "args.txt");
  EXPECT_EQ(args.rfind(source_path("tools/explore.py") + "\n" +
                           (tmp / "out" / "space.json").string() + "\n--raycross\n",
                       0),
            0u)
      << args;
  const json j = json::parse(tb::slurp(tmp / "out" / "space.json"));
  EXPECT_EQ(j["search"]["trials"], 7);
  EXPECT_EQ(j["search"]["sampler"], "nsga2");
  EXPECT_EQ(j["fixed"], json::parse(R"([["rom.ports", "0"]])"));
  EXPECT_EQ(j["params"][0], json::parse(R"({"key": "kpr", "kind": "int", "low": 1.0,
                                            "high": 8.0, "step": 1, "log": false})"));
  EXPECT_EQ(j["params"][1]["choices"], json::parse(R"(["fp64", "fp16"])"));
  EXPECT_EQ(j["objectives"][1], json::parse(R"({"key": "rays_per_second", "sense": "max"})"));

  // The same search again (more trials) goes on; another one in the same directory is refused.
  EXPECT_EQ(explore(tmp, space_text(), (tmp / "python").string()).status, 5);
  EXPECT_EQ(json::parse(tb::slurp(tmp / "out" / "space.json"))["search"]["trials"], 2);
  const Outcome other =
      explore(tmp, replaced(space_text(), "[1, 8]", "[1, 4]"), (tmp / "python").string());
  EXPECT_EQ(other.status, 2);
  EXPECT_EQ(other.err.rfind("error: " + (tmp / "out").string() + ": holds another search", 0), 0u)
      << other.err;
}

}  // namespace
}  // namespace raycross
