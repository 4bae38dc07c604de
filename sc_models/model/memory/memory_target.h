// The built-in memory: a TLM-2.0 target speaking the approximately-timed base protocol. A
// request (BEGIN_REQ) is accepted at once (END_REQ); its data returns (BEGIN_RESP) in the cycle
// DramTiming gives (memory/dram_timing.h: bandwidth shared by the channels, latency, burst).
// Any other TLM-2.0 memory model, DRAMSys for one, can stand in its place on the fetch unit's
// socket (docs/memory.md, "Another memory model").
#pragma once

#include <tlm_utils/peq_with_get.h>
#include <tlm_utils/simple_target_socket.h>
#include <systemc>
#include <tlm>

#include "memory/dram_timing.h"
#include "model/model_context.h"

namespace raycross {

class MemoryTarget : public sc_core::sc_module {
 public:
  MemoryTarget(sc_core::sc_module_name name, const ModelContext& ctx);

  tlm_utils::simple_target_socket<MemoryTarget> socket;
  std::uint64_t requests = 0;

 private:
  tlm::tlm_sync_enum nb_transport_fw(tlm::tlm_generic_payload& trans, tlm::tlm_phase& phase,
                                     sc_core::sc_time& delay);
  void respond_thread();

  const ModelContext& m_ctx;
  DramTiming m_timing;
  tlm_utils::peq_with_get<tlm::tlm_generic_payload> m_responses;
};

}  // namespace raycross
