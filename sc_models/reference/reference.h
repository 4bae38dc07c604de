// The golden reference model: docs/format.md §1 computed directly, without a simulation kernel,
// from the same block cores the SystemC modules call (ROM, MTR2, TO, CR, comparator). The model
// and the reference differ only where the modelled datapath differs, so in fp64 any mismatch is a
// modelling bug (a lost, duplicated or misrouted transaction), which the scoreboard reports.
#pragma once

#include <vector>

#include "datapath/comparator_core.h"
#include "datapath/datapath.h"
#include "datapath/rom_core.h"
#include "input/scene.h"

namespace raycross {

// What the ROM returns for each object's three angles: a pure function of the object and the
// ROM, looked up once per object rather than once per ray and object.
std::vector<PoseSinCos> rom_lookups(const Scene& scene, const SinCosRom& rom);

// Result of one object for one ray in the fp64 datapath.
Crossing crossing_of(const Scene& scene, const PoseSinCos& pose, std::size_t object,
                     const Ray& ray);

class ReferenceModel {
 public:
  ReferenceModel(const Scene& scene, const SinCosRom& rom);
  // With the ROM lookups already made (the model's own, shared to save memory at scale).
  ReferenceModel(const Scene& scene, const std::vector<PoseSinCos>& lookups);
  // In a configured datapath (the golden model of a reduced-precision run).
  ReferenceModel(const Scene& scene, const std::vector<PoseSinCos>& lookups,
                 const Datapath& datapath);
  NearestHit trace(const Ray& ray) const;
  std::vector<NearestHit> trace_all() const;

 private:
  const Scene& m_scene;
  std::vector<PoseSinCos> m_own_lookups;  // empty when shared
  const std::vector<PoseSinCos>& m_lookups;
  Datapath m_datapath;
};

}  // namespace raycross
