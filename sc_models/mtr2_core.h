// Kernel of block MTR2: the global-to-object rotation matrix D of SPEC §1 from the six ROM
// outputs. Products of three factors are evaluated left to right ((a*b)*c), as the block's two
// multiplier levels do; FMA contraction is disabled for the whole build.
#pragma once

#include <glm/mat3x3.hpp>

#include "rom_core.h"

namespace raycross {

struct PoseSinCos {
  SinCos psi;    // yaw about z
  SinCos theta;  // pitch about y
  SinCos gamma;  // roll about x
};

// Row-major rows: D[r] is row r (glm stores columns, so rows are kept in an array here).
struct RotationMatrix {
  glm::dvec3 row[3];
};

inline RotationMatrix mtr2_matrix(const PoseSinCos& a) {
  const double sp = a.psi.sin, cp = a.psi.cos;
  const double st = a.theta.sin, ct = a.theta.cos;
  const double sg = a.gamma.sin, cg = a.gamma.cos;
  RotationMatrix d;
  d.row[0] = {ct * cp, ct * sp, -st};
  d.row[1] = {sg * st * cp - cg * sp, sg * st * sp + cg * cp, sg * ct};
  d.row[2] = {cg * st * cp + sg * sp, cg * st * sp - sg * cp, cg * ct};
  return d;
}

}  // namespace raycross
