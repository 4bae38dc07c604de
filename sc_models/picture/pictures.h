// The pictures of a run whose rays come from a camera (docs/pictures.md), written into the run's
// output folder, each W x H pixels and each whole or not at all:
// - image.png: each hit shaded by its entry face's normal (a light at the eye);
// - depth.png: t of each hit (the depth along the view axis), near bright, far dark;
// - objects.png: one colour per object;
// - error.png, when any datapath stage is not fp64: the rays the error report compares whose
//   hit, object or face differs from the exact reference (reference/exact_reference.h), coloured
//   by kind; agreeing rays in dim grey, rays not compared black.
#pragma once

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "datapath/comparator_core.h"
#include "datapath/mtr2_core.h"
#include "datapath/rom_lookups.h"
#include "input/config.h"
#include "input/scene.h"

namespace raycross {

// Writes the pictures when the scene has a camera and returns stats.json's `pictures` (the
// files, the depth range, error.png's counts); returns null and writes nothing without a
// camera. `lookups` are the ROM's words per object, `results` the run's per ray.
nlohmann::json write_pictures(const std::filesystem::path& dir, const Config& config,
                              const Scene& scene, const RomLookups& lookups,
                              const std::vector<NearestHit>& results);

}  // namespace raycross
