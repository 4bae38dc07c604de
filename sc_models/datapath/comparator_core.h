// Arithmetic core of block CROSS's comparator and of D1: the nearest crossed object over a stream
// of per-object results, lowest object index winning equal t0, and the hit count.
#pragma once

#include <cstdint>

#include "datapath/cr_core.h"

namespace raycross {

// D1: K_gr = ceil(K_ob / kpr).
inline std::uint64_t group_count(std::uint64_t objects, std::uint64_t kpr) {
  return (objects + kpr - 1) / kpr;
}

struct NearestHit {
  bool hit = false;
  std::int64_t object = -1;
  int face = -1;
  double t = 0.0;
  std::uint64_t hits = 0;    // objects crossed
  std::uint64_t inside = 0;  // objects whose inside the origin lies in
};

// Offers object `index` to the running minimum. Callers offer objects in increasing index
// order within a candidate set, so strict < keeps the lowest index on a tie.
inline void offer(NearestHit& best, std::int64_t index, const Crossing& r) {
  if (r.inside) ++best.inside;
  if (!r.cross) return;
  ++best.hits;
  if (!best.hit || r.t0 < best.t) {
    best.hit = true;
    best.object = index;
    best.face = r.gin;
    best.t = r.t0;
  }
}

// Merges the minimum of a later set of objects (all with higher indices) into `best`.
inline void merge_later(NearestHit& best, const NearestHit& later) {
  best.hits += later.hits;
  best.inside += later.inside;
  if (later.hit && (!best.hit || later.t < best.t)) {
    best.hit = true;
    best.object = later.object;
    best.face = later.face;
    best.t = later.t;
  }
}

}  // namespace raycross
