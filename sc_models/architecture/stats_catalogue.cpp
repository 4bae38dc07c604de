#include "architecture/stats_catalogue.h"

#include <regex>
#include <sstream>

#include "architecture/block_names.h"

namespace raycross {

namespace {

std::vector<StatDescription> make_catalogue() {
  std::vector<StatDescription> c;
  const auto add = [&c](std::string pattern, std::string unit, std::string meaning,
                        bool sometimes = false) {
    c.push_back({std::move(pattern), std::move(unit), std::move(meaning), sometimes});
  };
  add("raycross_version", "", "the version of raycross that wrote the file");
  add("engine", "",
      "threads (the SystemC model) or fast (the same model as exact recurrences: "
      "same cycles), as sim.engine chose");
  add("config_file", "", "the configuration file as given");
  add("scene_file", "", "the scene file as given");
  add("config.file", "",
      "the configuration file, in the resolved configuration (`config`: "
      "every key of docs/configuration.md)");
  add("scene_seed", "", "the generator's seed, or null when the scene lists its objects");
  add("rays", "count", "rays traced");
  add("objects", "count", "objects K_ob");
  add("kpr", "lanes", "lanes configured (kpr)");
  add("lanes_built", "lanes", "lanes elaborated: kpr, or K_ob when the scene has fewer objects");
  add("groups", "count", "groups K_gr = ceil(K_ob / kpr), from D1");
  add("cycles", "cycles", "simulated cycles for all rays");
  add("cycles_per_ray", "cycles", "cycles / rays");
  add("time_per_ray_ns", "ns", "cycles_per_ray x clock_period_ns");
  add("rays_per_second", "1/s", "1e9 / time_per_ray_ns");
  add("power_w", "W",
      "dynamic power: the built architecture's energy_per_ray_pj x 1e-12 x rays_per_second");
  add("cycles_x_area", "cycles x um^2",
      "cycles_per_ray x resources.built.area_um2: the area-time product per ray, whatever the "
      "clock (lower is better)");
  add("energy_x_delay", "pJ x ns",
      "resources.built.energy_per_ray_pj x time_per_ray_ns: the energy-delay product per ray "
      "(lower is better)");
  add("rays_per_joule", "1/J", "1e12 / resources.built.energy_per_ray_pj (0 without rays)");
  add("hit_disagree_rate", "fraction",
      "the hit-flip rate: error.total.hit_disagree.rate, the share of the compared rays whose hit "
      "or miss differs from the exact reference; null when the error report compared no ray");
  add("rays_hit", "count", "rays with a hit");
  add("objects_crossed", "count", "object crossings summed over the rays");
  add("inside", "count", "ray origins inside an object, summed over the rays");

  add("block_timing.{p0bl,cr_face,mtr2_compute,to,comparator_tree}", "cycles",
      "latencies the configuration implies: CR's plane sums, one CR face, MTR2's arithmetic "
      "after the ROM, TO, the comparator tree (docs/timing.md)");
  add("block_timing.units.{matrix,transform,plane,divider}.{mul,add,div,cmp}", "cycles",
      "unit latencies of each datapath stage, in its format");
  add("block_timing.prototypes.<name>.faces", "count", "the prototype's faces");
  add("block_timing.prototypes.<name>.{cr_latency,cr_interval}", "cycles",
      "CR's latency for one object of the prototype, and the cycles between two objects");

  // Each block's activity, under its name in the hierarchy; the lane blocks summed over lanes.
  const std::string block_keys = std::string("blocks.{") + block_names::kDistributor + "," +
                                 block_names::kComparator + "," + block_names::kLaneMtr2 + "," +
                                 block_names::kLaneTo + "," + block_names::kLaneCr + "}";
  for (const std::string& prefix : {block_keys, std::string("lanes[].{mtr2,to,cr}")}) {
    add(prefix + ".busy", "cycles", "cycles the block works");
    add(prefix + ".stall_in", "cycles", "cycles the block waits for input");
    add(prefix + ".stall_out", "cycles",
        "cycles the block holds a finished item the next block cannot take");
    add(prefix + ".wait_rom", "cycles",
        "cycles the block holds an object while waiting for a shared ROM port (neither busy nor "
        "stall_in)");
    add(prefix + ".items", "count", "objects or groups the block handled");
    add(prefix + ".utilisation", "fraction",
        "busy / cycles (the lane blocks: the mean over lanes)");
  }
  const std::string rom = std::string("blocks.") + block_names::kRom;
  add(rom + ".reads", "count", "sin/cos reads");
  add(rom + ".port_cycles_used", "port-cycles", "port-cycles granted to reads");
  add(rom + ".wait_cycles", "cycles", "cycles requests waited for a port, summed");
  add(rom + ".max_wait", "cycles", "the longest any request waited for a port");
  add(rom + ".utilisation", "fraction", "port-cycles used / (ports x cycles)");
  add("lanes[].lane", "", "the lane's index");
  add("lanes[].utilisation", "fraction", "its busiest block's busy / cycles");
  add("lanes[].fifo_high_water.{job_fifo,matrix_fifo,local_ray_fifo,result_fifo}", "items",
      "the most items each FIFO of the lane held (only the FIFOs the lane has)");
  add("fifos.depth", "items", "fifo.depth");
  add("fifos.high_water.{job_fifo,matrix_fifo,local_ray_fifo,result_fifo}", "items",
      "the most items a FIFO of that kind held, over the lanes");

  add("bottleneck.limiting", "",
      "every resource whose lower bound is within 1% of the largest, largest first");
  add("bottleneck.block", "", "the first limiting resource");
  add("bottleneck.stats_key", "", "its key in blocks");
  add("bottleneck.bound_cycles", "cycles", "its lower bound on the run's cycles");
  add("bottleneck.utilisation", "fraction", "bound_cycles / cycles");
  add("bottleneck.bounds[].resource", "", "a resource");
  add("bottleneck.bounds[].block", "", "its key in blocks");
  add("bottleneck.bounds[].cycles", "cycles", "its lower bound on the run's cycles");
  add("bottleneck.bounds[].utilisation", "fraction", "that bound / cycles");
  add("lane_imbalance.busiest_lane", "", "the lane whose busiest block works the most");
  add("lane_imbalance.{busiest_cycles,mean_cycles}", "cycles",
      "that lane's work and the mean lane's (a lane's work: its busiest block's busy cycles)");
  add("lane_imbalance.ratio", "", "busiest / mean; 1 is balanced");

  add("scoreboard.checked", "count", "rays compared with the reference model");
  add("scoreboard.mismatches", "count", "rays that differ from it");
  add("scoreboard.first_mismatches", "", "the first differing rays (empty when none differ)");
  add("scoreboard.first_mismatches[].ray", "", "a differing ray's index", true);
  add("scoreboard.first_mismatches[].{model,reference}.{hit,object,face,t,hits}", "",
      "that ray's result from the model and from the reference model (as results.csv)", true);

  add("elaboration.pruned", "", "true when only what the scene uses is built");
  add("elaboration.lanes", "lanes", "lanes built");
  add("elaboration.to", "", "TO's form: rotate, translate or none");
  add("elided", "", "the blocks not built: empty when the whole architecture is");
  add("elided[].block", "", "a block the scene does not need, by its name in the hierarchy");
  add("elided[].{rule,reason}", "", "the rule that removed it and why (docs/elaboration.md)");

  const std::string side = "resources.{built,full}";
  add("resources.format", "", "the datapath's format name");
  add(side + ".lanes", "lanes", "lanes of the elaborated (built) and the full architecture");
  add(side + ".{multipliers,adders,dividers,comparators}", "count", "operators");
  add(side + ".by_stage.{matrix,transform,plane,divider}.{mul,add,div,cmp}", "count",
      "operators per datapath stage");
  add(side + ".{rom_bits,face_memory_bits,fifo_bits,register_bits}", "bits",
      "ROM, face memory, FIFO and register bits (pipeline and divider stage registers included)");
  add(side + ".buffer_bits", "bits",
      "SRAM of the record buffer (memory.kind dram) and the ray buffer (object_stationary)");
  add(side + ".word_bits", "bits", "the widest datapath word");
  add(side + ".stage_word_bits.{matrix,transform,plane,divider}", "bits", "each stage's word");
  add(side + ".area_um2", "um^2", "area");
  add(side +
          ".area_by_block_um2.{rom,mtr2,to,cr,distributor,comparator,fifos,registers,fetch,"
          "ray_buffer}",
      "um^2", "area per block (0 for a block not built)");
  add(side + ".actions.{mul,add,div,cmp}", "count", "operations of this run");
  add(side + ".actions.by_stage.{matrix,transform,plane,divider}.{mul,add,div,cmp}", "count",
      "operations of this run per datapath stage");
  add(side + ".actions.{rom_bits_read,fifo_bits_moved}", "bits",
      "ROM bits read and FIFO bits moved in this run");
  add(side + ".energy_pj", "pJ",
      "energy of this run's operations and accesses, the memory's reads included");
  add(side + ".dram_energy_pj", "pJ", "of that, reading the records from memory");
  add(side + ".energy_per_ray_pj", "pJ", "energy_pj / rays");

  add("error.rays_sampled", "count", "rays compared with the exact reference");
  add("error.of_rays", "count", "the scene's rays");
  add("error.sampled", "", "true when fewer rays than the scene's were compared");
  add("error.datapath_format", "", "the datapath's format name");
  add("error.skipped", "", "why there is no comparison, when there is none", true);
  add("error.rotation.objects", "count", "objects whose rotation was compared");
  add("error.rotation.{orthogonality_max,matrix_error_max,sincos_error_max}", "",
      "the largest deviation of D^T D from I, of D from the exact matrix, of sin/cos from "
      "the exact values (dimensionless)");
  add("error.rotation.angle_error_max_rad", "rad", "the largest rotation angle error");
  // The datapath with exact sin/cos (its arithmetic alone), and with everything (total).
  const std::string cmp = "error.{datapath,total}";
  add(cmp + ".format", "", "the divider stage's format (t's ulps are its)");
  add(cmp + ".rays", "count", "rays compared");
  add(cmp + ".{hit_disagree,false_hits,false_misses,object_disagree,face_disagree}.count", "count",
      "rays whose hit, object or face differs from the exact reference");
  add(cmp + ".{hit_disagree,false_hits,false_misses,object_disagree,face_disagree}.of", "count",
      "rays it could differ on");
  add(cmp + ".{hit_disagree,false_hits,false_misses,object_disagree,face_disagree}.rate",
      "fraction", "count / of");
  add(cmp + ".{hit_disagree,false_hits,false_misses,object_disagree,face_disagree}.upper95",
      "fraction", "the rate's one-sided 95% Clopper-Pearson upper bound");
  add(cmp + ".{object_tie_disagree,face_tie_disagree}", "count",
      "differences decided by an exact tie");
  add(cmp + ".t_compared", "count", "rays whose t was compared");
  add(cmp + ".{t_rel_max,t_rel_rms}", "fraction", "relative error of t");
  add(cmp + ".{t_ulps_max,t_ulps_median}", "ulps", "error of t in ulps of the divider's format");
  add(cmp + ".nonfinite_t", "count", "non-finite t of a hit");
  add(cmp + ".flip_band", "fraction", "the largest exact margin at which a ray flipped");
  add(cmp + ".margin_bins[].{lo,hi}", "fraction", "a bin's exact-margin edges");
  add(cmp + ".margin_bins[].{rays,flips}", "count", "rays in the bin, and those that flipped");
  add(cmp + ".margin_bins[].rate", "fraction", "flips / rays");

  add("trace", "", "null when the run is not traced");
  add("trace.file", "", "the VCD written", true);
  add("trace.clock_period_ps", "ps", "one cycle on the VCD's time axis", true);
  add("trace.{start_cycle,end_cycle}", "cycles", "the window recorded (end 0: to the end)", true);
  add("trace.recorded", "", "true when the window holds part of the run", true);
  add("trace.last_timestamp_ps", "ps", "the VCD's last time stamp", true);
  add("trace.{lanes,lanes_not_built}", "", "the lanes traced, and those asked for but not built",
      true);
  add("trace.warnings", "", "what the trace could not do as asked", true);

  add("memory.kind", "", "memory.kind: ideal or dram");
  add("memory.geometry", "", "memory.geometry: instanced or owned");
  add("memory.record_bytes", "bytes", "an object's record, the mean over the objects");
  add("memory.record_bytes_max", "bytes", "the largest record");
  add("memory.record_bits.{position,angles,prototype,planes_per_face}", "bits",
      "the record's fields (0 where the elaboration needs none)");
  add("memory.record_bits.angles_as_rom_index", "", "true when the angles are ROM indices");
  add("memory.passes", "count", "passes over the records: rays, or ray batches");
  add("memory.bytes_per_pass", "bytes", "the records of every object, back to back");
  add("memory.requests", "count", "burst requests the fetch unit issued (0 with ideal memory)");
  add("memory.bytes_read", "bytes",
      "bytes read from memory: requests x burst (ideal memory: the records' bytes)");
  add("memory.bytes_per_ray", "bytes", "bytes_read / rays");
  add("memory.bandwidth_bytes_per_cycle", "bytes per cycle",
      "the memory's peak bandwidth (null with ideal memory)");
  add("memory.bandwidth_utilisation", "fraction", "bytes_read / (bandwidth x cycles)");
  add("memory.gigabytes_per_second", "GB/s", "bytes_read over the run's time at the clock");
  add("memory.stall_cycles", "cycles", "cycles the distributor waited for a record");
  add("memory.energy_pj", "pJ", "bytes_read x 8 x cost.dram_bit.energy_pj (dram only)");
  add("pictures", "", "null when the scene has no camera");
  add("pictures.{width,height}", "pixels", "the camera's pictures' size");
  add("pictures.files", "", "the pictures written into --out");
  add("pictures.depth_range", "", "[t_min, t_max] that depth.png spans, null without a hit");
  add("pictures.error.rays_compared", "count",
      "rays error.png compares with the exact reference (a reduced format only)", true);
  add("pictures.error.{false_hits,false_misses,object_differs,face_differs,tie_differs}", "count",
      "rays error.png colours by kind (docs/format.md, Pictures)", true);
  add("wall_seconds", "s",
      "the whole run up to writing its outputs: loading, simulation (the reference model beside "
      "it), error report");
  add("scene_load_seconds", "s",
      "loading the scene; 0 when a sweep loaded it once for the points sharing it");
  add("simulation_seconds", "s", "building the model and simulating");
  add("reference_seconds", "s",
      "the reference model, on a second thread beside the simulation (after it when the datapath "
      "uses SystemC's fixed-point types)");
  add("error_seconds", "s", "the error report against the exact reference");
  return c;
}

// `{a,b}` -> (a|b), `<name>` -> one segment, the rest literal.
std::regex pattern_regex(const std::string& pattern) {
  std::string re;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const char ch = pattern[i];
    if (ch == '{') {
      re += "(?:";
    } else if (ch == '}') {
      re += ")";
    } else if (ch == ',') {
      re += "|";
    } else if (ch == '<') {
      re += "[^.]+";
      i = pattern.find('>', i);
    } else {
      if (std::string("\\^$.|?*+()[]").find(ch) != std::string::npos) re += '\\';
      re += ch;
    }
  }
  return std::regex(re);
}

}  // namespace

const std::vector<StatDescription>& stats_catalogue() {
  static const std::vector<StatDescription> catalogue = make_catalogue();
  return catalogue;
}

const StatDescription* describe_stat(const std::string& path) {
  static const std::vector<std::regex> patterns = [] {
    std::vector<std::regex> out;
    for (const StatDescription& d : stats_catalogue()) out.push_back(pattern_regex(d.pattern));
    return out;
  }();
  for (std::size_t i = 0; i < patterns.size(); ++i)
    if (std::regex_match(path, patterns[i])) return &stats_catalogue()[i];
  return nullptr;
}

bool stat_pattern_matches(const std::string& pattern, const std::string& path) {
  return std::regex_match(path, pattern_regex(pattern));
}

std::string stats_reference_markdown() {
  std::ostringstream o;
  o << "| key | unit | meaning |\n|---|---|---|\n";
  for (const StatDescription& d : stats_catalogue())
    o << "| `" << d.pattern << "` | " << d.unit << " | " << d.meaning
      << (d.sometimes ? " (only in some runs)" : "") << " |\n";
  return o.str();
}

}  // namespace raycross
