// The elaborated accelerator: the shared ROM (when the scene needs one) and CROSS with its
// lanes, plus the optional VCD tracer. One Top per process (SystemC elaborates once).
#pragma once

#include <memory>
#include <string>

#include <systemc>

#include "cross.h"
#include "measurements.h"
#include "rom.h"

namespace raycross {

struct TopOptions {
  std::string vcd_path;  // empty: no VCD
};

class Top : public sc_core::sc_module {
 public:
  Top(sc_core::sc_module_name name, const Config& config, const Scene& scene,
      const TopOptions& options = {});

  // Runs until every ray is resolved; throws std::runtime_error if the model stops early.
  void simulate();

  const RayOutcomes& outcomes() const { return m_outcomes; }
  // Everything the blocks measured, in the engine-neutral form stats.json is written from.
  Measurements measurements() const;
  const ModelContext& context() const { return m_ctx; }

 private:
  SinCosRom m_rom_values;
  ModelContext m_ctx;
  std::unique_ptr<Tracer> m_tracer;
  RayOutcomes m_outcomes;

 public:
  std::unique_ptr<Rom> rom;  // null when the plan elides it
  Cross cross;
};

// The clock period as a SystemC time: clock_period_ns rounded to an even number of picoseconds
// (the VCD clock toggles at half periods).
sc_core::sc_time clock_period(const Config& config);

}  // namespace raycross
