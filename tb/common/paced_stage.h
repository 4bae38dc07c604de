// The exact times of a lane block's bench, Source -> FIFO -> block -> FIFO -> Sink (bench.h)
// with both ends paced, from the fast engine's recurrences of the FIFOs and the block
// (engine/stage_times.h): what the SystemC block must reproduce cycle for cycle.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "common/bench.h"
#include "engine/stage_times.h"

namespace raycross::tb {

struct PacedStage {
  bool pipelined = false;
  std::size_t slots = 1;  // a pipelined block's capacity (lane_block.h)
  Cycles latency = 1, interval = 1;
  int in_depth = 1, out_depth = 1;  // the FIFOs around it
};

struct PacedTimes {
  std::vector<Cycles> sent_at, received_at;  // as Source and Sink record them
  BlockStats stats;                          // the block's
};

// `n` items through `stage`, the source and the sink drawing their gaps as bench.h's do: the
// source writes item i `gap` cycles after it wrote item i - 1, or when the FIFO has room; the
// sink reads it `gap` cycles after it read item i - 1, or when it is there.
inline PacedTimes paced_times(std::size_t n, const PacedStage& stage, Pacer source, Pacer sink) {
  FifoTimes in(stage.in_depth), out(stage.out_depth);
  StageTimes block(stage.pipelined, stage.slots);
  PacedTimes t;
  Cycles sent = 0, received = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sent = std::max(sent + source.next(), in.space());
    in.wrote(sent);
    const StageTimes::Pass p =
        block.pass(sent, stage.latency, stage.interval, out.space(), t.stats);
    in.read(p.read);
    out.wrote(p.wrote);
    received = std::max(received + sink.next(), p.wrote);
    out.read(received);
    t.sent_at.push_back(sent);
    t.received_at.push_back(received);
  }
  return t;
}

}  // namespace raycross::tb
