#include "model/blocks/rom.h"

#include "model/systemc.h"

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace raycross {
namespace {
// The ROM's order of requests: by cycle, then lane.
bool before(const RomRequest& a, const RomRequest& b) {
  return a.cycle != b.cycle ? a.cycle < b.cycle : a.lane < b.lane;
}
}  // namespace

Rom::Rom(sc_core::sc_module_name name, const ModelContext& ctx)
    : sc_core::sc_module(name),
      m_ctx(ctx),
      m_calendar(ctx.timing.rom_ports > 0 ? ctx.timing.rom_ports : 1),
      m_half_cycle(sc_core::sc_time::from_value(ctx.period.value() / 2)),
      m_least_mtr2_latency(ctx.timing.mtr2_latency()) {
  m_words_ahead = RomWordsAhead::for_pass(ctx.lookups, ctx.config.rom);
  if (m_ctx.tracer) {
    m_ctx.tracer->add(m_ports_in_use, std::string(this->name()) + ".ports_in_use");
    RAYCROSS_THREAD(Rom, trace_thread);
    RAYCROSS_METHOD(Rom, half_cycle_method);
    sensitive << m_asked;
    dont_initialize();
  } else if (m_ctx.timing.rom_ports > 0) {
    RAYCROSS_METHOD(Rom, book_ahead_method);
    sensitive << m_book_ahead;
    dont_initialize();
  }
}

Cycles Rom::read(std::size_t lane, unsigned reads) {
  if (m_ctx.timing.rom_ports == 0) {
    // Every lane has a private ROM with a port per read: no contention, nothing to book.
    stats.reads += reads;
    stats.port_cycles_used += reads;
    return m_ctx.now() + m_ctx.timing.rom_latency;
  }
  RomRequest request;
  request.lane = lane;
  request.reads = reads;
  ask(request);
  // Half a cycle on: every lane that asks in this cycle has asked by then. The first of them to
  // resume arbitrates for all; the wait is the caller's, as in a TLM-2.0 b_transport, so the
  // arbitration costs no process switch of its own.
  wait(m_half_cycle);
  return granted(request);
}

void Rom::ask(RomRequest& request) {
  if (!m_ahead.empty()) throw std::logic_error("Rom::ask: requests asked ahead are pending");
  request.cycle = m_ctx.now();
  request.granted = false;
  if (m_ctx.timing.rom_ports == 0) {
    request.ready = read(request.lane, request.reads);
    request.granted = true;
    return;
  }
  const std::uint64_t at = kernel_ticks();
  // Requests of an earlier time are all in: they are granted before this cycle's.
  if (!m_pending.empty() && m_pending_at < at) arbitrate();
  if (m_pending.empty()) {
    m_pending_at = at;
    if (m_ctx.tracer) m_asked.notify(m_half_cycle);
  }
  m_pending.push_back(&request);
}

void Rom::ask_ahead(RomRequest& request) {
  if (m_ctx.timing.rom_ports == 0 || m_ctx.tracer || !m_pending.empty())
    throw std::logic_error("Rom::ask_ahead: the ROM books in the kernel's time");
  if (request.cycle < m_ctx.now()) throw std::logic_error("Rom::ask_ahead: a past cycle");
  request.granted = false;
  if (m_ahead.empty() || !before(request, *m_ahead.back())) {
    m_ahead.push_back(&request);  // the usual case: after every request asked before it
  } else {
    auto place = std::prev(m_ahead.end());
    while (place != m_ahead.begin() && before(request, **std::prev(place))) --place;
    m_ahead.insert(place, &request);
  }
  if (!m_book_ahead_in_delta) {
    m_book_ahead_in_delta = true;
    m_book_ahead.notify(sc_core::SC_ZERO_TIME);  // overrides a timed notification
  }
}

void Rom::book_ahead_method() {
  m_book_ahead_in_delta = false;
  if (m_ahead.empty()) return;
  // A process still to run at this time could ask for any cycle from now on.
  if (sc_core::sc_pending_activity_at_current_time())
    return book_ahead_later(sc_core::SC_ZERO_TIME);
  // Every block now waits on a booking, or on a kernel time no earlier than the next activity:
  // no request can come before the earlier of the earliest booking's latency and that time.
  const sc_core::sc_time to_next = sc_core::sc_time_to_pending_activity();
  const Cycles next_activity = m_ctx.cycle_of(kernel_ticks() + to_next.value());
  const Cycles bound = std::min(m_ahead.front()->cycle + m_least_mtr2_latency, next_activity);
  bool booked = false;
  while (!m_ahead.empty() && m_ahead.front()->cycle < bound) {
    RomRequest* r = m_ahead.front();
    m_ahead.pop_front();
    r->ready = book(r->cycle, r->reads);
    r->granted = true;
    if (r->on_booked) r->on_booked->notify();
    r->on_booked = nullptr;
    booked = true;
  }
  if (m_ahead.empty()) return;
  // After these bookings' consequences have run; or, if none, once the next activity has.
  book_ahead_later(booked ? sc_core::SC_ZERO_TIME : to_next);
}

void Rom::book_ahead_later(const sc_core::sc_time& delay) {
  m_book_ahead_in_delta = delay == sc_core::SC_ZERO_TIME;
  m_book_ahead.notify(delay);
}

void Rom::half_cycle_method() {
  if (!m_pending.empty()) arbitrate();
}

Cycles Rom::granted(RomRequest& request) {
  if (!request.granted) {
    if (!m_ahead.empty())
      throw std::logic_error("Rom::granted: a request asked ahead is not booked");
    if (kernel_ticks() == m_pending_at)
      throw std::logic_error("Rom::granted: called in the cycle of the request");
    arbitrate();
  }
  return request.ready;
}

void Rom::arbitrate() {
  // In lane order, whatever order the kernel ran the lanes in.
  std::sort(m_pending.begin(), m_pending.end(),
            [](const RomRequest* a, const RomRequest* b) { return a->lane < b->lane; });
  for (RomRequest* r : m_pending) {
    r->ready = book(r->cycle, r->reads);
    r->granted = true;
  }
  m_pending.clear();
}

Cycles Rom::book(Cycles now, unsigned reads) {
  const RomCalendar::Booking b = m_calendar.book(now, reads, stats);
  if (m_ctx.tracer) {
    // The ports each cycle of the booking takes, set once per cycle as the VCD shows it.
    for (std::uint64_t s = b.first_slot, end = b.first_slot + reads; s < end;) {
      const Cycles cycle = m_calendar.slot_cycle(s);
      const std::uint64_t next = std::min<std::uint64_t>(end, (cycle + 1) * m_ctx.timing.rom_ports);
      const std::uint32_t in_use = m_trace_plan[cycle] += static_cast<std::uint32_t>(next - s);
      if (cycle == now) m_ports_in_use.set(in_use);
      s = next;
    }
    m_booked.notify(sc_core::SC_ZERO_TIME);
  }
  return b.last + m_ctx.timing.rom_latency;
}

void Rom::trace_thread() {
  // Replays the grant calendar into the VCD; a cycle's entry stays until time has passed it,
  // because lanes may still book reads in the cycle being shown.
  for (;;) {
    const Cycles now = m_ctx.now();
    while (!m_trace_plan.empty() && m_trace_plan.begin()->first < now)
      m_trace_plan.erase(m_trace_plan.begin());
    if (m_trace_plan.empty()) {
      m_ports_in_use.set(0);
      wait(m_booked);
      continue;
    }
    const auto first = m_trace_plan.begin();
    if (first->first > now) {
      m_ports_in_use.set(0);
      wait(m_ctx.until(first->first - now));
      continue;
    }
    m_ports_in_use.set(first->second);
    wait(m_ctx.until(1));
  }
}

}  // namespace raycross
