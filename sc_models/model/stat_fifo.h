// A FIFO channel between two blocks that keeps its fill level (for the VCD) and its high-water
// mark (for stats.json). Blocking semantics are Fifo's (fifo.h); only bookkeeping is added.
// Fifo's `T read()` goes through the virtual read(T&), so that, write() and the non-blocking
// forms are the only ones counted here.
//
// The high-water mark counts, after each write, the item written and every earlier item not
// yet read, taking a read in the same cycle as done. The kernel may run that read just before
// or just after the write (the model allows at most one read and one write per cycle), and an
// item may be written (posted) or read (read ahead) for a later time than the kernel's (fifo.h):
// so a write's count is settled once a read of a later time is seen, or at the end. Reads come
// in time order, so by then every read up to the write's time is in. This keeps the mark
// independent of the kernel's process order (and equal to the fast engine's).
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
      : Fifo<T>(name, depth), m_unsettled(static_cast<std::size_t>(depth) + 2) {}

  void write(const T& value) override {
    Fifo<T>::write(value);
    pushed(now());
  }
  bool nb_write(const T& value) override {
    if (!Fifo<T>::nb_write(value)) return false;
    pushed(now());
    return true;
  }
  void post(const T& value, std::uint64_t at) override {
    Fifo<T>::post(value, at);
    pushed(std::max(at, now()));
  }
  void read(T& value) override {
    Fifo<T>::read(value);
    popped(now());
  }
  bool nb_read(T& value) override {
    if (!Fifo<T>::nb_read(value)) return false;
    popped(now());
    return true;
  }
  void read_at(T& value, std::uint64_t at) override {
    Fifo<T>::read_at(value, at);
    popped(at);
  }

  int high_water() const {
    // Writes not settled yet: no read after their time is in, so every read there will be is.
    int mark = m_high_water;
    for (std::size_t i = 0; i < m_unsettled_count; ++i)
      mark = std::max(mark, count_of(unsettled(i).index, m_reads));
    return mark;
  }
  int fill() const { return static_cast<int>(m_writes - m_reads); }
  void trace_fill(Tracer& tracer) { tracer.add(m_fill, this->name() + std::string(".fill")); }

 private:
  struct Write {
    std::uint64_t at;     // kernel time
    std::uint64_t index;  // the item's, from 0
  };
  static std::uint64_t now() { return kernel_ticks(); }
  // Item `index`'s count, `reads` reads having been done by its time: itself and the earlier
  // items not read yet.
  static int count_of(std::uint64_t index, std::uint64_t reads) {
    return static_cast<int>(index - std::min(reads, index)) + 1;
  }
  void pushed(std::uint64_t at) {
    const std::uint64_t index = m_writes++;
    m_fill.set(static_cast<int>(m_writes - m_reads));
    if (this->read_time(0) <= at) {
      // Unsettled writes are of items not read, or read in their write's time: depth + 1 with
      // one read a cycle, as the model's blocks do; more only grows the ring.
      if (m_unsettled_count == m_unsettled.size()) {
        std::vector<Write> grown(m_unsettled.size() * 2);
        for (std::size_t i = 0; i < m_unsettled_count; ++i) grown[i] = unsettled(i);
        m_unsettled.swap(grown);
        m_unsettled_head = 0;
      }
      m_unsettled[ring(m_unsettled_head + m_unsettled_count++, m_unsettled.size())] = {at, index};
      return;
    }
    // A read of a later time is in already (read ahead): the reads done by `at` are all but
    // the latest ones after it, of the at most depth - 1 items then in the FIFO.
    std::size_t later = 1;
    const std::size_t depth = this->depth();
    while (later < depth && later<m_reads&& this->read_time(later)> at) ++later;
    m_high_water = std::max(m_high_water, count_of(index, m_reads - later));
  }
  void popped(std::uint64_t at) {
    while (m_unsettled_count > 0 && m_unsettled[m_unsettled_head].at < at) {
      m_high_water = std::max(m_high_water, count_of(m_unsettled[m_unsettled_head].index, m_reads));
      m_unsettled_head = ring(m_unsettled_head + 1, m_unsettled.size());
      --m_unsettled_count;
    }
    ++m_reads;
    m_fill.set(static_cast<int>(m_writes - m_reads));
  }

  int m_high_water = 0;
  std::uint64_t m_writes = 0, m_reads = 0;
  static std::size_t ring(std::size_t i, std::size_t size) { return i >= size ? i - size : i; }
  const Write& unsettled(std::size_t i) const {
    return m_unsettled[ring(m_unsettled_head + i, m_unsettled.size())];
  }
  std::vector<Write> m_unsettled;  // a ring: writes in time order, their count not settled
  std::size_t m_unsettled_head = 0, m_unsettled_count = 0;
  Traced<int> m_fill;
};

}  // namespace raycross
