// The shared clocked wrapper of the lane blocks (MTR2, TO, CR): take a transaction from the
// input FIFO, call the block's arithmetic core, spend the block's cycles, push the result.
//
// Timing contract. process() returns the core's result with its latency L (cycles from
// acceptance to the result) and initiation interval II (cycles before the next acceptance).
// - Not pipelined (II == L): one transaction at a time; the block is busy for L cycles, then
//   stalls while its output FIFO is full. Of L, the first `wait` cycles (MTR2 waiting for shared
//   ROM ports to grant its reads) count as wait_rom, not busy: busy means working.
// - Pipelined: a transaction is accepted every II cycles and leaves L cycles after acceptance,
//   in order, at most one per cycle. The pipeline holds ceil(L / II) + 1 transactions; a full
//   output fills it and then stalls the input (an elastic pipeline).
// The simulator does O(1) work per transaction: it waits whole latencies, never clock edges.
// Untraced, a block holding a result waits for room in its output first and for the result's
// cycle second: a block behind a full FIFO (the usual case in front of a slow CR) then wakes
// once per transaction, when room is made, and hands over in the same cycle as it would have.
// A VCD shows when busy falls, so a traced block wakes at the result's cycle as well.
// An untraced sequential block is a method process (no thread to switch to): each call runs
// until the block has to wait, and says what for (next_trigger(), or, reading ahead, by asking
// the FIFO for the event it is statically sensitive to). When its output has room
// before the result's cycle and no next input waits, it posts the result for that cycle
// (fifo.h) instead of waking then, and takes its next input from that cycle on. Unless what it
// computes depends on the kernel's time (MTR2 asking shared ROM ports in a traced run), it also
// reads ahead of the kernel (fifo.h): an untraced lane then hands an object from block to block
// at no timed wake-up, each block woken once, as soon as its input is in. A result that waits
// for something decided elsewhere (MTR2's ROM grants, rom.h) is posted once it is decided.
#pragma once

#include <algorithm>
#include <memory>
#include <string>

#include <systemc>

#include "model/block_stats.h"
#include "model/fifo.h"
#include "model/model_context.h"
#include "model/systemc.h"
#include "model/transactions.h"

namespace raycross {

// What every lane block has whatever it reads and writes: a lane holds each of its blocks
// through this, one pointer per block however the elaboration built it.
class LaneBlockBase : public sc_core::sc_module {
 public:
  BlockStats stats;

  // Whether process() gives the same result whatever the kernel's time, so that the untraced
  // sequential block may read ahead of it: true unless the block asks something of another
  // block that answers in the kernel's time (MTR2 of shared ROM ports in a traced run).
  virtual bool reads_ahead() const { return true; }
  // Keeps the block's reads in the kernel's time even so: the block before it learns what it
  // asked for (MTR2 its ROM grants) in a later cycle, and a read in the kernel's time is the
  // wake-up it learns it in. Before the end of elaboration.
  void read_in_kernel_time() { m_reads_in_kernel_time = true; }

 protected:
  explicit LaneBlockBase(sc_core::sc_module_name name) : sc_core::sc_module(name) {}
  bool m_reads_in_kernel_time = false;
};

// Block is the lane block itself (MTR2, TO or CR): LaneBlock calls its arithmetic core and
// hooks directly, not through virtual functions, since a virtual call reads the block's first
// cache line, which holds nothing else the block needs per object.
template <class Block, class In, class Out>
class LaneBlock : public LaneBlockBase {
 public:
  struct Timed {
    Out value;
    Cycles latency = 1;
    Cycles interval = 1;
    Cycles wait = 0;  // of the latency, cycles spent waiting for ROM grants before any work
    // The latency is only a lower bound, at least one cycle, until settle() gives it: the
    // block asked for something (ROM grants) that is decided later in the cycle.
    bool unsettled = false;
  };

 protected:
  const ModelContext& m_ctx;
  const bool m_traced;

 private:
  // Reading ahead, the state the method touches for every object, next to the statistics and
  // before the ports: 64 lanes' blocks do not stay in the cache between two objects of a lane.
  Fifo<In>* m_ahead_in = nullptr;   // the input, when the block reads ahead of the kernel
  Fifo<Out>* m_post_out = nullptr;  // the output, when it takes posted items
  // The method's state: whether it holds a result, the cycle it accepted its input, the cycle
  // its last result left (or leaves, when posted), and the result it holds.
  bool m_holding = false;
  Cycles m_accepted = 0;
  Cycles m_free_at = 0;
  Timed m_result;

 public:
  sc_core::sc_fifo_in<In> in;
  sc_core::sc_fifo_out<Out> out;

 protected:
  LaneBlock(sc_core::sc_module_name name, const ModelContext& ctx, bool pipelined,
            std::size_t pipeline_slots, bool traced)
      : LaneBlockBase(name),
        m_ctx(ctx),
        m_traced(traced),
        in("in"),
        out("out"),
        m_pipelined(pipelined) {
    if (pipelined) {
      m_in_flight = std::make_unique<Fifo<InFlight>>("in_flight", static_cast<int>(pipeline_slots));
      RAYCROSS_THREAD(LaneBlock, accept_thread);
      RAYCROSS_THREAD(LaneBlock, emit_thread);
    } else if (traced) {
      RAYCROSS_THREAD(LaneBlock, sequential_thread);
    } else {
      RAYCROSS_METHOD(LaneBlock, sequential_method);
      // Reading ahead, the method waits for an item in or room out on these, statically, so
      // that a wake-up costs the kernel no sensitivity to set up and tear down. The channels
      // notify an event only when asked for it (fifo.h): the method is woken by the one it
      // asked for. In the kernel's time it says what it waits for each time (next_trigger).
      sensitive << in.data_written() << out.data_read();
    }
    if (traced) {
      m_ctx.tracer->add(m_busy, std::string(this->name()) + ".busy");
      m_ctx.tracer->add(m_object, std::string(this->name()) + ".object");
    }
    m_object.set(-1);  // none yet
  }

  // What Block provides (it befriends LaneBlock): `Timed process(const In&)`, its arithmetic
  // core; and, if it can give an unsettled result, settle() and undecided() hiding these.
  // Completes an unsettled result accepted in cycle `accepted`; called in a later cycle, or,
  // reading ahead, once undecided() is false.
  void settle(Timed&, Cycles /*accepted*/) {}
  // Reading ahead: whether what an unsettled result waits for is still undecided. If so, the
  // block has asked to be told, by an event it is statically sensitive to (wakes_on()).
  bool undecided() { return false; }
  // Adds `event` to the untraced sequential block's static sensitivity; in its constructor.
  void wakes_on(const sc_core::sc_event& event) {
    if (!m_pipelined && !m_traced) sensitive << event;
  }
  // Whether the block reads ahead of the kernel's time, and the cycle it accepted the input
  // process() is given.
  bool reading_ahead() const { return m_ahead_in != nullptr; }
  Cycles accepted() const { return m_accepted; }

 private:
  Block& block() { return static_cast<Block&>(*this); }

  struct InFlight {
    Out value;
    Cycles ready = 0;
  };

  // Traced: busy rises once the ROM's grants are in and falls at the result's cycle.
  void sequential_thread() {
    for (;;) {
      const In input = in.read();
      const Cycles accepted = m_ctx.now();
      m_object.set(input_object(input));
      const Timed r = block().process(input);
      if (r.wait > 0) wait(m_ctx.until(r.wait));
      m_busy.set(true);
      wait(m_ctx.until(r.latency - r.wait));
      m_busy.set(false);
      stats.wait_rom += r.wait;
      stats.busy += r.latency - r.wait;
      out.write(r.value);
      stats.stall_out += m_ctx.now() - (accepted + r.latency);
      ++stats.items;
    }
  }

  void end_of_elaboration() override {
    if (m_pipelined || m_traced) return;
    m_post_out = dynamic_cast<Fifo<Out>*>(out.get_interface());
    if (m_post_out && reads_ahead() && !m_reads_in_kernel_time)
      m_ahead_in = dynamic_cast<Fifo<In>*>(in.get_interface());
    if (!m_ahead_in) return;
    m_ahead_in->reader_reads_ahead();
    m_post_out->writer_posts_ahead();
  }

  void sequential_method() { m_ahead_in ? ahead_method() : sequential_in_kernel_time(); }

  // Ahead of the kernel's time: the block accepts an item at the cycle it would, the later of
  // the item's and its own free cycle, however far ahead of the kernel that is, and posts the
  // result for the later of its cycle and its slot's. What the cycles are does not depend on
  // when the kernel runs the block, so the kernel runs it once per item, as soon as the item is
  // in the FIFO, at no timed wake-up of its own.
  void ahead_method() {
    for (;;) {
      if (!m_holding) {
        if (!m_ahead_in->has_item()) {
          m_ahead_in->data_written_event();  // asks for it: woken statically
          return;
        }
        const std::uint64_t at =
            std::max({kernel_ticks(), m_ctx.ticks(m_free_at), m_ahead_in->next_readable_at()});
        In input;
        m_ahead_in->read_at(input, at);
        m_accepted = m_ctx.cycle_of(at);
        m_result = block().process(input);
        m_holding = true;
      }
      if (!m_post_out->can_post()) {
        m_post_out->data_read_event();
        return;
      }
      if (m_result.unsettled) {
        if (block().undecided()) return;  // woken statically once it is decided
        block().settle(m_result, m_accepted);
      }
      post_result();
    }
  }

  // Posts the held result for the later of its cycle and its slot's free time.
  void post_result() {
    const Cycles ready = m_accepted + m_result.latency;
    const std::uint64_t at = std::max(m_ctx.ticks(ready), m_post_out->posting_from());
    m_post_out->post(m_result.value, at);
    handed_over(m_ctx.cycle_of(at));
  }
  // The held result leaves in cycle `left`: the block is free from then on.
  void handed_over(Cycles left) {
    const Cycles ready = m_accepted + m_result.latency;
    m_free_at = left;
    stats.stall_out += left - ready;
    stats.wait_rom += m_result.wait;
    stats.busy += m_result.latency - m_result.wait;
    ++stats.items;
    m_holding = false;
  }

  void sequential_in_kernel_time() {
    for (;;) {
      if (!m_holding) {
        if (in.num_available() == 0) return next_trigger(in.data_written_event());
        if (!m_ctx.reached_or_triggered(m_free_at)) return;
        In input;
        in.nb_read(input);
        m_accepted = m_ctx.now();
        m_result = block().process(input);
        m_holding = true;
      }
      if (m_post_out ? !m_post_out->can_post() : out.num_free() == 0)
        return next_trigger(out.data_read_event());
      if (m_result.unsettled) {
        if (!m_ctx.reached_or_triggered(m_accepted + m_result.latency)) return;
        block().settle(m_result, m_accepted);
      }
      const Cycles ready = m_accepted + m_result.latency;
      // Posted only when no input waits: with one there, the block wakes at `ready` anyway.
      if (m_post_out && in.num_available() == 0 &&
          (m_ctx.now() < ready || m_post_out->num_free() == 0)) {
        post_result();
      } else {
        // A slot read ahead is free from a later time on.
        if (out.num_free() == 0) return next_trigger(out.data_read_event());
        if (!m_ctx.reached_or_triggered(ready)) return;
        out.nb_write(m_result.value);
        handed_over(m_ctx.now());
      }
    }
  }

  void accept_thread() {
    Cycles next_accept = 0;  // the cycle the initiation interval of the last object ends
    for (;;) {
      while (in.num_available() == 0) wait(in.data_written_event());
      wait_for_cycle(next_accept);
      const In input = in.read();
      m_object.set(input_object(input));
      const Timed r = block().process(input);
      const Cycles before = m_ctx.now();
      m_in_flight->write({r.value, before + r.latency});
      stats.stall_out += m_ctx.now() - before;
      m_busy.set(++m_inside > 0);
      next_accept = m_ctx.now() + r.interval;
      stats.busy += r.interval;
    }
  }

  void emit_thread() {
    Cycles next_slot = 0;  // at most one result leaves per cycle
    for (;;) {
      const InFlight item = m_in_flight->read();
      wait_for_room();
      wait_for_cycle(std::max(item.ready, next_slot));
      out.write(item.value);
      next_slot = m_ctx.now() + 1;
      m_busy.set(--m_inside > 0);
      ++stats.items;
    }
  }

  // The output has room from here on: this block is its only writer.
  void wait_for_room() {
    while (out.num_free() == 0) wait(out.data_read_event());
  }
  void wait_for_cycle(Cycles cycle) {
    if (m_ctx.now() < cycle) wait(m_ctx.until_cycle(cycle));
  }

  static std::int64_t input_object(const ObjectJob& j) { return j.object; }
  template <class T>
  static std::int64_t input_object(const T& t) {
    return t.job.object;
  }

  bool m_pipelined;
  std::unique_ptr<Fifo<InFlight>> m_in_flight;  // pipelined only
  int m_inside = 0;
  Traced<bool> m_busy;
  Traced<std::int64_t> m_object;
};

}  // namespace raycross
