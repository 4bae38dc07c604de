#include "model/lane.h"

namespace raycross {

Lane::Lane(sc_core::sc_module_name name, std::size_t lane_index, const ModelContext& ctx, Rom* rom)
    : sc_core::sc_module(name),
      job_fifo("job_fifo", ctx.config.fifo_depth),
      result_fifo("result_fifo", ctx.config.fifo_depth),
      index(lane_index),
      m_ctx(ctx) {
  const bool traced = ctx.lane_traced(lane_index);
  const int depth = ctx.config.fifo_depth;
  // The blocks in pipeline order, each reading the FIFO its predecessor writes.
  if (ctx.plan.mtr2) {
    mtr2 = std::make_unique<Mtr2>("mtr2", ctx, lane_index, traced);
    mtr2->rom(*rom);
    matrix_fifo = std::make_unique<StatFifo<MatrixJob>>("matrix_fifo", depth);
    mtr2->in(job_fifo);
    mtr2->out(*matrix_fifo);
  }
  if (ctx.plan.to != ToForm::none) {
    local_ray_fifo = std::make_unique<StatFifo<LocalRayJob>>("local_ray_fifo", depth);
    if (mtr2) {
      to = std::make_unique<To>("to", ctx, traced);
      to->in(*matrix_fifo);
      to->out(*local_ray_fifo);
    } else {
      to_constant = std::make_unique<ToConstant>("to", ctx, traced);
      to_constant->in(job_fifo);
      to_constant->out(*local_ray_fifo);
    }
    cr = std::make_unique<Cr>("cr", ctx, traced);
    cr->in(*local_ray_fifo);
    cr->out(result_fifo);
  } else {
    cr_direct = std::make_unique<CrDirect>("cr", ctx, traced);
    cr_direct->in(job_fifo);
    cr_direct->out(result_fifo);
  }
  if (traced) {
    job_fifo.trace_fill(*ctx.tracer);
    if (matrix_fifo) matrix_fifo->trace_fill(*ctx.tracer);
    if (local_ray_fifo) local_ray_fifo->trace_fill(*ctx.tracer);
    result_fifo.trace_fill(*ctx.tracer);
  }
}

BlockStats Lane::to_stats() const {
  if (to) return to->stats;
  if (to_constant) return to_constant->stats;
  return {};
}

ResourceCount Lane::resources() const { return lane_fifo_resources(m_ctx.config, m_ctx.plan); }

}  // namespace raycross
