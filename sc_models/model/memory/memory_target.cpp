#include "model/memory/memory_target.h"

#include "model/systemc.h"

namespace raycross {

MemoryTarget::MemoryTarget(sc_core::sc_module_name name, const ModelContext& ctx)
    : sc_core::sc_module(name),
      socket("socket"),
      m_ctx(ctx),
      m_timing(ctx.config.memory),
      m_responses("responses") {
  socket.register_nb_transport_fw(this, &MemoryTarget::nb_transport_fw);
  RAYCROSS_THREAD(MemoryTarget, respond_thread);
}

tlm::tlm_sync_enum MemoryTarget::nb_transport_fw(tlm::tlm_generic_payload& trans,
                                                 tlm::tlm_phase& phase, sc_core::sc_time& delay) {
  if (phase == tlm::BEGIN_REQ) {
    ++requests;
    const Cycles issued = m_ctx.now() + delay.value() / m_ctx.period.value();
    const Cycles ready = m_timing.respond(issued, trans.get_address());
    trans.acquire();
    m_responses.notify(trans, m_ctx.until(ready - m_ctx.now()));
    phase = tlm::END_REQ;  // accepted at once: the channels queue the requests
    delay = sc_core::SC_ZERO_TIME;
    return tlm::TLM_UPDATED;
  }
  // END_RESP: the initiator took the data.
  return tlm::TLM_COMPLETED;
}

void MemoryTarget::respond_thread() {
  for (;;) {
    wait(m_responses.get_event());
    while (tlm::tlm_generic_payload* trans = m_responses.get_next_transaction()) {
      trans->set_response_status(tlm::TLM_OK_RESPONSE);
      tlm::tlm_phase phase = tlm::BEGIN_RESP;
      sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
      // TLM_COMPLETED or TLM_UPDATED with END_RESP end the transaction here; TLM_ACCEPTED
      // leaves END_RESP to come on the forward path, which needs nothing more from us.
      socket->nb_transport_bw(*trans, phase, delay);
      trans->release();
    }
  }
}

}  // namespace raycross
