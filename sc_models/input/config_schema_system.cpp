#include "input/config_key_factories.h"

namespace raycross::config_keys {

namespace {

OperatorCost& cost_of(Config& c, std::size_t format, int op) {
  FormatCost& f = c.cost.formats[format].second;
  OperatorCost* slots[] = {&f.mul, &f.add, &f.div, &f.cmp};
  return *slots[op];
}
const OperatorCost& cost_of(const Config& c, std::size_t format, int op) {
  const FormatCost& f = c.cost.formats[format].second;
  const OperatorCost* slots[] = {&f.mul, &f.add, &f.div, &f.cmp};
  return *slots[op];
}

}  // namespace

void cost_keys(std::vector<ConfigKey>& out) {
  const char* const unit_names[] = {"multiplier", "adder", "divider stage", "comparator"};
  const CostConfig defaults = cost_defaults();
  for (std::size_t f = 0; f < defaults.formats.size(); ++f) {
    const std::string format = defaults.formats[f].first;
    for (int op = 0; op < 4; ++op) {
      const std::string base = "cost.formats." + format + "." + kUnits[op];
      out.push_back(number_key(
          base + ".area_um2", 0.0, true, "um^2",
          std::string("area of one ") + format + " " + unit_names[op],
          [ f, op ](auto& c) -> auto& { return cost_of(c, f, op).area_um2; }));
      out.push_back(number_key(
          base + ".energy_pj", 0.0, true, "pJ",
          std::string("energy of one ") + format + " " + kUnits[op] +
              (op == 2 ? " (a whole division)" : ""),
          [ f, op ](auto& c) -> auto& { return cost_of(c, f, op).energy_pj; }));
    }
  }
  out.push_back(number_key(
      "cost.register_bit.area_um2", 0.0, true, "um^2",
      "area of one flip-flop (pipeline and constant registers)",
      [](auto& c) -> auto& { return c.cost.register_bit.area_um2; }));
  out.push_back(number_key(
      "cost.register_bit.energy_pj", 0.0, true, "pJ",
      "energy per register bit written (not counted in energy_per_ray)",
      [](auto& c) -> auto& { return c.cost.register_bit.energy_pj; }));
  out.push_back(number_key(
      "cost.memory_bit.area_um2", 0.0, true, "um^2", "area of one SRAM/ROM cell",
      [](auto& c) -> auto& { return c.cost.memory_bit.area_um2; }));
  out.push_back(number_key(
      "cost.memory_bit.energy_pj", 0.0, true, "pJ", "energy per memory bit read or written",
      [](auto& c) -> auto& { return c.cost.memory_bit.energy_pj; }));
  out.push_back(number_key(
      "cost.dram_bit.energy_pj", 0.0, true, "pJ",
      "energy per bit the fetch unit reads from memory (memory.kind dram): "
      "20 for DDR (Horowitz, ISSCC 2014); about 4 for HBM2 (O'Connor et "
      "al., MICRO 2017)",
      [](auto& c) -> auto& { return c.cost.dram_bit_energy_pj; }));
}

void memory_keys(std::vector<ConfigKey>& s) {
  s.push_back(choice_key(
      "memory.kind", {"ideal", "dram"},
      "ideal: the objects' records are at the distributor when it wants them "
      "(no fetch unit); dram: a fetch unit reads them from memory through a "
      "TLM-2.0 socket (docs/memory.md)",
      [](auto& c) -> auto& { return c.memory.kind; }));
  s.push_back(choice_key(
      "memory.preset", {"none", "ddr4_3200", "gddr6", "hbm2e"},
      "a memory system's bandwidth at clock_period_ns and its channels, replacing "
      "memory.bandwidth and memory.channels: ddr4_3200 25.6 GB/s in 1 channel, gddr6 448 GB/s "
      "in 8, hbm2e 460.8 GB/s in 8 (docs/memory.md gives the sources)",
      [](auto& c) -> auto& { return c.memory.preset; }));
  {
    ConfigKey k = number_key(
        "memory.bandwidth", 0.0, false, "bytes per cycle", "peak bandwidth over all channels",
        [](auto& c) -> auto& { return c.memory.bandwidth; });
    s.push_back(k);
  }
  s.push_back(integer_key(
      "memory.latency", 0, kMaxCycles, "cycles", "from a request to its data on an idle channel",
      [](auto& c) -> auto& { return c.memory.latency; }));
  s.push_back(integer_key(
      "memory.burst", 1, 1 << 16, "bytes", "bytes one request reads",
      [](auto& c) -> auto& { return c.memory.burst; }));
  {
    ConfigKey k = integer_key(
        "memory.channels", 1, 1024, "channels",
        "channels the bursts are interleaved over by address, each with "
        "bandwidth / channels",
        [](auto& c) -> auto& { return c.memory.channels; });
    s.push_back(k);
  }
  s.push_back(integer_key(
      "memory.max_outstanding", 1, 1 << 16, "requests", "requests the fetch unit keeps in flight",
      [](auto& c) -> auto& { return c.memory.max_outstanding; }));
  s.push_back(locating(
      integer_key(
          "memory.buffer", 1, 1 << 30, "bytes",
          "on-chip record buffer in front of the distributor: bursts in flight and "
          "records not yet dispatched",
          [](auto& c) -> auto& { return c.memory.buffer; }),
      [](Config & c) -> auto& { return c.memory.buffer_at; }));
  s.push_back(choice_key(
      "memory.geometry", {"instanced", "owned"},
      "instanced: face planes on chip per prototype; owned: every object's "
      "record carries its own face planes (the paper's database)",
      [](auto& c) -> auto& { return c.memory.geometry; }));
  s.push_back(choice_key(
      "memory.record_format", {"fp64", "fp32", "fp16", "bf16"},
      "how a record stores positions, angles (ROM indices with a nearest-node "
      "table ROM) and owned face planes; the datapath reads them rounded so",
      [](auto& c) -> auto& { return c.memory.record_format; }));
  s.push_back(choice_key(
      "dataflow.kind", {"ray_stationary", "object_stationary"},
      "ray_stationary: each ray streams every object (the paper); "
      "object_stationary: a group is fetched once and held while "
      "dataflow.ray_batch rays stream through it",
      [](auto& c) -> auto& { return c.dataflow.kind; }));
  s.push_back(locating(
      integer_key(
          "dataflow.ray_batch", 1, 1 << 16, "rays",
          "object_stationary: rays that share one fetch of each group (a ray buffer "
          "keeps their best hits between groups)",
          [](auto& c) -> auto& { return c.dataflow.ray_batch; }),
      [](Config & c) -> auto& { return c.dataflow.ray_batch_at; }));
}

}  // namespace raycross::config_keys
