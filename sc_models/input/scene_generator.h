// The seeded generator (`objects: {generate: ...}`, docs/format.md §2): `count` objects of one
// prototype at positions and angles drawn uniformly from boxes, the same on every machine.
// Internal to the scene's sources.
#pragma once

#include "datapath/geometry.h"
#include "input/scene_prototypes.h"
#include "util/yaml_input.h"

namespace raycross::scene_detail {

// Reads the `generate` map `g` and appends its objects to the scene; records the seed.
void generate_objects(const YamlReader& r, const YAML::Node& g, PrototypeCatalog& catalog,
                      Scene& scene);

}  // namespace raycross::scene_detail
