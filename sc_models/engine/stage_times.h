// The fast engine's recurrences of one FIFO and one lane block (lane_block.h's contract), each
// a few max-plus steps per item in order (fast_engine.h says why that is exact). The engine
// chains them along a lane; a test bench can chain them around a paced source and sink.
//
// A block's step is split where a shared ROM splits it: the block accepts an item (begin), a
// pipelined one lets it into the pipeline (enter), and it finishes the item once its latency is
// known (finish). MTR2 asks the ROM at acceptance and learns its latency only when the ROM has
// granted the reads, which may need other lanes' later acceptances first.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/ring.h"
#include "model/block_stats.h"
#include "model/model_context.h"

namespace raycross {

// The power of two at or above n: ring indices by mask, not by division.
inline std::size_t ring_size(std::size_t n) {
  std::size_t size = 1;
  while (size < n) size *= 2;
  return size;
}

// One FIFO between two blocks, seen through its write and read times: when the writer may put
// item k (after the reader took item k - depth), and the occupancy after each write. Reads and
// writes may be reported in either order across items, each in item order.
class FifoTimes {
 public:
  explicit FifoTimes(int depth)
      : m_depth(static_cast<std::size_t>(depth)), m_reads(ring_size(m_depth + 1), 0) {}

  // Whether space() is known yet: the reader has taken item (writes so far) - depth.
  bool space_known() const { return m_written < m_depth || m_read + m_depth > m_written; }
  // Earliest time the next item (index = writes so far) finds a free slot.
  Cycles space() const {
    return m_written < m_depth ? 0 : m_reads[(m_written - m_depth) & (m_reads.size() - 1)];
  }

  void wrote(Cycles at) {
    const std::uint64_t k = m_written++;
    if (m_pending_writes.empty() && settle(k, at)) return;
    m_pending_writes.push_back({k, at});
  }

  void read(Cycles at) {
    m_reads[m_read & (m_reads.size() - 1)] = at;
    ++m_read;
    while (!m_pending_writes.empty() &&
           settle(m_pending_writes.front().item, m_pending_writes.front().at))
      m_pending_writes.pop_front();
  }

  int high_water() const { return static_cast<int>(m_high_water); }

 private:
  // The occupancy after write k counts the reads of earlier items at or before it (a read at
  // the same time frees the slot the write takes); the item itself is inside. It is final once
  // every earlier read is known, or a known one is later than the write (reads are in order).
  // The reads it counts are still in m_reads: write k came after read k - depth, which every
  // earlier write counted, and no read beyond item k + 1 is known yet.
  bool settle(std::uint64_t k, Cycles at) {
    const std::size_t mask = m_reads.size() - 1;
    while (m_counted < k && m_counted < m_read && m_reads[m_counted & mask] <= at) ++m_counted;
    if (m_counted < k && m_counted == m_read) return false;  // an earlier read is unknown
    m_high_water = std::max<std::uint64_t>(m_high_water, k + 1 - m_counted);
    return true;
  }

  struct Write {
    std::uint64_t item;
    Cycles at;
  };
  std::size_t m_depth;
  std::vector<Cycles> m_reads;  // read time of item m at m & (size - 1): the last depth + 1
  std::uint64_t m_written = 0, m_read = 0, m_counted = 0, m_high_water = 0;
  Ring<Write> m_pending_writes;  // writes whose occupancy is not yet final
};

// One lane block (lane_block.h's contract): sequential, or pipelined with `slots` in flight.
class StageTimes {
 public:
  StageTimes(bool pipelined, std::size_t slots)
      : m_pipelined(pipelined),
        m_slots(pipelined ? slots : 1),
        m_emit_reads(ring_size(m_slots + 1), 0),
        m_inside(ring_size(m_slots + 2)),
        m_inside_mask(m_inside.size() - 1) {}

  struct Pass {
    Cycles read;   // when the block took the item from its input FIFO
    Cycles wrote;  // when its result entered the output FIFO
  };

  // Items accepted, in the pipeline and finished so far.
  std::uint64_t begun() const { return m_begun; }
  std::uint64_t done() const { return m_done; }

  // The next item can be accepted: a sequential block has finished the last one, a pipelined
  // one knows when it let the last one in.
  bool can_begin() const { return m_pipelined ? m_entered == m_begun : m_done == m_begun; }
  // Accepts the next item (available at `available`); returns when the block took it.
  Cycles begin(Cycles available, Cycles interval, BlockStats& s) {
    ++s.items;
    Inside& in = m_inside[m_begun & m_inside_mask];
    if (!m_pipelined) {
      in.accept = std::max(available, m_free);
    } else {
      in.accept = std::max(available, m_next_accept);
      in.interval = interval;
      s.busy += interval;
    }
    ++m_begun;
    return in.accept;
  }

  // A pipelined block lets an accepted item in once the emitter has taken the item `slots`
  // places ahead.
  bool can_enter() const {
    const std::size_t slots = m_slots;
    return m_pipelined && m_entered < m_begun && (m_entered < slots || m_done + slots > m_entered);
  }
  void enter(BlockStats& s) {
    const std::size_t slots = m_slots;
    Inside& in = m_inside[m_entered & m_inside_mask];
    const Cycles emitter_took =
        m_entered >= slots ? m_emit_reads[(m_entered - slots) & (m_emit_reads.size() - 1)] : 0;
    in.entered = std::max(in.accept, emitter_took);
    s.stall_out += in.entered - in.accept;
    m_next_accept = in.entered + in.interval;
    ++m_entered;
  }

  bool can_finish() const { return m_done < (m_pipelined ? m_entered : m_begun); }
  // Finishes the oldest unfinished item: `latency` cycles from acceptance, of which the first
  // `wait` (sequential only) held the item without working.
  Pass finish(Cycles latency, Cycles wait, Cycles output_space, BlockStats& s) {
    const Inside& in = m_inside[m_done & m_inside_mask];
    if (!m_pipelined) {
      const Cycles done = in.accept + latency;
      const Cycles wrote = std::max(done, output_space);
      s.busy += latency - wait;
      s.wait_rom += wait;
      s.stall_out += wrote - done;
      m_free = wrote;
      ++m_done;
      return {in.accept, wrote};
    }
    const Cycles ready = in.accept + latency;
    const Cycles emit_read = std::max(in.entered, m_emit_done);
    Cycles leave = std::max(ready, emit_read);
    if (m_done > 0) leave = std::max(leave, m_emit_done + 1);  // one result per cycle
    const Cycles wrote = std::max(leave, output_space);
    m_emit_reads[m_done & (m_emit_reads.size() - 1)] = emit_read;
    m_emit_done = wrote;
    ++m_done;
    return {in.accept, wrote};
  }

  // All three steps at once, for an item whose latency is known when it is accepted.
  Pass pass(Cycles available, Cycles latency, Cycles interval, Cycles output_space, BlockStats& s) {
    begin(available, interval, s);
    if (m_pipelined) enter(s);
    return finish(latency, 0, output_space, s);
  }

 private:
  struct Inside {  // an accepted, unfinished item
    Cycles accept = 0, entered = 0, interval = 1;
  };
  bool m_pipelined;
  Cycles m_free = 0;
  Cycles m_next_accept = 0, m_emit_done = 0;
  std::uint64_t m_begun = 0, m_entered = 0, m_done = 0;
  std::size_t m_slots;
  std::vector<Cycles> m_emit_reads;  // when the emitter took item m, at m & (size - 1)
  std::vector<Inside> m_inside;      // item m at m & (size - 1): begun - done <= slots + 1
  std::size_t m_inside_mask;         // kept: a vector's size divides by the element's size
};

}  // namespace raycross
