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
// reader that asked. A process waits on the events as those calls give them, or, statically
// sensitive to them, after asking for the one it waits for.
//
// A reader whose decisions do not depend on the kernel's time may also read ahead of it
// (read_at(), TLM-2.0's temporal decoupling kept cycle-exact): it takes the oldest item, posted
// or not, as of the cycle it would have read it in, and the item's slot is free from then on.
// A writer in the kernel's time sees that slot free (num_free()) from then, and is woken then; a
// writer that posts (can_post(), posting_from()) posts into it for then or later. Cycles cannot
// change: every item and slot carries the kernel time it is readable or free from, and each side
// acts at the later of its own cycle and the other's.
//
// The channel keeps its fill level (for the VCD) and its high-water mark (for stats.json). The
// mark counts, after each write, the item written and every earlier item not yet read, taking a
// read in the same cycle as done. The kernel may run that read just before or just after the
// write (the model allows at most one read and one write per cycle), and an item may be written
// (posted) or read (read ahead) for a later time than the kernel's: so a write's count is
// settled once a read of a later time is seen, or at the end. Reads come in time order, so by
// then every read up to the write's time is in. This keeps the mark independent of the
// kernel's process order (and equal to the fast engine's). No count exceeds the depth (a write
// takes a slot whose last item was read by then), so once one reaches it the mark is settled
// and the writes are no longer kept: behind a slow block a full FIFO costs no bookkeeping.
//
// A lane's FIFOs are touched once per object of the lane, and with many lanes they have left
// the cache in between: the state every hand-over touches comes first, the slots and the
// unsettled writes are held inside the channel up to a small depth, and the events, touched
// only when a side waits, come last.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <boost/container/small_vector.hpp>
#include <systemc>

#include "model/systemc.h"
#include "model/tracing.h"

namespace raycross {

template <class T>
class Fifo : public sc_core::sc_prim_channel,
             public sc_core::sc_fifo_in_if<T>,
             public sc_core::sc_fifo_out_if<T> {
 public:
  Fifo(const char* name, int depth)
      : sc_core::sc_prim_channel(name),
        m_depth(static_cast<std::uint32_t>(depth)),
        m_slots(static_cast<std::size_t>(depth)),
        m_unsettled(static_cast<std::size_t>(depth) + 2) {}

  void write(const T& value) override {
    while (num_free() == 0) sc_core::wait(data_read_event());
    put(value);
  }
  bool nb_write(const T& value) override {
    if (num_free() == 0) return false;
    put(value);
    return true;
  }
  // Needs a slot (can_post()); `at`, a kernel time in ticks, is now or later, no earlier than
  // the slot is free (posting_from()) and no earlier than the items posted before it.
  void post(const T& value, std::uint64_t at) {
    const std::uint64_t now = kernel_ticks();
    if (!can_post()) misuse("Fifo::post: no room");
    if (at < m_slots[slot(m_count)].free_at) misuse("Fifo::post: before its slot is free");
    if (at <= now) return put(value);
    if (m_posted > 0 && at < m_slots[slot(m_count - 1)].readable_at)
      misuse("Fifo::post: before an item posted earlier");
    const std::size_t tail = slot(m_count);
    m_slots[tail].value = value;
    m_slots[tail].readable_at = at;
    ++m_count;
    pushed(at);
    if (m_posted++ > 0 || !m_reader_waits) return;
    if (m_reader_reads_ahead) {
      notify_now(m_written_event, m_reader_waits, m_written_for);
    } else {
      notify_at(m_written_event, at, now, m_written_for);
      m_reader_waits = false;
    }
  }
  // For a writer that posts: whether a slot is taken by no item, and from when it is free (the
  // kernel time its last item was read, which a reader that reads ahead sets in the future).
  bool can_post() const { return m_count < m_depth; }
  std::uint64_t posting_from() const { return m_slots[slot(m_count)].free_at; }

  void read(T& value) override {
    while (readable() == 0) sc_core::wait(data_written_event());
    take(value, kernel_ticks());
  }
  T read() override {
    T value;
    read(value);
    return value;
  }
  bool nb_read(T& value) override {
    if (readable() == 0) return false;
    take(value, kernel_ticks());
    return true;
  }
  // For a reader that reads ahead of the kernel's time (reader_reads_ahead()): the oldest item,
  // however far ahead it was posted, and the kernel time it is readable from. read_at() reads it
  // as of kernel time `at`, no earlier than that nor than now: its slot is free from `at` on.
  bool has_item() const { return m_count > 0; }
  std::uint64_t next_readable_at() const { return m_slots[m_head].readable_at; }
  void read_at(T& value, std::uint64_t at) {
    if (m_count == 0 || at < m_slots[m_head].readable_at || at < kernel_ticks())
      misuse("Fifo::read_at: no item readable then");
    take(value, at);
  }
  // A reader that reads ahead is told of every posted item when it is posted, not at its time;
  // a writer that posts ahead (waiting for can_post(), not num_free()), of every slot read
  // ahead when it is read.
  void reader_reads_ahead() { m_reader_reads_ahead = true; }
  void writer_posts_ahead() { m_writer_posts_ahead = true; }

  int num_available() const override { return static_cast<int>(readable()); }
  // Slots free now: a slot read ahead is free only from its read's time on.
  int num_free() const override {
    if (m_last_read_at == 0) return static_cast<int>(m_depth - m_count);
    const std::uint64_t now = kernel_ticks();
    if (m_last_read_at <= now) {
      m_last_read_at = 0;  // every slot read so far is free
      return static_cast<int>(m_depth - m_count);
    }
    std::size_t n = m_count;
    while (n < m_depth && m_slots[slot(n)].free_at <= now) ++n;
    return static_cast<int>(n - m_count);
  }
  // For a reader about to wait: with no item readable, the oldest posted one (if any) wakes it.
  const sc_core::sc_event& data_written_event() const override {
    if (m_posted == 0 || m_reader_reads_ahead) {
      m_reader_waits = true;  // for the next write or post
    } else {
      const std::uint64_t now = kernel_ticks();
      const std::uint64_t at = m_slots[slot(m_count - m_posted)].readable_at;
      if (at > now) notify_at(m_written_event, at, now, m_written_for);
    }
    return m_written_event;
  }
  // For a writer about to wait for room: with no slot free now, the next one to be (read ahead)
  // wakes it at its time.
  const sc_core::sc_event& data_read_event() const override {
    m_writer_waits = true;
    if (m_last_read_at > 0 && m_count < m_depth) {
      const std::uint64_t now = kernel_ticks();
      const std::uint64_t at = m_slots[slot(m_count)].free_at;
      if (at > now) notify_at(m_read_event, at, now, m_read_for);
    }
    return m_read_event;
  }
  const char* kind() const override { return "raycross_fifo"; }

  // The most items the FIFO held at once (see the top of this file).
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
  std::size_t slot(std::size_t i) const {  // of the i-th item from the oldest
    const std::size_t at = m_head + i;
    return at >= m_depth ? at - m_depth : at;
  }
  // The kernel time of the n-th latest read, n < depth (0 the latest; 0 before there were as
  // many): each slot keeps its last read's.
  std::uint64_t read_time(std::size_t n) const { return m_slots[slot(m_depth - 1 - n)].free_at; }
  // Items readable now: all but the posted ones whose time has not come.
  std::size_t readable() const {
    if (m_posted == 0) return m_count;
    const std::uint64_t now = kernel_ticks();
    std::size_t n = m_count - m_posted;
    while (n < m_count && m_slots[slot(n)].readable_at <= now) ++n;
    return n;
  }
  void put(const T& value) {
    if (m_posted > 0) settle_posted();
    if (m_posted > 0) misuse("Fifo: a write before an item posted for later");
    const std::uint64_t now = kernel_ticks();
    const std::size_t tail = slot(m_count);
    m_slots[tail].value = value;
    m_slots[tail].readable_at = now;
    ++m_count;
    pushed(now);
    if (m_reader_waits) notify_now(m_written_event, m_reader_waits, m_written_for);
  }
  void take(T& value, std::uint64_t at) {
    value = m_slots[m_head].value;
    m_slots[m_head].free_at = at;
    m_last_read_at = at;
    if (++m_head == m_depth) m_head = 0;
    const bool was_posted = m_posted == m_count;
    --m_count;
    if (was_posted) --m_posted;
    popped(at);
    if (m_posted > 0) settle_posted();
    if (!m_writer_waits) return;
    const std::uint64_t now = kernel_ticks();
    if (at <= now || m_writer_posts_ahead)
      return notify_now(m_read_event, m_writer_waits, m_read_for);
    notify_at(m_read_event, at, now, m_read_for);
    m_writer_waits = false;
  }
  // Posted items whose time has come are ordinary items.
  void settle_posted() {
    const std::uint64_t now = kernel_ticks();
    while (m_posted > 0 && m_slots[slot(m_count - m_posted)].readable_at <= now) --m_posted;
  }
  // Out of line, so that the hand-overs checking for misuse stay small enough to inline.
  [[noreturn]] __attribute__((noinline, cold)) static void misuse(const char* what) {
    throw std::logic_error(what);
  }
  // An event holds one pending notification, the earliest asked for: `pending` keeps its kernel
  // time, so that a waiter woken by an earlier one asks again for the next. An immediate
  // notification cancels a timed one.
  static void notify_at(sc_core::sc_event& event, std::uint64_t at, std::uint64_t now,
                        std::uint64_t& pending) {
    if (pending > now && pending <= at) return;
    event.notify(sc_core::sc_time::from_value(at - now));
    pending = at;
  }
  static void notify_now(sc_core::sc_event& event, bool& waits, std::uint64_t& pending) {
    waits = false;
    pending = 0;
    event.notify();
  }

  // The high-water mark's bookkeeping (see the top of this file).
  struct Write {
    std::uint64_t at;     // kernel time
    std::uint64_t index;  // the item's, from 0
  };
  // Item `index`'s count, `reads` reads having been done by its time: itself and the earlier
  // items not read yet.
  static int count_of(std::uint64_t index, std::uint64_t reads) {
    return static_cast<int>(index - std::min(reads, index)) + 1;
  }
  void raise_high_water(int count) {
    m_high_water = std::max(m_high_water, count);
    if (m_high_water == static_cast<int>(m_depth)) m_unsettled_count = 0;  // the mark is settled
  }
  // Item written at kernel time `at`, after its slot is taken.
  void pushed(std::uint64_t at) {
    const std::uint64_t index = m_writes++;
    m_fill.set(static_cast<int>(m_writes - m_reads));
    if (m_high_water != static_cast<int>(m_depth)) count_write(index, at);
  }
  void count_write(std::uint64_t index, std::uint64_t at) {
    if (read_time(0) <= at) {
      // Unsettled writes are of items not read, or read in their write's time: depth + 1 with
      // one read a cycle, as the model's blocks do; more only grows the ring.
      if (m_unsettled_count == m_unsettled.size()) {
        Unsettled grown(m_unsettled.size() * 2);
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
    while (later < m_depth && later < m_reads && read_time(later) > at) ++later;
    raise_high_water(count_of(index, m_reads - later));
  }
  // An item read as of kernel time `at`.
  void popped(std::uint64_t at) {
    while (m_unsettled_count > 0 && m_unsettled[m_unsettled_head].at < at) {
      const std::uint64_t index = m_unsettled[m_unsettled_head].index;
      m_unsettled_head = ring(m_unsettled_head + 1, m_unsettled.size());
      --m_unsettled_count;
      raise_high_water(count_of(index, m_reads));
    }
    ++m_reads;
    m_fill.set(static_cast<int>(m_writes - m_reads));
  }
  static std::size_t ring(std::size_t i, std::size_t size) { return i >= size ? i - size : i; }
  const Write& unsettled(std::size_t i) const {
    return m_unsettled[ring(m_unsettled_head + i, m_unsettled.size())];
  }

  // A slot's item with the kernel time it is readable from, and the time the slot's last item
  // was read (it is free from then on).
  struct Slot {
    std::uint64_t readable_at = 0;
    std::uint64_t free_at = 0;
    T value{};
  };
  // Held inside the channel up to the shipped configurations' depth (1 and 2); deeper FIFOs
  // keep them apart.
  using Slots = boost::container::small_vector<Slot, 2>;
  using Unsettled = boost::container::small_vector<Write, 4>;  // depth + 2 at depth 2

  // What every hand-over touches, first: two cache lines with the slots' handle (counts fit
  // 32 bits: a depth is at most 1,024, a pipeline's slots its latency).
  alignas(64) std::uint32_t m_head = 0;  // the oldest item
  std::uint32_t m_count = 0;
  std::uint32_t m_posted = 0;  // the newest m_posted items were posted and may not be readable yet
  const std::uint32_t m_depth;
  // The latest read's time, or 0 once the kernel has reached it: every slot is free then.
  mutable std::uint64_t m_last_read_at = 0;
  // The kernel times of the events' pending timed notifications, if later than now.
  mutable std::uint64_t m_written_for = 0, m_read_for = 0;
  bool m_reader_reads_ahead = false;
  bool m_writer_posts_ahead = false;
  // Whether the reader (writer) asked for the written (read) event since it was last
  // notified, so may be waiting on it: an event nobody waits on is not notified.
  mutable bool m_reader_waits = false;
  mutable bool m_writer_waits = false;
  int m_high_water = 0;
  std::uint64_t m_writes = 0, m_reads = 0;
  std::uint32_t m_unsettled_head = 0, m_unsettled_count = 0;
  Traced<int> m_fill;
  Slots m_slots;          // a ring of `depth` slots
  Unsettled m_unsettled;  // a ring: writes in time order, their count not settled
  mutable sc_core::sc_event m_written_event, m_read_event;
};

}  // namespace raycross
