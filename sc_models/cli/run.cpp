#include "cli/run.h"
#include "util/atomic_file.h"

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

#include "architecture/bottleneck.h"
#include "architecture/resources.h"
#include "engine/fast_engine.h"
#include "input/scene.h"
#include "model/top.h"
#include "picture/pictures.h"
#include "reference/error_metrics.h"
#include "reference/exact_reference.h"
#include "reference/reference.h"
#include "util/input_error.h"
#include "util/json_text.h"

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
      sb.first.push_back(
          {{"ray", r}, {"model", hit_json(model[r])}, {"reference", hit_json(reference[r])}});
  }
  return sb;
}

struct LaneTotals {
  BlockStats mtr2, to, cr;
  int job_hw = 0, matrix_hw = 0, local_hw = 0, result_hw = 0;
};

// Everything but the run's times (run_command adds those once the error check is done).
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
    blocks["top.rom"] = {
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
  std::vector<std::uint64_t> lane_work;  // each lane's busiest block's busy cycles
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
    lane_work.push_back(busiest);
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
  // Absolute figures at the configured clock; power is the dynamic power the energy model gives.
  const double time_per_ray_ns = j["cycles_per_ray"].get<double>() * config.clock_period_ns;
  const double rays_per_second = time_per_ray_ns > 0.0 ? 1e9 / time_per_ray_ns : 0.0;
  j["time_per_ray_ns"] = time_per_ray_ns;
  j["rays_per_second"] = rays_per_second;
  j["power_w"] =
      j["resources"]["built"]["energy_per_ray_pj"].get<double>() * 1e-12 * rays_per_second;
  const std::vector<ResourceBound> bounds = resource_bounds(config, scene, timing);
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
  {
    char line[160];
    std::snprintf(line, sizeof line, "  at %g ns a cycle: %.1f ns per ray, %.4g rays/s, %.3g W\n",
                  s["config"]["clock_period_ns"].get<double>(), s["time_per_ray_ns"].get<double>(),
                  s["rays_per_second"].get<double>(), s["power_w"].get<double>());
    out << line;
  }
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
  // Cycles a block holds an object but waits for ROM grants are not busy (block_stats.h):
  // shown apart, for the blocks that wait at all.
  std::string waiting;
  const std::pair<const char*, const char*> waiters[] = {{"distributor", "top.cross.distributor"},
                                                         {"lane MTR2", "top.cross.lane_*.mtr2"},
                                                         {"TO", "top.cross.lane_*.to"},
                                                         {"CR", "top.cross.lane_*.cr"},
                                                         {"comparator", "top.cross.comparator"}};
  for (const auto& [name, key] : waiters) {
    if (!b.contains(key) || !b[key].contains("wait_rom") || b[key]["wait_rom"] == 0) continue;
    // The lane blocks are summed over the lanes built.
    const double total =
        s["cycles"].get<double>() *
        (std::string(key).find('*') != std::string::npos ? s["lanes_built"].get<double>() : 1.0);
    const double share = b[key]["wait_rom"].get<double>() / total;
    waiting += std::string(waiting.empty() ? "" : ", ") + name + " " +
               (share < 0.0005 ? std::string("<0.1%") : pct(share));  // not shown as none
  }
  if (!waiting.empty()) out << "  waiting for ROM grants: " << waiting << "\n";
  const json& res = s["resources"];
  out << "  built: " << res["built"]["lanes"] << " lanes, " << s["elided"].size()
      << " elisions; area " << std::setprecision(3) << res["built"]["area_um2"].get<double>() / 1e6
      << " mm^2 (full " << res["full"]["area_um2"].get<double>() / 1e6 << "), energy "
      << std::setprecision(1) << res["built"]["energy_per_ray_pj"].get<double>() / 1e3
      << " nJ per ray (full " << res["full"]["energy_per_ray_pj"].get<double>() / 1e3 << ")\n";
  {
    const json& area = res["built"]["area_by_block_um2"];
    const std::pair<const char*, const char*> parts[] = {{"ROM", "rom"},
                                                         {"MTR2", "mtr2"},
                                                         {"TO", "to"},
                                                         {"CR", "cr"},
                                                         {"distributor", "distributor"},
                                                         {"comparator", "comparator"},
                                                         {"FIFOs", "fifos"},
                                                         {"registers", "registers"}};
    out << "  area by block (mm^2):" << std::setprecision(3);
    const char* sep = " ";
    for (const auto& [name, key] : parts) {
      out << sep << name << " " << area[key].get<double>() / 1e6;
      sep = ", ";
    }
    out << "\n";
  }
  const json& er = s["error"];
  if (er.contains("total")) {
    const json& t = er["total"];
    out << "  error vs exact (" << er["rays_sampled"] << " of " << er["of_rays"] << " rays, "
        << (er["sampled"].get<bool>() ? "a sample, " : "")
        << er["datapath_format"].get<std::string>() << "): hits disagree "
        << t["hit_disagree"]["count"] << " (95% bound "
        << pct(t["hit_disagree"]["upper95"].get<double>()) << "), objects "
        << t["object_disagree"]["count"] << ", faces " << t["face_disagree"]["count"]
        << ", t_rel_max " << std::scientific << std::setprecision(2)
        << (t["t_rel_max"].is_number() ? t["t_rel_max"].get<double>() : 0.0) << std::fixed << "\n";
  }
  const json& bn = s["bottleneck"];
  std::string names, shares;
  for (const json& r : bn["limiting"]) {
    const std::string name = r.get<std::string>();
    for (const json& bound : bn["bounds"])
      if (bound["resource"] == name) {
        names += (names.empty() ? "" : ", ") + name;
        shares += (shares.empty() ? "" : ", ") + pct(bound["utilisation"].get<double>());
      }
  }
  const json& li = s["lane_imbalance"];
  out << "  bottleneck: " << names
      << (bn["limiting"].size() > 1 ? " (tied within 1%: bounds " : " (its bound is ") << shares
      << " of the cycles); lane " << li["busiest_lane"] << ", the busiest, works "
      << std::setprecision(2) << li["ratio"].get<double>() << "x the mean lane\n";
  out << "  scoreboard: " << s["scoreboard"]["checked"] << " rays checked, "
      << s["scoreboard"]["mismatches"] << " mismatches against the reference model\n";
  out << "  wall " << std::setprecision(3) << s["wall_seconds"].get<double>() << " s (simulation "
      << s["simulation_seconds"].get<double>() << ", reference "
      << s["reference_seconds"].get<double>() << ", error check "
      << s["error_seconds"].get<double>() << ")\n";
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
    // Every ray is compared, or a disagreement could hide between the sampled ones.
    if (o.strict_exact) overrides.push_back({"error.rays", "all"});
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
      fast_ctx = std::make_unique<ModelContext>(config, scene, *rom_values, simulation_period());
      measured = run_fast_engine(*fast_ctx);
    } else {
      top = std::make_unique<Top>("top", config, scene, TopOptions{vcd});
      for (const std::string& w : top->take_trace_warnings()) err << "warning: " << w << "\n";
      top->simulate();
      for (const std::string& w : top->take_trace_warnings()) err << "warning: " << w << "\n";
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

    const auto error_start = std::chrono::steady_clock::now();
    json error = error_report(ctx.config, scene, ctx.lookups, measured.outcomes.results);
    const double error_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - error_start).count();

    json stats = collect_stats(measured, ctx, config, scene, sb, o.config_path, o.scene_path);
    stats["error"] = std::move(error);
    stats["pictures"] =
        write_pictures(dir, ctx.config, scene, ctx.lookups, measured.outcomes.results);
    stats["scene_load_seconds"] = load_seconds;
    stats["simulation_seconds"] = sim_seconds;
    stats["reference_seconds"] = reference_seconds;
    stats["error_seconds"] = error_seconds;
    // The whole run up to its outputs: loading, simulation, reference, error check, statistics.
    stats["wall_seconds"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (top) stats["trace"] = top->trace_report();  // the VCD's file, window and warnings
    PendingFile results_file(dir / "results.csv");
    PendingFile stats_file(dir / "stats.json");
    results_file.write(results_csv(measured.outcomes.results));
    stats_file.write(json_text(stats, 2) + "\n");
    // stats.json last: its presence means the run finished (a sweep resumes on it).
    if (top) top->publish_trace();
    results_file.publish();
    stats_file.publish();
    print_summary(out, stats, o, dir, vcd);
    if (o.strict && sb.mismatches > 0) {
      err << "error: " << sb.mismatches << " rays differ from the reference model (--strict)\n";
      return 3;
    }
    if (o.strict_exact && stats["error"].contains("total")) {  // absent only without rays
      // Against the exact semantics (exact arithmetic and exact sin/cos): the run's answers.
      const json& total = stats["error"]["total"];
      const auto count = [&](const char* key) { return total[key]["count"].get<std::uint64_t>(); };
      const std::uint64_t hits = count("hit_disagree"), objects = count("object_disagree"),
                          faces = count("face_disagree");
      if (hits + objects + faces > 0) {
        err << "error: rays differ from the exact reference (--strict-exact): " << hits << " hits, "
            << objects << " objects, " << faces << " faces\n";
        return 3;
      }
    }
    return 0;
  } catch (const InputError& e) {
    // The trace cannot be written, or its time axis cannot hold the run: refused before it ran.
    err << e.message() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::error_code ec;
    if (!vcd.empty() && fs::is_regular_file(vcd, ec)) fs::remove(vcd, ec);
    err << "internal error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace raycross
