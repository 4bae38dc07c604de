// Per-block statistics: every cycle of the run is busy (computing, or holding its input port
// for a pipelined block's initiation interval), waiting for ROM read grants, stalled on a full
// output, or waiting for input.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

namespace raycross {

struct BlockStats {
  std::uint64_t busy = 0;       // cycles computing (pipelined: initiation intervals)
  std::uint64_t stall_out = 0;  // cycles blocked on a full output (back-pressure)
  std::uint64_t wait_rom = 0;   // cycles holding an object until shared ROM ports grant its reads
  std::uint64_t items = 0;      // transactions completed

  // Waiting for input is what is left of the run.
  std::uint64_t stall_in(std::uint64_t total_cycles) const {
    const std::uint64_t used = busy + stall_out + wait_rom;
    return used < total_cycles ? total_cycles - used : 0;
  }

  void add(const BlockStats& o) {
    busy += o.busy;
    stall_out += o.stall_out;
    wait_rom += o.wait_rom;
    items += o.items;
  }

  nlohmann::json to_json(std::uint64_t total_cycles) const {
    return {{"busy", busy},
            {"stall_in", stall_in(total_cycles)},
            {"stall_out", stall_out},
            {"wait_rom", wait_rom},
            {"items", items},
            {"utilisation", total_cycles ? static_cast<double>(busy) / total_cycles : 0.0}};
  }
};

}  // namespace raycross
