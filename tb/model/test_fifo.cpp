// The FIFO channel between the blocks (fifo.h, stat_fifo.h): items in order, written and read in
// the cycles of the fast engine's FIFO recurrences (engine/stage_times.h) whatever the pacing of
// its two ends, with the high-water mark those recurrences give.
#include <memory>
#include <string>
#include <vector>

#include "common/bench.h"
#include "engine/stage_times.h"
#include "model/stat_fifo.h"
#include "model/transactions.h"

namespace raycross {
namespace {

// The two ends of a bench: at most one transfer a cycle, as every FIFO of the model has (the
// high-water mark counts on that, stat_fifo.h); `gap` more cycles drawn after each transfer.
struct Writer : sc_core::sc_module {
  sc_core::sc_fifo_out<ObjectJob> out{"out"};
  std::vector<Cycles> at;
  Writer(sc_core::sc_module_name name, const ModelContext& ctx, std::size_t n, tb::Pacer pace)
      : sc_module(name), m_ctx(ctx), m_n(n), m_pace(pace) {
    RAYCROSS_THREAD(Writer, thread);
  }
  void thread() {
    for (std::size_t i = 0; i < m_n; ++i) {
      out.write({0, static_cast<std::uint32_t>(i), i});
      at.push_back(m_ctx.now());
      wait(m_ctx.until(1 + m_pace.next()));
    }
  }
  const ModelContext& m_ctx;
  std::size_t m_n;
  tb::Pacer m_pace;
};

struct Reader : sc_core::sc_module {
  sc_core::sc_fifo_in<ObjectJob> in{"in"};
  std::vector<ObjectJob> items;
  std::vector<Cycles> at;
  Reader(sc_core::sc_module_name name, const ModelContext& ctx, tb::Pacer pace)
      : sc_module(name), m_ctx(ctx), m_pace(pace) {
    RAYCROSS_THREAD(Reader, thread);
  }
  void thread() {
    for (;;) {
      items.push_back(in.read());
      at.push_back(m_ctx.now());
      wait(m_ctx.until(1 + m_pace.next()));
    }
  }
  const ModelContext& m_ctx;
  tb::Pacer m_pace;
};

struct FifoBench {
  FifoBench(const std::string& name, const ModelContext& ctx, int depth, std::size_t n,
            tb::Pacer source_pace, tb::Pacer sink_pace)
      : depth(depth), source_pace(source_pace), sink_pace(sink_pace) {
    src = std::make_unique<Writer>((name + "_src").c_str(), ctx, n, source_pace);
    fifo = std::make_unique<StatFifo<ObjectJob>>((name + "_fifo").c_str(), depth);
    sink = std::make_unique<Reader>((name + "_sink").c_str(), ctx, sink_pace);
    src->out(*fifo);
    sink->in(*fifo);
  }

  void check(std::size_t n) {
    // Each end waits 1 + its gap after a transfer, then for room or for the item.
    FifoTimes times(depth);
    Cycles sent = 0, received = 0;
    ASSERT_EQ(sink->items.size(), n);
    ASSERT_EQ(src->at.size(), n);
    for (std::size_t i = 0; i < n; ++i) {
      sent = std::max(i == 0 ? 0 : sent + 1 + source_pace.next(), times.space());
      times.wrote(sent);
      received = std::max(i == 0 ? 0 : received + 1 + sink_pace.next(), sent);
      times.read(received);
      EXPECT_EQ(sink->items[i].object, i);
      EXPECT_EQ(src->at[i], sent) << "item " << i;
      EXPECT_EQ(sink->at[i], received) << "item " << i;
    }
    EXPECT_EQ(fifo->high_water(), times.high_water()) << "depth " << depth;
    EXPECT_EQ(fifo->fill(), 0);
  }

  int depth;
  tb::Pacer source_pace, sink_pace;  // copies: the same draws as the bench's ends
  std::unique_ptr<Writer> src;
  std::unique_ptr<StatFifo<ObjectJob>> fifo;
  std::unique_ptr<Reader> sink;
};

TEST(Fifo, HandsOverInTheCyclesOfTheRecurrences) {
  const Config config = tb::timing_config();
  const Scene scene = tb::cube_row_scene(1);
  const SinCosRom values(config.rom);
  const ModelContext ctx(config, scene, values, tb::period());
  const std::size_t n = 300;
  std::vector<std::unique_ptr<FifoBench>> benches;
  unsigned seed = 1;
  for (int depth : {1, 2, 3}) {
    // Source faster, sink faster, both irregular, neither waiting (same-cycle hand-overs).
    for (const auto& [source_gap, sink_gap] :
         std::vector<std::pair<unsigned, unsigned>>{{0, 3}, {3, 0}, {2, 2}, {0, 0}}) {
      benches.push_back(std::make_unique<FifoBench>("b" + std::to_string(benches.size()), ctx,
                                                    depth, n, tb::Pacer(seed, source_gap),
                                                    tb::Pacer(seed + 1, sink_gap)));
      seed += 2;
    }
  }
  sc_core::sc_start();
  for (auto& b : benches) b->check(n);
}

TEST(Fifo, ImmediateItemsAndSlots) {
  // A depth-1 FIFO read every cycle: each item is written in the cycle the previous one is read
  // and read in the cycle it is written, one item a cycle.
  const Config config = tb::timing_config();
  const Scene scene = tb::cube_row_scene(1);
  const SinCosRom values(config.rom);
  const ModelContext ctx(config, scene, values, tb::period());
  std::vector<ObjectJob> jobs(10);
  tb::Source<ObjectJob> src("src", ctx, jobs);
  Fifo<ObjectJob> fifo("fifo", 1);
  struct EveryCycle : sc_core::sc_module {
    sc_core::sc_fifo_in<ObjectJob> in{"in"};
    std::vector<Cycles> at;
    const ModelContext& ctx;
    EveryCycle(sc_core::sc_module_name name, const ModelContext& c) : sc_module(name), ctx(c) {
      RAYCROSS_THREAD(EveryCycle, thread);
    }
    void thread() {
      for (;;) {
        in.read();
        at.push_back(ctx.now());
        wait(ctx.until(1));
      }
    }
  } sink("sink", ctx);
  src.out(fifo);
  sink.in(fifo);
  sc_core::sc_start();
  ASSERT_EQ(sink.at.size(), jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(sink.at[i], i);
    EXPECT_EQ(src.sent_at[i], i == 0 ? 0 : i - 1);  // into the slot read in the same cycle
  }
}

}  // namespace
}  // namespace raycross
