// `raycross sweep` run again: finished points are skipped, a different sweep is refused, a
// killed or interrupted sweep loses no finished point and resumes, a failing point is reported
// and retried.
#include <signal.h>
#include <sys/types.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/cli_util.h"
#include "common/sweep_util.h"

namespace raycross {
namespace {

namespace fs = std::filesystem;
using tb::column;
using tb::expected_header;
using tb::finished_points;
using tb::fnv1a64_hex;
using tb::Outcome;
using tb::parse_csv;
using tb::point_stats;
using tb::read_csv;
using tb::Row;
using tb::run_raycross;
using tb::source_path;
using tb::start_raycross;
using tb::sweep_args;
using tb::TempDir;
using tb::wait_for_points;
using tb::wait_status;
using tb::without_wall;
using tb::write_sweep;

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

}  // namespace
}  // namespace raycross
