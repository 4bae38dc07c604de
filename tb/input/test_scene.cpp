// Scene loading (docs/format.md §2): the exact face data the CR block consumes, objects, rays and
// camera rays, and the shipped scenes. Rejections are in test_scene_reject.cpp, object tables in
// test_object_table.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "common/cli_util.h"
#include "common/cube_scene.h"
#include "input/scene.h"
#include "util/input_error.h"

namespace fs = std::filesystem;
using namespace raycross;
using raycross::tb::camera_scene;
using raycross::tb::CubeScene;

namespace {

// ---- the CR/CROSS rules of docs/format.md §1, written out plainly, to check hand-made answers --

struct RefResult {
  bool hit = false;
  int object = -1, face = -1;
  double t = 0.0;
  int hits = 0;
};

RefResult reference_trace(const Scene& scene, const Ray& ray) {
  RefResult best;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const Object& obj = scene.objects[k];
    const double deg = 3.14159265358979323846 / 180.0;
    const double p = obj.angles_deg.x * deg, th = obj.angles_deg.y * deg,
                 g = obj.angles_deg.z * deg;
    const double cp = std::cos(p), sp = std::sin(p), ct = std::cos(th), st = std::sin(th),
                 cg = std::cos(g), sg = std::sin(g);
    const glm::dvec3 rows[3] = {{ct * cp, ct * sp, -st},
                                {sg * st * cp - cg * sp, sg * st * sp + cg * cp, sg * ct},
                                {cg * st * cp + sg * sp, cg * st * sp - sg * cp, cg * ct}};
    const glm::dvec3 rel = ray.origin - obj.position;
    glm::dvec3 o, v;
    for (int i = 0; i < 3; ++i) {
      o[i] = glm::dot(rows[i], rel);
      v[i] = glm::dot(rows[i], ray.direction);
    }
    double t_in = -std::numeric_limits<double>::infinity();
    double t_out = std::numeric_limits<double>::infinity();
    int gin = -1;
    bool missed = false;
    const Prototype& proto = scene.prototypes[obj.prototype];
    for (std::size_t f = 0; f < proto.faces.size() && !missed; ++f) {
      const Face& face = proto.faces[f];
      const double dev = glm::dot(face.normal, o) + face.d;
      const double div = glm::dot(face.normal, v);
      if (div == 0.0) {
        missed = dev > 0.0;
      } else if (div < 0.0) {
        const double t = -dev / div;
        if (t > t_in) {
          t_in = t;
          gin = static_cast<int>(f);
        }
      } else {
        t_out = std::min(t_out, -dev / div);
      }
    }
    if (missed || !(t_in < t_out && t_in >= 0.0)) continue;
    ++best.hits;
    if (!best.hit || t_in < best.t) {
      best.hit = true;
      best.t = t_in;
      best.object = static_cast<int>(k);
      best.face = gin;
    }
  }
  return best;
}

std::string results_csv(const Scene& scene) {
  std::string out = "ray,hit,object,face,t,hits\n";
  for (std::size_t i = 0; i < scene.rays.size(); ++i) {
    const RefResult r = reference_trace(scene, scene.rays[i]);
    char t[40] = "";
    if (r.hit) std::snprintf(t, sizeof t, "%.17g", r.t);
    out += std::to_string(i) + "," + (r.hit ? "1" : "0") + "," + std::to_string(r.object) + "," +
           std::to_string(r.face) + "," + t + "," + std::to_string(r.hits) + "\n";
  }
  return out;
}

}  // namespace

// ---- face data -------------------------------------------------------------------------------

TEST(SceneFaces, CubeNormalsOffsetsAndFirstVerticesAreExact) {
  const Scene scene = load_scene_text(CubeScene().text(), "t.yaml");
  ASSERT_EQ(scene.prototypes.size(), 1u);
  const Prototype& p = scene.prototypes[0];
  EXPECT_EQ(p.name, "p");
  ASSERT_EQ(p.vertices.size(), 8u);
  ASSERT_EQ(p.faces.size(), 6u);
  const glm::dvec3 normals[6] = {{0, 0, 1},  {0, 0, -1}, {1, 0, 0},
                                 {-1, 0, 0}, {0, 1, 0},  {0, -1, 0}};
  const int first[6] = {4, 0, 1, 0, 2, 0};
  for (int f = 0; f < 6; ++f) {
    SCOPED_TRACE("face " + std::to_string(f));
    EXPECT_EQ(p.faces[f].normal, normals[f]);
    EXPECT_EQ(p.faces[f].d, -1.0);
    EXPECT_EQ(p.faces[f].p0, p.vertices[first[f]]);
  }
  EXPECT_EQ(p.faces[2].loop, (std::vector<int>{1, 2, 6, 5}));
}

TEST(SceneFaces, PlaneOffsetSumsXYFirstThenZ) {
  // ((x + y) + z) and (x + (y + z)) differ on these inputs.
  EXPECT_EQ(plane_offset({1, 1, 1}, {-1e16, 1e16, 1}), -1.0);
  EXPECT_EQ(plane_offset({1, 1, 1}, {1, 1e16, -1e16}), 0.0);
  EXPECT_EQ(plane_offset({0, 0, 1}, {5, 7, 2}), -2.0);
}

TEST(SceneFaces, SlantedFaceGetsUnitNewellNormalAndMatchingOffset) {
  CubeScene s;
  s.vertices = "[[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]";
  s.faces = {"[0, 1, 2]", "[0, 3, 1]", "[0, 2, 3]", "[1, 3, 2]"};
  const Scene scene = load_scene_text(s.text(), "t.yaml");
  const Prototype& p = scene.prototypes[0];
  ASSERT_EQ(p.faces.size(), 4u);
  const double k = 1.0 / std::sqrt(3.0);
  const glm::dvec3 expected[4] = {{k, k, -k}, {k, -k, k}, {-k, k, k}, {-k, -k, -k}};
  for (int f = 0; f < 4; ++f) {
    SCOPED_TRACE("face " + std::to_string(f));
    EXPECT_NEAR(glm::length(p.faces[f].normal), 1.0, 1e-15);
    EXPECT_NEAR(glm::distance(p.faces[f].normal, expected[f]), 0.0, 1e-15);
    EXPECT_EQ(p.faces[f].d, plane_offset(p.faces[f].normal, p.faces[f].p0));
    EXPECT_NEAR(p.faces[f].d, -k, 1e-15);
  }
}

TEST(SceneFaces, ExplicitNormalIsNormalisedAndUsed) {
  CubeScene s;
  s.faces[0] = "{loop: [4, 5, 6, 7], normal: [0, 0, 5]}";
  s.faces[3] = "{loop: [0, 4, 7, 3], normal: [-0.25, 0, 0]}";
  const Scene scene = load_scene_text(s.text(), "t.yaml");
  const Prototype& p = scene.prototypes[0];
  EXPECT_EQ(p.faces[0].normal, glm::dvec3(0, 0, 1));
  EXPECT_EQ(p.faces[0].d, -1.0);
  EXPECT_EQ(p.faces[0].loop, (std::vector<int>{4, 5, 6, 7}));
  EXPECT_EQ(p.faces[3].normal, glm::dvec3(-1, 0, 0));
  EXPECT_EQ(p.faces[3].p0, glm::dvec3(-1, -1, -1));
}

TEST(SceneFaces, ExplicitNormalSlightlyOffIsKeptAsGiven) {
  CubeScene s;
  s.faces[0] = "{loop: [4, 5, 6, 7], normal: [1e-8, 0, 1]}";
  const Scene scene = load_scene_text(s.text(), "t.yaml");
  const Face& f = scene.prototypes[0].faces[0];
  EXPECT_GT(f.normal.x, 0.0);  // the given normal, not Newell's (0, 0, 1)
  EXPECT_NEAR(f.normal.x, 1e-8, 1e-20);
  EXPECT_NEAR(glm::length(f.normal), 1.0, 1e-15);
  EXPECT_EQ(f.d, plane_offset(f.normal, f.p0));
}

TEST(SceneFaces, ExplicitNormalMapWithoutNormalUsesNewell) {
  CubeScene s;
  s.faces[1] = "{loop: [0, 3, 2, 1]}";
  const Scene scene = load_scene_text(s.text(), "t.yaml");
  EXPECT_EQ(scene.prototypes[0].faces[1].normal, glm::dvec3(0, 0, -1));
}

TEST(SceneFaces, NonPlanarityWithinToleranceIsAccepted) {
  CubeScene s;  // size = 2 sqrt 3, tolerance about 3.5e-9; move vertex 6 outward by 1e-10
  s.vertices =
      "[[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,1.0000000001], "
      "[-1,1,1]]";
  EXPECT_NO_THROW(load_scene_text(s.text(), "t.yaml"));
}

TEST(SceneFaces, CoplanarNeighbourFacesAreAccepted) {
  CubeScene s;  // the +z face split into two triangles
  s.faces[0] = "[4, 5, 6]";
  s.faces.push_back("[4, 6, 7]");
  const Scene scene = load_scene_text(s.text(), "t.yaml");
  EXPECT_EQ(scene.prototypes[0].faces.size(), 7u);
  EXPECT_EQ(scene.prototypes[0].faces[6].normal, glm::dvec3(0, 0, 1));
  EXPECT_EQ(scene.max_faces(), 7u);
}

// ---- objects, rays, camera -------------------------------------------------------------------

TEST(SceneObjects, PrototypeIndexFollowsTheMapOrderAndAnglesDefaultToZero) {
  const std::string text = R"(prototypes:
  b:
    vertices: [[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]
    faces: [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]
  a:
    vertices: [[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,1], [-1,1,1]]
    faces: [[4, 5, 6, 7], [0, 3, 2, 1], [1, 2, 6, 5], [0, 4, 7, 3], [2, 3, 7, 6], [0, 1, 5, 4]]
objects:
  - {prototype: a, position: [1, 2, 3], angles: [30, -45.5, 1e2]}
  - {prototype: b, position: [-1, 0.5, 1e-3]}
  - {prototype: a, position: [+4, 0, 0]}
rays:
  - {origin: [0, 0, 0], direction: [0, 0, 1]}
  - {origin: [1, 2, 3], direction: [-1, 0.25, 0]}
)";
  const Scene scene = load_scene_text(text, "dir/t.yaml");
  EXPECT_EQ(scene.file, "dir/t.yaml");
  ASSERT_EQ(scene.prototypes.size(), 2u);
  EXPECT_EQ(scene.prototypes[0].name, "b");
  EXPECT_EQ(scene.prototypes[1].name, "a");
  ASSERT_EQ(scene.objects.size(), 3u);
  EXPECT_EQ(scene.objects[0].prototype, 1u);
  EXPECT_EQ(scene.objects[0].position, glm::dvec3(1, 2, 3));
  EXPECT_EQ(scene.objects[0].angles_deg, glm::dvec3(30, -45.5, 100));
  EXPECT_EQ(scene.objects[1].prototype, 0u);
  EXPECT_EQ(scene.objects[1].position, glm::dvec3(-1, 0.5, 1e-3));
  EXPECT_EQ(scene.objects[1].angles_deg, glm::dvec3(0, 0, 0));
  EXPECT_EQ(scene.objects[2].position, glm::dvec3(4, 0, 0));
  ASSERT_EQ(scene.rays.size(), 2u);
  EXPECT_EQ(scene.rays[1].origin, glm::dvec3(1, 2, 3));
  EXPECT_EQ(scene.rays[1].direction, glm::dvec3(-1, 0.25, 0));
  EXPECT_FALSE(scene.camera.has_value());
  EXPECT_EQ(scene.max_faces(), 6u);
}

TEST(SceneObjects, EmptyObjectAndRayListsAreAllowed) {
  CubeScene s;
  s.objects.clear();
  s.tail = "rays: []\n";
  std::string text = s.text();
  text.replace(text.find("objects:\n"), 9, "objects: []\n");
  const Scene scene = load_scene_text(text, "t.yaml");
  EXPECT_TRUE(scene.objects.empty());
  EXPECT_TRUE(scene.rays.empty());
}

TEST(SceneCamera, TwoByTwoRaysByHand) {
  // forward +z, up +y: right = forward x up = -x, true up = +y. With fov 90, half_h = tan 45°
  // (h below); pixel centres are at u, w = -h/2 or +h/2, and
  // direction = (0, 0, 1) + u (-1, 0, 0) + w (0, 1, 0).
  const Scene scene = load_scene_text(
      camera_scene("{eye: [1, 2, 3], look_at: [1, 2, 13], up: [0, 1, 0], fov_deg: 90, width: 2, "
                   "height: 2}"),
      "t.yaml");
  const double h = std::tan(90.0 / 2.0 * (3.14159265358979323846 / 180.0));
  ASSERT_EQ(scene.rays.size(), 4u);
  const glm::dvec3 expected[4] = {
      {h / 2, h / 2, 1}, {-h / 2, h / 2, 1}, {h / 2, -h / 2, 1}, {-h / 2, -h / 2, 1}};
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE("ray " + std::to_string(k));
    EXPECT_EQ(scene.rays[k].origin, glm::dvec3(1, 2, 3));
    EXPECT_DOUBLE_EQ(scene.rays[k].direction.x, expected[k].x);
    EXPECT_DOUBLE_EQ(scene.rays[k].direction.y, expected[k].y);
    EXPECT_DOUBLE_EQ(scene.rays[k].direction.z, expected[k].z);
  }
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_EQ(scene.camera->width, 2);
  EXPECT_EQ(scene.camera->height, 2);
  EXPECT_EQ(scene.camera->fov_deg, 90.0);
  EXPECT_EQ(scene.camera->look_at, glm::dvec3(1, 2, 13));
}

TEST(SceneCamera, AspectRatioWidensTheHorizontalSpread) {
  // forward -z, up +y: right = +x. 4 x 2 pixels, fov 60: half_h = tan 30°, aspect 2.
  Camera cam;
  cam.eye = {0, 0, 0};
  cam.look_at = {0, 0, -2};
  cam.up = {0, 3, 0};
  cam.fov_deg = 60;
  cam.width = 4;
  cam.height = 2;
  const std::vector<Ray> rays = camera_rays(cam);
  ASSERT_EQ(rays.size(), 8u);
  const double h = std::tan(30.0 * (3.14159265358979323846 / 180.0));
  // pixel (0, 0): u = (0.125 * 2 - 1) * h * 2 = -1.5 h, w = 0.5 h
  EXPECT_DOUBLE_EQ(rays[0].direction.x, -1.5 * h);
  EXPECT_DOUBLE_EQ(rays[0].direction.y, 0.5 * h);
  EXPECT_DOUBLE_EQ(rays[0].direction.z, -1.0);
  // pixel (3, 1) = ray 7: u = +1.5 h, w = -0.5 h
  EXPECT_DOUBLE_EQ(rays[7].direction.x, 1.5 * h);
  EXPECT_DOUBLE_EQ(rays[7].direction.y, -0.5 * h);
  // pixel (2, 0) = ray 2: u = +0.5 h
  EXPECT_DOUBLE_EQ(rays[2].direction.x, 0.5 * h);
  EXPECT_DOUBLE_EQ(rays[2].direction.y, 0.5 * h);
}

// ---- shipped scenes --------------------------------------------------------------------------

TEST(ShippedScenes, EverySceneLoads) {
  const fs::path root = fs::path(tb::source_path("scenes"));
  ASSERT_TRUE(fs::is_directory(root)) << root;
  int count = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".yaml") continue;
    if (entry.path().filename() == "cases.yaml") continue;  // the stability catalogue
    SCOPED_TRACE(entry.path().string());
    try {
      const Scene scene = load_scene(entry.path().string());
      EXPECT_FALSE(scene.objects.empty());
      EXPECT_FALSE(scene.rays.empty());
    } catch (const InputError& e) {
      ADD_FAILURE() << e.message();
    }
    ++count;
  }
  EXPECT_GE(count, 11);
}

TEST(ShippedScenes, FaceCountScenesHaveTheirFaceCounts) {
  for (int faces : {4, 8, 12, 24, 36}) {
    const std::string path = tb::source_path("scenes/faces" + std::to_string(faces) + ".yaml");
    SCOPED_TRACE(path);
    const Scene scene = load_scene(path);
    EXPECT_EQ(scene.max_faces(), static_cast<std::size_t>(faces));
    ASSERT_EQ(scene.objects.size(), 1u);
    ASSERT_TRUE(scene.camera.has_value());
    EXPECT_EQ(scene.rays.size(), 16u * 12u);
  }
  const Scene mixed = load_scene(tb::source_path("scenes/mixed50.yaml"));
  EXPECT_EQ(mixed.objects.size(), 50u);
  EXPECT_EQ(mixed.rays.size(), 64u * 48u);
  EXPECT_EQ(mixed.max_faces(), 36u);
}

TEST(ShippedScenes, HandCheckedAnswersFollowTheSpecRules) {
  const fs::path dir = fs::path(tb::source_path("scenes")) / "checks";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    if (entry.path().filename() == "cases.yaml") continue;  // the stability catalogue
    SCOPED_TRACE(entry.path().string());
    fs::path expected = entry.path();
    expected.replace_extension(".expected.csv");
    ASSERT_TRUE(fs::exists(expected)) << expected;
    const Scene scene = load_scene(entry.path().string());
    EXPECT_EQ(results_csv(scene), tb::slurp(expected));
    ++count;
  }
  EXPECT_GE(count, 3);
}
