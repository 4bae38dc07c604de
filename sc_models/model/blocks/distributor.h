// CROSS's distributor with the division automaton D1: splits the K_ob objects into
// K_gr = ceil(K_ob / kpr) groups and hands object j of each group to lane j, ray after ray.
//
// Timing contract. D1 takes `cross.d1_latency` cycles once, before the first dispatch. Each
// group then costs `cross.group_overhead` cycles, after which its objects leave at
// `cross.distribution_width` objects per cycle (ceil(n / width) cycles for n objects). A full
// lane FIFO stalls the distributor (it dispatches in order). With `cross.groups_in_flight`
// = G > 0 a group may start only while fewer than G groups are dispatched and unresolved by
// the comparator; G = 0 leaves the overlap of groups to the FIFOs alone. Groups go out in the
// dataflow's order (dispatch_order.h). With records in memory, an object that has to be fetched
// leaves once its record is in the buffer (fetch_unit.h); the cycles waited are the memory's
// stall cycles, not stall_out. Untraced, a job for a lane FIFO with room is posted for its
// cycle (fifo.h): the distributor wakes only to wait for room, a group slot or a record.
#pragma once

#include <vector>

#include <systemc>

#include "model/block_stats.h"
#include "model/fifo.h"
#include "model/memory/record_source.h"
#include "model/model_context.h"
#include "model/resource_reporter.h"
#include "model/transactions.h"

namespace raycross {

class Distributor : public sc_core::sc_module, public ResourceReporter {
 public:
  Distributor(sc_core::sc_module_name name, const ModelContext& ctx,
              sc_core::sc_semaphore* group_slots);

  sc_core::sc_vector<sc_core::sc_fifo_out<ObjectJob>> job_out;
  // With memory.kind dram: where the records come from (fetch_unit.h); null otherwise.
  RecordSource* fetch = nullptr;
  BlockStats stats;
  std::uint64_t groups = 0;  // K_gr computed by D1
  ResourceCount resources() const override { return distributor_resources(m_ctx.plan); }

 private:
  void end_of_elaboration() override;
  void thread();

  const ModelContext& m_ctx;
  sc_core::sc_semaphore* m_group_slots;
  std::vector<Fifo<ObjectJob>*> m_post_lanes;  // per lane: its FIFO, when it takes posted jobs
  Traced<std::int64_t> m_group;
  Traced<std::int64_t> m_object;
};

}  // namespace raycross
