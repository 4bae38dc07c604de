// The shared ROM's grant calendar (architecture/rom_calendar.h): requests booked in (cycle, lane)
// order against a calendar of ports per cycle, and the statistics of their waits.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "architecture/rom_calendar.h"

namespace raycross {
namespace {

TEST(RomCalendar, ReadsFillTheRequestCycleThenTheNextOnesAfterEarlierGrants) {
  RomCalendar calendar(2);
  RomStats stats;
  // Cycle 10: ports 0 and 1, then cycle 11's port 0.
  EXPECT_EQ(calendar.book(10, 3, stats).last, 11u);
  // Cycle 10 asked again: after them, cycle 11's port 1 and cycle 12.
  const RomCalendar::Booking b = calendar.book(10, 3, stats);
  EXPECT_EQ(b.first_slot, 23u);
  EXPECT_EQ(calendar.slot_cycle(b.first_slot), 11u);
  EXPECT_EQ(b.last, 12u);
  // A later cycle with free ports waits for nothing.
  EXPECT_EQ(calendar.book(20, 2, stats).last, 20u);
  EXPECT_EQ(stats.reads, 8u);
  EXPECT_EQ(stats.port_cycles_used, 8u);
  EXPECT_EQ(stats.wait_cycles, (0u + 0 + 1) + (1 + 2 + 2) + 0);
  EXPECT_EQ(stats.max_wait, 2u);
}

TEST(RomCalendar, NoReadsAreGrantedInTheRequestCycle) {
  RomCalendar calendar(1);
  RomStats stats;
  EXPECT_EQ(calendar.book(7, 0, stats).last, 7u);
  EXPECT_EQ(stats.max_wait, 0u);
}

TEST(RomCalendar, ARequestBeforeOneBookedIsRefused) {
  RomCalendar calendar(3);
  RomStats stats;
  calendar.book(5, 3, stats);
  EXPECT_THROW(calendar.book(4, 3, stats), std::logic_error);
}

// Against a calendar of ports per cycle: each read in the earliest cycle from its request on
// with a port free.
TEST(RomCalendar, AgreesWithPortsCountedPerCycle) {
  std::mt19937 rng(2017);
  auto pick = [&rng](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  for (int run = 0; run < 50; ++run) {
    const Cycles ports = static_cast<Cycles>(pick(1, 5));
    RomCalendar calendar(ports);
    RomStats stats, want;
    std::map<Cycles, Cycles> used;
    Cycles at = 0;
    for (int k = 0; k < 200; ++k) {
      at += static_cast<Cycles>(pick(0, 3));
      const unsigned reads = static_cast<unsigned>(pick(0, 7));
      Cycles cycle = at, last = at;
      for (unsigned r = 0; r < reads; ++r) {
        while (used[cycle] == ports) ++cycle;
        ++used[cycle];
        want.wait_cycles += cycle - at;
        last = cycle;
      }
      want.max_wait = std::max<std::uint64_t>(want.max_wait, last - at);
      ASSERT_EQ(calendar.book(at, reads, stats).last, last) << "run " << run << " request " << k;
    }
    EXPECT_EQ(stats.wait_cycles, want.wait_cycles);
    EXPECT_EQ(stats.max_wait, want.max_wait);
  }
}

}  // namespace
}  // namespace raycross
