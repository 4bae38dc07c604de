// The architecture configuration (configs/*.yaml): every latency, rate, FIFO depth and structural
// choice of the model, in cycles of one clock. Parsed strictly (unknown keys, wrong types and
// out-of-range values are InputErrors with file and line), with `--set key=value` overrides
// applied before validation. Every key and its meaning is documented in configs/default.yaml.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "datapath/datapath_stage.h"
#include "datapath/divider_config.h"
#include "datapath/number_format.h"
#include "datapath/rom_config.h"
#include "util/input_error.h"
#include "util/key_override.h"

namespace raycross {

enum class CrTiming { sequential, pipelined };   // paper's CR, or one face per cycle
enum class ComparatorKind { sequential, tree };  // one result per compare, or a pipelined tree
// Which simulator evaluates the model: a SystemC process per block, the exact recurrences of
// fast_engine.h, or the fast one whenever it supports the configuration.
enum class SimEngine { automatic, threads, fast };

struct UnitLatencies {
  int mul = 3;   // M1: one multiplier
  int add = 1;   // A1: one adder
  int div = 12;  // the exact divider of t = -dev/div (the other dividers' follow from divider.*)
  int cmp = 1;   // one comparator
};

// The inherited fields are the unit latencies of arith.format (its by_format row applied).
struct LatencyConfig : UnitLatencies {
  // Per datapath format: a stage in that format uses the values the row lists.
  struct FormatRow {
    std::string format;
    int mul = 0, add = 0, div = 0, cmp = 0;  // 0: not listed
  };
  std::vector<FormatRow> by_format;
  UnitLatencies base;  // latency.mul/add/div/cmp as written, before any row
};

// One stage's format as configured: int_bits `auto` lets elaboration size the fixed word.
struct FormatChoice {
  NumberFormat format;
  bool int_bits_auto = false;
};

// The error report against the exact reference (error_metrics.h) on a sample of the rays.
struct ErrorConfig {
  int rays = 256;                   // rays compared, evenly spaced over the scene's; 0: off
  bool all_rays = false;            // `rays: all`: every ray, whatever max_pairs says
  std::uint64_t max_pairs = 20000;  // at most this many ray-object pairs (fewer rays)
};

// A lane block's timing (MTR2, TO): one object at a time or one a cycle.
struct PipelineConfig {
  bool pipelined = false;  // true: accepts one object per cycle; false: one at a time
};

struct CrConfig {
  CrTiming timing = CrTiming::sequential;
};

struct CrossConfig {
  int d1_latency = 16;         // division automaton D1: cycles to compute K_gr, once per run
  int distribution_width = 1;  // objects the distributor dispatches per cycle
  int group_overhead = 0;      // cycles the distributor spends starting each group
  int groups_in_flight = 0;    // groups dispatched but not yet resolved; 0: FIFOs alone limit
  ComparatorKind comparator = ComparatorKind::sequential;
};

struct TraceConfig {
  bool enabled = false;
  std::string file = "trace.vcd";                     // relative to the run's --out directory
  std::vector<int> lanes = {0, 1, 2, 3, 4, 5, 6, 7};  // lanes traced (those that exist)
  bool lanes_listed = false;      // given as a list: each lane was asked for by name
  std::uint64_t start_cycle = 0;  // first cycle recorded
  std::uint64_t end_cycle = 0;    // last cycle recorded; 0: until the end
};

// Where the objects' records come from (docs/memory.md). `ideal`: they are simply there when
// the distributor wants them (no fetch unit is built). `dram`: a fetch unit reads them through a
// TLM-2.0 socket from a memory of this bandwidth, latency and burst size, into an on-chip buffer
// in front of the distributor.
enum class MemoryKind { ideal, dram };
// A bandwidth (and channel count) from a named memory system.
enum class MemoryPreset { none, ddr4_3200, gddr6, hbm2e };
// Where the face planes live: on chip per prototype (`instanced`), or in every object's record
// (`owned`, the paper's database: a record grows with its faces).
enum class GeometryMode { instanced, owned };
enum class DataflowKind { ray_stationary, object_stationary };

struct MemoryConfig {
  MemoryKind kind = MemoryKind::ideal;
  MemoryPreset preset = MemoryPreset::none;
  double bandwidth = 32.0;   // bytes per cycle over all channels
  int latency = 100;         // cycles from a request to its data, on an idle channel
  int burst = 64;            // bytes one request reads
  int channels = 1;          // bursts are interleaved over channels by address
  int max_outstanding = 16;  // requests in flight
  int buffer = 4096;         // bytes of on-chip record buffer in front of the distributor
  GeometryMode geometry = GeometryMode::instanced;
  FormatKind record_format = FormatKind::fp64;  // positions, angles and owned planes as stored
  InputLocation buffer_at;  // where memory.buffer was given, for the scene's check
};

struct DataflowConfig {
  DataflowKind kind = DataflowKind::ray_stationary;
  int ray_batch = 1;  // object_stationary: rays that stream through a group while it is held
  InputLocation ray_batch_at;
};

// What the full architecture is sized for (what --no-prune builds): counters and face storage.
struct CapacityConfig {
  std::uint64_t objects = 4294967296ull;  // objects per scene (object index range)
  int faces = 4096;                       // faces of the largest prototype
  int prototypes = 65536;                 // distinct prototypes
  int line = 0;                           // line of the `capacity` key, 0 when absent
};

// Area and energy of one operator instance / one operation.
struct OperatorCost {
  double area_um2 = 0.0;
  double energy_pj = 0.0;
};

struct FormatCost {
  OperatorCost mul, add, div, cmp;
};

// The per-operator table that turns resource and action counts into area and energy. The
// defaults (cost_defaults() in config.cpp) are cited in configs/default.yaml.
struct CostConfig {
  std::vector<std::pair<std::string, FormatCost>> formats;  // by format name (fp64, ..., fixed)
  OperatorCost register_bit;                                // one flip-flop; energy per bit written
  OperatorCost memory_bit;           // one SRAM/ROM cell; energy per bit read or written
  double dram_bit_energy_pj = 20.0;  // energy per bit read from memory (memory.kind dram)
  const FormatCost* find(const std::string& format) const {
    for (const auto& [name, cost] : formats)
      if (name == format) return &cost;
    return nullptr;
  }
};

// A memory preset's figures (sources in config.cpp and docs/memory.md).
struct MemoryPresetValues {
  const char* name;
  double gigabytes_per_second;
  int channels;
};
MemoryPresetValues memory_preset_values(MemoryPreset preset);

// The built-in cost table (Horowitz, ISSCC 2014, 45 nm; see configs/default.yaml).
CostConfig cost_defaults();

struct Config {
  std::string file;               // where it came from, for messages
  int kpr = 8;                    // parallel lanes (TO + CR blocks), 1..4096
  double clock_period_ns = 1.0;   // scales the VCD time axis and the absolute figures, never cycles
  InputLocation clock_period_at;  // where it was given: the trace checks it against the scene
  SimEngine sim_engine = SimEngine::automatic;
  // arith.*: every stage's format unless arith.stages gives it its own. fixed with int_bits
  // `auto`: the full architecture has the widest word (53 bits) and elaboration derives the
  // integer bits from the scene's value range (elaboration.h).
  FormatChoice arith;
  std::array<FormatChoice, kStageCount> stages;  // resolved: arith's or the stage's own
  DividerConfig divider;                         // the divider model of CR (divider_core.h)
  ErrorConfig error;
  LatencyConfig latency;
  RomConfig rom;
  PipelineConfig mtr2;
  PipelineConfig to;
  CrConfig cr;
  CrossConfig cross;
  int fifo_depth = 2;  // every FIFO between blocks
  TraceConfig trace;
  bool prune = true;  // build only what the scene uses (elaboration.h)
  CapacityConfig capacity;
  MemoryConfig memory;
  DataflowConfig dataflow;
  CostConfig cost = cost_defaults();

  const NumberFormat& format(Stage s) const { return stages[index(s)].format; }
  bool uniform_format() const;  // every stage in arith's format
  // The format's name when uniform ("fp32"); "matrix=fp32,transform=fp32,plane=fp16,
  // divider=fp32" otherwise.
  std::string format_name() const;
  // Sets arith's format and every stage's to it.
  void set_format(const NumberFormat& f, bool int_bits_auto = false);
  // The unit latencies a stage's format has: latency.* with the row of that format.
  UnitLatencies units(Stage s) const;
};

// Config overrides are `--set key=value` (key_override.h).
using ConfigOverride = KeyOverride;

// Reads the YAML file, applies the overrides in order, validates, returns the resolved config.
Config load_config(const std::string& path, const std::vector<ConfigOverride>& overrides = {});
Config load_config_text(const std::string& yaml_text, const std::string& file,
                        const std::vector<ConfigOverride>& overrides = {});

// The resolved configuration with every key (defaults filled), as written to stats.json.
nlohmann::json config_to_json(const Config& config);

}  // namespace raycross
