// Exact reference of docs/format.md §1: the same algorithm as reference.h's double model (MTR2's
// matrix, TO's transform, CR's faces, the comparator's nearest object), evaluated in exact rational
// arithmetic. Every scene double is a dyadic rational and so is every sin/cos value fed in, so
// the matrix, o, v, dev and div are exact dyadic numbers (big integer times a power of two) and
// every t = -dev/div is an exact fraction; t's are ordered by exact cross-multiplication. Exact
// ties (t_in == t_out, two faces or two objects at one t) are therefore visible, which no
// floating-point reference can show.
//
// The face planes are the scene's data taken exactly: the stored normal n and first vertex p0
// with d = -(n . p0) computed exactly (the double model rounds d; this one does not).
//
// Two sources of sin/cos: the given doubles (the ROM's own words: the difference from a run is
// then the datapath's error alone), or the objects' angles to about 330 bits (Boost's
// cpp_bin_float_100, taken exactly), so that the difference is the total error of datapath and
// ROM. The second is the only source of non-representable inputs; exact ties in it are ties to
// 1e-100, not exact.
//
// trace() and object() go through a floating-point filter (exact_filter.h): comparisons are
// decided on proven double bounds where those can decide, in exact arithmetic where they
// cannot, and the values the results carry are computed exactly; the results are the
// unfiltered evaluation's bit for bit (trace_unfiltered(), object_unfiltered()).
//
// The interface is double-only (no Boost types), so that callers need not compile the
// multiprecision headers.
#pragma once

#include <cstdint>
#include <future>
#include <limits>
#include <memory>
#include <vector>

#include "datapath/comparator_core.h"
#include "datapath/mtr2_core.h"
#include "input/scene.h"

namespace raycross {

// One ray against one object, exactly.
struct ExactCrossing {
  bool cross = false;   // t_in < t_out and t_in >= 0
  bool inside = false;  // t_in < 0 < t_out
  int gin = -1;         // entry face (first face in order on an exact tie), -1 when not crossed
  // t0 = t_in when crossed, as t0 + t0_lo: t0 the nearest double, t0_lo the rest to 1 ulp of
  // itself (so t0 - t0_lo and the exact value agree to ~106 bits).
  double t0 = 0.0;
  double t0_lo = 0.0;
  double t_in = -std::numeric_limits<double>::infinity();  // nearest doubles; +-inf unbounded
  double t_out = std::numeric_limits<double>::infinity();
  bool entry_tie = false;  // another entering face has exactly the entry face's t
  // Normalised distance of the cross/miss decision from flipping. Each condition has a margin:
  // t_in < t_out: (t_out - t_in) / max(|t_in|, |t_out|, 1); t_in >= 0: |t_in| / the same scale;
  // a face parallel to the ray (div == 0): |dev| / (sum |n_i o_i| + |d|), 0 for a ray lying in
  // the face's plane. A crossed object flips when any condition flips: the smallest margin; a
  // missed one only when every failing condition flips: the largest failing margin (+inf when
  // a condition cannot flip, e.g. no entering face).
  double margin = std::numeric_limits<double>::infinity();
};

// One ray against the scene, exactly: docs/format.md §1's CROSS on the exact per-object results.
struct ExactNearestHit {
  bool hit = false;
  std::int64_t object = -1;  // lowest index among exactly equal t0
  int face = -1;
  double t = 0.0;     // nearest double of the exact t0
  double t_lo = 0.0;  // exact t0 - t, rounded
  std::uint64_t hits = 0;
  std::uint64_t inside = 0;
  bool object_tie = false;  // another crossed object has exactly the winner's t0
  bool entry_tie = false;   // the winner's entry face ties with another of its faces
  // Margin of the ray's hit/miss: a missed ray flips when any object flips (the smallest
  // object margin); a hit ray only when every crossed object does (the largest).
  double margin = std::numeric_limits<double>::infinity();

  NearestHit nearest() const;  // as the comparator reports it (t rounded to double)
};

// A scene's prototypes in exact form, with the filter's bounds on their faces (exact_filter.h):
// they depend on the prototypes alone, so references on one scene can share them.
struct ExactPrototypes;
std::shared_ptr<const ExactPrototypes> exact_prototypes(const Scene& scene);

// Holds a reference to the scene (which must outlive it) and the exact per-object matrices and
// per-prototype planes, computed once.
class ExactReference {
 public:
  // exact_prototypes() of the same scene, possibly still in the making on another thread: a
  // reference computes its objects first and then waits for them. Without them (an invalid
  // future), it makes its own.
  using SharedPrototypes = std::shared_future<std::shared_ptr<const ExactPrototypes>>;

  // sin/cos are the given per-object values (e.g. rom_lookups(scene, rom)), taken exactly.
  ExactReference(const Scene& scene, const std::vector<PoseSinCos>& sincos,
                 SharedPrototypes prototypes = {});
  // sin/cos of every object's angles in high precision: the total-error reference.
  explicit ExactReference(const Scene& scene, SharedPrototypes prototypes = {});
  ~ExactReference();
  ExactReference(const ExactReference&) = delete;
  ExactReference& operator=(const ExactReference&) = delete;

  // Filtered (exact_filter.h): comparisons decided in double intervals where those can, exact
  // arithmetic only where they cannot and for the values the result carries.
  ExactCrossing object(std::size_t object, const Ray& ray) const;
  ExactNearestHit trace(const Ray& ray) const;
  std::vector<ExactNearestHit> trace_all() const;

  // The same results, bit for bit, with every comparison in exact arithmetic: the check on the
  // filter.
  ExactCrossing object_unfiltered(std::size_t object, const Ray& ray) const;
  ExactNearestHit trace_unfiltered(const Ray& ray) const;

  // What the filter did so far, over every call on this reference.
  struct FilterCounts {
    std::uint64_t pairs = 0;        // ray-object pairs through the filter
    std::uint64_t fallbacks = 0;    // comparisons the intervals could not decide
    std::uint64_t exact_faces = 0;  // faces evaluated in exact arithmetic (decisions and values)
    std::uint64_t rejected = 0;     // pairs of trace() settled by a few bounding faces alone
  };
  FilterCounts filter_counts() const;

  // What the bounding faces say of one pair in trace() (exact_filter.h), for the tests:
  // rejected, the ray neither crosses the object nor starts inside it; margin_lo, a lower bound
  // on its margin, which trace() relies on only where margin_holds (every face's t is bounded).
  struct Rejection {
    bool rejected = false;
    double margin_lo = 0.0;
    bool margin_holds = false;
  };
  Rejection rejection(std::size_t object, const Ray& ray) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

// sin and cos of an angle in degrees from the high-precision evaluation, rounded to the nearest
// doubles (exact 0 and +-1 at multiples of 90 degrees, as sincos_degrees gives).
SinCos sincos_degrees_nearest(double degrees);

}  // namespace raycross
