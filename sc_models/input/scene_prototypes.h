// The scene's prototypes: the `prototypes:` section read and each polyhedron's geometry checked
// (docs/format.md §2), and the catalog that finds a prototype by name for the objects. Internal
// to the scene's sources.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>

#include "datapath/geometry.h"
#include "util/yaml_input.h"

namespace raycross::scene_detail {

// The scene's prototypes by name; a name "facesN" that the scene does not declare is built in
// (builtin_prototypes.h) on first use, through the same checks as a declared one.
class PrototypeCatalog {
 public:
  PrototypeCatalog(Scene& scene, const YamlReader& reader) : m_scene(scene), m_reader(reader) {}

  void declare(Prototype proto);
  std::optional<std::uint32_t> find(const std::string& name);

 private:
  Scene& m_scene;
  const YamlReader& m_reader;
  std::unordered_map<std::string, std::uint32_t> m_index;
};

// Reads the `prototypes:` map into the catalog, checking each polyhedron; throws InputError
// naming the line of the first rule broken.
void parse_prototypes(const YamlReader& r, const YAML::Node& node, PrototypeCatalog& catalog);

}  // namespace raycross::scene_detail
