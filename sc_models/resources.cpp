#include "resources.h"

#include <stdexcept>

#include "comparator_core.h"

namespace raycross {

using nlohmann::json;

ResourceCount& ResourceCount::operator+=(const ResourceCount& o) {
  multipliers += o.multipliers;
  adders += o.adders;
  dividers += o.dividers;
  comparators += o.comparators;
  rom_bits += o.rom_bits;
  face_memory_bits += o.face_memory_bits;
  fifo_bits += o.fifo_bits;
  register_bits += o.register_bits;
  return *this;
}

bool ResourceCount::operator==(const ResourceCount& o) const {
  return multipliers == o.multipliers && adders == o.adders && dividers == o.dividers &&
         comparators == o.comparators && rom_bits == o.rom_bits &&
         face_memory_bits == o.face_memory_bits && fifo_bits == o.fifo_bits &&
         register_bits == o.register_bits;
}

ResourceCount ResourceCount::times(std::uint64_t n) const {
  ResourceCount r;
  r.multipliers = multipliers * n;
  r.adders = adders * n;
  r.dividers = dividers * n;
  r.comparators = comparators * n;
  r.rom_bits = rom_bits * n;
  r.face_memory_bits = face_memory_bits * n;
  r.fifo_bits = fifo_bits * n;
  r.register_bits = register_bits * n;
  return r;
}

json ResourceCount::to_json() const {
  return {{"multipliers", multipliers},         {"adders", adders},
          {"dividers", dividers},               {"comparators", comparators},
          {"rom_bits", rom_bits},               {"face_memory_bits", face_memory_bits},
          {"fifo_bits", fifo_bits},             {"register_bits", register_bits}};
}

json ActionCounts::to_json() const {
  return {{"mul", mul}, {"add", add}, {"div", div}, {"cmp", cmp},
          {"rom_bits_read", rom_bits_read}, {"fifo_bits_moved", fifo_bits_moved}};
}

unsigned word_bits(const Config& config) {
  if (config.arith_format == "fp64") return 64;
  if (config.arith_format == "fp32") return 32;
  if (config.arith_format == "fp16" || config.arith_format == "bf16") return 16;
  if (config.arith_format == "fixed")
    return static_cast<unsigned>(config.format.int_bits + config.format.frac_bits);
  throw std::logic_error("word_bits: unknown format " + config.arith_format);
}

unsigned index_bits(std::uint64_t n) {
  unsigned bits = 1;
  while (bits < 64 && (std::uint64_t{1} << bits) < n) ++bits;
  return bits;
}

namespace {

// A ROM word: two integer bits and the configured fraction, or a double.
std::uint64_t rom_word_bits(const Config& config) {
  return config.rom.values == RomValues::table && config.rom.word_frac_bits > 0
             ? static_cast<std::uint64_t>(2 + config.rom.word_frac_bits)
             : 64;
}

// Prototype index bits: none when the scene (or the capacity) has a single prototype.
unsigned prototype_bits(const ElaborationPlan& plan) {
  return plan.prototypes <= 1 ? 0 : index_bits(plan.prototypes);
}

ResourceCount ops(std::uint64_t mul, std::uint64_t add, std::uint64_t div, std::uint64_t cmp) {
  ResourceCount r;
  r.multipliers = mul;
  r.adders = add;
  r.dividers = div;
  r.comparators = cmp;
  return r;
}

// Operators of each block (docs/timing.md gives their structure).
constexpr std::uint64_t kMtr2Mul = 14, kMtr2Add = 4;     // 9 entries from 14 shared products
constexpr std::uint64_t kToMul = 18, kToAdd = 15;        // O - P, then 6 P0BL (3 mul + 2 add)
constexpr std::uint64_t kTranslateAdd = 3;               // O - P
constexpr std::uint64_t kCrFaceMul = 9, kCrFaceAdd = 7;  // 3 P0BL, dev = dev0 + d
constexpr std::uint64_t kCrFaceDiv = 1, kCrFaceCmp = 2;  // t = -dev/div; div's sign, t vs bound
constexpr std::uint64_t kCrDecideCmp = 2;                // t_in < t_out, t_in >= 0
constexpr std::uint64_t kCrossMultiplyMul = 2;           // n1 d2 and n2 d1

}  // namespace

TransactionBits transaction_bits(const Config& config, const ElaborationPlan& plan) {
  const unsigned w = word_bits(config);
  // A job names its object (position, angles and prototype are read by index).
  const unsigned job = index_bits(plan.max_objects) + prototype_bits(plan);
  return {job, job + 9 * w, job + 6 * w, job + 2 + index_bits(plan.face_slots) + w};
}

ResourceCount rom_resources(const Config& config, const ElaborationPlan& plan) {
  ResourceCount r;
  if (!plan.rom) return r;
  const std::uint64_t copies = config.rom.ports == 0 ? plan.lanes : 1;
  r.rom_bits = copies * plan.rom_entries * 2 * rom_word_bits(config);
  // Interpolators a + f (b - a) for the sin and cos of the three angles, per copy.
  if (plan.rom_interpolation) {
    r.multipliers = copies * 6;
    r.adders = copies * 6 * 2;
  }
  return r;
}

ResourceCount mtr2_resources(const Config& config) {
  ResourceCount r = ops(kMtr2Mul, kMtr2Add, 0, 0);
  r.register_bits = 9ull * word_bits(config);
  return r;
}

ResourceCount constant_matrix_resources(const Config& config) {
  ResourceCount r;
  r.register_bits = 9ull * word_bits(config);
  return r;
}

ResourceCount to_resources(const Config& config, ToForm form) {
  const std::uint64_t w = word_bits(config);
  ResourceCount r;
  if (form == ToForm::rotate) {
    r = ops(kToMul, kToAdd, 0, 0);
    r.register_bits = 6 * w;
  } else if (form == ToForm::translate) {
    r = ops(0, kTranslateAdd, 0, 0);
    r.register_bits = 3 * w;
  }
  return r;
}

ResourceCount cr_resources(const Config& config, const ElaborationPlan& plan) {
  const std::uint64_t w = word_bits(config);
  ResourceCount r = ops(kCrFaceMul, kCrFaceAdd, kCrFaceDiv, kCrFaceCmp + kCrDecideCmp);
  // Cross-multiplication: two (double-width) products per comparison; the divider stays, for
  // the one t0 per object.
  if (config.divider.cross_multiply) r.multipliers += kCrossMultiplyMul;
  r.face_memory_bits = static_cast<std::uint64_t>(plan.face_slots) * 4 * w;  // normal + d
  r.register_bits = 2 * w + 2ull * index_bits(plan.face_slots);  // t_in, t_out, gin, face counter
  return r;
}

ResourceCount lane_fifo_resources(const Config& config, const ElaborationPlan& plan) {
  const TransactionBits t = transaction_bits(config, plan);
  std::uint64_t width = t.object_job + t.object_result;
  if (plan.mtr2) width += t.matrix_job;
  if (plan.to != ToForm::none) width += t.local_ray_job;
  ResourceCount r;
  r.fifo_bits = width * static_cast<std::uint64_t>(config.fifo_depth);
  return r;
}

ResourceCount distributor_resources(const ElaborationPlan& plan) {
  ResourceCount r;
  r.register_bits = index_bits(plan.max_groups) + index_bits(plan.lanes);  // group, lane counters
  return r;
}

ResourceCount comparator_resources(const Config& config, const ElaborationPlan& plan) {
  const std::uint64_t w = word_bits(config);
  const std::uint64_t candidate = w + index_bits(plan.max_objects);  // t and object index
  ResourceCount r;
  if (config.cross.comparator == ComparatorKind::tree) {
    const std::uint64_t nodes = plan.lanes - 1;
    r.comparators = nodes + (plan.comparator_merge ? 1 : 0);
    r.register_bits = nodes * candidate + (plan.comparator_merge ? candidate : 0);
  } else {
    r.comparators = 1;
    r.register_bits = candidate;
  }
  r.register_bits += index_bits(plan.max_objects + 1);  // hit counter
  return r;
}

ResourceCount architecture_resources(const Config& config, const ElaborationPlan& plan) {
  ResourceCount lane;
  if (plan.mtr2) lane += mtr2_resources(config);
  lane += to_resources(config, plan.to);
  lane += cr_resources(config, plan);
  lane += lane_fifo_resources(config, plan);
  ResourceCount r = lane.times(plan.lanes);
  r += rom_resources(config, plan);
  if (!plan.mtr2 && plan.to == ToForm::rotate) r += constant_matrix_resources(config);
  r += distributor_resources(plan);
  r += comparator_resources(config, plan);
  return r;
}

ActionCounts run_actions(const Config& config, const ElaborationPlan& plan, const Scene& scene) {
  const std::uint64_t rays = scene.rays.size();
  const std::uint64_t objects = scene.objects.size();
  const std::uint64_t pairs = rays * objects;
  std::uint64_t faces = 0;
  for (const Object& o : scene.objects) faces += scene.prototypes[o.prototype].faces.size();
  faces *= rays;

  ActionCounts a;
  if (plan.rom) {
    const std::uint64_t reads = plan.rom_interpolation ? 6 : 3;  // nodes per object
    a.rom_bits_read = pairs * reads * 2 * rom_word_bits(config);
    if (plan.rom_interpolation) {
      a.mul += pairs * 6;
      a.add += pairs * 12;
    }
  }
  if (plan.mtr2) {
    a.mul += pairs * kMtr2Mul;
    a.add += pairs * kMtr2Add;
  }
  if (plan.to == ToForm::rotate) {
    a.mul += pairs * kToMul;
    a.add += pairs * kToAdd;
  } else if (plan.to == ToForm::translate) {
    a.add += pairs * kTranslateAdd;
  }
  a.mul += faces * kCrFaceMul;
  a.add += faces * kCrFaceAdd;
  if (config.divider.cross_multiply) {
    a.mul += (faces + pairs) * kCrossMultiplyMul;  // every face's compare and the decision
    a.div += pairs;                                // t0 once per object
  } else {
    a.div += faces * kCrFaceDiv;
  }
  a.cmp += faces * kCrFaceCmp + pairs * kCrDecideCmp;
  if (config.cross.comparator == ComparatorKind::tree) {
    const std::uint64_t kpr = static_cast<std::uint64_t>(config.kpr);
    const std::uint64_t groups = group_count(objects, kpr);
    // A group of n results takes n - 1 tree compares and one merge.
    a.cmp += rays * (objects - groups + (plan.comparator_merge ? groups : 0));
  } else {
    a.cmp += pairs;
  }
  const TransactionBits t = transaction_bits(config, plan);
  std::uint64_t per_object = t.object_job + t.object_result;
  if (plan.mtr2) per_object += t.matrix_job;
  if (plan.to != ToForm::none) per_object += t.local_ray_job;
  a.fifo_bits_moved = 2 * pairs * per_object;
  return a;
}

namespace {
// The cost row of the datapath format; a fixed-point row is for 32-bit units, scaled to the
// word (multiplier and divider quadratically, adder and comparator linearly).
FormatCost format_cost(const Config& config) {
  const FormatCost* f = config.cost.find(config.arith_format);
  if (!f) throw std::logic_error("no cost table for format " + config.arith_format);
  FormatCost c = *f;
  if (config.arith_format == "fixed") {
    const double s = word_bits(config) / 32.0;
    for (OperatorCost* o : {&c.mul, &c.div}) {
      o->area_um2 *= s * s;
      o->energy_pj *= s * s;
    }
    for (OperatorCost* o : {&c.add, &c.cmp}) {
      o->area_um2 *= s;
      o->energy_pj *= s;
    }
  }
  return c;
}
}  // namespace

double area_um2(const Config& config, const ResourceCount& r) {
  const FormatCost f = format_cost(config);
  const CostConfig& c = config.cost;
  return static_cast<double>(r.multipliers) * f.mul.area_um2 +
         static_cast<double>(r.adders) * f.add.area_um2 +
         static_cast<double>(r.dividers) * f.div.area_um2 +
         static_cast<double>(r.comparators) * f.cmp.area_um2 +
         static_cast<double>(r.rom_bits + r.face_memory_bits) * c.memory_bit.area_um2 +
         static_cast<double>(r.fifo_bits + r.register_bits) * c.register_bit.area_um2;
}

double energy_pj(const Config& config, const ActionCounts& a) {
  const FormatCost f = format_cost(config);
  const CostConfig& c = config.cost;
  return static_cast<double>(a.mul) * f.mul.energy_pj + static_cast<double>(a.add) * f.add.energy_pj +
         static_cast<double>(a.div) * f.div.energy_pj + static_cast<double>(a.cmp) * f.cmp.energy_pj +
         static_cast<double>(a.rom_bits_read + a.fifo_bits_moved) * c.memory_bit.energy_pj;
}

json resources_json(const Config& config, const ElaborationPlan& plan, const Scene& scene) {
  const ElaborationPlan full = full_architecture(config);
  Config built = config;  // the word the plan chose (fixed point with int_bits: auto)
  built.format.int_bits = plan.int_bits;
  const ResourceCount built_r = architecture_resources(built, plan);
  const ResourceCount full_r = architecture_resources(config, full);
  const double rays = scene.rays.empty() ? 1.0 : static_cast<double>(scene.rays.size());
  const auto side = [&](const Config& c, const ElaborationPlan& p, const ResourceCount& r) {
    json j = r.to_json();
    j["lanes"] = p.lanes;
    j["word_bits"] = word_bits(c);
    j["area_um2"] = area_um2(c, r);
    const ActionCounts a = run_actions(c, p, scene);
    j["actions"] = a.to_json();
    const double e = energy_pj(c, a);
    j["energy_pj"] = e;
    j["energy_per_ray_pj"] = e / rays;
    return j;
  };
  return {{"format", config.arith_format}, {"built", side(built, plan, built_r)},
          {"full", side(config, full, full_r)}};
}

}  // namespace raycross
