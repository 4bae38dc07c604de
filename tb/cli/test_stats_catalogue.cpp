// stats.json against its catalogue (architecture/stats_catalogue.h): every key that runs of
// several kinds write is described, with a unit where it has one, and every key the catalogue
// describes is written by one of them (those marked as written only by some runs excepted).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "architecture/stats_catalogue.h"
#include "common/cli_util.h"
#include "input/config_schema.h"

namespace raycross::tb {
namespace {

// Leaves by path: a list of maps is walked element by element as `[]`; any other list, an
// empty one included, is a leaf.
void leaves(const nlohmann::json& j, const std::string& path, std::set<std::string>& out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      leaves(it.value(), path.empty() ? it.key() : path + "." + it.key(), out);
  } else if (j.is_array() && !j.empty() && j.front().is_object()) {
    for (const nlohmann::json& e : j) leaves(e, path + "[]", out);
  } else {
    out.insert(path);
  }
}

// A pattern with its `{a,b}` alternatives expanded.
std::vector<std::string> expand(const std::string& pattern) {
  const std::size_t open = pattern.find('{');
  if (open == std::string::npos) return {pattern};
  const std::size_t close = pattern.find('}', open);
  std::vector<std::string> out;
  const std::string words = pattern.substr(open + 1, close - open - 1);
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = words.find(',', start);
    const std::string word = words.substr(start, comma - start);
    for (const std::string& rest : expand(pattern.substr(close + 1)))
      out.push_back(pattern.substr(0, open) + word + rest);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

TEST(StatsCatalogue, EveryKeyWrittenIsDescribedAndEveryDescribedKeyIsWritten) {
  TempDir tmp;
  const std::string cfg = source_path("configs/default.yaml"),
                    paper = source_path("configs/paper.yaml");
  const std::vector<std::vector<std::string>> runs = {
      // Threads (a shared ROM), every block built, the error report.
      {"--config", cfg, "--scene", source_path("scenes/mixed50.yaml")},
      // The fast engine, traced threads, a skipped error report, the full architecture.
      {"--config", paper, "--scene", source_path("scenes/cube.yaml")},
      {"--config", cfg, "--scene", source_path("scenes/cube.yaml"), "--vcd",
       (tmp / "t.vcd").string(), "--set", "error.rays=0", "--no-prune"},
  };
  std::set<std::string> written;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::vector<std::string> args = {"run", "--out", (tmp / ("run" + std::to_string(i))).string()};
    args.insert(args.end(), runs[i].begin(), runs[i].end());
    const Outcome r = run_raycross(args, tmp);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json stats =
        nlohmann::json::parse(slurp(tmp / ("run" + std::to_string(i)) / "stats.json"));
    leaves(stats, "", written);
  }
  for (const std::string& path : written) {
    if (path.rfind("config.", 0) == 0 && path != "config.file") {
      // The resolved configuration: the configuration schema's keys (or an empty section).
      const std::string key = path.substr(7);
      EXPECT_TRUE(find_config_key(key) || !config_children(key).empty()) << path;
      continue;
    }
    EXPECT_NE(describe_stat(path), nullptr) << path << " is written but not described";
  }
  for (const StatDescription& d : stats_catalogue()) {
    EXPECT_FALSE(d.meaning.empty()) << d.pattern;
    if (d.sometimes) continue;
    for (const std::string& p : expand(d.pattern)) {
      bool seen = false;
      for (const std::string& path : written) seen = seen || stat_pattern_matches(p, path);
      EXPECT_TRUE(seen) << p << " is described but no run wrote it";
    }
  }
}

}  // namespace
}  // namespace raycross::tb
