#include "cli/run.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <ostream>

#include <nlohmann/json.hpp>

#include "architecture/block_names.h"
#include "cli/reference_cache.h"
#include "cli/run_stats.h"
#include "datapath/rom_core.h"
#include "engine/fast_engine.h"
#include "input/scene.h"
#include "memory/memory_trace.h"
#include "memory/record_layout.h"
#include "model/top.h"
#include "picture/pictures.h"
#include "reference/error_metrics.h"
#include "reference/exact_reference.h"
#include "reference/reference.h"
#include "util/atomic_file.h"
#include "util/input_error.h"
#include "util/json_text.h"

namespace raycross {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The most ray-object pairs whose crossings a sweep's points share (16 bytes each: 256 MiB).
constexpr std::uint64_t kMaxSharedCrossings = std::uint64_t{1} << 24;

// SystemC's fixed-point types share one allocator and one context between all their values, so
// they are not safe in two threads at once: a datapath that uses them (a fixed-point stage, or
// an interpolating ROM that rounds its words when read) runs its reference after the simulation.
bool reference_beside_simulation(const Config& config) {
  for (Stage s : kStages)
    if (!config.format(s).is_float()) return false;
  return !rom_reads_use_fixed_point(config.rom);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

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

int run_command(const RunOptions& o, std::ostream& out, std::ostream& err) {
  const auto wall_start = std::chrono::steady_clock::now();
  Config config;
  Scene own_scene;
  const Scene* scene_read = o.loaded_scene != nullptr ? o.loaded_scene : &own_scene;
  double load_seconds = 0.0;  // 0 when the scene came loaded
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
    if (o.loaded_scene == nullptr) {
      const auto load_start = std::chrono::steady_clock::now();
      own_scene = load_scene(o.scene_path, scene_overrides);
      load_seconds = seconds_since(load_start);
    }
    check_capacity(config, *scene_read);
  } catch (const InputError& e) {
    err << e.message() << "\n";
    return 2;
  }

  const Scene& scene = *scene_read;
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
  if (!o.memory_trace_path.empty() && config.memory.kind != MemoryKind::dram) {
    err << "error: " << config.file
        << ": --memory-trace needs memory.kind: dram (ideal memory makes no requests)\n";
    return 2;
  }
  // The model and the reference model read the objects as their records store them; the
  // exact reference (the error report) reads the scene as written.
  std::optional<Scene> stored_copy;
  if (config.memory.record_format != FormatKind::fp64) stored_copy = stored_scene(scene, config);
  const Scene& stored = stored_copy ? *stored_copy : scene;

  try {
    std::unique_ptr<Top> top;
    std::unique_ptr<SinCosRom> rom_values;
    std::unique_ptr<ModelContext> fast_ctx;
    std::unique_ptr<MemoryTrace> memory_trace;
    if (!o.memory_trace_path.empty())
      memory_trace = std::make_unique<MemoryTrace>(o.memory_trace_path);
    Measurements measured;
    const auto sim_start = std::chrono::steady_clock::now();
    if (fast) {
      rom_values = std::make_unique<SinCosRom>(config.rom);
      fast_ctx = std::make_unique<ModelContext>(config, stored, *rom_values, simulation_period());
      fast_ctx->memory_trace = memory_trace.get();
    } else {
      top = std::make_unique<Top>(block_names::kTop, config, stored,
                                  TopOptions{vcd, memory_trace.get()});
      for (const std::string& w : top->take_trace_warnings()) err << "warning: " << w << "\n";
    }
    const ModelContext& ctx = fast ? *fast_ctx : top->context();
    // The reference model on the second core, beside the simulation: it reads only the scene
    // and the lookups, never the simulation's state, so the results are the same either way.
    double reference_seconds = 0.0;
    bool reference_shared = false;  // read from the sweep's shared results
    std::future<std::vector<NearestHit>> expected =
        std::async(reference_beside_simulation(config) ? std::launch::async : std::launch::deferred,
                   [&stored, &ctx, &reference_seconds, &reference_shared, &o] {
                     const auto ref_start = std::chrono::steady_clock::now();
                     std::optional<std::filesystem::path> cache;
                     if (!o.reference_cache_dir.empty())
                       cache = reference_cache_file(o.reference_cache_dir, ctx.config, o.scene_path,
                                                    o.scene_overrides);
                     if (cache) {
                       if (auto shared = read_reference_cache(*cache, stored.rays.size())) {
                         reference_shared = true;
                         reference_seconds = seconds_since(ref_start);
                         return std::move(*shared);
                       }
                     }
                     std::vector<NearestHit> out =
                         ReferenceModel(stored, ctx.lookups, ctx.datapath).trace_all();
                     reference_seconds = seconds_since(ref_start);
                     if (cache) {
                       try {
                         write_reference_cache(*cache, out);
                       } catch (const std::exception&) {
                         // Not stored: the next point computes them again.
                       }
                     }
                     return out;
                   });
    // A sweep's points on the same scene and datapath share the datapath's crossings too: the
    // first computes and stores them, the later ones read them once a sample agrees.
    std::unique_ptr<MappedCrossings> shared_crossings;
    std::vector<CrossingRecord> computed_crossings;
    SharedCrossings crossings;
    std::optional<fs::path> crossings_file;
    const std::uint64_t pairs = stored.rays.size() * stored.objects.size();
    if (fast && !o.reference_cache_dir.empty() && pairs > 0 && pairs <= kMaxSharedCrossings) {
      crossings_file =
          crossing_cache_file(o.reference_cache_dir, ctx.config, o.scene_path, o.scene_overrides);
      shared_crossings = MappedCrossings::open(*crossings_file, pairs);
      if (shared_crossings && !crossings_agree_on_sample(ctx, shared_crossings->records())) {
        err << "warning: " << crossings_file->string()
            << ": the shared crossings differ from this point's datapath: computed again\n";
        shared_crossings.reset();
      }
      if (shared_crossings)
        crossings.read = shared_crossings->records();
      else
        crossings.write = &computed_crossings;
    }
    if (fast) {
      measured = run_fast_engine(*fast_ctx, crossings);
      if (crossings.write) {
        try {
          write_crossing_cache(*crossings_file, computed_crossings);
        } catch (const std::exception&) {
          // Not stored: the next point computes them again.
        }
      }
    } else {
      top->simulate();
      for (const std::string& w : top->take_trace_warnings()) err << "warning: " << w << "\n";
      measured = top->measurements();
    }
    const double sim_seconds = seconds_since(sim_start);
    const Scoreboard sb = check_against_reference(measured.outcomes.results, expected.get());
    if (reference_shared)
      out << "reference results from the sweep's points on the same scene and datapath\n";
    if (crossings.read)
      out << "datapath crossings from the sweep's points on the same scene and datapath\n";

    const auto error_start = std::chrono::steady_clock::now();
    json error = error_report(ctx.config, scene, ctx.lookups, measured.outcomes.results);
    const double error_seconds = seconds_since(error_start);

    json stats = collect_stats(measured, ctx, config, stored, sb, o.config_path, o.scene_path);
    stats["error"] = std::move(error);
    add_derived_figures(stats);
    stats["pictures"] =
        write_pictures(dir, ctx.config, scene, ctx.lookups, measured.outcomes.results);
    stats["scene_load_seconds"] = load_seconds;
    stats["simulation_seconds"] = sim_seconds;
    stats["reference_seconds"] = reference_seconds;
    stats["error_seconds"] = error_seconds;
    // The whole run up to its outputs: loading, simulation, reference, error check, statistics.
    stats["wall_seconds"] = seconds_since(wall_start);
    // The VCD's file, window and warnings; null untraced, whichever engine ran.
    stats["trace"] = top ? top->trace_report() : nlohmann::json(nullptr);
    PendingFile results_file(dir / "results.csv");
    PendingFile stats_file(dir / "stats.json");
    results_file.write(results_csv(measured.outcomes.results));
    stats_file.write(json_text(stats, 2) + "\n");
    // stats.json last: its presence means the run finished (a sweep resumes on it).
    if (top) top->publish_trace();
    if (memory_trace) memory_trace->publish();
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
