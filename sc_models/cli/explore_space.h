// The search space of `raycross explore` (docs/explore.md): the keys to search and their
// ranges, the objectives and constraints (stats.json keys), the sampler. Validated here, with
// the line of every mistake, before the search driver (tools/explore.py) runs anything.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace raycross {

// One searched key: a config key, or a scene key with the "scene." prefix.
struct ExploreParam {
  std::string key;
  std::string kind;  // int, float or choice
  double low = 0.0, high = 0.0;
  std::int64_t step = 1;  // int
  bool log = false;
  std::vector<std::string> choices;  // as written, handed to --set / --scene-set
};

struct ExploreObjective {
  std::string key;    // a stats.json key ("rays_per_second", "resources.built.area_um2")
  std::string sense;  // min or max
};

struct ExploreConstraint {
  std::string key;  // a stats.json key
  std::optional<double> min, max;
};

struct ExploreSpace {
  std::string file_abs;
  std::string config_path, scene_path;                     // absolute
  std::vector<std::pair<std::string, std::string>> fixed;  // set, then scene_set ("scene." keys)
  std::vector<ExploreParam> params;
  std::vector<ExploreObjective> objectives;
  std::vector<ExploreConstraint> constraints;
  std::string sampler = "nsga2";  // nsga2 or tpe
  std::int64_t trials = 50, seed = 0, batch = 2, population = 20, spot_check = 3;
};

// Parses and validates a space file: its structure, every searched key and every value it can
// take (each loaded into the configuration or the scene), the objectives' and constraints'
// keys (the stats catalogue). InputError on anything wrong.
ExploreSpace load_explore_space(const std::string& file);

// What the driver reads (DIR/space.json); `definition_hash` tells two searches apart (every
// field but the trial count, which a resumed search may raise).
nlohmann::json explore_space_json(const ExploreSpace& space);

}  // namespace raycross
