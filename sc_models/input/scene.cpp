#include "input/scene.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string_view>
#include <unordered_map>
#include <utility>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "input/builtin_prototypes.h"
#include "util/input_error.h"
#include "util/yaml_input.h"

namespace raycross {

namespace {

// Geometry tolerances of docs/format.md §2, relative to the prototype's size (bounding-box
// diagonal).
constexpr double kPlaneTolerance = 1e-9;   // planarity and convexity
constexpr double kNormalAgreement = 1e-6;  // explicit normal vs the loop's Newell normal
constexpr double kDegenerateArea = 1e-12;  // Newell vector (twice the area) vs size^2
constexpr double kPi = 3.14159265358979323846;

const char* const kObjectTableHeader = "prototype,x,y,z,psi,theta,gamma";

using PrototypeIndex = std::unordered_map<std::string, std::uint32_t>;

// The shortest text that reads back as the same double (0.1, not 0.10000000000000001).
std::string fmt(double v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  (void)ec;  // 32 characters hold any double
  return std::string(buffer, end);
}

std::string fmt(const glm::dvec3& v) {
  return "[" + fmt(v.x) + ", " + fmt(v.y) + ", " + fmt(v.z) + "]";
}

double dot3(const glm::dvec3& a, const glm::dvec3& b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}

glm::dvec3 unit(const glm::dvec3& v) { return v / std::sqrt(dot3(v, v)); }

Prototype parse_prototype(const YamlReader& r, const std::string& name, const YAML::Node& key,
                          const YAML::Node& body);

// The messages below and docs/format.md give these values.
static_assert(kMaxCoordinate == 1e9 && kMinPrototypeSize == 1e-9 && kMinDirectionLength == 1e-9);

std::string range_reason(double value) {
  return "coordinate " + fmt(value) +
         " is outside the supported range [-1e9, 1e9] (the range "
         "where the model's double arithmetic stays exact enough; see docs/format.md)";
}

// The first of v's components outside the supported range, or -1: YAML and object tables alike.
int out_of_range(const glm::dvec3& v) {
  for (int c = 0; c < 3; ++c)
    if (!(std::fabs(v[c]) <= kMaxCoordinate)) return c;
  return -1;
}

// A point or vector of the scene: three finite numbers within kMaxCoordinate.
glm::dvec3 read_coordinates(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  const glm::dvec3 v = r.vec3(node, path);
  if (const int c = out_of_range(v); c >= 0)
    r.fail(node[static_cast<std::size_t>(c)], path, path + ": " + range_reason(v[c]));
  return v;
}

// The scene's prototypes by name; a name "facesN" that the scene does not declare is built in
// (builtin_prototypes.h) on first use.
class PrototypeCatalog {
 public:
  PrototypeCatalog(Scene& scene, const YamlReader& reader) : m_scene(scene), m_reader(reader) {}

  void declare(Prototype proto) {
    m_index.emplace(proto.name, static_cast<std::uint32_t>(m_scene.prototypes.size()));
    m_scene.prototypes.push_back(std::move(proto));
  }

  std::optional<std::uint32_t> find(const std::string& name) {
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

 private:
  Scene& m_scene;
  const YamlReader& m_reader;
  PrototypeIndex m_index;
};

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

void parse_prototypes(const YamlReader& r, const YAML::Node& node, PrototypeCatalog& catalog) {
  if (!node.IsMap())
    r.fail(node, "prototypes", "prototypes must be a map of name -> {vertices, faces}");
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) r.fail(it->first, "prototypes", "a prototype name must be a string");
    const std::string name = it->first.Scalar();
    catalog.declare(parse_prototype(r, name, it->first, it->second));
  }
}

// ---- object table (CSV) ----------------------------------------------------------------------

std::string_view trim(const char* first, const char* last) {
  while (first < last && (*first == ' ' || *first == '\t')) ++first;
  while (last > first && (last[-1] == ' ' || last[-1] == '\t' || last[-1] == '\r')) --last;
  return std::string_view(first, static_cast<std::size_t>(last - first));
}

// The whole table is in memory; fields are cut with memchr and numbers read with from_chars,
// so millions of rows load in about a second.
void load_object_table(const std::string& path, const std::string& text, PrototypeCatalog& catalog,
                       std::vector<Object>& out) {
  static const char* const kColumns[] = {"prototype", "x", "y", "z", "psi", "theta", "gamma"};
  const char* p = text.data();
  const char* const end = p + text.size();
  if (text.size() >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;

  auto line_end = [&](const char* from) {
    const void* nl = std::memchr(from, '\n', static_cast<std::size_t>(end - from));
    return nl != nullptr ? static_cast<const char*>(nl) : end;
  };

  const char* eol = line_end(p);
  if (trim(p, eol) != kObjectTableHeader)
    throw InputError(path, 1,
                     std::string("header must be exactly '") + kObjectTableHeader + "', not '" +
                         std::string(trim(p, eol)) + "'");
  p = eol == end ? end : eol + 1;

  const std::size_t estimate = static_cast<std::size_t>(std::count(p, end, '\n')) + 1;
  out.reserve(out.size() + estimate);

  std::string_view last_name;
  std::uint32_t last_index = 0;
  for (int line = 2; p < end; ++line) {
    eol = line_end(p);
    const std::string_view row = trim(p, eol);
    if (row.empty()) {
      // Blank lines are tolerated only at the end of the file.
      const char* q = eol;
      while (q < end && (*q == '\n' || *q == '\r' || *q == ' ' || *q == '\t')) ++q;
      if (q == end) break;
      throw InputError(path, line, "empty row");
    }
    std::string_view fields[7];
    int count = 0;
    const char* field = p;
    while (true) {
      const void* comma = std::memchr(field, ',', static_cast<std::size_t>(eol - field));
      const char* field_end = comma != nullptr ? static_cast<const char*>(comma) : eol;
      if (count < 7) fields[count] = trim(field, field_end);
      ++count;
      if (comma == nullptr) break;
      field = field_end + 1;
    }
    if (count != 7)
      throw InputError(path, line,
                       "expected 7 fields (" + std::string(kObjectTableHeader) + "), found " +
                           std::to_string(count));

    Object object;
    if (fields[0] == last_name && !last_name.empty()) {
      object.prototype = last_index;
    } else {
      const std::optional<std::uint32_t> found = catalog.find(std::string(fields[0]));
      if (!found)
        throw InputError(path, line, "unknown prototype '" + std::string(fields[0]) + "'");
      last_name = fields[0];
      last_index = *found;
      object.prototype = *found;
    }
    double values[6];
    for (int c = 0; c < 6; ++c) {
      const std::string_view s = fields[c + 1];
      if (!parse_double_text(s.data(), s.data() + s.size(), values[c]))
        throw InputError(path, line,
                         std::string("column ") + kColumns[c + 1] + ": '" + std::string(s) +
                             "' is not a number");
      if (!std::isfinite(values[c]))
        throw InputError(
            path, line,
            std::string("column ") + kColumns[c + 1] + ": '" + std::string(s) + "' is not finite");
    }
    object.position = {values[0], values[1], values[2]};
    if (const int c = out_of_range(object.position); c >= 0)
      throw InputError(path, line,
                       std::string("column ") + kColumns[c + 1] + ": " + range_reason(values[c]));
    object.angles_deg = {values[3], values[4], values[5]};
    out.push_back(object);
    p = eol == end ? end : eol + 1;
  }
}

// ---- seeded generator -----------------------------------------------------------------------

// Uniform double in [0, 1) from the top 53 bits: the same on every machine (the standard fixes
// mt19937_64's output, but not uniform_real_distribution's).
double unit_uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// A box {min: [x, y, z], max: [x, y, z]} with min <= max.
void read_box(const YamlReader& r, const YAML::Node& node, const std::string& path, glm::dvec3& lo,
              glm::dvec3& hi) {
  r.require_map(node, path, {"min", "max"});
  lo = read_coordinates(r, r.required(node, path, "min"), YamlReader::child(path, "min"));
  hi = read_coordinates(r, r.required(node, path, "max"), YamlReader::child(path, "max"));
  if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z))
    r.fail(node, path, path + ": min must not exceed max in any coordinate");
}

void generate_objects(const YamlReader& r, const YAML::Node& g, PrototypeCatalog& catalog,
                      Scene& scene) {
  const std::string path = "objects.generate";
  r.require_map(g, path, {"count", "seed", "prototype", "faces", "position", "angles"});
  const std::int64_t count =
      r.integer(r.required(g, path, "count"), YamlReader::child(path, "count"), 1, 100000000);
  const std::int64_t seed =
      r.integer(r.required(g, path, "seed"), YamlReader::child(path, "seed"), 0, INT64_MAX);
  const YAML::Node proto_node = r.optional(g, path, "prototype");
  const YAML::Node faces_node = r.optional(g, path, "faces");
  if (proto_node && faces_node)
    r.fail(faces_node, path, path + ": give either prototype or faces, not both");
  std::string name;
  if (faces_node) {
    name = "faces" + std::to_string(r.integer(faces_node, YamlReader::child(path, "faces"), 4,
                                              kMaxBuiltinFaces));
  } else if (proto_node) {
    name = r.string(proto_node, YamlReader::child(path, "prototype"));
  } else {
    r.fail(g, path, path + ": missing key 'prototype' or 'faces'");
  }
  const std::optional<std::uint32_t> prototype = catalog.find(name);
  if (!prototype)
    r.fail(proto_node ? proto_node : faces_node, path, path + ": unknown prototype '" + name + "'");

  glm::dvec3 pos_lo, pos_hi;
  read_box(r, r.required(g, path, "position"), YamlReader::child(path, "position"), pos_lo, pos_hi);
  glm::dvec3 ang_lo(0.0), ang_hi(0.0);
  if (const YAML::Node angles = r.optional(g, path, "angles"))
    read_box(r, angles, YamlReader::child(path, "angles"), ang_lo, ang_hi);

  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  const auto draw = [&rng](const glm::dvec3& lo, const glm::dvec3& hi) {
    glm::dvec3 v;
    for (int c = 0; c < 3; ++c) v[c] = lo[c] + unit_uniform(rng) * (hi[c] - lo[c]);
    return v;
  };
  scene.objects.reserve(static_cast<std::size_t>(count));
  for (std::int64_t i = 0; i < count; ++i) {
    Object o;
    o.prototype = *prototype;
    o.position = draw(pos_lo, pos_hi);
    o.angles_deg = draw(ang_lo, ang_hi);
    scene.objects.push_back(o);
  }
  scene.generator_seed = static_cast<std::uint64_t>(seed);
}

void parse_objects(const YamlReader& r, const YAML::Node& node, PrototypeCatalog& catalog,
                   const std::string& scene_dir, Scene& scene) {
  if (node.IsMap() && node["generate"]) {
    r.require_map(node, "objects", {"generate"});
    generate_objects(r, node["generate"], catalog, scene);
    return;
  }
  if (node.IsMap()) {
    r.require_map(node, "objects", {"file"});
    const YAML::Node file_node = r.required(node, "objects", "file");
    const std::string name = r.string(file_node, "objects.file");
    if (name.empty()) r.fail(file_node, "objects.file", "objects.file is empty");
    const std::string path = path_join(scene_dir, name);
    std::string text;
    try {
      text = read_text_file(path);
    } catch (const InputError& e) {
      r.fail(file_node, "objects.file", "objects.file: " + e.reason());
    }
    load_object_table(path, normalise_line_ends(std::move(text)), catalog, scene.objects);
    return;
  }
  if (!node.IsSequence())
    r.fail(node, "objects",
           "objects must be a list of {prototype, position, angles}, {file: ...} or "
           "{generate: ...}");
  scene.objects.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = YamlReader::element("objects", i);
    const YAML::Node o = node[i];
    r.require_map(o, path, {"prototype", "position", "angles"});
    Object object;
    const YAML::Node proto = r.required(o, path, "prototype");
    const std::string name = r.string(proto, YamlReader::child(path, "prototype"));
    const std::optional<std::uint32_t> found = catalog.find(name);
    if (!found) r.fail(proto, path, path + ": unknown prototype '" + name + "'");
    object.prototype = *found;
    object.position =
        read_coordinates(r, r.required(o, path, "position"), YamlReader::child(path, "position"));
    if (const YAML::Node angles = r.optional(o, path, "angles"))
      object.angles_deg = r.vec3(angles, YamlReader::child(path, "angles"));
    scene.objects.push_back(object);
  }
}

void parse_rays(const YamlReader& r, const YAML::Node& node, Scene& scene) {
  r.require_sequence(node, "rays");
  scene.rays.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = YamlReader::element("rays", i);
    const YAML::Node ray_node = node[i];
    r.require_map(ray_node, path, {"origin", "direction"});
    Ray ray;
    ray.origin = read_coordinates(r, r.required(ray_node, path, "origin"),
                                  YamlReader::child(path, "origin"));
    const YAML::Node dir = r.required(ray_node, path, "direction");
    ray.direction = read_coordinates(r, dir, YamlReader::child(path, "direction"));
    if (ray.direction == glm::dvec3(0.0)) r.fail(dir, path, path + ".direction is zero");
    const double length = std::sqrt(dot3(ray.direction, ray.direction));
    if (!(length >= kMinDirectionLength))
      r.fail(dir, path,
             path + ".direction has length " + fmt(length) +
                 ", below the supported 1e-9 (see docs/format.md)");
    scene.rays.push_back(ray);
  }
}

void parse_camera(const YamlReader& r, const YAML::Node& node, Scene& scene) {
  r.require_map(node, "camera", {"eye", "look_at", "up", "fov_deg", "width", "height"});
  Camera cam;
  cam.eye = read_coordinates(r, r.required(node, "camera", "eye"), "camera.eye");
  const YAML::Node look = r.required(node, "camera", "look_at");
  cam.look_at = read_coordinates(r, look, "camera.look_at");
  const YAML::Node up = r.required(node, "camera", "up");
  cam.up = read_coordinates(r, up, "camera.up");
  const YAML::Node fov = r.required(node, "camera", "fov_deg");
  cam.fov_deg = r.finite_double(fov, "camera.fov_deg");
  if (!(cam.fov_deg > 0.0 && cam.fov_deg < 180.0))
    r.fail(fov, "camera.fov_deg",
           "camera.fov_deg must be between 0 and 180 (exclusive), not " + fmt(cam.fov_deg));
  constexpr std::int64_t kMaxPixels = 1 << 16;
  cam.width = static_cast<int>(
      r.integer(r.required(node, "camera", "width"), "camera.width", 1, kMaxPixels));
  cam.height = static_cast<int>(
      r.integer(r.required(node, "camera", "height"), "camera.height", 1, kMaxPixels));
  // Each side alone may be long, but the image is one ray per pixel held in memory at once.
  constexpr std::int64_t kMaxRays = std::int64_t{1} << 24;
  if (std::int64_t{cam.width} * cam.height > kMaxRays)
    r.fail(node, "camera",
           "camera: " + std::to_string(cam.width) + " x " + std::to_string(cam.height) +
               " pixels is more than the 16777216 (4096 x 4096) rays one run holds");

  const glm::dvec3 view = cam.look_at - cam.eye;
  if (view == glm::dvec3(0.0)) r.fail(look, "camera.look_at", "camera.look_at equals camera.eye");
  if (!std::isfinite(dot3(view, view)))
    r.fail(look, "camera.look_at", "camera.look_at - camera.eye overflows");
  if (cam.up == glm::dvec3(0.0)) r.fail(up, "camera.up", "camera.up is zero");
  const glm::dvec3 forward = unit(view);
  const glm::dvec3 side = glm::cross(forward, unit(cam.up));
  if (!(std::sqrt(dot3(side, side)) > 1e-12))
    r.fail(up, "camera.up", "camera.up is parallel to the view direction");
  scene.camera = cam;
  scene.rays = camera_rays(cam);
}

}  // namespace

std::vector<Ray> camera_rays(const Camera& camera) {
  const glm::dvec3 forward = unit(camera.look_at - camera.eye);
  const glm::dvec3 right = unit(glm::cross(forward, camera.up));
  const glm::dvec3 true_up = glm::cross(right, forward);
  const double half_h = std::tan(camera.fov_deg / 2.0 * (kPi / 180.0));
  const double aspect = static_cast<double>(camera.width) / static_cast<double>(camera.height);
  std::vector<Ray> rays;
  rays.reserve(static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height));
  for (int j = 0; j < camera.height; ++j) {
    const double w = (1.0 - (j + 0.5) / camera.height * 2.0) * half_h;
    for (int i = 0; i < camera.width; ++i) {
      const double u = ((i + 0.5) / camera.width * 2.0 - 1.0) * half_h * aspect;
      rays.push_back({camera.eye, forward + u * right + w * true_up});
    }
  }
  return rays;
}

Scene load_scene(const std::string& path, const std::vector<KeyOverride>& overrides) {
  return load_scene_text(read_text_file(path), path, overrides);
}

Scene load_scene_text(const std::string& yaml_text, const std::string& file,
                      const std::vector<KeyOverride>& overrides) {
  const YAML::Node root = yaml_load_text(yaml_text, file);
  YamlReader r(file);
  if (root.IsNull() && overrides.empty()) throw InputError(file, 0, "the scene is empty");
  for (const KeyOverride& ov : overrides)
    apply_override(root, ov, "--scene-set " + ov.key + "=" + ov.value, r);
  r.require_map(root, "", {"prototypes", "objects", "rays", "camera"});

  Scene scene;
  scene.file = file;
  PrototypeCatalog catalog(scene, r);
  // Built-in prototypes make the prototypes section optional.
  if (const YAML::Node protos = r.optional(root, "", "prototypes"))
    parse_prototypes(r, protos, catalog);
  parse_objects(r, r.required(root, "", "objects"), catalog, path_directory(file), scene);

  const YAML::Node rays = r.optional(root, "", "rays");
  const YAML::Node camera = r.optional(root, "", "camera");
  if (rays && camera) r.fail(camera, "camera", "a scene has either rays or camera, not both");
  if (rays) {
    parse_rays(r, rays, scene);
  } else if (camera) {
    parse_camera(r, camera, scene);
  } else {
    r.fail(root, "", "missing key 'rays' or 'camera'");
  }
  return scene;
}

std::string object_table_csv(const Scene& scene) {
  std::string out = std::string(kObjectTableHeader) + "\n";
  out.reserve(out.size() + scene.objects.size() * 120);
  for (const Object& o : scene.objects) {
    out += scene.prototypes[o.prototype].name;
    for (double v : {o.position.x, o.position.y, o.position.z, o.angles_deg.x, o.angles_deg.y,
                     o.angles_deg.z}) {
      out += ',';
      out += fmt(v);
    }
    out += '\n';
  }
  return out;
}

namespace {

// The writer's parts: the prototypes, and the camera or the rays.
std::string prototypes_yaml(const Scene& scene) {
  std::string out = "prototypes:\n";
  for (const Prototype& p : scene.prototypes) {
    out += "  " + p.name + ":\n    vertices:\n";
    for (const glm::dvec3& v : p.vertices) out += "      - " + fmt(v) + "\n";
    out += "    faces:\n";
    for (const Face& f : p.faces) {
      std::string loop = "[";
      for (std::size_t i = 0; i < f.loop.size(); ++i)
        loop += (i ? ", " : "") + std::to_string(f.loop[i]);
      loop += "]";
      out += f.given_normal ? "      - {loop: " + loop + ", normal: " + fmt(*f.given_normal) + "}\n"
                            : "      - " + loop + "\n";
    }
  }
  return out;
}

std::string view_yaml(const Scene& scene) {
  if (scene.camera) {
    const Camera& c = *scene.camera;
    return "camera: {eye: " + fmt(c.eye) + ", look_at: " + fmt(c.look_at) + ", up: " + fmt(c.up) +
           ", fov_deg: " + fmt(c.fov_deg) + ", width: " + std::to_string(c.width) +
           ", height: " + std::to_string(c.height) + "}\n";
  }
  std::string out = "rays:\n";
  for (const Ray& ray : scene.rays)
    out += "  - {origin: " + fmt(ray.origin) + ", direction: " + fmt(ray.direction) + "}\n";
  return out;
}

}  // namespace

std::string scene_yaml_with_table(const Scene& scene, const std::string& table_name) {
  std::string out = "# Written by `raycross scene` from " + scene.file + "\n";
  if (scene.generator_seed)
    out += "# objects generated with seed " + std::to_string(*scene.generator_seed) + "\n";
  out += prototypes_yaml(scene);
  out += "objects: {file: " + table_name + "}\n";
  return out + view_yaml(scene);
}

std::string scene_yaml(const Scene& scene, const std::string& comment) {
  std::string out;
  std::size_t start = 0;
  while (start < comment.size()) {
    const std::size_t end = std::min(comment.find('\n', start), comment.size());
    out += "# " + comment.substr(start, end - start) + "\n";
    start = end + 1;
  }
  out += prototypes_yaml(scene);
  if (scene.objects.empty()) out += "objects: []\n";
  if (!scene.objects.empty()) out += "objects:\n";
  for (const Object& o : scene.objects)
    out += "  - {prototype: " + scene.prototypes[o.prototype].name +
           ", position: " + fmt(o.position) + ", angles: " + fmt(o.angles_deg) + "}\n";
  return out + view_yaml(scene);
}

}  // namespace raycross
