#include "architecture/timing.h"

#include "datapath/divider_core.h"

namespace raycross {

namespace {
StageCycles stage_cycles(const Config& c, Stage s) {
  const UnitLatencies u = c.units(s);
  const auto cycles = [](int n) { return static_cast<Cycles>(n); };
  return {cycles(u.mul), cycles(u.add),
          divider_latency(c.divider, cycles(u.mul), cycles(u.add), cycles(u.div)), cycles(u.cmp)};
}
}  // namespace

BlockTiming::BlockTiming(const Config& c)
    : matrix(stage_cycles(c, Stage::matrix)),
      transform(stage_cycles(c, Stage::transform)),
      plane(stage_cycles(c, Stage::plane)),
      divider(stage_cycles(c, Stage::divider)),
      cmp(divider.cmp),
      rom_latency(static_cast<Cycles>(c.rom.latency)),
      rom_ports(static_cast<Cycles>(c.rom.ports)),
      cr_pipelined(c.cr.timing == CrTiming::pipelined),
      cross_multiply(c.divider.cross_multiply),
      kpr(static_cast<std::uint32_t>(c.kpr)),
      lanes(kpr),
      base_rom_latency(rom_latency) {
  set_interpolation(c.rom.values == RomValues::table && c.rom.linear);
}

void BlockTiming::set_interpolation(bool built) {
  // Two nodes per angle, then a + f (b - a): one multiply and one add after the read.
  rom_reads_per_object = built ? 6 : 3;
  rom_latency = base_rom_latency + (built ? matrix.mul + matrix.add : 0);
}

BlockTiming::BlockTiming(const Config& c, const ElaborationPlan& plan) : BlockTiming(c) {
  lanes = plan.lanes;
  mtr2_built = plan.mtr2;
  to_form = plan.to;
  comparator_merge = plan.comparator_merge;
  set_interpolation(plan.rom_interpolation);
}

Cycles BlockTiming::cr_latency(std::uint32_t faces) const {
  if (cr_pipelined) return cr_face() + (faces - 1) + cr_decision();
  return faces * cr_face() + cr_decision();
}

Cycles BlockTiming::cr_interval(std::uint32_t faces) const {
  // Pipelined: one face enters per cycle, so the next object follows after `faces` cycles.
  return cr_pipelined ? faces : cr_latency(faces);
}

Cycles BlockTiming::tree_latency() const {
  return (ceil_log2(lanes) + (comparator_merge ? 1 : 0)) * cmp;
}

std::uint32_t ceil_log2(std::uint64_t n) {
  std::uint32_t bits = 0;
  while ((std::uint64_t{1} << bits) < n) ++bits;
  return bits;
}

}  // namespace raycross
