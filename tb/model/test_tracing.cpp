// VCD tracing end to end: the trace file is checked before the run and appears whole or not at
// all, its time axis is cycles x clock_period_ns (which changes nothing else), it ends with its
// window, every signal is named by its block, indices are signed, and what cannot be traced is
// said on stderr and in stats.json.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli_util.h"
#include "model/top.h"

namespace raycross {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using tb::Outcome;
using tb::run_raycross;
using tb::source_path;
using tb::TempDir;

// A VCD as the tracer writes it: one declaration, time stamp or value change per line.
struct Vcd {
  struct Var {
    std::string scope, leaf, type;
    int width = 0;
    std::string full() const { return scope + "." + leaf; }
  };
  std::string timescale;
  std::vector<std::string> ids;  // in declaration order
  std::map<std::string, Var> vars;
  std::map<std::string, std::string> dumped;  // id -> value at $dumpvars
  std::uint64_t first_stamp = 0, last_stamp = 0, last_change = 0;
  bool has_dump = false;

  const Var* find(const std::string& full) const {
    for (const auto& [id, v] : vars)
      if (v.full() == full) return &v;
    return nullptr;
  }
  std::string id_of(const std::string& full) const {
    for (const auto& [id, v] : vars)
      if (v.full() == full) return id;
    return "";
  }
};

Vcd parse_vcd(const std::string& text) {
  Vcd vcd;
  std::vector<std::string> scopes;
  std::istringstream lines(text);
  std::string line;
  bool in_dump = false, stamped = false;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string w;
    words >> w;
    if (w.empty()) continue;
    if (w == "$scope") {
      std::string kind, name;
      words >> kind >> name;
      scopes.push_back(name);
    } else if (w == "$upscope") {
      scopes.pop_back();
    } else if (w == "$var") {
      Vcd::Var v;
      std::string id;
      words >> v.type >> v.width >> id >> v.leaf;
      for (std::size_t i = 0; i < scopes.size(); ++i) v.scope += (i ? "." : "") + scopes[i];
      vcd.ids.push_back(id);
      vcd.vars[id] = v;
    } else if (w == "$timescale") {
      std::string unit;
      words >> w >> unit;
      vcd.timescale = w + " " + unit;
    } else if (w == "$dumpvars") {
      in_dump = vcd.has_dump = true;
    } else if (w == "$end") {
      in_dump = false;
    } else if (w[0] == '#') {
      vcd.last_stamp = std::stoull(w.substr(1));
      if (!stamped) vcd.first_stamp = vcd.last_stamp;
      stamped = true;
    } else if (w[0] != '$') {
      std::string value, id;
      if (w[0] == 'b' || w[0] == 'r') {
        value = w;
        words >> id;
      } else {
        value = w.substr(0, 1);
        id = w.substr(1);
      }
      if (in_dump) vcd.dumped[id] = value;
      vcd.last_change = vcd.last_stamp;
    }
  }
  return vcd;
}

// A VCD integer's value: two's complement over the declared width.
std::int64_t signed_value(const std::string& bits) {
  EXPECT_EQ(bits[0], 'b');
  std::uint64_t v = 0;
  for (std::size_t i = 1; i < bits.size(); ++i) v = (v << 1) | (bits[i] == '1' ? 1 : 0);
  return static_cast<std::int64_t>(v);
}

std::vector<std::string> run_args(const std::string& config, const std::string& scene,
                                  const fs::path& out, std::vector<std::string> more = {}) {
  std::vector<std::string> args = {"run", "--config", config,      "--scene",
                                   scene, "--out",    out.string()};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

std::vector<std::string> cube_args(const fs::path& out, std::vector<std::string> more = {}) {
  return run_args(source_path("configs/default.yaml"), source_path("scenes/cube.yaml"), out,
                  std::move(more));
}

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

void expect_refused(const Outcome& o, const fs::path& out, const std::string& prefix) {
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_EQ(o.err.rfind(prefix, 0), 0u) << o.err;
  EXPECT_EQ(o.out, "");  // refused before the run: nothing printed, nothing written
  EXPECT_FALSE(fs::exists(out / "results.csv"));
  EXPECT_FALSE(fs::exists(out / "stats.json"));
}

// ---- the trace file ------------------------------------------------------------------------

TEST(TraceFile, AMissingFolderIsRefusedBeforeTheRun) {
  TempDir tmp;
  // Used to die of SIGFPE with no message.
  expect_refused(run_raycross(cube_args(tmp / "out", {"--vcd", "/nonexistent/t.vcd"}), tmp),
                 tmp / "out",
                 "error: /nonexistent/t.vcd: cannot write the trace: folder /nonexistent does "
                 "not exist\n");
  const std::string in_out = (tmp / "out" / "missing" / "t.vcd").string();
  expect_refused(run_raycross(cube_args(tmp / "out", {"--set", "trace.enabled=true", "--set",
                                                      "trace.file=missing/t.vcd"}),
                              tmp),
                 tmp / "out", "error: " + in_out + ": cannot write the trace: folder ");
}

TEST(TraceFile, AFolderIsRefusedBeforeTheRun) {
  TempDir tmp;
  fs::create_directories(tmp / "wave");
  // Used to exit 0 with no trace.
  expect_refused(run_raycross(cube_args(tmp / "out", {"--vcd", (tmp / "wave").string()}), tmp),
                 tmp / "out", "error: " + (tmp / "wave").string() + ": is a folder");
  EXPECT_TRUE(fs::is_directory(tmp / "wave"));
  EXPECT_TRUE(fs::is_empty(tmp / "wave"));
}

TEST(TraceFile, OnlyTheFinishedTraceIsLeftUnderItsName) {
  TempDir tmp;
  const Outcome o = run_raycross(cube_args(tmp / "out", {"--set", "trace.enabled=true"}), tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(files_in(tmp / "out"),
            (std::set<std::string>{"results.csv", "stats.json", "trace.vcd"}));
  EXPECT_TRUE(parse_vcd(tb::slurp(tmp / "out" / "trace.vcd")).has_dump);
}

TEST(TraceFile, AFailingRunLeavesNoTrace) {
  TempDir tmp;
  // results.csv cannot be written: the run fails after the simulation, with the trace complete.
  fs::create_directories(tmp / "out" / "results.csv.partial");
  const Outcome o = run_raycross(cube_args(tmp / "out", {"--set", "trace.enabled=true"}), tmp);
  EXPECT_EQ(o.status, 3) << o.err;
  EXPECT_FALSE(fs::exists(tmp / "out" / "trace.vcd"));
  EXPECT_FALSE(fs::exists(tmp / "out" / "trace.vcd.partial"));
}

TEST(TraceFile, IsWrittenUnderATemporaryNameUntilPublished) {
  TempDir tmp;
  const Config config = load_config(source_path("configs/default.yaml"));
  const Scene scene = load_scene(source_path("scenes/cube.yaml"));
  const fs::path vcd = tmp / "t.vcd";
  Top top("top", config, scene, TopOptions{vcd.string()});
  // A kill at any point before publish_trace() leaves only the temporary file.
  EXPECT_TRUE(fs::exists(tmp / "t.vcd.partial"));
  EXPECT_FALSE(fs::exists(vcd));
  top.simulate();
  EXPECT_FALSE(fs::exists(vcd));
  top.publish_trace();
  EXPECT_TRUE(fs::exists(vcd));
  EXPECT_FALSE(fs::exists(tmp / "t.vcd.partial"));
}

TEST(TraceFile, AKilledRunLeavesNoFileUnderTheFinalName) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  // A traced run of some seconds: mixed50 on one lane, a clock edge in the VCD every cycle.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(RAYCROSS_BINARY, RAYCROSS_BINARY, "run", "--config",
          source_path("configs/default.yaml").c_str(), "--scene",
          source_path("scenes/mixed50.yaml").c_str(), "--out", out.c_str(), "--set",
          "trace.enabled=true", "--set", "trace.lanes=[0]", "--set", "kpr=1", "--set",
          "trace.end_cycle=20000000", static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(out / "trace.vcd.partial") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // into the simulation
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed";
  EXPECT_FALSE(fs::exists(out / "trace.vcd"));
  EXPECT_FALSE(fs::exists(out / "results.csv"));
}

// ---- the time axis and the window ----------------------------------------------------------

std::uint64_t cycles_of(const fs::path& out) {
  return json::parse(tb::slurp(out / "stats.json"))["cycles"].get<std::uint64_t>();
}

TEST(TracePeriod, CyclesDoNotDependOnTheClockPeriod) {
  TempDir tmp;
  // Were 713, 599, 127 and 1: the kernel ran on the period and overflowed.
  for (const char* period : {"1", "3e13", "1e14", "1e16"}) {
    const fs::path out = tmp / (std::string("p") + period);
    const Outcome o =
        run_raycross(cube_args(out, {"--set", std::string("clock_period_ns=") + period}), tmp);
    ASSERT_EQ(o.status, 0) << o.err;
    EXPECT_EQ(cycles_of(out), 713u) << period;
  }
}

TEST(TracePeriod, ALongPeriodScalesOnlyTheTimeAxis) {
  TempDir tmp;
  // 1e15 ns = 1e18 ps a cycle: cycle 10's end, 1.1e19 ps, still fits the 64-bit axis. Hung.
  const Outcome o = run_raycross(
      cube_args(tmp / "out", {"--set", "clock_period_ns=1e15", "--vcd", (tmp / "t.vcd").string(),
                              "--set", "trace.end_cycle=10"}),
      tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(cycles_of(tmp / "out"), 713u);
  const Vcd vcd = parse_vcd(tb::slurp(tmp / "t.vcd"));
  EXPECT_EQ(vcd.timescale, "1 ps");
  EXPECT_EQ(vcd.last_stamp, 11000000000000000000ull);
}

TEST(TracePeriod, APeriodTheTraceCannotHoldIsRefused) {
  TempDir tmp;
  // An open window needs the run's upper bound (1523 cycles for the cube): 1e15 ns is too long.
  expect_refused(run_raycross(cube_args(tmp / "out", {"--set", "clock_period_ns=1e15", "--set",
                                                      "trace.enabled=true"}),
                              tmp),
                 tmp / "out",
                 "error: --set clock_period_ns=1e15: clock_period_ns = 1e+15 (1000000000000000000 "
                 "ps a cycle) is too long");
  // Two cycles of 1e19 ps do not fit.
  expect_refused(
      run_raycross(cube_args(tmp / "out", {"--set", "clock_period_ns=1e16", "--set",
                                           "trace.enabled=true", "--set", "trace.end_cycle=1"}),
                   tmp),
      tmp / "out", "error: --set clock_period_ns=1e16: clock_period_ns = 1e+16");
  // Not even one cycle.
  expect_refused(
      run_raycross(
          cube_args(tmp / "out", {"--set", "clock_period_ns=1e17", "--set", "trace.enabled=true"}),
          tmp),
      tmp / "out", "error: --set clock_period_ns=1e17: clock_period_ns = 1e+17 is too long");
  EXPECT_FALSE(fs::exists(tmp / "out" / "trace.vcd.partial"));
  // Written in a file, the refusal names its line.
  tb::write_file(tmp / "c.yaml", "kpr: 8\nclock_period_ns: 1e17\ntrace: {enabled: true}\n");
  const Outcome o = run_raycross({"run", "--config", (tmp / "c.yaml").string(), "--scene",
                                  source_path("scenes/cube.yaml"), "--out", (tmp / "out").string()},
                                 tmp);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("error: " + (tmp / "c.yaml").string() + ":2: clock_period_ns = 1e+17"),
            std::string::npos)
      << o.err;
}

TEST(TracePeriod, TheRunBoundOfTheCube) {
  // The bound the refusal above rests on (test_system checks it against every shipped run).
  const Config config = load_config(source_path("configs/default.yaml"));
  const Scene scene = load_scene(source_path("scenes/cube.yaml"));
  Top top("top", config, scene);
  top.simulate();
  EXPECT_EQ(top.outcomes().last_cycle, 713u);
  EXPECT_EQ(run_cycle_bound(top.context()), 1523u);
}

Vcd traced_cube(const TempDir& tmp, std::vector<std::string> more, Outcome* outcome = nullptr) {
  more.insert(more.end(), {"--vcd", (tmp / "t.vcd").string()});
  const Outcome o = run_raycross(cube_args(tmp / "out", more), tmp);
  EXPECT_EQ(o.status, 0) << o.err;
  if (outcome) *outcome = o;
  return parse_vcd(tb::slurp(tmp / "t.vcd"));
}

TEST(TraceWindow, TheVcdEndsWithTheWindow) {
  TempDir tmp;
  // Ended at the run's end (713000) whatever the window.
  Vcd vcd = traced_cube(tmp, {"--set", "trace.end_cycle=300"});
  EXPECT_EQ(vcd.first_stamp, 0u);
  EXPECT_EQ(vcd.last_stamp, 301000u);   // the end of cycle 300
  EXPECT_EQ(vcd.last_change, 300500u);  // its falling clock edge
  vcd = traced_cube(tmp, {"--set", "trace.start_cycle=100", "--set", "trace.end_cycle=300", "--set",
                          "clock_period_ns=2.5"});
  EXPECT_EQ(vcd.first_stamp, 100u * 2500u);
  EXPECT_EQ(vcd.last_stamp, 301u * 2500u);
  // A window past the run's end, or none: the VCD ends with the run.
  vcd = traced_cube(tmp, {"--set", "trace.end_cycle=3000"});
  EXPECT_EQ(vcd.last_stamp, 713000u);
  vcd = traced_cube(tmp, {});
  EXPECT_EQ(vcd.last_stamp, 713000u);
  EXPECT_EQ(vcd.last_change, 713000u);  // the last ray's result
}

TEST(TraceWindow, AWindowAfterTheRunIsAWarning) {
  TempDir tmp;
  Outcome o;
  const Vcd vcd =
      traced_cube(tmp, {"--set", "trace.start_cycle=5000", "--set", "trace.lanes=1"}, &o);
  EXPECT_FALSE(vcd.has_dump);
  const std::string warning =
      "the trace window starts at cycle 5000, but the run ended at cycle 713: the trace holds "
      "none of the run";
  EXPECT_NE(o.err.find("warning: " + warning + "\n"), std::string::npos) << o.err;
  const json s = json::parse(tb::slurp(tmp / "out" / "stats.json"));
  EXPECT_EQ(s["trace"]["recorded"], false);
  EXPECT_EQ(s["trace"]["warnings"], json::array({warning}));
}

TEST(TraceLanes, LanesThatAreNotBuiltAreAWarning) {
  TempDir tmp;
  Outcome o;
  // The cube needs one lane of kpr 8.
  const Vcd vcd = traced_cube(tmp, {"--set", "trace.lanes=[0, 3]"}, &o);
  const std::string warning =
      "trace.lanes: lane 3 is not built (this run builds 1 lane, for 1 object; --no-prune builds "
      "all 8), so it is not traced";
  EXPECT_NE(o.err.find("warning: " + warning + "\n"), std::string::npos) << o.err;
  const json s = json::parse(tb::slurp(tmp / "out" / "stats.json"));
  EXPECT_EQ(s["trace"]["lanes"], json::array({0}));
  EXPECT_EQ(s["trace"]["lanes_not_built"], json::array({3}));
  EXPECT_EQ(s["trace"]["warnings"], json::array({warning}));
  EXPECT_NE(vcd.find("top.cross.lane_0.cr.busy"), nullptr);
  EXPECT_EQ(vcd.find("top.cross.lane_3.cr.busy"), nullptr);
}

// ---- names and values ----------------------------------------------------------------------

Vcd traced_mixed50(const TempDir& tmp, std::vector<std::string> more = {}) {
  more.insert(more.end(), {"--vcd", (tmp / "m.vcd").string(), "--set", "trace.end_cycle=2000"});
  const Outcome o = run_raycross(run_args(source_path("configs/default.yaml"),
                                          source_path("scenes/mixed50.yaml"), tmp / "out", more),
                                 tmp);
  EXPECT_EQ(o.status, 0) << o.err;
  return parse_vcd(tb::slurp(tmp / "m.vcd"));
}

TEST(TraceNames, EverySignalIsUniqueAndSitsInItsBlock) {
  TempDir tmp;
  const Vcd vcd = traced_mixed50(tmp, {"--no-prune"});
  const std::set<std::string> blocks = {
      "rom", "distributor", "comparator",  "mtr2",           "to",
      "cr",  "job_fifo",    "matrix_fifo", "local_ray_fifo", "result_fifo"};
  std::set<std::string> names;
  std::map<std::string, int> busy_per_lane;
  for (const std::string& id : vcd.ids) {
    const Vcd::Var& v = vcd.vars.at(id);
    EXPECT_TRUE(names.insert(v.full()).second) << v.full() << " twice";
    if (v.full() == "top.clk") continue;
    const std::string block = v.scope.substr(v.scope.rfind('.') + 1);
    EXPECT_TRUE(blocks.count(block)) << v.full() << " is not in a block's scope";
    if (v.scope.rfind("top.cross.lane_", 0) == 0) {
      // top.cross.lane_N.BLOCK.leaf
      const std::string lane = v.scope.substr(0, v.scope.rfind('.'));
      EXPECT_EQ(lane.find('.', std::string("top.cross.").size()), std::string::npos) << v.full();
      if (v.leaf == "busy") ++busy_per_lane[lane];
    }
  }
  ASSERT_EQ(busy_per_lane.size(), 8u);
  for (const auto& [lane, n] : busy_per_lane) EXPECT_EQ(n, 3) << lane;  // MTR2, TO and CR
  EXPECT_EQ(names.size(), 1 + 3 + 4 + 8 * (3 * 2 + 4));
}

// The saved view as GTKWave 3.3.118 reads it (checked by opening it): a wire vector is named
// with its range, an integer without one; a label is shown only from its last dot on, so labels
// name the lane and block with spaces (lane0 mtr2 busy); and there is no zoom line, so the
// documented command's initial zoom fit shows the whole window.
TEST(TraceNames, TheSavedViewLabelsEveryTraceWithItsBlock) {
  TempDir tmp;
  const Vcd vcd = traced_mixed50(tmp);
  std::istringstream gtkw(tb::slurp(source_path("docs/raycross.gtkw")));
  std::string line;
  std::set<std::string> labels;
  std::size_t traces = 0;
  while (std::getline(gtkw, line)) {
    EXPECT_NE(line[0], '*') << "a fixed zoom: " << line;
    if (line.empty() || line[0] == '[' || line[0] == '@' || line[0] == '-' || line[0] == '*')
      continue;
    ASSERT_EQ(line.rfind("+{", 0), 0u) << "unlabelled: " << line;
    const std::size_t close = line.find("} ");
    ASSERT_NE(close, std::string::npos) << line;
    const std::string label = line.substr(2, close - 2);
    std::string path = line.substr(close + 2);
    const std::size_t range = path.find('[');
    if (range != std::string::npos) path = path.substr(0, range);
    const Vcd::Var* v = vcd.find(path);
    ASSERT_NE(v, nullptr) << path << " is not in the VCD";
    EXPECT_TRUE(labels.insert(label).second) << label << " twice";
    EXPECT_EQ(label.find('.'), std::string::npos) << label << ": GTKWave would show only its tail";
    ++traces;
    if (v->type == "wire" && v->width > 1) {
      ASSERT_NE(range, std::string::npos) << line;
      EXPECT_EQ(line.substr(line.find('[')), "[" + std::to_string(v->width - 1) + ":0]") << line;
    } else {
      EXPECT_EQ(range, std::string::npos) << line << ": GTKWave names this without a range";
    }
    if (path == "top.clk") {
      EXPECT_EQ(label, "clk");
      continue;
    }
    // The label names the block: "lane0 mtr2 busy" for top.cross.lane_0.mtr2.busy.
    const std::string block = v->scope.substr(v->scope.rfind('.') + 1) + " " + v->leaf;
    if (v->scope.rfind("top.cross.lane_", 0) == 0) {
      const std::string n = v->scope.substr(15, v->scope.find('.', 15) - 15);
      EXPECT_EQ(label, "lane" + n + " " + block);
    } else {
      EXPECT_EQ(label, block);
    }
  }
  EXPECT_EQ(traces, 8u + 2 * 10);
}

TEST(TraceValues, IndicesAreSignedAndNoneIsMinusOne) {
  TempDir tmp;
  const Vcd vcd = traced_mixed50(tmp);
  // Was a 64-bit wire: 18446744073709551615.
  for (const char* name : {"top.cross.comparator.best_object", "top.cross.comparator.group",
                           "top.cross.distributor.group", "top.cross.distributor.object",
                           "top.cross.lane_0.cr.object"}) {
    const Vcd::Var* v = vcd.find(name);
    ASSERT_NE(v, nullptr) << name;
    EXPECT_EQ(v->type, "integer") << name;
    EXPECT_EQ(v->width, 64) << name;
    // Nothing yet at cycle 0.
    EXPECT_EQ(signed_value(vcd.dumped.at(vcd.id_of(name))), -1) << name;
  }
  EXPECT_EQ(vcd.vars.at(vcd.id_of("top.cross.comparator.best_t")).type, "real");
}

}  // namespace
}  // namespace raycross
