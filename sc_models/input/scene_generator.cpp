#include "input/scene_generator.h"

#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include "input/builtin_prototypes.h"
#include "input/scene_numbers.h"

namespace raycross::scene_detail {

namespace {

// Uniform double in [0, 1) from the top 53 bits: the same on every machine (the standard fixes
// mt19937_64's output, but not uniform_real_distribution's).
double unit_uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// A box {min: [x, y, z], max: [x, y, z]} with min <= max.
void read_box(const YamlReader& r, const YAML::Node& node, const std::string& path, glm::dvec3& lo,
              glm::dvec3& hi) {
  r.require_map(node, path, {"min", "max"});
  lo = read_coordinates(r, r.required(node, path, "min"), YamlReader::child(path, "min"));
  hi = read_coordinates(r, r.required(node, path, "max"), YamlReader::child(path, "max"));
  if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z))
    r.fail(node, path, path + ": min must not exceed max in any coordinate");
}

}  // namespace

void generate_objects(const YamlReader& r, const YAML::Node& g, PrototypeCatalog& catalog,
                      Scene& scene) {
  const std::string path = "objects.generate";
  r.require_map(g, path, {"count", "seed", "prototype", "faces", "position", "angles"});
  const std::int64_t count =
      r.integer(r.required(g, path, "count"), YamlReader::child(path, "count"), 1, 100000000);
  const std::int64_t seed =
      r.integer(r.required(g, path, "seed"), YamlReader::child(path, "seed"), 0, INT64_MAX);
  const YAML::Node proto_node = r.optional(g, path, "prototype");
  const YAML::Node faces_node = r.optional(g, path, "faces");
  if (proto_node && faces_node)
    r.fail(faces_node, path, path + ": give either prototype or faces, not both");
  std::string name;
  if (faces_node) {
    name = "faces" + std::to_string(r.integer(faces_node, YamlReader::child(path, "faces"), 4,
                                              kMaxBuiltinFaces));
  } else if (proto_node) {
    name = r.string(proto_node, YamlReader::child(path, "prototype"));
  } else {
    r.fail(g, path, path + ": missing key 'prototype' or 'faces'");
  }
  const std::optional<std::uint32_t> prototype = catalog.find(name);
  if (!prototype)
    r.fail(proto_node ? proto_node : faces_node, path, path + ": unknown prototype '" + name + "'");

  glm::dvec3 pos_lo, pos_hi;
  read_box(r, r.required(g, path, "position"), YamlReader::child(path, "position"), pos_lo, pos_hi);
  glm::dvec3 ang_lo(0.0), ang_hi(0.0);
  if (const YAML::Node angles = r.optional(g, path, "angles"))
    read_box(r, angles, YamlReader::child(path, "angles"), ang_lo, ang_hi);

  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  const auto draw = [&rng](const glm::dvec3& lo, const glm::dvec3& hi) {
    glm::dvec3 v;
    for (int c = 0; c < 3; ++c) v[c] = lo[c] + unit_uniform(rng) * (hi[c] - lo[c]);
    return v;
  };
  scene.objects.reserve(static_cast<std::size_t>(count));
  for (std::int64_t i = 0; i < count; ++i) {
    Object o;
    o.prototype = *prototype;
    o.position = draw(pos_lo, pos_hi);
    o.angles_deg = draw(ang_lo, ang_hi);
    scene.objects.push_back(o);
  }
  scene.generator_seed = static_cast<std::uint64_t>(seed);
}

}  // namespace raycross::scene_detail
