// The elaborated accelerator: the shared ROM (when the scene needs one) and CROSS with its
// lanes, plus the optional VCD tracer. One Top per process (SystemC elaborates once).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

#include "model/blocks/rom.h"
#include "model/cross.h"
#include "model/measurements.h"

namespace raycross {

struct TopOptions {
  std::string vcd_path;  // empty: no VCD
};

class Top : public sc_core::sc_module {
 public:
  // With a VCD path, throws InputError before anything runs when the trace cannot be written
  // there, or when clock_period_ns is too long for the trace's time axis.
  Top(sc_core::sc_module_name name, const Config& config, const Scene& scene,
      const TopOptions& options = {});

  // Runs until every ray is resolved and completes the trace (under its temporary name);
  // throws std::runtime_error if the model stops early.
  void simulate();

  const RayOutcomes& outcomes() const { return m_outcomes; }
  // Everything the blocks measured, in the engine-neutral form stats.json is written from.
  Measurements measurements() const;
  const ModelContext& context() const { return m_ctx; }

  // The trace under its final name, once the run's other outputs are ready (no-op untraced).
  void publish_trace();
  // The trace's file, time axis, window and lanes, with its warnings (null untraced).
  nlohmann::json trace_report() const;
  // Warnings about the trace not yet handed out: traced lanes that are not built (known at
  // elaboration), a window that holds none of the run (known after simulate()).
  std::vector<std::string> take_trace_warnings();

 private:
  SinCosRom m_rom_values;
  ModelContext m_ctx;
  std::unique_ptr<Tracer> m_tracer;
  RayOutcomes m_outcomes;
  std::vector<int> m_lanes_traced, m_lanes_not_built;
  std::vector<std::string> m_trace_warnings;
  std::size_t m_warnings_taken = 0;

 public:
  std::unique_ptr<Rom> rom;  // null when the plan elides it
  Cross cross;
};

// One cycle of kernel time in every Top: two ticks of the kernel's resolution (1 ps), so that the
// shared ROM can arbitrate between cycles (rom.h). Cycle counts are kernel ticks / 2, whatever
// clock_period_ns is.
sc_core::sc_time simulation_period();

// One cycle on the VCD's time axis: clock_period_ns rounded to an even number of picoseconds,
// at least 2 (the VCD clock toggles at half periods). Throws InputError when it does not fit
// the axis's 64-bit picosecond count at all.
std::uint64_t trace_period_ps(const Config& config);

// An upper bound on the cycles of a run of this model: every transaction's latency, interval and
// hand-over cycle on every block, and every ROM wait, as if nothing overlapped. The longest chain
// of dependent events in the model visits each of those at most once.
Cycles run_cycle_bound(const ModelContext& ctx);

}  // namespace raycross
