// What `raycross run` writes and prints about a run: the scoreboard against the reference
// model, stats.json (docs/format.md, every key in architecture/stats_catalogue.h) and the
// one-screen summary.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/run.h"
#include "model/measurements.h"
#include "model/model_context.h"

namespace raycross {

// The model's results against the reference model's, ray by ray (t bit for bit).
struct Scoreboard {
  std::size_t checked = 0;
  std::size_t mismatches = 0;
  nlohmann::json first = nlohmann::json::array();  // the first ten differing rays
};
Scoreboard check_against_reference(const std::vector<NearestHit>& model,
                                   const std::vector<NearestHit>& reference);

// stats.json but for the run's times and its error report, which run_command adds.
nlohmann::json collect_stats(const Measurements& m, const ModelContext& ctx, const Config& config,
                             const Scene& scene, const Scoreboard& sb,
                             const std::string& config_path, const std::string& scene_path);

// The figures derived from a stats.json that holds its error report: cycles_x_area,
// energy_x_delay, rays_per_joule and hit_disagree_rate (the hit-flip rate, null when the error
// report compared no ray).
void add_derived_figures(nlohmann::json& stats);

// The one-screen summary of a complete stats.json.
void print_summary(std::ostream& out, const nlohmann::json& stats, const RunOptions& options,
                   const std::filesystem::path& dir, const std::string& vcd);

}  // namespace raycross
