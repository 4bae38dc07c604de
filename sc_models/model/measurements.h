// What one simulation measured, whichever engine produced it (the thread-per-block SystemC
// model or the recurrence engine of fast_engine.h): per-ray outcomes, per-block statistics and
// FIFO high-water marks. stats.json is written from this.
#pragma once

#include "memory/dram_timing.h"

#include <string>
#include <vector>

#include "model/block_stats.h"
#include "model/blocks/comparator.h"
#include "model/blocks/rom.h"

namespace raycross {

struct LaneMeasurements {
  BlockStats mtr2, to, cr;
  int job_fifo_high_water = 0, matrix_fifo_high_water = 0, local_ray_fifo_high_water = 0,
      result_fifo_high_water = 0;
};

struct Measurements {
  std::string engine;  // "threads" or "fast"
  RayOutcomes outcomes;
  std::uint64_t groups = 0;
  RomStats rom;
  BlockStats distributor, comparator;
  FetchStats fetch;  // the fetch unit's, when memory.kind is dram
  std::vector<LaneMeasurements> lanes;
};

}  // namespace raycross
