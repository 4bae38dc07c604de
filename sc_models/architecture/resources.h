// Resource, area and energy accounting of an elaborated architecture. Each block's count is a
// function of its structure (the same functions the SystemC modules report from, so a walk of
// the elaborated hierarchy sums to architecture_resources()); the per-operator cost table of
// the config turns counts into area and per-ray action counts into energy. docs/elaboration.md
// lists what each block holds.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "architecture/elaboration.h"
#include "input/config.h"
#include "input/scene.h"

namespace raycross {

// Operators (instances) or operations of one datapath stage (config.h Stage).
struct OperatorCount {
  std::uint64_t mul = 0, add = 0, div = 0, cmp = 0;
  OperatorCount& operator+=(const OperatorCount& o);
  bool operator==(const OperatorCount& o) const;
  OperatorCount times(std::uint64_t n) const;
  nlohmann::json to_json() const;
};

// Per stage, in the stage's format (each block's operators belong to one stage; the ROM's
// interpolators to the matrix stage, CR's compares and the comparator to the divider stage).
using StageOperators = std::array<OperatorCount, kStageCount>;

struct ResourceCount {
  StageOperators operators{};
  std::uint64_t rom_bits = 0;          // sin/cos tables
  std::uint64_t face_memory_bits = 0;  // face planes stored per lane
  std::uint64_t fifo_bits = 0;         // FIFO slots x transaction width
  std::uint64_t register_bits = 0;     // block output and state registers, counters
  std::uint64_t buffer_bits = 0;       // SRAM: the record buffer, the ray buffer

  ResourceCount& operator+=(const ResourceCount& o);
  bool operator==(const ResourceCount& o) const;
  ResourceCount times(std::uint64_t n) const;
  OperatorCount total() const;  // over the stages
  // multipliers, adders, dividers, comparators (totals), the memory and register bits and
  // `by_stage`: each stage's operators.
  nlohmann::json to_json() const;
};

// Word width of a number format, and of a stage's format, in bits.
unsigned word_bits(const NumberFormat& format);
unsigned word_bits(const Config& config, Stage stage);
// Bits of a counter or index over n values (at least 1).
unsigned index_bits(std::uint64_t n);

// Transaction widths in bits (transactions.h), for the FIFOs that carry them.
struct TransactionBits {
  unsigned object_job, matrix_job, local_ray_job, crossing_job;
};
TransactionBits transaction_bits(const Config& config, const ElaborationPlan& plan);

// The divider of t in CR as built. Exact and digit-recurrence dividers are radix-2 stages, each
// a (p + 2)-bit subtract and quotient-digit select (p: the divider stage's precision; the cost
// table's `div` entry is one stage): an iterative divider evaluates as many stages per cycle as
// its latency needs (exact: ceil((p + 2) / (latency - 1)), one cycle left for sign and
// normalisation; digit recurrence: bits_per_cycle) and holds one register set (partial
// remainder, divisor, quotient); a fully pipelined one, which CR needs when it takes a face per
// cycle (cr.timing: pipelined), has every stage and one register set per cycle of its latency.
// Newton-Raphson has two multipliers and an adder (unrolled, 2 iterations + 1 and iterations,
// when pipelined) and its seed table; its register set is three words (x, m, the dividend).
struct DividerShape {
  bool pipelined = false;
  std::uint64_t latency = 0;                  // cycles of one division
  std::uint64_t stages = 0;                   // radix-2 stages built (0 for Newton-Raphson)
  std::uint64_t multipliers = 0, adders = 0;  // Newton-Raphson's units
  std::uint64_t register_sets = 0;            // 1, or the latency when pipelined
  std::uint64_t register_set_bits = 0;
  std::uint64_t register_bits() const { return register_sets * register_set_bits; }
};
DividerShape divider_shape(const Config& config);

// Per block, one instance. A pipelined block holds one stage register set per cycle of its
// depth: MTR2 9 matrix words (D) over 2 M1 + A1, TO its output words (6, or 3 when it only
// translates) over its latency, CR a face in flight (dev and div in plane words, and the face
// index) over the face loop's cycles outside the divider, which holds its own (DividerShape).
// A sequential block holds its output or state registers only.
ResourceCount rom_resources(const Config& config, const ElaborationPlan& plan);  // all ROM copies
ResourceCount mtr2_resources(const Config& config);
ResourceCount constant_matrix_resources(const Config& config);  // D held when MTR2 is elided
ResourceCount to_resources(const Config& config, ToForm form);
ResourceCount cr_resources(const Config& config, const ElaborationPlan& plan);
ResourceCount lane_fifo_resources(const Config& config, const ElaborationPlan& plan);
ResourceCount distributor_resources(const ElaborationPlan& plan);
ResourceCount comparator_resources(const Config& config, const ElaborationPlan& plan);

// The whole architecture the plan builds.
ResourceCount architecture_resources(const Config& config, const ElaborationPlan& plan);

// The architecture block by block, all lanes together: rom, mtr2, to, cr, fifos (the lanes'),
// distributor, comparator and constant_matrix (D's register when MTR2 is elided); only the
// blocks built. They sum to architecture_resources().
std::vector<std::pair<std::string, ResourceCount>> block_resources(const Config& config,
                                                                   const ElaborationPlan& plan);

// Operations performed by one run of the scene on the plan's architecture.
struct ActionCounts {
  StageOperators operations{};
  std::uint64_t rom_bits_read = 0;
  std::uint64_t fifo_bits_moved = 0;  // written and read again
  OperatorCount total() const;        // over the stages
  // mul, add, div, cmp (totals), the bits and `by_stage`.
  nlohmann::json to_json() const;
};
// `objects_per_prototype` (geometry.h): counted when not given.
ActionCounts run_actions(const Config& config, const ElaborationPlan& plan, const Scene& scene,
                         const std::vector<std::uint64_t>& objects_per_prototype);
ActionCounts run_actions(const Config& config, const ElaborationPlan& plan, const Scene& scene);

// One operator of a stage from the cost table row of the stage's format (a fixed-point row is
// for 32-bit units, scaled to the word). The divider stage's divider is the DividerShape: its
// radix-2 stages (the table's `div` area each; its registers count as register bits of CR), or
// Newton-Raphson's units and seed table. Energy per division: the table's (p + 2 steps) for the
// exact divider, quotient_bits / (p + 2) of it for a digit recurrence, and for Newton-Raphson
// 2 iterations + 1 products, `iterations` additions and one seed read.
FormatCost stage_cost(const Config& config, Stage stage);

// Area in um^2 and energy in pJ from the config's cost table, each stage at its format's row.
double area_um2(const Config& config, const ResourceCount& r);
double energy_pj(const Config& config, const ActionCounts& a);

// Area per block in um^2: rom, mtr2, to, cr, distributor and comparator (their operators and
// memories), fifos, and registers (every register bit: outputs, state, pipeline stages, the
// divider's), 0 for a block not built. The entries sum to area_um2(architecture_resources()).
std::vector<std::pair<std::string, double>> area_by_block_um2(const Config& config,
                                                              const ElaborationPlan& plan);

// stats.json's `resources` (built and full: counts, area, area by block, and energy per ray
// and in total).
nlohmann::json resources_json(const Config& config, const ElaborationPlan& plan, const Scene& scene,
                              const std::vector<std::uint64_t>& objects_per_prototype);

}  // namespace raycross
