#include "memory/dram_timing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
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

namespace {
// The steady state's period: a multiple of the channels (so that a request P on falls on the
// same channel) and of max_outstanding (the ring's length), and at least 64 requests, so that
// the usual fractional transfer times (2.5 cycles a burst, DDR4-3200 at 1 GHz) come round to
// whole cycles. 0 when that would be too long to be worth recording.
std::uint64_t steady_period(std::uint64_t outstanding, std::uint64_t channels) {
  const std::uint64_t lcm = outstanding / std::gcd(outstanding, channels) * channels;
  if (lcm > 4096) return 0;
  return lcm * ((64 + lcm - 1) / lcm);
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
      m_complete(m_outstanding),
      // Unbinding, it stays one slot at cycle 0: dispatched() never writes it.
      m_freed(m_buffer_binds ? m_buffer_bursts : 1) {
  // The traced variant is the general one: it reads every rule whatever the memory.
  const bool one = m_dram.channels() == 1;
  m_stretch = trace            ? &FetchTimes::issue_stretch<true, true, false, false>
              : m_buffer_binds ? (one ? &FetchTimes::issue_stretch<false, true, true, false>
                                      : &FetchTimes::issue_stretch<false, true, false, false>)
                               : (one ? &FetchTimes::issue_stretch<false, false, true, false>
                                      : &FetchTimes::issue_stretch<false, false, false, false>);
  m_record_stretch = m_buffer_binds ? (one ? &FetchTimes::issue_stretch<false, true, true, true>
                                           : &FetchTimes::issue_stretch<false, true, false, true>)
                                    : (one ? &FetchTimes::issue_stretch<false, false, true, true>
                                           : &FetchTimes::issue_stretch<false, false, false, true>);
  const std::uint64_t channels = m_dram.channels();
  m_period = trace ? 0 : steady_period(m_outstanding, channels);
  m_pass_end_restarts_channels = stream.bursts_per_pass() % channels != 0;
  m_next_try = m_try_gap = m_period;
  if (m_period != 0) {
    m_start_done.resize(m_outstanding);
    m_start_free.resize(channels);
    for (std::vector<Cycles>* table : {&m_at, &m_done, &m_free, &m_done_upto})
      table->resize(m_period);
  }
}

template <bool kTraced, bool kBufferBinds, bool kOneChannel, bool kRecord>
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
    const Cycles returned = complete[(g - outstanding) & complete_mask];
    Cycles slots = returned;
    if (kBufferBinds) {
      const Cycles emptied = freed[(g - buffer_bursts) & freed_mask];
      if (kRecord && emptied > std::max(next_issue, returned)) m_buffer_bound = true;
      slots = std::max(slots, emptied);
    }
    const Cycles at = std::max(next_issue, slots);
    if (kTraced) m_trace->request(at, address0 + g * burst, burst);
    std::uint64_t& free = kOneChannel ? one_channel_free : channel_free[channel];
    const Cycles done = timing.respond(free, at);
    complete[g & complete_mask] = done;
    done_max = std::max(done_max, done);
    if (kRecord) {
      const std::uint64_t i = g - m_start;
      m_at[i] = at;
      m_done[i] = done;
      m_free[i] = free;
      m_done_upto[i] = done_max;
    }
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
  const std::uint64_t per_pass = m_stream.bursts_per_pass();
  while (m_issued <= last) {
    // A stretch ends with its pass: the next pass starts again at address 0, on channel 0.
    const std::uint64_t pass_end = m_issued + (per_pass - m_burst_in_pass);
    std::uint64_t end = std::min(last + 1, pass_end);
    if (m_mode == Mode::stepping && m_period != 0 && m_issued >= m_next_try) start_period();
    if (m_mode == Mode::recording) {
      end = std::min(end, m_start + m_period);
      (this->*m_record_stretch)(end);
      if (m_issued == m_start + m_period) finish_period();
    } else {
      if (m_period != 0) end = std::min(end, m_next_try);
      (this->*m_stretch)(end);
    }
    if (m_burst_in_pass == per_pass) {
      m_burst_in_pass = 0;
      m_channel = 0;
    }
    if (m_mode == Mode::steady) break;  // the rest is answered from the table
  }
}

void FetchTimes::start_period() {
  const std::uint64_t pass_end = m_issued + (m_stream.bursts_per_pass() - m_burst_in_pass);
  m_steady_end = std::numeric_limits<std::uint64_t>::max();
  if (m_pass_end_restarts_channels) {
    // The channels' order starts again at the pass's end: the period must lie before it.
    if (m_issued + m_period > pass_end) {
      m_next_try = pass_end;
      return;
    }
    m_steady_end = pass_end;
  }
  m_start = m_issued;
  for (std::uint64_t i = 0; i < m_outstanding; ++i)
    m_start_done[i] = m_complete[m_start - m_outstanding + i];
  std::copy_n(m_dram.channel_free(), m_dram.channels(), m_start_free.begin());
  m_start_next_issue = m_next_issue;
  m_start_done_max = m_done_max;
  m_start_channel = m_channel;
  m_buffer_bound = false;
  m_mode = Mode::recording;
}

void FetchTimes::finish_period() {
  const Cycles shift = m_next_issue - m_start_next_issue;
  bool repeats =
      !m_buffer_bound && m_channel == m_start_channel && m_done_max == m_start_done_max + shift;
  for (std::uint64_t i = 0; repeats && i < m_outstanding; ++i)
    repeats = m_complete[m_issued - m_outstanding + i] == m_start_done[i] + shift;
  const std::uint64_t* const free = m_dram.channel_free();
  for (std::size_t c = 0; repeats && c < m_dram.channels(); ++c)
    repeats = free[c] == m_start_free[c] + shift * DramTiming::ChannelTiming::kUnits;
  if (!repeats) {
    m_mode = Mode::stepping;
    retry_later();
    return;
  }
  m_shift = shift;
  m_mode = Mode::steady;
  m_cursor = m_start;
  m_cursor_shift = 0;
  m_try_gap = m_period;
}

void FetchTimes::retry_later() {
  // At most one request in 64 is then recorded in vain when the state never repeats.
  m_try_gap = std::min(m_try_gap * 2, 64 * m_period);
  m_next_try = m_issued + m_try_gap;
}

bool FetchTimes::steady_through(std::uint64_t last) {
  if (last >= m_steady_end || !m_dispatch_in_order) return false;
  // The period holding burst b, from the one that held the burst asked for before.
  auto locate = [this](std::uint64_t b) {
    std::uint64_t r = b - m_cursor;
    if (r >= m_period) {
      const std::uint64_t periods = r / m_period;
      m_cursor += periods * m_period;
      m_cursor_shift += periods * m_shift;
      r -= periods * m_period;
    }
    return r;
  };
  // Buffer slots were freed in dispatch order, and requests issue in order: if the last slot
  // these bursts wait on was freed by the first one's issue cycle, none of them waits on it.
  const std::uint64_t first = locate(m_issued);
  if (m_buffer_binds && m_freed[last - m_buffer_bursts] > m_at[first] + m_cursor_shift)
    return false;
  m_done_max = m_done_upto[locate(last)] + m_cursor_shift;
  m_steady_requests += last + 1 - m_issued;
  m_issued = last + 1;
  return true;
}

void FetchTimes::leave_steady_state() {
  // Request b's times are those of the recorded request P x k before it, plus k x D.
  const std::uint64_t g = m_issued;
  auto index = [this](std::uint64_t b) { return (b - m_start) % m_period; };
  auto shift = [this](std::uint64_t b) { return (b - m_start) / m_period * m_shift; };
  auto channel = [this](std::uint64_t b) {
    return static_cast<std::size_t>((m_start_channel + (b - m_start)) % m_dram.channels());
  };
  for (std::uint64_t b = g - m_outstanding; b < g; ++b) m_complete[b] = m_done[index(b)] + shift(b);
  std::uint64_t* const free = m_dram.channel_free();
  for (std::uint64_t b = g - m_dram.channels(); b < g; ++b)
    free[channel(b)] = m_free[index(b)] + shift(b) * DramTiming::ChannelTiming::kUnits;
  m_next_issue = m_at[index(g - 1)] + shift(g - 1) + 1;  // m_done_max is already request g - 1's
  m_burst_in_pass = g % m_stream.bursts_per_pass();
  m_channel = m_burst_in_pass == 0 ? 0 : channel(g);
  m_mode = Mode::stepping;
  m_next_try = g + m_try_gap;
}

void FetchTimes::issue_for(std::uint64_t last) {
  const std::uint64_t first = m_issued;
  while (m_issued <= last) {
    if (m_mode == Mode::steady) {
      if (steady_through(last)) break;
      leave_steady_state();
    }
    issue_through(last);  // returns early if the steady state starts
  }
  stats.requests += m_issued - first;
  stats.bytes_read += (m_issued - first) * m_stream.burst_bytes();
  stats.last_response = std::max(stats.last_response, m_done_max);
}

void FetchTimes::dispatched(std::uint64_t pass, std::uint64_t k, Cycles cycle) {
  if (!m_buffer_binds) return;
  if (cycle < m_last_dispatch) m_dispatch_in_order = false;
  m_last_dispatch = cycle;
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
