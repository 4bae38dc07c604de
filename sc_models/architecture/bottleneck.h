// Bottleneck attribution: a lower bound on the run's cycles from each resource, computed from
// the scene and the timing configuration alone (no simulation). The resource whose bound is
// closest to the measured cycles limits the run (with every other within 1% of it: a tie);
// bound / measured is its utilisation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "architecture/timing.h"
#include "input/config.h"
#include "input/scene.h"

namespace raycross {

struct ResourceBound {
  std::string resource;      // e.g. "lane CR", "distributor"
  std::string block;         // the block it belongs to, as in stats.json's blocks
  std::uint64_t cycles = 0;  // no run can take fewer cycles than this
};

// Bounds for: each lane block (the busiest lane's summed initiation intervals), the
// distributor (D1, group overheads and ceil(n / width) cycles per group), the comparator,
// the shared ROM ports, and, with groups_in_flight > 0, the serialisation of groups (each
// group's overhead + lane latency + compares, shared among the groups allowed in flight).
// `objects_per_prototype` (geometry.h): counted when not given. When every object has the same
// face count, the lanes' and groups' work follows from the counts without a pass over the objects.
std::vector<ResourceBound> resource_bounds(const Config& config, const Scene& scene,
                                           const BlockTiming& timing,
                                           const std::vector<std::uint64_t>& objects_per_prototype);
std::vector<ResourceBound> resource_bounds(const Config& config, const Scene& scene,
                                           const BlockTiming& timing);

// The largest bound (the first one on a tie).
const ResourceBound& limiting(const std::vector<ResourceBound>& bounds);

// Every resource whose bound is within `tolerance` of the largest (largest - cycles <=
// tolerance x largest), largest first, equal bounds in the order resource_bounds() lists them:
// several resources at the limit are all the limit, and relieving one alone gains nothing.
constexpr double kLimitTolerance = 0.01;
std::vector<ResourceBound> limiting_set(const std::vector<ResourceBound>& bounds,
                                        double tolerance = kLimitTolerance);

// How unevenly the lanes are loaded: the busiest lane's work (cycles) against the mean lane's.
struct LaneImbalance {
  std::size_t busiest_lane = 0;  // the first of the busiest
  std::uint64_t busiest = 0;     // its work
  double mean = 0.0;             // the mean over the lanes
  double ratio = 1.0;            // busiest / mean; 1 when no lane works
};
LaneImbalance lane_imbalance(const std::vector<std::uint64_t>& work);

}  // namespace raycross
