#include "atomic_file.h"
#include "run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bottleneck.h"
#include "error_metrics.h"
#include "exact_reference.h"
#include "fast_engine.h"
#include "input_error.h"
#include "reference.h"
#include "resources.h"
#include "scene.h"
#include "top.h"

namespace raycross {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string format_t(double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}


}  // namespace

std::string results_csv(const std::vector<NearestHit>& results) {
  std::string out = "ray,hit,object,face,t,hits\n";
  out.reserve(out.size() + results.size() * 32);
  for (std::size_t r = 0; r < results.size(); ++r) {
    const NearestHit& h = results[r];
    out += std::to_string(r) + ',' + (h.hit ? "1" : "0") + ',' + std::to_string(h.object) + ',' +
           std::to_string(h.face) + ',' + (h.hit ? format_t(h.t) : "") + ',' +
           std::to_string(h.hits) + '\n';
  }
  return out;
}

namespace {

bool same_result(const NearestHit& a, const NearestHit& b) {
  if (a.hit != b.hit || a.object != b.object || a.face != b.face || a.hits != b.hits)
    return false;
  return !a.hit || std::memcmp(&a.t, &b.t, sizeof a.t) == 0;
}

json hit_json(const NearestHit& h) {
  return {{"hit", h.hit}, {"object", h.object}, {"face", h.face},
          {"t", h.hit ? json(h.t) : json(nullptr)}, {"hits", h.hits}};
}

struct Scoreboard {
  std::size_t checked = 0;
  std::size_t mismatches = 0;
  json first = json::array();
};

Scoreboard check(const std::vector<NearestHit>& model, const std::vector<NearestHit>& reference) {
  Scoreboard sb;
  for (std::size_t r = 0; r < model.size(); ++r) {
    ++sb.checked;
    if (same_result(model[r], reference[r])) continue;
    ++sb.mismatches;
    if (sb.first.size() < 10)
      sb.first.push_back({{"ray", r}, {"model", hit_json(model[r])},
                          {"reference", hit_json(reference[r])}});
  }
  return sb;
}

struct LaneTotals {
  BlockStats mtr2, to, cr;
  int job_hw = 0, matrix_hw = 0, local_hw = 0, result_hw = 0;
};

json collect_stats(const Measurements& m, const ModelContext& ctx, const Config& config,
                   const Scene& scene, const Scoreboard& sb, double sim_seconds,
                   double wall_seconds, const std::string& config_path,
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
  j["cycles_per_ray"] =
      scene.rays.empty() ? 0.0 : static_cast<double>(cycles) / static_cast<double>(scene.rays.size());
  j["wall_seconds"] = wall_seconds;
  j["simulation_seconds"] = sim_seconds;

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
    per_proto[p.name] = {{"faces", f},
                         {"cr_latency", timing.cr_latency(f)},
                         {"cr_interval", timing.cr_interval(f)}};
  }
  t["prototypes"] = per_proto;
  j["block_timing"] = t;

  json blocks;
  const RomStats& rs = m.rom;
  if (plan.rom) blocks["top.rom"] = {
      {"reads", rs.reads},
      {"port_cycles_used", rs.port_cycles_used},
      {"utilisation", cycles ? static_cast<double>(rs.port_cycles_used) /
                                   (static_cast<double>(cycles) *
                                    (config.rom.ports ? config.rom.ports
                                                      : timing.rom_reads_per_object * plan.lanes))
                             : 0.0},
      {"wait_cycles", rs.wait_cycles},
      {"max_wait", rs.max_wait}};
  blocks["top.cross.distributor"] = m.distributor.to_json(cycles);
  blocks["top.cross.comparator"] = m.comparator.to_json(cycles);

  LaneTotals totals;
  json lanes = json::array();
  for (std::size_t i = 0; i < m.lanes.size(); ++i) {
    const LaneMeasurements& lane = m.lanes[i];
    totals.mtr2.add(lane.mtr2);
    totals.to.add(lane.to);
    totals.cr.add(lane.cr);
    totals.job_hw = std::max(totals.job_hw, lane.job_fifo_high_water);
    totals.matrix_hw = std::max(totals.matrix_hw, lane.matrix_fifo_high_water);
    totals.local_hw = std::max(totals.local_hw, lane.local_ray_fifo_high_water);
    totals.result_hw = std::max(totals.result_hw, lane.result_fifo_high_water);
    const std::uint64_t busiest = std::max({lane.mtr2.busy, lane.to.busy, lane.cr.busy});
    // Only the blocks and FIFOs the lane has.
    json l = {{"lane", i}, {"utilisation", cycles ? static_cast<double>(busiest) / cycles : 0.0}};
    json hw = {{"job_fifo", lane.job_fifo_high_water}};
    if (plan.mtr2) {
      l["mtr2"] = lane.mtr2.to_json(cycles);
      hw["matrix_fifo"] = lane.matrix_fifo_high_water;
    }
    if (plan.to != ToForm::none) {
      l["to"] = lane.to.to_json(cycles);
      hw["local_ray_fifo"] = lane.local_ray_fifo_high_water;
    }
    l["cr"] = lane.cr.to_json(cycles);
    hw["result_fifo"] = lane.result_fifo_high_water;
    l["fifo_high_water"] = hw;
    lanes.push_back(l);
  }
  // Summed over lanes: utilisation is then the mean lane utilisation of the block.
  const Cycles lane_cycles = cycles * static_cast<Cycles>(plan.lanes);
  json high_water = {{"job_fifo", totals.job_hw}};
  if (plan.mtr2) {
    blocks["top.cross.lane_*.mtr2"] = totals.mtr2.to_json(lane_cycles);
    high_water["matrix_fifo"] = totals.matrix_hw;
  }
  if (plan.to != ToForm::none) {
    blocks["top.cross.lane_*.to"] = totals.to.to_json(lane_cycles);
    high_water["local_ray_fifo"] = totals.local_hw;
  }
  blocks["top.cross.lane_*.cr"] = totals.cr.to_json(lane_cycles);
  high_water["result_fifo"] = totals.result_hw;
  j["blocks"] = blocks;
  j["lanes"] = lanes;
  j["fifos"] = {{"depth", config.fifo_depth}, {"high_water", high_water}};
  json elided = json::array();
  for (const Elision& e : plan.elided)
    elided.push_back({{"block", e.block}, {"rule", e.rule}, {"reason", e.reason}});
  j["elaboration"] = {{"pruned", plan.pruned},
                      {"lanes", plan.lanes},
                      {"to", plan.to == ToForm::rotate      ? "rotate"
                             : plan.to == ToForm::translate ? "translate"
                                                            : "none"}};
  j["elided"] = elided;
  j["resources"] = resources_json(config, plan, scene);
  const std::vector<ResourceBound> bounds = resource_bounds(config, scene, timing);
  const ResourceBound& limit = limiting(bounds);
  json bound_list = json::array();
  for (const ResourceBound& r : bounds)
    bound_list.push_back({{"resource", r.resource}, {"block", r.block}, {"cycles", r.cycles},
                          {"utilisation", cycles ? static_cast<double>(r.cycles) / cycles : 0.0}});
  j["bottleneck"] = {{"block", limit.resource},
                     {"stats_key", limit.block},
                     {"bound_cycles", limit.cycles},
                     {"utilisation", cycles ? static_cast<double>(limit.cycles) / cycles : 0.0},
                     {"bounds", bound_list}};
  j["scene_seed"] = scene.generator_seed ? json(*scene.generator_seed) : json(nullptr);
  j["scoreboard"] = {{"checked", sb.checked}, {"mismatches", sb.mismatches},
                     {"first_mismatches", sb.first}};
  j["config"] = config_to_json(config);
  return j;
}

// The model's results against the exact reference on an evenly spaced sample of the rays, with
// the ROM's own sin/cos (the datapath's error) and with high-precision ones (the total error).
json error_report(const Config& config, const Scene& scene, const std::vector<PoseSinCos>& lookups,
                  const std::vector<NearestHit>& model) {
  const std::uint64_t rays = scene.rays.size(), objects = scene.objects.size();
  std::uint64_t sample = std::min<std::uint64_t>(rays, static_cast<std::uint64_t>(config.error.rays));
  if (objects > 0) sample = std::min<std::uint64_t>(sample, config.error.max_pairs / objects);
  json j = {{"rays_sampled", sample}, {"of_rays", rays}, {"datapath_format", config.format_name()}};
  if (config.error.rays > 0) {
    // The rotation stage alone, over up to max_pairs objects (no rays needed).
    const Datapath d = datapath(config);
    j["rotation"] = rotation_metrics(d.matrix, scene, lookups, config.error.max_pairs).to_json();
  }
  if (sample == 0) {
    j["skipped"] = config.error.rays == 0 ? "error.rays is 0"
                                          : "rays x objects exceeds error.max_pairs for one ray";
    return j;
  }
  const ExactReference datapath_exact(scene, lookups);
  const ExactReference total_exact(scene);
  // t is held in the divider stage's format: its ulps.
  ErrorMetrics datapath(config.format(Stage::divider)), total(config.format(Stage::divider));
  for (std::uint64_t i = 0; i < sample; ++i) {
    const std::size_t r = static_cast<std::size_t>(i * rays / sample);
    datapath.add(model[r], datapath_exact.trace(scene.rays[r]));
    total.add(model[r], total_exact.trace(scene.rays[r]));
  }
  j["datapath"] = datapath.to_json();  // ROM values taken as exact: the arithmetic's error
  j["total"] = total.to_json();        // against exact sin/cos: arithmetic and ROM together
  return j;
}

void print_summary(std::ostream& out, const json& s, const RunOptions& o, const fs::path& dir,
                   const std::string& vcd) {
  const auto pct = [](double x) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(1) << 100.0 * x << "%";
    return os.str();
  };
  out << "raycross run: " << o.scene_path << " on " << o.config_path << "\n";
  out << "  rays " << s["rays"] << ", objects " << s["objects"] << ", kpr " << s["kpr"]
      << ", groups " << s["groups"] << "\n";
  out << "  cycles " << s["cycles"] << " (" << std::fixed << std::setprecision(1)
      << s["cycles_per_ray"].get<double>() << " per ray)\n";
  out << "  rays hit " << s["rays_hit"] << ", objects crossed " << s["objects_crossed"]
      << ", origin inside " << s["inside"] << "\n";
  const json& b = s["blocks"];
  // An elided block is named as such rather than shown idle.
  const auto busy = [&](const char* key) {
    return b.contains(key) ? pct(b[key]["utilisation"].get<double>()) : std::string("not built");
  };
  out << "  busy: distributor " << busy("top.cross.distributor") << ", lane MTR2 "
      << busy("top.cross.lane_*.mtr2") << ", TO " << busy("top.cross.lane_*.to") << ", CR "
      << busy("top.cross.lane_*.cr") << ", comparator " << busy("top.cross.comparator")
      << ", ROM ports " << busy("top.rom") << "\n";
  const json& res = s["resources"];
  out << "  built: " << res["built"]["lanes"] << " lanes, " << s["elided"].size()
      << " elisions; area " << std::setprecision(3) << res["built"]["area_um2"].get<double>() / 1e6
      << " mm^2 (full " << res["full"]["area_um2"].get<double>() / 1e6 << "), energy "
      << std::setprecision(1) << res["built"]["energy_per_ray_pj"].get<double>() / 1e3
      << " nJ per ray (full " << res["full"]["energy_per_ray_pj"].get<double>() / 1e3 << ")\n";
  const json& er = s["error"];
  if (er.contains("total")) {
    const json& t = er["total"];
    out << "  error vs exact (" << er["rays_sampled"] << " rays, "
        << er["datapath_format"].get<std::string>()
        << "): hits disagree " << t["hit_disagree"]["count"] << " (95% bound "
        << pct(t["hit_disagree"]["upper95"].get<double>()) << "), objects "
        << t["object_disagree"]["count"] << ", faces " << t["face_disagree"]["count"]
        << ", t_rel_max " << std::scientific << std::setprecision(2)
        << (t["t_rel_max"].is_number() ? t["t_rel_max"].get<double>() : 0.0) << std::fixed
        << "\n";
  }
  const json& bn = s["bottleneck"];
  out << "  bottleneck: " << bn["block"].get<std::string>() << " (its bound is "
      << pct(bn["utilisation"].get<double>()) << " of the cycles)\n";
  out << "  scoreboard: " << s["scoreboard"]["checked"] << " rays checked, "
      << s["scoreboard"]["mismatches"] << " mismatches against the reference model\n";
  out << "  wall " << std::setprecision(3) << s["wall_seconds"].get<double>() << " s\n";
  out << "  wrote " << (dir / "results.csv").string() << ", " << (dir / "stats.json").string();
  if (!vcd.empty()) out << ", " << vcd;
  out << "\n";
}

}  // namespace

int run_command(const RunOptions& o, std::ostream& out, std::ostream& err) {
  const auto wall_start = std::chrono::steady_clock::now();
  Config config;
  Scene scene;
  double load_seconds = 0.0;
  try {
    std::vector<ConfigOverride> overrides;
    for (const std::string& s : o.overrides) overrides.push_back(parse_override(s));
    if (o.no_prune) overrides.push_back({"elaboration.prune", "false"});
    config = load_config(o.config_path, overrides);
    std::vector<KeyOverride> scene_overrides;
    for (const std::string& s : o.scene_overrides)
      scene_overrides.push_back(parse_override(s, "--scene-set"));
    const auto load_start = std::chrono::steady_clock::now();
    scene = load_scene(o.scene_path, scene_overrides);
    check_capacity(config, scene);
    load_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
  } catch (const InputError& e) {
    err << e.message() << "\n";
    return 2;
  }

  const fs::path dir(o.out_dir);
  {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
      err << "error: " << o.out_dir << ": cannot create the output directory\n";
      return 2;
    }
  }
  std::string vcd = o.vcd_path;
  if (vcd.empty() && config.trace.enabled) vcd = (dir / config.trace.file).string();

  const std::string fast_unsupported = fast_engine_unsupported(config, !vcd.empty());
  if (config.sim_engine == SimEngine::fast && !fast_unsupported.empty()) {
    err << "error: " << config.file << ": sim.engine is fast, but " << fast_unsupported << "\n";
    return 2;
  }
  const bool fast = config.sim_engine == SimEngine::fast ||
                    (config.sim_engine == SimEngine::automatic && fast_unsupported.empty());

  try {
    std::unique_ptr<Top> top;
    std::unique_ptr<SinCosRom> rom_values;
    std::unique_ptr<ModelContext> fast_ctx;
    Measurements measured;
    const auto sim_start = std::chrono::steady_clock::now();
    if (fast) {
      rom_values = std::make_unique<SinCosRom>(config.rom);
      fast_ctx = std::make_unique<ModelContext>(config, scene, *rom_values, clock_period(config));
      measured = run_fast_engine(*fast_ctx);
    } else {
      top = std::make_unique<Top>("top", config, scene, TopOptions{vcd});
      top->simulate();
      measured = top->measurements();
    }
    const double sim_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_start).count();
    const ModelContext& ctx = fast ? *fast_ctx : top->context();

    const auto ref_start = std::chrono::steady_clock::now();
    const ReferenceModel reference(scene, ctx.lookups, ctx.datapath);
    const Scoreboard sb = check(measured.outcomes.results, reference.trace_all());
    const double reference_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - ref_start).count();

    PendingFile results_file(dir / "results.csv");
    PendingFile stats_file(dir / "stats.json");
    results_file.write(results_csv(measured.outcomes.results));
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    json stats = collect_stats(measured, ctx, config, scene, sb, sim_seconds, wall,
                               o.config_path, o.scene_path);
    stats["reference_seconds"] = reference_seconds;
    const auto error_start = std::chrono::steady_clock::now();
    stats["error"] = error_report(ctx.config, scene, ctx.lookups, measured.outcomes.results);
    stats["error_seconds"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - error_start).count();
    stats["scene_load_seconds"] = load_seconds;
    stats_file.write(stats.dump(2) + "\n");
    // stats.json last: its presence means the run finished (a sweep resumes on it).
    results_file.publish();
    stats_file.publish();
    print_summary(out, stats, o, dir, vcd);
    if (o.strict && sb.mismatches > 0) {
      err << "error: " << sb.mismatches << " rays differ from the reference model (--strict)\n";
      return 3;
    }
    return 0;
  } catch (const std::exception& e) {
    std::error_code ec;
    if (!vcd.empty()) fs::remove(vcd, ec);
    err << "internal error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace raycross
