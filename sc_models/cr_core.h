// Kernel of block CR: ray (in object coordinates) against one convex polyhedron, face by face
// in the prototype's order (SPEC §1; Haines' test with the paper's P0BL dot products).
#pragma once

#include <cmath>
#include <limits>

#include "scene.h"
#include "to_core.h"

namespace raycross {

struct CrResult {
  bool cross = false;   // t_in < t_out and t_in >= 0, no NaN seen
  bool inside = false;  // origin inside: t_in < 0 < t_out (not a hit)
  int gin = -1;         // entry face, -1 when not crossed
  double t0 = 0.0;      // t_in when crossed
};

inline CrResult cr_test(const Prototype& proto, const LocalRay& ray) {
  double t_in = -std::numeric_limits<double>::infinity();
  double t_out = std::numeric_limits<double>::infinity();
  int gin = -1;
  bool missed = false;
  const int faces = static_cast<int>(proto.faces.size());
  for (int f = 0; f < faces && !missed; ++f) {
    const Face& face = proto.faces[static_cast<std::size_t>(f)];
    const double dev = p0bl(face.normal, ray.origin) + face.d;
    const double div = p0bl(face.normal, ray.direction);
    if (std::isnan(dev) || std::isnan(div)) {
      missed = true;
    } else if (div == 0.0) {
      // The ray runs parallel to the plane: outside it misses; on or inside, no bound.
      if (dev > 0.0) missed = true;
    } else {
      const double t = -dev / div;
      if (std::isnan(t)) {
        missed = true;
      } else if (div < 0.0) {
        if (t > t_in) {  // strict: on a tie the first face in order stays
          t_in = t;
          gin = f;
        }
      } else if (t < t_out) {
        t_out = t;
      }
    }
  }
  CrResult r;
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

}  // namespace raycross
