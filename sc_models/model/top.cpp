#include "model/top.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "datapath/comparator_core.h"
#include "util/input_error.h"

namespace raycross {

sc_core::sc_time simulation_period() { return sc_core::sc_time::from_value(2); }

namespace {

// clock_period_ns's file and line, or the config file when the period is the default.
InputLocation period_origin(const Config& config) {
  return config.clock_period_at.file.empty() ? InputLocation{config.file, 0}
                                             : config.clock_period_at;
}

}  // namespace

std::uint64_t trace_period_ps(const Config& config) {
  const long double ps =
      std::round(static_cast<long double>(config.clock_period_ns) * 1000.0L / 2.0L) * 2.0L;
  // 2^63 ps: a larger period leaves no room for even one cycle and a half-period edge.
  if (!(ps < 9223372036854775808.0L)) {
    std::ostringstream msg;
    msg << "clock_period_ns = " << config.clock_period_ns
        << " is too long for the trace's time axis, which counts 1 ps steps in 64 bits";
    throw InputError(period_origin(config), msg.str());
  }
  return ps < 2.0L ? 2 : static_cast<std::uint64_t>(ps);
}

namespace {

Cycles add(Cycles a, Cycles b) {
  return a > std::numeric_limits<Cycles>::max() - b ? std::numeric_limits<Cycles>::max() : a + b;
}
Cycles mul(Cycles a, Cycles b) {
  return a != 0 && b > std::numeric_limits<Cycles>::max() / a ? std::numeric_limits<Cycles>::max()
                                                              : a * b;
}

// "3", "1..7", "0, 2, 5..9".
std::string lane_list(const std::vector<int>& lanes) {
  std::string out;
  for (std::size_t i = 0; i < lanes.size();) {
    std::size_t j = i;
    while (j + 1 < lanes.size() && lanes[j + 1] == lanes[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(lanes[i]);
    if (j > i) out += ".." + std::to_string(lanes[j]);
    i = j + 1;
  }
  return out;
}

}  // namespace

Cycles run_cycle_bound(const ModelContext& ctx) {
  const BlockTiming& t = ctx.timing;
  const Config& c = ctx.config;
  const Scene& s = ctx.scene;
  const ElaborationPlan& plan = ctx.plan;
  const Cycles reads = t.rom_reads_per_object;

  // A ROM request waits at most for every read the lanes' MTR2s can have asked before it.
  Cycles rom_wait = 0;
  if (plan.mtr2 && t.rom_ports > 0) {
    const Cycles in_flight = c.mtr2.pipelined ? t.rom_latency + reads + t.mtr2_compute() + 1 : 1;
    rom_wait = add(mul(mul(plan.lanes, in_flight), reads) / t.rom_ports, reads);
  }
  // Each block: its latency, its interval and the cycle handing the result on.
  Cycles per_object_fixed = 1 + t.cmp + 1;  // dispatch, the compare, its hand-over
  if (plan.mtr2) {
    const Cycles l = add(t.mtr2_latency(), rom_wait);
    per_object_fixed = add(per_object_fixed, add(mul(2, l), 1));
  }
  if (plan.to != ToForm::none)
    per_object_fixed = add(per_object_fixed, add(mul(2, t.to_latency()), 1));
  Cycles per_ray = 0;
  for (const Object& o : s.objects) {
    const auto faces = static_cast<std::uint32_t>(s.prototypes[o.prototype].faces.size());
    per_ray =
        add(per_ray, add(per_object_fixed, add(add(t.cr_latency(faces), t.cr_interval(faces)), 1)));
  }
  const Cycles groups = group_count(s.objects.size(), static_cast<std::uint64_t>(c.kpr));
  const Cycles per_group = static_cast<Cycles>(c.cross.group_overhead) + 1 + t.tree_latency() + 2;
  per_ray = add(per_ray, mul(groups, per_group));
  return add(add(static_cast<Cycles>(c.cross.d1_latency), mul(s.rays.size(), per_ray)), 1);
}

namespace {

Tracer* make_tracer(const TopOptions& options, const ModelContext& ctx, const std::string& top,
                    std::unique_ptr<Tracer>& holder) {
  if (options.vcd_path.empty()) return nullptr;
  const Config& config = ctx.config;
  const std::uint64_t period = trace_period_ps(config);
  // The VCD's last time stamp is the end of the window, or of the run when that comes first;
  // with no end_cycle only an upper bound of the run is known before it runs.
  const Cycles bound = run_cycle_bound(ctx);
  const Cycles last =
      config.trace.end_cycle ? std::min(add(config.trace.end_cycle, 1), bound) : bound;
  const Cycles fits = std::numeric_limits<std::uint64_t>::max() / period;
  if (last > fits) {
    std::ostringstream msg;
    msg << "clock_period_ns = " << config.clock_period_ns << " (" << period
        << " ps a cycle) is too long for the trace's time axis: it counts 1 ps steps in 64 bits, "
        << fits << " cycles of this period, and this trace can reach cycle " << last
        << (config.trace.end_cycle ? " (trace.end_cycle + 1)" : " (an upper bound of this run)")
        << "; shorten clock_period_ns or set trace.end_cycle";
    throw InputError(period_origin(config), msg.str());
  }
  holder = std::make_unique<Tracer>(options.vcd_path, period, simulation_period(),
                                    config.trace.start_cycle, config.trace.end_cycle, top + ".clk");
  return holder.get();
}

const ModelContext& with_tracer(ModelContext& ctx, Tracer* tracer) {
  ctx.tracer = tracer;
  if (tracer) {
    ctx.traced_lanes.assign(ctx.plan.lanes, false);
    for (int lane : ctx.config.trace.lanes)
      if (lane >= 0 && static_cast<std::size_t>(lane) < ctx.traced_lanes.size())
        ctx.traced_lanes[lane] = true;
  }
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
      m_ctx(config, scene, m_rom_values, simulation_period()),
      rom(make_rom(with_tracer(m_ctx, make_tracer(options, m_ctx, this->name(), m_tracer)))),
      cross("cross", m_ctx, rom.get(), m_outcomes) {
  m_outcomes.results.resize(scene.rays.size());
  m_outcomes.resolved_at.resize(scene.rays.size(), 0);
  if (!m_tracer) return;
  // Lanes the elaboration did not build (fewer objects than kpr, or a count beyond kpr) cannot
  // be traced: say so rather than leave them out silently.
  std::vector<int> wanted = config.trace.lanes;
  std::sort(wanted.begin(), wanted.end());
  for (int lane : wanted)
    (static_cast<std::uint64_t>(lane) < m_ctx.plan.lanes ? m_lanes_traced : m_lanes_not_built)
        .push_back(lane);
  // A count ("the first N lanes", the default 8) traces those of them that exist; a lane
  // asked for by name that is not built gets a warning.
  if (!m_lanes_not_built.empty() && config.trace.lanes_listed) {
    const auto plural = [](std::uint64_t n, const char* one, const char* many) {
      return std::to_string(n) + " " + (n == 1 ? one : many);
    };
    std::string why = "this run builds " + plural(m_ctx.plan.lanes, "lane", "lanes");
    if (m_ctx.plan.lanes < static_cast<std::uint64_t>(config.kpr))
      why += ", for " + plural(scene.objects.size(), "object", "objects") +
             "; --no-prune builds all " + std::to_string(config.kpr);
    else
      why += ": kpr is " + std::to_string(config.kpr);
    const bool one = m_lanes_not_built.size() == 1;
    m_trace_warnings.push_back("trace.lanes: lane" + std::string(one ? " " : "s ") +
                               lane_list(m_lanes_not_built) + (one ? " is" : " are") +
                               " not built (" + why + "), so " + (one ? "it is" : "they are") +
                               " not traced");
  }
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
  if (!m_tracer) return;
  const Cycles end = m_outcomes.last_cycle;
  m_tracer->finish(end);
  const std::uint64_t start = m_tracer->start_cycle();
  if (start > 0 && start >= end)
    m_trace_warnings.push_back("the trace window starts at cycle " + std::to_string(start) +
                               ", but the run ended at cycle " + std::to_string(end) +
                               ": the trace holds none of the run");
}

void Top::publish_trace() {
  if (m_tracer) m_tracer->publish();
}

nlohmann::json Top::trace_report() const {
  if (!m_tracer) return nullptr;
  return {{"file", m_tracer->path()},
          {"clock_period_ps", m_tracer->period_ps()},
          {"start_cycle", m_tracer->start_cycle()},
          {"end_cycle", m_tracer->end_cycle()},
          {"recorded", m_tracer->recorded()},
          {"last_timestamp_ps", m_tracer->last_timestamp_ps()},
          {"lanes", m_lanes_traced},
          {"lanes_not_built", m_lanes_not_built},
          {"warnings", m_trace_warnings}};
}

std::vector<std::string> Top::take_trace_warnings() {
  std::vector<std::string> out(
      m_trace_warnings.begin() + static_cast<std::ptrdiff_t>(m_warnings_taken),
      m_trace_warnings.end());
  m_warnings_taken = m_trace_warnings.size();
  return out;
}

}  // namespace raycross
