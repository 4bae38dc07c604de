// The FIFO channel between the model's threads: sc_fifo's interfaces (sc_fifo_in / sc_fifo_out
// ports bind to it, and blocks tested against a plain sc_fifo behave the same), with cheaper
// hand-overs.
//
// sc_fifo makes a written item readable, and a read slot free, only in its update phase, and
// tells waiters through a delta notification: every hand-over costs a delta cycle, which is most
// of what the kernel does per object. Here an item is readable, and its slot free, at once, and
// a blocked reader or writer is woken by an immediate notification in the same evaluation phase.
// Both sides still block in the kernel, on the channel's events. Cycle counts cannot change:
// every delta of a time stamp is the same cycle, so an item sc_fifo hands over one delta later is
// handed over in the same cycle here.
#pragma once

#include <cstddef>
#include <vector>

#include <systemc>

namespace raycross {

template <class T>
class Fifo : public sc_core::sc_prim_channel,
             public sc_core::sc_fifo_in_if<T>,
             public sc_core::sc_fifo_out_if<T> {
 public:
  Fifo(const char* name, int depth)
      : sc_core::sc_prim_channel(name), m_items(static_cast<std::size_t>(depth)) {}

  void write(const T& value) override {
    while (m_count == m_items.size()) sc_core::wait(m_read_event);
    put(value);
  }
  bool nb_write(const T& value) override {
    if (m_count == m_items.size()) return false;
    put(value);
    return true;
  }
  void read(T& value) override {
    while (m_count == 0) sc_core::wait(m_written_event);
    take(value);
  }
  T read() override {
    T value;
    read(value);
    return value;
  }
  bool nb_read(T& value) override {
    if (m_count == 0) return false;
    take(value);
    return true;
  }

  int num_available() const override { return static_cast<int>(m_count); }
  int num_free() const override { return static_cast<int>(m_items.size() - m_count); }
  const sc_core::sc_event& data_written_event() const override { return m_written_event; }
  const sc_core::sc_event& data_read_event() const override { return m_read_event; }
  const char* kind() const override { return "raycross_fifo"; }

 private:
  void put(const T& value) {
    std::size_t tail = m_head + m_count;
    if (tail >= m_items.size()) tail -= m_items.size();
    m_items[tail] = value;
    ++m_count;
    m_written_event.notify();
  }
  void take(T& value) {
    value = m_items[m_head];
    if (++m_head == m_items.size()) m_head = 0;
    --m_count;
    m_read_event.notify();
  }

  std::vector<T> m_items;  // a ring of `depth` slots
  std::size_t m_head = 0;  // the oldest item
  std::size_t m_count = 0;
  sc_core::sc_event m_written_event, m_read_event;
};

}  // namespace raycross
