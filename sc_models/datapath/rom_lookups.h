// What the ROM returns for each object's three angles, as MTR2 reads them.
//
// Held in memory when several rays read them; with one ray each is read once per pass, so it is
// read from the ROM where it is needed instead: 48 bytes an object less (240 MB at 5 million
// objects). Either way every read gives the same bits (SinCosRom::read is a pure function).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "datapath/geometry.h"
#include "datapath/mtr2_core.h"
#include "datapath/rom_core.h"

namespace raycross {

// What the ROM returns for one object's yaw, pitch and roll.
inline PoseSinCos rom_words(const SinCosRom& rom, const Object& o) {
  return {rom.read(o.angles_deg.x), rom.read(o.angles_deg.y), rom.read(o.angles_deg.z)};
}

class RomLookups {
 public:
  RomLookups(const Scene& scene, const SinCosRom& rom)
      : m_scene(&scene), m_rom(rom), m_size(scene.objects.size()) {
    if (scene.rays.size() > 1) m_held = all();
  }
  // Given words per object (any poses, e.g. identity ones in a test).
  explicit RomLookups(std::vector<PoseSinCos> held)
      : m_rom(RomConfig{}), m_held(std::move(held)), m_size(m_held.size()) {}

  PoseSinCos operator[](std::size_t object) const {
    if (!m_held.empty() || m_scene == nullptr) return m_held[object];
    return rom_words(m_rom, m_scene->objects[object]);
  }
  std::size_t size() const { return m_size; }
  bool empty() const { return m_size == 0; }
  bool held() const { return !m_held.empty(); }

  // Every object's words at once.
  std::vector<PoseSinCos> all() const {
    if (held()) return m_held;
    std::vector<PoseSinCos> out;
    out.reserve(m_size);
    for (std::size_t i = 0; i < m_size; ++i) out.push_back((*this)[i]);
    return out;
  }

 private:
  const Scene* m_scene = nullptr;  // null when given words
  SinCosRom m_rom;
  std::vector<PoseSinCos> m_held;
  std::size_t m_size;
};

}  // namespace raycross
