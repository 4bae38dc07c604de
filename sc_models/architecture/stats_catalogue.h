// Every key of stats.json with its unit and one-line meaning: `raycross keys --stats` prints
// it, docs/format.md holds that print, and tb/cli/test_stats_catalogue.cpp checks that the
// runs write exactly these keys (none missing from the catalogue, none in it that no run
// writes).
//
// A key is a dotted path. In a pattern, `{a,b}` stands for either word, `<name>` for any one
// name (a prototype's), and `[]` for each element of a list; the blocks' keys are their names
// in the hierarchy (block_names.h), which hold dots of their own.
#pragma once

#include <string>
#include <vector>

namespace raycross {

struct StatDescription {
  std::string pattern;  // "blocks.top.cross.distributor.busy"
  std::string unit;     // "cycles"; empty for a name, a flag or a text
  std::string meaning;
  // Written only by some runs (tracing, a mismatch, a report that was skipped).
  bool sometimes = false;
};

const std::vector<StatDescription>& stats_catalogue();

// The entry whose pattern matches a leaf's path, or null. The resolved configuration
// (`config.*`) is the configuration schema's (config_schema.h), not this catalogue's.
const StatDescription* describe_stat(const std::string& path);

// Whether `path` is a key `pattern` stands for (the syntax above).
bool stat_pattern_matches(const std::string& pattern, const std::string& path);

// The catalogue as a Markdown table (key, unit, meaning).
std::string stats_reference_markdown();

}  // namespace raycross
