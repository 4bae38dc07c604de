#include "cli/run_stats.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "architecture/block_names.h"
#include "architecture/bottleneck.h"
#include "architecture/dispatch_order.h"
#include "architecture/resources.h"
#include "memory/memory_report.h"
#include "memory/record_layout.h"

namespace raycross {

using nlohmann::json;

namespace {

bool same_result(const NearestHit& a, const NearestHit& b) {
  if (a.hit != b.hit || a.object != b.object || a.face != b.face || a.hits != b.hits) return false;
  return !a.hit || std::memcmp(&a.t, &b.t, sizeof a.t) == 0;
}

json hit_json(const NearestHit& h) {
  return {{"hit", h.hit},
          {"object", h.object},
          {"face", h.face},
          {"t", h.hit ? json(h.t) : json(nullptr)},
          {"hits", h.hits}};
}

}  // namespace

Scoreboard check_against_reference(const std::vector<NearestHit>& model,
                                   const std::vector<NearestHit>& reference) {
  Scoreboard sb;
  for (std::size_t r = 0; r < model.size(); ++r) {
    ++sb.checked;
    if (same_result(model[r], reference[r])) continue;
    ++sb.mismatches;
    if (sb.first.size() < 10)
      sb.first.push_back(
          {{"ray", r}, {"model", hit_json(model[r])}, {"reference", hit_json(reference[r])}});
  }
  return sb;
}

namespace {

// A lane block the plan builds, with its FIFO out (job_fifo, in front of the first, is in every
// lane).
struct LaneBlock {
  const char* name;        // in lanes[] ("mtr2")
  const char* summed_key;  // in blocks (block_names.h)
  BlockStats LaneMeasurements::*stats;
  const char* fifo_out;
  int LaneMeasurements::*fifo_out_high_water;
};

std::vector<LaneBlock> lane_blocks(const ElaborationPlan& plan) {
  std::vector<LaneBlock> out;
  if (plan.mtr2)
    out.push_back({"mtr2", block_names::kLaneMtr2, &LaneMeasurements::mtr2, "matrix_fifo",
                   &LaneMeasurements::matrix_fifo_high_water});
  if (plan.to != ToForm::none)
    out.push_back({"to", block_names::kLaneTo, &LaneMeasurements::to, "local_ray_fifo",
                   &LaneMeasurements::local_ray_fifo_high_water});
  out.push_back({"cr", block_names::kLaneCr, &LaneMeasurements::cr, "result_fifo",
                 &LaneMeasurements::result_fifo_high_water});
  return out;
}

}  // namespace

json collect_stats(const Measurements& m, const ModelContext& ctx, const Config& config,
                   const Scene& scene, const Scoreboard& sb, const std::string& config_path,
                   const std::string& scene_path) {
  const RayOutcomes& out = m.outcomes;
  const Cycles cycles = out.last_cycle;
  const BlockTiming& timing = ctx.timing;
  const ElaborationPlan& plan = ctx.plan;
  json j;
  j["raycross_version"] = RAYCROSS_VERSION;
  j["engine"] = m.engine;
  j["config_file"] = config_path;
  j["scene_file"] = scene_path;
  j["cycles"] = cycles;
  j["rays"] = scene.rays.size();
  j["objects"] = scene.objects.size();
  j["kpr"] = config.kpr;
  j["lanes_built"] = plan.lanes;
  j["groups"] = m.groups;
  j["cycles_per_ray"] = scene.rays.empty()
                            ? 0.0
                            : static_cast<double>(cycles) / static_cast<double>(scene.rays.size());

  std::uint64_t rays_hit = 0, objects_crossed = 0, inside = 0;
  for (const NearestHit& h : out.results) {
    rays_hit += h.hit ? 1 : 0;
    objects_crossed += h.hits;
    inside += h.inside;
  }
  j["rays_hit"] = rays_hit;
  j["objects_crossed"] = objects_crossed;
  j["inside"] = inside;

  json t;
  t["p0bl"] = BlockTiming::p0bl(timing.plane);
  json units = json::object();
  for (Stage st : kStages) {
    const StageCycles& u = timing.units(st);
    units[stage_name(st)] = {{"mul", u.mul}, {"add", u.add}, {"div", u.div}, {"cmp", u.cmp}};
  }
  t["units"] = units;
  t["mtr2_compute"] = timing.mtr2_compute();
  t["to"] = timing.to_latency();
  t["cr_face"] = timing.cr_face();
  t["comparator_tree"] = timing.tree_latency();
  json per_proto = json::object();
  for (const Prototype& p : scene.prototypes) {
    const auto f = static_cast<std::uint32_t>(p.faces.size());
    per_proto[p.name] = {
        {"faces", f}, {"cr_latency", timing.cr_latency(f)}, {"cr_interval", timing.cr_interval(f)}};
  }
  t["prototypes"] = per_proto;
  j["block_timing"] = t;

  json blocks;
  const RomStats& rs = m.rom;
  if (plan.rom)
    blocks[block_names::kRom] = {
        {"reads", rs.reads},
        {"port_cycles_used", rs.port_cycles_used},
        {"utilisation", cycles ? static_cast<double>(rs.port_cycles_used) /
                                     (static_cast<double>(cycles) *
                                      (config.rom.ports ? config.rom.ports
                                                        : timing.rom_reads_per_object * plan.lanes))
                               : 0.0},
        {"wait_cycles", rs.wait_cycles},
        {"max_wait", rs.max_wait}};
  blocks[block_names::kDistributor] = m.distributor.to_json(cycles);
  blocks[block_names::kComparator] = m.comparator.to_json(cycles);

  const std::vector<LaneBlock> built = lane_blocks(plan);
  std::vector<BlockStats> totals(built.size());
  std::vector<int> high_waters(built.size(), 0);
  int job_high_water = 0;
  json lanes = json::array();
  std::vector<std::uint64_t> lane_work;  // each lane's busiest block's busy cycles
  for (std::size_t i = 0; i < m.lanes.size(); ++i) {
    const LaneMeasurements& lane = m.lanes[i];
    job_high_water = std::max(job_high_water, lane.job_fifo_high_water);
    std::uint64_t busiest = 0;
    json l = {{"lane", i}};
    json hw = {{"job_fifo", lane.job_fifo_high_water}};
    for (std::size_t b = 0; b < built.size(); ++b) {
      const BlockStats& stats = lane.*built[b].stats;
      totals[b].add(stats);
      high_waters[b] = std::max(high_waters[b], lane.*built[b].fifo_out_high_water);
      busiest = std::max(busiest, stats.busy);
      l[built[b].name] = stats.to_json(cycles);
      hw[built[b].fifo_out] = lane.*built[b].fifo_out_high_water;
    }
    lane_work.push_back(busiest);
    l["utilisation"] = cycles ? static_cast<double>(busiest) / cycles : 0.0;
    l["fifo_high_water"] = hw;
    lanes.push_back(l);
  }
  // Summed over lanes: utilisation is then the mean lane utilisation of the block.
  const Cycles lane_cycles = cycles * static_cast<Cycles>(plan.lanes);
  json high_water = {{"job_fifo", job_high_water}};
  for (std::size_t b = 0; b < built.size(); ++b) {
    blocks[built[b].summed_key] = totals[b].to_json(lane_cycles);
    high_water[built[b].fifo_out] = high_waters[b];
  }
  j["blocks"] = blocks;
  j["lanes"] = lanes;
  j["fifos"] = {{"depth", config.fifo_depth}, {"high_water", high_water}};
  json elided = json::array();
  std::vector<Elision> elisions = plan.elided;
  for (const Elision& e : record_elisions(config, plan)) elisions.push_back(e);
  for (const Elision& e : elisions)
    elided.push_back({{"block", e.block}, {"rule", e.rule}, {"reason", e.reason}});
  j["elaboration"] = {{"pruned", plan.pruned},
                      {"lanes", plan.lanes},
                      {"to", plan.to == ToForm::rotate      ? "rotate"
                             : plan.to == ToForm::translate ? "translate"
                                                            : "none"}};
  j["elided"] = elided;
  j["resources"] = resources_json(config, plan, scene, ctx.prototype_counts);
  const std::uint64_t passes = DispatchOrder(config, scene.rays.size(), m.groups).passes();
  j["memory"] =
      memory_report(config, scene, ctx.record, passes, m.fetch, cycles, ctx.prototype_counts);
  {
    // Reading the records from memory costs energy in either architecture alike.
    const double dram = j["memory"]["energy_pj"].get<double>();
    const double rays = scene.rays.empty() ? 1.0 : static_cast<double>(scene.rays.size());
    for (const char* side : {"built", "full"}) {
      json& r = j["resources"][side];
      r["dram_energy_pj"] = dram;
      r["energy_pj"] = r["energy_pj"].get<double>() + dram;
      r["energy_per_ray_pj"] = r["energy_per_ray_pj"].get<double>() + dram / rays;
    }
  }
  // Absolute figures at the configured clock; power is the dynamic power the energy model gives.
  const double time_per_ray_ns = j["cycles_per_ray"].get<double>() * config.clock_period_ns;
  const double rays_per_second = time_per_ray_ns > 0.0 ? 1e9 / time_per_ray_ns : 0.0;
  j["time_per_ray_ns"] = time_per_ray_ns;
  j["rays_per_second"] = rays_per_second;
  j["power_w"] =
      j["resources"]["built"]["energy_per_ray_pj"].get<double>() * 1e-12 * rays_per_second;
  std::vector<ResourceBound> bounds = resource_bounds(config, scene, timing, ctx.prototype_counts);
  for (const ResourceBound& b : memory_bounds(config, m.fetch.requests)) bounds.push_back(b);
  const std::vector<ResourceBound> limits = limiting_set(bounds);
  const ResourceBound& limit = limits.front();
  const auto share = [cycles](Cycles c) {
    return cycles ? static_cast<double>(c) / static_cast<double>(cycles) : 0.0;
  };
  json bound_list = json::array(), limiting_list = json::array();
  for (const ResourceBound& r : bounds)
    bound_list.push_back({{"resource", r.resource},
                          {"block", r.block},
                          {"cycles", r.cycles},
                          {"utilisation", share(r.cycles)}});
  for (const ResourceBound& r : limits) limiting_list.push_back(r.resource);
  j["bottleneck"] = {{"block", limit.resource},      {"stats_key", limit.block},
                     {"bound_cycles", limit.cycles}, {"utilisation", share(limit.cycles)},
                     {"limiting", limiting_list},    {"bounds", bound_list}};
  const LaneImbalance imbalance = lane_imbalance(lane_work);
  j["lane_imbalance"] = {{"busiest_lane", imbalance.busiest_lane},
                         {"busiest_cycles", imbalance.busiest},
                         {"mean_cycles", imbalance.mean},
                         {"ratio", imbalance.ratio}};
  j["scene_seed"] = scene.generator_seed ? json(*scene.generator_seed) : json(nullptr);
  j["scoreboard"] = {
      {"checked", sb.checked}, {"mismatches", sb.mismatches}, {"first_mismatches", sb.first}};
  j["config"] = config_to_json(config);
  return j;
}

void add_derived_figures(json& stats) {
  const double cycles_per_ray = stats["cycles_per_ray"].get<double>();
  const double time_per_ray_ns = stats["time_per_ray_ns"].get<double>();
  const json& built = stats["resources"]["built"];
  const double energy_per_ray_pj = built["energy_per_ray_pj"].get<double>();
  // Per ray, like the figures they combine, so scenes of different sizes compare.
  stats["cycles_x_area"] = cycles_per_ray * built["area_um2"].get<double>();
  stats["energy_x_delay"] = energy_per_ray_pj * time_per_ray_ns;
  // 0 without rays, as rays_per_second is: nothing was traced, at no energy.
  stats["rays_per_joule"] = energy_per_ray_pj > 0.0 ? 1e12 / energy_per_ray_pj : 0.0;
  const json& error = stats["error"];
  const bool compared = error.contains("total") && error["total"]["rays"].get<std::uint64_t>() > 0;
  stats["hit_disagree_rate"] = compared ? error["total"]["hit_disagree"]["rate"] : json(nullptr);
}

}  // namespace raycross
