// What the memory system did in a run, for stats.json's `memory` (docs/memory.md): the records'
// size, the traffic, the achieved bandwidth, the distributor's waits and the access energy; and
// the memory's lower bounds on the run's cycles for the bottleneck attribution.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "architecture/bottleneck.h"
#include "architecture/elaboration.h"
#include "memory/dram_timing.h"
#include "memory/record_layout.h"

namespace raycross {

// `passes`: passes over the records (dispatch_order.h); `fetch`: the fetch unit's statistics
// (dram); `cycles`: the run's; `objects_per_prototype`: geometry.h.
nlohmann::json memory_report(const Config& config, const Scene& scene, const RecordLayout& layout,
                             std::uint64_t passes, const FetchStats& fetch, Cycles cycles,
                             const std::vector<std::uint64_t>& objects_per_prototype);

// The memory's bounds (dram only): its bandwidth (bursts x burst / bandwidth) and its latency
// (max_outstanding requests in flight, each taking latency plus its transfer).
std::vector<ResourceBound> memory_bounds(const Config& config, std::uint64_t requests);

// The energy of the bytes read from memory, in pJ.
double memory_energy_pj(const Config& config, std::uint64_t bytes_read);

}  // namespace raycross
