// The built-in memory's timing and the fetch unit's issue rules, as recurrences both engines
// share: the SystemC memory target answers each TLM-2.0 request with DramTiming, and the fast
// engine runs FetchTimes, which issues the same requests in the same cycles.
//
// Memory. A burst at address a goes to channel (a / burst) mod channels. Each channel moves
// bandwidth / channels bytes per cycle, one burst after the other: a request issued in cycle c
// starts when its channel is free (at c at the earliest) and its data is ready `latency` cycles
// after its transfer ends, rounded up to a whole cycle. Transfers are counted in 1/65536 cycle,
// so a fractional bandwidth accumulates without drift.
//
// Fetch unit. One pass reads the records of every object back to back, in bursts. It issues at
// most one request a cycle, in address order; request g waits for request g - max_outstanding
// to have returned and for burst g - B of the buffer (B = buffer / burst) to have been emptied,
// that is, every record overlapping it handed to a lane. A record is in the buffer once every
// burst up to its last has returned (records leave in order). The times are all "at or after":
// a slot freed in cycle t is taken in cycle t.
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "architecture/timing.h"
#include "input/config.h"
#include "memory/memory_trace.h"

namespace raycross {

class DramTiming {
 public:
  // How one channel answers a burst: its transfer starts when the channel is free (at the issue
  // cycle at the earliest); its data is ready `latency` cycles after the transfer ends.
  struct ChannelTiming {
    static constexpr std::uint64_t kUnits = 65536;  // per cycle
    std::uint64_t transfer_units, latency;
    Cycles respond(std::uint64_t& channel_free, Cycles issue) const {
      channel_free = std::max(issue * kUnits, channel_free) + transfer_units;
      return (channel_free + kUnits - 1) / kUnits + latency;
    }
  };

  explicit DramTiming(const MemoryConfig& memory);
  // The cycle the data of a request issued in cycle `issue` for the burst at `address` is ready.
  Cycles respond(Cycles issue, std::uint64_t address) {
    return m_timing.respond(m_channel_free[(address / m_burst) % m_channel_free.size()], issue);
  }
  std::size_t channels() const { return m_channel_free.size(); }
  const ChannelTiming& channel_timing() const { return m_timing; }
  std::uint64_t* channel_free() { return m_channel_free.data(); }  // in units, per channel

 private:
  std::uint64_t m_burst;
  ChannelTiming m_timing;
  std::vector<std::uint64_t> m_channel_free;  // in units
};

// The fetch unit's statistics.
struct FetchStats {
  std::uint64_t requests = 0;
  std::uint64_t bytes_read = 0;
  std::uint64_t records = 0;       // records fetched
  std::uint64_t stall_cycles = 0;  // cycles the distributor waited for a record
  Cycles last_response = 0;
};

// Where the bursts of one pass lie: record k occupies bytes [offset(k), offset(k + 1)).
class RecordStream {
 public:
  RecordStream(std::vector<std::uint64_t> offsets, std::uint64_t burst);
  // Records of one size (instanced geometry, or owned with one face count) need no table of
  // offsets: record k starts at k x record_bytes.
  RecordStream(std::uint64_t records, std::uint64_t record_bytes, std::uint64_t burst);
  std::uint64_t records() const { return m_records; }
  std::uint64_t bursts_per_pass() const { return m_bursts; }
  std::uint64_t first_burst(std::uint64_t k) const { return burst_of(offset(k)); }
  std::uint64_t last_burst(std::uint64_t k) const {
    return burst_of(std::max(offset(k + 1), offset(k) + 1) - 1);
  }
  std::uint64_t burst_bytes() const { return m_burst; }

 private:
  std::uint64_t offset(std::uint64_t k) const {
    return m_offset.empty() ? k * m_record_bytes : m_offset[k];
  }
  // The burst holding byte `b`: a shift for the usual power-of-two bursts, since a 64-bit
  // division costs more than the rest of a record's bookkeeping.
  std::uint64_t burst_of(std::uint64_t b) const {
    return m_shift >= 0 ? b >> m_shift : b / m_burst;
  }
  std::vector<std::uint64_t> m_offset;  // empty when every record has m_record_bytes
  std::uint64_t m_records, m_record_bytes = 0, m_burst, m_bursts;
  int m_shift = -1;  // log2 of the burst when it is a power of two
};

// The fetch unit and the memory for the fast engine, driven in dispatch order. A record spans
// many bursts in owned geometry, so the per-burst step is kept to a few operations: the loop
// runs over a stretch of one pass (no wrap of the address inside it), in one of a few variants
// chosen once (one channel or several, a buffer that binds or not, traced or not), so that its
// state fits in registers; the rings are powers of two indexed by the burst's number, and start
// at cycle 0, so that a burst too early to wait on anything reads a slot no burst has written.
//
// Steady state. Left to itself (the buffer not binding), the fetch unit and the memory are a
// recurrence whose state is the next issue cycle, the last max_outstanding completions, each
// channel's free time and the latest completion; it does not change if every time in it moves
// by the same whole number of cycles. So once that state, P requests on, is the state of P
// requests before moved by D cycles, every later request's times are those of the request P
// before plus D. The unit records one period's times (P a multiple of the channels and of
// max_outstanding), compares the states at its two ends, and while they match it answers a
// record from the table, in a few operations whatever the record's bursts, as long as every
// buffer slot its bursts wait on was freed no later than its first burst would issue anyway.
// Otherwise, and at a pass's end when the channels' order starts again, it rebuilds the state
// from the table and steps burst by burst. The memory trace, which needs every request, always
// steps.
class FetchTimes {
 public:
  // `trace` (may be null) gets every request.
  FetchTimes(const MemoryConfig& memory, const RecordStream& stream, std::uint64_t passes,
             MemoryTrace* trace = nullptr);
  // The cycle record k of pass `pass` is in the buffer (issuing what it needs first). Records
  // are asked for in dispatch order, pass after pass: that is what lets the unit keep only the
  // latest completion, not one per burst.
  // Inline for the usual case of a record whose bursts are all issued (instanced records are
  // less than a burst): it costs one comparison more than ideal memory.
  Cycles available(std::uint64_t pass, std::uint64_t k) {
    const std::uint64_t last = pass * m_stream.bursts_per_pass() + m_stream.last_burst(k);
    if (m_issued <= last) {
      issue_for(last);
    } else if (last + 1 != m_issued) {
      // Only the latest completion is kept: an earlier record's is gone.
      throw std::logic_error("fetch unit: records asked for out of dispatch order");
    }
    ++stats.records;
    // Records leave in order: a record is in once every request up to its last burst is back.
    return m_done_max;
  }
  // Record k of pass `pass` was handed to its lane in `cycle`.
  void dispatched(std::uint64_t pass, std::uint64_t k, Cycles cycle);
  FetchStats stats;
  // Requests answered from the steady state's table rather than stepped (for tests).
  std::uint64_t steady_requests() const { return m_steady_requests; }

 private:
  void issue_for(std::uint64_t last);      // every request up to burst `last`, in either mode
  void issue_through(std::uint64_t last);  // the same, stepping
  // Requests m_issued up to `end` (exclusive), all in the pass of m_issued; kRecord also keeps
  // each request's times in the period's table.
  template <bool kTraced, bool kBufferBinds, bool kOneChannel, bool kRecord>
  void issue_stretch(std::uint64_t end);
  using Stretch = void (FetchTimes::*)(std::uint64_t);
  // A ring of at least `slots` cycles, indexed by a burst's number.
  struct Ring {
    explicit Ring(std::uint64_t slots);
    Cycles& operator[](std::uint64_t burst) { return cycles[burst & mask]; }
    std::vector<Cycles> cycles;
    std::uint64_t mask;
  };
  // The steady state's steps: start recording a period at m_issued; at its end, compare; answer
  // bursts up to `last` from the table if that is exact; rebuild the stepped state at m_issued.
  void start_period();
  void finish_period();
  bool steady_through(std::uint64_t last);
  void leave_steady_state();
  void retry_later();
  const RecordStream& m_stream;
  MemoryTrace* m_trace;
  DramTiming m_dram;
  std::uint64_t m_outstanding, m_buffer_bursts;
  bool m_buffer_binds;         // false when the buffer holds every burst of the run
  Stretch m_stretch;           // the loop's variant for this memory and run
  Stretch m_record_stretch;    // the same, keeping the period's table
  std::uint64_t m_issued = 0;  // requests issued so far (global burst index)
  Cycles m_next_issue = 0;     // the earliest cycle of the next request
  Ring m_complete;             // when each of the last max_outstanding requests returned
  Ring m_freed;                // when each of the last buffer bursts left the buffer
  Cycles m_done_max = 0;       // the latest completion of every request issued
  // Where request m_issued falls in its pass and on the memory's channels.
  std::uint64_t m_burst_in_pass = 0;
  std::size_t m_channel = 0;

  // The steady state.
  enum class Mode { stepping, recording, steady };
  Mode m_mode = Mode::stepping;
  std::uint64_t m_period = 0;         // P; 0: never looked for (traced, or P would be too long)
  bool m_pass_end_restarts_channels;  // the channels' order, at a pass's end, is not the next
  std::uint64_t m_next_try;           // the request at which to record a period next
  std::uint64_t m_try_gap;            // how far after a failed try: doubles each time
  std::uint64_t m_steady_requests = 0;
  Cycles m_last_dispatch = 0;
  bool m_dispatch_in_order = true;  // dispatch cycles never went back: the buffer check's basis
  // The period recorded from request m_start: the state before it, and each request's issue
  // cycle, completion, channel free time (in units) after it, and latest completion so far.
  std::uint64_t m_start = 0, m_steady_end = 0;
  std::vector<Cycles> m_start_done, m_start_free;
  Cycles m_start_next_issue = 0, m_start_done_max = 0;
  std::size_t m_start_channel = 0;
  bool m_buffer_bound = false;  // the buffer held a request back inside the recorded period
  std::vector<Cycles> m_at, m_done, m_free, m_done_upto;
  Cycles m_shift = 0;  // D
  // The period that holds the request asked for last, for the steady state's answers.
  std::uint64_t m_cursor = 0;
  Cycles m_cursor_shift = 0;
};

}  // namespace raycross
