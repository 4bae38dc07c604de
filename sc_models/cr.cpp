#include "cr.h"

namespace raycross {

namespace {
std::size_t cr_slots(const ModelContext& ctx) {
  // Pipelined: the most objects in flight is latency / interval, largest for few faces.
  Cycles slots = 1;
  for (const Prototype& p : ctx.scene.prototypes) {
    const auto faces = static_cast<std::uint32_t>(p.faces.size());
    const Cycles l = ctx.timing.cr_latency(faces), ii = ctx.timing.cr_interval(faces);
    slots = std::max(slots, (l + ii - 1) / ii);
  }
  return static_cast<std::size_t>(slots) + 1;
}
}  // namespace

Cr::Cr(sc_core::sc_module_name name, const ModelContext& ctx, bool traced)
    : LaneStage(name, ctx, ctx.config.cr.timing == CrTiming::pipelined, cr_slots(ctx), traced) {}

Cr::Timed Cr::process(const LocalRayJob& l) {
  const Prototype& proto = m_ctx.scene.prototypes[m_ctx.scene.objects[l.job.object].prototype];
  const auto faces = static_cast<std::uint32_t>(proto.faces.size());
  return {{l.job, cr_test(proto, l.ray)}, m_ctx.timing.cr_latency(faces),
          m_ctx.timing.cr_interval(faces)};
}

}  // namespace raycross
