// The fetch unit: reads the objects' records from memory through a TLM-2.0 initiator socket
// (approximately-timed base protocol) into the on-chip record buffer in front of the
// distributor. Its issue rules and the buffer are those of memory/dram_timing.h: one request a
// cycle in address order, at most memory.max_outstanding in flight, none into buffer space that
// still holds records the distributor has not handed out. The distributor waits for a record
// (wait_record) and reports it gone (dispatched); with memory.kind ideal there is no fetch unit.
#pragma once

#include <cstdint>
#include <vector>

#include <tlm_utils/simple_initiator_socket.h>
#include <systemc>
#include <tlm>

#include "memory/dram_timing.h"
#include "model/memory/record_source.h"
#include "model/model_context.h"
#include "model/resource_reporter.h"

namespace raycross {

class MemoryTrace;

class FetchUnit : public sc_core::sc_module, public RecordSource, private tlm::tlm_mm_interface {
 public:
  // `passes`: how often the records are read (dispatch_order.h); `trace` may be null.
  FetchUnit(sc_core::sc_module_name name, const ModelContext& ctx, std::uint64_t passes,
            MemoryTrace* trace);

  tlm_utils::simple_initiator_socket<FetchUnit> socket;
  FetchStats stats;

  void wait_record(std::uint64_t pass, std::uint32_t object) override;
  void dispatched(std::uint64_t pass, std::uint32_t object) override;

 private:
  void issue_thread();
  tlm::tlm_sync_enum nb_transport_bw(tlm::tlm_generic_payload& trans, tlm::tlm_phase& phase,
                                     sc_core::sc_time& delay);
  void completed(std::size_t slot);
  void free(tlm::tlm_generic_payload* trans) override;

  const ModelContext& m_ctx;
  const RecordStream& m_stream;
  MemoryTrace* m_trace;
  std::uint64_t m_total;  // bursts over all passes
  std::uint64_t m_outstanding_max, m_buffer_bursts;
  bool m_buffer_binds;
  std::uint64_t m_done_prefix = 0;  // bursts 0 .. m_done_prefix - 1 have all returned
  std::uint64_t m_emptied = 0;      // bursts 0 .. m_emptied - 1 hold no record any more
  std::vector<char> m_done;         // ring: burst returned (out of order across channels)
  std::vector<tlm::tlm_generic_payload> m_payloads;  // ring of max_outstanding
  std::vector<std::uint64_t> m_burst_of;             // the burst each payload carries
  std::vector<char> m_slot_busy;                     // its request has not returned yet
  std::vector<unsigned char> m_data;                 // the payloads' data, burst bytes each
  bool m_request_open = false;                       // BEGIN_REQ sent, END_REQ not yet seen
  sc_core::sc_event m_returned, m_emptied_more, m_end_req;
};

}  // namespace raycross
