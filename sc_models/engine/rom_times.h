// The shared ROM's grant calendar as the fast engine computes it (model/blocks/rom.h's
// contract): requests are booked in order of (cycle, lane), each read in the earliest cycle at
// or after its request with a free port, after the reads booked before it.
//
// Booked in that order, the calendar from the current request's cycle on is always some full
// cycles, one partly used cycle, then free ones. So it is one number, the first free read slot
// (cycle * ports + port), and a booking is O(reads). The engine learns requests in object order,
// not in time order; it books the earliest pending request only when nothing else can move
// (fast_engine.cpp says why no unknown request can come before it then). Pending requests sit
// in a heap: O(log lanes) per object.
#pragma once

#include <cstdint>
#include <functional>
#include <queue>
#include <tuple>
#include <vector>

#include "model/blocks/rom.h"
#include "model/model_context.h"

namespace raycross {

class RomTimes {
 public:
  RomTimes(Cycles ports, unsigned reads_per_object) : m_ports(ports), m_reads(reads_per_object) {}

  struct Request {
    Cycles at;           // the cycle MTR2 accepted the object and asked
    std::uint64_t lane;  // lanes asking in one cycle are served in lane order
    std::uint64_t item;  // the object's place in its lane
    bool operator>(const Request& o) const {
      return std::tie(at, lane, item) > std::tie(o.at, o.lane, o.item);
    }
  };

  void request(const Request& r) { m_pending.push(r); }
  bool pending() const { return !m_pending.empty(); }

  struct Grant {
    Request request;
    Cycles last;  // the cycle the last read was granted
  };
  // Books the earliest pending request.
  Grant grant_next(RomStats& stats) {
    const Request r = m_pending.top();
    m_pending.pop();
    const std::uint64_t start = std::max(m_next_slot, r.at * m_ports);
    Cycles last = r.at;
    for (std::uint64_t s = start; s < start + m_reads; ++s) {
      last = s / m_ports;
      stats.wait_cycles += last - r.at;
    }
    m_next_slot = start + m_reads;
    stats.reads += m_reads;
    stats.port_cycles_used += m_reads;
    stats.max_wait = std::max<std::uint64_t>(stats.max_wait, last - r.at);
    return {r, last};
  }

 private:
  Cycles m_ports;
  unsigned m_reads;
  std::uint64_t m_next_slot = 0;  // the first free read slot
  std::priority_queue<Request, std::vector<Request>, std::greater<Request>> m_pending;
};

}  // namespace raycross
