// `raycross diff RUN_A RUN_B`: two `raycross run --out` directories compared ray by ray
// (results.csv) and number by number (stats.json). docs/diff.md.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>

namespace raycross {

struct DiffOptions {
  std::string run_a, run_b;
  std::string out_csv;    // --out FILE.csv: every difference; empty: none written
  std::size_t show = 10;  // differing rays and stats printed
};

// 0 the two results.csv hold the same results, 1 they differ (stats.json's differences are
// reported but do not count), 2 invalid input (a missing directory or file, a malformed one).
int diff_command(const DiffOptions& options, std::ostream& out, std::ostream& err);

}  // namespace raycross
