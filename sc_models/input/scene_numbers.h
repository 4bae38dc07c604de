// The numbers of a scene file, shared by its readers and its writer: the shortest text of a
// double, the supported coordinate range (scene.h) and the dot product in the order the checks
// use. Internal to the scene's sources.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

#include <glm/vec3.hpp>

#include "input/scene.h"
#include "util/yaml_input.h"

namespace raycross::scene_detail {

// The shortest text that reads back as the same double (0.1, not 0.10000000000000001).
inline std::string fmt(double v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  (void)ec;  // 32 characters hold any double
  return std::string(buffer, end);
}

inline std::string fmt(const glm::dvec3& v) {
  return "[" + fmt(v.x) + ", " + fmt(v.y) + ", " + fmt(v.z) + "]";
}

inline double dot3(const glm::dvec3& a, const glm::dvec3& b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}

inline glm::dvec3 unit(const glm::dvec3& v) { return v / std::sqrt(dot3(v, v)); }

// The messages below and docs/format.md give these values.
static_assert(kMaxCoordinate == 1e9 && kMinPrototypeSize == 1e-9 && kMinDirectionLength == 1e-9);

inline std::string range_reason(double value) {
  return "coordinate " + fmt(value) +
         " is outside the supported range [-1e9, 1e9] (the range "
         "where the model's double arithmetic stays exact enough; see docs/format.md)";
}

// The first of v's components outside the supported range, or -1: YAML and object tables alike.
inline int out_of_range(const glm::dvec3& v) {
  for (int c = 0; c < 3; ++c)
    if (!(std::fabs(v[c]) <= kMaxCoordinate)) return c;
  return -1;
}

// A point or vector of the scene: three finite numbers within kMaxCoordinate.
inline glm::dvec3 read_coordinates(const YamlReader& r, const YAML::Node& node,
                                   const std::string& path) {
  const glm::dvec3 v = r.vec3(node, path);
  if (const int c = out_of_range(v); c >= 0)
    r.fail(node[static_cast<std::size_t>(c)], path, path + ": " + range_reason(v[c]));
  return v;
}

}  // namespace raycross::scene_detail
