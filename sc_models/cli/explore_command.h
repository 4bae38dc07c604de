// `raycross explore SPACE.yaml --out DIR`: validates the space, records it in DIR/space.json and
// runs the search driver, tools/explore.py (Optuna, in Python), on it. docs/explore.md.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

namespace raycross {

struct ExploreOptions {
  std::string space_file;
  std::string out_dir;
  std::int64_t trials = 0;  // --trials: the search's total, replacing search.trials; 0: the file's
  std::string python;       // the interpreter with Optuna
  std::string driver;       // tools/explore.py
  std::string self_binary;  // raycross itself, which the driver runs for every trial
};

// 2 invalid input (the space file, a directory that holds another search, no driver), else the
// driver's status: 0 done, 3 a trial's cycles differ between the engines (the spot check).
int explore_command(const ExploreOptions& options, std::ostream& out, std::ostream& err);

}  // namespace raycross
