// `raycross run`: load, elaborate, simulate, check against the reference model, write
// results.csv / stats.json (and trace.vcd), print a one-screen summary. docs/format.md §3.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "datapath/comparator_core.h"
#include "input/config.h"
#include "input/scene.h"

namespace raycross {

struct RunOptions {
  std::string config_path;
  std::string scene_path;
  std::string out_dir;
  std::vector<std::string> overrides;        // config "key=value"
  std::vector<std::string> scene_overrides;  // scene "key=value"
  std::string vcd_path;                      // --vcd FILE; empty: the config decides
  std::string memory_trace_path;             // --memory-trace FILE (memory.kind dram)
  bool strict = false;                       // a scoreboard mismatch fails the run
  bool strict_exact = false;  // so does any hit, object or face that differs from the
                              // exact reference on the rays the error report compares
  bool no_prune = false;      // build the full architecture (elaboration.prune: false)
  // The scene scene_path and scene_overrides give, already loaded (a sweep loads it once for
  // the points that share it); null: run_command loads it.
  const Scene* loaded_scene = nullptr;
  // A sweep's folder of reference results shared by points that differ only in the
  // architecture (reference_cache.h); empty: the run computes its own.
  std::string reference_cache_dir;
};

// results.csv of docs/format.md §3: header, then one row per ray; t with 17 significant digits.
std::string results_csv(const std::vector<NearestHit>& results);

// Exit status of docs/format.md §3: 0 done, 2 invalid input, 3 internal failure (including a
// scoreboard mismatch under --strict).
int run_command(const RunOptions& options, std::ostream& out, std::ostream& err);

}  // namespace raycross
