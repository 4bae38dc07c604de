// Scene-driven elaboration: before the model is built, the scene and the config are analysed
// and only the hardware the scene exercises is kept. Each rule is a separate decision with its
// reason, reported in stats.json (`elided`). Every rule is exact: it removes a block only when
// its output is provably the same bits for every ray of the scene, so a pruned run's results
// equal the full architecture's (`--no-prune`) bit for bit.
//
// Rules (docs/elaboration.md):
//   rom+mtr2   every object reads the same sin/cos from the ROM (e.g. all angles zero): the
//              matrix D is a constant of the scene, held in a register; no ROM, no MTR2.
//   to.rotate  that constant D is the identity (diagonal exactly 1, the rest +-0), no ray
//              has a -0.0 component and no coordinate can overflow: D (O - P) = O - P and
//              D V = V bit for bit; TO only translates (three adders, latency A1).
//   to         and every position is zero: O - P = O as well; no TO at all.
//   lanes      fewer objects than kpr: only K_ob lanes (one group per ray).
//   merge      one group per ray: the tree comparator's merge with earlier groups is not built.
//   faces      face storage and face counters sized to the largest prototype in the scene.
//   counters   group, object and prototype counters sized to the scene's counts.
//   rom.entries  a table ROM that keeps only the nodes the scene reads, where that is fewer.
//   rom.interpolation  every angle falls on a table node: no interpolators (one read per angle).
//   arith.int_bits  fixed point with `int_bits: auto`: per stage, the integer bits every value
//              of this scene takes there (found by running the scene at the widest word), not
//              53 - frac_bits.
// The TO rules also need TO's format to hold D = I exactly, and `to` needs a ray component
// rounded into TO's format and then CR's to round as it does into CR's directly.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "datapath/mtr2_core.h"
#include "datapath/rom_lookups.h"
#include "input/config.h"
#include "input/scene.h"

namespace raycross {

enum class ToForm {
  rotate,     // D (O - P) and D V: the full TO
  translate,  // O - P only
  none,       // not built: the lane's CR reads the ray as it is
};

struct Elision {
  std::string block;   // as in the hierarchy, e.g. "top.rom", "top.cross.lane_*.mtr2"
  std::string rule;    // the rule's name (see above)
  std::string reason;  // why the scene does not need it
};

struct ElaborationPlan {
  bool pruned = false;             // false: the full architecture (--no-prune)
  std::uint32_t lanes = 1;         // lanes built
  bool rom = true;                 // the sin/cos ROM
  bool rom_interpolation = false;  // its linear interpolators (rom.interpolation: linear)
  bool mtr2 = true;                // per-lane MTR2
  std::optional<RotationMatrix> constant_matrix;  // D when MTR2 is not built
  ToForm to = ToForm::rotate;
  bool comparator_merge = true;  // tree comparator: merge with earlier groups' minimum
  // The fetch unit and its record buffer (memory.kind dram): not built when the scene leaves
  // every record empty (no angles without MTR2, no position without TO, one prototype, instanced
  // geometry), since there is nothing to fetch.
  bool fetch = true;
  // Sizes the hardware is built for.
  std::uint32_t face_slots = 0;   // face planes stored per lane
  std::uint64_t rom_entries = 0;  // ROM entries (sin, cos pairs) kept; 0 when no ROM
  std::uint64_t max_objects = 0;  // object index range
  std::uint64_t max_groups = 0;   // group counter range
  std::uint64_t prototypes = 0;   // prototype index range
  // Per stage (config.h Stage), fixed point: the word's integer bits as built.
  std::array<int, kStageCount> int_bits{};
  std::vector<Elision> elided;
};

// `lookups` are the ROM's values for each object (RomLookups). With config.prune false,
// the plan is the full architecture sized by `capacity`.
// `objects_per_prototype` (geometry.h): counted here when not given.
ElaborationPlan plan_elaboration(const Config& config, const Scene& scene,
                                 const RomLookups& lookups,
                                 const std::vector<std::uint64_t>* objects_per_prototype = nullptr);

// The scene must fit the full architecture (config.capacity); InputError otherwise.
void check_capacity(const Config& config, const Scene& scene);

// The full architecture of the config (what --no-prune builds), whatever the scene.
ElaborationPlan full_architecture(const Config& config);

}  // namespace raycross
