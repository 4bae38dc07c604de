// What every block of one elaborated model shares: the resolved config, the scene with its
// per-object ROM lookups, the elaboration plan (what is built), the block timings of that
// architecture, the clock period and the tracer (null when off).
#pragma once

#include <vector>

#include <systemc>

#include "config.h"
#include "elaboration.h"
#include "reference.h"
#include "scene.h"
#include "timing.h"
#include "tracing.h"

namespace raycross {

struct ModelContext {
  ModelContext(const Config& c, const Scene& s, const SinCosRom& rom, sc_core::sc_time clock)
      : config(c),
        scene(s),
        arith(datapath(c)),
        lookups(rom_lookups(s, rom)),
        plan(plan_elaboration(c, s, lookups)),
        timing(c, plan),
        period(clock) {}

  const Config& config;
  const Scene& scene;
  DividerArith arith;               // the datapath: number format and divider
  std::vector<PoseSinCos> lookups;  // what the ROM returns for each object's angles
  ElaborationPlan plan;
  BlockTiming timing;
  sc_core::sc_time period;
  Tracer* tracer = nullptr;
  std::vector<bool> traced_lanes;   // per lane: is it in the VCD

  Cycles now() const { return sc_core::sc_time_stamp().value() / period.value(); }
  sc_core::sc_time cycles(Cycles n) const { return period * static_cast<double>(n); }
  bool lane_traced(std::size_t lane) const {
    return tracer && lane < traced_lanes.size() && traced_lanes[lane];
  }
};

}  // namespace raycross
