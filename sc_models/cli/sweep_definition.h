// The sweep definition: a sweep file's points, their ids and where they live, and the manifest
// (DIR/sweep.json) that records the definition beside the results.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace raycross::sweep_detail {

// The prefix of a scene key among a point's settings.
const char* const kSceneScope = "scene.";

// FNV-1a 64 in hex: point ids, and the hashes that tell two sweeps apart.
std::string hash_hex(const std::string& text);

// One key=value handed to a point. A key with the "scene." prefix is a scene key
// (--scene-set without the prefix); any other key is a config key (--set).
struct Setting {
  std::string key, value;
};

struct Point {
  std::string id;
  std::vector<Setting> settings;  // swept and explicit keys, in the order written
  std::string label;              // "kpr=4 scene.objects.generate.faces=36"
};

struct Sweep {
  std::string file_abs;   // the sweep file (empty when merging from manifests only)
  std::string file_hash;  // of its text
  std::string config_written, scene_written;
  std::string config_path, scene_path;  // absolute
  std::vector<Setting> fixed;           // set and scene_set, scene keys prefixed
  std::vector<std::string> columns;     // swept keys, first seen first
  std::vector<Point> points;
  std::string definition_hash;  // what makes two sweeps the same: files as written, keys, points
};

// Parses and validates a sweep file's text; InputError on anything wrong with it.
Sweep load_sweep_text(const std::string& text, const std::string& file);
Sweep load_sweep(const std::string& file);

// A point's directory under a sweep's --out.
std::filesystem::path point_dir(const std::filesystem::path& out, const Point& p);

// The manifest (DIR/sweep.json) of a sweep, or of one shard of it.
nlohmann::json manifest_json(const Sweep& s, int shard_index, int shard_count);
Sweep sweep_from_manifest(const nlohmann::json& m);
std::optional<nlohmann::json> read_json(const std::filesystem::path& path);
// A directory's manifest, or nullopt when it has none; a manifest that cannot be read is an
// InputError.
std::optional<nlohmann::json> read_manifest(const std::filesystem::path& dir);
// "I/N" of a manifest's shard.
std::string shard_text(const nlohmann::json& m);

}  // namespace raycross::sweep_detail
