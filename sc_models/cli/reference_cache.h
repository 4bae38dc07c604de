// The reference model's results shared by the points of a sweep that run on the same scene and
// differ only in the architecture (lanes, pipelining, latencies, FIFOs, memory timing, costs):
// their reference results are the same, so the first point to finish them stores them and the
// others read them. Each point still checks its own model against them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "datapath/comparator_core.h"
#include "engine/fast_engine.h"
#include "input/config.h"

namespace raycross {

// The file in `dir` that holds the reference results of this scene and this configuration's
// datapath: its name hashes everything the reference depends on (the scene and its overrides,
// every configuration key except the architecture-only ones, the raycross version).
std::filesystem::path reference_cache_file(const std::filesystem::path& dir, const Config& config,
                                           const std::string& scene_path,
                                           const std::vector<std::string>& scene_overrides);

// The results stored there, or none (no file yet, or one for another ray count).
std::optional<std::vector<NearestHit>> read_reference_cache(const std::filesystem::path& file,
                                                            std::size_t rays);
// Stores them (atomically: a reader sees the whole file or none).
void write_reference_cache(const std::filesystem::path& file,
                           const std::vector<NearestHit>& results);

// The same points' datapath crossings (fast_engine.h), beside their reference results and under
// the same hash: `crossings-<hash>.bin`, a header and one 16-byte record per ray and object.
std::filesystem::path crossing_cache_file(const std::filesystem::path& dir, const Config& config,
                                          const std::string& scene_path,
                                          const std::vector<std::string>& scene_overrides);

// A crossing file mapped into memory, read-only.
class MappedCrossings {
 public:
  // The file's records, or null when there is no file or it does not hold `pairs` records.
  static std::unique_ptr<MappedCrossings> open(const std::filesystem::path& file,
                                               std::uint64_t pairs);
  ~MappedCrossings();
  MappedCrossings(const MappedCrossings&) = delete;
  MappedCrossings& operator=(const MappedCrossings&) = delete;
  const CrossingRecord* records() const;

 private:
  MappedCrossings(void* base, std::size_t bytes) : m_base(base), m_bytes(bytes) {}
  void* m_base;
  std::size_t m_bytes;
};

// Stores them atomically, under a temporary name of this process's own (atomic_file.h): two
// points of a sweep may write the same file at once.
void write_crossing_cache(const std::filesystem::path& file,
                          const std::vector<CrossingRecord>& records);

}  // namespace raycross
