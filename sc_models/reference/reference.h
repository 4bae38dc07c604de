// The golden reference model: docs/format.md §1 computed directly, without a simulation kernel,
// from the same block cores the SystemC modules call (ROM, MTR2, TO, CR, comparator). The model
// and the reference differ only where the modelled datapath differs, so in fp64 any mismatch is a
// modelling bug (a lost, duplicated or misrouted transaction), which the scoreboard reports.
#pragma once

#include <optional>
#include <vector>

#include "datapath/comparator_core.h"
#include "datapath/datapath.h"
#include "datapath/rom_core.h"
#include "datapath/rom_lookups.h"
#include "input/scene.h"

namespace raycross {

// What the ROM returns for each object's three angles, every object's at once (RomLookups
// holds them only where several rays read them).
std::vector<PoseSinCos> rom_lookups(const Scene& scene, const SinCosRom& rom);

// Result of one object for one ray in the fp64 datapath.
Crossing crossing_of(const Scene& scene, const PoseSinCos& pose, std::size_t object,
                     const Ray& ray);

class ReferenceModel {
 public:
  ReferenceModel(const Scene& scene, const SinCosRom& rom);
  // With given words per object (any poses).
  ReferenceModel(const Scene& scene, const std::vector<PoseSinCos>& lookups);
  // In a configured datapath (the golden model of a reduced-precision run), with the model's own
  // lookups (shared: held or read where needed, rom_lookups.h).
  ReferenceModel(const Scene& scene, const RomLookups& lookups, const Datapath& datapath);
  NearestHit trace(const Ray& ray) const;
  std::vector<NearestHit> trace_all() const;

 private:
  const Scene& m_scene;
  std::optional<RomLookups> m_own_lookups;  // none when shared
  const RomLookups& m_lookups;
  Datapath m_datapath;
};

}  // namespace raycross
