// Block MTR2: builds the object's rotation matrix D (docs/format.md §1) from its three angles,
// whose sin/cos it reads from the shared ROM.
//
// Timing contract. On accepting an object, MTR2 asks the ROM for three reads in that cycle;
// the matrix is ready mtr2_compute() = 2*M1 + A1 cycles after the last read's data (see
// rom.h for grants and contention). Not pipelined by default; `mtr2.pipelined` accepts one
// object per cycle. The cycles a sequential MTR2 holds an object until its last read is granted
// are its wait_rom, not busy (block_stats.h). A held object (object_stationary, after the first
// ray of its batch) reuses the matrix in one cycle. Untraced, a sequential MTR2 behind shared
// ports asks the ROM without waiting for the arbitration and learns its grants when it next
// runs, a cycle or more later (rom.h); the cycles are the same.
#pragma once

#include "model/blocks/lane_block.h"
#include "model/blocks/rom.h"
#include "model/resource_reporter.h"
#include "model/transactions.h"

namespace raycross {

class Mtr2 : public LaneBlock<Mtr2, ObjectJob, MatrixJob>, public ResourceReporter {
 public:
  Mtr2(sc_core::sc_module_name name, const ModelContext& ctx, std::size_t lane, bool traced);
  ResourceCount resources() const override { return mtr2_resources(m_ctx.config); }
  // In a traced run shared ROM ports arbitrate each cycle's requests in the kernel's time.
  bool reads_ahead() const override { return m_ctx.timing.rom_ports == 0 || !m_ctx.tracer; }

  sc_core::sc_port<RomReadIf> rom;  // the shared sin/cos ROM

 private:
  friend LaneBlock;
  Timed process(const ObjectJob& job);
  void settle(Timed& result, Cycles accepted);
  bool undecided();
  void start_of_simulation() override;
  // Touched for every object: the bound ROM (read once the binding is done, instead of through
  // the port each time), the lane's request and the matrix; the event last, read only when
  // notified.
  RomReadIf* m_rom = nullptr;
  std::size_t m_lane;
  RomRequest m_request;        // the reads of the object being built, until settle()
  RotationMatrix m_held{};     // the last object's matrix, for the rays that reuse it
  sc_core::sc_event m_booked;  // reading ahead: the ROM has booked m_request
};

}  // namespace raycross
