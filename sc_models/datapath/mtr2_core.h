// Arithmetic core of block MTR2: the global-to-object rotation matrix D of docs/format.md §1 from
// the six ROM outputs. Products of three factors are evaluated left to right ((a*b)*c), as the
// block's two multiplier levels do; FMA contraction is disabled for the whole build.
//
// The core is generic over the datapath arithmetic (number_format.h): `a` rounds the ROM
// words into the format and every product and sum after it is computed. The one-argument
// overload is the fp64 datapath and gives plain double results bit for bit.
#pragma once

#include <glm/mat3x3.hpp>

#include "datapath/number_format.h"
#include "datapath/rom_core.h"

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

template <class A>
inline RotationMatrix mtr2_matrix(const A& a, const PoseSinCos& pose) {
  const double sp = a.in(pose.psi.sin), cp = a.in(pose.psi.cos);
  const double st = a.in(pose.theta.sin), ct = a.in(pose.theta.cos);
  const double sg = a.in(pose.gamma.sin), cg = a.in(pose.gamma.cos);
  RotationMatrix d;
  d.row[0] = {a.mul(ct, cp), a.mul(ct, sp), a.neg(st)};
  d.row[1] = {a.sub(a.mul(a.mul(sg, st), cp), a.mul(cg, sp)),
              a.add(a.mul(a.mul(sg, st), sp), a.mul(cg, cp)), a.mul(sg, ct)};
  d.row[2] = {a.add(a.mul(a.mul(cg, st), cp), a.mul(sg, sp)),
              a.sub(a.mul(a.mul(cg, st), sp), a.mul(sg, cp)), a.mul(cg, ct)};
  return d;
}

inline RotationMatrix mtr2_matrix(const PoseSinCos& pose) { return mtr2_matrix(Fp64Arith{}, pose); }

}  // namespace raycross
