#include "model/blocks/distributor.h"

#include "model/systemc.h"

#include "architecture/dispatch_order.h"
#include "datapath/comparator_core.h"

namespace raycross {

Distributor::Distributor(sc_core::sc_module_name name, const ModelContext& ctx,
                         sc_core::sc_semaphore* group_slots)
    : sc_core::sc_module(name),
      job_out("job_out", static_cast<std::size_t>(ctx.plan.lanes)),
      m_ctx(ctx),
      m_group_slots(group_slots) {
  RAYCROSS_THREAD(Distributor, thread);
  if (ctx.tracer) {
    ctx.tracer->add(m_group, std::string(this->name()) + ".group");
    ctx.tracer->add(m_object, std::string(this->name()) + ".object");
  }
  m_group.set(-1);  // none yet
  m_object.set(-1);
}

void Distributor::end_of_elaboration() {
  if (m_ctx.tracer) return;  // the VCD shows each job's cycle as it is dispatched
  for (std::size_t i = 0; i < job_out.size(); ++i) {
    auto* lane = dynamic_cast<Fifo<ObjectJob>*>(job_out[i].get_interface());
    if (lane) lane->writer_posts_ahead();
    m_post_lanes.push_back(lane);
  }
}

void Distributor::thread() {
  const Cycles d1 = static_cast<Cycles>(m_ctx.config.cross.d1_latency);
  const Cycles overhead = static_cast<Cycles>(m_ctx.config.cross.group_overhead);
  const unsigned width = static_cast<unsigned>(m_ctx.config.cross.distribution_width);
  const std::uint64_t kpr = static_cast<std::uint64_t>(m_ctx.config.kpr);
  const std::uint64_t objects = m_ctx.scene.objects.size();

  if (d1 > 0) wait(m_ctx.until(d1));
  stats.busy += d1;
  groups = group_count(objects, kpr);

  // The distributor's own cycle. Untraced, it runs ahead of the kernel's and the kernel catches
  // up only where a job is handed over (or a group slot or record is waited for): a dispatch
  // blocked on a full lane FIFO then costs one wake-up, when room is made, at the cycle it
  // would have had. Traced, the VCD shows every cycle's object, so it keeps up at every step.
  Cycles at = m_ctx.now();
  const bool eager = m_ctx.tracer != nullptr;
  const auto catch_up = [&] {
    if (m_ctx.now() < at) wait(m_ctx.until_cycle(at));
    at = m_ctx.now();
  };
  const auto advance = [&](Cycles n) {
    at += n;
    if (eager) catch_up();
  };

  std::uint64_t global_group = 0;
  DispatchOrder order(m_ctx.config, m_ctx.scene.rays.size(), groups);
  for (GroupVisit visit; order.next(visit); ++global_group) {
    {
      const std::uint64_t g = visit.group;
      if (m_group_slots) {
        catch_up();
        m_group_slots->wait();
        stats.stall_out += m_ctx.now() - at;
        at = m_ctx.now();
      }
      advance(overhead);
      stats.busy += overhead;
      m_group.set(static_cast<std::int64_t>(global_group));
      const std::uint64_t first = g * kpr;
      const std::uint64_t n = std::min(kpr, objects - first);
      unsigned sent_this_cycle = 0;
      for (std::uint64_t j = 0; j < n; ++j) {
        if (sent_this_cycle == width) {
          advance(1);
          ++stats.busy;
          sent_this_cycle = 0;
        }
        const ObjectJob job{visit.ray, static_cast<std::uint32_t>(first + j), global_group,
                            !visit.fetch};
        m_object.set(static_cast<std::int64_t>(job.object));
        const Cycles planned = at;
        if (fetch && visit.fetch) {
          catch_up();
          fetch->wait_record(visit.pass, job.object);
          at = m_ctx.now();
        }
        const auto lane_index = static_cast<std::size_t>(j);
        sc_core::sc_fifo_out<ObjectJob>& lane = job_out[lane_index];
        Fifo<ObjectJob>* posted =
            m_post_lanes.empty() || (fetch && visit.fetch) ? nullptr : m_post_lanes[lane_index];
        const Cycles before = at;
        if (posted) {
          // A slot the lane read ahead is free from its read's time on.
          while (!posted->can_post()) wait(lane.data_read_event());
          const std::uint64_t t =
              std::max(m_ctx.ticks(std::max(at, m_ctx.now())), posted->posting_from());
          at = m_ctx.cycle_of(t);
          posted->post(job, t);
        } else {
          while (lane.num_free() == 0) wait(lane.data_read_event());
          catch_up();
          lane.write(job);
        }
        stats.stall_out += at - before;
        if (fetch && visit.fetch) fetch->dispatched(visit.pass, job.object);
        if (at != planned) sent_this_cycle = 0;  // it left later than planned
        ++sent_this_cycle;
        ++stats.items;
      }
      advance(1);  // the group's last dispatch cycle
      ++stats.busy;
    }
  }
  m_group.set(-1);
  m_object.set(-1);
}

}  // namespace raycross
