// Arithmetic core of block CR: ray (in object coordinates) against one convex polyhedron, face by
// face in the prototype's order (docs/format.md §1; Haines' test with the paper's P0BL dot
// products).
//
// Generic over the datapath arithmetic (number_format.h): the face's normal and first vertex are
// rounded into the format, d = -(n . p0) is a P0BL as in the block (timing.h), then
// dev = n . o + d, div = n . v and t = (-dev) / div, each operation rounded. In fp64 that d is
// bit for bit the stored face.d (scene.h: plane_offset uses the same order), so the fp64
// datapath reads it instead. The two-argument overload is the fp64 datapath.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

#include "datapath/geometry.h"
#include "datapath/number_format.h"
#include "datapath/to_core.h"

namespace raycross {

struct Crossing {
  bool cross = false;   // t_in < t_out and t_in >= 0, no NaN seen
  bool inside = false;  // origin inside: t_in < 0 < t_out (not a hit)
  int gin = -1;         // entry face, -1 when not crossed
  double t0 = 0.0;      // t_in when crossed
};

// The plane offset d of a face in the plane stage's format, given its normal n in the format.
template <class A>
inline double face_offset(const A& a, const Face& face, const glm::dvec3& n) {
  if (a.identity()) return face.d;
  return a.neg(p0bl(a, n, in3(a, face.p0)));
}

// dev = n . o + d and div = n . v of one face, in the datapath (shared by the CR variants).
struct FacePlane {
  double dev, div;
};
template <class A>
inline FacePlane face_plane(const A& a, const Face& face, const LocalRay& ray) {
  const glm::dvec3 n = in3(a, face.normal);
  return {a.add(p0bl(a, n, ray.origin), face_offset(a, face, n)), p0bl(a, n, ray.direction)};
}

// The local ray as CR holds it: rounded into the plane stage's format.
template <class P>
inline LocalRay ray_in(const P& p, const LocalRay& ray) {
  return {in3(p, ray.origin), in3(p, ray.direction)};
}

// dev and div of one face as the divider stage `q` receives them, computed in the plane stage
// `p`; false when either is NaN (a reduced format overflowing into inf - inf), which makes the
// object a miss, never a hit. Shared by the CR variants.
template <class P, class Q>
inline bool divider_operands(const P& p, const Q& q, const Face& face, const LocalRay& ray,
                             FacePlane& out) {
  const FacePlane plane = face_plane(p, face, ray);
  if (std::isnan(plane.dev) || std::isnan(plane.div)) return false;
  out = {q.in(plane.dev), q.in(plane.div)};
  return true;
}

// The interval state after the faces and the decision of docs/format.md §1 on it (shared by the CR
// variants so that they decide alike).
inline Crossing cr_decide(bool missed, double t_in, double t_out, int gin) {
  Crossing r;
  if (missed) return r;
  if (t_in < t_out) {
    if (t_in >= 0.0) {
      r.cross = true;
      r.gin = gin;
      r.t0 = t_in;
    } else if (t_out > 0.0) {
      r.inside = true;
    }
  }
  return r;
}

// The face loop of the CR variants: the local ray rounded into the plane stage `p`, then each
// face in the prototype's order, its dev and div as the divider stage `q` receives them handed to
// `on_face(dev, div, f)`, which returns false when the object is missed (a NaN dev or div misses
// before it). Stops at the first miss; true when every face was seen.
template <class P, class Q, class OnFace>
inline bool each_face_plane(const P& p, const Q& q, const Prototype& proto, const LocalRay& ray,
                            OnFace&& on_face) {
  const LocalRay r = ray_in(p, ray);
  const int faces = static_cast<int>(proto.faces.size());
  for (int f = 0; f < faces; ++f) {
    FacePlane plane{};
    if (!divider_operands(p, q, proto.faces[static_cast<std::size_t>(f)], r, plane)) return false;
    if (!on_face(plane.dev, plane.div, f)) return false;
  }
  return true;
}

// An arithmetic that records the values it sees (the elaboration's word sizing) declares
// `static constexpr bool kSeesEveryFace = true`: CR's loop then evaluates every face.
template <class A, class = void>
struct SeesEveryFace : std::false_type {};
template <class A>
struct SeesEveryFace<A, std::void_t<decltype(A::kSeesEveryFace)>>
    : std::bool_constant<A::kSeesEveryFace> {};

// dev and div in the plane stage `p`, t = -dev/div in the divider stage `q` (datapath.h): the
// local ray enters p's format and dev, div enter q's. Every decision after the plane sums is on
// q's values, as the divider and its compare unit see them.
//
// Once t_in >= t_out the object is a miss whatever the later faces give (t_in only grows, t_out
// only shrinks, and a NaN or an outside parallel face is a miss too), so the loop stops there:
// the same result, bit for bit, for a fraction of the faces. CR's cycles still count every face
// (timing.h): the hardware evaluates them all.
template <class P, class Q>
inline Crossing cr_test(const P& p, const Q& q, const Prototype& proto, const LocalRay& ray) {
  double t_in = -std::numeric_limits<double>::infinity();
  double t_out = std::numeric_limits<double>::infinity();
  int gin = -1;
  const bool missed = !each_face_plane(p, q, proto, ray, [&](double dev, double div, int f) {
    // The ray runs parallel to the plane: outside it misses; on or inside, no bound.
    if (div == 0.0) return !(dev > 0.0);
    const double t = q.div(q.neg(dev), div);
    if (std::isnan(t)) return false;
    if (div < 0.0) {
      if (t > t_in) {  // strict: on a tie the first face in order stays
        t_in = t;
        gin = f;
      }
    } else if (t < t_out) {
      t_out = t;
    }
    if constexpr (!SeesEveryFace<P>::value && !SeesEveryFace<Q>::value) return t_in < t_out;
    return true;
  });
  return cr_decide(missed, t_in, t_out, gin);
}
// One format for both.
template <class A>
inline Crossing cr_test(const A& a, const Prototype& proto, const LocalRay& ray) {
  return cr_test(a, a, proto, ray);
}
inline Crossing cr_test(const Prototype& proto, const LocalRay& ray) {
  return cr_test(Fp64Arith{}, proto, ray);
}

}  // namespace raycross
