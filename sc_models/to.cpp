#include "to.h"

namespace raycross {

To::To(sc_core::sc_module_name name, const ModelContext& ctx, bool traced)
    : LaneStage(name, ctx, ctx.config.to.pipelined,
                static_cast<std::size_t>(ctx.timing.to()) + 1, traced) {}

To::Timed To::process(const MatrixJob& m) {
  const Ray& ray = m_ctx.scene.rays[m.job.ray];
  const Object& obj = m_ctx.scene.objects[m.job.object];
  const Cycles latency = m_ctx.timing.to();
  return {{m.job, to_transform(m.d, ray.origin, ray.direction, obj.position)}, latency,
          m_ctx.config.to.pipelined ? 1 : latency};
}

}  // namespace raycross
