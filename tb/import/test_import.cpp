// `raycross import` on model files the tests write: the faces a box gets, node transforms as
// positions and angles (shared meshes, scale, mirror, hierarchy), every vertex inside its
// object, the camera, and the bad meshes: each a clear error with exit 2 and nothing written,
// or one bad part skipped and named.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "common/cli_util.h"
#include "import/model_files.h"
#include "import/model_import.h"
#include "input/scene.h"

namespace raycross {
namespace {

using tb::Outcome;
using tb::TempDir;

constexpr double kPi = 3.14159265358979323846;

tb::TestMesh tetrahedron(glm::vec3 at, float s) {
  tb::TestMesh m;
  m.positions = {at, at + glm::vec3(s, 0, 0), at + glm::vec3(0, s, 0), at + glm::vec3(0, 0, s)};
  m.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return m;
}

// Every vertex of each node's mesh, in the world, inside the node's object (the first object
// of the node's prototype group, found by trying them all), to `tol` of the part's size.
void expect_vertices_inside(const Scene& scene, const std::vector<tb::TestMesh>& meshes,
                            const std::vector<tb::TestNode>& nodes, double tol) {
  std::vector<glm::dmat4> global(nodes.size(), glm::dmat4(1.0));
  // Nodes are written parents first in these tests.
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    global[n] = global[n] * nodes[n].matrix;
    for (int c : nodes[n].children) global[static_cast<std::size_t>(c)] = global[n];
  }
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    if (nodes[n].mesh < 0) continue;
    bool found = false;
    for (const Object& o : scene.objects) {
      double worst = -1e300, size = 0.0;
      const auto& pos = meshes[static_cast<std::size_t>(nodes[n].mesh)].positions;
      for (const glm::vec3& p : pos) {
        const glm::dvec3 w = glm::dvec3(global[n] * glm::dvec4(glm::dvec3(p), 1.0));
        worst = std::max(worst, tb::outside_by(scene, o, w));
        size = std::max(size, glm::length(glm::dvec3(p) - glm::dvec3(pos[0])));
      }
      if (worst <= tol * size * 4.0) found = true;
    }
    EXPECT_TRUE(found) << "node " << n << " has no object that contains its vertices";
  }
}

struct Imported {
  Outcome outcome;
  Scene scene;
  nlohmann::json report;
};

Imported import(const TempDir& tmp, const std::string& model, std::vector<std::string> extra = {}) {
  Imported r;
  std::vector<std::string> args = {"import",   model,
                                   "--out",    (tmp / "scene.yaml").string(),
                                   "--report", (tmp / "report.json").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  r.outcome = tb::run_raycross(args, tmp);
  if (r.outcome.status == 0) {
    r.scene = load_scene((tmp / "scene.yaml").string());
    r.report = nlohmann::json::parse(tb::slurp(tmp / "report.json"));
  }
  return r;
}

TEST(Import, AnObjBoxIsOnePrototypeOfSixFacesInItsOwnCoordinates) {
  TempDir tmp;
  tb::write_file(tmp / "box.obj",
                 "v 10 20 30\nv 12 20 30\nv 12 23 30\nv 10 23 30\n"
                 "v 10 20 34\nv 12 20 34\nv 12 23 34\nv 10 23 34\n"
                 "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const Imported r = import(tmp, (tmp / "box.obj").string());
  ASSERT_EQ(r.outcome.status, 0) << r.outcome.err;
  ASSERT_EQ(r.scene.prototypes.size(), 1u);
  EXPECT_EQ(r.scene.prototypes[0].faces.size(), 6u);
  ASSERT_EQ(r.scene.objects.size(), 1u);
  // No rescaling or recentring of the world: the object sits at the box's centre.
  EXPECT_EQ(r.scene.objects[0].position, glm::dvec3(11.0, 21.5, 32.0));
  EXPECT_EQ(r.scene.objects[0].angles_deg, glm::dvec3(0.0));
  EXPECT_EQ(r.report["faces"]["max"], 6);
  EXPECT_EQ(r.scene.rays.size(), 3u);  // no --camera: three rays through the centre
  // The rays through the centre hit it; the run accepts the scene.
  const Outcome run = tb::run_raycross(
      {"run", "--config", tb::source_path("configs/default.yaml"), "--scene",
       (tmp / "scene.yaml").string(), "--out", (tmp / "run").string(), "--strict-exact"},
      tmp);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(tb::slurp(tmp / "run" / "results.csv").find("\n0,1,0,"), std::string::npos);
}

TEST(Import, SharedMeshesScaledRotatedAndMirroredNodes) {
  TempDir tmp;
  std::vector<tb::TestMesh> meshes = {tb::box_mesh({-1, -2, -0.5f}, {3, 2, 0.5f}),
                                      tetrahedron({0, 0, 0}, 2.0f)};
  const auto rotation = [](double deg, glm::dvec3 axis) {
    return glm::rotate(glm::dmat4(1.0), deg * kPi / 180.0, axis);
  };
  const auto move = [](glm::dvec3 t) { return glm::translate(glm::dmat4(1.0), t); };
  std::vector<tb::TestNode> nodes(7);
  nodes[0] = {0, move({5, 0, 0}) * rotation(30, {0, 0, 1}), {}};
  nodes[1] = {0, move({-5, 1, 2}) * rotation(70, {1, 2, 3}), {}};
  nodes[2] = {
      0,
      move({0, 8, 0}) * rotation(-20, {0, 1, 0}) * glm::scale(glm::dmat4(1.0), glm::dvec3(2, 1, 1)),
      {}};  // its own prototype
  nodes[3] = {
      1, move({0, -6, 0}) * glm::scale(glm::dmat4(1.0), glm::dvec3(-1, 1, 1)), {}};  // mirror
  nodes[4] = {-1, move({0, 0, 10}) * rotation(90, {0, 0, 1}), {5}};  // a parent without a mesh
  nodes[5] = {1, move({1, 0, 0}) * rotation(45, {1, 0, 0}), {}};
  nodes[6] = {0, move({0, 0, -9}) * rotation(90, {0, 1, 0}), {}};  // pitch 90: gimbal lock
  tb::write_file(tmp / "model.gltf", tb::gltf_text(meshes, nodes, {0, 1, 2, 3, 4, 6}));
  const Imported r = import(tmp, (tmp / "model.gltf").string());
  ASSERT_EQ(r.outcome.status, 0) << r.outcome.err;
  EXPECT_EQ(r.report["parts"], 2);
  EXPECT_EQ(r.report["node_uses"], 6);
  EXPECT_EQ(r.report["mirrored_objects"], 1);
  // The box: one prototype for the three unscaled nodes, one for the stretched one; the
  // tetrahedron: one plain, one mirrored.
  EXPECT_EQ(r.scene.prototypes.size(), 4u);
  EXPECT_EQ(r.scene.objects.size(), 6u);
  EXPECT_EQ(r.scene.prototypes[0].faces.size(), 6u);
  expect_vertices_inside(r.scene, meshes, nodes, kInstanceTolerance);
}

TEST(Import, TheCameraFramesTheModel) {
  TempDir tmp;
  tb::write_file(tmp / "t.stl",
                 "solid t\n"
                 "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 100 0\nvertex 100 0 0\n"
                 "endloop\nendfacet\n"
                 "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 100 0 0\nvertex 0 0 100\n"
                 "endloop\nendfacet\n"
                 "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 100\nvertex 0 100 0\n"
                 "endloop\nendfacet\n"
                 "facet normal 1 1 1\nouter loop\nvertex 100 0 0\nvertex 0 100 0\nvertex 0 0 100\n"
                 "endloop\nendfacet\nendsolid t\n");
  const Imported r = import(tmp, (tmp / "t.stl").string(), {"--camera", "40,30"});
  ASSERT_EQ(r.outcome.status, 0) << r.outcome.err;
  ASSERT_TRUE(r.scene.camera);
  EXPECT_EQ(r.scene.camera->width, 40);
  EXPECT_EQ(r.scene.camera->height, 30);
  EXPECT_EQ(r.scene.rays.size(), 1200u);
  // Every vertex is in front of the eye and within the field of view.
  const Camera& c = *r.scene.camera;
  const glm::dvec3 forward = glm::normalize(c.look_at - c.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, c.up));
  const glm::dvec3 up = glm::cross(right, forward);
  const double tan_v = std::tan(c.fov_deg / 2 * kPi / 180), tan_h = tan_v * 40.0 / 30.0;
  for (glm::dvec3 v :
       {glm::dvec3(0, 0, 0), glm::dvec3(100, 0, 0), glm::dvec3(0, 100, 0), glm::dvec3(0, 0, 100)}) {
    const glm::dvec3 d = v - c.eye;
    const double depth = glm::dot(d, forward);
    ASSERT_GT(depth, 0.0);
    EXPECT_LT(std::abs(glm::dot(d, right)) / depth, tan_h);
    EXPECT_LT(std::abs(glm::dot(d, up)) / depth, tan_v);
  }
  // The model fills a fair part of the picture: a run hits some rays and misses others.
  const Outcome run =
      tb::run_raycross({"run", "--config", tb::source_path("configs/default.yaml"), "--scene",
                        (tmp / "scene.yaml").string(), "--out", (tmp / "run").string()},
                       tmp);
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json stats = nlohmann::json::parse(tb::slurp(tmp / "run" / "stats.json"));
  EXPECT_GT(stats["rays_hit"].get<int>(), 100);
  EXPECT_LT(stats["rays_hit"].get<int>(), 1100);
}

TEST(Import, TheSameModelGivesTheSameSceneBitForBit) {
  TempDir a, b;
  std::vector<tb::TestMesh> meshes = {tetrahedron({1, 2, 3}, 0.7f)};
  std::vector<tb::TestNode> nodes = {
      {0, glm::rotate(glm::dmat4(1.0), 0.3, glm::dvec3(1, 1, 0)), {}}};
  const std::string model = tb::gltf_text(meshes, nodes, {0});
  tb::write_file(a / "m.gltf", model);
  tb::write_file(b / "m.gltf", model);
  ASSERT_EQ(import(a, (a / "m.gltf").string()).outcome.status, 0);
  ASSERT_EQ(import(b, (b / "m.gltf").string()).outcome.status, 0);
  const std::string sa = tb::slurp(a / "scene.yaml"), sb = tb::slurp(b / "scene.yaml");
  // The comment names the model's path; the rest is identical.
  EXPECT_EQ(sa.substr(sa.find('\n')), sb.substr(sb.find('\n')));
}

// ---- bad meshes -----------------------------------------------------------------------------

void expect_refused(const TempDir& tmp, const std::string& model, const std::string& fragment,
                    std::vector<std::string> extra = {}) {
  const Imported r = import(tmp, model, extra);
  EXPECT_EQ(r.outcome.status, 2) << r.outcome.out << r.outcome.err;
  EXPECT_EQ(r.outcome.err.rfind("error: ", 0), 0u) << r.outcome.err;
  EXPECT_NE(r.outcome.err.find(fragment), std::string::npos) << r.outcome.err;
  EXPECT_FALSE(tb::fs::exists(tmp / "scene.yaml"));
  EXPECT_FALSE(tb::fs::exists(tmp / "scene.yaml.partial"));
  EXPECT_FALSE(tb::fs::exists(tmp / "report.json"));
}

TEST(ImportErrors, AnEmptyFile) {
  TempDir tmp;
  tb::write_file(tmp / "empty.obj", "");
  expect_refused(tmp, (tmp / "empty.obj").string(),
                 (tmp / "empty.obj").string() + ": the file is empty");
}

TEST(ImportErrors, AMeshWithNoFaces) {
  TempDir tmp;
  tb::write_file(tmp / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\np 1 2 3 4\n");
  expect_refused(tmp, (tmp / "points.obj").string(), "points.obj: ");
}

TEST(ImportErrors, AFlatPartAlone) {
  TempDir tmp;
  tb::write_file(tmp / "flat.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  expect_refused(tmp, (tmp / "flat.obj").string(), "no part could be imported");
}

TEST(ImportErrors, AFormatAssimpCannotRead) {
  TempDir tmp;
  tb::write_file(tmp / "bad.ply",
                 "ply\nformat ascii 1.0\nelement vertex banana\nend_header\n1 2 3\n");
  expect_refused(tmp, (tmp / "bad.ply").string(), "bad.ply: Assimp cannot read it");
  tb::write_file(tmp / "bad.glb", std::string("glTF\x02\0\0\0garbage", 15));
  expect_refused(tmp, (tmp / "bad.glb").string(), "bad.glb: ");
  tb::write_file(tmp / "model.xyz", "1 2 3\n");
  expect_refused(tmp, (tmp / "model.xyz").string(), "unsupported format '.xyz'");
  expect_refused(tmp, (tmp / "missing.obj").string(), "missing.obj: cannot open the file");
}

TEST(ImportErrors, BadOptions) {
  TempDir tmp;
  tb::write_file(tmp / "t.obj",
                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  expect_refused(tmp, (tmp / "t.obj").string(), "expected W,H", {"--camera", "40x30"});
  expect_refused(tmp, (tmp / "t.obj").string(), "1 to 65536", {"--camera", "0,30"});
  expect_refused(tmp, (tmp / "t.obj").string(), "4096 x 4096", {"--camera", "8000,8000"});
  setenv("RAYCROSS_PYTHON", (tmp / "no-such-python").string().c_str(), 1);
  expect_refused(tmp, (tmp / "t.obj").string(), "CoACD", {"--decompose", "acd"});
  unsetenv("RAYCROSS_PYTHON");
}

TEST(ImportErrors, OneFlatPartAmongGoodOnesIsSkippedAndNamed) {
  TempDir tmp;
  tb::write_file(tmp / "parts.obj",
                 "o good\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
                 "o flat\nv 5 0 0\nv 6 0 0\nv 6 1 0\nv 5 1 0\nf 5 6 7 8\n"
                 "o line\nv 9 0 0\nv 10 0 0\nv 11 0 0\nv 12 0 0\nf 9 10 11\nf 9 11 12\n");
  const Imported r = import(tmp, (tmp / "parts.obj").string());
  ASSERT_EQ(r.outcome.status, 0) << r.outcome.err;
  EXPECT_EQ(r.scene.objects.size(), 1u);
  ASSERT_EQ(r.report["skipped"].size(), 2u);
  EXPECT_NE(r.report["skipped"][0]["part"].get<std::string>().find("flat"), std::string::npos);
  EXPECT_NE(r.report["skipped"][0]["reason"].get<std::string>().find("not a solid"),
            std::string::npos);
  EXPECT_NE(
      r.outcome.err.find("warning: " + (tmp / "parts.obj").string() + ": mesh 1 'flat' skipped"),
      std::string::npos)
      << r.outcome.err;
  EXPECT_NE(r.outcome.err.find("'line' skipped"), std::string::npos) << r.outcome.err;
}

TEST(ImportErrors, ANonManifoldSelfIntersectingPartBecomesItsHull) {
  TempDir tmp;
  // Two tetrahedra sharing one edge (non-manifold there), one piercing the other's faces, and a
  // dangling triangle: no solid as a mesh, but its hull is one.
  tb::write_file(tmp / "tangle.obj",
                 "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 0 0 2\nv 1 1 -1\nv 1 1 3\nv 3 3 3\n"
                 "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
                 "f 1 2 5\nf 1 5 6\nf 2 6 5\nf 1 6 2\n"
                 "f 4 6 7\n");
  const Imported r = import(tmp, (tmp / "tangle.obj").string());
  ASSERT_EQ(r.outcome.status, 0) << r.outcome.err;
  ASSERT_EQ(r.report["open_parts"].size(), 1u);
  EXPECT_NE(r.outcome.err.find("open or non-manifold"), std::string::npos) << r.outcome.err;
  ASSERT_EQ(r.scene.objects.size(), 1u);
  const double size = std::sqrt(27.0);
  for (glm::dvec3 v :
       {glm::dvec3(0, 0, 0), glm::dvec3(2, 0, 0), glm::dvec3(0, 2, 0), glm::dvec3(0, 0, 2),
        glm::dvec3(1, 1, -1), glm::dvec3(1, 1, 3), glm::dvec3(3, 3, 3)})
    EXPECT_LE(tb::outside_by(r.scene, r.scene.objects[0], v), 1e-9 * size);
}

TEST(ImportErrors, AnExistingSceneIsKeptWhenTheImportFails) {
  TempDir tmp;
  tb::write_file(tmp / "scene.yaml", "kept\n");
  tb::write_file(tmp / "empty.obj", "");
  const Imported r = import(tmp, (tmp / "empty.obj").string());
  EXPECT_EQ(r.outcome.status, 2);
  EXPECT_EQ(tb::slurp(tmp / "scene.yaml"), "kept\n");
}

}  // namespace
}  // namespace raycross
