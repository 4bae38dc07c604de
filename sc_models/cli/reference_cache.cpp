#include "cli/reference_cache.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/sweep_definition.h"
#include "util/atomic_file.h"

namespace raycross {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Keys that change only when and how the results are computed, never the results: removed
// before hashing. A key missing here only makes the cache miss more often; one listed wrongly
// would show as scoreboard mismatches, never silently.
const char* const kArchitectureOnly[] = {"/kpr",
                                         "/clock_period_ns",
                                         "/latency",
                                         "/rom/latency",
                                         "/rom/ports",
                                         "/mtr2/pipelined",
                                         "/to/pipelined",
                                         "/cr/timing",
                                         "/cross",
                                         "/fifo",
                                         "/trace",
                                         "/sim",
                                         "/capacity",
                                         "/memory/kind",
                                         "/memory/preset",
                                         "/memory/bandwidth",
                                         "/memory/latency",
                                         "/memory/burst",
                                         "/memory/channels",
                                         "/memory/max_outstanding",
                                         "/memory/buffer",
                                         "/dataflow",
                                         "/cost",
                                         "/error",
                                         "/divider/bits_per_cycle"};

// The hash of everything the shared results depend on (reference_cache.h).
std::string shared_results_hash(const Config& config, const std::string& scene_path,
                                const std::vector<std::string>& scene_overrides) {
  json j = config_to_json(config);
  for (const char* path : kArchitectureOnly) {
    const json::json_pointer p(path);
    if (j.contains(p)) j[p.parent_pointer()].erase(p.back());
  }
  json key = {{"version", RAYCROSS_VERSION},
              {"scene", scene_path},
              {"scene_overrides", scene_overrides},
              {"datapath", j}};
  return sweep_detail::hash_hex(key.dump());
}

}  // namespace

fs::path reference_cache_file(const fs::path& dir, const Config& config,
                              const std::string& scene_path,
                              const std::vector<std::string>& scene_overrides) {
  return dir / ("reference-" + shared_results_hash(config, scene_path, scene_overrides) + ".json");
}

fs::path crossing_cache_file(const fs::path& dir, const Config& config,
                             const std::string& scene_path,
                             const std::vector<std::string>& scene_overrides) {
  return dir / ("crossings-" + shared_results_hash(config, scene_path, scene_overrides) + ".bin");
}

std::optional<std::vector<NearestHit>> read_reference_cache(const fs::path& file,
                                                            std::size_t rays) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  const json j = json::parse(text.str(), nullptr, false);
  if (!j.is_array() || j.size() != rays) return std::nullopt;
  std::vector<NearestHit> out;
  out.reserve(rays);
  try {
    for (const json& r : j) {
      NearestHit h;
      h.hit = r.at(0).get<bool>();
      h.object = r.at(1).get<std::int64_t>();
      h.face = r.at(2).get<int>();
      h.t = r.at(3).get<double>();  // written with 17 significant digits: read back exactly
      h.hits = r.at(4).get<std::uint64_t>();
      h.inside = r.at(5).get<std::uint64_t>();
      out.push_back(h);
    }
  } catch (const json::exception&) {
    return std::nullopt;  // not a file this wrote: computed again
  }
  return out;
}

void write_reference_cache(const fs::path& file, const std::vector<NearestHit>& results) {
  json j = json::array();
  for (const NearestHit& h : results) j.push_back({h.hit, h.object, h.face, h.t, h.hits, h.inside});
  write_atomically(file, j.dump() + "\n", true);  // points of a sweep may write it at once
}

namespace {
// The header: what the file is, then the record count (little-endian, as the records).
constexpr char kCrossingMagic[8] = {'r', 'a', 'y', 'x', 'c', 'r', 's', '1'};
constexpr std::size_t kCrossingHeader = 16;
}  // namespace

std::unique_ptr<MappedCrossings> MappedCrossings::open(const fs::path& file, std::uint64_t pairs) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return nullptr;
  struct stat st {};
  const std::uint64_t bytes = kCrossingHeader + pairs * sizeof(CrossingRecord);
  void* base = MAP_FAILED;
  if (fstat(fd, &st) == 0 && static_cast<std::uint64_t>(st.st_size) == bytes)
    base = mmap(nullptr, bytes, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (base == MAP_FAILED) return nullptr;
  std::uint64_t count = 0;
  std::memcpy(&count, static_cast<const char*>(base) + 8, sizeof count);
  if (std::memcmp(base, kCrossingMagic, sizeof kCrossingMagic) != 0 || count != pairs) {
    munmap(base, bytes);
    return nullptr;
  }
  return std::unique_ptr<MappedCrossings>(new MappedCrossings(base, bytes));
}

MappedCrossings::~MappedCrossings() { munmap(m_base, m_bytes); }

const CrossingRecord* MappedCrossings::records() const {
  return reinterpret_cast<const CrossingRecord*>(static_cast<const char*>(m_base) +
                                                 kCrossingHeader);
}

void write_crossing_cache(const fs::path& file, const std::vector<CrossingRecord>& records) {
  PendingFile pending(file, true);
  std::ofstream os(pending.temporary(), std::ios::binary | std::ios::trunc);
  const std::uint64_t count = records.size();
  os.write(kCrossingMagic, sizeof kCrossingMagic);
  os.write(reinterpret_cast<const char*>(&count), sizeof count);
  os.write(reinterpret_cast<const char*>(records.data()),
           static_cast<std::streamsize>(records.size() * sizeof(CrossingRecord)));
  os.close();
  if (!os) throw std::runtime_error("cannot write " + pending.temporary().string());
  pending.publish();
}

}  // namespace raycross
