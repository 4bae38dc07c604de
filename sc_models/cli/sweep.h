// `raycross sweep`: runs a grid of `raycross run` points (config keys and scene parameters) in
// parallel processes, merges their statistics into one sweep.csv, resumes after a kill, and
// scales out by shards (--shard I/N, --merge, --emit-slurm). Format: docs/sweeps.md.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "cli/run.h"

namespace raycross {

struct SweepOptions {
  std::string sweep_file;                // SWEEP.yaml
  std::string out_dir;                   // --out DIR
  int jobs = 0;                          // --jobs N; 0: the number of cores
  int shard_index = 0, shard_count = 1;  // --shard I/N
  std::vector<std::string> merge_dirs;   // --merge DIR... : join shard outputs into out_dir
  std::string emit_slurm;                // --emit-slurm FILE: write a job-array script, run nothing
  int slices = 4;                        // --slices N: array size of --emit-slurm without --shard
  std::string self_binary;               // the raycross executable to run points with
  bool progress_bar = false;             // a terminal: progress bar with ETA; else plain lines
  // Runs a point inside a forked sweep process (run_command); null: every point is its own
  // `raycross run` process, scenes loaded by each (docs/sweeps.md, "Points that share a scene").
  int (*run_point)(const RunOptions&, std::ostream&, std::ostream&) = nullptr;
};

// Validates a sweep file's text as `raycross sweep` would before running anything (its config
// and scene paths, relative to `file`'s folder, must exist); InputError otherwise.
void check_sweep_text(const std::string& text, const std::string& file);

// Exit status as for run: 0 done, 2 invalid input, 3 a point failed.
int sweep_command(const SweepOptions& options, std::ostream& out, std::ostream& err);

}  // namespace raycross
