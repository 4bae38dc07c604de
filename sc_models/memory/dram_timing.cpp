#include "memory/dram_timing.h"

#include <algorithm>
#include <cmath>

namespace raycross {

DramTiming::DramTiming(const MemoryConfig& m)
    : m_burst(static_cast<std::uint64_t>(m.burst)),
      m_channel_free(static_cast<std::size_t>(m.channels), 0) {
  // One burst on one channel: burst / (bandwidth / channels) cycles, rounded up to a unit.
  const long double units =
      std::ceil(static_cast<long double>(m.burst) * m.channels * ChannelTiming::kUnits /
                static_cast<long double>(m.bandwidth));
  m_timing.transfer_units = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(units));
  m_timing.latency = static_cast<std::uint64_t>(m.latency);
}

namespace {
int shift_of(std::uint64_t burst) {
  if ((burst & (burst - 1)) != 0) return -1;
  int shift = 0;
  while ((std::uint64_t{1} << shift) < burst) ++shift;
  return shift;
}
}  // namespace

RecordStream::RecordStream(std::vector<std::uint64_t> offsets, std::uint64_t burst)
    : m_offset(std::move(offsets)),
      m_records(m_offset.size() - 1),
      m_burst(burst),
      m_bursts((m_offset.back() + burst - 1) / burst),
      m_shift(shift_of(burst)) {}

RecordStream::RecordStream(std::uint64_t records, std::uint64_t record_bytes, std::uint64_t burst)
    : m_records(records),
      m_record_bytes(record_bytes),
      m_burst(burst),
      m_bursts((records * record_bytes + burst - 1) / burst),
      m_shift(shift_of(burst)) {}

namespace {
std::uint64_t buffer_bursts(const MemoryConfig& m) {
  return static_cast<std::uint64_t>(m.buffer) / static_cast<std::uint64_t>(m.burst);
}
}  // namespace

namespace {
std::uint64_t power_of_two_at_least(std::uint64_t n) {
  std::uint64_t p = 1;
  while (p < n) p <<= 1;
  return p;
}
}  // namespace

FetchTimes::Ring::Ring(std::uint64_t slots)
    : cycles(power_of_two_at_least(slots), 0), mask(cycles.size() - 1) {}

FetchTimes::FetchTimes(const MemoryConfig& memory, const RecordStream& stream, std::uint64_t passes,
                       MemoryTrace* trace)
    : m_stream(stream),
      m_trace(trace),
      m_dram(memory),
      m_outstanding(static_cast<std::uint64_t>(memory.max_outstanding)),
      m_buffer_bursts(std::max<std::uint64_t>(
          1, std::min(buffer_bursts(memory), stream.bursts_per_pass() * passes + 1))),
      m_buffer_binds(buffer_bursts(memory) < stream.bursts_per_pass() * passes),
      m_complete(m_outstanding),
      // Unbinding, it stays one slot at cycle 0: dispatched() never writes it.
      m_freed(m_buffer_binds ? m_buffer_bursts : 1),
      m_done_upto(std::min<std::uint64_t>(m_buffer_bursts, 1u << 20) + m_outstanding + 2) {}

void FetchTimes::issue_through(std::uint64_t last) {
  // The state lives in locals for the loop: the rings' stores cannot then alias it, and the
  // compiler keeps it in registers.
  std::uint64_t g = m_issued, in_pass = m_burst_in_pass;
  std::size_t channel = m_channel;
  Cycles next_issue = m_next_issue, done_max = m_done_max;
  const std::uint64_t burst = m_stream.burst_bytes(), per_pass = m_stream.bursts_per_pass();
  const std::size_t channels = m_dram.channels();
  const DramTiming::ChannelTiming timing = m_dram.channel_timing();
  std::uint64_t* const channel_free = m_dram.channel_free();
  Cycles* const complete = m_complete.cycles.data();
  Cycles* const done_upto = m_done_upto.cycles.data();
  const Cycles* const freed = m_freed.cycles.data();
  const std::uint64_t complete_mask = m_complete.mask, freed_mask = m_freed.mask;
  const std::uint64_t done_mask = m_done_upto.mask;
  const std::uint64_t outstanding = m_outstanding, buffer_bursts = m_buffer_bursts;
  for (; g <= last; ++g) {
    // Request g waits for request g - max_outstanding to return and for burst g - B to leave
    // the buffer; before there are such requests, their slots still hold cycle 0.
    const Cycles at = std::max({next_issue, complete[(g - outstanding) & complete_mask],
                                freed[(g - buffer_bursts) & freed_mask]});
    if (m_trace) m_trace->request(at, in_pass * burst, burst);
    const Cycles done = timing.respond(channel_free[channel], at);
    complete[g & complete_mask] = done;
    done_max = std::max(done_max, done);
    done_upto[g & done_mask] = done_max;
    next_issue = at + 1;
    // A pass starts again at address 0, on channel 0.
    if (++in_pass == per_pass) {
      in_pass = 0;
      channel = 0;
    } else if (++channel == channels) {
      channel = 0;
    }
  }
  stats.requests += g - m_issued;
  stats.bytes_read += (g - m_issued) * burst;
  stats.last_response = std::max(stats.last_response, done_max);
  m_issued = g;
  m_burst_in_pass = in_pass;
  m_channel = channel;
  m_next_issue = next_issue;
  m_done_max = done_max;
}

Cycles FetchTimes::available(std::uint64_t pass, std::uint64_t k) {
  const std::uint64_t last = pass * m_stream.bursts_per_pass() + m_stream.last_burst(k);
  if (m_issued <= last) issue_through(last);
  ++stats.records;
  return m_done_upto[last];
}

void FetchTimes::dispatched(std::uint64_t pass, std::uint64_t k, Cycles cycle) {
  if (!m_buffer_binds) return;
  const std::uint64_t base = pass * m_stream.bursts_per_pass();
  const std::uint64_t first = m_stream.first_burst(k), last = m_stream.last_burst(k);
  for (std::uint64_t b = base + first; b <= base + last; ++b) m_freed[b] = cycle;
}

}  // namespace raycross
