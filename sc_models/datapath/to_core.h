// Arithmetic core of block TO (CC + CCV1): the ray in object coordinates, o = D (O - P) and v = D
// V. Every dot product is a P0BL: three products, then ((p0 + p1) + p2).
//
// Generic over the datapath arithmetic (number_format.h): the scene's O, P and V and MTR2's D are
// rounded into the format on entry (D is already in it when MTR2 computes in the same format).
// The overloads without an arithmetic are the fp64 datapath, bit for bit plain double.
#pragma once

#include <glm/vec3.hpp>

#include "datapath/mtr2_core.h"
#include "datapath/number_format.h"

namespace raycross {

// A stored vector entering the datapath.
template <class A>
inline glm::dvec3 in3(const A& a, const glm::dvec3& x) {
  return {a.in(x.x), a.in(x.y), a.in(x.z)};
}

template <class A>
inline double p0bl(const A& a, const glm::dvec3& x, const glm::dvec3& y) {
  return a.add(a.add(a.mul(x.x, y.x), a.mul(x.y, y.y)), a.mul(x.z, y.z));
}

inline double p0bl(const glm::dvec3& a, const glm::dvec3& b) { return p0bl(Fp64Arith{}, a, b); }

struct LocalRay {
  glm::dvec3 origin;     // o
  glm::dvec3 direction;  // v
};

// CC: D (O - P).
template <class A>
inline glm::dvec3 cc_transform(const A& a, const RotationMatrix& d, const glm::dvec3& origin,
                               const glm::dvec3& position) {
  const glm::dvec3 o = in3(a, origin), p = in3(a, position);
  const glm::dvec3 w{a.sub(o.x, p.x), a.sub(o.y, p.y), a.sub(o.z, p.z)};
  return {p0bl(a, d.row[0], w), p0bl(a, d.row[1], w), p0bl(a, d.row[2], w)};
}

// CCV1: D V.
template <class A>
inline glm::dvec3 ccv1_transform(const A& a, const RotationMatrix& d, const glm::dvec3& direction) {
  const glm::dvec3 v = in3(a, direction);
  return {p0bl(a, d.row[0], v), p0bl(a, d.row[1], v), p0bl(a, d.row[2], v)};
}

// D as TO holds it: MTR2's words rounded into TO's format.
template <class A>
inline RotationMatrix matrix_in(const A& a, const RotationMatrix& d) {
  return {{in3(a, d.row[0]), in3(a, d.row[1]), in3(a, d.row[2])}};
}

template <class A>
inline LocalRay to_transform(const A& a, const RotationMatrix& d, const glm::dvec3& origin,
                             const glm::dvec3& direction, const glm::dvec3& position) {
  const RotationMatrix held = matrix_in(a, d);
  return {cc_transform(a, held, origin, position), ccv1_transform(a, held, direction)};
}

inline glm::dvec3 cc_transform(const RotationMatrix& d, const glm::dvec3& origin,
                               const glm::dvec3& position) {
  return cc_transform(Fp64Arith{}, d, origin, position);
}

inline glm::dvec3 ccv1_transform(const RotationMatrix& d, const glm::dvec3& direction) {
  return ccv1_transform(Fp64Arith{}, d, direction);
}

inline LocalRay to_transform(const RotationMatrix& d, const glm::dvec3& origin,
                             const glm::dvec3& direction, const glm::dvec3& position) {
  return to_transform(Fp64Arith{}, d, origin, direction, position);
}

}  // namespace raycross
