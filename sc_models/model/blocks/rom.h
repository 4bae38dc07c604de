// Block ROM: the sin/cos tables MTR2 reads, shared by all lanes.
//
// Timing contract. The ROM grants up to `rom.ports` reads per cycle; a read granted in cycle c
// delivers its (sin, cos) pair at c + `rom.latency`. One object needs three reads (psi, theta,
// gamma), six with linear interpolation (two nodes per angle, then M1 + A1 after the data).
// Lanes asking in the same cycle contend and are served in lane order (lane 0 first);
// reads that do not fit go to the next cycles with a free port, after those already granted.
// `rom.ports` = 0 gives every lane a private three-port ROM: no contention.
// Arbitration runs once per cycle in which someone asks, half a cycle after the requests (the
// kernel counts two ticks a cycle, model_context.h), when every request of that cycle is in
// whatever order the kernel ran the lanes; it books a grant calendar, so no process wakes on
// idle cycles. The lanes' MTR2s reach the ROM through a port on RomReadIf; a read waits for its
// grant in the asking lane's thread. A lane that needs its grants only in a later cycle asks
// without waiting (ask(), then granted()): the cycle's requests are then booked together once
// the cycle is over, by the first ask of a later cycle or the first granted() call, whichever
// comes first, still in lane order. In a traced run the ROM books them itself at the half
// cycle, so that the VCD shows the ports in use in the cycle they are used.
// Untraced, sequential MTR2s read ahead of the kernel's time (lane_block.h) and ask for the
// cycle they accept their object in, however far ahead that is (ask_ahead()). The ROM books
// those requests in the same order, (cycle, lane), once no lane can still ask for an earlier
// one. When nothing is left to run at the kernel's time, every block waits on a booking or on a
// later kernel time, so what any block does next comes at least MTR2's least latency
// (rom.latency + its arithmetic, at least a cycle) after the earliest request waiting, or at
// that later time. The requests before both are booked together, in a delta cycle of their own,
// into the grant calendar both engines keep (architecture/rom_calendar.h), and the MTR2s that
// wait for theirs are woken.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <vector>

#include <systemc>

#include "architecture/rom_calendar.h"
#include "model/model_context.h"
#include "model/resource_reporter.h"
#include "model/rom_words_ahead.h"

namespace raycross {

// One lane's request for reads in one cycle, held by the lane until it is granted.
struct RomRequest {
  std::size_t lane = 0;
  unsigned reads = 0;
  Cycles cycle = 0;  // when it was asked
  Cycles ready = 0;  // once granted: the cycle the last read's data is ready
  bool granted = false;
  // Asked ahead of the kernel's time: the event the booking notifies, when the asker waits for
  // it (null when it does not).
  sc_core::sc_event* on_booked = nullptr;
};

// What MTR2 asks of the ROM.
class RomReadIf : public virtual sc_core::sc_interface {
 public:
  // Asks for request.reads reads in this cycle and returns at once; `request` must stay alive
  // until granted() has returned.
  virtual void ask(RomRequest& request) = 0;
  // Called in a later cycle than the ask: the cycle the last read's data is ready.
  virtual Cycles granted(RomRequest& request) = 0;
  // Called from a lane's thread at the start of a cycle: asks for `reads` reads in that cycle
  // and returns, within it, the cycle at which the last one's data is ready (at least one
  // cycle later: rom.latency >= 1).
  virtual Cycles read(std::size_t lane, unsigned reads) = 0;
  // For an MTR2 that reads ahead of the kernel's time: asks for request.reads reads in cycle
  // request.cycle, now or later, and returns at once; request.granted is set, and
  // request.on_booked notified, once it is booked. Not mixed with ask() or read() in one run.
  virtual void ask_ahead(RomRequest& request) = 0;
  // The (sin, cos) pairs the reads return for an object.
  virtual PoseSinCos lookup(std::uint32_t object) const = 0;
};

class Rom : public sc_core::sc_module, public RomReadIf, public ResourceReporter {
 public:
  Rom(sc_core::sc_module_name name, const ModelContext& ctx);

  Cycles read(std::size_t lane, unsigned reads) override;
  void ask(RomRequest& request) override;
  Cycles granted(RomRequest& request) override;
  void ask_ahead(RomRequest& request) override;
  PoseSinCos lookup(std::uint32_t object) const override {
    return m_words_ahead ? (*m_words_ahead)(object) : m_ctx.lookups[object];
  }
  // Reads of the ideal ROM's words answered by the second core's computing them ahead, and
  // those computed when read (none without it).
  std::uint64_t words_ahead_hits() const { return m_words_ahead ? m_words_ahead->hits() : 0; }
  std::uint64_t words_ahead_misses() const { return m_words_ahead ? m_words_ahead->misses() : 0; }

  RomStats stats;
  ResourceCount resources() const override { return rom_resources(m_ctx.config, m_ctx.plan); }

 private:
  void arbitrate();  // books every pending request, all of one cycle, in lane order
  void trace_thread();
  void half_cycle_method();  // traced runs: books the cycle's requests
  void book_ahead_method();  // books the requests asked ahead that no request can precede
  void book_ahead_later(const sc_core::sc_time& delay);
  Cycles book(Cycles now, unsigned reads);

  const ModelContext& m_ctx;
  RomCalendar m_calendar;
  // Tracing only: ports in use per future cycle, replayed into the VCD by trace_thread.
  std::map<Cycles, std::uint32_t> m_trace_plan;
  std::vector<RomRequest*> m_pending;  // requests of one cycle, not yet booked
  std::uint64_t m_pending_at = 0;      // their kernel time
  sc_core::sc_time m_half_cycle;
  sc_core::sc_event m_booked;
  sc_core::sc_event m_asked;  // traced runs: notified for the half cycle after a first ask
  // Requests asked ahead, not yet booked, in (cycle, lane) order: most come later than every
  // one before them, so each goes in at or near the back.
  std::deque<RomRequest*> m_ahead;
  Cycles m_least_mtr2_latency;  // from a grant's request to the matrix: the lookahead
  sc_core::sc_event m_book_ahead;
  bool m_book_ahead_in_delta = false;  // m_book_ahead is notified for the next delta cycle
  Traced<std::uint32_t> m_ports_in_use;
  // One ray's pass over many objects with the ideal ROM: its words computed on the second core
  // ahead of the reads (rom_words_ahead.h).
  std::unique_ptr<RomWordsAhead> m_words_ahead;
};

}  // namespace raycross
