// Small model files written by the import tests: glTF 2.0 with an embedded buffer (meshes of
// float32 positions and uint32 triangle indices, nodes with a matrix each) and OBJ text; and
// the check that an imported object contains the points it was made from.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "import/pose.h"
#include "input/scene.h"

namespace raycross::tb {

struct TestMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;  // triangles
};

struct TestNode {
  int mesh = -1;
  glm::dmat4 matrix{1.0};  // glTF's: column-major, acting on column vectors
  std::vector<int> children;
};

inline std::string base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out += t[(v >> (6 * k)) & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// Nodes listed in `roots` form the scene; others are reached as children.
inline std::string gltf_text(const std::vector<TestMesh>& meshes,
                             const std::vector<TestNode>& nodes, const std::vector<int>& roots) {
  std::string buffer, views, accessors, mesh_json;
  int view = 0;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const TestMesh& mesh = meshes[m];
    glm::vec3 lo = mesh.positions[0], hi = mesh.positions[0];
    for (const glm::vec3& p : mesh.positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const std::size_t pos_offset = buffer.size();
    buffer.append(reinterpret_cast<const char*>(mesh.positions.data()), mesh.positions.size() * 12);
    const std::size_t idx_offset = buffer.size();
    buffer.append(reinterpret_cast<const char*>(mesh.indices.data()), mesh.indices.size() * 4);
    views += std::string(views.empty() ? "" : ",") +
             "{\"buffer\":0,\"byteOffset\":" + std::to_string(pos_offset) +
             ",\"byteLength\":" + std::to_string(mesh.positions.size() * 12) +
             "},{\"buffer\":0,\"byteOffset\":" + std::to_string(idx_offset) +
             ",\"byteLength\":" + std::to_string(mesh.indices.size() * 4) + "}";
    const auto f = [](float v) { return std::to_string(v); };
    accessors +=
        std::string(accessors.empty() ? "" : ",") + "{\"bufferView\":" + std::to_string(view) +
        ",\"componentType\":5126,\"count\":" + std::to_string(mesh.positions.size()) +
        ",\"type\":\"VEC3\",\"min\":[" + f(lo.x) + "," + f(lo.y) + "," + f(lo.z) + "],\"max\":[" +
        f(hi.x) + "," + f(hi.y) + "," + f(hi.z) + "]},{\"bufferView\":" + std::to_string(view + 1) +
        ",\"componentType\":5125,\"count\":" + std::to_string(mesh.indices.size()) +
        ",\"type\":\"SCALAR\"}";
    mesh_json += std::string(mesh_json.empty() ? "" : ",") + "{\"name\":\"part" +
                 std::to_string(m) +
                 "\",\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(view) +
                 "},\"indices\":" + std::to_string(view + 1) + ",\"mode\":4}]}";
    view += 2;
  }
  std::string node_json;
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    std::string matrix;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) {
        char b[40];
        std::snprintf(b, sizeof b, "%.9g", nodes[n].matrix[c][r]);
        matrix += std::string(matrix.empty() ? "" : ",") + b;
      }
    std::string children;
    for (int c : nodes[n].children) children += (children.empty() ? "" : ",") + std::to_string(c);
    node_json += std::string(node_json.empty() ? "" : ",") + "{\"name\":\"node" +
                 std::to_string(n) + "\",\"matrix\":[" + matrix + "]" +
                 (nodes[n].mesh >= 0 ? ",\"mesh\":" + std::to_string(nodes[n].mesh) : "") +
                 (children.empty() ? "" : ",\"children\":[" + children + "]") + "}";
  }
  std::string root_list;
  for (int r : roots) root_list += (root_list.empty() ? "" : ",") + std::to_string(r);
  return "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[" + root_list +
         "]}],\"nodes\":[" + node_json + "],\"meshes\":[" + mesh_json + "],\"accessors\":[" +
         accessors + "],\"bufferViews\":[" + views +
         "],\"buffers\":[{\"byteLength\":" + std::to_string(buffer.size()) +
         ",\"uri\":\"data:application/octet-stream;base64," + base64(buffer) + "\"}]}\n";
}

// A box [lo, hi] as 8 vertices and 12 triangles (counter-clockwise from outside).
inline TestMesh box_mesh(glm::vec3 lo, glm::vec3 hi) {
  TestMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads)
    for (std::uint32_t k : {q[0], q[1], q[2], q[0], q[2], q[3]}) m.indices.push_back(k);
  return m;
}

// The largest distance by which a world point lies outside an object (in front of one of its
// face planes), with the object placed as the model places it: D from its angles through the
// project's MTR2 matrix, o = D (x - P).
inline double outside_by(const Scene& scene, const Object& object, const glm::dvec3& x) {
  const RotationMatrix d = matrix_of(object.angles_deg);
  const glm::dvec3 w = x - object.position;
  const glm::dvec3 o(glm::dot(d.row[0], w), glm::dot(d.row[1], w), glm::dot(d.row[2], w));
  double worst = -1e300;
  for (const Face& f : scene.prototypes[object.prototype].faces)
    worst = std::max(worst, glm::dot(f.normal, o) + f.d);
  return worst;
}

}  // namespace raycross::tb
