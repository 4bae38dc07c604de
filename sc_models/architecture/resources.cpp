#include "architecture/resources.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "architecture/timing.h"
#include "datapath/comparator_core.h"

namespace raycross {

using nlohmann::json;

OperatorCount& OperatorCount::operator+=(const OperatorCount& o) {
  mul += o.mul;
  add += o.add;
  div += o.div;
  cmp += o.cmp;
  return *this;
}

bool OperatorCount::operator==(const OperatorCount& o) const {
  return mul == o.mul && add == o.add && div == o.div && cmp == o.cmp;
}

OperatorCount OperatorCount::times(std::uint64_t n) const {
  return {mul * n, add * n, div * n, cmp * n};
}

json OperatorCount::to_json() const {
  return {{"mul", mul}, {"add", add}, {"div", div}, {"cmp", cmp}};
}

namespace {
OperatorCount sum(const StageOperators& ops) {
  OperatorCount t;
  for (const OperatorCount& o : ops) t += o;
  return t;
}
json by_stage(const StageOperators& ops) {
  json j = json::object();
  for (Stage s : kStages) j[stage_name(s)] = ops[index(s)].to_json();
  return j;
}
}  // namespace

ResourceCount& ResourceCount::operator+=(const ResourceCount& o) {
  for (std::size_t i = 0; i < operators.size(); ++i) operators[i] += o.operators[i];
  rom_bits += o.rom_bits;
  face_memory_bits += o.face_memory_bits;
  fifo_bits += o.fifo_bits;
  register_bits += o.register_bits;
  buffer_bits += o.buffer_bits;
  return *this;
}

bool ResourceCount::operator==(const ResourceCount& o) const {
  return operators == o.operators && rom_bits == o.rom_bits &&
         face_memory_bits == o.face_memory_bits && fifo_bits == o.fifo_bits &&
         register_bits == o.register_bits && buffer_bits == o.buffer_bits;
}

ResourceCount ResourceCount::times(std::uint64_t n) const {
  ResourceCount r;
  for (std::size_t i = 0; i < operators.size(); ++i) r.operators[i] = operators[i].times(n);
  r.rom_bits = rom_bits * n;
  r.face_memory_bits = face_memory_bits * n;
  r.fifo_bits = fifo_bits * n;
  r.register_bits = register_bits * n;
  r.buffer_bits = buffer_bits * n;
  return r;
}

OperatorCount ResourceCount::total() const { return sum(operators); }

json ResourceCount::to_json() const {
  const OperatorCount t = total();
  return {{"multipliers", t.mul},
          {"adders", t.add},
          {"dividers", t.div},
          {"comparators", t.cmp},
          {"by_stage", by_stage(operators)},
          {"rom_bits", rom_bits},
          {"face_memory_bits", face_memory_bits},
          {"fifo_bits", fifo_bits},
          {"register_bits", register_bits},
          {"buffer_bits", buffer_bits}};
}

OperatorCount ActionCounts::total() const { return sum(operations); }

json ActionCounts::to_json() const {
  const OperatorCount t = total();
  return {{"mul", t.mul},
          {"add", t.add},
          {"div", t.div},
          {"cmp", t.cmp},
          {"by_stage", by_stage(operations)},
          {"rom_bits_read", rom_bits_read},
          {"fifo_bits_moved", fifo_bits_moved}};
}

unsigned word_bits(const NumberFormat& f) {
  switch (f.kind) {
    case FormatKind::fp64: return 64;
    case FormatKind::fp32: return 32;
    case FormatKind::fp16:
    case FormatKind::bf16: return 16;
    case FormatKind::fixed: return static_cast<unsigned>(f.int_bits + f.frac_bits);
  }
  return 64;
}

unsigned word_bits(const Config& config, Stage stage) { return word_bits(config.format(stage)); }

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

OperatorCount& at(ResourceCount& r, Stage s) { return r.operators[index(s)]; }
OperatorCount& at(ActionCounts& a, Stage s) { return a.operations[index(s)]; }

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
  // A job names its object (position, angles and prototype are read by index). D is in the
  // matrix stage's words, the local ray in the transform's, t in the divider's.
  const unsigned job = index_bits(plan.max_objects) + prototype_bits(plan);
  return {job, job + 9 * word_bits(config, Stage::matrix),
          job + 6 * word_bits(config, Stage::transform),
          job + 2 + index_bits(plan.face_slots) + word_bits(config, Stage::divider)};
}

ResourceCount rom_resources(const Config& config, const ElaborationPlan& plan) {
  ResourceCount r;
  if (!plan.rom) return r;
  const std::uint64_t copies = config.rom.ports == 0 ? plan.lanes : 1;
  r.rom_bits = copies * plan.rom_entries * 2 * rom_word_bits(config);
  // Interpolators a + f (b - a) for the sin and cos of the three angles, per copy.
  if (plan.rom_interpolation) at(r, Stage::matrix) = {copies * 6, copies * 6 * 2, 0, 0};
  return r;
}

namespace {
// Register sets a block holds: one per cycle of its depth when pipelined (at least one).
std::uint64_t stage_sets(bool pipelined, Cycles depth) {
  return pipelined ? std::max<Cycles>(depth, 1) : 1;
}
}  // namespace

DividerShape divider_shape(const Config& config) {
  const DividerConfig& dc = config.divider;
  const NumberFormat& f = config.format(Stage::divider);
  DividerShape d;
  d.pipelined = config.cr.timing == CrTiming::pipelined;
  d.latency = BlockTiming(config).divider.div;
  d.register_sets = stage_sets(d.pipelined, d.latency);
  if (dc.kind == DividerKind::newton_raphson) {
    const auto it = static_cast<std::uint64_t>(dc.iterations);
    d.multipliers = d.pipelined ? 2 * it + 1 : 2;
    d.adders = d.pipelined ? it : 1;
    d.register_set_bits = 3ull * word_bits(f);
    return d;
  }
  const auto width = static_cast<std::uint64_t>(f.precision()) + 2;  // p + 2-bit remainder
  const std::uint64_t quotient = dc.kind == DividerKind::digit_recurrence
                                     ? static_cast<std::uint64_t>(dc.quotient_bits)
                                     : width;
  if (d.pipelined) {
    d.stages = quotient;
  } else if (dc.kind == DividerKind::digit_recurrence) {
    d.stages = std::min<std::uint64_t>(static_cast<std::uint64_t>(dc.bits_per_cycle), quotient);
  } else {
    // The latency's last cycle applies the sign and normalises, as the digit recurrence's does.
    d.stages = d.latency > 1 ? std::min(width, (width + d.latency - 2) / (d.latency - 1)) : width;
  }
  d.register_set_bits = 2 * width + quotient;
  return d;
}

ResourceCount mtr2_resources(const Config& config) {
  ResourceCount r;
  at(r, Stage::matrix) = {kMtr2Mul, kMtr2Add, 0, 0};
  r.register_bits = stage_sets(config.mtr2.pipelined, BlockTiming(config).mtr2_compute()) * 9ull *
                    word_bits(config, Stage::matrix);
  return r;
}

ResourceCount constant_matrix_resources(const Config& config) {
  ResourceCount r;
  r.register_bits = 9ull * word_bits(config, Stage::matrix);
  return r;
}

ResourceCount to_resources(const Config& config, ToForm form) {
  const std::uint64_t w = word_bits(config, Stage::transform);
  const BlockTiming timing(config);
  const bool pipelined = config.to.pipelined;
  ResourceCount r;
  if (form == ToForm::rotate) {
    at(r, Stage::transform) = {kToMul, kToAdd, 0, 0};
    r.register_bits = stage_sets(pipelined, timing.to()) * 6 * w;
  } else if (form == ToForm::translate) {
    at(r, Stage::transform) = {0, kTranslateAdd, 0, 0};
    r.register_bits = stage_sets(pipelined, timing.transform.add) * 3 * w;
  }
  return r;
}

ResourceCount cr_resources(const Config& config, const ElaborationPlan& plan) {
  ResourceCount r;
  at(r, Stage::plane) = {kCrFaceMul, kCrFaceAdd, 0, 0};
  // Cross-multiplication: two (double-width) products per comparison; the divider stays, for
  // the one t0 per object.
  at(r, Stage::divider) = {config.divider.cross_multiply ? kCrossMultiplyMul : 0, 0, kCrFaceDiv,
                           kCrFaceCmp + kCrDecideCmp};
  const std::uint64_t plane_w = word_bits(config, Stage::plane);
  const std::uint64_t t_w = word_bits(config, Stage::divider);
  const std::uint64_t face_index = index_bits(plan.face_slots);
  r.face_memory_bits = static_cast<std::uint64_t>(plan.face_slots) * 4 * plane_w;  // normal + d
  r.register_bits = 2 * t_w + 2 * face_index;  // t_in, t_out, gin, face counter
  r.register_bits += divider_shape(config).register_bits();
  if (config.cr.timing == CrTiming::pipelined) {
    const BlockTiming timing(config);
    const Cycles in_divider = config.divider.cross_multiply ? 0 : timing.divider.div;
    r.register_bits += (timing.cr_face() - in_divider) * (2 * plane_w + face_index);
  }
  return r;
}

ResourceCount lane_fifo_resources(const Config& config, const ElaborationPlan& plan) {
  const TransactionBits t = transaction_bits(config, plan);
  std::uint64_t width = t.object_job + t.crossing_job;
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
  const std::uint64_t w = word_bits(config, Stage::divider);
  const std::uint64_t candidate = w + index_bits(plan.max_objects);  // t and object index
  ResourceCount r;
  if (config.cross.comparator == ComparatorKind::tree) {
    const std::uint64_t nodes = plan.lanes - 1;
    at(r, Stage::divider).cmp = nodes + (plan.comparator_merge ? 1 : 0);
    r.register_bits = nodes * candidate + (plan.comparator_merge ? candidate : 0);
  } else {
    at(r, Stage::divider).cmp = 1;
    r.register_bits = candidate;
  }
  r.register_bits += index_bits(plan.max_objects + 1);  // hit counter
  return r;
}

std::vector<std::pair<std::string, ResourceCount>> block_resources(const Config& config,
                                                                   const ElaborationPlan& plan) {
  std::vector<std::pair<std::string, ResourceCount>> b;
  if (plan.rom) b.emplace_back("rom", rom_resources(config, plan));
  if (plan.mtr2) b.emplace_back("mtr2", mtr2_resources(config).times(plan.lanes));
  if (!plan.mtr2 && plan.to == ToForm::rotate)
    b.emplace_back("constant_matrix", constant_matrix_resources(config));
  if (plan.to != ToForm::none)
    b.emplace_back("to", to_resources(config, plan.to).times(plan.lanes));
  b.emplace_back("cr", cr_resources(config, plan).times(plan.lanes));
  b.emplace_back("fifos", lane_fifo_resources(config, plan).times(plan.lanes));
  b.emplace_back("distributor", distributor_resources(plan));
  b.emplace_back("comparator", comparator_resources(config, plan));
  if (config.memory.kind == MemoryKind::dram && plan.fetch) {
    ResourceCount fetch;  // the record buffer in front of the distributor
    fetch.buffer_bits = static_cast<std::uint64_t>(config.memory.buffer) * 8;
    b.emplace_back("fetch", fetch);
  }
  if (config.dataflow.kind == DataflowKind::object_stationary) {
    // Each ray of a batch keeps its best hit between groups: t, object, face and hit count.
    ResourceCount rays;
    const std::uint64_t hit_bits = word_bits(config, Stage::divider) +
                                   index_bits(plan.max_objects) + index_bits(plan.face_slots) +
                                   index_bits(plan.max_objects + 1);
    rays.buffer_bits = static_cast<std::uint64_t>(config.dataflow.ray_batch) * hit_bits;
    b.emplace_back("ray_buffer", rays);
  }
  return b;
}

ResourceCount architecture_resources(const Config& config, const ElaborationPlan& plan) {
  ResourceCount r;
  for (const auto& [name, block] : block_resources(config, plan)) r += block;
  return r;
}

ActionCounts run_actions(const Config& config, const ElaborationPlan& plan, const Scene& scene) {
  return run_actions(config, plan, scene, objects_per_prototype(scene));
}

ActionCounts run_actions(const Config& config, const ElaborationPlan& plan, const Scene& scene,
                         const std::vector<std::uint64_t>& objects_per_prototype) {
  const std::uint64_t rays = scene.rays.size();
  const std::uint64_t objects = scene.objects.size();
  const std::uint64_t pairs = rays * objects;
  // MTR2 and the ROM work once per object and pass (object-stationary: per batch of rays).
  const std::uint64_t batch = config.dataflow.kind == DataflowKind::object_stationary
                                  ? static_cast<std::uint64_t>(config.dataflow.ray_batch)
                                  : 1;
  const std::uint64_t matrix_pairs = (rays + batch - 1) / batch * objects;
  std::uint64_t faces = 0;
  for (std::size_t p = 0; p < scene.prototypes.size(); ++p)
    faces += objects_per_prototype[p] * scene.prototypes[p].faces.size();
  faces *= rays;

  ActionCounts a;
  OperatorCount& matrix = at(a, Stage::matrix);
  OperatorCount& transform = at(a, Stage::transform);
  OperatorCount& plane_ops = at(a, Stage::plane);
  OperatorCount& divider = at(a, Stage::divider);
  if (plan.rom) {
    const std::uint64_t reads = plan.rom_interpolation ? 6 : 3;  // nodes per object
    a.rom_bits_read = matrix_pairs * reads * 2 * rom_word_bits(config);
    if (plan.rom_interpolation) {
      matrix.mul += matrix_pairs * 6;
      matrix.add += matrix_pairs * 12;
    }
  }
  if (plan.mtr2) {
    matrix.mul += matrix_pairs * kMtr2Mul;
    matrix.add += matrix_pairs * kMtr2Add;
  }
  if (plan.to == ToForm::rotate) {
    transform.mul += pairs * kToMul;
    transform.add += pairs * kToAdd;
  } else if (plan.to == ToForm::translate) {
    transform.add += pairs * kTranslateAdd;
  }
  plane_ops.mul += faces * kCrFaceMul;
  plane_ops.add += faces * kCrFaceAdd;
  if (config.divider.cross_multiply) {
    divider.mul += (faces + pairs) * kCrossMultiplyMul;  // every face's compare and the decision
    divider.div += pairs;                                // t0 once per object
  } else {
    divider.div += faces * kCrFaceDiv;
  }
  divider.cmp += faces * kCrFaceCmp + pairs * kCrDecideCmp;
  if (config.cross.comparator == ComparatorKind::tree) {
    const std::uint64_t kpr = static_cast<std::uint64_t>(config.kpr);
    const std::uint64_t groups = group_count(objects, kpr);
    // A group of n results takes n - 1 tree compares and one merge.
    divider.cmp += rays * (objects - groups + (plan.comparator_merge ? groups : 0));
  } else {
    divider.cmp += pairs;
  }
  const TransactionBits t = transaction_bits(config, plan);
  std::uint64_t per_object = t.object_job + t.crossing_job;
  if (plan.mtr2) per_object += t.matrix_job;
  if (plan.to != ToForm::none) per_object += t.local_ray_job;
  a.fifo_bits_moved = 2 * pairs * per_object;
  return a;
}

FormatCost stage_cost(const Config& config, Stage stage) {
  const NumberFormat& format = config.format(stage);
  const char* name = to_string(format.kind);
  const FormatCost* f = config.cost.find(name);
  if (!f) throw std::logic_error(std::string("no cost table for format ") + name);
  FormatCost c = *f;
  if (format.kind == FormatKind::fixed) {
    // Products grow with the square of the word, sums and one divider stage with the word; a
    // division's energy (a stage per quotient bit) with the square.
    const double s = word_bits(format) / 32.0;
    c.mul.area_um2 *= s * s;
    c.mul.energy_pj *= s * s;
    c.div.area_um2 *= s;
    c.div.energy_pj *= s * s;
    for (OperatorCost* o : {&c.add, &c.cmp}) {
      o->area_um2 *= s;
      o->energy_pj *= s;
    }
  }
  if (stage != Stage::divider) return c;
  const DividerConfig& d = config.divider;
  const DividerShape shape = divider_shape(config);
  if (d.kind == DividerKind::newton_raphson) {
    const double seed_bits = std::ldexp(1.0, d.seed_bits) * (d.seed_bits + 2);
    const double it = d.iterations;
    c.div = {static_cast<double>(shape.multipliers) * c.mul.area_um2 +
                 static_cast<double>(shape.adders) * c.add.area_um2 +
                 seed_bits * config.cost.memory_bit.area_um2,
             (2 * it + 1) * c.mul.energy_pj + it * c.add.energy_pj +
                 (d.seed_bits + 2) * config.cost.memory_bit.energy_pj};
    return c;
  }
  c.div.area_um2 *= static_cast<double>(shape.stages);
  if (d.kind == DividerKind::digit_recurrence)
    c.div.energy_pj *= d.quotient_bits / (format.precision() + 2.0);  // of the p + 2 steps
  return c;
}

namespace {
// Each stage's operator counts times one field (area or energy) of its format's costs.
double operator_sum(const Config& config, const StageOperators& ops, double OperatorCost::*field) {
  double sum = 0.0;
  for (Stage s : kStages) {
    const FormatCost f = stage_cost(config, s);
    const OperatorCount& o = ops[index(s)];
    sum += static_cast<double>(o.mul) * f.mul.*field + static_cast<double>(o.add) * f.add.*field +
           static_cast<double>(o.div) * f.div.*field + static_cast<double>(o.cmp) * f.cmp.*field;
  }
  return sum;
}
}  // namespace

double area_um2(const Config& config, const ResourceCount& r) {
  const CostConfig& c = config.cost;
  return operator_sum(config, r.operators, &OperatorCost::area_um2) +
         static_cast<double>(r.rom_bits + r.face_memory_bits + r.buffer_bits) *
             c.memory_bit.area_um2 +
         static_cast<double>(r.fifo_bits + r.register_bits) * c.register_bit.area_um2;
}

std::vector<std::pair<std::string, double>> area_by_block_um2(const Config& config,
                                                              const ElaborationPlan& plan) {
  // Every block named, 0 where it is not built, so that the breakdown has the same keys always.
  std::vector<std::pair<std::string, double>> area = {
      {"rom", 0.0},        {"mtr2", 0.0},  {"to", 0.0},        {"cr", 0.0},    {"distributor", 0.0},
      {"comparator", 0.0}, {"fifos", 0.0}, {"registers", 0.0}, {"fetch", 0.0}, {"ray_buffer", 0.0}};
  const auto entry = [&](const std::string& name) -> double& {
    for (auto& [n, a] : area)
      if (n == name) return a;
    throw std::logic_error("no area entry " + name);
  };
  const double register_bit = config.cost.register_bit.area_um2;
  std::uint64_t register_bits = 0;
  for (auto [name, block] : block_resources(config, plan)) {
    register_bits += block.register_bits;
    block.register_bits = 0;
    if (name == "fifos")
      entry("fifos") = static_cast<double>(block.fifo_bits) * register_bit;
    else if (name != "constant_matrix")  // D's register only
      entry(name) = area_um2(config, block);
  }
  entry("registers") = static_cast<double>(register_bits) * register_bit;
  return area;
}

double energy_pj(const Config& config, const ActionCounts& a) {
  return operator_sum(config, a.operations, &OperatorCost::energy_pj) +
         static_cast<double>(a.rom_bits_read + a.fifo_bits_moved) *
             config.cost.memory_bit.energy_pj;
}

json resources_json(const Config& config, const ElaborationPlan& plan, const Scene& scene,
                    const std::vector<std::uint64_t>& objects_per_prototype) {
  const ElaborationPlan full = full_architecture(config);
  Config built = config;  // the words the plan chose (fixed point with int_bits: auto)
  for (Stage st : kStages) built.stages[index(st)].format.int_bits = plan.int_bits[index(st)];
  const ResourceCount built_r = architecture_resources(built, plan);
  const ResourceCount full_r = architecture_resources(config, full);
  const double rays = scene.rays.empty() ? 1.0 : static_cast<double>(scene.rays.size());
  const auto side = [&](const Config& c, const ElaborationPlan& p, const ResourceCount& r) {
    json j = r.to_json();
    j["lanes"] = p.lanes;
    json words = json::object();
    unsigned widest = 0;
    for (Stage st : kStages) {
      words[stage_name(st)] = word_bits(c, st);
      widest = std::max(widest, word_bits(c, st));
    }
    j["word_bits"] = widest;
    j["stage_word_bits"] = words;
    j["area_um2"] = area_um2(c, r);
    json by_block = json::object();
    for (const auto& [name, um2] : area_by_block_um2(c, p)) by_block[name] = um2;
    j["area_by_block_um2"] = by_block;
    const ActionCounts a = run_actions(c, p, scene, objects_per_prototype);
    j["actions"] = a.to_json();
    const double e = energy_pj(c, a);
    j["energy_pj"] = e;
    j["energy_per_ray_pj"] = e / rays;
    return j;
  };
  return {{"format", config.uniform_format() ? std::string(to_string(config.arith.format.kind))
                                             : config.format_name()},
          {"built", side(built, plan, built_r)},
          {"full", side(config, full, full_r)}};
}

}  // namespace raycross
