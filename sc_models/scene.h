// The scene of docs/format.md §2: prototypes (convex polyhedra in their own coordinates), objects (a
// prototype placed with a position and three angles) and primary rays (a list or a camera).
// load_scene() validates everything docs/format.md §2 lists and throws InputError with file and line.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "key_override.h"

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
  std::vector<Ray> rays;          // primary rays in scene order (expanded from the camera)
  std::optional<Camera> camera;   // set when the rays came from a camera
  std::optional<std::uint64_t> generator_seed;  // set when the objects were generated

  std::size_t max_faces() const;
};

// d = -(n . p0), with the dot product evaluated in the P0BL order ((x + y) + z) that the CR
// kernel uses, so the reference and the model see the same bits.
// The range of scene geometry the model supports, in scene units. Within it every product and
// sum the loader, the datapath and the exact reference form stays far from overflow and
// underflow in double (a Newell normal of the largest prototype is ~1e18, a volume of the
// smallest ~1e-27), and an object 1 unit across keeps a resolution of ~1e-7 of its size at the
// farthest position. The loader refuses values outside it; reduced number formats have narrower
// ranges of their own, which the error report and the stability catalogue measure.
constexpr double kMaxCoordinate = 1e9;     // |x|, |y|, |z| of vertices, positions, origins, ...
constexpr double kMinPrototypeSize = 1e-9; // bounding-box diagonal of a prototype
constexpr double kMinDirectionLength = 1e-9;

double plane_offset(const glm::dvec3& normal, const glm::dvec3& p0);

// Primary rays of a camera: ray k is pixel (k mod width, k div width), row 0 at the top; each
// direction points through the pixel centre (not normalised beyond what the basis gives).
std::vector<Ray> camera_rays(const Camera& camera);

// Reads and validates a scene file, after applying `--scene-set key=value` overrides to its
// YAML tree; throws InputError naming the file and line (or the override).
Scene load_scene(const std::string& path, const std::vector<KeyOverride>& overrides = {});

// Same, from YAML text (file is used only in messages and to resolve relative paths).
Scene load_scene_text(const std::string& yaml_text, const std::string& file,
                      const std::vector<KeyOverride>& overrides = {});

// The scene as YAML with its objects in an object table (`objects: {file: table_name}`), and
// the table itself: loading the pair gives the same scene bit for bit.
std::string scene_yaml_with_table(const Scene& scene, const std::string& table_name);
std::string object_table_csv(const Scene& scene);

}  // namespace raycross
