// `raycross scene`'s scene files: the scene as YAML, with its objects moved to an object table
// (object_table.cpp writes the table) or inline.
#include <algorithm>
#include <string>

#include "input/scene.h"
#include "input/scene_numbers.h"

namespace raycross {

using scene_detail::fmt;

namespace {

// The writer's parts: the prototypes, and the camera or the rays.
std::string prototypes_yaml(const Scene& scene) {
  std::string out = "prototypes:\n";
  for (const Prototype& p : scene.prototypes) {
    out += "  " + p.name + ":\n    vertices:\n";
    for (const glm::dvec3& v : p.vertices) out += "      - " + fmt(v) + "\n";
    out += "    faces:\n";
    for (const Face& f : p.faces) {
      std::string loop = "[";
      for (std::size_t i = 0; i < f.loop.size(); ++i)
        loop += (i ? ", " : "") + std::to_string(f.loop[i]);
      loop += "]";
      out += f.given_normal ? "      - {loop: " + loop + ", normal: " + fmt(*f.given_normal) + "}\n"
                            : "      - " + loop + "\n";
    }
  }
  return out;
}

std::string view_yaml(const Scene& scene) {
  if (scene.camera) {
    const Camera& c = *scene.camera;
    return "camera: {eye: " + fmt(c.eye) + ", look_at: " + fmt(c.look_at) + ", up: " + fmt(c.up) +
           ", fov_deg: " + fmt(c.fov_deg) + ", width: " + std::to_string(c.width) +
           ", height: " + std::to_string(c.height) + "}\n";
  }
  std::string out = "rays:\n";
  for (const Ray& ray : scene.rays)
    out += "  - {origin: " + fmt(ray.origin) + ", direction: " + fmt(ray.direction) + "}\n";
  return out;
}

}  // namespace

std::string scene_yaml_with_table(const Scene& scene, const std::string& table_name) {
  std::string out = "# Written by `raycross scene` from " + scene.file + "\n";
  if (scene.generator_seed)
    out += "# objects generated with seed " + std::to_string(*scene.generator_seed) + "\n";
  out += prototypes_yaml(scene);
  out += "objects: {file: " + table_name + "}\n";
  return out + view_yaml(scene);
}

std::string scene_yaml(const Scene& scene, const std::string& comment) {
  std::string out;
  std::size_t start = 0;
  while (start < comment.size()) {
    const std::size_t end = std::min(comment.find('\n', start), comment.size());
    out += "# " + comment.substr(start, end - start) + "\n";
    start = end + 1;
  }
  out += prototypes_yaml(scene);
  if (scene.objects.empty()) out += "objects: []\n";
  if (!scene.objects.empty()) out += "objects:\n";
  for (const Object& o : scene.objects)
    out += "  - {prototype: " + scene.prototypes[o.prototype].name +
           ", position: " + fmt(o.position) + ", angles: " + fmt(o.angles_deg) + "}\n";
  return out + view_yaml(scene);
}

}  // namespace raycross
