// The command line's answers to bad input: folders and aliases in every input, unknown
// commands, --version, every command's --help, the set-up script's options, the stability
// catalogue from any folder, shortest numbers in scene tables, --strict-exact. Each case here
// once crashed or answered wrongly; the comment says how.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/cli_util.h"
#include "common/cube_prototype.h"

namespace raycross {
namespace {

using tb::Outcome;
using tb::run_raycross;
using tb::source_path;
using tb::TempDir;

const std::string& kCube = tb::kCubePrototype;

// ---- the command line -----------------------------------------------------------------------

TEST(CommandLine, FoldersGivenAsInputsAreErrors) {
  TempDir tmp;
  const std::string folder = tmp.path().string();
  const std::string config = source_path("configs/default.yaml");
  const std::string scene = source_path("scenes/cube.yaml");
  const std::vector<std::vector<std::string>> commands = {
      {"run", "--config", folder, "--scene", scene, "--out", (tmp / "o").string()},
      {"run", "--config", config, "--scene", folder, "--out", (tmp / "o").string()},
      {"stability", "--catalogue", folder},
      {"sweep", folder, "--out", (tmp / "o").string()},
      {"scene", "--scene", folder, "--out", (tmp / "o.csv").string()},
  };
  for (const auto& args : commands) {
    const Outcome o = run_raycross(args, tmp);
    EXPECT_EQ(o.status, 2) << args[0] << ": " << o.err;
    EXPECT_NE(o.err.find("error: " + folder + ": " + folder + " is a folder"), std::string::npos)
        << args[0] << ": " << o.err;
  }
  EXPECT_FALSE(tb::fs::exists(tmp / "o"));
}

TEST(CommandLine, AliasesInEveryInputAreErrors) {
  TempDir tmp;
  tb::write_file(tmp / "bad.yaml", "a: &a [*a]\n");
  const std::string bad = (tmp / "bad.yaml").string();
  const std::string config = source_path("configs/default.yaml");
  const std::string scene = source_path("scenes/cube.yaml");
  const std::string out = (tmp / "o").string();
  tb::write_file(tmp / "sweep.yaml", "config: &a [*a]\n");
  const std::vector<std::vector<std::string>> commands = {
      {"run", "--config", config, "--scene", bad, "--out", out},
      {"run", "--config", bad, "--scene", scene, "--out", out},
      {"run", "--config", config, "--scene", scene, "--out", out, "--set", "kpr=&a [*a]"},
      {"run", "--config", config, "--scene", scene, "--out", out, "--scene-set", "rays=&a [*a]"},
      {"sweep", (tmp / "sweep.yaml").string(), "--out", out},
  };
  for (const auto& args : commands) {
    const Outcome o = run_raycross(args, tmp);
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_EQ(o.err.rfind("error: ", 0), 0u) << o.err;
    EXPECT_NE(o.err.find("aliases"), std::string::npos) << o.err;
  }
  EXPECT_FALSE(tb::fs::exists(tmp / "o" / "results.csv"));
}

TEST(CommandLine, UnknownCommandIsNamed) {
  TempDir tmp;
  const Outcome o = run_raycross({"foo"}, tmp);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("error: unknown command 'foo'"), std::string::npos) << o.err;
}

TEST(CommandLine, VersionIsPrinted) {
  TempDir tmp;
  const Outcome o = run_raycross({"--version"}, tmp);
  EXPECT_EQ(o.status, 0);
  EXPECT_EQ(o.out, std::string("raycross ") + RAYCROSS_VERSION + "\n");
}

TEST(CommandLine, EveryCommandsHelpNamesItsOutputsAndExitCodes) {
  TempDir tmp;
  for (const std::string command : {"run", "sweep", "scene", "stability"}) {
    const Outcome o = run_raycross({command, "--help"}, tmp);
    EXPECT_EQ(o.status, 0) << command;
    EXPECT_NE(o.out.find("Exit status: 0 done; 2 invalid input"), std::string::npos) << command;
    EXPECT_NE(o.out.find("rite"), std::string::npos) << command << ": names no output";
  }
}

TEST(CommandLine, SetupHelpPrintsUsageAndBuildsNothing) {
  // --help once ran the whole build.
  TempDir tmp;
  const std::string script = tb::quote(source_path("tools/setup.sh"));
  const std::string log = tb::quote((tmp / "out.txt").string());
  EXPECT_EQ(WEXITSTATUS(std::system((script + " --help >" + log + " 2>&1").c_str())), 0);
  const std::string help = tb::slurp(tmp / "out.txt");
  EXPECT_EQ(help.rfind("usage: tools/setup.sh", 0), 0u) << help;
  EXPECT_EQ(help.find("ninja"), std::string::npos) << "it built:\n" << help;
  EXPECT_EQ(WEXITSTATUS(std::system((script + " --bogus >" + log + " 2>&1").c_str())), 2);
  EXPECT_NE(tb::slurp(tmp / "out.txt").find("error: unknown argument '--bogus'"),
            std::string::npos);
}

TEST(CommandLine, StabilityRunsFromAnyFolder) {
  // Was "cannot open scenes/stiff/cases.yaml" outside the repository root.
  TempDir tmp;
  const std::string cmd = "cd " + tb::quote(tmp.path().string()) + " && " +
                          tb::quote(RAYCROSS_BINARY) + " stability >out.txt 2>err.txt";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0) << tb::slurp(tmp / "err.txt");
  EXPECT_NE(tb::slurp(tmp / "out.txt").find("0 unexpected failures"), std::string::npos);
}

TEST(CommandLine, StabilityRunsFromAnExecutableCopiedElsewhere) {
  // Beside no repository, the executable falls back to the source tree it was built from.
  TempDir tmp;
  tb::fs::copy_file(RAYCROSS_BINARY, tmp / "raycross");
  const std::string cmd =
      "cd " + tb::quote(tmp.path().string()) + " && ./raycross stability >out.txt 2>err.txt";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0) << tb::slurp(tmp / "err.txt");
  EXPECT_NE(tb::slurp(tmp / "out.txt").find("0 unexpected failures"), std::string::npos);
}

TEST(CommandLine, SceneTablesUseTheShortestExactNumbers) {
  // 0.1 was written 0.10000000000000001.
  TempDir tmp;
  tb::write_file(tmp / "s.yaml", kCube +
                                     "objects:\n  - {prototype: cube, position: [0.1, 0, 10], "
                                     "angles: [0.3, 0, 0]}\n"
                                     "rays: [{origin: [0,0,0], direction: [0,0,1]}]\n");
  const Outcome o = run_raycross(
      {"scene", "--scene", (tmp / "s.yaml").string(), "--out", (tmp / "t.csv").string()}, tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(tb::slurp(tmp / "t.csv"), "prototype,x,y,z,psi,theta,gamma\ncube,0.1,0,10,0.3,0,0\n");
}

TEST(CommandLine, StrictExactFailsARunThatDisagreesWithTheExactReference) {
  // Objects far beyond a format's range ran with exit 0; only the summary said so.
  TempDir tmp;
  const std::vector<std::string> base = {"run",
                                         "--config",
                                         source_path("configs/default.yaml"),
                                         "--scene",
                                         source_path("scenes/stiff/far_face_on.yaml"),
                                         "--out",
                                         (tmp / "o").string(),
                                         "--strict-exact"};
  const Outcome exact = run_raycross(base, tmp);
  EXPECT_EQ(exact.status, 0) << exact.err;
  std::vector<std::string> fp16 = base;
  fp16.insert(fp16.end(), {"--set", "arith.format=fp16"});
  const Outcome reduced = run_raycross(fp16, tmp);
  EXPECT_EQ(reduced.status, 3) << reduced.err;
  EXPECT_NE(reduced.err.find("differ from the exact reference (--strict-exact)"), std::string::npos)
      << reduced.err;
  // The run itself finished: its outputs are there to look at.
  EXPECT_TRUE(tb::fs::exists(tmp / "o" / "stats.json"));
}

}  // namespace
}  // namespace raycross
