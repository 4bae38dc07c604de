// The memory system end to end through `raycross run`: the SystemC fetch unit and memory target
// (TLM-2.0) against the fast engine cycle for cycle; results never changed by the memory or the
// dataflow; the closed forms of a memory-bound run and of object-stationary traffic; the trace;
// the refusals.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <regex>

#include "common/cli_util.h"

namespace raycross::tb {
namespace {

struct RunResult {
  int status = -1;
  std::string err, results;
  nlohmann::json stats;
};

RunResult run(const TempDir& tmp, const std::string& name, const std::string& config,
              const std::string& scene, const std::vector<std::string>& sets,
              const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {
      "run",   "--config",           source_path(config), "--scene", source_path(scene),
      "--out", (tmp / name).string()};
  for (const std::string& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  args.insert(args.end(), extra.begin(), extra.end());
  const Outcome o = run_raycross(args, tmp);
  RunResult r;
  r.status = o.status;
  r.err = o.err;
  if (o.status == 0) {
    r.results = slurp(tmp / name / "results.csv");
    r.stats = nlohmann::json::parse(slurp(tmp / name / "stats.json"));
  }
  return r;
}

// A memory system drawn at random: slow or fast, one or more channels, few or many requests
// in flight, a small or a large buffer, either geometry and dataflow.
std::vector<std::string> random_memory(std::mt19937_64& rng) {
  const auto pick = [&](std::initializer_list<const char*> v) {
    return std::string(v.begin()[rng() % v.size()]);
  };
  return {"memory.kind=dram",
          "memory.bandwidth=" + pick({"0.5", "3.2", "16", "25.6", "200"}),
          "memory.latency=" + pick({"0", "7", "60"}),
          "memory.burst=" + pick({"32", "64", "128"}),
          "memory.channels=" + pick({"1", "2", "3", "8"}),
          "memory.max_outstanding=" + pick({"1", "4", "32"}),
          "memory.buffer=" + pick({"2048", "8192", "1000000"}),
          "memory.geometry=" + pick({"instanced", "owned"}),
          "dataflow.kind=" + pick({"ray_stationary", "object_stationary"}),
          "dataflow.ray_batch=" + pick({"1", "3", "16"}),
          "kpr=" + pick({"4", "8", "64"}),
          "cr.timing=" + pick({"sequential", "pipelined"}),
          "cross.comparator=" + pick({"sequential", "tree"}),
          "cross.groups_in_flight=" + pick({"0", "1", "2"}),
          "mtr2.pipelined=" + pick({"false", "true"})};
}

TEST(MemorySystem, ThreadsAndFastEngineAgreeCycleForCycleAndResultsNeverChange) {
  TempDir tmp;
  const std::string scene = "scenes/mixed50.yaml";
  const RunResult ideal = run(tmp, "ideal", "configs/paper.yaml", scene, {});
  ASSERT_EQ(ideal.status, 0) << ideal.err;
  std::mt19937_64 rng(11);
  for (int i = 0; i < 10; ++i) {
    std::vector<std::string> sets = random_memory(rng);
    std::string what;
    for (const std::string& s : sets) what += s + " ";
    SCOPED_TRACE(what);
    sets.push_back("sim.engine=fast");
    const RunResult fast = run(tmp, "fast" + std::to_string(i), "configs/paper.yaml", scene, sets);
    sets.back() = "sim.engine=threads";
    const RunResult threads =
        run(tmp, "threads" + std::to_string(i), "configs/paper.yaml", scene, sets);
    ASSERT_EQ(fast.status, 0) << fast.err;
    ASSERT_EQ(threads.status, 0) << threads.err;
    EXPECT_EQ(threads.stats["cycles"], fast.stats["cycles"]);
    EXPECT_EQ(threads.stats["memory"], fast.stats["memory"]);
    EXPECT_EQ(threads.stats["blocks"], fast.stats["blocks"]);
    EXPECT_EQ(threads.results, fast.results);
    EXPECT_EQ(fast.results, ideal.results);  // what the memory or the dataflow never changes
    EXPECT_EQ(fast.stats["scoreboard"]["mismatches"], 0);
  }
}

// Memory-bound runs long enough for the fast engine's fetch unit to answer from its steady
// state (memory/dram_timing.h), on the presets' memories, one ray and several, with lanes fast
// enough that the buffer binds now and then: still the threads' cycles and statistics.
TEST(MemorySystem, TheFetchUnitsSteadyStateKeepsTheEnginesCycleForCycle) {
  TempDir tmp;
  for (const char* rays : {"1", "3"}) {
    const fs::path scene = tmp / (std::string("scene") + rays + ".yaml");
    std::string text =
        "objects:\n  generate: {count: 3000, seed: 5, faces: 12, position: {min: [-200, -200, "
        "10], max: [200, 200, 410]}, angles: {min: [0, 0, 0], max: [360, 360, 360]}}\nrays:\n";
    for (int r = 0; r < std::stoi(rays); ++r)
      text += "  - {origin: [" + std::to_string(r) + ", 0, 0], direction: [0, 0, 1]}\n";
    write_file(scene, text);
    for (const char* preset : {"ddr4_3200", "gddr6"}) {
      std::vector<std::string> sets = {"memory.kind=dram",
                                       std::string("memory.preset=") + preset,
                                       "memory.geometry=owned",
                                       "memory.latency=100",
                                       "memory.max_outstanding=64",
                                       "memory.buffer=16384",
                                       "kpr=256",
                                       "sim.engine=fast"};
      SCOPED_TRACE(std::string(preset) + ", rays " + rays);
      const std::string name = std::string(preset) + rays;
      const RunResult fast = run(tmp, name + "fast", "configs/paper.yaml", scene.string(), sets);
      sets.back() = "sim.engine=threads";
      const RunResult threads =
          run(tmp, name + "threads", "configs/paper.yaml", scene.string(), sets);
      ASSERT_EQ(fast.status, 0) << fast.err;
      ASSERT_EQ(threads.status, 0) << threads.err;
      EXPECT_GT(fast.stats["memory"]["stall_cycles"].get<double>(),
                fast.stats["cycles"].get<double>() / 2);  // memory-bound
      EXPECT_EQ(threads.stats["cycles"], fast.stats["cycles"]);
      EXPECT_EQ(threads.stats["memory"], fast.stats["memory"]);
      EXPECT_EQ(threads.stats["blocks"], fast.stats["blocks"]);
      EXPECT_EQ(threads.results, fast.results);
    }
  }
}

TEST(MemorySystem, IdealMemoryIsTheDefaultAndMovesTheRecordsBytesOnly) {
  TempDir tmp;
  const RunResult a = run(tmp, "a", "configs/paper.yaml", "scenes/mixed50.yaml", {});
  const RunResult b =
      run(tmp, "b", "configs/paper.yaml", "scenes/mixed50.yaml", {"memory.kind=ideal"});
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(a.stats["cycles"], b.stats["cycles"]);
  EXPECT_EQ(a.results, b.results);
  const nlohmann::json& m = a.stats["memory"];
  EXPECT_EQ(m["kind"], "ideal");
  EXPECT_EQ(m["requests"], 0);
  EXPECT_EQ(m["stall_cycles"], 0);
  EXPECT_EQ(m["bytes_read"].get<double>(),
            m["bytes_per_pass"].get<double>() * a.stats["rays"].get<double>());
}

// One object at the origin, unturned, of one prototype: pruning leaves its record nothing to
// carry, so no fetch unit is built and no request made (reported in `elided`). Both engines
// once stopped on it: the threads waited for responses that never came (exit 3, deadlock) and
// the fast engine divided by the pass's zero bursts (SIGFPE).
TEST(MemorySystem, AnEmptyRecordBuildsNoFetchUnitInEitherEngine) {
  TempDir tmp;
  std::string scene = slurp(source_path("scenes/cube.yaml"));
  scene = scene.substr(0, scene.find("objects:"));
  scene +=
      "objects: [{prototype: cube, position: [0, 0, 0], angles: [0, 0, 0]}]\n"
      "rays:\n"
      "  - {origin: [0, 0, -20], direction: [0, 0, 1]}\n"
      "  - {origin: [0.1, 0.05, -20], direction: [0.02, 0.01, 1]}\n"
      "  - {origin: [0.2, 0.1, -20], direction: [0.04, 0.02, 1]}\n"
      "  - {origin: [0.3, 0.15, -20], direction: [0.04, 0.03, 1]}\n";
  write_file(tmp / "empty_record.yaml", scene);
  const auto go = [&](const std::string& name, const std::vector<std::string>& sets) {
    std::vector<std::string> args = {"run",
                                     "--config",
                                     source_path("configs/paper.yaml"),
                                     "--scene",
                                     (tmp / "empty_record.yaml").string(),
                                     "--out",
                                     (tmp / name).string()};
    for (const std::string& v : sets) args.insert(args.end(), {"--set", v});
    const Outcome o = run_raycross(args, tmp);
    EXPECT_EQ(o.status, 0) << name << "\n" << o.err;
    return o.status == 0 ? nlohmann::json::parse(slurp(tmp / name / "stats.json"))
                         : nlohmann::json();
  };
  const nlohmann::json ideal = go("ideal", {"kpr=2"});
  for (const char* engine : {"fast", "threads"}) {
    const nlohmann::json d =
        go(engine, {"kpr=2", "memory.kind=dram", std::string("sim.engine=") + engine});
    if (d.is_null()) continue;
    EXPECT_EQ(d["cycles"], ideal["cycles"]) << engine;
    EXPECT_EQ(slurp(tmp / engine / "results.csv"), slurp(tmp / "ideal" / "results.csv"));
    EXPECT_EQ(d["memory"]["requests"], 0) << engine;
    EXPECT_EQ(d["memory"]["bytes_read"], 0) << engine;
    bool elided = false;
    for (const nlohmann::json& e : d["elided"]) elided = elided || e["block"] == "top.fetch";
    EXPECT_TRUE(elided) << d["elided"].dump();
  }
  // With --no-prune the record keeps its fields: the fetch unit reads them, the answers stay.
  const nlohmann::json full = go("full", {"kpr=2", "memory.kind=dram", "elaboration.prune=false"});
  if (!full.is_null()) {
    EXPECT_GT(full["memory"]["requests"].get<int>(), 0);
    EXPECT_EQ(slurp(tmp / "full" / "results.csv"), slurp(tmp / "ideal" / "results.csv"));
  }
}

// Memory-bound: the run takes the records' bursts at the bandwidth, plus at most the fill
// (the first record's latency, the last group's trip through a lane and the comparator).
TEST(MemorySystem, AMemoryBoundRunTakesItsBytesOverTheBandwidthPlusTheFill) {
  TempDir tmp;
  const std::vector<std::string> fast_lanes = {"kpr=64",
                                               "cr.timing=pipelined",
                                               "mtr2.pipelined=true",
                                               "to.pipelined=true",
                                               "cross.comparator=tree",
                                               "cross.distribution_width=64"};
  const RunResult ideal =
      run(tmp, "ideal", "configs/paper.yaml", "scenes/mixed50.yaml", fast_lanes);
  std::vector<std::string> sets = fast_lanes;
  for (const char* s : {"memory.kind=dram", "memory.bandwidth=0.5", "memory.latency=40",
                        "memory.burst=64", "memory.max_outstanding=64", "memory.buffer=1000000"})
    sets.push_back(s);
  const RunResult slow = run(tmp, "slow", "configs/paper.yaml", "scenes/mixed50.yaml", sets);
  ASSERT_EQ(ideal.status, 0) << ideal.err;
  ASSERT_EQ(slow.status, 0) << slow.err;
  const double bytes = slow.stats["memory"]["bytes_read"].get<double>();
  const double transfer = bytes / 0.5;
  const double cycles = slow.stats["cycles"].get<double>();
  const double per_ray_ideal = ideal.stats["cycles_per_ray"].get<double>();
  EXPECT_GE(cycles, transfer);
  EXPECT_LE(cycles, transfer + 40 + 2 * per_ray_ideal);
  EXPECT_GT(slow.stats["memory"]["bandwidth_utilisation"].get<double>(), 0.95);
  EXPECT_EQ(slow.stats["bottleneck"]["block"], "memory bandwidth");
  EXPECT_EQ(slow.results, ideal.results);
}

// Object-stationary with a batch of R rays reads each record once per R rays, and MTR2 and the
// ROM work once per object and batch.
TEST(MemorySystem, ObjectStationaryDividesTrafficAndMatrixWorkByTheBatch) {
  TempDir tmp;
  // mixed50 has 3072 rays: batches of 16 divide them. At half a byte a cycle the run is
  // memory-bound, so reuse makes it faster too (with ample bandwidth it need not: a lane then
  // works its object for every ray of the batch in a row, and the lanes' imbalance shows).
  std::vector<std::string> dram = {"memory.kind=dram", "memory.bandwidth=0.5"};
  const RunResult one = run(tmp, "one", "configs/default.yaml", "scenes/mixed50.yaml", dram);
  dram.push_back("dataflow.kind=object_stationary");
  dram.push_back("dataflow.ray_batch=16");
  const RunResult batch = run(tmp, "batch", "configs/default.yaml", "scenes/mixed50.yaml", dram);
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(batch.status, 0) << batch.err;
  EXPECT_EQ(batch.stats["memory"]["requests"].get<std::uint64_t>() * 16,
            one.stats["memory"]["requests"].get<std::uint64_t>());
  EXPECT_EQ(batch.stats["memory"]["passes"], 3072 / 16);
  EXPECT_EQ(batch.stats["blocks"]["top.rom"]["reads"].get<std::uint64_t>() * 16,
            one.stats["blocks"]["top.rom"]["reads"].get<std::uint64_t>());
  EXPECT_EQ(batch.results, one.results);
  EXPECT_LT(batch.stats["cycles"].get<double>(), one.stats["cycles"].get<double>());
}

TEST(MemorySystem, TheMemoryTraceListsEveryRequestInDramsysFormat) {
  TempDir tmp;
  const std::string trace = (tmp / "mem.stl").string();
  const RunResult r = run(tmp, "r", "configs/paper.yaml", "scenes/faces36.yaml",
                          {"memory.kind=dram", "memory.burst=32"}, {"--memory-trace", trace});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = slurp(trace);
  const std::regex line("([0-9]+):\tread\t0x([0-9a-f]+)\n");
  std::size_t n = 0;
  unsigned long long last = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator();
       ++it, ++n) {
    const unsigned long long cycle = std::stoull((*it)[1]);
    EXPECT_GE(cycle, last);  // in issue order
    last = cycle;
    EXPECT_EQ(std::stoull((*it)[2], nullptr, 16) % 32, 0u);  // burst-aligned
  }
  EXPECT_EQ(n, r.stats["memory"]["requests"].get<std::size_t>());
  EXPECT_GT(n, 0u);
}

TEST(MemorySystem, AStorageFormatRoundsWhatTheDatapathReadsAndTheErrorReportShowsIt) {
  TempDir tmp;
  const RunResult exact = run(tmp, "exact", "configs/paper.yaml", "scenes/mixed50.yaml", {});
  const RunResult fp16 =
      run(tmp, "fp16", "configs/paper.yaml", "scenes/mixed50.yaml", {"memory.record_format=fp16"});
  ASSERT_EQ(exact.status, 0) << exact.err;
  ASSERT_EQ(fp16.status, 0) << fp16.err;
  EXPECT_EQ(fp16.stats["scoreboard"]["mismatches"], 0);  // the reference model reads it so too
  EXPECT_NE(fp16.results, exact.results);
  EXPECT_GT(fp16.stats["error"]["total"]["t_rel_max"].get<double>(),
            exact.stats["error"]["total"]["t_rel_max"].get<double>());
  EXPECT_EQ(fp16.stats["memory"]["record_bits"]["position"], 48);
}

TEST(MemorySystem, BadMemorySettingsAreRefusedWithTheirLine) {
  TempDir tmp;
  RunResult r =
      run(tmp, "a", "configs/paper.yaml", "scenes/cube.yaml", {}, {"--memory-trace", "x"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--memory-trace needs memory.kind: dram"), std::string::npos) << r.err;
  r = run(tmp, "b", "configs/paper.yaml", "scenes/faces36.yaml",
          {"memory.kind=dram", "memory.buffer=64", "memory.geometry=owned"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("error: --set memory.buffer=64: memory.buffer 64 holds 1 bursts"),
            std::string::npos)
      << r.err;
  r = run(tmp, "d", "configs/paper.yaml", "scenes/cube.yaml", {"dataflow.kind=batched"});
  EXPECT_EQ(r.status, 2);
  r = run(tmp, "e", "configs/paper.yaml", "scenes/cube.yaml", {"memory.bandwidth=0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("memory.bandwidth must be > 0"), std::string::npos) << r.err;
}

TEST(MemorySystem, APresetGivesItsBandwidthAtTheClock) {
  TempDir tmp;
  const RunResult r = run(tmp, "a", "configs/paper.yaml", "scenes/cube.yaml",
                          {"memory.kind=dram", "memory.preset=ddr4_3200", "clock_period_ns=2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_DOUBLE_EQ(r.stats["config"]["memory"]["bandwidth"].get<double>(), 51.2);
  EXPECT_EQ(r.stats["config"]["memory"]["channels"], 1);
}

}  // namespace
}  // namespace raycross::tb
