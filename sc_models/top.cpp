#include "top.h"

#include <cmath>
#include <stdexcept>

namespace raycross {

sc_core::sc_time clock_period(const Config& config) {
  double ps = std::round(config.clock_period_ns * 1000.0 / 2.0) * 2.0;
  if (ps < 2.0) ps = 2.0;
  return sc_core::sc_time(ps, sc_core::SC_PS);
}

namespace {
std::vector<bool> traced_lane_mask(const Config& config) {
  // A count form (lanes 0..N-1) may name more lanes than kpr; listed lanes are checked at load.
  std::vector<bool> mask(static_cast<std::size_t>(config.kpr), false);
  for (int lane : config.trace.lanes)
    if (lane >= 0 && static_cast<std::size_t>(lane) < mask.size()) mask[lane] = true;
  return mask;
}

Tracer* make_tracer(const TopOptions& options, const Config& config,
                    std::unique_ptr<Tracer>& holder) {
  if (options.vcd_path.empty()) return nullptr;
  holder = std::make_unique<Tracer>("trace", options.vcd_path, clock_period(config),
                                    config.trace.start_cycle, config.trace.end_cycle);
  return holder.get();
}

const ModelContext& with_tracer(ModelContext& ctx, Tracer* tracer, const Config& config) {
  ctx.tracer = tracer;
  if (tracer) ctx.traced_lanes = traced_lane_mask(config);
  return ctx;
}
std::unique_ptr<Rom> make_rom(const ModelContext& ctx) {
  return ctx.plan.rom ? std::make_unique<Rom>("rom", ctx) : nullptr;
}
}  // namespace

Top::Top(sc_core::sc_module_name name, const Config& config, const Scene& scene,
         const TopOptions& options)
    : sc_core::sc_module(name),
      m_rom_values(config.rom),
      m_ctx(config, scene, m_rom_values, clock_period(config)),
      rom(make_rom(with_tracer(m_ctx, make_tracer(options, config, m_tracer), config))),
      cross("cross", m_ctx, rom.get(), m_outcomes) {
  m_outcomes.results.resize(scene.rays.size());
  m_outcomes.resolved_at.resize(scene.rays.size(), 0);
}

Measurements Top::measurements() const {
  Measurements m;
  m.engine = "threads";
  m.outcomes = m_outcomes;
  m.groups = cross.distributor.groups;
  if (rom) m.rom = rom->stats;
  m.distributor = cross.distributor.stats;
  m.comparator = cross.comparator.stats;
  for (const Lane& lane : cross.lanes) {
    LaneMeasurements l;
    l.mtr2 = lane.mtr2_stats();
    l.to = lane.to_stats();
    l.cr = lane.cr_stats();
    l.job_fifo_high_water = lane.job_fifo.high_water();
    l.matrix_fifo_high_water = lane.matrix_fifo_high_water();
    l.local_ray_fifo_high_water = lane.local_ray_fifo_high_water();
    l.result_fifo_high_water = lane.result_fifo.high_water();
    m.lanes.push_back(l);
  }
  return m;
}

void Top::simulate() {
  sc_core::sc_start();
  if (m_outcomes.resolved != m_outcomes.results.size()) {
    throw std::runtime_error("the model stopped with " + std::to_string(m_outcomes.resolved) +
                             " of " + std::to_string(m_outcomes.results.size()) +
                             " rays resolved (deadlock)");
  }
}

}  // namespace raycross
