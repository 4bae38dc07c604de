// Block ROM: sin/cos values (ideal and table, index rounding and wrap, word quantisation) and
// the shared-port arbitration (lane order, contention, latency).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "common/bench.h"
#include "model/blocks/rom.h"

namespace raycross {
namespace {

TEST(SinCosDegrees, QuarterTurnsAreExact) {
  const double angles[] = {0, 90, 180, 270, 360, -90, -180, 450, 720, -720};
  const double sines[] = {0, 1, 0, -1, 0, -1, 0, 1, 0, 0};
  const double cosines[] = {1, 0, -1, 0, 1, 0, -1, 0, 1, 1};
  for (int i = 0; i < 10; ++i) {
    const SinCos sc = sincos_degrees(angles[i]);
    EXPECT_EQ(sc.sin, sines[i]) << angles[i];
    EXPECT_EQ(sc.cos, cosines[i]) << angles[i];
    EXPECT_FALSE(std::signbit(sc.sin) && sc.sin == 0.0) << "no -0.0 at " << angles[i];
    EXPECT_FALSE(std::signbit(sc.cos) && sc.cos == 0.0) << "no -0.0 at " << angles[i];
  }
}

TEST(SinCosDegrees, AgreesWithLibmWithinAnUlpOrTwo) {
  for (double a = -725.0; a <= 725.0; a += 0.37) {
    const SinCos sc = sincos_degrees(a);
    const double rad = a * 3.14159265358979323846 / 180.0;
    EXPECT_NEAR(sc.sin, std::sin(rad), 1e-14) << a;
    EXPECT_NEAR(sc.cos, std::cos(rad), 1e-14) << a;
    EXPECT_NEAR(sc.sin * sc.sin + sc.cos * sc.cos, 1.0, 4e-16) << a;
  }
}

TEST(SinCosDegrees, TinyNegativeAngleWrapsToZero) {
  const SinCos sc = sincos_degrees(-1e-300);
  EXPECT_EQ(sc.cos, 1.0);
  EXPECT_LE(std::fabs(sc.sin), 1e-300);
}

RomConfig table(int entries, int frac_bits = 0) {
  RomConfig c;
  c.values = RomValues::table;
  c.entries = entries;
  c.word_frac_bits = frac_bits;
  return c;
}

// The ROM's angle reduction skips fmod inside (-360, 360): bit for bit fmod's result there and
// everywhere else, signed zeros, the edges and huge angles included.
TEST(SinCosDegrees, Fmod360IsFmodBitForBit) {
  std::vector<double> angles = {0.0,
                                -0.0,
                                360.0,
                                -360.0,
                                359.99999999999994,
                                -359.99999999999994,
                                720.0,
                                1e300,
                                -1e300,
                                5e-324,
                                -5e-324,
                                180.0,
                                90.0,
                                1e16,
                                -7e15};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1500.0, 1500.0);
  for (int i = 0; i < 100000; ++i) angles.push_back(u(rng));
  for (double a : angles) {
    const double want = std::fmod(a, 360.0), got = fmod_360(a);
    ASSERT_EQ(std::memcmp(&want, &got, sizeof(double)), 0) << a;
  }
}

TEST(SinCosDegrees, RoundHalfEvenIsNearbyintBitForBit) {
  std::vector<double> xs = {0.0,
                            -0.0,
                            0.5,
                            -0.5,
                            1.5,
                            -1.5,
                            2.5,
                            -2.5,
                            0.49999999999999994,
                            -0.49999999999999994,
                            4503599627370495.5,
                            -4503599627370495.5,
                            4503599627370496.0,
                            9007199254740993.0,
                            1e300,
                            -1e300,
                            5e-324,
                            -5e-324,
                            std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity()};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-70000.0, 70000.0);
  for (int i = 0; i < 100000; ++i) {
    xs.push_back(u(rng));
    xs.push_back(std::floor(u(rng)) + 0.5);  // a tie
  }
  for (double x : xs) {
    const double want = std::nearbyint(x), got = round_half_even(x);
    ASSERT_EQ(std::memcmp(&want, &got, sizeof(double)), 0) << x;
  }
}

TEST(SinCosTable, IndexRoundsToNearestNodeAndWraps) {
  const SinCosRom rom(table(8));  // 45-degree step
  EXPECT_EQ(rom.index_of(0), 0u);
  EXPECT_EQ(rom.index_of(22.4), 0u);
  EXPECT_EQ(rom.index_of(22.6), 1u);
  EXPECT_EQ(rom.index_of(359.0), 0u);  // wraps: entry 8 is entry 0
  EXPECT_EQ(rom.index_of(360.0), 0u);
  EXPECT_EQ(rom.index_of(-45.0), 7u);
  EXPECT_EQ(rom.index_of(-180.0), 4u);
  EXPECT_EQ(rom.index_of(-0.0), 0u);
  EXPECT_EQ(rom.index_of(725.0), 0u);
  EXPECT_DOUBLE_EQ(rom.step_degrees(), 45.0);
}

TEST(SinCosTable, NodesOnQuarterTurnsHoldExactValues) {
  const SinCosRom rom(table(4096));
  EXPECT_EQ(rom.read(90).sin, 1.0);
  EXPECT_EQ(rom.read(90).cos, 0.0);
  EXPECT_EQ(rom.read(180).sin, 0.0);
  EXPECT_EQ(rom.read(180).cos, -1.0);
}

TEST(SinCosTable, QuantisedAngleReadsTheNodeValue) {
  const SinCosRom rom(table(360));  // one-degree nodes
  const SinCos node = sincos_degrees(17.0);
  EXPECT_EQ(rom.read(17.3).sin, node.sin);
  EXPECT_EQ(rom.read(16.7).cos, node.cos);
}

TEST(SinCosTable, WordsAreRoundedToTheirFractionalBits) {
  const SinCosRom rom(table(360, 8));
  for (double a = 0; a < 360; a += 7) {
    const SinCos exact = sincos_degrees(a);
    const SinCos word = rom.read(a);
    EXPECT_EQ(word.sin * 256.0, std::nearbyint(word.sin * 256.0)) << a;
    EXPECT_LE(std::fabs(word.sin - exact.sin), 0.5 / 256.0 + 1e-15) << a;
    EXPECT_LE(std::fabs(word.cos - exact.cos), 0.5 / 256.0 + 1e-15) << a;
  }
}

TEST(SinCosRomIdeal, ReadsExactValues) {
  const SinCosRom rom(RomConfig{});
  EXPECT_TRUE(rom.ideal());
  EXPECT_EQ(rom.read(33.3).sin, sincos_degrees(33.3).sin);
}

// --- SystemC module: port arbitration -----------------------------------------------------

// Each requester asks for `reads` reads at a given cycle and records when its data is ready.
class Requester : public sc_core::sc_module {
 public:
  // `deltas`: delta cycles to let pass in cycle `at` before asking, as a lane woken by a FIFO
  // write later in the cycle would.
  Requester(sc_core::sc_module_name name, const ModelContext& ctx, Rom& rom, std::size_t lane,
            std::uint64_t at, unsigned reads, int deltas = 0)
      : sc_core::sc_module(name),
        m_ctx(ctx),
        m_rom(rom),
        m_lane(lane),
        m_at(at),
        m_reads(reads),
        m_deltas(deltas) {
    RAYCROSS_THREAD(Requester, thread);
  }
  std::uint64_t ready = 0;
  std::uint64_t asked_at = 0;

 private:
  void thread() {
    wait(m_ctx.until(m_at));
    for (int d = 0; d < m_deltas; ++d) wait(sc_core::SC_ZERO_TIME);
    asked_at = m_ctx.now();
    ready = m_rom.read(m_lane, m_reads);
    EXPECT_EQ(m_ctx.now(), asked_at) << "a read request takes no simulated time";
  }
  const ModelContext& m_ctx;
  Rom& m_rom;
  std::size_t m_lane;
  std::uint64_t m_at;
  unsigned m_reads;
  int m_deltas;
};

Config rom_config(int ports, int latency) {
  Config c = tb::timing_config();
  c.rom.ports = ports;
  c.rom.latency = latency;
  return c;
}

struct RomBench {
  explicit RomBench(int ports, int latency = 2) : config(rom_config(ports, latency)) {}
  Config config;
  Scene scene = tb::cube_row_scene(1);
  SinCosRom values{config.rom};
  ModelContext ctx{config, scene, values, tb::period()};
};

// Three lanes asking three reads each in cycle 10 of two ports of latency 2: lane 0 gets cycles
// 10, 10, 11; lane 1 11, 12, 12; lane 2 13, 13, 14, whatever way each one asked.
template <class L0, class L1, class L2>
void expect_lane_order_grants(const L0& r0, const L1& r1, const L2& r2) {
  EXPECT_EQ(r0.ready, 11u + 2);
  EXPECT_EQ(r1.ready, 12u + 2);
  EXPECT_EQ(r2.ready, 14u + 2);
}

TEST(RomModule, LanesAskingInOneCycleAreServedInLaneOrder) {
  RomBench b(2);
  Rom rom("rom", b.ctx);
  // Constructed in reverse so that the kernel's process order cannot explain lane order.
  Requester r2("r2", b.ctx, rom, 2, 10, 3);
  Requester r1("r1", b.ctx, rom, 1, 10, 3);
  Requester r0("r0", b.ctx, rom, 0, 10, 3);
  sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
  expect_lane_order_grants(r0, r1, r2);
  EXPECT_EQ(rom.stats.reads, 9u);
  EXPECT_EQ(rom.stats.wait_cycles, (0u + 0 + 1) + (1 + 2 + 2) + (3 + 3 + 4));
  EXPECT_EQ(rom.stats.max_wait, 4u);
}

// Lane order holds however late in the cycle (in delta cycles) a lane asks: the arbitration
// waits for the cycle's requests without polling the kernel.
TEST(RomModule, LanesAskingLaterInTheSameCycleStillComeFirstInLaneOrder) {
  RomBench b(2);
  Rom rom("rom", b.ctx);
  Requester r2("r2", b.ctx, rom, 2, 10, 3, 0);
  Requester r1("r1", b.ctx, rom, 1, 10, 3, 5);
  Requester r0("r0", b.ctx, rom, 0, 10, 3, 20);
  sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
  expect_lane_order_grants(r0, r1, r2);
  EXPECT_EQ(r0.asked_at, 10u);
}

TEST(RomModule, LaterRequestsQueueBehindEarlierGrants) {
  RomBench b(1, 3);
  Rom rom("rom", b.ctx);
  Requester a("a", b.ctx, rom, 5, 0, 3);  // cycles 0, 1, 2
  Requester c("c", b.ctx, rom, 0, 1, 3);  // lane 0 but later: cycles 3, 4, 5
  sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
  EXPECT_EQ(a.ready, 2u + 3);
  EXPECT_EQ(c.ready, 5u + 3);
}

TEST(RomModule, EnoughPortsMeansNoWait) {
  RomBench b(3);
  Rom rom("rom", b.ctx);
  Requester a("a", b.ctx, rom, 0, 4, 3);
  Requester c("c", b.ctx, rom, 1, 5, 3);
  sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
  EXPECT_EQ(a.ready, 4u + 2);
  EXPECT_EQ(c.ready, 5u + 2);
  EXPECT_EQ(rom.stats.wait_cycles, 0u);
}

TEST(RomModule, PrivateRomsNeverContend) {
  RomBench b(0);
  Rom rom("rom", b.ctx);
  Requester a("a", b.ctx, rom, 0, 4, 3);
  Requester c("c", b.ctx, rom, 1, 4, 3);
  sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
  EXPECT_EQ(a.ready, 4u + 2);
  EXPECT_EQ(c.ready, 4u + 2);
  EXPECT_EQ(rom.stats.reads, 6u);
}

// Asks without waiting (Rom::ask) and reads its grants `after` cycles later (Rom::granted).
class Asker : public sc_core::sc_module {
 public:
  Asker(sc_core::sc_module_name name, const ModelContext& ctx, Rom& rom, std::size_t lane,
        std::uint64_t at, unsigned reads, Cycles after)
      : sc_core::sc_module(name), m_ctx(ctx), m_rom(rom), m_at(at), m_after(after) {
    m_request.lane = lane;
    m_request.reads = reads;
    RAYCROSS_THREAD(Asker, thread);
  }
  std::uint64_t ready = 0;

 private:
  void thread() {
    wait(m_ctx.until(m_at));
    m_rom.ask(m_request);
    wait(m_ctx.until(m_after));
    ready = m_rom.granted(m_request);
  }
  const ModelContext& m_ctx;
  Rom& m_rom;
  std::uint64_t m_at;
  Cycles m_after;
  RomRequest m_request;
};

// Lanes that ask without waiting are served in lane order with those that wait for their grants,
// whenever they read them; a later cycle's request is booked after them even when it is asked
// before any of them has read its grants.
TEST(RomModule, AskingWithoutWaitingGivesTheSameGrantsInLaneOrder) {
  RomBench b(2);
  Rom rom("rom", b.ctx);
  Asker r2("r2", b.ctx, rom, 2, 10, 3, 1);
  Requester r1("r1", b.ctx, rom, 1, 10, 3, 5);
  Asker r0("r0", b.ctx, rom, 0, 10, 3, 7);
  Asker late("late", b.ctx, rom, 0, 11, 1, 1);
  sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
  expect_lane_order_grants(r0, r1, r2);
  EXPECT_EQ(late.ready, 14u + 2);  // cycle 14's second port
  EXPECT_EQ(rom.stats.reads, 10u);
}

TEST(RomModule, ALaterAskBooksTheEarlierCycleFirst) {
  RomBench b(2);
  Rom rom("rom", b.ctx);
  // Nobody reads cycle 10's grants before `late` asks in cycle 11.
  Asker r2("r2", b.ctx, rom, 2, 10, 3, 2);
  Asker r1("r1", b.ctx, rom, 1, 10, 3, 5);
  Asker r0("r0", b.ctx, rom, 0, 10, 3, 7);
  Asker late("late", b.ctx, rom, 0, 11, 1, 1);
  sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS));
  expect_lane_order_grants(r0, r1, r2);
  EXPECT_EQ(late.ready, 14u + 2);
}

TEST(RomModule, GrantsAreNotKnownInTheCycleOfTheRequest) {
  RomBench b(1);
  Rom rom("rom", b.ctx);
  Asker early("early", b.ctx, rom, 0, 3, 3, 0);
  EXPECT_THROW(sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_NS)), std::exception);
}

// A lane's MTR2 as it asks the ROM ahead of the kernel's time (Rom::ask_ahead): each object is
// asked for in the later of its arrival and the cycle MTR2 is free again, its grant's data
// cycle plus MTR2's arithmetic. An arrival is known ahead, or only once the kernel reaches its
// cycle (a writer in the kernel's time).
struct Arrival {
  std::uint64_t cycle = 0;
  bool in_kernel_time = false;
};

class AheadAsker : public sc_core::sc_module {
 public:
  AheadAsker(sc_core::sc_module_name name, const ModelContext& ctx, Rom& rom, std::size_t lane,
             unsigned reads, std::vector<Arrival> arrivals)
      : sc_core::sc_module(name), m_ctx(ctx), m_rom(rom), m_arrivals(std::move(arrivals)) {
    m_request.lane = lane;
    m_request.reads = reads;
    RAYCROSS_METHOD(AheadAsker, ask_method);
    sensitive << m_known_event;
    dont_initialize();
    RAYCROSS_THREAD(AheadAsker, arrival_thread);
  }
  std::vector<std::uint64_t> asked, ready;
  std::uint64_t kernel_end = 0;  // the kernel's time at the last grant

 private:
  void arrival_thread() {
    for (std::size_t k = 0; k < m_arrivals.size(); ++k) {
      if (m_arrivals[k].in_kernel_time) wait(m_ctx.until_cycle(m_arrivals[k].cycle));
      m_known = k + 1;
      m_known_event.notify();
    }
  }
  void ask_method() {
    for (;;) {
      if (m_waiting) {
        if (!m_request.granted) {
          m_request.on_booked = &m_booked;
          return next_trigger(m_booked);
        }
        asked.push_back(m_request.cycle);
        ready.push_back(m_request.ready);
        kernel_end = m_ctx.now();
        m_free = m_request.ready + m_ctx.timing.mtr2_compute();
        m_waiting = false;
      }
      const std::size_t k = asked.size();
      if (k >= m_known) return next_trigger(m_known_event);
      m_request.cycle = std::max(m_arrivals[k].cycle, m_free);
      m_rom.ask_ahead(m_request);
      m_waiting = true;
    }
  }
  const ModelContext& m_ctx;
  Rom& m_rom;
  std::vector<Arrival> m_arrivals;
  RomRequest m_request;
  std::size_t m_known = 0;  // arrivals known so far
  bool m_waiting = false;
  std::uint64_t m_free = 0;
  sc_core::sc_event m_known_event, m_booked;
};

// The same lanes cycle by cycle: in each cycle the lanes that ask, in lane order, each read in
// the earliest cycle from then on with a free port.
struct AskedAndReady {
  std::vector<std::vector<std::uint64_t>> asked, ready;
  std::uint64_t wait_cycles = 0;
};
AskedAndReady cycle_by_cycle(const std::vector<std::vector<Arrival>>& arrivals, unsigned reads,
                             const BlockTiming& t) {
  const std::size_t lanes = arrivals.size();
  AskedAndReady out;
  out.asked.resize(lanes);
  out.ready.resize(lanes);
  std::vector<std::uint64_t> free(lanes, 0);
  std::map<std::uint64_t, std::uint64_t> used;  // ports granted per cycle
  for (std::uint64_t cycle = 0;; ++cycle) {
    bool left = false;
    for (std::size_t j = 0; j < lanes; ++j) {
      const std::size_t k = out.asked[j].size();
      if (k == arrivals[j].size()) continue;
      left = true;
      if (std::max(arrivals[j][k].cycle, free[j]) != cycle) continue;
      std::uint64_t last = cycle;
      for (unsigned r = 0; r < reads; ++r) {
        while (used[last] == t.rom_ports) ++last;
        ++used[last];
        out.wait_cycles += last - cycle;
      }
      out.asked[j].push_back(cycle);
      out.ready[j].push_back(last + t.rom_latency);
      free[j] = last + t.rom_latency + t.mtr2_compute();
    }
    if (!left) return out;
  }
}

// Lanes asking ahead of the kernel, in whatever order the kernel runs them and however far
// ahead, get the grants of asking in the kernel's time, lane order within a cycle; and the
// kernel's time moves only for the arrivals that wait for it.
class RomAhead : public ::testing::TestWithParam<int> {};

TEST_P(RomAhead, GrantsAreThoseOfAskingCycleByCycle) {
  std::mt19937 rng(static_cast<unsigned>(GetParam()) * 104729u + 7u);
  auto pick = [&rng](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  // Half of them crowded: few ports, many reads, arrivals close together.
  const bool crowded = GetParam() % 4 >= 2;
  Config c = rom_config(crowded ? pick(1, 2) : pick(1, 4), pick(1, 3));
  c.latency.mul = pick(0, 2);
  c.latency.add = pick(0, 2);
  const unsigned reads = static_cast<unsigned>(crowded ? pick(3, 6) : pick(1, 6));
  const bool kernel_arrivals = GetParam() % 2 == 1;
  const std::size_t lanes = static_cast<std::size_t>(pick(1, 6));
  std::vector<std::vector<Arrival>> arrivals(lanes);
  for (auto& lane : arrivals) {
    std::uint64_t at = static_cast<std::uint64_t>(pick(0, 6));
    for (int k = 0; k < 30; ++k) {
      at += static_cast<std::uint64_t>(crowded ? pick(0, 4) : pick(0, 12));
      lane.push_back({at, kernel_arrivals && pick(0, 3) == 0});
    }
  }
  Scene scene = tb::cube_row_scene(1);
  SinCosRom values{c.rom};
  ModelContext ctx{c, scene, values, tb::period()};
  Rom rom("rom", ctx);
  std::vector<std::unique_ptr<AheadAsker>> askers;
  // Constructed in reverse so that the kernel's process order cannot explain lane order.
  for (std::size_t j = lanes; j-- > 0;)
    askers.push_back(std::make_unique<AheadAsker>(("lane" + std::to_string(j)).c_str(), ctx, rom, j,
                                                  reads, arrivals[j]));
  std::reverse(askers.begin(), askers.end());
  sc_core::sc_start();
  const AskedAndReady want = cycle_by_cycle(arrivals, reads, ctx.timing);
  std::uint64_t last_kernel_arrival = 0;
  for (std::size_t j = 0; j < lanes; ++j) {
    EXPECT_EQ(askers[j]->asked, want.asked[j]) << "lane " << j;
    EXPECT_EQ(askers[j]->ready, want.ready[j]) << "lane " << j;
    for (const Arrival& a : arrivals[j])
      if (a.in_kernel_time) last_kernel_arrival = std::max(last_kernel_arrival, a.cycle);
  }
  EXPECT_EQ(rom.stats.wait_cycles, want.wait_cycles);
  EXPECT_EQ(rom.stats.reads, lanes * 30 * reads);
  // Ahead of the kernel: it never passes the last arrival that waits for it.
  for (const auto& a : askers) EXPECT_LE(a->kernel_end, last_kernel_arrival);
}

INSTANTIATE_TEST_SUITE_P(RandomLanes, RomAhead, ::testing::Range(0, 200));

// Linear interpolation: error (2 pi / N)^2 / 8 against nearest's pi / N (docs/numerics.md, "Sizing
// the ROM"), node words unchanged on nodes, and the word format applied to the interpolated value.
TEST(RomTable, LinearInterpolationSquaresTheStepError) {
  for (int entries : {256, 1024, 4096}) {
    RomConfig nearest_cfg;
    nearest_cfg.values = RomValues::table;
    nearest_cfg.entries = entries;
    RomConfig linear_cfg = nearest_cfg;
    linear_cfg.linear = true;
    const SinCosRom nearest(nearest_cfg), linear(linear_cfg);
    const double step = 2.0 * M_PI / entries;
    double worst_nearest = 0.0, worst_linear = 0.0;
    for (int k = 0; k < 20000; ++k) {
      const double deg = -720.0 + 1440.0 * k / 20000.0 + 0.0123;
      const SinCos exact = sincos_degrees(deg);
      worst_nearest = std::max(worst_nearest, std::fabs(nearest.read(deg).sin - exact.sin));
      worst_linear = std::max(worst_linear, std::fabs(linear.read(deg).sin - exact.sin));
    }
    EXPECT_LE(worst_nearest, step / 2 * 1.0001) << entries;
    EXPECT_GT(worst_nearest, step / 2 * 0.9) << entries;
    EXPECT_LE(worst_linear, step * step / 8 * 1.0001) << entries;
    EXPECT_GT(worst_linear, step * step / 8 * 0.9) << entries;
  }
}

TEST(RomTable, LinearInterpolationOnANodeReadsTheNode) {
  RomConfig c;
  c.values = RomValues::table;
  c.entries = 360;
  c.word_frac_bits = 12;
  c.linear = true;
  const SinCosRom rom(c);
  RomConfig n = c;
  n.linear = false;
  const SinCosRom nearest(n);
  for (double deg : {0.0, 1.0, 37.0, 359.0, -90.0, 720.0}) {
    double f = 1.0;
    rom.lower_node(deg, f);
    EXPECT_EQ(f, 0.0) << deg;
    EXPECT_EQ(rom.read(deg).sin, nearest.read(deg).sin) << deg;
    EXPECT_EQ(rom.read(deg).cos, nearest.read(deg).cos) << deg;
  }
  // Half-way between nodes 10 and 11: the mean, rounded to a 12-bit word.
  const double mid = rom.read(10.5).sin;
  EXPECT_EQ(mid * 4096.0, std::round(mid * 4096.0));
  EXPECT_NEAR(mid, 0.5 * (nearest.read(10).sin + nearest.read(11).sin), 0.5 / 4096 + 1e-15);
  // The wrap from the last node to node 0.
  EXPECT_NEAR(rom.read(359.5).cos, 0.5 * (nearest.read(359).cos + 1.0), 0.5 / 4096 + 1e-15);
}

TEST(RomTiming, InterpolationReadsTwoNodesAndAddsAMultiplyAndAnAdd) {
  Config c = tb::timing_config();
  c.rom.values = RomValues::table;
  c.rom.linear = true;
  const BlockTiming t(c);
  EXPECT_EQ(t.rom_reads_per_object, 6u);
  EXPECT_EQ(t.rom_latency, static_cast<Cycles>(c.rom.latency + c.latency.mul + c.latency.add));
  c.rom.linear = false;
  EXPECT_EQ(BlockTiming(c).rom_reads_per_object, 3u);
  EXPECT_EQ(BlockTiming(c).rom_latency, static_cast<Cycles>(c.rom.latency));
}

// One ray over enough objects with the ideal ROM or a nearest-node table ROM: the ROM's words
// come from the second core's window (model/rom_words_ahead.h), bit for bit those read where
// needed; an interpolating table ROM's are read where needed (its rounding is not safe in two
// threads), as are those of a scene of several rays, which holds them.
TEST(RomModule, OneRaysIdealOrNearestWordsComeFromTheSecondCoreTheSameBits) {
  const std::size_t objects = 4 * RomWordsAhead::kDefaultWindow + 100;
  Config ideal = rom_config(3, 1);
  Config table = ideal;
  table.rom.values = RomValues::table;
  table.rom.word_frac_bits = 16;
  Config linear = table;
  linear.rom.linear = true;
  Scene one = tb::cube_row_scene(1);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-400.0, 400.0);
  const Object cube = one.objects[0];
  one.objects.assign(objects, cube);
  for (Object& o : one.objects) o.angles_deg = {angle(rng), angle(rng), angle(rng)};
  Scene several = one;
  several.rays.push_back(several.rays[0]);
  struct Case {
    const Config& config;
    const Scene& scene;
    bool ahead;
  };
  int n = 0;
  for (const Case& c : {Case{ideal, one, true}, Case{table, one, true}, Case{linear, one, false},
                        Case{ideal, several, false}}) {
    const SinCosRom values(c.config.rom);
    const ModelContext ctx(c.config, c.scene, values, tb::period());
    Rom rom(("rom" + std::to_string(n++)).c_str(), ctx);
    for (std::uint32_t i = 0; i < objects; ++i) {
      const PoseSinCos got = rom.lookup(i), want = ctx.lookups[i];
      ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << i;
    }
    EXPECT_EQ(rom.words_ahead_hits() + rom.words_ahead_misses(), c.ahead ? objects : 0u);
  }
}

}  // namespace
}  // namespace raycross
