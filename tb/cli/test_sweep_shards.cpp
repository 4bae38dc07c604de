// `raycross sweep` across machines: shards that merge into the single-machine sweep, and the
// Slurm job array script.
#include <sys/types.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "common/cli_util.h"
#include "common/sweep_util.h"

namespace raycross {
namespace {

namespace fs = std::filesystem;
using tb::finished_points;
using tb::Outcome;
using tb::read_csv;
using tb::Row;
using tb::run_raycross;
using tb::source_path;
using tb::start_raycross;
using tb::sweep_args;
using tb::TempDir;
using tb::wait_status;
using tb::without_wall;
using tb::write_sweep;

TEST(Sweep, ShardsMergeIntoTheSingleMachineSweep) {
  TempDir tmp;
  const fs::path sweep =
      write_sweep(tmp,
                  "grid:\n  kpr: [1, 2, 3]\n  cr.timing: [sequential, pipelined]\n"
                  "points:\n  - {fifo.depth: 3}\n");
  const fs::path all = tmp / "all";
  ASSERT_EQ(run_raycross(sweep_args(sweep, all), tmp).status, 0);

  std::vector<pid_t> pids;
  for (int i = 0; i < 3; ++i)
    pids.push_back(start_raycross(sweep_args(sweep, tmp / ("shard_" + std::to_string(i)),
                                             {"--shard", std::to_string(i) + "/3", "--jobs", "1"}),
                                  tmp, "shard" + std::to_string(i)));
  for (pid_t pid : pids) EXPECT_EQ(wait_status(pid), 0);
  const std::vector<Row> single = read_csv(all / "sweep.csv");
  ASSERT_EQ(single.size(), 8u);
  for (int i = 0; i < 3; ++i) {
    // A shard holds the points whose index is i mod 3.
    const std::vector<Row> part = read_csv(tmp / ("shard_" + std::to_string(i)) / "sweep.csv");
    std::vector<Row> expected = {single[0]};
    for (std::size_t k = static_cast<std::size_t>(i); k + 1 < single.size(); k += 3)
      expected.push_back(single[k + 1]);
    EXPECT_EQ(without_wall(part), without_wall(expected)) << i;
  }

  const fs::path merged = tmp / "merged";
  const Outcome m =
      run_raycross({"sweep", "--merge", (tmp / "shard_0").string(), (tmp / "shard_1").string(),
                    (tmp / "shard_2").string(), "--out", merged.string()},
                   tmp);
  ASSERT_EQ(m.status, 0) << m.err << m.out;
  EXPECT_EQ(without_wall(read_csv(merged / "sweep.csv")), without_wall(single));
  EXPECT_EQ(finished_points(merged).size(), 7u);
  // The merged directory is a whole sweep: running the sweep there has nothing left to do.
  const Outcome resume = run_raycross(sweep_args(sweep, merged), tmp);
  EXPECT_EQ(resume.status, 0) << resume.err;
  EXPECT_NE(resume.out.find("run 0, skipped 7"), std::string::npos) << resume.out;

  // A missing shard leaves points unfinished: reported, exit 3.
  const Outcome partial =
      run_raycross({"sweep", sweep.string(), "--merge", (tmp / "shard_0").string(),
                    (tmp / "shard_2").string(), "--out", (tmp / "partial").string()},
                   tmp);
  EXPECT_EQ(partial.status, 3);
  EXPECT_NE(partial.err.find("2 points are not finished"), std::string::npos) << partial.err;
  EXPECT_EQ(read_csv(tmp / "partial/sweep.csv").size(), 6u);  // shard 1 held points 1 and 4

  // Shards of another sweep do not merge.
  const fs::path other =
      write_sweep(tmp, "grid: {kpr: [5]}\n", source_path("scenes/cube.yaml"), "other.yaml");
  ASSERT_EQ(run_raycross(sweep_args(other, tmp / "other"), tmp).status, 0);
  const Outcome bad = run_raycross({"sweep", "--merge", (tmp / "shard_0").string(),
                                    (tmp / "other").string(), "--out", (tmp / "bad").string()},
                                   tmp);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("different sweep"), std::string::npos) << bad.err;
}

TEST(Sweep, EmitSlurmWritesAJobArrayScriptAndRunsNothing) {
  TempDir tmp;
  const fs::path sweep = write_sweep(tmp, "grid: {kpr: [1, 2, 3, 4, 5]}\n");
  const fs::path out = tmp / "out", script = tmp / "job.sh";
  const Outcome o = run_raycross(
      sweep_args(sweep, out, {"--shard", "0/3", "--emit-slurm", script.string()}), tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_FALSE(fs::exists(out / "points"));
  const std::string text = tb::slurp(script);
  const std::string self = fs::canonical(RAYCROSS_BINARY).string();
  EXPECT_EQ(text.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(text.find("\n#SBATCH --array=0-2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nexec " + self + " sweep " + fs::absolute(sweep).string() + " --out " +
                      out.string() +
                      "/shard_${SLURM_ARRAY_TASK_ID} --shard "
                      "${SLURM_ARRAY_TASK_ID}/3 --jobs ${SLURM_CPUS_PER_TASK:-1}\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("#   " + self + " sweep " + fs::absolute(sweep).string() + " --out " +
                      out.string() + " --merge " + out.string() + "/shard_0 " + out.string() +
                      "/shard_1 " + out.string() + "/shard_2\n"),
            std::string::npos)
      << text;
  // Every #SBATCH line comes before the first command (sbatch stops reading at it).
  EXPECT_LT(text.rfind("#SBATCH"), text.find("\nset -euo pipefail"));
  EXPECT_TRUE(fs::status(script).permissions() != fs::perms::none &&
              (fs::status(script).permissions() & fs::perms::owner_exec) != fs::perms::none);
  EXPECT_EQ(std::system(("bash -n " + tb::quote(script.string())).c_str()), 0);

  // Without --shard: --slices N, 4 by default.
  ASSERT_EQ(run_raycross(sweep_args(sweep, out, {"--emit-slurm", script.string()}), tmp).status, 0);
  EXPECT_NE(tb::slurp(script).find("#SBATCH --array=0-3\n"), std::string::npos);
  ASSERT_EQ(
      run_raycross(sweep_args(sweep, out, {"--emit-slurm", script.string(), "--slices", "2"}), tmp)
          .status,
      0);
  EXPECT_NE(tb::slurp(script).find("#SBATCH --array=0-1\n"), std::string::npos);
  EXPECT_NE(tb::slurp(script).find("--shard ${SLURM_ARRAY_TASK_ID}/2 "), std::string::npos);
  // The array covers all shards: --shard must name shard 0.
  EXPECT_EQ(
      run_raycross(sweep_args(sweep, out, {"--shard", "1/3", "--emit-slurm", script.string()}), tmp)
          .status,
      2);
}

}  // namespace
}  // namespace raycross
