// The memory layer against what its contract implies by hand: DramTiming's channels, bandwidth
// and latency, the record stream's bursts, the records' layout, and the fetch rules of
// FetchTimes (memory/dram_timing.h).
#include <gtest/gtest.h>

#include "architecture/dispatch_order.h"
#include "memory/dram_timing.h"
#include "memory/record_layout.h"

namespace raycross {
namespace {

MemoryConfig memory(double bandwidth, int latency, int burst, int channels = 1,
                    int outstanding = 16, int buffer = 1 << 20) {
  MemoryConfig m;
  m.kind = MemoryKind::dram;
  m.bandwidth = bandwidth;
  m.latency = latency;
  m.burst = burst;
  m.channels = channels;
  m.max_outstanding = outstanding;
  m.buffer = buffer;
  return m;
}

TEST(DramTiming, BackToBackRequestsOnOneChannelStreamAtTheBandwidth) {
  // 64-byte bursts at 16 bytes a cycle: each takes 4 cycles of the channel.
  DramTiming t(memory(16.0, 10, 64));
  for (Cycles n = 0; n < 8; ++n) EXPECT_EQ(t.respond(n, 64 * n), 4 * (n + 1) + 10) << n;
}

TEST(DramTiming, AnIdleChannelAnswersAfterItsTransferAndTheLatency) {
  DramTiming t(memory(16.0, 10, 64));
  EXPECT_EQ(t.respond(100, 0), 100 + 4 + 10);
  EXPECT_EQ(t.respond(1000, 64), 1000 + 4 + 10);
}

TEST(DramTiming, ChannelsInterleaveByAddressAndEachHasItsShare) {
  // Two channels of 8 bytes a cycle each: bursts 0, 2, 4 on channel 0, 1, 3, 5 on channel 1.
  DramTiming t(memory(16.0, 0, 64, 2));
  EXPECT_EQ(t.respond(0, 0), 8u);
  EXPECT_EQ(t.respond(0, 64), 8u);
  EXPECT_EQ(t.respond(0, 128), 16u);
  EXPECT_EQ(t.respond(0, 192), 16u);
}

TEST(DramTiming, FractionalBandwidthAccumulatesWithoutDrift) {
  // 25.6 bytes a cycle: 10 bursts of 64 bytes take exactly 25 cycles.
  DramTiming t(memory(25.6, 0, 64));
  Cycles last = 0;
  for (int n = 0; n < 10; ++n) last = t.respond(0, 64u * static_cast<unsigned>(n));
  EXPECT_EQ(last, 25u);
}

TEST(RecordStream, RecordsLieBackToBackAcrossBursts) {
  // Records of 24 bytes in 64-byte bursts: record 2 spans bytes 48..71, bursts 0 and 1.
  const RecordStream s({0, 24, 48, 72, 96}, 64);
  EXPECT_EQ(s.bursts_per_pass(), 2u);
  EXPECT_EQ(s.first_burst(2), 0u);
  EXPECT_EQ(s.last_burst(2), 1u);
  EXPECT_EQ(s.first_burst(3), 1u);
  EXPECT_EQ(s.last_burst(3), 1u);
}

TEST(RecordStream, RecordsOfOneSizeLieWhereTheirOffsetsSay) {
  // Without a table of offsets, for bursts that are powers of two (a shift) and that are not.
  for (std::uint64_t burst : {1u, 7u, 32u, 64u, 100u, 4096u}) {
    for (std::uint64_t size : {1u, 29u, 64u, 157u, 1181u}) {
      const std::uint64_t records = 1000;
      std::vector<std::uint64_t> offsets(records + 1);
      for (std::uint64_t k = 0; k <= records; ++k) offsets[k] = k * size;
      const RecordStream table(offsets, burst), uniform(records, size, burst);
      ASSERT_EQ(uniform.records(), table.records());
      ASSERT_EQ(uniform.bursts_per_pass(), table.bursts_per_pass()) << burst << " " << size;
      for (std::uint64_t k = 0; k < records; ++k) {
        ASSERT_EQ(uniform.first_burst(k), offsets[k] / burst) << burst << " " << size << " " << k;
        ASSERT_EQ(uniform.last_burst(k), (offsets[k + 1] - 1) / burst) << burst << " " << size;
        ASSERT_EQ(table.first_burst(k), uniform.first_burst(k));
        ASSERT_EQ(table.last_burst(k), uniform.last_burst(k));
      }
    }
  }
}

TEST(FetchTimes, OneRequestACycleWithinTheOutstandingLimit) {
  // One record per burst, two in flight, latency 10, 64 bytes a cycle (one cycle a burst):
  // request g issues at max(g, done(g - 2)).
  const RecordStream s({0, 64, 128, 192, 256}, 64);
  FetchTimes f(memory(64.0, 10, 64, 1, 2), s, 1);
  EXPECT_EQ(f.available(0, 0), 11u);  // issued 0, transfer 1, latency 10
  EXPECT_EQ(f.available(0, 1), 12u);  // issued 1
  EXPECT_EQ(f.available(0, 2), 22u);  // issued at 11, when request 0 returned
  EXPECT_EQ(f.available(0, 3), 23u);
  EXPECT_EQ(f.stats.requests, 4u);
  EXPECT_EQ(f.stats.bytes_read, 256u);
}

TEST(FetchTimes, TheBufferHoldsBackRequestsUntilItsRecordsAreDispatched) {
  // A buffer of three bursts: request 3 waits for record 0 (burst 0) to leave.
  const RecordStream s({0, 64, 128, 192, 256}, 64);
  FetchTimes f(memory(64.0, 0, 64, 1, 16, 3 * 64), s, 1);
  EXPECT_EQ(f.available(0, 0), 1u);
  f.dispatched(0, 0, 50);
  EXPECT_EQ(f.available(0, 1), 2u);
  f.dispatched(0, 1, 60);
  EXPECT_EQ(f.available(0, 2), 3u);
  f.dispatched(0, 2, 70);
  EXPECT_EQ(f.available(0, 3), 51u);  // issued at 50, when burst 0 was emptied
}

TEST(RecordLayout, FieldsFollowWhatTheArchitectureReads) {
  Config c;
  ElaborationPlan plan;
  plan.mtr2 = true;
  plan.to = ToForm::rotate;
  plan.prototypes = 3;
  RecordLayout l = record_layout(c, plan);
  EXPECT_EQ(l.fixed_bits(), 3u * 64 + 3u * 64 + 2u);  // position, angles, prototype index
  EXPECT_EQ(l.bytes(12), 49u);
  c.memory.record_format = FormatKind::fp16;
  c.rom.values = RomValues::table;
  c.rom.entries = 4096;  // angles as 12-bit ROM indices
  l = record_layout(c, plan);
  EXPECT_TRUE(l.angles_as_rom_index);
  EXPECT_EQ(l.fixed_bits(), 3u * 16 + 3u * 12 + 2u);
  c.memory.geometry = GeometryMode::owned;  // plus 4 fp16 values per face
  EXPECT_EQ(record_layout(c, plan).bytes(12), (86u + 12 * 64 + 7) / 8);
  plan.mtr2 = false;
  plan.to = ToForm::none;
  plan.prototypes = 1;
  EXPECT_EQ(record_layout(Config{}, plan).fixed_bits(), 0u);  // nothing varies: no fields
}

TEST(DispatchOrder, ObjectStationaryVisitsEachGroupForEveryRayOfTheBatch) {
  Config c;
  c.dataflow.kind = DataflowKind::object_stationary;
  c.dataflow.ray_batch = 2;
  DispatchOrder order(c, 3, 2);  // rays 0, 1 | 2; groups 0, 1
  std::vector<std::tuple<std::uint32_t, std::uint64_t, std::uint64_t, bool, bool>> got;
  for (GroupVisit v; order.next(v);)
    got.emplace_back(v.ray, v.group, v.pass, v.fetch, v.last_of_ray);
  const decltype(got) want = {{0, 0, 0, true, false}, {1, 0, 0, false, false},
                              {0, 1, 0, true, true},  {1, 1, 0, false, true},
                              {2, 0, 1, true, false}, {2, 1, 1, true, true}};
  EXPECT_EQ(got, want);
  EXPECT_EQ(order.passes(), 2u);
}

}  // namespace
}  // namespace raycross
