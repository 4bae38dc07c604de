// The datapath a configuration describes: each stage in its configured format (arith and
// arith.stages), with the configured divider.
#pragma once

#include "datapath/datapath.h"
#include "input/config.h"

namespace raycross {

inline Datapath datapath(const Config& config) {
  const auto stage = [&](Stage s) { return DividerArith(config.format(s), config.divider); };
  return {stage(Stage::matrix), stage(Stage::transform), stage(Stage::plane),
          stage(Stage::divider)};
}

}  // namespace raycross
