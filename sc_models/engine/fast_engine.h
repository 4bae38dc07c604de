// The fast engine: the same model as the thread-per-block SystemC blocks (same block cores, same
// timing contract as lane_block.h, distributor.h and comparator.h), evaluated as exact
// recurrences over the objects in dispatch order instead of as communicating threads.
//
// Why it is exact. Every block takes its transactions in order, and every time in the model is
// a max of earlier times plus latencies: a block reads item k at max(item k written, itself
// free); it writes item k at max(done, the reader took item k - depth). Each such term belongs
// to an earlier object in dispatch order, so one pass over the objects computes every read,
// write and completion time the threads would reach.
//
// The shared ROM is the exception: it grants the requests of a cycle in lane order, after those
// of earlier cycles, and a lane may ask later in time for an earlier object than another lane.
// So the engine moves each block (distributor, each lane's MTR2, TO and CR, comparator) as far
// as known times allow, and books the earliest pending ROM request only when nothing can move
// (rom_times.h). tb/engine/test_fast_engine.cpp checks the two engines agree cycle for cycle on
// randomised configurations.
//
// What it does not model: VCD tracing. For that the thread engine runs; `sim.engine: auto`
// picks this engine otherwise.
#pragma once

#include <cstdint>
#include <vector>

#include "datapath/cr_core.h"
#include "input/config.h"
#include "model/measurements.h"
#include "model/model_context.h"

namespace raycross {

// Why the fast engine cannot run this configuration, or empty when it can.
std::string fast_engine_unsupported(const Config& config, bool tracing);

// What the datapath (MTR2, TO, CR) gives for one ray and one object, as it is stored: 16 bytes
// with every byte defined, so that equal crossings are equal records.
struct CrossingRecord {
  double t0 = 0.0;
  std::int32_t gin = -1;
  std::uint8_t cross = 0, inside = 0, zero[2] = {0, 0};
};
static_assert(sizeof(CrossingRecord) == 16, "a record is read back as its bytes");
inline CrossingRecord crossing_record(const Crossing& c) {
  CrossingRecord r;
  r.t0 = c.t0;
  r.gin = c.gin;
  r.cross = c.cross ? 1 : 0;
  r.inside = c.inside ? 1 : 0;
  return r;
}
inline Crossing crossing_from(const CrossingRecord& r) {
  Crossing c;
  c.t0 = r.t0;
  c.gin = r.gin;
  c.cross = r.cross != 0;
  c.inside = r.inside != 0;
  return c;
}

// The datapath's crossings of every ray with every object, at ray * objects + object. They
// depend on the scene and the datapath only, never on the architecture (lanes, timing, memory,
// dataflow): a sweep's points that differ only in the architecture compute them once and share
// them (docs/sweeps.md). The engine then runs its blocks' timing and the comparator on them.
struct SharedCrossings {
  const CrossingRecord* read = nullptr;          // given: used instead of the datapath's arithmetic
  std::vector<CrossingRecord>* write = nullptr;  // resized to every pair and filled
};

Measurements run_fast_engine(const ModelContext& ctx, SharedCrossings shared = {});

// Whether `table` holds this datapath's crossings, checked against the arithmetic on a sample
// of the pairs (every ray, every `stride`-th object and the last): a table made for another
// datapath differs there.
bool crossings_agree_on_sample(const ModelContext& ctx, const CrossingRecord* table,
                               std::uint64_t stride = 61);

}  // namespace raycross
