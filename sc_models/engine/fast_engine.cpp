#include "engine/fast_engine.h"

#include <algorithm>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>

#include "architecture/dispatch_order.h"
#include "datapath/comparator_core.h"
#include "engine/ring.h"
#include "engine/rom_times.h"
#include "engine/stage_times.h"
#include "memory/dram_timing.h"
#include "reference/reference.h"

namespace raycross {

std::string fast_engine_unsupported(const Config& /*config*/, bool tracing) {
  if (tracing) return "tracing needs the thread engine";
  return "";
}

namespace {

// One object in a lane: dispatched, not yet taken by the comparator.
struct LaneItem {
  std::uint64_t object;
  std::uint32_t prototype;
  bool held;                     // object_stationary: the lane has its matrix already
  Cycles at = 0;                 // dispatched, then when the last block to finish it wrote it
  bool latency_known = true;     // MTR2 after a shared ROM's grant
  Cycles latency = 0, wait = 0;  // MTR2's
};

enum class Block { mtr2, to, cr };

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
  Ring<LaneItem> items;  // items.front() is the lane's item number `taken`
  std::uint64_t dispatched = 0, taken = 0;
  bool queued = false;

  LaneItem& item(std::uint64_t k) { return items[static_cast<std::size_t>(k - taken)]; }
};

// One group visit the distributor has sent and the comparator has not resolved.
struct GroupRecord {
  std::uint32_t ray;
  std::uint64_t group, n;
  bool last_of_ray;
};

template <class A>
class Engine {
 public:
  Engine(const ModelContext& ctx, const A& arith, SharedCrossings shared);
  Measurements run();

 private:
  void advance_distributor();
  void advance_lane(std::size_t j);
  template <std::size_t kBlocks>
  void advance_chain(std::size_t j);
  // Block kBlock of lane j, reading `in`, whose writer has written `arrived` items; true when
  // it accepted any.
  template <Block kBlock, bool kFirst, bool kLast>
  bool advance_block(std::size_t j, LaneState& lane, FifoTimes& in, std::uint64_t arrived);
  void advance_comparator();
  void wake(std::size_t j) {
    if (!m_lanes[j].queued) {
      m_lanes[j].queued = true;
      m_queue.push_back(j);
    }
  }
  const ModelContext& m_ctx;
  const A& m_arith;
  const SharedCrossings m_shared;
  const Config& m_c;
  const BlockTiming& m_t;
  const Scene& m_scene;
  const std::uint64_t m_kpr, m_objects, m_in_flight;
  const bool m_tree;
  std::vector<Block> m_chain;  // the blocks the plan builds, in lane order
  Cycles m_mtr2_latency, m_mtr2_interval, m_to_latency, m_to_interval;
  // CR's interval and latency per prototype, looked up per object.
  struct CrTimes {
    Cycles interval, latency;
  };
  std::vector<CrTimes> m_cr_times;
  std::vector<LaneState> m_lanes;
  Ring<std::size_t> m_queue;  // lanes that may move, in the order they were woken
  bool m_distributor_may_move = true, m_comparator_may_move = false;
  // What each waits for, so that only that wakes it: a lane (kNone: none), the comparator to
  // resolve a group, the distributor to send one.
  static constexpr std::size_t kNone = ~std::size_t{0};
  std::size_t m_distributor_waits_for = kNone, m_comparator_waits_for = kNone;
  bool m_distributor_waits_for_group = false, m_comparator_waits_for_group = true;
  std::optional<RomTimes> m_rom;  // when lanes share ROM ports
  Measurements m_out;

  // Distributor.
  DispatchOrder m_order;
  std::unique_ptr<FetchTimes> m_fetch;
  GroupVisit m_visit;
  bool m_have_visit = false, m_in_group = false, m_sent_all = false;
  std::uint64_t m_q = 0, m_j = 0, m_n = 0;  // group number, next object of it, its objects
  unsigned m_sent_this_cycle = 0;
  Cycles m_dist_time;
  std::vector<Cycles> m_resolved_ring;
  std::uint64_t m_mtr2_objects = 0;  // objects MTR2 computed a matrix for (not held)

  // Comparator.
  Ring<GroupRecord> m_groups;
  std::uint64_t m_resolved_groups = 0, m_cmp_j = 0;
  Cycles m_cmp_time = 0;  // sequential / tree collector
  std::size_t m_tree_slots;
  std::vector<Cycles> m_merge_reads;  // when the merge took group q
  Cycles m_merge_done = 0;
  std::vector<NearestHit> m_ray_buffer;  // each ray's best hit so far (the ray buffer)
  NearestHit m_group_best;
};

template <class A>
Engine<A>::Engine(const ModelContext& ctx, const A& arith, SharedCrossings shared)
    : m_ctx(ctx),
      m_arith(arith),
      m_shared(shared),
      m_c(ctx.config),
      m_t(ctx.timing),
      m_scene(ctx.scene),
      m_kpr(static_cast<std::uint64_t>(m_c.kpr)),
      m_objects(m_scene.objects.size()),
      m_in_flight(static_cast<std::uint64_t>(m_c.cross.groups_in_flight)),
      m_tree(m_c.cross.comparator == ComparatorKind::tree),
      m_order(m_c, m_scene.rays.size(), group_count(m_objects, m_kpr)),
      m_dist_time(static_cast<Cycles>(m_c.cross.d1_latency)),
      m_resolved_ring(std::max<std::uint64_t>(m_in_flight, 1), 0),
      m_tree_slots(static_cast<std::size_t>(m_t.tree_latency()) + 1),
      m_merge_reads(m_tree_slots, 0),
      m_ray_buffer(m_order.batch()) {
  // The blocks the plan builds (elaboration.h), with the same pipeline capacities as the
  // modules (mtr2.cpp, to.h, cr.cpp).
  const ElaborationPlan& plan = ctx.plan;
  if (plan.mtr2) m_chain.push_back(Block::mtr2);
  if (plan.to != ToForm::none) m_chain.push_back(Block::to);
  m_chain.push_back(Block::cr);
  // TO is left out only with D = I, which leaves MTR2 out too (elaboration.h).
  if (m_chain.size() == 2 && m_chain[0] != Block::to)
    throw std::logic_error("fast engine: MTR2 without TO");
  m_mtr2_latency = m_t.mtr2_latency();
  m_mtr2_interval = m_c.mtr2.pipelined ? 1 : m_mtr2_latency;
  m_to_latency = m_t.to_latency();
  m_to_interval = m_c.to.pipelined ? 1 : m_to_latency;
  if (plan.mtr2 && m_t.rom_ports > 0) m_rom.emplace(m_t.rom_ports, m_t.rom_reads_per_object);

  const std::size_t mtr2_slots =
      static_cast<std::size_t>(m_t.rom_latency + m_t.rom_reads_per_object + m_t.mtr2_compute()) + 1;
  const std::size_t to_slots = static_cast<std::size_t>(m_to_latency) + 1;
  Cycles cr_slots = 1;
  for (const Prototype& p : m_scene.prototypes) {
    const auto f = static_cast<std::uint32_t>(p.faces.size());
    const Cycles l = m_t.cr_latency(f), ii = m_t.cr_interval(f);
    cr_slots = std::max(cr_slots, (l + ii - 1) / ii);
    m_cr_times.push_back({ii, l});
  }
  m_lanes.reserve(plan.lanes);
  for (std::uint64_t j = 0; j < plan.lanes; ++j)
    m_lanes.emplace_back(ctx, mtr2_slots, to_slots, static_cast<std::size_t>(cr_slots) + 1);
  if (ctx.records)
    m_fetch =
        std::make_unique<FetchTimes>(m_c.memory, *ctx.records, m_order.passes(), ctx.memory_trace);
}

template <class A>
Measurements Engine<A>::run() {
  m_out.engine = "fast";
  m_out.groups = group_count(m_objects, m_kpr);
  m_out.outcomes.results.resize(m_scene.rays.size());
  m_out.outcomes.resolved_at.resize(m_scene.rays.size(), 0);
  m_out.distributor.busy += m_dist_time;
  if (m_out.groups == 0) {
    // No objects: every ray is a miss once D1 has found K_gr = 0 (comparator.h).
    for (std::uint32_t r = 0; r < m_scene.rays.size(); ++r) {
      m_out.outcomes.resolved_at[r] = m_dist_time;
      m_out.outcomes.last_cycle = m_dist_time;
      ++m_out.outcomes.resolved;
    }
  }
  // Every block moves as far as what is known lets it. When none can, each unknown time waits
  // on an ungranted ROM request, and is later than it (a grant is at or after its request, its
  // data a cycle or more later): the earliest pending request, in lane order within its cycle,
  // is then the one the ROM's arbitration books next.
  for (;;) {
    while (!m_queue.empty() || m_distributor_may_move || m_comparator_may_move) {
      if (!m_queue.empty()) {
        const std::size_t j = m_queue.front();
        m_queue.pop_front();
        m_lanes[j].queued = false;
        advance_lane(j);
      } else if (m_comparator_may_move) {
        m_comparator_may_move = false;
        advance_comparator();
      } else {
        m_distributor_may_move = false;
        advance_distributor();
      }
    }
    if (!m_rom || !m_rom->pending()) break;
    const RomTimes::Grant g = m_rom->grant_next(m_out.rom);
    LaneItem& item = m_lanes[g.request.lane].item(g.request.item);
    item.latency_known = true;
    item.latency = g.last - g.request.at + m_mtr2_latency;
    // A pipelined MTR2 accepts its next object meanwhile: only a sequential one is held.
    item.wait = m_c.mtr2.pipelined ? 0 : g.last - g.request.at;
    wake(static_cast<std::size_t>(g.request.lane));
  }
  if (!m_sent_all || !m_groups.empty())
    throw std::logic_error("fast engine: the blocks stopped before the last group");

  if (m_fetch) m_out.fetch = m_fetch->stats;
  if (m_ctx.plan.rom && !m_rom) {
    m_out.rom.reads = m_t.rom_reads_per_object * m_mtr2_objects;
    m_out.rom.port_cycles_used = m_out.rom.reads;
  }
  const bool has_mtr2 = m_ctx.plan.mtr2, has_to = m_ctx.plan.to != ToForm::none;
  m_out.lanes.reserve(m_lanes.size());
  for (LaneState& lane : m_lanes) {
    lane.m.job_fifo_high_water = lane.job.high_water();
    lane.m.matrix_fifo_high_water = has_mtr2 ? lane.matrix.high_water() : 0;
    lane.m.local_ray_fifo_high_water = has_to ? lane.local_ray.high_water() : 0;
    lane.m.result_fifo_high_water = lane.result.high_water();
    m_out.lanes.push_back(lane.m);
  }
  return m_out;
}

template <class A>
void Engine<A>::advance_distributor() {
  const unsigned width = static_cast<unsigned>(m_c.cross.distribution_width);
  while (!m_sent_all) {
    if (!m_in_group) {
      if (!m_have_visit && !m_order.next(m_visit)) {
        m_sent_all = true;
        return;
      }
      m_have_visit = true;
      if (m_in_flight > 0 && m_q >= m_in_flight) {
        // Waits for group q - in_flight to resolve: the comparator wakes the distributor.
        if (m_resolved_groups + m_in_flight <= m_q) {
          m_distributor_waits_for_group = true;
          return;
        }
        const Cycles slot = m_resolved_ring[m_q % m_in_flight];
        if (slot > m_dist_time) {
          m_out.distributor.stall_out += slot - m_dist_time;
          m_dist_time = slot;
        }
      }
      const Cycles overhead = static_cast<Cycles>(m_c.cross.group_overhead);
      m_dist_time += overhead;
      m_out.distributor.busy += overhead;
      m_n = std::min(m_kpr, m_objects - m_visit.group * m_kpr);
      m_j = 0;
      m_sent_this_cycle = 0;
      m_in_group = true;
      m_groups.push_back({m_visit.ray, m_visit.group, m_n, m_visit.last_of_ray});
      if (m_comparator_waits_for_group) {
        m_comparator_waits_for_group = false;
        m_comparator_may_move = true;
      }
    }
    for (; m_j < m_n; ++m_j) {
      const std::uint64_t object = m_visit.group * m_kpr + m_j;
      const std::size_t j = static_cast<std::size_t>(m_j);
      LaneState& lane = m_lanes[j];
      if (!lane.job.space_known()) {
        m_distributor_waits_for = j;  // its first block's next acceptance
        return;
      }
      if (m_sent_this_cycle == width) {
        ++m_dist_time;
        ++m_out.distributor.busy;
        m_sent_this_cycle = 0;
      }
      Cycles ready = m_dist_time;
      if (m_fetch && m_visit.fetch) {
        // The record must be in the buffer before it can go.
        const Cycles in_buffer = m_fetch->available(m_visit.pass, object);
        if (in_buffer > ready) {
          m_fetch->stats.stall_cycles += in_buffer - ready;
          ready = in_buffer;
        }
      }
      const Cycles dispatched = std::max(ready, lane.job.space());
      m_out.distributor.stall_out += dispatched - ready;
      if (dispatched != m_dist_time) {
        m_dist_time = dispatched;
        m_sent_this_cycle = 0;
      }
      if (m_fetch && m_visit.fetch) m_fetch->dispatched(m_visit.pass, object, dispatched);
      ++m_sent_this_cycle;
      ++m_out.distributor.items;
      lane.job.wrote(dispatched);
      LaneItem item{};
      item.object = object;
      item.prototype = m_scene.objects[object].prototype;
      item.held = !m_visit.fetch;
      item.at = dispatched;
      lane.items.push_back(item);
      ++lane.dispatched;
      advance_lane(j);  // at once, while the lane is in cache
    }
    ++m_dist_time;  // the group's last dispatch cycle
    ++m_out.distributor.busy;
    m_in_group = m_have_visit = false;
    ++m_q;
  }
}

template <class A>
void Engine<A>::advance_lane(std::size_t j) {
  // The chain's shape is known per run: each shape's steps are compiled with its blocks fixed.
  switch (m_chain.size()) {
    case 3: return advance_chain<3>(j);
    case 2: return advance_chain<2>(j);
    default: return advance_chain<1>(j);
  }
}

template <class A>
template <std::size_t kBlocks>
void Engine<A>::advance_chain(std::size_t j) {
  LaneState& lane = m_lanes[j];
  // Forward along the lane; again only when a block's acceptance freed the room its
  // predecessor was waiting for.
  for (bool again = true; again;) {
    again = false;
    if constexpr (kBlocks == 3) {
      advance_block<Block::mtr2, true, false>(j, lane, lane.job, lane.dispatched);
      if (advance_block<Block::to, false, false>(j, lane, lane.matrix, lane.mtr2.done()) &&
          lane.mtr2.can_finish())
        again = true;
      if (advance_block<Block::cr, false, true>(j, lane, lane.local_ray, lane.to.done()) &&
          lane.to.can_finish())
        again = true;
    } else if constexpr (kBlocks == 2) {
      advance_block<Block::to, true, false>(j, lane, lane.job, lane.dispatched);
      if (advance_block<Block::cr, false, true>(j, lane, lane.local_ray, lane.to.done()) &&
          lane.to.can_finish())
        again = true;
    } else {
      advance_block<Block::cr, true, true>(j, lane, lane.job, lane.dispatched);
    }
  }
}

template <class A>
template <Block kBlock, bool kFirst, bool kLast>
bool Engine<A>::advance_block(std::size_t j, LaneState& lane, FifoTimes& in,
                              std::uint64_t arrived) {
  StageTimes& st = kBlock == Block::mtr2 ? lane.mtr2 : kBlock == Block::to ? lane.to : lane.cr;
  BlockStats& bs = kBlock == Block::mtr2 ? lane.m.mtr2
                   : kBlock == Block::to ? lane.m.to
                                         : lane.m.cr;
  FifoTimes& out = kBlock == Block::mtr2 ? lane.matrix
                   : kBlock == Block::to ? lane.local_ray
                                         : lane.result;
  bool began = false;
  for (bool moved = true; moved;) {
    moved = false;
    while (st.begun() < arrived && st.can_begin()) {
      const std::uint64_t k = st.begun();
      LaneItem& item = lane.item(k);
      Cycles interval = 1;
      if constexpr (kBlock == Block::mtr2) {
        // A held object's matrix is in the lane already: one cycle to read its register.
        interval = item.held ? 1 : m_mtr2_interval;
        item.latency = item.held ? 1 : m_mtr2_latency;
        m_mtr2_objects += item.held ? 0 : 1;
      } else if constexpr (kBlock == Block::to) {
        interval = m_to_interval;
      } else {
        interval = m_cr_times[item.prototype].interval;
      }
      const Cycles accepted = st.begin(item.at, interval, bs);
      in.read(accepted);
      if (kFirst && m_distributor_waits_for == j) {
        m_distributor_waits_for = kNone;
        m_distributor_may_move = true;
      }
      if constexpr (kBlock == Block::mtr2) {
        if (m_rom && !item.held) {
          item.latency_known = false;
          m_rom->request({accepted, j, k});
        }
      }
      moved = began = true;
    }
    while (st.can_enter()) {
      st.enter(bs);
      moved = true;
    }
    while (st.can_finish() && out.space_known()) {
      LaneItem& item = lane.item(st.done());
      // Only MTR2 waits for a latency: the ROM's grant.
      if constexpr (kBlock == Block::mtr2)
        if (!item.latency_known) break;
      const Cycles latency = kBlock == Block::mtr2 ? item.latency
                             : kBlock == Block::to ? m_to_latency
                                                   : m_cr_times[item.prototype].latency;
      const Cycles wait = kBlock == Block::mtr2 ? item.wait : 0;
      const StageTimes::Pass p = st.finish(latency, wait, out.space(), bs);
      out.wrote(p.wrote);
      item.at = p.wrote;
      if (kLast && m_comparator_waits_for == j) {
        m_comparator_waits_for = kNone;
        m_comparator_may_move = true;
      }
      moved = true;
    }
  }
  return began;
}

template <class A>
void Engine<A>::advance_comparator() {
  while (!m_groups.empty()) {
    const GroupRecord gr = m_groups.front();
    const Ray& ray = m_scene.rays[gr.ray];
    NearestHit& best = m_ray_buffer[gr.ray % m_ray_buffer.size()];
    for (; m_cmp_j < gr.n; ++m_cmp_j) {
      const std::size_t j = static_cast<std::size_t>(m_cmp_j);
      LaneState& lane = m_lanes[j];
      if (lane.cr.done() <= lane.taken) {
        m_comparator_waits_for = j;
        return;
      }
      const LaneItem& item = lane.items.front();
      if (m_cmp_j == 0) {
        if (gr.group == 0) best = NearestHit{};
        m_group_best = NearestHit{};
      }
      // Takes lane j's result when both are ready.
      const Cycles taken = std::max(m_cmp_time, item.at);
      lane.result.read(taken);
      ++m_out.comparator.items;
      const std::size_t pair = static_cast<std::size_t>(gr.ray * m_objects + item.object);
      const Crossing result = m_shared.read
                                  ? crossing_from(m_shared.read[pair])
                                  : crossing_of(m_arith, m_scene, m_ctx.lookups[item.object],
                                                static_cast<std::size_t>(item.object), ray);
      if (m_shared.write) (*m_shared.write)[pair] = crossing_record(result);
      if (m_tree) {
        m_cmp_time = taken;
        offer(m_group_best, static_cast<std::int64_t>(item.object), result);
      } else {
        m_cmp_time = taken + m_t.cmp;
        m_out.comparator.busy += m_t.cmp;
        offer(best, static_cast<std::int64_t>(item.object), result);
      }
      lane.items.pop_front();
      ++lane.taken;
      if (lane.cr.can_finish()) advance_lane(j);  // its CR waited for this room
    }
    const std::uint64_t q = m_resolved_groups;
    Cycles resolved;
    if (m_tree) {
      const Cycles ready = m_cmp_time + m_t.tree_latency();
      const Cycles merge_took_old = q >= m_tree_slots ? m_merge_reads[q % m_tree_slots] : 0;
      const Cycles entered = std::max(m_cmp_time, merge_took_old);
      m_out.comparator.stall_out += entered - m_cmp_time;
      m_cmp_time = entered + 1;  // one group enters the tree per cycle
      ++m_out.comparator.busy;
      const Cycles merge_took = std::max(entered, m_merge_done);
      m_merge_reads[q % m_tree_slots] = merge_took;
      m_merge_done = std::max(merge_took, ready);
      resolved = m_merge_done;
      merge_later(best, m_group_best);
    } else {
      resolved = m_cmp_time;
    }
    if (m_in_flight > 0) m_resolved_ring[q % m_in_flight] = resolved;
    if (gr.last_of_ray) {
      m_out.outcomes.results[gr.ray] = best;
      m_out.outcomes.resolved_at[gr.ray] = resolved;
      m_out.outcomes.last_cycle = resolved;
      ++m_out.outcomes.resolved;
    }
    ++m_resolved_groups;
    if (m_distributor_waits_for_group) {
      m_distributor_waits_for_group = false;
      m_distributor_may_move = true;
    }
    m_groups.pop_front();
    m_cmp_j = 0;
  }
  m_comparator_waits_for_group = true;
}

}  // namespace

Measurements run_fast_engine(const ModelContext& ctx, SharedCrossings shared) {
  if (shared.write) shared.write->assign(ctx.scene.rays.size() * ctx.scene.objects.size(), {});
  return with_datapath(ctx.datapath, [&](const auto& a) {
    return Engine<std::decay_t<decltype(a)>>(ctx, a, shared).run();
  });
}

bool crossings_agree_on_sample(const ModelContext& ctx, const CrossingRecord* table,
                               std::uint64_t stride) {
  const Scene& scene = ctx.scene;
  const std::uint64_t objects = scene.objects.size();
  if (objects == 0) return true;
  return with_datapath(ctx.datapath, [&](const auto& a) {
    const auto agrees = [&](std::uint64_t r, std::uint64_t k) {
      const CrossingRecord want = crossing_record(
          crossing_of(a, scene, ctx.lookups[k], static_cast<std::size_t>(k), scene.rays[r]));
      return std::memcmp(&want, &table[r * objects + k], sizeof want) == 0;
    };
    for (std::uint64_t r = 0; r < scene.rays.size(); ++r) {
      for (std::uint64_t k = 0; k < objects; k += stride)
        if (!agrees(r, k)) return false;
      if (!agrees(r, objects - 1)) return false;
    }
    return true;
  });
}

}  // namespace raycross
