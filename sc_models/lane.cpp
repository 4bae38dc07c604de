#include "lane.h"

namespace raycross {

Lane::Lane(sc_core::sc_module_name name, std::size_t lane_index, const ModelContext& ctx,
           Rom& rom)
    : sc_core::sc_module(name),
      job_fifo("job_fifo", ctx.config.fifo_depth),
      mtr2("mtr2", ctx, rom, lane_index, ctx.lane_traced(lane_index)),
      matrix_fifo("matrix_fifo", ctx.config.fifo_depth),
      to("to", ctx, ctx.lane_traced(lane_index)),
      local_ray_fifo("local_ray_fifo", ctx.config.fifo_depth),
      cr("cr", ctx, ctx.lane_traced(lane_index)),
      result_fifo("result_fifo", ctx.config.fifo_depth),
      index(lane_index) {
  mtr2.in(job_fifo);
  mtr2.out(matrix_fifo);
  to.in(matrix_fifo);
  to.out(local_ray_fifo);
  cr.in(local_ray_fifo);
  cr.out(result_fifo);
  if (ctx.lane_traced(lane_index)) {
    job_fifo.trace_fill(*ctx.tracer);
    matrix_fifo.trace_fill(*ctx.tracer);
    local_ray_fifo.trace_fill(*ctx.tracer);
    result_fifo.trace_fill(*ctx.tracer);
  }
}

}  // namespace raycross
