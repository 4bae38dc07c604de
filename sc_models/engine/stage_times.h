// The fast engine's recurrences of one FIFO and one lane block (lane_block.h's contract), each
// a few max-plus steps per item in order (fast_engine.h says why that is exact). The engine
// chains them along a lane; a test bench can chain them around a paced source and sink.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <vector>

#include "model/block_stats.h"
#include "model/model_context.h"

namespace raycross {

// One FIFO between two blocks, seen through its write and read times: when the writer may put
// item k (after the reader took item k - depth), and the occupancy after each write.
class FifoTimes {
 public:
  explicit FifoTimes(int depth) : m_depth(static_cast<std::size_t>(depth)), m_reads(m_depth, 0) {}

  // Earliest time the next item (index = writes so far) finds a free slot.
  Cycles space() const { return m_written < m_depth ? 0 : m_reads[m_written % m_depth]; }

  void wrote(Cycles at) {
    // Reads of earlier items at or before this write have happened by then (a read at the same
    // time frees the slot the write takes); the item itself is inside.
    while (!m_pending_reads.empty() && m_pending_reads.front() <= at) {
      m_pending_reads.pop_front();
      ++m_counted_reads;
    }
    ++m_written;
    m_high_water = std::max<std::uint64_t>(m_high_water, m_written - m_counted_reads);
  }

  void read(Cycles at) {
    m_reads[m_read % m_depth] = at;
    ++m_read;
    m_pending_reads.push_back(at);
  }

  int high_water() const { return static_cast<int>(m_high_water); }

 private:
  std::size_t m_depth;
  std::vector<Cycles> m_reads;  // read time of item m at m % depth
  std::uint64_t m_written = 0, m_read = 0, m_counted_reads = 0, m_high_water = 0;
  std::deque<Cycles> m_pending_reads;
};

// One lane block (lane_block.h's contract): sequential, or pipelined with `slots` in flight.
class StageTimes {
 public:
  StageTimes(bool pipelined, std::size_t slots)
      : m_pipelined(pipelined), m_emit_reads(pipelined ? slots : 1, 0) {}

  struct Pass {
    Cycles read;   // when the block took the item from its input FIFO
    Cycles wrote;  // when its result entered the output FIFO
  };

  Pass pass(Cycles available, Cycles latency, Cycles interval, Cycles output_space, BlockStats& s) {
    ++s.items;
    if (!m_pipelined) {
      const Cycles read = std::max(available, m_free);
      const Cycles done = read + latency;
      const Cycles wrote = std::max(done, output_space);
      s.busy += latency;
      s.stall_out += wrote - done;
      m_free = wrote;
      return {read, wrote};
    }
    const std::size_t slots = m_emit_reads.size();
    const Cycles accept = std::max(available, m_next_accept);
    // Into the pipeline once the emitter has taken the item `slots` places ahead.
    const Cycles emitter_took = m_count >= slots ? m_emit_reads[m_count % slots] : 0;
    const Cycles entered = std::max(accept, emitter_took);
    s.stall_out += entered - accept;
    s.busy += interval;
    m_next_accept = entered + interval;
    const Cycles ready = accept + latency;
    const Cycles emit_read = std::max(entered, m_emit_done);
    Cycles leave = std::max(ready, emit_read);
    if (m_count > 0) leave = std::max(leave, m_emit_done + 1);  // one result per cycle
    const Cycles wrote = std::max(leave, output_space);
    m_emit_reads[m_count % slots] = emit_read;
    m_emit_done = wrote;
    ++m_count;
    return {accept, wrote};
  }

 private:
  bool m_pipelined;
  Cycles m_free = 0;
  Cycles m_next_accept = 0, m_emit_done = 0;
  std::uint64_t m_count = 0;
  std::vector<Cycles> m_emit_reads;  // when the emitter took item m, at m % slots
};

}  // namespace raycross
