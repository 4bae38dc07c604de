// The memory layer against what its contract implies by hand: DramTiming's channels, bandwidth
// and latency, the record stream's bursts, the records' layout, and the fetch rules of
// FetchTimes (memory/dram_timing.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>

#include "architecture/dispatch_order.h"
#include "common/bench.h"
#include "memory/dram_timing.h"
#include "memory/memory_report.h"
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

// The fetch rules of memory/dram_timing.h written out once more, a burst at a time, with a
// completion kept for every burst: what FetchTimes's variants (one channel or several, a
// binding buffer or not, traced or not) must all give.
class FetchRules {
 public:
  FetchRules(const MemoryConfig& m, const RecordStream& s, std::uint64_t passes)
      : m_dram(m),
        m_stream(s),
        m_outstanding(static_cast<std::uint64_t>(m.max_outstanding)),
        m_buffer(static_cast<std::uint64_t>(m.buffer / m.burst)),
        m_freed(s.bursts_per_pass() * passes, 0) {}
  Cycles available(std::uint64_t pass, std::uint64_t k) {
    const std::uint64_t per_pass = m_stream.bursts_per_pass();
    const std::uint64_t last = pass * per_pass + m_stream.last_burst(k);
    while (m_done.size() <= last) {
      const std::uint64_t g = m_done.size();
      Cycles at = m_next;
      if (g >= m_outstanding) at = std::max(at, m_done[g - m_outstanding]);
      if (g >= m_buffer) at = std::max(at, m_freed[g - m_buffer]);
      const std::uint64_t address = (g % per_pass) * m_stream.burst_bytes();
      const Cycles done = m_dram.respond(at, address);
      char line[64];
      std::snprintf(line, sizeof line, "%llu:\tread\t0x%llx\n", static_cast<unsigned long long>(at),
                    static_cast<unsigned long long>(address));
      trace += line;
      m_done.push_back(done);
      m_done_upto.push_back(std::max(done, m_done_upto.empty() ? 0 : m_done_upto.back()));
      m_next = at + 1;
    }
    return m_done_upto[last];
  }
  void dispatched(std::uint64_t pass, std::uint64_t k, Cycles cycle) {
    const std::uint64_t base = pass * m_stream.bursts_per_pass();
    for (std::uint64_t b = m_stream.first_burst(k); b <= m_stream.last_burst(k); ++b)
      m_freed[base + b] = cycle;
  }
  std::uint64_t requests() const { return m_done.size(); }
  std::string trace;  // every request as the memory trace writes it

 private:
  DramTiming m_dram;
  const RecordStream& m_stream;
  std::uint64_t m_outstanding, m_buffer;
  std::vector<Cycles> m_freed, m_done, m_done_upto;
  Cycles m_next = 0;
};

TEST(FetchTimes, EveryVariantFollowsTheRulesBurstForBurst) {
  std::mt19937_64 rng(5);
  const std::string trace_path = testing::TempDir() + "fetch_rules.stl";
  for (int trial = 0; trial < 300; ++trial) {
    const int burst = std::uniform_int_distribution<int>(0, 1)(rng) ? 64 : 48;
    const int channels = std::array<int, 4>{1, 2, 3, 8}[rng() % 4];
    const double bandwidth = std::array<double, 4>{64.0, 25.6, 7.3, 448.0}[rng() % 4];
    const int latency = std::array<int, 3>{0, 7, 100}[rng() % 3];
    const int outstanding = std::array<int, 4>{1, 3, 16, 64}[rng() % 4];
    const std::uint64_t records = 1 + rng() % 300, passes = 1 + rng() % 3;
    const std::uint64_t size = 1 + rng() % 700;  // up to 15 bursts a record
    std::vector<std::uint64_t> offsets{0};
    for (std::uint64_t k = 0; k < records; ++k) offsets.push_back(offsets.back() + 1 + rng() % 700);
    const bool uniform = rng() % 2 != 0;
    const RecordStream stream = uniform ? RecordStream(records, size, burst)
                                        : RecordStream(offsets, static_cast<std::uint64_t>(burst));
    // A buffer just big enough for the largest record, or one that holds the whole run.
    std::uint64_t spans = 0;
    for (std::uint64_t k = 0; k < records; ++k)
      spans = std::max(spans, stream.last_burst(k) - stream.first_burst(k) + 1);
    const std::uint64_t buffer_bursts =
        rng() % 3 == 0 ? stream.bursts_per_pass() * passes : spans + 1 + rng() % 40;
    const MemoryConfig m = memory(bandwidth, latency, burst, channels, outstanding,
                                  static_cast<int>(buffer_bursts) * burst);
    const bool traced = rng() % 4 == 0;
    MemoryTrace trace(trace_path);
    FetchTimes fetch(m, stream, passes, traced ? &trace : nullptr);
    FetchRules rules(m, stream, passes);
    Cycles distributor = 0;
    for (std::uint64_t pass = 0; pass < passes; ++pass) {
      for (std::uint64_t k = 0; k < records; ++k) {
        const Cycles in_buffer = rules.available(pass, k);
        ASSERT_EQ(fetch.available(pass, k), in_buffer)
            << "trial " << trial << " pass " << pass << " record " << k;
        // The lane takes it then or a few cycles later: back-pressure moves the buffer's slots.
        distributor = std::max(distributor + 1, in_buffer) + rng() % 4;
        fetch.dispatched(pass, k, distributor);
        rules.dispatched(pass, k, distributor);
      }
    }
    EXPECT_EQ(fetch.stats.requests, rules.requests()) << trial;
    if (traced) {
      trace.publish();
      std::ifstream in(trace_path);
      const std::string written((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
      EXPECT_EQ(written, rules.trace) << trial;  // every request's cycle and address
    }
  }
}

// Long runs on the presets' memories and on odd ones, the distributor now keeping up and now
// falling behind (so that the buffer binds): the steady state's answers must be the rules'
// answers, record for record, and it must answer most requests of the memory-bound stretches.
TEST(FetchTimes, TheSteadyStateAnswersWhatTheRulesGive) {
  struct Memory {
    double bandwidth;
    int latency, channels, outstanding;
  };
  const std::array<Memory, 6> memories{{
      {25.6, 100, 1, 64},   // DDR4-3200 at 1 GHz: the channel binds
      {448.0, 100, 8, 64},  // GDDR6: the requests in flight bind
      {460.8, 40, 8, 16},
      {7.3, 7, 3, 5},
      {64.0, 0, 1, 1},
      {25.6, 100, 2, 64},
  }};
  std::mt19937_64 rng(11);
  std::uint64_t steady = 0, requests = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Memory& mem = memories[static_cast<std::size_t>(trial / 2) % memories.size()];
    const std::uint64_t burst = 64, records = 500 + rng() % 3000, passes = 1 + rng() % 3;
    std::vector<std::uint64_t> offsets{0};
    const std::uint64_t widest = 40 + rng() % 1300;
    for (std::uint64_t k = 0; k < records; ++k)
      offsets.push_back(offsets.back() + (rng() % 4 == 0 ? widest : 1 + rng() % widest));
    const bool uniform = trial % 3 == 0;
    const RecordStream stream =
        uniform ? RecordStream(records, widest, burst) : RecordStream(offsets, burst);
    std::uint64_t spans = 0;
    for (std::uint64_t k = 0; k < records; ++k)
      spans = std::max(spans, stream.last_burst(k) - stream.first_burst(k) + 1);
    // A buffer that binds even while the lanes keep up, or one that binds only when they fall
    // behind.
    const bool roomy = trial % 2 != 0;
    const std::uint64_t buffer = spans + (roomy ? 128 + rng() % 300 : 1 + rng() % 40);
    const MemoryConfig m = memory(mem.bandwidth, mem.latency, static_cast<int>(burst), mem.channels,
                                  mem.outstanding, static_cast<int>(buffer * burst));
    FetchTimes fetch(m, stream, passes);
    FetchRules rules(m, stream, passes);
    Cycles distributor = 0;
    int slow = 0;  // records left in a stretch where the lanes fall behind
    for (std::uint64_t pass = 0; pass < passes; ++pass) {
      for (std::uint64_t k = 0; k < records; ++k) {
        const Cycles in_buffer = rules.available(pass, k);
        ASSERT_EQ(fetch.available(pass, k), in_buffer)
            << "trial " << trial << " pass " << pass << " record " << k;
        if (slow == 0 && rng() % 500 == 0) slow = 1 + static_cast<int>(rng() % 200);
        distributor = std::max(distributor + 1, in_buffer) + (slow > 0 ? 20 + rng() % 60 : 0);
        if (slow > 0) --slow;
        fetch.dispatched(pass, k, distributor);
        rules.dispatched(pass, k, distributor);
      }
    }
    ASSERT_EQ(fetch.stats.requests, rules.requests()) << trial;
    ASSERT_EQ(fetch.stats.last_response, rules.available(passes - 1, records - 1)) << trial;
    // The 7.3 bytes a cycle of memory 3 do not come round to whole cycles in a period.
    if (roomy && mem.bandwidth != 7.3) {
      steady += fetch.steady_requests();
      requests += fetch.stats.requests;
    }
  }
  EXPECT_GT(steady, requests * 6 / 10);  // and not all: the slow stretches are stepped
  EXPECT_LT(steady, requests);
}

TEST(FetchTimes, ARecordAskedForOutOfOrderIsALogicError) {
  const RecordStream s({0, 64, 128, 192, 256}, 64);
  FetchTimes f(memory(64.0, 10, 64), s, 1);
  f.available(0, 2);
  EXPECT_EQ(f.available(0, 2), f.available(0, 2));  // the same record again is fine
  EXPECT_THROW(f.available(0, 0), std::logic_error);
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

// The report's record sizes come from the objects' counts per prototype: the same as summed
// object by object, on owned records whose size grows with the faces.
TEST(MemoryReport, RecordBytesAreTheObjectsOwnSummedObjectByObject) {
  Config c = tb::timing_config();
  c.memory.geometry = GeometryMode::owned;
  Scene s;
  for (std::size_t f : {4u, 9u, 17u}) s.prototypes.push_back(tb::padded_box(f));
  std::mt19937 rng(5);
  for (int i = 0; i < 57; ++i) {
    Object o;
    o.prototype = static_cast<std::uint32_t>(rng() % 3);
    o.position = {0, 0, 3.0 + i};
    s.objects.push_back(o);
  }
  s.rays.push_back({{0, 0, 0}, {0, 0, 1}});
  s.rays.push_back({{0.1, 0, 0}, {0, 0, 1}});
  const RecordLayout layout = record_layout(c, full_architecture(c));
  std::uint64_t sum = 0, widest = 0;
  for (const Object& o : s.objects) {
    const std::uint64_t b = layout.bytes(s.prototypes[o.prototype].faces.size());
    sum += b;
    widest = std::max(widest, b);
  }
  ASSERT_NE(layout.bytes(4), layout.bytes(17));
  const nlohmann::json j =
      memory_report(c, s, layout, 2, FetchStats{}, 1000, objects_per_prototype(s));
  EXPECT_EQ(j["bytes_per_pass"].get<std::uint64_t>(), sum);
  EXPECT_EQ(j["bytes_read"].get<std::uint64_t>(), 2 * sum);  // ideal memory: once per pass
  EXPECT_EQ(j["record_bytes_max"].get<std::uint64_t>(), widest);
  EXPECT_DOUBLE_EQ(j["record_bytes"].get<double>(),
                   static_cast<double>(sum) / static_cast<double>(s.objects.size()));
}

}  // namespace
}  // namespace raycross
