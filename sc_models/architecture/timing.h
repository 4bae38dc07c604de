// Block latencies in cycles, derived from the configured unit latencies (M1 multiplier, A1
// adder, divider, comparator) by the datapath structure each block has in the paper. These are
// the numbers the SystemC modules wait and the numbers closed-form tests check against.
#pragma once

#include <cstdint>

#include "architecture/elaboration.h"
#include "input/config.h"

namespace raycross {

using Cycles = std::uint64_t;

// The unit latencies of one stage's format (config.h units()), the divider's from its model.
struct StageCycles {
  Cycles mul, add, div, cmp;
};

struct BlockTiming {
  // The full architecture of the config.
  explicit BlockTiming(const Config& config);
  // The architecture a plan builds: elided blocks take no cycles.
  BlockTiming(const Config& config, const ElaborationPlan& plan);

  // P0BL: three parallel products, then two additions in sequence.
  static Cycles p0bl(const StageCycles& u) { return u.mul + 2 * u.add; }
  // MTR2 after its ROM data: a product of three factors (two multiplier levels), then one add.
  Cycles mtr2_compute() const { return 2 * matrix.mul + matrix.add; }
  // TO: O - P (one add level), then D(O - P) and D V as six P0BL in parallel.
  Cycles to() const { return transform.add + p0bl(transform); }
  // One CR face: dev0, d and div as three parallel P0BL, dev = dev0 + d (plane stage), the
  // divider, then the t_in / t_out compare (divider stage).
  // With cross-multiplication the divider leaves the loop: two parallel products, then the
  // compare.
  Cycles cr_face() const {
    return p0bl(plane) + plane.add + (cross_multiply ? divider.mul : divider.div) + divider.cmp;
  }
  // CR's final decision (t_in < t_out and t_in >= 0, two compares in parallel); with
  // cross-multiplication its products first and the one division of t0 after.
  Cycles cr_decision() const {
    return cross_multiply ? divider.mul + divider.cmp + divider.div : divider.cmp;
  }
  // Cycles from an object entering CR to its result leaving.
  Cycles cr_latency(std::uint32_t faces) const;
  // Cycles between two objects entering CR.
  Cycles cr_interval(std::uint32_t faces) const;
  // Pipelined comparator tree over the lanes plus the merge with the earlier groups' minimum.
  Cycles tree_latency() const;
  // ROM read + MTR2 as built, without ROM contention (0 when MTR2 is elided).
  Cycles mtr2_latency() const { return mtr2_built ? rom_latency + mtr2_compute() : 0; }
  void set_interpolation(bool built);
  // TO as built: the full to(), only the subtraction O - P, or nothing.
  Cycles to_latency() const {
    return to_form == ToForm::rotate ? to() : to_form == ToForm::translate ? transform.add : 0;
  }

  // Per stage, in its format; divider.div is the configured divider's latency.
  StageCycles matrix, transform, plane, divider;
  const StageCycles& units(Stage s) const {
    return s == Stage::matrix      ? matrix
           : s == Stage::transform ? transform
           : s == Stage::plane     ? plane
                                   : divider;
  }
  Cycles cmp;  // the comparator's compare: t values are in the divider stage's format
  // ROM read to data, including the interpolator (M1 + A1 of the matrix stage) when built.
  Cycles rom_latency, rom_ports;
  unsigned rom_reads_per_object = 3;  // one per angle, two with interpolation
  bool cr_pipelined;
  bool cross_multiply = false;  // divider.cross_multiply
  std::uint32_t kpr;
  std::uint32_t lanes;  // lanes built (kpr, or fewer when pruned)
  bool mtr2_built = true;
  ToForm to_form = ToForm::rotate;
  bool comparator_merge = true;

 private:
  Cycles base_rom_latency;  // rom.latency alone
};

// ceil(log2(n)) for n >= 1.
std::uint32_t ceil_log2(std::uint64_t n);

}  // namespace raycross
