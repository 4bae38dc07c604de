// The datapath as its four stages (datapath_stage.h), each an arithmetic in its own
// number format: MTR2 computes D in `matrix`, TO the local ray in `transform`, CR dev and div in
// `plane` and t = -dev/div in `divider`. A value entering a stage is rounded into the stage's
// format (Arith::in); between stages of one format that is the identity, so a uniform datapath
// gives the results of one format throughout, bit for bit.
#pragma once

#include <type_traits>

#include "datapath/cr_core.h"
#include "datapath/datapath_stage.h"
#include "datapath/divider_core.h"
#include "datapath/mtr2_core.h"
#include "datapath/number_format.h"
#include "datapath/to_core.h"

namespace raycross {

template <class A>
struct Stages {
  A matrix, transform, plane, divider;
};

template <class A>
A& stage_of(Stages<A>& s, Stage stage) {
  switch (stage) {
    case Stage::matrix: return s.matrix;
    case Stage::transform: return s.transform;
    case Stage::plane: return s.plane;
    case Stage::divider: break;
  }
  return s.divider;
}
template <class A>
const A& stage_of(const Stages<A>& s, Stage stage) {
  return stage_of(const_cast<Stages<A>&>(s), stage);
}

using Datapath = Stages<DividerArith>;

// The datapath of one format throughout.
inline Datapath uniform_datapath(const NumberFormat& format, const DividerConfig& divider = {}) {
  const DividerArith a(format, divider);
  return {a, a, a, a};
}

// Plain double, every call inlined away.
inline bool plain_double(const Datapath& d) {
  const DividerConfig& q = d.divider.divider();
  return d.matrix.identity() && d.transform.identity() && d.plane.identity() &&
         d.divider.identity() && q.kind == DividerKind::exact && !q.cross_multiply;
}

// Calls f with the datapath's stages: fp64 throughout with the exact divider as Fp64Arith (no
// per-operation format test), anything else as the Datapath itself.
template <class F>
auto with_datapath(const Datapath& d, F&& f) {
  if (plain_double(d)) return f(Stages<Fp64Arith>{});
  return f(d);
}

// CR as the datapath asks: with divider.cross_multiply the division-free variant, otherwise
// the per-face division of cr_test; dev and div in `plane`, the quotient in `divider`.
template <class P, class Q>
inline Crossing cr_in_datapath(const P& plane, const Q& divider, const Prototype& proto,
                               const LocalRay& ray) {
  if constexpr (std::is_base_of_v<DividerArith, Q>) {
    if (divider.divider().cross_multiply) return cr_test_cross_multiply(plane, divider, proto, ray);
  }
  return cr_test(plane, divider, proto, ray);
}

// The result of one object for one ray, through MTR2, TO and CR in the stages `s`.
template <class S>
Crossing crossing_of(const S& s, const Scene& scene, const PoseSinCos& pose, std::size_t object,
                     const Ray& ray) {
  const Object& obj = scene.objects[object];
  const RotationMatrix d = mtr2_matrix(s.matrix, pose);
  const LocalRay local = to_transform(s.transform, d, ray.origin, ray.direction, obj.position);
  return cr_in_datapath(s.plane, s.divider, scene.prototypes[obj.prototype], local);
}

}  // namespace raycross
