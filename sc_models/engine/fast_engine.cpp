#include "engine/fast_engine.h"

#include <algorithm>
#include <memory>

#include "architecture/dispatch_order.h"
#include "datapath/comparator_core.h"
#include "engine/stage_times.h"
#include "memory/dram_timing.h"
#include "reference/reference.h"

namespace raycross {

std::string fast_engine_unsupported(const Config& config, bool tracing) {
  if (tracing) return "tracing needs the thread engine";
  if (config.rom.ports > 0) return "shared ROM ports (rom.ports > 0) need the thread engine";
  return "";
}

namespace {

struct LaneState {
  LaneState(const ModelContext& ctx, std::size_t mtr2_slots, std::size_t to_slots,
            std::size_t cr_slots)
      : job(ctx.config.fifo_depth),
        matrix(ctx.config.fifo_depth),
        local_ray(ctx.config.fifo_depth),
        result(ctx.config.fifo_depth),
        mtr2(ctx.config.mtr2.pipelined, mtr2_slots),
        to(ctx.config.to.pipelined, to_slots),
        cr(ctx.config.cr.timing == CrTiming::pipelined, cr_slots) {}
  FifoTimes job, matrix, local_ray, result;
  StageTimes mtr2, to, cr;
  LaneMeasurements m;
};

}  // namespace

namespace {
template <class A>
Measurements run_in(const ModelContext& ctx, const A& arith);
}  // namespace

Measurements run_fast_engine(const ModelContext& ctx) {
  return with_datapath(ctx.datapath, [&](const auto& a) { return run_in(ctx, a); });
}

namespace {

template <class A>
Measurements run_in(const ModelContext& ctx, const A& arith) {
  const Config& c = ctx.config;
  const BlockTiming& timing = ctx.timing;
  const Scene& scene = ctx.scene;
  const std::uint64_t kpr = static_cast<std::uint64_t>(c.kpr);
  const std::uint64_t objects = scene.objects.size();
  const std::uint64_t groups = group_count(objects, kpr);
  const unsigned width = static_cast<unsigned>(c.cross.distribution_width);
  const Cycles overhead = static_cast<Cycles>(c.cross.group_overhead);
  const std::uint64_t in_flight = static_cast<std::uint64_t>(c.cross.groups_in_flight);
  const Cycles cmp = timing.cmp;
  const bool tree = c.cross.comparator == ComparatorKind::tree;

  // The blocks the plan builds (elaboration.h), with the same pipeline capacities as the
  // modules (mtr2.cpp, to.h, cr.cpp).
  const ElaborationPlan& plan = ctx.plan;
  const bool has_to = plan.to != ToForm::none;
  const Cycles mtr2_latency = timing.mtr2_latency();
  const std::size_t mtr2_slots =
      static_cast<std::size_t>(timing.rom_latency + timing.rom_reads_per_object +
                               timing.mtr2_compute()) +
      1;
  const std::size_t to_slots = static_cast<std::size_t>(timing.to_latency()) + 1;
  Cycles cr_slots = 1;
  for (const Prototype& p : scene.prototypes) {
    const auto f = static_cast<std::uint32_t>(p.faces.size());
    const Cycles l = timing.cr_latency(f), ii = timing.cr_interval(f);
    cr_slots = std::max(cr_slots, (l + ii - 1) / ii);
  }

  std::vector<LaneState> lanes;
  lanes.reserve(plan.lanes);
  for (std::uint64_t j = 0; j < plan.lanes; ++j)
    lanes.emplace_back(ctx, mtr2_slots, to_slots, static_cast<std::size_t>(cr_slots) + 1);

  Measurements out;
  out.engine = "fast";
  out.groups = groups;
  out.outcomes.results.resize(scene.rays.size());
  out.outcomes.resolved_at.resize(scene.rays.size(), 0);

  // Distributor.
  Cycles dist_time = static_cast<Cycles>(c.cross.d1_latency);
  out.distributor.busy += dist_time;
  std::vector<Cycles> resolved_ring(std::max<std::uint64_t>(in_flight, 1), 0);
  // Comparator.
  Cycles cmp_time = 0;  // sequential / tree collector
  const std::size_t tree_slots = static_cast<std::size_t>(timing.tree_latency()) + 1;
  std::vector<Cycles> merge_reads(tree_slots, 0);  // when the merge took group q
  Cycles merge_done = 0;

  const Cycles to_latency = timing.to_latency();
  const Cycles to_interval = c.to.pipelined ? 1 : to_latency;
  const Cycles mtr2_interval = c.mtr2.pipelined ? 1 : mtr2_latency;

  if (groups == 0) {
    // No objects: every ray is a miss once D1 has found K_gr = 0 (comparator.h).
    for (std::uint32_t r = 0; r < scene.rays.size(); ++r) {
      out.outcomes.resolved_at[r] = dist_time;
      out.outcomes.last_cycle = dist_time;
      ++out.outcomes.resolved;
    }
  }

  // The memory's fetch unit, when the records come from memory.
  std::unique_ptr<FetchTimes> fetch;
  DispatchOrder order(c, scene.rays.size(), groups);
  if (ctx.records)
    fetch = std::make_unique<FetchTimes>(c.memory, *ctx.records, order.passes(), ctx.memory_trace);
  // Each ray's best hit so far (object-stationary rays take turns: the ray buffer).
  std::vector<NearestHit> ray_buffer(order.batch());
  std::uint64_t mtr2_objects = 0;  // objects MTR2 computed a matrix for (not held)

  std::uint64_t q = 0;  // global group number
  for (GroupVisit visit; order.next(visit); ++q) {
    const std::uint32_t ray_index = visit.ray;
    const Ray& ray = scene.rays[ray_index];
    const std::uint64_t g = visit.group;
    NearestHit& best = ray_buffer[ray_index % ray_buffer.size()];
    if (g == 0) best = NearestHit{};
    {
      if (in_flight > 0 && q >= in_flight) {
        const Cycles slot = resolved_ring[q % in_flight];
        if (slot > dist_time) {
          out.distributor.stall_out += slot - dist_time;
          dist_time = slot;
        }
      }
      dist_time += overhead;
      out.distributor.busy += overhead;
      const std::uint64_t first = g * kpr;
      const std::uint64_t n = std::min(kpr, objects - first);
      unsigned sent_this_cycle = 0;
      NearestHit group_best;
      for (std::uint64_t j = 0; j < n; ++j) {
        const std::uint64_t object = first + j;
        LaneState& lane = lanes[static_cast<std::size_t>(j)];
        if (sent_this_cycle == width) {
          ++dist_time;
          ++out.distributor.busy;
          sent_this_cycle = 0;
        }
        Cycles ready = dist_time;
        if (fetch && visit.fetch) {
          // The record must be in the buffer before it can go.
          const Cycles in_buffer = fetch->available(visit.pass, object);
          if (in_buffer > ready) {
            fetch->stats.stall_cycles += in_buffer - ready;
            ready = in_buffer;
          }
        }
        const Cycles dispatched = std::max(ready, lane.job.space());
        out.distributor.stall_out += dispatched - ready;
        if (dispatched != dist_time) {
          dist_time = dispatched;
          sent_this_cycle = 0;
        }
        if (fetch && visit.fetch) fetch->dispatched(visit.pass, object, dispatched);
        ++sent_this_cycle;
        ++out.distributor.items;
        lane.job.wrote(dispatched);

        const auto faces = static_cast<std::uint32_t>(
            scene.prototypes[scene.objects[object].prototype].faces.size());
        // Each built block reads the FIFO the previous one wrote (the job FIFO first).
        FifoTimes* source = &lane.job;
        Cycles available = dispatched;
        if (plan.mtr2) {
          // A held object's matrix is in the lane already: one cycle to read its register.
          const bool held = !visit.fetch;
          mtr2_objects += held ? 0 : 1;
          const StageTimes::Pass m =
              lane.mtr2.pass(available, held ? 1 : mtr2_latency, held ? 1 : mtr2_interval,
                             lane.matrix.space(), lane.m.mtr2);
          source->read(m.read);
          lane.matrix.wrote(m.wrote);
          source = &lane.matrix;
          available = m.wrote;
        }
        if (has_to) {
          const StageTimes::Pass t =
              lane.to.pass(available, to_latency, to_interval, lane.local_ray.space(), lane.m.to);
          source->read(t.read);
          lane.local_ray.wrote(t.wrote);
          source = &lane.local_ray;
          available = t.wrote;
        }
        const StageTimes::Pass r =
            lane.cr.pass(available, timing.cr_latency(faces), timing.cr_interval(faces),
                         lane.result.space(), lane.m.cr);
        source->read(r.read);
        lane.result.wrote(r.wrote);

        // Comparator: takes lane j's result when both are ready.
        const Cycles taken = std::max(cmp_time, r.wrote);
        lane.result.read(taken);
        ++out.comparator.items;
        const Crossing result =
            crossing_of(arith, scene, ctx.lookups[object], static_cast<std::size_t>(object), ray);
        if (tree) {
          cmp_time = taken;
          offer(group_best, static_cast<std::int64_t>(object), result);
        } else {
          cmp_time = taken + cmp;
          out.comparator.busy += cmp;
          offer(best, static_cast<std::int64_t>(object), result);
        }
      }
      ++dist_time;  // the group's last dispatch cycle
      ++out.distributor.busy;

      Cycles resolved;
      if (tree) {
        const Cycles ready = cmp_time + timing.tree_latency();
        const Cycles merge_took_old = q >= tree_slots ? merge_reads[q % tree_slots] : 0;
        const Cycles entered = std::max(cmp_time, merge_took_old);
        out.comparator.stall_out += entered - cmp_time;
        cmp_time = entered + 1;  // one group enters the tree per cycle
        ++out.comparator.busy;
        const Cycles merge_took = std::max(entered, merge_done);
        merge_reads[q % tree_slots] = merge_took;
        merge_done = std::max(merge_took, ready);
        resolved = merge_done;
        merge_later(best, group_best);
      } else {
        resolved = cmp_time;
      }
      if (in_flight > 0) resolved_ring[q % in_flight] = resolved;
      if (visit.last_of_ray) {
        out.outcomes.results[ray_index] = best;
        out.outcomes.resolved_at[ray_index] = resolved;
        out.outcomes.last_cycle = resolved;
        ++out.outcomes.resolved;
      }
    }
  }
  if (fetch) out.fetch = fetch->stats;

  if (plan.rom) {
    out.rom.reads = timing.rom_reads_per_object * mtr2_objects;
    out.rom.port_cycles_used = out.rom.reads;
  }
  out.lanes.reserve(lanes.size());
  for (LaneState& lane : lanes) {
    lane.m.job_fifo_high_water = lane.job.high_water();
    lane.m.matrix_fifo_high_water = plan.mtr2 ? lane.matrix.high_water() : 0;
    lane.m.local_ray_fifo_high_water = has_to ? lane.local_ray.high_water() : 0;
    lane.m.result_fifo_high_water = lane.result.high_water();
    out.lanes.push_back(lane.m);
  }
  return out;
}

}  // namespace
}  // namespace raycross
