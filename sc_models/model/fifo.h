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
//
// A writer with room may also post an item for a later time (post(), as a TLM-2.0 annotated
// write): it is readable, and the reader is woken, from that time on. With room now and no other
// writer the write could not have blocked, so only the reader could tell the difference, and it
// cannot read the item before then. The writer need not wake at that time to write.
//
// Most hand-overs have nobody waiting on the other side (a block is usually woken by room in its
// output, not by its input), and a notification costs the kernel even then, a timed one most. So
// the channel notifies an event only when its reader (writer) has asked for it since it was last
// notified, data_written_event() (data_read_event()) being how a process gets the event to wait
// on; a posted item's timed notification is set when the reader asks, or when it is posted to a
// reader that asked. Every wait on the events takes them from that call (no static sensitivity).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <systemc>

#include "model/systemc.h"

namespace raycross {

template <class T>
class Fifo : public sc_core::sc_prim_channel,
             public sc_core::sc_fifo_in_if<T>,
             public sc_core::sc_fifo_out_if<T> {
 public:
  Fifo(const char* name, int depth)
      : sc_core::sc_prim_channel(name),
        m_items(static_cast<std::size_t>(depth)),
        m_readable_at(static_cast<std::size_t>(depth), 0) {}

  void write(const T& value) override {
    while (m_count == m_items.size()) sc_core::wait(data_read_event());
    put(value);
  }
  bool nb_write(const T& value) override {
    if (m_count == m_items.size()) return false;
    put(value);
    return true;
  }
  // Needs room (num_free() > 0); `at` is now or later, and no earlier than the items posted
  // before it.
  virtual void post(const T& value, const sc_core::sc_time& at) {
    const std::uint64_t now = kernel_ticks();
    if (at.value() <= now) return put(value);
    if (m_count == m_items.size()) throw std::logic_error("Fifo::post: no room");
    if (m_posted > 0 && at.value() < m_readable_at[slot(m_count - 1)])
      throw std::logic_error("Fifo::post: before an item posted earlier");
    const std::size_t tail = slot(m_count);
    m_items[tail] = value;
    m_readable_at[tail] = at.value();
    ++m_count;
    if (m_posted++ == 0 && m_reader_waits) notify_for(at.value(), now);
  }

  void read(T& value) override {
    while (readable() == 0) sc_core::wait(data_written_event());
    take(value);
  }
  T read() override {
    T value;
    read(value);
    return value;
  }
  bool nb_read(T& value) override {
    if (readable() == 0) return false;
    take(value);
    return true;
  }

  int num_available() const override { return static_cast<int>(readable()); }
  int num_free() const override { return static_cast<int>(m_items.size() - m_count); }
  // For a reader about to wait: with no item readable, the oldest posted one (if any) wakes it.
  const sc_core::sc_event& data_written_event() const override {
    if (m_posted == 0) {
      m_reader_waits = true;  // for the next write or post
    } else {
      const std::uint64_t now = kernel_ticks();
      const std::uint64_t at = m_readable_at[slot(m_count - m_posted)];
      if (at > now && m_notified_for != at) notify_for(at, now);
    }
    return m_written_event;
  }
  // For a writer about to wait for room.
  const sc_core::sc_event& data_read_event() const override {
    m_writer_waits = true;
    return m_read_event;
  }
  const char* kind() const override { return "raycross_fifo"; }

 private:
  std::size_t slot(std::size_t i) const {  // of the i-th item from the oldest
    const std::size_t at = m_head + i;
    return at >= m_items.size() ? at - m_items.size() : at;
  }
  // Items readable now: all but the posted ones whose time has not come.
  std::size_t readable() const {
    if (m_posted == 0) return m_count;
    const std::uint64_t now = kernel_ticks();
    std::size_t n = m_count - m_posted;
    while (n < m_count && m_readable_at[slot(n)] <= now) ++n;
    return n;
  }
  void put(const T& value) {
    if (m_posted > 0) settle_posted();
    if (m_posted > 0) throw std::logic_error("Fifo: a write before an item posted for later");
    m_items[slot(m_count)] = value;
    ++m_count;
    if (m_reader_waits) {
      m_reader_waits = false;
      m_written_event.notify();
    }
  }
  void notify_for(std::uint64_t at, std::uint64_t now) const {
    m_written_event.notify(sc_core::sc_time::from_value(at - now));
    m_notified_for = at;
    m_reader_waits = false;
  }
  void take(T& value) {
    value = m_items[m_head];
    if (++m_head == m_items.size()) m_head = 0;
    const bool was_posted = m_posted == m_count;  // and readable, since it was read
    --m_count;
    if (was_posted) --m_posted;
    if (m_posted > 0) settle_posted();
    if (m_writer_waits) {
      m_writer_waits = false;
      m_read_event.notify();
    }
  }
  // Posted items whose time has come are ordinary items.
  void settle_posted() {
    const std::uint64_t now = kernel_ticks();
    while (m_posted > 0 && m_readable_at[slot(m_count - m_posted)] <= now) --m_posted;
  }

  std::vector<T> m_items;                    // a ring of `depth` slots
  std::vector<std::uint64_t> m_readable_at;  // per slot, for posted items: kernel time
  std::size_t m_head = 0;                    // the oldest item
  std::size_t m_count = 0;
  std::size_t m_posted = 0;  // the newest m_posted items were posted and may not be readable yet
  // The time of the written event's pending timed notification (a posted item's), if later
  // than now.
  mutable std::uint64_t m_notified_for = 0;
  // Whether the reader (writer) asked for the written (read) event since it was last
  // notified, so may be waiting on it: an event nobody waits on is not notified.
  mutable bool m_reader_waits = false;
  mutable bool m_writer_waits = false;
  mutable sc_core::sc_event m_written_event;
  sc_core::sc_event m_read_event;
};

}  // namespace raycross
