#include "model/lane.h"

namespace raycross {
namespace {

// A lane block of type B between the FIFOs it reads and writes.
template <class B, class InFifo, class OutFifo>
std::unique_ptr<LaneBlockBase> built(const char* name, const ModelContext& ctx, bool traced,
                                     InFifo& in, OutFifo& out) {
  auto block = std::make_unique<B>(name, ctx, traced);
  block->in(in);
  block->out(out);
  return block;
}

}  // namespace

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
    matrix_fifo = std::make_unique<Fifo<MatrixJob>>("matrix_fifo", depth);
    mtr2->in(job_fifo);
    mtr2->out(*matrix_fifo);
  }
  if (ctx.plan.to != ToForm::none) {
    local_ray_fifo = std::make_unique<Fifo<LocalRayJob>>("local_ray_fifo", depth);
    if (mtr2) {
      to = built<To>("to", ctx, traced, *matrix_fifo, *local_ray_fifo);
      // MTR2 in the kernel's time (shared ROM ports, traced run) learns its grants a cycle after
      // it asks: TO's reads in the kernel's time wake it then, once an object; read ahead, MTR2
      // would wake twice.
      if (!mtr2->reads_ahead()) to->read_in_kernel_time();
    } else {
      to = built<ToConstant>("to", ctx, traced, job_fifo, *local_ray_fifo);
    }
    cr = built<Cr>("cr", ctx, traced, *local_ray_fifo, result_fifo);
  } else {
    cr = built<CrDirect>("cr", ctx, traced, job_fifo, result_fifo);
  }
  if (traced) {
    job_fifo.trace_fill(*ctx.tracer);
    if (matrix_fifo) matrix_fifo->trace_fill(*ctx.tracer);
    if (local_ray_fifo) local_ray_fifo->trace_fill(*ctx.tracer);
    result_fifo.trace_fill(*ctx.tracer);
  }
}

ResourceCount Lane::resources() const { return lane_fifo_resources(m_ctx.config, m_ctx.plan); }

}  // namespace raycross
