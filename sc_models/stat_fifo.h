// A FIFO channel between two blocks that keeps its fill level (for the VCD) and its high-water
// mark (for stats.json). Blocking semantics are sc_fifo's; only bookkeeping is added.
// sc_fifo's `T read()` and `operator=` go through the virtual read(T&) and write(), so those
// and the non-blocking forms are the only ones counted here.
#pragma once

#include <algorithm>
#include <string>

#include <systemc>

#include "tracing.h"

namespace raycross {

template <class T>
class StatFifo : public sc_core::sc_fifo<T> {
 public:
  StatFifo(const char* name, int depth) : sc_core::sc_fifo<T>(name, depth), m_depth(depth) {}

  void write(const T& value) override {
    sc_core::sc_fifo<T>::write(value);
    pushed();
  }
  bool nb_write(const T& value) override {
    if (!sc_core::sc_fifo<T>::nb_write(value)) return false;
    pushed();
    return true;
  }
  void read(T& value) override {
    sc_core::sc_fifo<T>::read(value);
    popped();
  }
  bool nb_read(T& value) override {
    if (!sc_core::sc_fifo<T>::nb_read(value)) return false;
    popped();
    return true;
  }

  int depth() const { return m_depth; }
  int high_water() const { return m_high_water; }
  int fill() const { return m_count; }
  void trace_fill(Tracer& tracer) { tracer.add(m_fill, this->name() + std::string(".fill")); }

 private:
  void pushed() {
    ++m_count;
    m_high_water = std::max(m_high_water, m_count);
    m_fill.set(m_count);
  }
  void popped() {
    --m_count;
    m_fill.set(m_count);
  }

  int m_depth;
  int m_count = 0;
  int m_high_water = 0;
  Traced<int> m_fill;
};

}  // namespace raycross
