#include "input/scene_prototypes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "input/builtin_prototypes.h"
#include "input/scene_numbers.h"

namespace raycross::scene_detail {

namespace {

// Geometry tolerances of docs/format.md §2, relative to the prototype's size (bounding-box
// diagonal).
constexpr double kPlaneTolerance = 1e-9;   // planarity and convexity
constexpr double kNormalAgreement = 1e-6;  // explicit normal vs the loop's Newell normal
constexpr double kDegenerateArea = 1e-12;  // Newell vector (twice the area) vs size^2

// Newell's normal: robust for any planar polygon, its length is twice the polygon's area, and it
// points to the side from which the loop is counter-clockwise.
glm::dvec3 newell(const std::vector<glm::dvec3>& vertices, const std::vector<int>& loop) {
  glm::dvec3 n(0.0);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const glm::dvec3& a = vertices[loop[i]];
    const glm::dvec3& b = vertices[loop[(i + 1) % loop.size()]];
    n.x += (a.y - b.y) * (a.z + b.z);
    n.y += (a.z - b.z) * (a.x + b.x);
    n.z += (a.x - b.x) * (a.y + b.y);
  }
  return n;
}

struct FaceInput {
  YAML::Node node;  // for the line of messages about this face
  std::vector<int> loop;
  std::optional<glm::dvec3> normal;  // explicit normal, as written
  YAML::Node normal_node;
};

Prototype parse_prototype(const YamlReader& r, const std::string& name, const YAML::Node& key,
                          const YAML::Node& body) {
  const std::string path = YamlReader::child("prototypes", name);
  const std::string who = "prototype '" + name + "'";
  r.require_map(body, path, {"vertices", "faces"});

  Prototype proto;
  proto.name = name;
  const YAML::Node vertices = r.required(body, path, "vertices");
  const std::string vpath = YamlReader::child(path, "vertices");
  r.require_sequence(vertices, vpath);
  for (std::size_t i = 0; i < vertices.size(); ++i)
    proto.vertices.push_back(read_coordinates(r, vertices[i], YamlReader::element(vpath, i)));
  const int vertex_count = static_cast<int>(proto.vertices.size());

  const YAML::Node faces = r.required(body, path, "faces");
  const std::string fpath = YamlReader::child(path, "faces");
  r.require_sequence(faces, fpath);
  if (faces.size() < 4)
    r.fail(faces, fpath,
           who + " has " + std::to_string(faces.size()) +
               " faces; a closed polyhedron needs at least 4");

  if (vertex_count < 4)
    r.fail(
        vertices, vpath,
        who + " has " + std::to_string(vertex_count) + " vertices; a polyhedron needs at least 4");

  std::vector<FaceInput> inputs;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::string face_path = YamlReader::element(fpath, f);
    FaceInput in;
    in.node = faces[f];
    YAML::Node loop = in.node;
    if (in.node.IsMap()) {
      r.require_map(in.node, face_path, {"loop", "normal"});
      // reset(), not assignment: assigning a Node overwrites the node it refers to.
      loop.reset(r.required(in.node, face_path, "loop"));
      if (const YAML::Node normal = r.optional(in.node, face_path, "normal")) {
        in.normal_node = normal;
        in.normal = read_coordinates(r, in.normal_node, YamlReader::child(face_path, "normal"));
      }
    } else if (!in.node.IsSequence()) {
      r.fail(in.node, face_path,
             face_path + " must be a list of vertex indices or {loop: [...], normal: [x, y, z]}");
    }
    const std::string loop_path =
        in.node.IsMap() ? YamlReader::child(face_path, "loop") : face_path;
    r.require_sequence(loop, loop_path);
    const std::string face_who = who + " face " + std::to_string(f);
    if (loop.size() < 3)
      r.fail(
          loop, loop_path,
          face_who + " has " + std::to_string(loop.size()) + " vertices; a face needs at least 3");
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const std::int64_t index =
          r.integer(loop[i], YamlReader::element(loop_path, i), INT32_MIN, INT32_MAX);
      if (index < 0 || index >= vertex_count)
        r.fail(loop[i], loop_path,
               face_who + ": vertex index " + std::to_string(index) + " out of range (" + who +
                   " has " + std::to_string(vertex_count) + " vertices)");
      if (std::find(in.loop.begin(), in.loop.end(), static_cast<int>(index)) != in.loop.end())
        r.fail(loop[i], loop_path,
               face_who + ": vertex " + std::to_string(index) + " repeated in the loop");
      in.loop.push_back(static_cast<int>(index));
    }
    inputs.push_back(std::move(in));
  }

  glm::dvec3 lo = proto.vertices[0], hi = proto.vertices[0];
  for (const glm::dvec3& v : proto.vertices) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  const double size = std::sqrt(dot3(hi - lo, hi - lo));
  if (!(size >= kMinPrototypeSize))
    r.fail(vertices, vpath,
           who + " is " + fmt(size) +
               " across, below the supported size of 1e-9 (see docs/format.md)");
  const double tol = kPlaneTolerance * size;

  // Per face: Newell normal (geometry checks use it, whatever normal the file gives), plane.
  std::vector<glm::dvec3> newell_unit(inputs.size());
  std::vector<glm::dvec3> newell_raw(inputs.size());
  for (std::size_t f = 0; f < inputs.size(); ++f) {
    const FaceInput& in = inputs[f];
    const std::string face_who = who + " face " + std::to_string(f);
    const glm::dvec3 raw = newell(proto.vertices, in.loop);
    const double len = std::sqrt(dot3(raw, raw));
    if (!(len > kDegenerateArea * size * size))
      r.fail(in.node, "", face_who + " has a zero normal (its vertices are collinear)");
    const glm::dvec3 n = raw / len;
    newell_raw[f] = raw;
    newell_unit[f] = n;
    const glm::dvec3& p0 = proto.vertices[in.loop[0]];
    for (int index : in.loop) {
      const double dist = dot3(n, proto.vertices[index] - p0);
      if (std::abs(dist) > tol)
        r.fail(in.node, "",
               face_who + " is not planar: vertex " + std::to_string(index) + " is " +
                   fmt(std::abs(dist)) + " from the plane (tolerance " + fmt(tol) + ")");
    }

    Face face;
    face.loop = in.loop;
    face.p0 = p0;
    face.normal = n;
    if (in.normal) {
      const double elen = std::sqrt(dot3(*in.normal, *in.normal));
      if (!(elen > 0.0)) r.fail(in.normal_node, "", face_who + " has a zero explicit normal");
      const glm::dvec3 e = *in.normal / elen;
      const glm::dvec3 c = glm::cross(e, n);
      if (std::sqrt(dot3(c, c)) > kNormalAgreement || dot3(e, n) <= 0.0)
        r.fail(in.normal_node, "",
               face_who + ": explicit normal " + fmt(*in.normal) +
                   " disagrees with the loop's orientation (its Newell normal is " + fmt(n) + ")");
      face.normal = e;
      face.given_normal = *in.normal;
    }
    face.d = plane_offset(face.normal, face.p0);
    proto.faces.push_back(std::move(face));
  }

  // A face with every vertex on its outer side (none behind) was written clockwise.
  for (std::size_t f = 0; f < inputs.size(); ++f) {
    const glm::dvec3& p0 = proto.faces[f].p0;
    bool behind = false, front = false;
    for (const glm::dvec3& v : proto.vertices) {
      const double dist = dot3(newell_unit[f], v - p0);
      behind = behind || dist < -tol;
      front = front || dist > tol;
    }
    if (front && !behind)
      r.fail(inputs[f].node, "",
             who + " face " + std::to_string(f) +
                 ": normal points inwards (the loop must be counter-clockwise "
                 "seen from outside)");
  }

  // Closed and consistently oriented: each directed edge once, and its reverse in another face.
  std::map<std::pair<int, int>, std::size_t> edges;
  for (std::size_t f = 0; f < inputs.size(); ++f) {
    const std::vector<int>& loop = inputs[f].loop;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const std::pair<int, int> e{loop[i], loop[(i + 1) % loop.size()]};
      const auto [it, inserted] = edges.emplace(e, f);
      if (!inserted)
        r.fail(inputs[f].node, "",
               who + ": edge " + std::to_string(e.first) + "-" + std::to_string(e.second) +
                   " appears in faces " + std::to_string(it->second) + " and " + std::to_string(f) +
                   " in the same direction (faces are not consistently "
                   "oriented, or more than two faces share the edge)");
    }
  }
  for (std::size_t f = 0; f < inputs.size(); ++f) {
    const std::vector<int>& loop = inputs[f].loop;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      if (edges.find({b, a}) == edges.end())
        r.fail(inputs[f].node, "",
               who + " is not closed: edge " + std::to_string(a) + "-" + std::to_string(b) +
                   " of face " + std::to_string(f) + " has no matching edge " + std::to_string(b) +
                   "-" + std::to_string(a) + " in another face");
    }
  }

  // Signed volume: sum of N_f . p0_f is six times the volume for outward loops.
  double volume6 = 0.0;
  for (std::size_t f = 0; f < inputs.size(); ++f)
    volume6 += dot3(newell_raw[f], proto.faces[f].p0 - lo);
  if (!(volume6 > kDegenerateArea * size * size * size))
    r.fail(
        key, "",
        who + (volume6 < 0.0 ? ": normals point inwards (negative volume)" : " has zero volume"));

  for (std::size_t f = 0; f < inputs.size(); ++f) {
    const glm::dvec3& p0 = proto.faces[f].p0;
    for (std::size_t v = 0; v < proto.vertices.size(); ++v) {
      const double dist = dot3(newell_unit[f], proto.vertices[v] - p0);
      if (dist > tol)
        r.fail(inputs[f].node, "",
               who + " is not convex: vertex " + std::to_string(v) + " lies " + fmt(dist) +
                   " in front of face " + std::to_string(f) + " (tolerance " + fmt(tol) + ")");
    }
  }
  return proto;
}

}  // namespace

void PrototypeCatalog::declare(Prototype proto) {
  m_index.emplace(proto.name, static_cast<std::uint32_t>(m_scene.prototypes.size()));
  m_scene.prototypes.push_back(std::move(proto));
}

std::optional<std::uint32_t> PrototypeCatalog::find(const std::string& name) {
  const auto it = m_index.find(name);
  if (it != m_index.end()) return it->second;
  const std::optional<int> faces = builtin_face_count(name);
  if (!faces || *faces < 4 || *faces > kMaxBuiltinFaces) return std::nullopt;
  const PolyhedronShape shape = builtin_shape(*faces);
  YAML::Node body(YAML::NodeType::Map);
  for (const glm::dvec3& v : shape.vertices) {
    YAML::Node xyz(YAML::NodeType::Sequence);
    xyz.push_back(fmt(v.x));
    xyz.push_back(fmt(v.y));
    xyz.push_back(fmt(v.z));
    body["vertices"].push_back(xyz);
  }
  for (const std::vector<int>& loop : shape.faces) {
    YAML::Node face(YAML::NodeType::Sequence);
    for (int i : loop) face.push_back(i);
    body["faces"].push_back(face);
  }
  declare(parse_prototype(m_reader, name, YAML::Node(name), body));
  return m_index.at(name);
}

void parse_prototypes(const YamlReader& r, const YAML::Node& node, PrototypeCatalog& catalog) {
  if (!node.IsMap())
    r.fail(node, "prototypes", "prototypes must be a map of name -> {vertices, faces}");
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) r.fail(it->first, "prototypes", "a prototype name must be a string");
    const std::string name = it->first.Scalar();
    catalog.declare(parse_prototype(r, name, it->first, it->second));
  }
}

}  // namespace raycross::scene_detail
