#include "model/blocks/cr.h"

namespace raycross {

std::size_t cr_pipeline_slots(const ModelContext& ctx) {
  Cycles slots = 1;
  for (const Prototype& p : ctx.scene.prototypes) {
    const auto faces = static_cast<std::uint32_t>(p.faces.size());
    const Cycles l = ctx.timing.cr_latency(faces), ii = ctx.timing.cr_interval(faces);
    slots = std::max(slots, (l + ii - 1) / ii);
  }
  return static_cast<std::size_t>(slots) + 1;
}

}  // namespace raycross
