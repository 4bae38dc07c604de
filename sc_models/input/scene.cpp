#include "input/scene.h"

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "input/object_table.h"
#include "input/scene_generator.h"
#include "input/scene_numbers.h"
#include "input/scene_prototypes.h"
#include "util/input_error.h"
#include "util/yaml_input.h"

namespace raycross {

namespace {

using scene_detail::dot3;
using scene_detail::fmt;
using scene_detail::generate_objects;
using scene_detail::load_object_table_file;
using scene_detail::parse_prototypes;
using scene_detail::PrototypeCatalog;
using scene_detail::read_coordinates;
using scene_detail::unit;

constexpr double kPi = 3.14159265358979323846;

void parse_objects(const YamlReader& r, const YAML::Node& node, PrototypeCatalog& catalog,
                   const std::string& scene_dir, Scene& scene) {
  if (node.IsMap() && node["generate"]) {
    r.require_map(node, "objects", {"generate"});
    generate_objects(r, node["generate"], catalog, scene);
    return;
  }
  if (node.IsMap()) {
    r.require_map(node, "objects", {"file"});
    const YAML::Node file_node = r.required(node, "objects", "file");
    const std::string name = r.string(file_node, "objects.file");
    if (name.empty()) r.fail(file_node, "objects.file", "objects.file is empty");
    const std::string path = path_join(scene_dir, name);
    try {
      load_object_table_file(path, catalog, scene.objects);
    } catch (const InputError& e) {
      // A table that cannot be opened or read is the scene's error; a bad row is the table's.
      if (e.line() != 0) throw;
      r.fail(file_node, "objects.file", "objects.file: " + e.reason());
    }
    return;
  }
  if (!node.IsSequence())
    r.fail(node, "objects",
           "objects must be a list of {prototype, position, angles}, {file: ...} or "
           "{generate: ...}");
  scene.objects.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = YamlReader::element("objects", i);
    const YAML::Node o = node[i];
    r.require_map(o, path, {"prototype", "position", "angles"});
    Object object;
    const YAML::Node proto = r.required(o, path, "prototype");
    const std::string name = r.string(proto, YamlReader::child(path, "prototype"));
    const std::optional<std::uint32_t> found = catalog.find(name);
    if (!found) r.fail(proto, path, path + ": unknown prototype '" + name + "'");
    object.prototype = *found;
    object.position =
        read_coordinates(r, r.required(o, path, "position"), YamlReader::child(path, "position"));
    if (const YAML::Node angles = r.optional(o, path, "angles"))
      object.angles_deg = r.vec3(angles, YamlReader::child(path, "angles"));
    scene.objects.push_back(object);
  }
}

void parse_rays(const YamlReader& r, const YAML::Node& node, Scene& scene) {
  r.require_sequence(node, "rays");
  scene.rays.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = YamlReader::element("rays", i);
    const YAML::Node ray_node = node[i];
    r.require_map(ray_node, path, {"origin", "direction"});
    Ray ray;
    ray.origin = read_coordinates(r, r.required(ray_node, path, "origin"),
                                  YamlReader::child(path, "origin"));
    const YAML::Node dir = r.required(ray_node, path, "direction");
    ray.direction = read_coordinates(r, dir, YamlReader::child(path, "direction"));
    if (ray.direction == glm::dvec3(0.0)) r.fail(dir, path, path + ".direction is zero");
    const double length = std::sqrt(dot3(ray.direction, ray.direction));
    if (!(length >= kMinDirectionLength))
      r.fail(dir, path,
             path + ".direction has length " + fmt(length) +
                 ", below the supported 1e-9 (see docs/format.md)");
    scene.rays.push_back(ray);
  }
}

void parse_camera(const YamlReader& r, const YAML::Node& node, Scene& scene) {
  r.require_map(node, "camera", {"eye", "look_at", "up", "fov_deg", "width", "height"});
  Camera cam;
  cam.eye = read_coordinates(r, r.required(node, "camera", "eye"), "camera.eye");
  const YAML::Node look = r.required(node, "camera", "look_at");
  cam.look_at = read_coordinates(r, look, "camera.look_at");
  const YAML::Node up = r.required(node, "camera", "up");
  cam.up = read_coordinates(r, up, "camera.up");
  const YAML::Node fov = r.required(node, "camera", "fov_deg");
  cam.fov_deg = r.finite_double(fov, "camera.fov_deg");
  if (!(cam.fov_deg > 0.0 && cam.fov_deg < 180.0))
    r.fail(fov, "camera.fov_deg",
           "camera.fov_deg must be between 0 and 180 (exclusive), not " + fmt(cam.fov_deg));
  constexpr std::int64_t kMaxPixels = 1 << 16;
  cam.width = static_cast<int>(
      r.integer(r.required(node, "camera", "width"), "camera.width", 1, kMaxPixels));
  cam.height = static_cast<int>(
      r.integer(r.required(node, "camera", "height"), "camera.height", 1, kMaxPixels));
  // Each side alone may be long, but the image is one ray per pixel held in memory at once.
  constexpr std::int64_t kMaxRays = std::int64_t{1} << 24;
  if (std::int64_t{cam.width} * cam.height > kMaxRays)
    r.fail(node, "camera",
           "camera: " + std::to_string(cam.width) + " x " + std::to_string(cam.height) +
               " pixels is more than the 16777216 (4096 x 4096) rays one run holds");

  const glm::dvec3 view = cam.look_at - cam.eye;
  if (view == glm::dvec3(0.0)) r.fail(look, "camera.look_at", "camera.look_at equals camera.eye");
  if (!std::isfinite(dot3(view, view)))
    r.fail(look, "camera.look_at", "camera.look_at - camera.eye overflows");
  if (cam.up == glm::dvec3(0.0)) r.fail(up, "camera.up", "camera.up is zero");
  const glm::dvec3 forward = unit(view);
  const glm::dvec3 side = glm::cross(forward, unit(cam.up));
  if (!(std::sqrt(dot3(side, side)) > 1e-12))
    r.fail(up, "camera.up", "camera.up is parallel to the view direction");
  scene.camera = cam;
  scene.rays = camera_rays(cam);
}

}  // namespace

std::vector<Ray> camera_rays(const Camera& camera) {
  const glm::dvec3 forward = unit(camera.look_at - camera.eye);
  const glm::dvec3 right = unit(glm::cross(forward, camera.up));
  const glm::dvec3 true_up = glm::cross(right, forward);
  const double half_h = std::tan(camera.fov_deg / 2.0 * (kPi / 180.0));
  const double aspect = static_cast<double>(camera.width) / static_cast<double>(camera.height);
  std::vector<Ray> rays;
  rays.reserve(static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height));
  for (int j = 0; j < camera.height; ++j) {
    const double w = (1.0 - (j + 0.5) / camera.height * 2.0) * half_h;
    for (int i = 0; i < camera.width; ++i) {
      const double u = ((i + 0.5) / camera.width * 2.0 - 1.0) * half_h * aspect;
      rays.push_back({camera.eye, forward + u * right + w * true_up});
    }
  }
  return rays;
}

Scene load_scene(const std::string& path, const std::vector<KeyOverride>& overrides) {
  return load_scene_text(read_text_file(path), path, overrides);
}

Scene load_scene_text(const std::string& yaml_text, const std::string& file,
                      const std::vector<KeyOverride>& overrides) {
  const YAML::Node root = yaml_load_text(yaml_text, file);
  YamlReader r(file);
  if (root.IsNull() && overrides.empty()) throw InputError(file, 0, "the scene is empty");
  for (const KeyOverride& ov : overrides)
    apply_override(root, ov, "--scene-set " + ov.key + "=" + ov.value, r);
  r.require_map(root, "", {"prototypes", "objects", "rays", "camera"});

  Scene scene;
  scene.file = file;
  PrototypeCatalog catalog(scene, r);
  // Built-in prototypes make the prototypes section optional.
  if (const YAML::Node protos = r.optional(root, "", "prototypes"))
    parse_prototypes(r, protos, catalog);
  parse_objects(r, r.required(root, "", "objects"), catalog, path_directory(file), scene);

  const YAML::Node rays = r.optional(root, "", "rays");
  const YAML::Node camera = r.optional(root, "", "camera");
  if (rays && camera) r.fail(camera, "camera", "a scene has either rays or camera, not both");
  if (rays) {
    parse_rays(r, rays, scene);
  } else if (camera) {
    parse_camera(r, camera, scene);
  } else {
    r.fail(root, "", "missing key 'rays' or 'camera'");
  }
  return scene;
}

}  // namespace raycross
