// `raycross scene`'s scene file: the scene as YAML with its objects moved to an object table
// (object_table.cpp writes the table).
#include <string>

#include "input/scene.h"
#include "input/scene_numbers.h"

namespace raycross {

using scene_detail::fmt;

std::string scene_yaml_with_table(const Scene& scene, const std::string& table_name) {
  std::string out = "# Written by `raycross scene` from " + scene.file + "\n";
  if (scene.generator_seed)
    out += "# objects generated with seed " + std::to_string(*scene.generator_seed) + "\n";
  out += "prototypes:\n";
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
  out += "objects: {file: " + table_name + "}\n";
  if (scene.camera) {
    const Camera& c = *scene.camera;
    out += "camera: {eye: " + fmt(c.eye) + ", look_at: " + fmt(c.look_at) + ", up: " + fmt(c.up) +
           ", fov_deg: " + fmt(c.fov_deg) + ", width: " + std::to_string(c.width) +
           ", height: " + std::to_string(c.height) + "}\n";
  } else {
    out += "rays:\n";
    for (const Ray& ray : scene.rays)
      out += "  - {origin: " + fmt(ray.origin) + ", direction: " + fmt(ray.direction) + "}\n";
  }
  return out;
}

}  // namespace raycross
