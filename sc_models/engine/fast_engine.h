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

#include "input/config.h"
#include "model/measurements.h"
#include "model/model_context.h"

namespace raycross {

// Why the fast engine cannot run this configuration, or empty when it can.
std::string fast_engine_unsupported(const Config& config, bool tracing);

Measurements run_fast_engine(const ModelContext& ctx);

}  // namespace raycross
