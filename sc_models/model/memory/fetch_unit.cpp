#include "model/memory/fetch_unit.h"

#include <algorithm>

#include "memory/memory_trace.h"
#include "model/systemc.h"

namespace raycross {

FetchUnit::FetchUnit(sc_core::sc_module_name name, const ModelContext& ctx, std::uint64_t passes,
                     MemoryTrace* trace)
    : sc_core::sc_module(name),
      socket("socket"),
      m_ctx(ctx),
      m_stream(*ctx.records),
      m_trace(trace),
      m_total(ctx.records->bursts_per_pass() * passes),
      m_outstanding_max(static_cast<std::uint64_t>(ctx.config.memory.max_outstanding)),
      m_buffer_bursts(static_cast<std::uint64_t>(ctx.config.memory.buffer) /
                      static_cast<std::uint64_t>(ctx.config.memory.burst)),
      m_buffer_binds(m_buffer_bursts < m_total),
      m_done(static_cast<std::size_t>(std::min(m_total, m_outstanding_max) + 1), 0),
      m_payloads(static_cast<std::size_t>(m_outstanding_max)),
      m_burst_of(static_cast<std::size_t>(m_outstanding_max), 0),
      m_slot_busy(static_cast<std::size_t>(m_outstanding_max), 0),
      m_data(static_cast<std::size_t>(m_outstanding_max * ctx.records->burst_bytes()), 0) {
  socket.register_nb_transport_bw(this, &FetchUnit::nb_transport_bw);
  for (std::size_t i = 0; i < m_payloads.size(); ++i) {
    tlm::tlm_generic_payload& p = m_payloads[i];
    p.set_mm(this);
    p.set_command(tlm::TLM_READ_COMMAND);
    p.set_data_length(static_cast<unsigned>(m_stream.burst_bytes()));
    p.set_data_ptr(&m_data[i * m_stream.burst_bytes()]);
    p.set_streaming_width(static_cast<unsigned>(m_stream.burst_bytes()));
  }
  RAYCROSS_THREAD(FetchUnit, issue_thread);
}

void FetchUnit::free(tlm::tlm_generic_payload*) {}  // the payloads are the unit's own

void FetchUnit::issue_thread() {
  for (std::uint64_t g = 0; g < m_total; ++g) {
    // Request g waits for request g - max_outstanding (whose payload it takes) to have returned,
    // and for buffer space.
    const std::size_t slot = static_cast<std::size_t>(g % m_outstanding_max);
    while (m_slot_busy[slot]) wait(m_returned);
    while (m_buffer_binds && g >= m_buffer_bursts && m_emptied <= g - m_buffer_bursts)
      wait(m_emptied_more);
    tlm::tlm_generic_payload& trans = m_payloads[slot];
    const std::uint64_t address = (g % m_stream.bursts_per_pass()) * m_stream.burst_bytes();
    trans.set_address(address);
    trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    trans.acquire();
    m_burst_of[slot] = g;
    m_slot_busy[slot] = 1;
    ++stats.requests;
    stats.bytes_read += m_stream.burst_bytes();
    if (m_trace) m_trace->request(m_ctx.now(), address, m_stream.burst_bytes());
    tlm::tlm_phase phase = tlm::BEGIN_REQ;
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    m_request_open = true;
    const tlm::tlm_sync_enum status = socket->nb_transport_fw(trans, phase, delay);
    if (status == tlm::TLM_COMPLETED) {  // answered at once (a target without timing)
      m_request_open = false;
      completed(slot);
      trans.release();
    } else if (phase == tlm::END_REQ || phase == tlm::BEGIN_RESP) {
      m_request_open = false;  // BEGIN_RESP: nb_transport_bw completes it
    }
    // The base protocol sends no BEGIN_REQ before the last one's END_REQ.
    while (m_request_open) wait(m_end_req);
    wait(m_ctx.until(1));  // one request a cycle
  }
}

tlm::tlm_sync_enum FetchUnit::nb_transport_bw(tlm::tlm_generic_payload& trans,
                                              tlm::tlm_phase& phase, sc_core::sc_time&) {
  if (phase == tlm::END_REQ) {
    m_request_open = false;
    m_end_req.notify();
    return tlm::TLM_ACCEPTED;
  }
  if (phase == tlm::BEGIN_RESP) {
    if (m_request_open) {  // BEGIN_RESP implies END_REQ
      m_request_open = false;
      m_end_req.notify();
    }
    completed(static_cast<std::size_t>(&trans - m_payloads.data()));
    trans.release();
    phase = tlm::END_RESP;
    return tlm::TLM_COMPLETED;
  }
  return tlm::TLM_ACCEPTED;
}

void FetchUnit::completed(std::size_t slot) {
  const std::uint64_t burst = m_burst_of[slot];
  m_slot_busy[slot] = 0;
  stats.last_response = std::max(stats.last_response, m_ctx.now());
  m_done[burst % m_done.size()] = 1;
  while (m_done_prefix < m_total && m_done[m_done_prefix % m_done.size()]) {
    m_done[m_done_prefix % m_done.size()] = 0;
    ++m_done_prefix;
  }
  m_returned.notify();
}

void FetchUnit::wait_record(std::uint64_t pass, std::uint32_t object) {
  const std::uint64_t last = pass * m_stream.bursts_per_pass() + m_stream.last_burst(object);
  const Cycles before = m_ctx.now();
  while (m_done_prefix <= last) wait(m_returned);
  stats.stall_cycles += m_ctx.now() - before;
  ++stats.records;
}

void FetchUnit::dispatched(std::uint64_t pass, std::uint32_t object) {
  // Bursts before the next record's first hold nothing the distributor still needs.
  const std::uint64_t base = pass * m_stream.bursts_per_pass();
  const std::uint64_t next = object + 1 < m_stream.records()
                                 ? base + m_stream.first_burst(object + 1)
                                 : base + m_stream.bursts_per_pass();
  if (next > m_emptied) {
    m_emptied = next;
    m_emptied_more.notify();
  }
}

}  // namespace raycross
