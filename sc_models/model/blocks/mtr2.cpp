#include "model/blocks/mtr2.h"

#include "datapath/datapath.h"

namespace raycross {

namespace {
// Worst-case pipeline depth without ROM contention: the ROM's latency plus the arithmetic.
std::size_t mtr2_slots(const ModelContext& ctx) {
  return static_cast<std::size_t>(ctx.timing.rom_latency + ctx.timing.rom_reads_per_object +
                                  ctx.timing.mtr2_compute()) +
         1;
}
}  // namespace

Mtr2::Mtr2(sc_core::sc_module_name name, const ModelContext& ctx, std::size_t lane, bool traced)
    : LaneBlock(name, ctx, ctx.config.mtr2.pipelined, mtr2_slots(ctx), traced),
      rom("rom"),
      m_lane(lane) {
  wakes_on(m_booked);
}

void Mtr2::start_of_simulation() { m_rom = rom.operator->(); }

Mtr2::Timed Mtr2::process(const ObjectJob& job) {
  // Object-stationary: the lane holds the object and the matrix MTR2 made for it; handing it on
  // is one register read, with no ROM reads.
  if (job.held) return {{job, m_held}, 1, 1, 0};
  const PoseSinCos& pose = m_rom->lookup(job.object);
  m_held =
      with_datapath(m_ctx.datapath, [&](const auto& s) { return mtr2_matrix(s.matrix, pose); });
  const bool pipelined = m_ctx.config.mtr2.pipelined;
  const unsigned reads = m_ctx.timing.rom_reads_per_object;
  if (!pipelined && !m_traced && m_ctx.timing.rom_ports > 0) {
    // The result leaves MTR2's latency without contention after the request at the earliest:
    // by then this cycle's arbitration is over, and settle() reads it; read ahead, settle()
    // waits for the ROM's booking (undecided()).
    m_request.lane = m_lane;
    m_request.reads = reads;
    if (reading_ahead()) {
      m_request.cycle = accepted();
      m_rom->ask_ahead(m_request);
    } else {
      m_rom->ask(m_request);
    }
    const Cycles earliest = m_ctx.timing.mtr2_latency();
    Timed r{{job, m_held}, earliest, earliest, 0};
    r.unsettled = true;
    return r;
  }
  const Cycles now = m_ctx.now();  // still this cycle after a shared ROM's arbitration
  const Cycles data_ready = m_rom->read(m_lane, reads);
  const Cycles latency = data_ready - now + m_ctx.timing.mtr2_compute();
  // Cycles until the last read is granted: waiting for ports, not computing. A pipelined MTR2
  // accepts its next object meanwhile, so only a sequential one is held by the wait.
  const Cycles granted_after = data_ready - now - m_ctx.timing.rom_latency;
  return {{job, m_held}, latency, pipelined ? 1 : latency, pipelined ? 0 : granted_after};
}

bool Mtr2::undecided() {
  if (m_request.granted) return false;
  m_request.on_booked = &m_booked;
  return true;
}

void Mtr2::settle(Timed& result, Cycles accepted) {
  const Cycles data_ready = m_rom->granted(m_request);
  result.latency = data_ready - accepted + m_ctx.timing.mtr2_compute();
  result.interval = result.latency;
  result.wait = data_ready - accepted - m_ctx.timing.rom_latency;
  result.unsettled = false;
}

}  // namespace raycross
