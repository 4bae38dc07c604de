// One of the kpr parallel lanes of CROSS: MTR2 -> TO -> CR, joined by FIFOs, fed by the
// distributor through job_fifo and read by the comparator through result_fifo.
#pragma once

#include "cr.h"
#include "mtr2.h"
#include "stat_fifo.h"
#include "to.h"

namespace raycross {

class Lane : public sc_core::sc_module {
 public:
  Lane(sc_core::sc_module_name name, std::size_t index, const ModelContext& ctx, Rom& rom);

  StatFifo<ObjectJob> job_fifo;
  Mtr2 mtr2;
  StatFifo<MatrixJob> matrix_fifo;
  To to;
  StatFifo<LocalRayJob> local_ray_fifo;
  Cr cr;
  StatFifo<ObjectResult> result_fifo;

  const std::size_t index;
};

}  // namespace raycross
