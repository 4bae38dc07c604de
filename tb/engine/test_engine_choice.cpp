// Which engine `raycross run` uses: the fast engine under sim.engine auto for both shipped
// configurations (configs/default.yaml shares its ROM ports), with stats.json identical to the
// threads' apart from wall times and the engine's name; a traced run refuses the fast engine.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/cli_util.h"

namespace raycross {
namespace {

nlohmann::json stats_of(const tb::fs::path& out) {
  return nlohmann::json::parse(tb::slurp(out / "stats.json"));
}

// stats.json without what measures the host rather than the model, and without the engine's
// name, which is what differs.
nlohmann::json model_stats(nlohmann::json s) {
  for (const char* k : {"scene_load_seconds", "simulation_seconds", "reference_seconds",
                        "error_seconds", "wall_seconds", "engine"})
    s.erase(k);
  s["config"]["sim"].erase("engine");
  return s;
}

TEST(EngineChoice, ShippedConfigsRunOnTheFastEngineWithTheThreadsStatistics) {
  tb::TempDir tmp;
  int run = 0;
  for (const char* config : {"configs/default.yaml", "configs/paper.yaml"})
    for (const char* scene : {"scenes/mixed50.yaml", "scenes/cube.yaml"}) {
      const std::string what = std::string(config) + " " + scene;
      const tb::fs::path fast = tmp / ("fast" + std::to_string(run));
      const tb::fs::path threads = tmp / ("threads" + std::to_string(run++));
      const std::vector<std::string> args = {"run", "--config", tb::source_path(config), "--scene",
                                             tb::source_path(scene)};
      std::vector<std::string> a = args;
      a.insert(a.end(), {"--out", fast.string()});
      const tb::Outcome f = tb::run_raycross(a, tmp);
      ASSERT_EQ(f.status, 0) << what << "\n" << f.err;
      a = args;
      a.insert(a.end(), {"--out", threads.string(), "--set", "sim.engine=threads"});
      const tb::Outcome t = tb::run_raycross(a, tmp);
      ASSERT_EQ(t.status, 0) << what << "\n" << t.err;
      const nlohmann::json fs = stats_of(fast), ts = stats_of(threads);
      EXPECT_EQ(fs["engine"], "fast") << what;  // sim.engine: auto picked it
      EXPECT_EQ(ts["engine"], "threads") << what;
      EXPECT_EQ(model_stats(fs), model_stats(ts)) << what;
      EXPECT_EQ(tb::slurp(fast / "results.csv"), tb::slurp(threads / "results.csv")) << what;
    }
}

TEST(EngineChoice, SharedRomPortsContendOnTheFastEngine) {
  // default.yaml shares three ports among eight lanes: mixed50's objects wait for them.
  tb::TempDir tmp;
  const tb::fs::path out = tmp / "out";
  const tb::Outcome o =
      tb::run_raycross({"run", "--config", tb::source_path("configs/default.yaml"), "--scene",
                        tb::source_path("scenes/mixed50.yaml"), "--out", out.string()},
                       tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  const nlohmann::json s = stats_of(out);
  EXPECT_EQ(s["engine"], "fast");
  const nlohmann::json& rom = s["blocks"]["top.rom"];
  EXPECT_GT(rom["wait_cycles"].get<std::uint64_t>(), 0u) << rom;
}

TEST(EngineChoice, TracingRefusesTheFastEngineAndAutoPicksTheThreads) {
  tb::TempDir tmp;
  const std::string config = tb::source_path("configs/default.yaml");
  const std::vector<std::vector<std::string>> traced = {{"--set", "trace.enabled=true"},
                                                        {"--vcd", (tmp / "t.vcd").string()}};
  for (const auto& how : traced) {
    const tb::fs::path out = tmp / "refused";
    std::vector<std::string> args = {
        "run",   "--config",   config,  "--scene",        tb::source_path("scenes/cube.yaml"),
        "--out", out.string(), "--set", "sim.engine=fast"};
    args.insert(args.end(), how.begin(), how.end());
    const tb::Outcome o = tb::run_raycross(args, tmp);
    EXPECT_EQ(o.status, 2) << how.back();
    EXPECT_EQ(o.err,
              "error: " + config + ": sim.engine is fast, but tracing needs the thread engine\n")
        << how.back();
    EXPECT_FALSE(tb::fs::exists(out / "stats.json")) << how.back();

    const tb::fs::path auto_out = tmp / "auto";
    args[6] = auto_out.string();
    args[8] = "sim.engine=auto";
    const tb::Outcome a = tb::run_raycross(args, tmp);
    ASSERT_EQ(a.status, 0) << a.err;
    EXPECT_EQ(stats_of(auto_out)["engine"], "threads") << how.back();
    tb::fs::remove_all(auto_out);
  }
}

}  // namespace
}  // namespace raycross
