// The shared ROM's grant calendar, as both engines book it (model/blocks/rom.h's contract):
// requests are booked in order of (cycle, lane), each read in the earliest cycle at or after its
// request with a free port, after the reads booked before it.
//
// Booked in that order, the calendar from the current request's cycle on is always some full
// cycles, one partly used cycle, then free ones. So it is one number, the first free read slot
// (cycle * ports + port), and a booking is O(reads).
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "architecture/timing.h"

namespace raycross {

struct RomStats {
  std::uint64_t reads = 0;
  std::uint64_t port_cycles_used = 0;  // read slots granted (one port for one cycle each)
  std::uint64_t wait_cycles = 0;       // sum over reads of grant cycle - request cycle
  std::uint64_t max_wait = 0;
};

class RomCalendar {
 public:
  explicit RomCalendar(Cycles ports) : m_ports(ports) {}

  struct Booking {
    std::uint64_t first_slot;  // read i is granted in cycle slot_cycle(first_slot + i)
    Cycles last;               // the cycle the last read is granted in (`at` for none)
  };
  // Books `reads` reads asked in cycle `at`, no earlier than the request booked before it.
  Booking book(Cycles at, unsigned reads, RomStats& stats) {
    if (at < m_last_request) throw std::logic_error("RomCalendar: a request after a later one");
    m_last_request = at;
    const std::uint64_t first = std::max(m_next_slot, at * m_ports);
    m_next_slot = first + reads;
    stats.reads += reads;
    stats.port_cycles_used += reads;
    // One division a booking: the reads fill the first read's cycle from its port on, then
    // whole cycles.
    Cycles cycle = slot_cycle(first), last = at;
    std::uint64_t port = first - cycle * m_ports;
    for (unsigned r = 0; r < reads; ++r) {
      stats.wait_cycles += cycle - at;
      last = cycle;
      if (++port == m_ports) port = 0, ++cycle;
    }
    stats.max_wait = std::max<std::uint64_t>(stats.max_wait, last - at);
    return {first, last};
  }
  Cycles slot_cycle(std::uint64_t slot) const { return slot / m_ports; }

 private:
  Cycles m_ports;
  std::uint64_t m_next_slot = 0;  // the first free read slot
  Cycles m_last_request = 0;
};

}  // namespace raycross
