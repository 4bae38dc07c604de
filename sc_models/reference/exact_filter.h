// The exact reference's filtered evaluation, as CGAL's filtered predicates do it: every
// comparison of docs/format.md §1 (the sign of div, which face enters and leaves, t_in < t_out,
// t_in >= 0, the nearest object, their ties) is first decided on double intervals that enclose
// the exact values (filter_interval.h); only where an interval cannot decide do the faces and
// objects concerned go through the exact arithmetic of exact_pair.h. The values the results
// carry (t0 and t0_lo, t_in, t_out, margins) are computed exactly, and only for the objects
// whose values reach the result: the nearest object, and the objects whose margin intervals
// could hold the ray's margin. The results equal the unfiltered evaluation's bit for bit.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "input/scene.h"
#include "reference/exact_pair.h"
#include "reference/exact_reference.h"
#include "reference/filter_faces.h"
#include "reference/filter_interval.h"

namespace raycross {

class ExactFilter {
 public:
  explicit ExactFilter(const ExactScene& exact);

  ExactCrossing object(std::size_t object, const Ray& ray) const;
  ExactNearestHit trace(const Ray& ray) const;
  ExactReference::FilterCounts counts() const;

 private:
  struct FilterObject {
    Interval d[3][3];
    double p[3];
  };
  struct FilterFace {
    double n[3];  // exact
    Interval d;
  };
  struct RayState;
  struct Pair;

  Pair decide(std::size_t object, RayState& ray) const;
  void decide_faces(Pair& pair, RayState& ray) const;
  void decide_margin(Pair& pair) const;
  const ExactFrame& frame(Pair& pair, RayState& ray) const;
  Frac exact_face_t(Pair& pair, RayState& ray, int face) const;
  const Frac& exact_t_in(Pair& pair, RayState& ray) const;
  const Frac& exact_t_out(Pair& pair, RayState& ray) const;
  const PairResult& complete(Pair& pair, RayState& ray) const;

  const ExactScene& m_exact;
  std::vector<FilterObject> m_objects;
  std::vector<std::vector<FilterFace>> m_prototypes;
  std::vector<FaceArrays> m_face_arrays;
  mutable std::atomic<std::uint64_t> m_pairs{0}, m_fallbacks{0}, m_exact_faces{0};
};

}  // namespace raycross
