#include "architecture/elaboration.h"

#include "architecture/block_names.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_set>

#include "datapath/comparator_core.h"
#include "datapath/rom_core.h"
#include "input/configured_datapath.h"
#include "reference/reference.h"
#include "util/input_error.h"

namespace raycross {

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_bits(const SinCos& a, const SinCos& b) {
  return same_bits(a.sin, b.sin) && same_bits(a.cos, b.cos);
}

bool same_bits(const PoseSinCos& a, const PoseSinCos& b) {
  return same_bits(a.psi, b.psi) && same_bits(a.theta, b.theta) && same_bits(a.gamma, b.gamma);
}

bool negative_zero(double x) { return x == 0.0 && std::signbit(x); }

// D is the identity such that D w == w bit for bit for every w without -0.0 components: a
// P0BL (w_r * 1 + w_s * z1) + w_t * z2 with z1, z2 = +-0 returns w_r unless w_r is -0.0.
bool identity_matrix(const RotationMatrix& d) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const double v = d.row[r][c];
      if (r == c ? v != 1.0 : v != 0.0) return false;
    }
  return true;
}

// O, P and O - P cannot overflow in TO's format for any ray and object (an infinite
// component w would turn w * 0 into NaN in the full TO but not in a translating one).
bool differences_finite(const Scene& scene, const NumberFormat& format) {
  double origin = 0.0, position = 0.0;
  for (const Ray& ray : scene.rays)
    for (int c = 0; c < 3; ++c) origin = std::max(origin, std::fabs(ray.origin[c]));
  for (const Object& o : scene.objects)
    for (int c = 0; c < 3; ++c) position = std::max(position, std::fabs(o.position[c]));
  return origin + position < max_finite(format) / 2;
}

// Rounding a ray component into TO's format and then into CR's gives what rounding it into CR's
// directly does: removing TO keeps the bits.
bool ray_rounding_unchanged(const Scene& scene, const NumberFormat& to, const NumberFormat& cr) {
  if (to == cr || to.kind == FormatKind::fp64) return true;
  for (const Ray& ray : scene.rays)
    for (int c = 0; c < 3; ++c)
      for (double x : {ray.origin[c], ray.direction[c]})
        if (!same_bits(round_to(cr, round_to(to, x)), round_to(cr, x))) return false;
  return true;
}

bool any_negative_zero_in_rays(const Scene& scene) {
  for (const Ray& ray : scene.rays)
    for (int c = 0; c < 3; ++c)
      if (negative_zero(ray.origin[c]) || negative_zero(ray.direction[c])) return true;
  return false;
}

// Which prototypes the scene's objects use.
std::vector<bool> prototypes_used(const std::vector<std::uint64_t>& objects_per_prototype) {
  std::vector<bool> used(objects_per_prototype.size(), false);
  for (std::size_t p = 0; p < used.size(); ++p) used[p] = objects_per_prototype[p] > 0;
  return used;
}

std::uint32_t largest_prototype(const Scene& scene, const std::vector<bool>& used) {
  std::uint32_t faces = 0;
  for (std::size_t p = 0; p < scene.prototypes.size(); ++p)
    if (used[p])
      faces = std::max(faces, static_cast<std::uint32_t>(scene.prototypes[p].faces.size()));
  return faces;
}

std::uint64_t used_prototypes(const std::vector<bool>& used) {
  return static_cast<std::uint64_t>(std::count(used.begin(), used.end(), true));
}

// Table nodes the scene's angles read.
std::uint64_t rom_nodes_read(const Config& config, const Scene& scene) {
  const SinCosRom rom(config.rom);
  std::vector<bool> read(rom.entries(), false);
  std::uint64_t nodes = 0;
  // Random poses read every node within a few entries' worth of objects: the count stops there.
  for (std::size_t i = 0; i < scene.objects.size() && nodes < read.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t node = rom.index_of(scene.objects[i].angles_deg[a]);
      nodes += read[node] ? 0 : 1;
      read[node] = true;
    }
  return nodes;
}

// The datapath with every result's magnitude recorded: the cores are templates over the
// arithmetic, so these members are the ones they call.
class RangeArith : public DividerArith {
 public:
  using DividerArith::DividerArith;
  // Every face's values size the words: CR's loop must not stop at a decided miss (cr_core.h).
  static constexpr bool kSeesEveryFace = true;
  double in(double x) const { return seen(DividerArith::in(x)); }
  double add(double a, double b) const { return seen(DividerArith::add(a, b)); }
  double sub(double a, double b) const { return seen(DividerArith::sub(a, b)); }
  double mul(double a, double b) const { return seen(DividerArith::mul(a, b)); }
  double div(double a, double b) const { return seen(DividerArith::div(a, b)); }
  double neg(double a) const { return seen(DividerArith::neg(a)); }
  double largest() const { return m_largest; }

 private:
  double seen(double v) const {
    m_largest = std::max(m_largest, std::fabs(v));
    return v;
  }
  mutable double m_largest = 0.0;
};

// Per stage, the integer bits (with the sign) that hold every value the scene's rays produce
// there at the widest word: nothing saturates or wraps, so nothing does with these bits either,
// and the rounding (which depends on frac_bits only) is the same: identical results.
std::array<int, kStageCount> integer_bits_needed(const Config& config, const Scene& scene,
                                                 const RomLookups& lookups) {
  const auto stage = [&](Stage s) { return RangeArith(config.format(s), config.divider); };
  const Stages<RangeArith> a{stage(Stage::matrix), stage(Stage::transform), stage(Stage::plane),
                             stage(Stage::divider)};
  for (const Ray& ray : scene.rays)
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
      crossing_of(a, scene, lookups[i], i, ray);
  for (std::size_t i = 0; i < lookups.size(); ++i) {
    const PoseSinCos l = lookups[i];
    for (double v : {l.psi.sin, l.psi.cos, l.theta.sin, l.theta.cos, l.gamma.sin, l.gamma.cos})
      a.matrix.in(v);
  }
  std::array<int, kStageCount> out{};
  for (Stage s : kStages) {
    const RangeArith& r = stage_of(a, s);
    const NumberFormat& f = config.format(s);
    const double step = std::ldexp(1.0, -f.frac_bits);
    int bits = 1;  // the sign
    while (bits < f.int_bits && std::ldexp(1.0, bits - 1) - step < r.largest()) ++bits;
    // Newton-Raphson holds the constant 2 (x (2 - m x)).
    if (s == Stage::divider && config.divider.kind == DividerKind::newton_raphson)
      bits = std::max(bits, 3);
    out[index(s)] = bits;
  }
  return out;
}

std::string count(std::uint64_t n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

}  // namespace

void check_capacity(const Config& config, const Scene& scene) {
  const auto fail = [&](const std::string& what) {
    throw InputError(config.file, config.capacity.line,
                     what + " (scene " + scene.file + "); raise the config's capacity");
  };
  if (scene.objects.size() > config.capacity.objects)
    fail("the scene has " + std::to_string(scene.objects.size()) +
         " objects, more than capacity.objects = " + std::to_string(config.capacity.objects));
  if (scene.prototypes.size() > static_cast<std::size_t>(config.capacity.prototypes))
    fail("the scene has " + std::to_string(scene.prototypes.size()) +
         " prototypes, more than capacity.prototypes = " +
         std::to_string(config.capacity.prototypes));
  for (const Prototype& p : scene.prototypes)
    if (p.faces.size() > static_cast<std::size_t>(config.capacity.faces))
      fail("prototype '" + p.name + "' has " + std::to_string(p.faces.size()) +
           " faces, more than capacity.faces = " + std::to_string(config.capacity.faces));
}

ElaborationPlan full_architecture(const Config& config) {
  ElaborationPlan p;
  p.pruned = false;
  p.lanes = static_cast<std::uint32_t>(config.kpr);
  p.face_slots = static_cast<std::uint32_t>(config.capacity.faces);
  p.rom_entries = static_cast<std::uint64_t>(config.rom.entries);
  p.rom_interpolation = config.rom.values == RomValues::table && config.rom.linear;
  for (Stage s : kStages) p.int_bits[index(s)] = config.format(s).int_bits;
  p.max_objects = config.capacity.objects;
  p.max_groups = group_count(config.capacity.objects, static_cast<std::uint64_t>(config.kpr));
  p.prototypes = static_cast<std::uint64_t>(config.capacity.prototypes);
  return p;
}

ElaborationPlan plan_elaboration(const Config& config, const Scene& scene,
                                 const RomLookups& lookups,
                                 const std::vector<std::uint64_t>* objects_per_prototype) {
  ElaborationPlan p = full_architecture(config);
  if (!config.prune) return p;
  p.pruned = true;
  const std::uint64_t objects = scene.objects.size();
  const std::uint64_t kpr = static_cast<std::uint64_t>(config.kpr);

  // rom+mtr2: one pose for the whole scene.
  bool constant_pose = !lookups.empty();
  const PoseSinCos first = constant_pose ? lookups[0] : PoseSinCos{};
  for (std::size_t i = 1; constant_pose && i < lookups.size(); ++i)
    constant_pose = same_bits(lookups[i], first);
  if (constant_pose) {
    p.rom = false;
    p.mtr2 = false;
    p.constant_matrix = mtr2_matrix(datapath(config).matrix, first);
    const std::string why =
        "every object reads the same sin/cos (one pose for the whole scene): "
        "D is a constant register";
    p.elided.push_back({block_names::kRom, "rom+mtr2", why});
    p.elided.push_back({block_names::kLaneMtr2, "rom+mtr2", why});
    p.rom_entries = 0;
    p.rom_interpolation = false;

    const NumberFormat& to_format = config.format(Stage::transform);
    const Datapath arith = datapath(config);
    if (identity_matrix(matrix_in(arith.transform, *p.constant_matrix)) &&
        !any_negative_zero_in_rays(scene) && differences_finite(scene, to_format)) {
      const bool at_origin =
          std::all_of(scene.objects.begin(), scene.objects.end(), [](const Object& o) {
            return o.position.x == 0.0 && o.position.y == 0.0 && o.position.z == 0.0;
          });
      if (at_origin && ray_rounding_unchanged(scene, to_format, config.format(Stage::plane))) {
        p.to = ToForm::none;
        p.elided.push_back({block_names::kLaneTo, "to",
                            "identity poses (D = I, every position 0): the ray is already in "
                            "object coordinates"});
      } else {
        p.to = ToForm::translate;
        p.elided.push_back({std::string(block_names::kLaneTo) + ".rotate", "to.rotate",
                            "D = I and no ray has a -0.0 component: D (O - P) = O - P and "
                            "D V = V; TO only translates"});
      }
    }
  }

  // lanes: no lane would ever receive an object.
  if (objects < kpr) {
    p.lanes = static_cast<std::uint32_t>(std::max<std::uint64_t>(objects, 1));
    p.elided.push_back(
        {block_names::kLanePrefix + std::to_string(p.lanes) + ".." + std::to_string(kpr - 1),
         "lanes",
         count(objects, "object") + " for kpr " + std::to_string(kpr) + ": only " +
             count(p.lanes, "lane") + " built"});
  }

  // merge: the tree's merge with earlier groups has nothing to merge with.
  const std::uint64_t groups = group_count(objects, kpr);
  if (config.cross.comparator == ComparatorKind::tree && groups <= 1) {
    p.comparator_merge = false;
    p.elided.push_back({std::string(block_names::kComparator) + ".merge", "merge",
                        "one group per ray: no earlier groups' minimum to merge with"});
  }

  // faces, counters: sized to the scene.
  const std::vector<bool> used = prototypes_used(
      objects_per_prototype ? *objects_per_prototype : raycross::objects_per_prototype(scene));
  const std::uint32_t faces = largest_prototype(scene, used);
  if (faces < p.face_slots) {
    p.elided.push_back({std::string(block_names::kLaneCr) + ".faces", "faces",
                        "face storage and counters for " + count(faces, "face") +
                            " (the largest "
                            "prototype used), not capacity.faces = " +
                            std::to_string(p.face_slots)});
    p.face_slots = faces;
  }
  const std::uint64_t prototypes = used_prototypes(used);
  if (objects < p.max_objects || groups < p.max_groups || prototypes < p.prototypes) {
    p.elided.push_back({std::string(block_names::kCross) + ".counters", "counters",
                        "object, group and prototype counters sized to " +
                            count(objects, "object") + ", " + count(groups, "group") + " and " +
                            count(prototypes, "prototype")});
    p.max_objects = objects;
    p.max_groups = groups;
    p.prototypes = prototypes;
  }

  // rom.interpolation: with every angle on a node the interpolators return the node's word.
  if (p.rom && p.rom_interpolation) {
    const SinCosRom rom(config.rom);
    bool on_nodes = true;
    for (const Object& o : scene.objects)
      for (int a = 0; a < 3 && on_nodes; ++a) {
        double f = 0.0;
        rom.lower_node(o.angles_deg[a], f);
        on_nodes = f == 0.0;
      }
    if (on_nodes) {
      p.rom_interpolation = false;
      p.elided.push_back({std::string(block_names::kRom) + ".interpolation", "rom.interpolation",
                          "every angle falls on a table node: one read per angle, no "
                          "interpolator"});
    }
  }

  // arith.int_bits: the range every intermediate value of this scene takes, per stage.
  const auto sized = [&](Stage s) {
    return config.stages[index(s)].int_bits_auto && config.format(s).kind == FormatKind::fixed;
  };
  if (std::any_of(kStages, kStages + kStageCount, sized)) {
    std::array<int, kStageCount> needed = integer_bits_needed(config, scene, lookups);
    // One format throughout is one word: the widest stage's.
    const bool uniform = config.uniform_format();
    if (uniform) needed.fill(*std::max_element(needed.begin(), needed.end()));
    for (Stage s : kStages) {
      const std::size_t i = index(s);
      if (!sized(s) || needed[i] >= p.int_bits[i]) continue;
      const std::string fits = " fits " + std::to_string(needed[i]) + " integer bits (of " +
                               std::to_string(p.int_bits[i]) + ")";
      if (uniform && s == Stage::matrix)
        p.elided.push_back({std::string(block_names::kTop) + ".datapath.int_bits", "arith.int_bits",
                            "every value of this scene" + fits});
      else if (!uniform)
        p.elided.push_back(
            {std::string(block_names::kTop) + ".datapath." + stage_name(s) + ".int_bits",
             "arith.int_bits",
             std::string("every value of this scene in the ") + stage_name(s) + " stage" + fits});
      p.int_bits[i] = needed[i];
    }
  }

  // rom.entries: only the table nodes the scene reads.
  if (p.rom && config.rom.values == RomValues::table) {
    const std::uint64_t nodes = rom_nodes_read(config, scene);
    if (nodes < p.rom_entries) {
      p.elided.push_back({std::string(block_names::kRom) + ".entries", "rom.entries",
                          "the scene reads " + count(nodes, "table node") + " of " +
                              std::to_string(p.rom_entries) + ": the ROM keeps only those"});
      p.rom_entries = nodes;
    }
  }
  // The record's fields follow the blocks above (memory/record_layout.h); reported there.
  p.fetch = !(!p.mtr2 && p.to == ToForm::none && p.prototypes <= 1 &&
              config.memory.geometry == GeometryMode::instanced);
  return p;
}

}  // namespace raycross
