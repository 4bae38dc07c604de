#include "model/cross.h"

namespace raycross {

namespace {
std::unique_ptr<sc_core::sc_semaphore> make_group_slots(const Config& config) {
  if (config.cross.groups_in_flight == 0) return nullptr;
  return std::make_unique<sc_core::sc_semaphore>("group_slots", config.cross.groups_in_flight);
}
}  // namespace

Cross::Cross(sc_core::sc_module_name name, const ModelContext& ctx, Rom* rom, RayOutcomes& outcomes)
    : sc_core::sc_module(name),
      group_slots(make_group_slots(ctx.config)),
      distributor("distributor", ctx, group_slots.get()),
      lanes("lane", static_cast<std::size_t>(ctx.plan.lanes),
            [&](const char* lane_name, std::size_t i) { return new Lane(lane_name, i, ctx, rom); }),
      comparator("comparator", ctx, group_slots.get(), outcomes),
      m_ctx(ctx) {
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    distributor.job_out[i](lanes[i].job_fifo);
    comparator.result_in[i](lanes[i].result_fifo);
  }
}

ResourceCount Cross::resources() const {
  if (!m_ctx.plan.mtr2 && m_ctx.plan.to == ToForm::rotate)
    return constant_matrix_resources(m_ctx.config);
  return {};
}

}  // namespace raycross
