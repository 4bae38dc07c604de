// One ray against one object in exact arithmetic, in pieces that the exact reference's two
// evaluations share (exact_reference.h): the unfiltered one runs them all; the filtered one
// (exact_filter.h) decides most comparisons in double intervals and calls these only for the
// faces and values it cannot settle. Both finish through finish_crossing(), so whatever the
// filter skipped, the reported fields come from the same exact code.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "input/scene.h"
#include "reference/dyadic.h"
#include "reference/exact_reference.h"

namespace raycross {

struct ExactSinCos {
  Dy sin, cos;
};

struct ObjectData {
  Dy d[3][3];  // MTR2's D, exact
  Dy p[3];
  std::uint32_t prototype = 0;
};

struct FaceData {
  Dy n[3];
  Dy d;  // -(n . p0), exact
  Dy abs_d;
};

ObjectData make_object(const Object& obj, const ExactSinCos& psi, const ExactSinCos& theta,
                       const ExactSinCos& gamma);
FaceData make_face(const Face& face);

// The ray in the object's coordinates (TO), exact.
struct ExactFrame {
  Dy o[3], v[3];
};
ExactFrame exact_frame(const ObjectData& obj, const Dy origin[3], const Dy direction[3]);

// CR's two dot products for one face.
struct FaceTerms {
  Dy dev, div;
};
FaceTerms face_terms(const FaceData& face, const ExactFrame& frame);

// A face parallel to the ray (div == 0): |dev| / (sum |n_i o_i| + |d|), 0 when dev is 0.
double parallel_margin(const FaceData& face, const ExactFrame& frame, const Dy& dev);

// t = -dev / div of a face with div != 0, with a positive denominator.
Frac face_t(const FaceTerms& terms);

// What the face loop leaves for the decision: the entry and exit t, the entry face, whether
// another entering face ties with it, and the parallel faces' verdict and margins.
struct FaceScan {
  bool has_in = false, has_out = false;
  Frac t_in, t_out;
  int gin = -1;
  bool tie = false;
  bool rejected = false;  // a parallel face has the ray outside it
  double parallel_ok = std::numeric_limits<double>::infinity();  // smallest non-rejecting
  double parallel_fail = 0.0;                                    // largest rejecting
};

// Every face of the object in exact arithmetic.
FaceScan scan_faces(const std::vector<FaceData>& faces, const ExactFrame& frame);

// The rest t_in - t0 of a crossed object's entry t past its nearest double t0, rounded.
double exact_t0_lo(const Frac& t_in, double t0);

// The per-object result with its exact entry t (set when crossed), for the comparator.
struct PairResult {
  ExactCrossing r;
  Frac t_in;
};

// The cross/inside decision, the nearest doubles of t_in and t_out, t0 and the margin.
PairResult finish_crossing(FaceScan scan);

}  // namespace raycross
