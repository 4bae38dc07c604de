// Block TO (CC + CCV1): moves the ray into object coordinates, o = D (O - P), v = D V.
//
// Timing contract. Latency to() = A1 + P0BL = A1 + (M1 + 2*A1): the subtraction O - P, then the
// six dot products of CC and CCV1 in parallel. Not pipelined by default; `to.pipelined`
// accepts one object per cycle.
#pragma once

#include "lane_stage.h"
#include "transactions.h"

namespace raycross {

class To : public LaneStage<MatrixJob, LocalRayJob> {
 public:
  To(sc_core::sc_module_name name, const ModelContext& ctx, bool traced);

 private:
  Timed process(const MatrixJob& job) override;
};

}  // namespace raycross
