// `--memory-trace FILE`: every request the fetch unit issues, one line each, in DRAMSys's trace
// player format (an `.stl` file: "CYCLE:\tread\t0xADDRESS", cycles of the accelerator's clock), so
// a detailed DRAM simulator can replay the run's traffic (docs/memory.md). Written under a
// temporary name and renamed when the run's outputs are (util/atomic_file.h).
#pragma once

#include <cstdint>
#include <fstream>
#include <string>

#include "architecture/timing.h"
#include "util/atomic_file.h"

namespace raycross {

class MemoryTrace {
 public:
  // Throws InputError when the file cannot be written there.
  explicit MemoryTrace(const std::string& path);
  void request(Cycles cycle, std::uint64_t address, std::uint64_t bytes);
  // Writes what is left and renames the file to its final name.
  void publish();
  std::uint64_t requests() const { return m_requests; }

 private:
  std::string m_path;
  PendingFile m_file;
  std::ofstream m_out;
  std::string m_buffer;
  std::uint64_t m_requests = 0;
};

}  // namespace raycross
