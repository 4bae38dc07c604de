#include "memory/memory_trace.h"

#include <cstdio>
#include <stdexcept>

#include "util/input_error.h"

namespace raycross {

MemoryTrace::MemoryTrace(const std::string& path) : m_path(path), m_file(path) {
  m_out.open(m_file.temporary(), std::ios::binary | std::ios::trunc);
  if (!m_out) throw InputError(path, 0, "cannot write the memory trace here");
}

void MemoryTrace::request(Cycles cycle, std::uint64_t address, std::uint64_t bytes) {
  (void)bytes;  // every request is one burst: the replaying simulator's burst length
  char line[64];
  const int n = std::snprintf(line, sizeof line, "%llu:\tread\t0x%llx\n",
                              static_cast<unsigned long long>(cycle),
                              static_cast<unsigned long long>(address));
  m_buffer.append(line, static_cast<std::size_t>(n));
  ++m_requests;
  if (m_buffer.size() >= (1u << 20)) {
    m_out << m_buffer;
    m_buffer.clear();
  }
}

void MemoryTrace::publish() {
  m_out << m_buffer;
  m_buffer.clear();
  m_out.close();
  if (!m_out) throw std::runtime_error("cannot write " + m_path);
  m_file.publish();
}

}  // namespace raycross
