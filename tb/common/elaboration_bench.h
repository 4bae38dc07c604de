// Scenes and runs for the elaboration tests: rows of cubes with chosen poses, the plan of a
// configuration on a scene, and the pruned architecture run side by side with the full one.
#pragma once

#include <cstring>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "architecture/elaboration.h"
#include "common/bench.h"
#include "engine/fast_engine.h"
#include "model/top.h"

namespace raycross::tb {

inline Config pruned(Config c) {
  c.prune = true;
  return c;
}

inline ElaborationPlan plan_of(const Config& c, const Scene& s) {
  const SinCosRom rom(c.rom);
  return plan_elaboration(c, s, RomLookups(s, rom));
}

inline bool has_rule(const ElaborationPlan& p, const std::string& rule) {
  for (const Elision& e : p.elided)
    if (e.rule == rule) return true;
  return false;
}

// A row of cubes along +z (cube_row_scene) with the angles of object i set by `angle(i)`.
inline Scene posed_row(std::size_t count, const std::function<glm::dvec3(std::size_t)>& angle) {
  Scene s = cube_row_scene(count);
  for (std::size_t i = 0; i < count; ++i) s.objects[i].angles_deg = angle(i);
  return s;
}

inline Scene distinct_poses(std::size_t count) {
  return posed_row(
      count, [](std::size_t i) { return glm::dvec3(7.0 * static_cast<double>(i + 1), 3.0, 5.0); });
}

// Objects at the origin with zero angles, seen by rays from -z.
inline Scene identity_scene(std::size_t count) {
  Scene s = cube_row_scene(count);
  for (Object& o : s.objects) o.position = {0, 0, 0};
  for (Ray& r : s.rays) r.origin.z = -20.0;
  return s;
}

inline bool same_bits(const NearestHit& a, const NearestHit& b) {
  return a.hit == b.hit && a.object == b.object && a.face == b.face && a.hits == b.hits &&
         a.inside == b.inside && std::memcmp(&a.t, &b.t, sizeof a.t) == 0;
}

// Both architectures elaborated side by side in one simulation. Shared-port ROMs arbitrate
// once nothing else is pending in a cycle, so two of them in one kernel would wait on each
// other: the ROMs here are private (rom.ports = 0), which the closed forms assume anyway.
struct SideBySide {
  SideBySide(const Config& c, const Scene& s)
      : pruned_config(private_rom(pruned(c))),
        full_config(private_rom(no_prune(c))),
        scene(s),
        built("built", pruned_config, scene),
        full("full", full_config, scene) {
    sc_core::sc_start();
  }
  static Config no_prune(Config c) {
    c.prune = false;
    return c;
  }
  static Config private_rom(Config c) {
    c.rom.ports = 0;
    return c;
  }
  Config pruned_config, full_config;
  Scene scene;
  Top built, full;
};

inline void expect_identical_results(const RayOutcomes& a, const RayOutcomes& b) {
  ASSERT_EQ(a.results.size(), b.results.size());
  for (std::size_t r = 0; r < a.results.size(); ++r)
    EXPECT_TRUE(same_bits(a.results[r], b.results[r])) << "ray " << r;
}

// Cycles of the fast engine on one architecture (several per process are fine).
inline Cycles fast_cycles(const Config& c, const Scene& s) {
  const SinCosRom rom(c.rom);
  const ModelContext ctx(c, s, rom, tb::period());
  return run_fast_engine(ctx).outcomes.last_cycle;
}

}  // namespace raycross::tb
