// Reading the scene file (docs/format.md §2) into the geometry of geometry.h: load_scene()
// validates everything the format lists and throws InputError with file and line.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "datapath/geometry.h"
#include "util/key_override.h"

namespace raycross {

// The range of scene geometry the model supports, in scene units. Within it every product and
// sum the loader, the datapath and the exact reference form stays far from overflow and
// underflow in double (a Newell normal of the largest prototype is ~1e18, a volume of the
// smallest ~1e-27), and an object 1 unit across keeps a resolution of ~1e-7 of its size at the
// farthest position. The loader refuses values outside it; reduced number formats have narrower
// ranges of their own, which the error report and the stability catalogue measure.
constexpr double kMaxCoordinate = 1e9;      // |x|, |y|, |z| of vertices, positions, origins, ...
constexpr double kMinPrototypeSize = 1e-9;  // bounding-box diagonal of a prototype
constexpr double kMinDirectionLength = 1e-9;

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

// The scene as one YAML file with its objects inline, each line of `comment` as a `#` line at
// its top: loading it gives the same scene bit for bit (numbers in shortest round-trip form).
// Prototype names must be plain YAML words ([A-Za-z0-9_]).
std::string scene_yaml(const Scene& scene, const std::string& comment);

}  // namespace raycross
