#include "model/blocks/comparator.h"

#include "architecture/dispatch_order.h"

#include "model/systemc.h"

#include <sstream>

namespace raycross {

Comparator::Comparator(sc_core::sc_module_name name, const ModelContext& ctx,
                       sc_core::sc_semaphore* group_slots, RayOutcomes& outcomes)
    : sc_core::sc_module(name),
      result_in("result_in", static_cast<std::size_t>(ctx.plan.lanes)),
      m_ctx(ctx),
      m_group_slots(group_slots),
      m_outcomes(outcomes),
      m_tree("tree", static_cast<int>(ctx.timing.tree_latency()) + 1) {
  if (ctx.config.cross.comparator == ComparatorKind::tree) {
    RAYCROSS_THREAD(Comparator, tree_collect_thread);
    RAYCROSS_THREAD(Comparator, tree_merge_thread);
  } else if (ctx.tracer || ctx.scene.objects.empty()) {
    RAYCROSS_THREAD(Comparator, sequential_thread);
  } else {
    m_sequence = std::make_unique<Sequence>(
        ctx.config, ctx.scene.rays.size(),
        group_count(ctx.scene.objects.size(), static_cast<std::uint64_t>(ctx.config.kpr)));
    RAYCROSS_METHOD(Comparator, sequential_method);
  }
  if (ctx.tracer) {
    const std::string base = this->name();
    ctx.tracer->add(m_group, base + ".group");
    ctx.tracer->add(m_best_t, base + ".best_t");
    ctx.tracer->add(m_best_object, base + ".best_object");
    ctx.tracer->add(m_hits, base + ".hits");
  }
  m_group.set(-1);  // none resolved yet
  m_best_object.set(-1);
}

void Comparator::end_of_elaboration() {
  if (!m_sequence) return;  // only the untraced sequential comparator reads ahead
  for (std::size_t i = 0; i < result_in.size(); ++i) {
    auto* fifo = dynamic_cast<Fifo<CrossingJob>*>(result_in[i].get_interface());
    if (!fifo) return m_ahead_in.clear();
    fifo->reader_reads_ahead();
    m_ahead_in.push_back(fifo);
  }
}

CrossingJob Comparator::take(std::size_t lane, std::uint32_t ray, std::uint64_t object) {
  const CrossingJob r = result_in[lane]->read();
  check(r, lane, ray, object);
  return r;
}

void Comparator::check(const CrossingJob& r, std::size_t lane, std::uint32_t ray,
                       std::uint64_t object) {
  if (r.job.ray != ray || r.job.object != object) {
    std::ostringstream msg;
    msg << "lane " << lane << " delivered " << r.job << ", expected ray " << ray << " object "
        << object;
    SC_REPORT_FATAL("raycross/comparator", msg.str().c_str());
  }
}

void Comparator::show(const NearestHit& best) {
  m_best_t.set(best.hit ? best.t : 0.0);
  m_best_object.set(best.object);
  m_hits.set(static_cast<std::int64_t>(best.hits));
}

void Comparator::group_resolved(std::uint32_t ray, bool last_of_ray, const NearestHit& best) {
  group_resolved(ray, last_of_ray, best, m_ctx.now());
}

void Comparator::group_resolved(std::uint32_t ray, bool last_of_ray, const NearestHit& best,
                                Cycles at) {
  m_group.set(static_cast<std::int64_t>(m_groups_resolved++));
  if (m_group_slots) m_group_slots->post();
  if (!last_of_ray) return;
  m_outcomes.results[ray] = best;
  m_outcomes.resolved_at[ray] = at;
  m_outcomes.last_cycle = at;
  ++m_outcomes.resolved;
}

void Comparator::resolve_without_groups() {
  // No result will ever arrive: the rays are resolved by D1's K_gr = 0 alone.
  const Cycles d1 = static_cast<Cycles>(m_ctx.config.cross.d1_latency);
  if (d1 > 0) wait(m_ctx.until(d1));
  for (std::uint32_t ray = 0; ray < m_ctx.scene.rays.size(); ++ray) {
    m_outcomes.results[ray] = NearestHit{};
    m_outcomes.resolved_at[ray] = m_ctx.now();
    m_outcomes.last_cycle = m_ctx.now();
    ++m_outcomes.resolved;
  }
}

void Comparator::sequential_thread() {
  const std::uint64_t kpr = static_cast<std::uint64_t>(m_ctx.config.kpr);
  const std::uint64_t objects = m_ctx.scene.objects.size();
  const std::uint64_t groups = group_count(objects, kpr);
  const Cycles cmp = m_ctx.timing.cmp;
  if (groups == 0) return resolve_without_groups();
  // Each ray's best so far: object-stationary rays take turns (the ray buffer).
  DispatchOrder order(m_ctx.config, m_ctx.scene.rays.size(), groups);
  std::vector<NearestHit> best(order.batch());
  // Traced: the VCD shows the best hit after each compare.
  for (GroupVisit visit; order.next(visit);) {
    NearestHit& ray_best = best[visit.ray % best.size()];
    if (visit.group == 0) ray_best = NearestHit{};
    show(ray_best);
    const std::uint64_t first = visit.group * kpr;
    const std::uint64_t n = std::min(kpr, objects - first);
    for (std::uint64_t j = 0; j < n; ++j) {
      const CrossingJob r = take(static_cast<std::size_t>(j), visit.ray, first + j);
      wait(m_ctx.until(cmp));
      stats.busy += cmp;
      ++stats.items;
      offer(ray_best, static_cast<std::int64_t>(first + j), r.result);
      show(ray_best);
    }
    group_resolved(visit.ray, visit.last_of_ray, ray_best);
  }
}

// Untraced: the next result is waited for first and the end of the last compare second, so a
// comparator ahead of its lanes runs once per result; a group is resolved (and its slot freed)
// in the cycle its last compare is done.
void Comparator::sequential_method() {
  Sequence& q = *m_sequence;
  for (;;) {
    if (!q.in_group) {
      if (!q.order.next(q.visit)) return;  // every ray resolved: no trigger, never runs again
      if (q.visit.group == 0) q.best[q.visit.ray % q.best.size()] = NearestHit{};
      const std::uint64_t kpr = static_cast<std::uint64_t>(m_ctx.config.kpr);
      q.first = q.visit.group * kpr;
      q.n = std::min(kpr, m_ctx.scene.objects.size() - q.first);
      q.next = 0;
      q.in_group = true;
    }
    NearestHit& ray_best = q.best[q.visit.ray % q.best.size()];
    for (; q.next < q.n; ++q.next) {
      const auto lane = static_cast<std::size_t>(q.next);
      Fifo<CrossingJob>* ahead = m_ahead_in.empty() ? nullptr : m_ahead_in[lane];
      CrossingJob r;
      if (ahead) {
        // Ahead of the kernel's time, as the lane blocks (lane_block.h): a result is compared
        // from the later of its cycle and the end of the last compare; only the group's end,
        // which frees a group slot for the distributor, waits for the kernel.
        if (!ahead->has_item()) return next_trigger(result_in[lane]->data_written_event());
        const std::uint64_t at =
            std::max({kernel_ticks(), m_ctx.ticks(q.done), ahead->next_readable_at()});
        ahead->read_at(r, at);
        check(r, lane, q.visit.ray, q.first + q.next);
        q.done = m_ctx.cycle_of(at) + m_ctx.timing.cmp;
      } else {
        if (result_in[lane]->num_available() == 0)
          return next_trigger(result_in[lane]->data_written_event());
        if (!m_ctx.reached_or_triggered(q.done)) return;
        r = take(lane, q.visit.ray, q.first + q.next);
        q.done = m_ctx.now() + m_ctx.timing.cmp;
      }
      stats.busy += m_ctx.timing.cmp;
      ++stats.items;
      offer(ray_best, static_cast<std::int64_t>(q.first + q.next), r.result);
    }
    // A group slot is freed for the distributor in the kernel's time; without slots, nothing
    // but the outcome's cycle depends on when the group is done.
    if (m_ahead_in.empty() || m_group_slots) {
      if (!m_ctx.reached_or_triggered(q.done)) return;
      group_resolved(q.visit.ray, q.visit.last_of_ray, ray_best);
    } else {
      group_resolved(q.visit.ray, q.visit.last_of_ray, ray_best, q.done);
    }
    q.in_group = false;
  }
}

void Comparator::tree_collect_thread() {
  const std::uint64_t kpr = static_cast<std::uint64_t>(m_ctx.config.kpr);
  const std::uint64_t objects = m_ctx.scene.objects.size();
  const std::uint64_t groups = group_count(objects, kpr);
  if (groups == 0) return resolve_without_groups();
  DispatchOrder order(m_ctx.config, m_ctx.scene.rays.size(), groups);
  for (GroupVisit visit; order.next(visit);) {
    const std::uint64_t first = visit.group * kpr;
    const std::uint64_t n = std::min(kpr, objects - first);
    GroupMin group;
    group.ray = visit.ray;
    group.last_of_ray = visit.last_of_ray;
    // The tree's result does not depend on arrival order; offering in index order gives
    // the same lowest-index tie-break as the tree's strict compares.
    for (std::uint64_t j = 0; j < n; ++j) {
      const CrossingJob r = take(static_cast<std::size_t>(j), visit.ray, first + j);
      offer(group.best, static_cast<std::int64_t>(first + j), r.result);
      ++stats.items;
    }
    group.ready = m_ctx.now() + m_ctx.timing.tree_latency();
    const Cycles before = m_ctx.now();
    m_tree.write(group);
    stats.stall_out += m_ctx.now() - before;
    wait(m_ctx.until(1));  // one group enters the tree per cycle
    ++stats.busy;
  }
}

void Comparator::tree_merge_thread() {
  // The ray buffer, as above.
  std::vector<NearestHit> best(DispatchOrder(m_ctx.config, m_ctx.scene.rays.size(), 1).batch());
  for (;;) {
    const GroupMin group = m_tree.read();
    const Cycles now = m_ctx.now();
    if (group.ready > now) wait(m_ctx.until(group.ready - now));
    NearestHit& ray_best = best[group.ray % best.size()];
    merge_later(ray_best, group.best);
    show(ray_best);
    group_resolved(group.ray, group.last_of_ray, ray_best);
    if (group.last_of_ray) ray_best = NearestHit{};
  }
}

}  // namespace raycross
