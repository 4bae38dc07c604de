// A FIFO channel between two blocks that keeps its fill level (for the VCD) and its high-water
// mark (for stats.json). Blocking semantics are Fifo's (fifo.h); only bookkeeping is added.
// Fifo's `T read()` goes through the virtual read(T&), so that, write() and the non-blocking
// forms are the only ones counted here.
//
// The high-water mark counts, after each write, the item written and every earlier item not
// yet read, taking a read in the same cycle as done. The kernel may run that read just before
// or just after the write (the model allows at most one read and one write per cycle), so the
// count of a write is settled once its cycle is over; this keeps the mark independent of the
// kernel's process order (and equal to the fast engine's). A posted item (fifo.h) counts as
// written at its time: its write is held back until then, behind the reads before it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <systemc>

#include "model/systemc.h"

#include "model/fifo.h"
#include "model/tracing.h"

namespace raycross {

template <class T>
class StatFifo : public Fifo<T> {
 public:
  StatFifo(const char* name, int depth)
      : Fifo<T>(name, depth), m_depth(depth), m_posted_at(static_cast<std::size_t>(depth), 0) {}

  void write(const T& value) override {
    Fifo<T>::write(value);
    pushed(now());
  }
  bool nb_write(const T& value) override {
    if (!Fifo<T>::nb_write(value)) return false;
    pushed(now());
    return true;
  }
  void post(const T& value, const sc_core::sc_time& at) override {
    Fifo<T>::post(value, at);
    if (at.value() <= now()) return pushed(now());
    m_posted_at[(m_posted_head + m_posted_count++) % m_posted_at.size()] = at.value();
  }
  void read(T& value) override {
    Fifo<T>::read(value);
    popped();
  }
  bool nb_read(T& value) override {
    if (!Fifo<T>::nb_read(value)) return false;
    popped();
    return true;
  }

  int depth() const { return m_depth; }
  int high_water() const {
    // Posted writes still held back: nothing was read after them.
    int mark = m_high_water, pending = m_pending_occupancy, count = m_count;
    for (std::size_t i = 0; i < m_posted_count; ++i) {
      mark = std::max(mark, pending);
      pending = ++count;
    }
    return std::max(mark, pending);
  }
  int fill() const { return m_count; }
  void trace_fill(Tracer& tracer) { tracer.add(m_fill, this->name() + std::string(".fill")); }

 private:
  static std::uint64_t now() { return kernel_ticks(); }
  void pushed(std::uint64_t at) {
    if (m_posted_count > 0) release_posted(at);
    count_write(at);
  }
  void count_write(std::uint64_t at) {
    ++m_count;
    m_high_water = std::max(m_high_water, m_pending_occupancy);
    m_pending_occupancy = m_count;
    m_pending_time = at;
    m_fill.set(m_count);
  }
  void popped() {
    const std::uint64_t at = now();
    if (m_posted_count > 0) release_posted(at);
    // A read later in the cycle of a write, of an item older than the written one.
    if (m_pending_occupancy > 0 && m_pending_time == at && m_count >= 2) --m_pending_occupancy;
    --m_count;
    m_fill.set(m_count);
  }
  // The posted writes whose time has come, in order (a write's cycle and a read's in either
  // order count the same).
  void release_posted(std::uint64_t at) {
    while (m_posted_count > 0 && m_posted_at[m_posted_head] <= at) {
      const std::uint64_t written = m_posted_at[m_posted_head];
      m_posted_head = (m_posted_head + 1) % m_posted_at.size();
      --m_posted_count;
      count_write(written);
    }
  }

  int m_depth;
  int m_count = 0;
  int m_high_water = 0;
  int m_pending_occupancy = 0;       // the latest write's count, settled when its cycle is over
  std::uint64_t m_pending_time = 0;  // its kernel time
  std::vector<std::uint64_t> m_posted_at;  // a ring: kernel times of posted writes held back
  std::size_t m_posted_head = 0, m_posted_count = 0;
  Traced<int> m_fill;
};

}  // namespace raycross
