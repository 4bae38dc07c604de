// One of the parallel lanes of CROSS: MTR2 -> TO -> CR, joined by FIFOs, fed by the
// distributor through job_fifo and read by the comparator through result_fifo. A lane holds
// only the blocks the elaboration plan builds (elaboration.h): without MTR2, TO reads the job
// FIFO and uses the scene's constant matrix; without TO, CR reads the job FIFO.
#pragma once

#include <memory>

#include "model/blocks/cr.h"
#include "model/blocks/mtr2.h"
#include "model/blocks/to.h"
#include "model/fifo.h"
#include "model/resource_reporter.h"

namespace raycross {

class Lane : public sc_core::sc_module, public ResourceReporter {
 public:
  Lane(sc_core::sc_module_name name, std::size_t index, const ModelContext& ctx, Rom* rom);

  Fifo<ObjectJob> job_fifo;
  std::unique_ptr<Mtr2> mtr2;
  std::unique_ptr<Fifo<MatrixJob>> matrix_fifo;
  std::unique_ptr<LaneBlockBase> to;  // To after MTR2, ToConstant when MTR2 is elided
  std::unique_ptr<Fifo<LocalRayJob>> local_ray_fifo;
  std::unique_ptr<LaneBlockBase> cr;  // Cr after TO, CrDirect when TO is elided
  Fifo<CrossingJob> result_fifo;

  const std::size_t index;

  // Statistics of the blocks as built (zero for an elided block).
  BlockStats mtr2_stats() const { return mtr2 ? mtr2->stats : BlockStats{}; }
  BlockStats to_stats() const { return to ? to->stats : BlockStats{}; }
  BlockStats cr_stats() const { return cr->stats; }
  int matrix_fifo_high_water() const { return matrix_fifo ? matrix_fifo->high_water() : 0; }
  int local_ray_fifo_high_water() const {
    return local_ray_fifo ? local_ray_fifo->high_water() : 0;
  }

  // The lane's FIFOs (its blocks report their own resources).
  ResourceCount resources() const override;

 private:
  const ModelContext& m_ctx;
};

}  // namespace raycross
