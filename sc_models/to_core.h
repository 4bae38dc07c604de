// Kernel of block TO (CC + CCV1): the ray in object coordinates, o = D (O - P) and v = D V.
// Every dot product is a P0BL: three products, then ((p0 + p1) + p2).
#pragma once

#include <glm/vec3.hpp>

#include "mtr2_core.h"

namespace raycross {

inline double p0bl(const glm::dvec3& a, const glm::dvec3& b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}

struct LocalRay {
  glm::dvec3 origin;     // o
  glm::dvec3 direction;  // v
};

// CC: D (O - P).
inline glm::dvec3 cc_transform(const RotationMatrix& d, const glm::dvec3& origin,
                               const glm::dvec3& position) {
  const glm::dvec3 w = origin - position;
  return {p0bl(d.row[0], w), p0bl(d.row[1], w), p0bl(d.row[2], w)};
}

// CCV1: D V.
inline glm::dvec3 ccv1_transform(const RotationMatrix& d, const glm::dvec3& direction) {
  return {p0bl(d.row[0], direction), p0bl(d.row[1], direction), p0bl(d.row[2], direction)};
}

inline LocalRay to_transform(const RotationMatrix& d, const glm::dvec3& origin,
                             const glm::dvec3& direction, const glm::dvec3& position) {
  return {cc_transform(d, origin, position), ccv1_transform(d, direction)};
}

}  // namespace raycross
