// Built-in prototypes by face count, so a scene or a sweep can ask for `facesN` without
// listing vertices: N = 4 regular tetrahedron, 6 cube [-1,1]^3, 8 regular octahedron,
// 12 regular dodecahedron, 20 regular icosahedron, and any other N >= 5 a right prism over a
// regular (N-2)-gon (circumradius 1, height 2). All are centred on the origin and fit in
// [-1.62, 1.62]^3. They pass through the same validation as a prototype written in a scene.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace raycross {

constexpr int kMaxBuiltinFaces = 4096;

struct PolyhedronShape {
  std::vector<glm::dvec3> vertices;
  std::vector<std::vector<int>> faces;  // loops, counter-clockwise seen from outside
};

// The face count N of a name "facesN" (N without leading zeros), or nothing.
std::optional<int> builtin_face_count(const std::string& name);

// The shape of facesN for 4 <= N <= kMaxBuiltinFaces.
PolyhedronShape builtin_shape(int faces);

// One-line description of facesN for documentation and messages.
std::string builtin_description(int faces);

}  // namespace raycross
