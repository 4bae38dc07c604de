#include "memory/memory_report.h"

#include <algorithm>
#include <cmath>

namespace raycross {

namespace {
const char* kind_name(MemoryKind k) { return k == MemoryKind::dram ? "dram" : "ideal"; }
const char* geometry_name(GeometryMode g) {
  return g == GeometryMode::owned ? "owned" : "instanced";
}
}  // namespace

double memory_energy_pj(const Config& config, std::uint64_t bytes_read) {
  return static_cast<double>(bytes_read) * 8.0 * config.cost.dram_bit_energy_pj;
}

nlohmann::json memory_report(const Config& config, const Scene& scene, const RecordLayout& layout,
                             std::uint64_t passes, const FetchStats& fetch, Cycles cycles,
                             const std::vector<std::uint64_t>& objects_per_prototype) {
  // Summed per prototype, not from record_offsets(): a record's bytes depend on its faces only.
  std::uint64_t pass_bytes = 0, widest = 0;
  for (std::size_t p = 0; p < scene.prototypes.size(); ++p) {
    if (objects_per_prototype[p] == 0) continue;
    const std::uint64_t bytes = layout.bytes(scene.prototypes[p].faces.size());
    pass_bytes += objects_per_prototype[p] * bytes;
    widest = std::max(widest, bytes);
  }
  const bool dram = config.memory.kind == MemoryKind::dram;
  // Ideal memory moves no bursts: the records' own bytes, once per pass.
  const std::uint64_t bytes = dram ? fetch.bytes_read : pass_bytes * passes;
  const double rays = scene.rays.empty() ? 1.0 : static_cast<double>(scene.rays.size());
  const double c = static_cast<double>(std::max<Cycles>(cycles, 1));
  nlohmann::json j = {
      {"kind", kind_name(config.memory.kind)},
      {"geometry", geometry_name(config.memory.geometry)},
      {"record_bytes", scene.objects.empty() ? 0.0
                                             : static_cast<double>(pass_bytes) /
                                                   static_cast<double>(scene.objects.size())},
      {"record_bytes_max", widest},
      {"record_bits",
       {{"position", 3 * layout.position_bits},
        {"angles", 3 * layout.angle_bits},
        {"angles_as_rom_index", layout.angles_as_rom_index},
        {"prototype", layout.prototype_bits},
        {"planes_per_face", 4 * layout.plane_bits}}},
      {"passes", passes},
      {"bytes_per_pass", pass_bytes},
      {"requests", fetch.requests},
      {"bytes_read", bytes},
      {"bytes_per_ray", static_cast<double>(bytes) / rays},
      {"bandwidth_bytes_per_cycle",
       dram ? nlohmann::json(config.memory.bandwidth) : nlohmann::json(nullptr)},
      {"bandwidth_utilisation",
       dram ? static_cast<double>(bytes) / (config.memory.bandwidth * c) : 0.0},
      {"gigabytes_per_second", static_cast<double>(bytes) / (c * config.clock_period_ns)},
      {"stall_cycles", fetch.stall_cycles},
      {"energy_pj", dram ? memory_energy_pj(config, bytes) : 0.0}};
  return j;
}

std::vector<ResourceBound> memory_bounds(const Config& config, std::uint64_t requests) {
  if (config.memory.kind != MemoryKind::dram || requests == 0) return {};
  const MemoryConfig& m = config.memory;
  const double transfer = static_cast<double>(m.burst) / m.bandwidth;  // all channels busy
  const auto bandwidth_cycles =
      static_cast<std::uint64_t>(std::ceil(static_cast<double>(requests) * transfer));
  const double one = static_cast<double>(m.latency) + transfer * m.channels;  // one request alone
  const auto windows = (requests + static_cast<std::uint64_t>(m.max_outstanding) - 1) /
                       static_cast<std::uint64_t>(m.max_outstanding);
  const auto latency_cycles =
      static_cast<std::uint64_t>(std::floor(static_cast<double>(windows) * one));
  return {{"memory bandwidth", "top.memory", bandwidth_cycles},
          {"memory latency", "top.fetch", latency_cycles}};
}

}  // namespace raycross
