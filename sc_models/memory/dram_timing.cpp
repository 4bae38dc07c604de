#include "memory/dram_timing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
      m_freed(m_buffer_binds ? m_buffer_bursts : 1) {
  // The traced variant is the general one: it reads every rule whatever the memory.
  const bool one = m_dram.channels() == 1;
  m_stretch = trace            ? &FetchTimes::issue_stretch<true, true, false>
              : m_buffer_binds ? (one ? &FetchTimes::issue_stretch<false, true, true>
                                      : &FetchTimes::issue_stretch<false, true, false>)
                               : (one ? &FetchTimes::issue_stretch<false, false, true>
                                      : &FetchTimes::issue_stretch<false, false, false>);
}

template <bool kTraced, bool kBufferBinds, bool kOneChannel>
void FetchTimes::issue_stretch(std::uint64_t end) {
  // The state lives in locals for the loop: the rings' stores cannot then alias it, and the
  // compiler keeps it in registers.
  std::uint64_t g = m_issued;
  std::size_t channel = m_channel;
  Cycles next_issue = m_next_issue, done_max = m_done_max;
  const std::size_t channels = m_dram.channels();
  const DramTiming::ChannelTiming timing = m_dram.channel_timing();
  std::uint64_t* const channel_free = m_dram.channel_free();
  std::uint64_t one_channel_free = channel_free[0];
  Cycles* const complete = m_complete.cycles.data();
  const Cycles* const freed = m_freed.cycles.data();
  const std::uint64_t complete_mask = m_complete.mask, freed_mask = m_freed.mask;
  const std::uint64_t outstanding = m_outstanding, buffer_bursts = m_buffer_bursts;
  const std::uint64_t burst = m_stream.burst_bytes();
  const std::uint64_t address0 = m_burst_in_pass * burst - m_issued * burst;
  for (; g < end; ++g) {
    // Request g waits for request g - max_outstanding to return and for burst g - B to leave
    // the buffer; before there are such requests, their slots still hold cycle 0.
    // The slots' maximum first, so that the chain from one request to the next is one max.
    Cycles slots = complete[(g - outstanding) & complete_mask];
    if (kBufferBinds) slots = std::max(slots, freed[(g - buffer_bursts) & freed_mask]);
    const Cycles at = std::max(next_issue, slots);
    if (kTraced) m_trace->request(at, address0 + g * burst, burst);
    const Cycles done = timing.respond(kOneChannel ? one_channel_free : channel_free[channel], at);
    complete[g & complete_mask] = done;
    done_max = std::max(done_max, done);
    next_issue = at + 1;
    if (!kOneChannel && ++channel == channels) channel = 0;
  }
  if (kOneChannel) channel_free[0] = one_channel_free;
  m_burst_in_pass += g - m_issued;
  m_issued = g;
  m_channel = channel;
  m_next_issue = next_issue;
  m_done_max = done_max;
}

void FetchTimes::issue_through(std::uint64_t last) {
  const std::uint64_t first = m_issued, per_pass = m_stream.bursts_per_pass();
  while (m_issued <= last) {
    // A stretch ends with its pass: the next pass starts again at address 0, on channel 0.
    const std::uint64_t pass_end = m_issued + (per_pass - m_burst_in_pass);
    (this->*m_stretch)(std::min(last + 1, pass_end));
    if (m_burst_in_pass == per_pass) {
      m_burst_in_pass = 0;
      m_channel = 0;
    }
  }
  stats.requests += m_issued - first;
  stats.bytes_read += (m_issued - first) * m_stream.burst_bytes();
  stats.last_response = std::max(stats.last_response, m_done_max);
}

Cycles FetchTimes::available(std::uint64_t pass, std::uint64_t k) {
  const std::uint64_t last = pass * m_stream.bursts_per_pass() + m_stream.last_burst(k);
  if (m_issued <= last) {
    issue_through(last);
  } else if (last + 1 != m_issued) {
    // Only the latest completion is kept: an earlier record's is gone.
    throw std::logic_error("fetch unit: records asked for out of dispatch order");
  }
  ++stats.records;
  // Records leave in order, so a record is in once every request up to its last burst is back.
  return m_done_max;
}

void FetchTimes::dispatched(std::uint64_t pass, std::uint64_t k, Cycles cycle) {
  if (!m_buffer_binds) return;
  const std::uint64_t base = pass * m_stream.bursts_per_pass();
  std::uint64_t b = base + m_stream.first_burst(k);
  const std::uint64_t end = base + m_stream.last_burst(k) + 1;
  // The record's bursts lie in at most two runs of the ring's slots.
  while (b < end) {
    const std::uint64_t slot = b & m_freed.mask;
    const std::uint64_t n = std::min(end - b, m_freed.cycles.size() - slot);
    std::fill_n(m_freed.cycles.begin() + static_cast<std::ptrdiff_t>(slot), n, cycle);
    b += n;
  }
}

}  // namespace raycross
