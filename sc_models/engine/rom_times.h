// The fast engine's shared ROM (model/blocks/rom.h's contract): requests are booked in order of
// (cycle, lane) into the grant calendar both engines keep (architecture/rom_calendar.h). The
// engine learns requests in object order, not in time order; it books the earliest pending
// request only when nothing else can move (fast_engine.cpp says why no unknown request can come
// before it then). Pending requests sit in a heap: O(log lanes) per object.
#pragma once

#include <cstdint>
#include <functional>
#include <queue>
#include <tuple>
#include <vector>

#include "architecture/rom_calendar.h"

namespace raycross {

class RomTimes {
 public:
  RomTimes(Cycles ports, unsigned reads_per_object)
      : m_calendar(ports), m_reads(reads_per_object) {}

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
    const Cycles last = m_calendar.book(r.at, m_reads, stats).last;
    return {r, last};
  }

 private:
  RomCalendar m_calendar;
  unsigned m_reads;
  std::priority_queue<Request, std::vector<Request>, std::greater<Request>> m_pending;
};

}  // namespace raycross
