#include "import/model_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "import/convex_hull.h"
#include "import/decomposition.h"
#include "import/pose.h"
#include "input/scene.h"
#include "util/input_error.h"

namespace raycross {

namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

// One node's use of a mesh: the node's global transform x -> a x + t.
struct Instance {
  unsigned mesh = 0;
  glm::dmat3 a{1.0};
  glm::dvec3 t{0.0};
  std::string node;
};

// Instances of one mesh that share a prototype: a = rotation x residual for each.
struct Variant {
  glm::dmat3 residual{1.0};
  bool mirrored = false;
  std::vector<std::pair<std::size_t, glm::dmat3>> members;  // instance, its rotation
};

glm::dmat4 to_glm(const aiMatrix4x4& m) {
  // Assimp's matrices are row-major (a1..a4 the first row) and act on column vectors.
  glm::dmat4 g(1.0);
  const ai_real* e = &m.a1;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) g[c][r] = static_cast<double>(e[r * 4 + c]);
  return g;
}

void collect_instances(const aiNode* node, const glm::dmat4& parent, std::vector<Instance>& out,
                       int depth) {
  if (node == nullptr || depth > 1000) return;  // Assimp refuses cycles; a bound all the same
  const glm::dmat4 global = parent * to_glm(node->mTransformation);
  for (unsigned i = 0; i < node->mNumMeshes; ++i)
    out.push_back(
        {node->mMeshes[i], glm::dmat3(global), glm::dvec3(global[3]), node->mName.C_Str()});
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    collect_instances(node->mChildren[c], global, out, depth + 1);
}

double frobenius(const glm::dmat3& m) {
  double s = 0.0;
  for (int c = 0; c < 3; ++c) s += glm::dot(m[c], m[c]);
  return std::sqrt(s);
}

std::string part_label(unsigned index, const aiMesh* mesh) {
  const std::string name = mesh->mName.C_Str();
  return "mesh " + std::to_string(index) + (name.empty() ? "" : " '" + name + "'");
}

// A mesh's triangles as vertex positions with shared indices (equal positions joined), for the
// decomposition and the open-mesh check; polygons of more than three vertices are fans.
struct PartMesh {
  std::vector<glm::dvec3> points;
  std::vector<std::array<int, 3>> triangles;
  std::string error;
};

PartMesh part_mesh(const aiMesh* mesh) {
  PartMesh part;
  std::map<std::tuple<double, double, double>, int> index;
  std::vector<int> of_vertex(mesh->mNumVertices, -1);
  const auto point = [&](unsigned v) {
    if (of_vertex[v] >= 0) return of_vertex[v];
    const aiVector3D& p = mesh->mVertices[v];
    const glm::dvec3 d(p.x, p.y, p.z);
    const auto [it, inserted] =
        index.emplace(std::make_tuple(d.x, d.y, d.z), static_cast<int>(part.points.size()));
    if (inserted) part.points.push_back(d);
    return of_vertex[v] = it->second;
  };
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    const aiFace& face = mesh->mFaces[f];
    if (face.mNumIndices < 3) continue;
    for (unsigned i = 0; i < face.mNumIndices; ++i) {
      if (face.mIndices[i] >= mesh->mNumVertices) {
        part.error = "face " + std::to_string(f) + " has a vertex index out of range";
        return part;
      }
      const aiVector3D& p = mesh->mVertices[face.mIndices[i]];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        part.error = "face " + std::to_string(f) + " has a vertex that is not a finite number";
        return part;
      }
    }
    for (unsigned i = 1; i + 1 < face.mNumIndices; ++i)
      part.triangles.push_back(
          {point(face.mIndices[0]), point(face.mIndices[i]), point(face.mIndices[i + 1])});
  }
  if (part.triangles.empty())
    part.error = "it has no faces (" + std::to_string(mesh->mNumVertices) +
                 " vertices, points or lines only)";
  return part;
}

// Edges not shared by exactly two triangles: an open, non-manifold or inconsistent mesh.
std::size_t irregular_edges(const PartMesh& part) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : part.triangles)
    for (int i = 0; i < 3; ++i) {
      const int a = t[i], b = t[(i + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::size_t n = 0;
  for (const auto& [edge, count] : uses) n += count != 2 ? 1 : 0;
  return n;
}

// The loader's own checks (closed, convex, planar, outward, in range) on one prototype.
std::string loader_objection(const Prototype& proto) {
  Scene probe;
  probe.prototypes.push_back(proto);
  probe.rays.push_back({glm::dvec3(0.0), glm::dvec3(0.0, 0.0, 1.0)});
  try {
    load_scene_text(scene_yaml(probe, ""), "prototype");
  } catch (const InputError& e) {
    return e.reason();
  }
  return "";
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// The view direction from the model's centre to the eye: 30 degrees round from the front,
// 20 above, with the model's up axis (y for glTF and OBJ, unless the file says otherwise).
glm::dvec3 up_axis(const aiScene* scene) {
  int axis = 1, sign = 1;
  if (scene->mMetaData != nullptr) {
    int32_t value = 0;
    if (scene->mMetaData->Get("UpAxis", value) && value >= 0 && value <= 2) axis = value;
    if (scene->mMetaData->Get("UpAxisSign", value) && value == -1) sign = -1;
  }
  glm::dvec3 up(0.0);
  up[axis] = sign;
  return up;
}

void frame(Scene& scene, const ImportOptions& o, const glm::dvec3& lo, const glm::dvec3& hi,
           const glm::dvec3& up) {
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * glm::length(hi - lo), 1e-6);
  if (o.camera_width > 0) {
    // front: the axis after up in x, y, z order (z for y up); side completes a right-handed set.
    const int u = up.x != 0.0 ? 0 : up.y != 0.0 ? 1 : 2;
    glm::dvec3 front(0.0);
    front[(u + 2) % 3] = 1.0;
    const glm::dvec3 side = glm::cross(up, front);
    const double az = 30.0 * kPi / 180.0, el = 20.0 * kPi / 180.0;
    const glm::dvec3 dir =
        std::cos(el) * (std::cos(az) * front + std::sin(az) * side) + std::sin(el) * up;
    Camera cam;
    cam.fov_deg = 40.0;
    cam.width = o.camera_width;
    cam.height = o.camera_height;
    const double aspect = static_cast<double>(cam.width) / cam.height;
    const double half_v = cam.fov_deg / 2.0 * kPi / 180.0;
    const double half = std::min(half_v, std::atan(std::tan(half_v) * aspect));
    // The bounding sphere fills the narrower field of view, with a 5% margin.
    cam.eye = centre + dir * (1.05 * radius / std::sin(half));
    cam.look_at = centre;
    cam.up = up;
    scene.camera = cam;
    scene.rays = camera_rays(cam);
    return;
  }
  for (int axis = 0; axis < 3; ++axis) {
    glm::dvec3 d(0.0);
    d[axis] = 1.0;
    scene.rays.push_back({centre - 2.0 * radius * d, d});
  }
}

}  // namespace

std::string prototype_name(std::size_t mesh, const std::string& mesh_name, std::size_t variant,
                           std::size_t piece) {
  std::string name = "m" + std::to_string(mesh);
  std::string clean;
  for (char c : mesh_name) {
    if (clean.size() >= 24) break;
    clean += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  }
  if (!clean.empty()) name += "_" + clean;
  if (variant > 0) name += "_v" + std::to_string(variant);
  if (piece > 0) name += "_c" + std::to_string(piece);
  return name;
}

ImportedModel import_model(const ImportOptions& o) {
  const std::string& file = o.model_path;
  ImportedModel result;
  ImportReport& report = result.report;
  report.model = file;
  report.format = lower_extension(file);
  static const char* const kFormats[] = {".obj", ".ply", ".stl", ".off", ".gltf", ".glb"};
  if (std::find(std::begin(kFormats), std::end(kFormats), report.format) == std::end(kFormats))
    throw InputError(file, 0,
                     "unsupported format '" + report.format +
                         "' (raycross import reads .obj, .ply, .stl, .off, .gltf and .glb)");
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file, 0, "cannot open the file");
  if (fs::file_size(file, ec) == 0) throw InputError(file, 0, "the file is empty");

  Assimp::Importer importer;
  // Triangles only (polygons split, points and lines kept apart), checked by Assimp itself.
  const aiScene* model =
      importer.ReadFile(file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  if (model == nullptr)
    throw InputError(file, 0, std::string("Assimp cannot read it: ") + importer.GetErrorString());
  if ((model->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || model->mRootNode == nullptr)
    throw InputError(file, 0, "Assimp read it only in part (the model is incomplete)");

  std::vector<Instance> instances;
  collect_instances(model->mRootNode, glm::dmat4(1.0), instances, 0);
  std::map<unsigned, std::vector<std::size_t>> uses;  // mesh -> its instances, in node order
  for (std::size_t i = 0; i < instances.size(); ++i)
    if (instances[i].mesh < model->mNumMeshes) uses[instances[i].mesh].push_back(i);
  report.parts = uses.size();
  report.instances = instances.size();
  if (uses.empty()) throw InputError(file, 0, "the model has no meshes");

  Scene& scene = result.scene;
  scene.file = file;
  glm::dvec3 lo(INFINITY), hi(-INFINITY);

  for (const auto& [mesh_index, users] : uses) {
    const aiMesh* mesh = model->mMeshes[mesh_index];
    const std::string label = part_label(mesh_index, mesh);
    const PartMesh part = part_mesh(mesh);
    report.part_vertices.push_back(part.points.size());
    if (!part.error.empty()) {
      report.skipped.push_back({label, part.error});
      continue;
    }
    if (const std::size_t open = irregular_edges(part); open > 0)
      report.open_parts.push_back({label, open});

    // Group the nodes by residual: rotation x residual = the node's matrix, within tolerance.
    std::vector<Variant> variants;
    for (std::size_t i : users) {
      const glm::dmat3& a = instances[i].a;
      const bool mirrored = glm::determinant(a) < 0.0;
      bool joined = false;
      for (Variant& v : variants) {
        if (v.mirrored != mirrored) continue;
        const std::optional<glm::dmat3> r = nearest_rotation(a * glm::inverse(v.residual));
        if (!r || frobenius(*r * v.residual - a) > kInstanceTolerance * frobenius(a)) continue;
        v.members.push_back({i, *r});
        joined = true;
        break;
      }
      if (joined) continue;
      const std::optional<glm::dmat3> r = nearest_rotation(a);
      if (!r) {
        report.skipped.push_back({label + " in node '" + instances[i].node + "'",
                                  "its transform is singular or not finite"});
        continue;
      }
      Variant v;
      v.residual = glm::transpose(*r) * a;
      v.mirrored = mirrored;
      v.members.push_back({i, *r});
      variants.push_back(std::move(v));
    }

    for (std::size_t k = 0; k < variants.size(); ++k) {
      const Variant& v = variants[k];
      std::vector<glm::dvec3> points;
      points.reserve(part.points.size());
      for (const glm::dvec3& p : part.points) points.push_back(v.residual * p);
      std::string why;
      const std::vector<std::vector<glm::dvec3>> pieces = decompose(points, part.triangles, o, why);
      if (!why.empty()) {
        report.skipped.push_back({label, why});
        continue;
      }
      for (std::size_t c = 0; c < pieces.size(); ++c) {
        const ConvexHull hull = convex_hull(pieces[c]);
        const std::string piece_label =
            label + (pieces.size() > 1 ? " piece " + std::to_string(c) : "");
        if (!hull.error.empty()) {
          report.skipped.push_back(
              {piece_label, "it is not a solid (flat or degenerate): " + hull.error});
          continue;
        }
        // Centred on its bounding box, so that the prototype's own coordinates stay small
        // and the object's position is the part's centre in the world.
        glm::dvec3 plo = hull.vertices[0], phi = hull.vertices[0];
        for (const glm::dvec3& p : hull.vertices) {
          plo = glm::min(plo, p);
          phi = glm::max(phi, p);
        }
        const glm::dvec3 centre = 0.5 * (plo + phi);
        Prototype proto;
        proto.name = prototype_name(mesh_index, mesh->mName.C_Str(), k, c);
        for (const glm::dvec3& p : hull.vertices) proto.vertices.push_back(p - centre);
        for (const std::vector<int>& loop : hull.faces) {
          Face face;
          face.loop = loop;
          proto.faces.push_back(std::move(face));
        }
        if (const std::string objection = loader_objection(proto); !objection.empty()) {
          report.skipped.push_back(
              {piece_label, "its hull is not a valid prototype: " + objection});
          continue;
        }
        const auto index = static_cast<std::uint32_t>(scene.prototypes.size());
        report.faces.push_back(proto.faces.size());
        for (const auto& [instance, rotation] : v.members) {
          Object object;
          object.prototype = index;
          object.position = instances[instance].t + rotation * centre;
          object.angles_deg = angles_of(world_to_object(rotation));
          for (const glm::dvec3& x : proto.vertices) {
            const glm::dvec3 w = object.position + rotation * x;
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
          }
          if (v.mirrored) ++report.mirrored;
          scene.objects.push_back(object);
        }
        scene.prototypes.push_back(std::move(proto));
      }
    }
  }
  if (scene.objects.empty()) {
    std::string reason = "no part could be imported";
    if (!report.skipped.empty())
      reason += " (" + report.skipped[0].part + ": " + report.skipped[0].reason + ")";
    throw InputError(file, 0, reason);
  }
  frame(scene, o, lo, hi, up_axis(model));
  return result;
}

}  // namespace raycross
