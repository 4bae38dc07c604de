// The exact reference's filtered evaluation, as CGAL's filtered predicates do it: every
// comparison of docs/format.md §1 (the sign of div, which face enters and leaves, t_in < t_out,
// t_in >= 0, the nearest object, their ties) is first decided on double bounds that enclose
// the exact values (filter_faces.h, filter_interval.h); only where a bound cannot decide do the
// faces and objects concerned go through the exact arithmetic of exact_pair.h. The values the
// results carry (t0 and t0_lo, t_in, t_out, margins) are computed exactly, and only for the
// objects whose values reach the result: the nearest object, and the objects whose margin
// intervals could hold the ray's margin. The results equal the unfiltered evaluation's bit for
// bit.
//
// trace() first asks each pair a cheaper question (bounding_faces.h): a few of the prototype's
// faces (up to 24, all of a small prototype's) bound it on all sides, and since t_in is at least
// any entering face's t and t_out at most any leaving face's, two of them can prove that the ray
// neither crosses the object nor starts inside it (rejects()). Such a pair counts for nothing
// in a hit ray (its hits, inside count, nearest object and margin come from crossed objects
// only); a missed ray's margin is the smallest over all objects, so a rejected object still
// needs its full bounds there unless a lower bound on its margin, from the same two faces,
// clears the smallest upper bound of the others, and only where every face's t is known to be
// finite (t_bounded(): else its margin may round to 0 or NaN whatever the bound says).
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

// The filter's bounds on a face: its normal, exact in doubles, and an interval around its d.
struct FilterFace {
  double n[3];
  Interval d;
};

// What the filter keeps of a prototype: its faces' bounds, the same as arrays for the fast
// bounds, and its bounding faces.
struct FilterPrototype {
  std::vector<FilterFace> faces;
  FaceArrays arrays;
  FaceArrays bounding;
};

// A scene's prototypes in exact form (exact_reference.h): per prototype its planes, exact, and
// the filter's bounds on them. They depend on the prototypes alone, so references on one scene
// share them.
struct ExactPrototypes {
  std::vector<std::vector<FaceData>> exact;
  std::vector<FilterPrototype> filter;
};

FilterPrototype filter_prototype(const std::vector<FaceData>& faces);

class ExactFilter {
 public:
  // Both must outlive the filter.
  ExactFilter(const std::vector<ObjectData>& objects, const ExactPrototypes& prototypes);

  ExactCrossing object(std::size_t object, const Ray& ray) const;
  ExactNearestHit trace(const Ray& ray) const;
  ExactReference::FilterCounts counts() const;
  ExactReference::Rejection rejection(std::size_t object, const Ray& ray) const;

 private:
  struct FilterObject {
    Interval d[3][3];
    BallMatrix ball;  // the same matrix as centres and radii
    double p[3];
  };
  struct RayState;
  struct Pair;
  struct FrameBounds;
  struct Rejected {
    std::size_t object;
    double margin_lo;
  };

  FrameBounds frame_bounds(std::size_t object, const Ray& ray) const;
  void frame_intervals(std::size_t object, const Ray& ray, Interval o[3], Interval v[3]) const;
  bool rejects(std::size_t object, const FrameBounds& b, RayState& ray, double& margin_lo) const;
  bool t_bounded(std::size_t object, const FrameBounds& b) const;
  Pair decide(std::size_t object, const FrameBounds& b, RayState& ray) const;
  void decide_faces(Pair& pair, const FrameBounds& b, RayState& ray) const;
  void decide_margin(Pair& pair) const;
  const ExactFrame& frame(Pair& pair, RayState& ray) const;
  Frac exact_face_t(Pair& pair, RayState& ray, int face) const;
  const Frac& exact_t_in(Pair& pair, RayState& ray) const;
  const Frac& exact_t_out(Pair& pair, RayState& ray) const;
  const PairResult& complete(Pair& pair, RayState& ray) const;

  const std::vector<ObjectData>& m_exact_objects;
  const ExactPrototypes& m_prototypes;
  std::vector<FilterObject> m_objects;
  mutable std::atomic<std::uint64_t> m_pairs{0}, m_fallbacks{0}, m_exact_faces{0}, m_rejected{0};
};

}  // namespace raycross
