// The golden reference model: SPEC §1 computed directly, without a simulation kernel, from the
// same block kernels the SystemC modules call (ROM, MTR2, TO, CR, comparator). The model and
// the reference differ only where the modelled datapath differs, so in fp64 any mismatch is a
// modelling bug (a lost, duplicated or misrouted transaction), which the scoreboard reports.
#pragma once

#include <vector>

#include "comparator_core.h"
#include "divider_core.h"
#include "rom_core.h"
#include "scene.h"

namespace raycross {

// What the ROM returns for each object's three angles: a pure function of the object and the
// ROM, looked up once per object rather than once per ray and object.
std::vector<PoseSinCos> rom_lookups(const Scene& scene, const SinCosRom& rom);

// The configured datapath: its number format with its divider (fp64 and the exact divider:
// plain double arithmetic).
inline DividerArith datapath(const Config& config) {
  return DividerArith(config.format, config.divider);
}

// Calls f with the datapath as its arithmetic type: fp64 with the exact divider is plain
// double (Fp64Arith, no per-operation format test), anything else the DividerArith itself.
template <class F>
auto with_datapath(const DividerArith& a, F&& f) {
  if (a.identity() && a.divider().kind == DividerKind::exact && !a.divider().cross_multiply)
    return f(Fp64Arith{});
  return f(a);
}

// Result of one object for one ray, through MTR2, TO and CR in the datapath `a`.
template <class A>
CrResult object_result(const A& a, const Scene& scene, const PoseSinCos& pose, std::size_t object,
                       const Ray& ray) {
  const Object& obj = scene.objects[object];
  const RotationMatrix d = mtr2_matrix(a, pose);
  const LocalRay local = to_transform(a, d, ray.origin, ray.direction, obj.position);
  return cr_in_datapath(a, scene.prototypes[obj.prototype], local);
}
CrResult object_result(const Scene& scene, const PoseSinCos& pose, std::size_t object,
                       const Ray& ray);

class ReferenceModel {
 public:
  ReferenceModel(const Scene& scene, const SinCosRom& rom);
  // With the ROM lookups already made (the model's own, shared to save memory at scale).
  ReferenceModel(const Scene& scene, const std::vector<PoseSinCos>& lookups);
  // In a configured datapath (the golden model of a reduced-precision run).
  ReferenceModel(const Scene& scene, const std::vector<PoseSinCos>& lookups,
                 const DividerArith& arith);
  NearestHit trace(const Ray& ray) const;
  std::vector<NearestHit> trace_all() const;

 private:
  const Scene& m_scene;
  std::vector<PoseSinCos> m_own_lookups;  // empty when shared
  const std::vector<PoseSinCos>& m_lookups;
  DividerArith m_arith;
};

}  // namespace raycross
