// The FIFO channel between the blocks (fifo.h): items in order, written and read in
// the cycles of the fast engine's FIFO recurrences (engine/stage_times.h) whatever the pacing of
// its two ends, with the high-water mark those recurrences give.
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/bench.h"
#include "engine/stage_times.h"
#include "model/fifo.h"
#include "model/transactions.h"

namespace raycross {
namespace {

// The two ends of a bench: at most one transfer a cycle, as every FIFO of the model has (the
// high-water mark counts on that, fifo.h); `gap` more cycles drawn after each transfer.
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

// The same writer, posting (fifo.h): an item whose cycle has not come yet is posted for it when
// the FIFO has room, so the writer wakes only to wait for room.
struct PostingWriter : sc_core::sc_module {
  std::vector<Cycles> at;
  PostingWriter(sc_core::sc_module_name name, const ModelContext& ctx, Fifo<ObjectJob>& fifo,
                std::size_t n, tb::Pacer pace)
      : sc_module(name), m_ctx(ctx), m_fifo(fifo), m_n(n), m_pace(pace) {
    m_fifo.writer_posts_ahead();
    RAYCROSS_THREAD(PostingWriter, thread);
  }
  void thread() {
    Cycles next = 0;
    for (std::size_t i = 0; i < m_n; ++i) {
      // A slot its reader read ahead is free from that read's cycle.
      while (!m_fifo.can_post()) wait(m_fifo.data_read_event());
      const Cycles cycle = std::max({next, m_ctx.now(), m_ctx.cycle_of(m_fifo.posting_from())});
      m_fifo.post({0, static_cast<std::uint32_t>(i), i}, m_ctx.ticks(cycle));
      at.push_back(cycle);
      next = cycle + 1 + m_pace.next();
    }
  }
  const ModelContext& m_ctx;
  Fifo<ObjectJob>& m_fifo;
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

// The same reader, reading ahead of the kernel's time (fifo.h): it takes each item as of the
// cycle it would have read it in, as soon as the item is in the FIFO, however far ahead.
struct AheadReader : sc_core::sc_module {
  std::vector<ObjectJob> items;
  std::vector<Cycles> at;
  AheadReader(sc_core::sc_module_name name, const ModelContext& ctx, Fifo<ObjectJob>& fifo,
              tb::Pacer pace)
      : sc_module(name), m_ctx(ctx), m_fifo(fifo), m_pace(pace) {
    m_fifo.reader_reads_ahead();
    RAYCROSS_THREAD(AheadReader, thread);
  }
  void thread() {
    Cycles next = 0;
    for (;;) {
      while (!m_fifo.has_item()) wait(m_fifo.data_written_event());
      const std::uint64_t t =
          std::max({kernel_ticks(), m_ctx.ticks(next), m_fifo.next_readable_at()});
      ObjectJob job;
      m_fifo.read_at(job, t);
      items.push_back(job);
      at.push_back(m_ctx.cycle_of(t));
      next = m_ctx.cycle_of(t) + 1 + m_pace.next();
    }
  }
  const ModelContext& m_ctx;
  Fifo<ObjectJob>& m_fifo;
  tb::Pacer m_pace;
};

struct FifoBench {
  FifoBench(const std::string& name, const ModelContext& ctx, int depth, std::size_t n,
            tb::Pacer source_pace, tb::Pacer sink_pace, bool posting, bool ahead)
      : depth(depth), source_pace(source_pace), sink_pace(sink_pace) {
    fifo = std::make_unique<Fifo<ObjectJob>>((name + "_fifo").c_str(), depth);
    if (posting) {
      poster = std::make_unique<PostingWriter>((name + "_src").c_str(), ctx, *fifo, n, source_pace);
    } else {
      src = std::make_unique<Writer>((name + "_src").c_str(), ctx, n, source_pace);
      src->out(*fifo);
    }
    if (ahead) {
      ahead_sink = std::make_unique<AheadReader>((name + "_sink").c_str(), ctx, *fifo, sink_pace);
    } else {
      sink = std::make_unique<Reader>((name + "_sink").c_str(), ctx, sink_pace);
      sink->in(*fifo);
    }
  }
  const std::vector<Cycles>& sent_at() const { return src ? src->at : poster->at; }
  const std::vector<ObjectJob>& items() const { return sink ? sink->items : ahead_sink->items; }
  const std::vector<Cycles>& received_at() const { return sink ? sink->at : ahead_sink->at; }

  void check(std::size_t n) {
    // Each end waits 1 + its gap after a transfer, then for room or for the item.
    FifoTimes times(depth);
    Cycles sent = 0, received = 0;
    ASSERT_EQ(items().size(), n);
    ASSERT_EQ(sent_at().size(), n);
    for (std::size_t i = 0; i < n; ++i) {
      sent = std::max(i == 0 ? 0 : sent + 1 + source_pace.next(), times.space());
      times.wrote(sent);
      received = std::max(i == 0 ? 0 : received + 1 + sink_pace.next(), sent);
      times.read(received);
      EXPECT_EQ(items()[i].object, i);
      EXPECT_EQ(sent_at()[i], sent) << "item " << i;
      EXPECT_EQ(received_at()[i], received) << "item " << i;
    }
    EXPECT_EQ(fifo->high_water(), times.high_water()) << "depth " << depth;
    EXPECT_EQ(fifo->fill(), 0);
  }

  int depth;
  tb::Pacer source_pace, sink_pace;  // copies: the same draws as the bench's ends
  std::unique_ptr<Fifo<ObjectJob>> fifo;
  std::unique_ptr<Writer> src;
  std::unique_ptr<PostingWriter> poster;
  std::unique_ptr<Reader> sink;
  std::unique_ptr<AheadReader> ahead_sink;
};

void hands_over_in_the_cycles_of_the_recurrences(bool posting, bool ahead) {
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
                                                    tb::Pacer(seed + 1, sink_gap), posting, ahead));
      seed += 2;
    }
  }
  sc_core::sc_start();
  for (auto& b : benches) b->check(n);
}

TEST(Fifo, HandsOverInTheCyclesOfTheRecurrences) {
  hands_over_in_the_cycles_of_the_recurrences(false, false);
}

// Posted items: read in the same cycles, with the same high-water mark, as written ones.
TEST(Fifo, PostedItemsHandOverInTheCyclesOfTheRecurrences) {
  hands_over_in_the_cycles_of_the_recurrences(true, false);
}

// Read ahead of the kernel's time: the same cycles and high-water mark again, for a writer in the
// kernel's time (woken when a slot read ahead is free) and for one posting ahead into such slots.
TEST(Fifo, ItemsReadAheadHandOverInTheCyclesOfTheRecurrences) {
  hands_over_in_the_cycles_of_the_recurrences(false, true);
}

TEST(Fifo, ItemsPostedAndReadAheadHandOverInTheCyclesOfTheRecurrences) {
  hands_over_in_the_cycles_of_the_recurrences(true, true);
}

// A reader blocked on an empty FIFO is woken at each posted item's cycle, not before, however
// many are posted at once.
TEST(Fifo, PostedItemsAreReadableFromTheirCycle) {
  const Config config = tb::timing_config();
  const Scene scene = tb::cube_row_scene(1);
  const SinCosRom values(config.rom);
  const ModelContext ctx(config, scene, values, tb::period());
  Fifo<ObjectJob> fifo("fifo", 3);
  struct Poster : sc_core::sc_module {
    Fifo<ObjectJob>& fifo;
    const ModelContext& ctx;
    bool refused_no_room = false, refused_out_of_order = false;
    Poster(sc_core::sc_module_name name, Fifo<ObjectJob>& f, const ModelContext& c)
        : sc_module(name), fifo(f), ctx(c) {
      RAYCROSS_THREAD(Poster, thread);
    }
    void thread() {
      wait(ctx.until(1));
      fifo.post({0, 0, 0}, ctx.ticks(5));
      try {
        fifo.post({0, 1, 0}, ctx.ticks(4));
      } catch (const std::logic_error&) {
        refused_out_of_order = true;
      }
      fifo.post({0, 1, 0}, ctx.ticks(8));
      fifo.post({0, 2, 0}, ctx.ticks(8));
      try {
        fifo.post({0, 3, 0}, ctx.ticks(9));
      } catch (const std::logic_error&) {
        refused_no_room = true;
      }
    }
  } poster("poster", fifo, ctx);
  struct Taker : sc_core::sc_module {
    sc_core::sc_fifo_in<ObjectJob> in{"in"};
    const ModelContext& ctx;
    std::vector<Cycles> at;
    Taker(sc_core::sc_module_name name, const ModelContext& c) : sc_module(name), ctx(c) {
      RAYCROSS_THREAD(Taker, thread);
    }
    void thread() {
      for (;;) {
        EXPECT_EQ(in.read().object, at.size());
        at.push_back(ctx.now());
      }
    }
  } taker("taker", ctx);
  taker.in(fifo);
  sc_core::sc_start();
  EXPECT_EQ(taker.at, (std::vector<Cycles>{5, 8, 8}));
  EXPECT_TRUE(poster.refused_no_room);
  EXPECT_TRUE(poster.refused_out_of_order);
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
