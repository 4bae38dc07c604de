// The blocks' names in the model's hierarchy, which are also their keys in stats.json
// (`blocks`, `bottleneck.stats_key`, `elided[].block`). The SystemC modules are named so that
// `name()` gives these (tb/model/test_cross.cpp checks it); the fast engine, the bounds and the
// elaboration, which build no modules, use them from here.
#pragma once

namespace raycross::block_names {

inline constexpr const char* kTop = "top";
inline constexpr const char* kRom = "top.rom";
inline constexpr const char* kCross = "top.cross";
inline constexpr const char* kDistributor = "top.cross.distributor";
inline constexpr const char* kComparator = "top.cross.comparator";
// Lane j's blocks are top.cross.lane_<j>.mtr2 and so on; stats.json sums them over the lanes
// under these names.
inline constexpr const char* kLanePrefix = "top.cross.lane_";
inline constexpr const char* kLaneMtr2 = "top.cross.lane_*.mtr2";
inline constexpr const char* kLaneTo = "top.cross.lane_*.to";
inline constexpr const char* kLaneCr = "top.cross.lane_*.cr";

}  // namespace raycross::block_names
