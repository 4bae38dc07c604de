#include "memory/dram_timing.h"

#include <algorithm>
#include <cmath>

namespace raycross {

DramTiming::DramTiming(const MemoryConfig& m)
    : m_burst(static_cast<std::uint64_t>(m.burst)),
      m_latency(static_cast<std::uint64_t>(m.latency)),
      m_channel_free(static_cast<std::size_t>(m.channels), 0) {
  // One burst on one channel: burst / (bandwidth / channels) cycles, rounded up to a unit.
  const long double units = std::ceil(static_cast<long double>(m.burst) * m.channels * kUnits /
                                      static_cast<long double>(m.bandwidth));
  m_transfer_units = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(units));
}

Cycles DramTiming::respond(Cycles issue, std::uint64_t address) {
  std::uint64_t& free = m_channel_free[(address / m_burst) % m_channel_free.size()];
  const std::uint64_t start = std::max(issue * kUnits, free);
  free = start + m_transfer_units;
  return (free + kUnits - 1) / kUnits + m_latency;
}

RecordStream::RecordStream(std::vector<std::uint64_t> offsets, std::uint64_t burst)
    : m_offset(std::move(offsets)),
      m_burst(burst),
      m_bursts((m_offset.back() + burst - 1) / burst) {}

namespace {
std::uint64_t buffer_bursts(const MemoryConfig& m) {
  return static_cast<std::uint64_t>(m.buffer) / static_cast<std::uint64_t>(m.burst);
}
}  // namespace

FetchTimes::FetchTimes(const MemoryConfig& memory, const RecordStream& stream, std::uint64_t passes,
                       MemoryTrace* trace)
    : m_stream(stream),
      m_trace(trace),
      m_dram(memory),
      m_outstanding(static_cast<std::uint64_t>(memory.max_outstanding)),
      m_buffer_bursts(std::max<std::uint64_t>(
          1, std::min(buffer_bursts(memory), stream.bursts_per_pass() * passes + 1))),
      m_buffer_binds(buffer_bursts(memory) < stream.bursts_per_pass() * passes),
      m_complete(m_outstanding, 0),
      m_freed(m_buffer_binds ? m_buffer_bursts : 1, 0),
      m_done_upto(static_cast<std::size_t>(std::min<std::uint64_t>(m_buffer_bursts, 1u << 20) +
                                           m_outstanding + 2),
                  0) {}

void FetchTimes::issue_next() {
  const std::uint64_t g = m_issued;
  Cycles at = g == 0 ? 0 : m_last_issue + 1;
  if (g >= m_outstanding) at = std::max(at, m_complete[g % m_outstanding]);
  if (m_buffer_binds && g >= m_buffer_bursts) at = std::max(at, m_freed[g % m_buffer_bursts]);
  const std::uint64_t address = (g % m_stream.bursts_per_pass()) * m_stream.burst_bytes();
  if (m_trace) m_trace->request(at, address, m_stream.burst_bytes());
  const Cycles done = m_dram.respond(at, address);
  m_complete[g % m_outstanding] = done;
  m_done_max = std::max(m_done_max, done);
  m_done_upto[g % m_done_upto.size()] = m_done_max;
  m_last_issue = at;
  ++m_issued;
  ++stats.requests;
  stats.bytes_read += m_stream.burst_bytes();
  stats.last_response = std::max(stats.last_response, done);
}

Cycles FetchTimes::available(std::uint64_t pass, std::uint64_t k) {
  const std::uint64_t last = pass * m_stream.bursts_per_pass() + m_stream.last_burst(k);
  while (m_issued <= last) issue_next();
  ++stats.records;
  return m_done_upto[last % m_done_upto.size()];
}

void FetchTimes::dispatched(std::uint64_t pass, std::uint64_t k, Cycles cycle) {
  if (!m_buffer_binds) return;
  const std::uint64_t base = pass * m_stream.bursts_per_pass();
  for (std::uint64_t b = m_stream.first_burst(k); b <= m_stream.last_burst(k); ++b)
    m_freed[(base + b) % m_buffer_bursts] = cycle;
}

}  // namespace raycross
