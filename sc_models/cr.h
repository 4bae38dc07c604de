// Block CR: the per-face plane test of SPEC §1 on the ray in object coordinates, giving cross,
// the entry face gin, t0 and whether the origin is inside.
//
// Timing contract (F = the object's face count, L = cr_face() = P0BL + A1 + DIV + CMP):
// - sequential (the paper's design): each face in turn takes L cycles, then one compare decides:
//   latency = interval = F*L + CMP.
// - pipelined: one face enters per cycle after a fill of L: latency = L + (F - 1) + CMP, and the
//   next object enters F cycles after the previous one.
#pragma once

#include "lane_stage.h"
#include "transactions.h"

namespace raycross {

class Cr : public LaneStage<LocalRayJob, ObjectResult> {
 public:
  Cr(sc_core::sc_module_name name, const ModelContext& ctx, bool traced);

 private:
  Timed process(const LocalRayJob& job) override;
};

}  // namespace raycross
