// `raycross diff`: a hand-made pair of runs, one ray differing in each way, counted and written
// as worked out by hand; identical runs; two real runs; and every kind of bad input.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/cli_util.h"

namespace raycross {
namespace {

using tb::Outcome;
using tb::run_raycross;
using tb::source_path;
using tb::TempDir;

const char* const kHeader = "ray,hit,object,face,t,hits\n";

// Ray 0 the same; 1 hit only in B; 2 hit only in A; 3 another object; 4 another face; 5 another
// t alone; 6 the same miss; 7 another count of objects crossed alone.
const char* const kResultsA =
    "0,1,3,2,10.5,1\n1,0,-1,-1,,0\n2,1,4,0,7.25,2\n3,1,4,1,8,1\n4,1,5,2,9,1\n5,1,6,3,12.5,2\n"
    "6,0,-1,-1,,0\n7,1,1,1,3,1\n";
const char* const kResultsB =
    "0,1,3,2,10.5,1\n1,1,2,0,4.5,1\n2,0,-1,-1,,0\n3,1,5,1,8,1\n4,1,5,3,9,1\n5,1,6,3,12.75,2\n"
    "6,0,-1,-1,,0\n7,1,1,1,3.0,2\n";
// Compared: cycles, rays, blocks.x.busy, lanes[0].lane, lanes[0].busy, hit_disagree_rate and
// extra (7); differing: cycles, lanes[0].busy, hit_disagree_rate (null against 0.5) and extra
// (only in B). Times (*_seconds) and texts (config_file) are not compared.
const char* const kStatsA =
    R"({"cycles": 100, "rays": 8, "wall_seconds": 1.5, "config_file": "a.yaml",
        "blocks": {"x": {"busy": 5, "simulation_seconds": 1}}, "lanes": [{"lane": 0, "busy": 3}],
        "hit_disagree_rate": null})";
const char* const kStatsB =
    R"({"cycles": 120, "rays": 8, "wall_seconds": 9.0, "config_file": "b.yaml",
        "blocks": {"x": {"busy": 5.0, "simulation_seconds": 2}}, "lanes": [{"lane": 0, "busy": 4}],
        "hit_disagree_rate": 0.5, "extra": 1})";

void write_run(const tb::fs::path& dir, const std::string& results, const std::string& stats) {
  tb::fs::create_directories(dir);
  tb::write_file(dir / "results.csv", results);
  tb::write_file(dir / "stats.json", stats);
}

TEST(Diff, CountsTheHandMadePairAsWorkedOutByHand) {
  TempDir tmp;
  write_run(tmp / "a", std::string(kHeader) + kResultsA, kStatsA);
  write_run(tmp / "b", std::string(kHeader) + kResultsB, kStatsB);
  const Outcome o = run_raycross(
      {"diff", (tmp / "a").string(), (tmp / "b").string(), "--out", (tmp / "d.csv").string()}, tmp);
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_NE(o.out.find("  rays: 6 of 8 differ: 2 hit flips (1 hit only in A, 1 only in B), 1 "
                       "objects, 1 faces, 1 t alone, 1 crossing counts alone\n"),
            std::string::npos)
      << o.out;
  // Rays 0, 5 and 7 hit the same object and face in both; 5's t differs by 0.25 / 12.75.
  EXPECT_NE(o.out.find("  t: 1 of the 3 rays with the same object and face differ; largest "
                       "relative difference 0.0196\n"),
            std::string::npos)
      << o.out;
  EXPECT_NE(o.out.find("  stats: 4 of 7 numbers differ"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("    ray 1: A miss (hits 0); B object 2 face 0 t 4.5 (hits 1)\n"),
            std::string::npos)
      << o.out;
  EXPECT_NE(o.out.find("    hit_disagree_rate: null -> 0.5\n"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("    extra: (absent) -> 1\n"), std::string::npos) << o.out;
  EXPECT_EQ(tb::slurp(tmp / "d.csv"),
            "scope,key,field,a,b\n"
            "ray,1,hit,0,1\nray,1,object,-1,2\nray,1,face,-1,0\nray,1,t,,4.5\nray,1,hits,0,1\n"
            "ray,2,hit,1,0\nray,2,object,4,-1\nray,2,face,0,-1\nray,2,t,7.25,\nray,2,hits,2,0\n"
            "ray,3,object,4,5\nray,4,face,2,3\nray,5,t,12.5,12.75\nray,7,hits,1,2\n"
            "stat,cycles,,100,120\nstat,extra,,,1\nstat,hit_disagree_rate,,null,0.5\n"
            "stat,lanes[0].busy,,3,4\n");
}

TEST(Diff, ShowLimitsThePrintedRays) {
  TempDir tmp;
  write_run(tmp / "a", std::string(kHeader) + kResultsA, kStatsA);
  write_run(tmp / "b", std::string(kHeader) + kResultsB, kStatsB);
  const Outcome o =
      run_raycross({"diff", (tmp / "a").string(), (tmp / "b").string(), "--show", "2"}, tmp);
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.out.find("    ray 2: "), std::string::npos) << o.out;
  EXPECT_EQ(o.out.find("    ray 3: "), std::string::npos) << o.out;
}

TEST(Diff, SameResultsExitZeroWhateverTheTimes) {
  TempDir tmp;
  // t written another way (3 and 3.0) is the same number.
  write_run(tmp / "a", std::string(kHeader) + "0,1,1,1,3,1\n", R"({"wall_seconds": 1})");
  write_run(tmp / "b", std::string(kHeader) + "0,1,1,1,3.0,1\n", R"({"wall_seconds": 2})");
  const Outcome o = run_raycross(
      {"diff", (tmp / "a").string(), (tmp / "b").string(), "--out", (tmp / "d.csv").string()}, tmp);
  EXPECT_EQ(o.status, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("  rays: 0 of 1 differ"), std::string::npos) << o.out;
  EXPECT_EQ(tb::slurp(tmp / "d.csv"), "scope,key,field,a,b\n");
}

TEST(Diff, ARayOnlyOneRunHasDiffers) {
  TempDir tmp;
  write_run(tmp / "a", std::string(kHeader) + "0,0,-1,-1,,0\n", "{}");
  write_run(tmp / "b", std::string(kHeader) + "0,0,-1,-1,,0\n1,0,-1,-1,,0\n", "{}");
  const Outcome o = run_raycross({"diff", (tmp / "a").string(), (tmp / "b").string()}, tmp);
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.out.find("  rays: 1 of 2 differ"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find(", 1 rays only in B\n"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("    ray 1: A (no such ray); B miss (hits 0)\n"), std::string::npos)
      << o.out;
}

// Two real runs: fp64 against fp16 on the 50-object scene's 12 x 8 view differ as the files
// do, counted by hand here from their results.csv.
TEST(Diff, RealRunsDifferAsTheirFiles) {
  TempDir tmp;
  const std::vector<std::string> run = {"run",
                                        "--config",
                                        source_path("configs/default.yaml"),
                                        "--scene",
                                        source_path("scenes/mixed50.yaml"),
                                        "--scene-set",
                                        "camera.width=12",
                                        "--scene-set",
                                        "camera.height=8",
                                        "--set",
                                        "rom.ports=0"};
  std::vector<std::string> a = run, b = run;
  a.insert(a.end(), {"--out", (tmp / "a").string()});
  b.insert(b.end(), {"--out", (tmp / "b").string(), "--set", "arith.format=bf16"});
  ASSERT_EQ(run_raycross(a, tmp).status, 0);
  ASSERT_EQ(run_raycross(b, tmp).status, 0);
  const auto rows = [](const std::string& text) {
    std::vector<std::string> out;
    std::size_t start = text.find('\n') + 1;
    while (start < text.size()) {
      const std::size_t end = text.find('\n', start);
      out.push_back(text.substr(start, end - start));
      start = end + 1;
    }
    return out;
  };
  const std::vector<std::string> ra = rows(tb::slurp(tmp / "a" / "results.csv")),
                                 rb = rows(tb::slurp(tmp / "b" / "results.csv"));
  ASSERT_EQ(ra.size(), 96u);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) differ += ra[i] != rb[i] ? 1 : 0;
  ASSERT_GT(differ, 0u);
  const Outcome o = run_raycross({"diff", (tmp / "a").string(), (tmp / "b").string()}, tmp);
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_NE(o.out.find("  rays: " + std::to_string(differ) + " of 96 differ"), std::string::npos)
      << o.out;
  EXPECT_EQ(run_raycross({"diff", (tmp / "a").string(), (tmp / "a").string()}, tmp).status, 0);
}

TEST(Diff, BadInputIsAnErrorWithItsFileAndLine) {
  TempDir tmp;
  write_run(tmp / "good", std::string(kHeader) + "0,0,-1,-1,,0\n", "{}");
  const std::string good = (tmp / "good").string();
  struct Case {
    std::string results, stats, expected;  // expected after "error: DIR/"
  };
  const std::vector<Case> cases = {
      {"ray,hit,object,face,t\n", "{}", "results.csv:1: expected the header"},
      {"", "{}", "results.csv: empty; expected the header"},
      {std::string(kHeader) + "0,0,-1,-1,,0\n0,3,-1,-1,,0\n", "{}",
       "results.csv:3: ray 0 out of order: expected ray 1"},
      {std::string(kHeader) + "0,2,-1,-1,,0\n", "{}", "results.csv:2: hit must be 0 or 1, not '2'"},
      {std::string(kHeader) + "0,1,1,1\n", "{}", "results.csv:2: expected 6 fields"},
      {std::string(kHeader) + "0,1,1,1,x,1\n", "{}", "results.csv:2: t must be a number, not 'x'"},
      {std::string(kHeader) + "0,1,-1,1,2,1\n", "{}",
       "results.csv:2: a hit needs an object and a face"},
      {std::string(kHeader) + "0,0,2,-1,,0\n", "{}",
       "results.csv:2: a miss has object and face -1 and no t"},
      {std::string(kHeader) + "0,1,1,1,2,-3\n", "{}",
       "results.csv:2: hits must be an integer >= 0, not '-3'"},
      {std::string(kHeader) + "0,0,-1,-1,,0\n\n1,0,-1,-1,,0\n", "{}", "results.csv:3: empty line"},
      {std::string(kHeader), "{\n  \"cycles\": 1,\n  \"rays\" 2\n}",
       "stats.json:3: not valid JSON"},
      {std::string(kHeader), "[1, 2]", "stats.json:1: expected a JSON object"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const tb::fs::path bad = tmp / ("bad" + std::to_string(i));
    write_run(bad, cases[i].results, cases[i].stats);
    for (const bool bad_first : {true, false}) {
      const Outcome o =
          run_raycross({"diff", bad_first ? bad.string() : good, bad_first ? good : bad.string(),
                        "--out", (tmp / "d.csv").string()},
                       tmp);
      EXPECT_EQ(o.status, 2) << cases[i].expected;
      EXPECT_EQ(o.err.rfind("error: " + (bad / cases[i].expected).string(), 0), 0u)
          << cases[i].expected << "\n"
          << o.err;
      EXPECT_FALSE(tb::fs::exists(tmp / "d.csv"));
    }
  }
  const Outcome missing = run_raycross({"diff", good, (tmp / "none").string()}, tmp);
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, "error: " + (tmp / "none").string() +
                             ": not a directory (expected a `raycross run --out` directory)\n");
  tb::fs::create_directories(tmp / "empty");
  const Outcome no_results = run_raycross({"diff", good, (tmp / "empty").string()}, tmp);
  EXPECT_EQ(no_results.status, 2);
  EXPECT_EQ(no_results.err,
            "error: " + (tmp / "empty" / "results.csv").string() + ": cannot read the file\n");
}

}  // namespace
}  // namespace raycross
