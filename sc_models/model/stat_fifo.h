// A FIFO channel between two blocks that keeps its fill level (for the VCD) and its high-water
// mark (for stats.json). Blocking semantics are Fifo's (fifo.h); only bookkeeping is added.
// Fifo's `T read()` goes through the virtual read(T&), so that, write() and the non-blocking
// forms are the only ones counted here.
//
// The high-water mark counts, after each write, the item written and every earlier item not
// yet read, taking a read in the same cycle as done. The kernel may run that read just before
// or just after the write (the model allows at most one read and one write per cycle), so the
// count of a write is settled once its cycle is over; this keeps the mark independent of the
// kernel's process order (and equal to the fast engine's).
#pragma once

#include <algorithm>
#include <string>

#include <systemc>

#include "model/fifo.h"
#include "model/tracing.h"

namespace raycross {

template <class T>
class StatFifo : public Fifo<T> {
 public:
  StatFifo(const char* name, int depth) : Fifo<T>(name, depth), m_depth(depth) {}

  void write(const T& value) override {
    Fifo<T>::write(value);
    pushed();
  }
  bool nb_write(const T& value) override {
    if (!Fifo<T>::nb_write(value)) return false;
    pushed();
    return true;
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
  int high_water() const { return std::max(m_high_water, m_pending_occupancy); }
  int fill() const { return m_count; }
  void trace_fill(Tracer& tracer) { tracer.add(m_fill, this->name() + std::string(".fill")); }

 private:
  void pushed() {
    ++m_count;
    m_high_water = std::max(m_high_water, m_pending_occupancy);
    m_pending_occupancy = m_count;
    m_pending_time = sc_core::sc_time_stamp();
    m_fill.set(m_count);
  }
  void popped() {
    // A read later in the cycle of a write, of an item older than the written one.
    if (m_pending_occupancy > 0 && m_pending_time == sc_core::sc_time_stamp() && m_count >= 2)
      --m_pending_occupancy;
    --m_count;
    m_fill.set(m_count);
  }

  int m_depth;
  int m_count = 0;
  int m_high_water = 0;
  int m_pending_occupancy = 0;  // the latest write's count, settled when its cycle is over
  sc_core::sc_time m_pending_time;
  Traced<int> m_fill;
};

}  // namespace raycross
