// The scene's geometry as the datapath sees it: prototypes (convex polyhedra in their own
// coordinates, faces with their planes), objects (a prototype placed with a position and three
// angles) and primary rays. Semantics in docs/format.md §1; input/scene.h reads and checks it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace raycross {

struct Face {
  std::vector<int> loop;  // vertex indices, counter-clockwise seen from outside
  glm::dvec3 normal{};    // outward unit normal (Newell's, or the explicit one)
  glm::dvec3 p0{};        // first vertex of the loop
  double d = 0.0;         // plane offset: -(normal . p0), computed as plane_offset() does
  std::optional<glm::dvec3> given_normal;  // the explicit normal as written, if any
};

struct Prototype {
  std::string name;
  std::vector<glm::dvec3> vertices;
  std::vector<Face> faces;  // in the order the CR block tests them
};

struct Object {
  std::uint32_t prototype = 0;  // index into Scene::prototypes
  glm::dvec3 position{};        // P, global
  glm::dvec3 angles_deg{};      // psi (yaw about z), theta (pitch about y), gamma (roll about x)
};

struct Ray {
  glm::dvec3 origin{};
  glm::dvec3 direction{};  // never zero (rejected at load)
};

struct Camera {
  glm::dvec3 eye{};
  glm::dvec3 look_at{};
  glm::dvec3 up{};
  double fov_deg = 0.0;  // vertical field of view
  int width = 0;
  int height = 0;
};

struct Scene {
  std::string file;  // path the scene was read from, for messages
  std::vector<Prototype> prototypes;
  std::vector<Object> objects;
  std::vector<Ray> rays;         // primary rays in scene order (expanded from the camera)
  std::optional<Camera> camera;  // set when the rays came from a camera
  std::optional<std::uint64_t> generator_seed;  // set when the objects were generated

  std::size_t max_faces() const {
    std::size_t n = 0;
    for (const Prototype& p : prototypes) n = std::max(n, p.faces.size());
    return n;
  }
};

// How many of the scene's objects use each prototype, in one pass over the objects: what the
// per-run reports (sizing, operator counts, record bytes, bounds) need of them, counted once.
inline std::vector<std::uint64_t> objects_per_prototype(const Scene& scene) {
  std::vector<std::uint64_t> counts(scene.prototypes.size(), 0);
  for (const Object& o : scene.objects) ++counts[o.prototype];
  return counts;
}

// d = -(n . p0), with the dot product evaluated in the P0BL order ((x + y) + z) that the CR
// core uses, so the reference and the model see the same bits.
inline double plane_offset(const glm::dvec3& normal, const glm::dvec3& p0) {
  return -((normal.x * p0.x + normal.y * p0.y) + normal.z * p0.z);
}

}  // namespace raycross
