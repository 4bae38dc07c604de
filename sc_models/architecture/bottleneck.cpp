#include "architecture/bottleneck.h"

#include "architecture/block_names.h"

#include <algorithm>
#include <optional>

#include "datapath/comparator_core.h"

namespace raycross {

std::vector<ResourceBound> resource_bounds(const Config& config, const Scene& scene,
                                           const BlockTiming& timing) {
  return resource_bounds(config, scene, timing, objects_per_prototype(scene));
}

std::vector<ResourceBound> resource_bounds(
    const Config& config, const Scene& scene, const BlockTiming& timing,
    const std::vector<std::uint64_t>& objects_per_prototype) {
  const std::uint64_t kpr = static_cast<std::uint64_t>(config.kpr);
  const std::uint64_t objects = scene.objects.size();
  const std::uint64_t rays = scene.rays.size();
  const std::uint64_t groups = group_count(objects, kpr);
  const std::uint64_t width = static_cast<std::uint64_t>(config.cross.distribution_width);
  const Cycles mtr2_latency = timing.mtr2_latency();
  const Cycles mtr2_interval = config.mtr2.pipelined ? 1 : mtr2_latency;
  const Cycles to_interval = config.to.pipelined ? 1 : timing.to_latency();

  const std::uint64_t busiest_count = objects ? (objects + kpr - 1) / kpr : 0;  // lane 0's objects
  // One face count for every object: lane 0 has the most objects and so the most CR work, and
  // every group's slowest lane takes that count's latency.
  std::optional<std::uint32_t> one_face_count;
  bool uniform = true;
  for (std::size_t p = 0; p < scene.prototypes.size(); ++p) {
    if (objects_per_prototype[p] == 0) continue;
    const auto f = static_cast<std::uint32_t>(scene.prototypes[p].faces.size());
    if (one_face_count && *one_face_count != f) uniform = false;
    one_face_count = f;
  }
  uniform = uniform && one_face_count.has_value();

  // Per lane: the summed intervals of the objects it handles for one ray.
  Cycles busiest_cr = 0;
  std::vector<Cycles> cr_latency_of_object;  // only with several face counts
  if (uniform) {
    busiest_cr = busiest_count * timing.cr_interval(*one_face_count);
  } else {
    std::vector<Cycles> cr_per_lane(std::min(kpr, objects), 0);
    cr_latency_of_object.resize(objects);
    for (std::uint64_t i = 0; i < objects; ++i) {
      const auto faces =
          static_cast<std::uint32_t>(scene.prototypes[scene.objects[i].prototype].faces.size());
      cr_per_lane[i % kpr] += timing.cr_interval(faces);
      cr_latency_of_object[i] = timing.cr_latency(faces);
    }
    busiest_cr =
        cr_per_lane.empty() ? 0 : *std::max_element(cr_per_lane.begin(), cr_per_lane.end());
  }

  std::vector<ResourceBound> b;
  b.push_back({"lane CR", block_names::kLaneCr, rays * busiest_cr});
  if (timing.mtr2_built)
    b.push_back({"lane MTR2", block_names::kLaneMtr2, rays * busiest_count * mtr2_interval});
  if (timing.to_form != ToForm::none)
    b.push_back({"lane TO", block_names::kLaneTo, rays * busiest_count * to_interval});

  Cycles distribution = static_cast<Cycles>(config.cross.d1_latency);
  for (std::uint64_t g = 0; g < groups; ++g) {
    const std::uint64_t n = std::min(kpr, objects - g * kpr);
    distribution +=
        rays * (static_cast<Cycles>(config.cross.group_overhead) + (n + width - 1) / width);
  }
  b.push_back({"distributor", block_names::kDistributor, distribution});

  const Cycles comparator =
      config.cross.comparator == ComparatorKind::tree ? rays * groups : rays * objects * timing.cmp;
  b.push_back({"comparator", block_names::kComparator, comparator});

  if (config.rom.ports > 0 && timing.mtr2_built)
    b.push_back({"ROM ports", block_names::kRom,
                 (rays * objects * timing.rom_reads_per_object +
                  static_cast<Cycles>(config.rom.ports) - 1) /
                     static_cast<Cycles>(config.rom.ports)});

  if (config.cross.groups_in_flight > 0) {
    // A group cannot resolve before its overhead, its slowest lane's latency and the
    // comparator's work on it; at most groups_in_flight groups overlap.
    Cycles serial = 0;  // per ray
    for (std::uint64_t g = 0; g < groups; ++g) {
      const std::uint64_t first = g * kpr, n = std::min(kpr, objects - first);
      Cycles slowest = uniform ? timing.cr_latency(*one_face_count) : 0;
      if (!uniform)
        for (std::uint64_t j = 0; j < n; ++j)
          slowest = std::max(slowest, cr_latency_of_object[first + j]);
      const Cycles compare =
          config.cross.comparator == ComparatorKind::tree ? timing.tree_latency() : n * timing.cmp;
      serial += static_cast<Cycles>(config.cross.group_overhead) + mtr2_latency +
                timing.to_latency() + slowest + compare;
    }
    b.push_back({"group serialisation", block_names::kCross,
                 static_cast<Cycles>(config.cross.d1_latency) +
                     rays * serial / static_cast<Cycles>(config.cross.groups_in_flight)});
  }
  return b;
}

const ResourceBound& limiting(const std::vector<ResourceBound>& bounds) {
  return *std::max_element(
      bounds.begin(), bounds.end(),
      [](const ResourceBound& a, const ResourceBound& b) { return a.cycles < b.cycles; });
}

std::vector<ResourceBound> limiting_set(const std::vector<ResourceBound>& bounds,
                                        double tolerance) {
  std::vector<ResourceBound> set;
  if (bounds.empty()) return set;
  const Cycles largest = limiting(bounds).cycles;
  // The shortfall against the largest, so that exactly 1% below it counts as within.
  for (const ResourceBound& b : bounds)
    if (static_cast<double>(largest - b.cycles) <= tolerance * static_cast<double>(largest))
      set.push_back(b);
  std::stable_sort(set.begin(), set.end(), [](const ResourceBound& a, const ResourceBound& b) {
    return a.cycles > b.cycles;
  });
  return set;
}

LaneImbalance lane_imbalance(const std::vector<std::uint64_t>& work) {
  LaneImbalance li;
  if (work.empty()) return li;
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < work.size(); ++i) {
    total += work[i];
    if (work[i] > li.busiest) {
      li.busiest = work[i];
      li.busiest_lane = i;
    }
  }
  li.mean = static_cast<double>(total) / static_cast<double>(work.size());
  if (total > 0) li.ratio = static_cast<double>(li.busiest) / li.mean;
  return li;
}

}  // namespace raycross
