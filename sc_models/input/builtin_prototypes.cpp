#include "input/builtin_prototypes.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace raycross {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Faces of the convex hull of a small point set (every point a vertex), by brute force over
// vertex triples: fine for the platonic solids' at most 20 vertices.
std::vector<std::vector<int>> hull_faces(const std::vector<glm::dvec3>& v) {
  const int n = static_cast<int>(v.size());
  glm::dvec3 centre(0.0);
  for (const auto& p : v) centre += p;
  centre /= static_cast<double>(n);
  const double eps = 1e-9;
  std::set<std::vector<int>> seen;
  std::vector<std::vector<int>> faces;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        glm::dvec3 normal = glm::cross(v[j] - v[i], v[k] - v[i]);
        const double len = glm::length(normal);
        if (len < eps) continue;
        normal /= len;
        if (glm::dot(normal, v[i] - centre) < 0) normal = -normal;
        std::vector<int> on_plane;
        bool supporting = true;
        for (int m = 0; m < n && supporting; ++m) {
          const double dist = glm::dot(normal, v[m] - v[i]);
          if (dist > eps) supporting = false;
          if (std::fabs(dist) <= eps) on_plane.push_back(m);
        }
        if (!supporting || !seen.insert(on_plane).second) continue;
        // Counter-clockwise around the outward normal, starting from the lowest index.
        glm::dvec3 mid(0.0);
        for (int m : on_plane) mid += v[m];
        mid /= static_cast<double>(on_plane.size());
        const glm::dvec3 axis_u = glm::normalize(v[on_plane[0]] - mid);
        const glm::dvec3 axis_w = glm::cross(normal, axis_u);
        std::sort(on_plane.begin() + 1, on_plane.end(), [&](int a, int b) {
          const auto angle = [&](int m) {
            const glm::dvec3 d = v[m] - mid;
            double t = std::atan2(glm::dot(d, axis_w), glm::dot(d, axis_u));
            return t < 0 ? t + 2 * kPi : t;
          };
          return angle(a) < angle(b);
        });
        faces.push_back(on_plane);
      }
  return faces;
}

PolyhedronShape prism(int sides) {
  PolyhedronShape s;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < sides; ++i) {
      const double a = 2 * kPi * i / sides;
      s.vertices.push_back({std::cos(a), std::sin(a), z == 0 ? -1.0 : 1.0});
    }
  std::vector<int> bottom, top;
  for (int i = 0; i < sides; ++i) {
    bottom.push_back(sides - 1 - i);  // seen from below
    top.push_back(sides + i);
  }
  s.faces.push_back(top);
  s.faces.push_back(bottom);
  for (int i = 0; i < sides; ++i) {
    const int next = (i + 1) % sides;
    s.faces.push_back({i, next, sides + next, sides + i});
  }
  return s;
}

PolyhedronShape hull(std::vector<glm::dvec3> vertices) {
  PolyhedronShape s;
  s.faces = hull_faces(vertices);
  s.vertices = std::move(vertices);
  return s;
}

}  // namespace

std::optional<int> builtin_face_count(const std::string& name) {
  const std::string prefix = "faces";
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0)
    return std::nullopt;
  const std::string digits = name.substr(prefix.size());
  if (digits.size() > 6 || digits[0] == '0' ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return std::stoi(digits);
}

PolyhedronShape builtin_shape(int faces) {
  if (faces < 4 || faces > kMaxBuiltinFaces)
    throw std::invalid_argument("no built-in prototype with " + std::to_string(faces) + " faces");
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  switch (faces) {
    case 4: return hull({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}});
    case 6:
      return hull({{-1, -1, -1},
                   {1, -1, -1},
                   {1, 1, -1},
                   {-1, 1, -1},
                   {-1, -1, 1},
                   {1, -1, 1},
                   {1, 1, 1},
                   {-1, 1, 1}});
    case 8: return hull({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}});
    case 12: {
      std::vector<glm::dvec3> v;
      for (int i = 0; i < 8; ++i)
        v.push_back({(i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0});
      for (double a : {-1.0, 1.0})
        for (double b : {-1.0, 1.0}) {
          v.push_back({0, a / phi, b * phi});
          v.push_back({a / phi, b * phi, 0});
          v.push_back({a * phi, 0, b / phi});
        }
      return hull(v);
    }
    case 20: {
      std::vector<glm::dvec3> v;
      for (double a : {-1.0, 1.0})
        for (double b : {-1.0, 1.0}) {
          v.push_back({0, a, b * phi});
          v.push_back({a, b * phi, 0});
          v.push_back({a * phi, 0, b});
        }
      return hull(v);
    }
    default: return prism(faces - 2);
  }
}

std::string builtin_description(int faces) {
  switch (faces) {
    case 4: return "regular tetrahedron";
    case 6: return "cube [-1,1]^3";
    case 8: return "regular octahedron";
    case 12: return "regular dodecahedron";
    case 20: return "regular icosahedron";
    default: return "right prism over a regular " + std::to_string(faces - 2) + "-gon";
  }
}

}  // namespace raycross
