#include "model/blocks/distributor.h"

#include "model/systemc.h"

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

void Distributor::thread() {
  const Cycles d1 = static_cast<Cycles>(m_ctx.config.cross.d1_latency);
  const Cycles overhead = static_cast<Cycles>(m_ctx.config.cross.group_overhead);
  const unsigned width = static_cast<unsigned>(m_ctx.config.cross.distribution_width);
  const std::uint64_t kpr = static_cast<std::uint64_t>(m_ctx.config.kpr);
  const std::uint64_t objects = m_ctx.scene.objects.size();

  if (d1 > 0) wait(m_ctx.until(d1));
  stats.busy += d1;
  groups = group_count(objects, kpr);

  std::uint64_t global_group = 0;
  for (std::uint32_t ray = 0; ray < m_ctx.scene.rays.size(); ++ray) {
    for (std::uint64_t g = 0; g < groups; ++g, ++global_group) {
      if (m_group_slots) {
        const Cycles before = m_ctx.now();
        m_group_slots->wait();
        stats.stall_out += m_ctx.now() - before;
      }
      if (overhead > 0) wait(m_ctx.until(overhead));
      stats.busy += overhead;
      m_group.set(static_cast<std::int64_t>(global_group));
      const std::uint64_t first = g * kpr;
      const std::uint64_t n = std::min(kpr, objects - first);
      unsigned sent_this_cycle = 0;
      for (std::uint64_t j = 0; j < n; ++j) {
        if (sent_this_cycle == width) {
          wait(m_ctx.until(1));
          ++stats.busy;
          sent_this_cycle = 0;
        }
        const ObjectJob job{ray, static_cast<std::uint32_t>(first + j), global_group};
        m_object.set(static_cast<std::int64_t>(job.object));
        const Cycles before = m_ctx.now();
        job_out[static_cast<std::size_t>(j)]->write(job);
        if (m_ctx.now() != before) {
          stats.stall_out += m_ctx.now() - before;
          sent_this_cycle = 0;  // the object left in a later cycle than planned
        }
        ++sent_this_cycle;
        ++stats.items;
      }
      wait(m_ctx.until(1));  // the group's last dispatch cycle
      ++stats.busy;
    }
  }
  m_group.set(-1);
  m_object.set(-1);
}

}  // namespace raycross
