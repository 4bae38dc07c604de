#include "reference/reference.h"

#include "datapath/mtr2_core.h"
#include "datapath/to_core.h"

namespace raycross {

std::vector<PoseSinCos> rom_lookups(const Scene& scene, const SinCosRom& rom) {
  std::vector<PoseSinCos> out;
  out.reserve(scene.objects.size());
  for (const Object& obj : scene.objects) out.push_back(rom_words(rom, obj));
  return out;
}

Crossing crossing_of(const Scene& scene, const PoseSinCos& pose, std::size_t object,
                     const Ray& ray) {
  return crossing_of(Stages<Fp64Arith>{}, scene, pose, object, ray);
}

ReferenceModel::ReferenceModel(const Scene& scene, const SinCosRom& rom)
    : m_scene(scene),
      m_own_lookups(std::in_place, scene, rom),
      m_lookups(*m_own_lookups),
      m_datapath(uniform_datapath(NumberFormat::fp64())) {}

ReferenceModel::ReferenceModel(const Scene& scene, const std::vector<PoseSinCos>& lookups)
    : m_scene(scene),
      m_own_lookups(std::in_place, lookups),
      m_lookups(*m_own_lookups),
      m_datapath(uniform_datapath(NumberFormat::fp64())) {}

ReferenceModel::ReferenceModel(const Scene& scene, const RomLookups& lookups,
                               const Datapath& datapath)
    : m_scene(scene), m_lookups(lookups), m_datapath(datapath) {}

NearestHit ReferenceModel::trace(const Ray& ray) const {
  return with_datapath(m_datapath, [&](const auto& a) {
    NearestHit best;
    for (std::size_t i = 0; i < m_scene.objects.size(); ++i) {
      // D is recomputed per ray, as MTR2 does: caching it would cost 72 bytes per object.
      offer(best, static_cast<std::int64_t>(i), crossing_of(a, m_scene, m_lookups[i], i, ray));
    }
    return best;
  });
}

std::vector<NearestHit> ReferenceModel::trace_all() const {
  std::vector<NearestHit> out;
  out.reserve(m_scene.rays.size());
  for (const Ray& ray : m_scene.rays) out.push_back(trace(ray));
  return out;
}

}  // namespace raycross
