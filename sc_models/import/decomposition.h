// A part's pieces before each becomes a convex hull: the whole part (`--decompose hull`), or an
// approximate convex decomposition (`--decompose acd`) by CoACD (Wei et al., SIGGRAPH 2022),
// which cuts a concave mesh along its concave regions until each piece is within a concavity
// threshold of its own hull. CoACD is a Python package (PyPI `coacd`); it is run as a separate
// Python process, so raycross builds and imports hulls without it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "import/model_import.h"

namespace raycross {

// CoACD's concavity threshold (its default): a piece may be this fraction of the part's size
// away from its own hull.
constexpr double kAcdThreshold = 0.05;

// Empty when `python` can run CoACD; else why not, for the message.
std::string acd_unavailable(const std::string& python);

// The point sets whose hulls make up the part; `why` says why there are none.
std::vector<std::vector<glm::dvec3>> decompose(const std::vector<glm::dvec3>& points,
                                               const std::vector<std::array<int, 3>>& triangles,
                                               const ImportOptions& options, std::string& why);

}  // namespace raycross
