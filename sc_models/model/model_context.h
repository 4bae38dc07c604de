// What every block of one elaborated model shares: the resolved config, the scene with its
// per-object ROM lookups, the elaboration plan (what is built), the block timings of that
// architecture, the length of a cycle in kernel time and the tracer (null when off).
//
// `period` is only how the kernel counts cycles (Top uses a fixed one, simulation_period() in
// top.h): clock_period_ns never reaches the kernel, so cycle counts cannot depend on it. It is an
// even number of kernel ticks: blocks act at the start of a cycle, the shared ROM arbitrates
// half a cycle later, once every request of the cycle is in (rom.h).
#pragma once

#include <memory>
#include <stdexcept>
#include <vector>

#include <systemc>

#include "model/systemc.h"

#include "architecture/elaboration.h"
#include "architecture/timing.h"
#include "input/config.h"
#include "input/configured_datapath.h"
#include "input/scene.h"
#include "memory/dram_timing.h"
#include "memory/memory_trace.h"
#include "memory/record_layout.h"
#include "model/tracing.h"
#include "reference/reference.h"

namespace raycross {

struct ModelContext {
  ModelContext(const Config& c, const Scene& s, const SinCosRom& rom, sc_core::sc_time clock)
      : config(c),
        scene(s),
        lookups(s, rom),
        prototype_counts(objects_per_prototype(s)),
        plan(plan_elaboration(c, s, lookups, &prototype_counts)),
        datapath(raycross::datapath(built(config, plan))),
        timing(config, plan),
        record(record_layout(config, plan)),
        records(plan.fetch ? make_records(config, record, s) : nullptr),
        period(clock) {
    if (period.value() < 2 || period.value() % 2 != 0)
      throw std::logic_error("ModelContext: a cycle must be an even number of kernel ticks");
    const std::uint64_t p = period.value();
    if ((p & (p - 1)) == 0)
      while ((std::uint64_t{1} << m_period_shift) < p) ++m_period_shift;
    else
      m_period_shift = kNoShift;
  }

  static std::unique_ptr<RecordStream> make_records(const Config& c, const RecordLayout& l,
                                                    const Scene& s) {
    if (c.memory.kind != MemoryKind::dram) return nullptr;
    check_record_buffer(c, s, l);
    const auto burst = static_cast<std::uint64_t>(c.memory.burst);
    // Records of one size whatever the prototype need no table of offsets.
    bool one_size = true;
    for (const Prototype& p : s.prototypes)
      one_size = one_size && l.bytes(p.faces.size()) == l.bytes(s.prototypes[0].faces.size());
    if (one_size && !s.prototypes.empty())
      return std::make_unique<RecordStream>(s.objects.size(), l.bytes(s.prototypes[0].faces.size()),
                                            burst);
    return std::make_unique<RecordStream>(record_offsets(l, s), burst);
  }

  // The configuration as built: the user's, with the fixed-point words the plan chose.
  static const Config& built(Config& c, const ElaborationPlan& p) {
    for (Stage s : kStages) c.stages[index(s)].format.int_bits = p.int_bits[index(s)];
    return c;
  }

  Config config;
  const Scene& scene;
  RomLookups lookups;                           // what the ROM returns for each object's angles
  std::vector<std::uint64_t> prototype_counts;  // objects per prototype (geometry.h)
  ElaborationPlan plan;
  Datapath datapath;  // its stages' formats and the divider
  BlockTiming timing;
  RecordLayout record;                    // an object's record as memory holds it
  std::unique_ptr<RecordStream> records;  // where the bursts lie; null with ideal memory
  sc_core::sc_time period;                // one cycle of kernel time
  Tracer* tracer = nullptr;
  MemoryTrace* memory_trace = nullptr;  // --memory-trace: every memory request
  std::vector<bool> traced_lanes;       // per lane: is it in the VCD

  Cycles now() const { return cycle_of(kernel_ticks()); }
  // A cycle's start in kernel ticks, and the cycle of a kernel time.
  std::uint64_t ticks(Cycles n) const { return n * period.value(); }
  // A shift for a power-of-two period (Top's): the blocks ask it several times an object.
  Cycles cycle_of(std::uint64_t ticks) const {
    return m_period_shift != kNoShift ? ticks >> m_period_shift : ticks / period.value();
  }
  // In integers: a product through double would lose cycles beyond 2^53 kernel ticks.
  sc_core::sc_time cycles(Cycles n) const { return sc_core::sc_time::from_value(ticks(n)); }
  // From now to the start of cycle now() + n: what a block waits for n cycles. A block resumed
  // inside a cycle (by the ROM's arbitration, half a cycle in) is back on the cycle grid after
  // its next wait.
  sc_core::sc_time until(Cycles n) const {
    const std::uint64_t at = kernel_ticks();
    const std::uint64_t target = ticks(cycle_of(at) + n);
    return target > at ? sc_core::sc_time::from_value(target - at) : sc_core::SC_ZERO_TIME;
  }
  // From now to the start of cycle `cycle`; zero once it has begun.
  sc_core::sc_time until_cycle(Cycles cycle) const {
    const std::uint64_t at = kernel_ticks();
    const std::uint64_t target = cycle * period.value();
    return target > at ? sc_core::sc_time::from_value(target - at) : sc_core::SC_ZERO_TIME;
  }
  // For a method process: whether cycle `cycle` has begun; if not, the method is triggered
  // again when it does.
  bool reached_or_triggered(Cycles cycle) const {
    if (now() >= cycle) return true;
    sc_core::next_trigger(until_cycle(cycle));
    return false;
  }
  bool lane_traced(std::size_t lane) const {
    return tracer && lane < traced_lanes.size() && traced_lanes[lane];
  }

 private:
  static constexpr unsigned kNoShift = 64;
  unsigned m_period_shift = 0;  // period = 2^m_period_shift ticks, or kNoShift
};

}  // namespace raycross
