// Scene loading (docs/format.md §2): every rejection rule with its line and reason, the exact face
// data the CR block consumes, camera rays, object tables, and the shipped scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "common/expect_input_error.h"
#include "input/scene.h"
#include "util/input_error.h"

namespace fs = std::filesystem;
using namespace raycross;

namespace {

std::optional<InputError> scene_error(const std::string& text) {
  return tb::input_error_of([&] { load_scene_text(text, "t.yaml"); });
}

// The error must name t.yaml, the given line and contain the fragment.
#define EXPECT_SCENE_ERROR(text, expected_line, fragment) \
  EXPECT_INPUT_ERROR(scene_error(text), text, "t.yaml", expected_line, fragment)

// A one-prototype scene around the format page's cube whose parts tests replace; it keeps track of
// the line each part lands on.
struct CubeScene {
  std::string vertices =
      "[[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,1], [-1,1,1]]";
  std::vector<std::string> faces = {"[4, 5, 6, 7]", "[0, 3, 2, 1]", "[1, 2, 6, 5]",
                                    "[0, 4, 7, 3]", "[2, 3, 7, 6]", "[0, 1, 5, 4]"};
  std::vector<std::string> objects = {"{prototype: p, position: [0, 0, 10]}"};
  std::string tail = "rays:\n  - {origin: [0, 0, 0], direction: [0, 0, 1]}\n";

  static constexpr int kVerticesLine = 3;
  static constexpr int kFacesLine = 4;
  int face_line(int f) const { return 5 + f; }
  int object_line(int k) const { return 6 + static_cast<int>(faces.size()) + k; }
  int tail_line(int k) const { return 6 + static_cast<int>(faces.size() + objects.size()) + k; }

  std::string text() const {
    std::string out = "prototypes:\n  p:\n    vertices: " + vertices + "\n    faces:\n";
    for (const std::string& f : faces) out += "      - " + f + "\n";
    out += "objects:\n";
    for (const std::string& o : objects) out += "  - " + o + "\n";
    return out + tail;
  }
};

std::string camera_scene(const std::string& camera) {
  CubeScene s;
  s.tail = "camera: " + camera + "\n";
  return s.text();
}
constexpr int kCameraLine = 13;  // the `camera:` line of camera_scene()

std::string source_dir() {
#ifdef RAYCROSS_SOURCE_DIR
  return RAYCROSS_SOURCE_DIR;
#else
  return ".";
#endif
}

// A fresh directory under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "raycross_scene_XXXXXX").string();
    const char* made = mkdtemp(pattern.data());
    if (made == nullptr) throw std::runtime_error("mkdtemp failed");
    m_path = made;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(m_path, ec);
  }
  std::string file(const std::string& name, const std::string& contents) const {
    const std::string path = (m_path / name).string();
    std::ofstream(path, std::ios::binary) << contents;
    return path;
  }
  const fs::path& path() const { return m_path; }

 private:
  fs::path m_path;
};

const std::string kCsvHeader = "prototype,x,y,z,psi,theta,gamma\n";

// Scene text whose objects come from a table; two prototypes so indices are checked.
std::string table_scene(const std::string& csv_name) {
  CubeScene s;
  std::string text = s.text();
  // a second prototype `q` (same cube) after `p`
  const std::string proto_q = "  q:\n    vertices: " + s.vertices + "\n    faces:\n" +
                              "      - [4, 5, 6, 7]\n      - [0, 3, 2, 1]\n      - [1, 2, 6, 5]\n"
                              "      - [0, 4, 7, 3]\n      - [2, 3, 7, 6]\n      - [0, 1, 5, 4]\n";
  const std::size_t objects = text.find("objects:");
  const std::size_t rays = text.find("rays:");
  return text.substr(0, objects) + proto_q + "objects: {file: " + csv_name + "}\n" +
         text.substr(rays);
}
constexpr int kTableFileLine = 20;  // `objects: {file: ...}` in table_scene()

// ---- the CR/CROSS rules of docs/format.md §1, written out plainly, to check the hand-made answers
// ------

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

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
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

// ---- rejections: geometry --------------------------------------------------------------------

TEST(SceneReject, FaceWithFewerThanThreeVertices) {
  CubeScene s;
  s.faces[2] = "[1, 2]";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(2), "at least 3");
}

TEST(SceneReject, VertexIndexOutOfRange) {
  CubeScene s;
  s.faces[3] = "[0, 4, 8, 3]";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(3), "out of range");
  s.faces[3] = "[0, 4, -1, 3]";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(3), "out of range");
}

TEST(SceneReject, VertexIndexNotAnInteger) {
  CubeScene s;
  s.faces[1] = "[0, 3, 2.5, 1]";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(1), "must be an integer");
}

TEST(SceneReject, RepeatedIndexInALoop) {
  CubeScene s;
  s.faces[1] = "[0, 3, 3, 1]";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(1), "repeated");
}

TEST(SceneReject, NonPlanarFace) {
  CubeScene s;
  s.vertices =
      "[[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,1.001], [-1,1,1]]";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(0), "not planar");
}

TEST(SceneReject, NonPlanarJustBeyondTolerance) {
  CubeScene s;  // tolerance about 3.5e-9 of the 2 sqrt 3 size: 1e-8 is beyond it
  s.vertices =
      "[[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,1.00000001], "
      "[-1,1,1]]";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(0), "not planar");
}

TEST(SceneReject, ZeroNormalOfCollinearVertices) {
  CubeScene s;
  s.vertices =
      "[[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,1], [-1,1,1], "
      "[0,-1,-1]]";
  s.faces[4] = "[0, 8, 1]";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(4), "zero normal");
}

TEST(SceneReject, NotClosed) {
  CubeScene s;
  s.faces.pop_back();  // drop the -y face: edge 4-5 of face 0 loses its partner 5-4
  const std::string text = s.text();
  EXPECT_SCENE_ERROR(text, s.face_line(0), "not closed");
  EXPECT_SCENE_ERROR(text, s.face_line(0), "edge 4-5");
}

TEST(SceneReject, EdgeUsedTwiceInTheSameDirection) {
  CubeScene s;
  s.faces.push_back("[4, 5, 6, 7]");  // face 6 repeats face 0
  EXPECT_SCENE_ERROR(s.text(), s.face_line(6), "edge 4-5 appears in faces 0 and 6");
}

TEST(SceneReject, SingleFaceNormalPointingInwards) {
  CubeScene s;
  s.faces[2] = "[5, 6, 2, 1]";  // +x face written clockwise
  EXPECT_SCENE_ERROR(s.text(), s.face_line(2), "points inwards");
}

TEST(SceneReject, AllNormalsPointingInwards) {
  CubeScene s;
  s.faces = {"[7, 6, 5, 4]", "[1, 2, 3, 0]", "[5, 6, 2, 1]",
             "[3, 7, 4, 0]", "[6, 7, 3, 2]", "[4, 5, 1, 0]"};
  EXPECT_SCENE_ERROR(s.text(), s.face_line(0), "inwards");
}

TEST(SceneReject, FlatClosedSurfaceHasZeroVolume) {
  CubeScene s;  // a unit square, covered on both sides by two triangles
  s.vertices = "[[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]";
  s.faces = {"[0, 1, 2]", "[0, 2, 3]", "[1, 0, 3]", "[1, 3, 2]"};
  EXPECT_SCENE_ERROR(s.text(), 2, "zero volume");
}

TEST(SceneReject, NotConvex) {
  CubeScene s;  // the +z face dented down to (0, 0, 0.5)
  s.vertices =
      "[[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,1], [-1,1,1], "
      "[0,0,0.5]]";
  s.faces = {"[4, 5, 8]",    "[5, 6, 8]",    "[6, 7, 8]",    "[7, 4, 8]",   "[0, 3, 2, 1]",
             "[1, 2, 6, 5]", "[0, 4, 7, 3]", "[2, 3, 7, 6]", "[0, 1, 5, 4]"};
  EXPECT_SCENE_ERROR(s.text(), s.face_line(0), "not convex: vertex 6");
}

TEST(SceneReject, FewerThanFourFaces) {
  CubeScene s;
  s.vertices = "[[0, 0, 0], [1, 0, 0], [0, 1, 0]]";
  s.faces = {"[0, 1, 2]", "[0, 2, 1]", "[1, 0, 2]"};
  const std::optional<InputError> e = scene_error(s.text());
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->reason().find("at least 4"), std::string::npos) << e->message();
  // reported at the faces list (yaml-cpp marks a block list at its first item)
  EXPECT_TRUE(e->line() == CubeScene::kFacesLine || e->line() == s.face_line(0)) << e->message();
}

TEST(SceneReject, FewerThanFourVertices) {
  CubeScene s;
  s.vertices = "[[0, 0, 0], [1, 0, 0], [0, 1, 0]]";
  s.faces = {"[0, 1, 2]", "[0, 2, 1]", "[1, 0, 2]", "[2, 1, 0]"};
  EXPECT_SCENE_ERROR(s.text(), CubeScene::kVerticesLine,
                     "3 vertices; a polyhedron needs at least 4");
}

TEST(SceneReject, ExplicitNormalAgainstTheLoop) {
  CubeScene s;
  s.faces[0] = "{loop: [4, 5, 6, 7], normal: [0, 0, -1]}";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(0), "disagrees");
  s.faces[0] = "{loop: [4, 5, 6, 7], normal: [0, 1e-3, 1]}";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(0), "disagrees");
  s.faces[0] = "{loop: [4, 5, 6, 7], normal: [0, 0, 0]}";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(0), "zero explicit normal");
}

TEST(SceneReject, FaceOfTheWrongShape) {
  CubeScene s;
  s.faces[5] = "7";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(5), "must be a list of vertex indices");
  s.faces[5] = "{loop: [0, 1, 5, 4], colour: red}";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(5), "unknown key 'colour'");
  s.faces[5] = "{normal: [0, -1, 0]}";
  EXPECT_SCENE_ERROR(s.text(), s.face_line(5), "missing key 'loop'");
}

// ---- rejections: numbers, names, keys --------------------------------------------------------

TEST(SceneReject, NanAndInfiniteNumbers) {
  CubeScene s;
  s.vertices =
      "[[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,.nan], [-1,1,1]]";
  EXPECT_SCENE_ERROR(s.text(), CubeScene::kVerticesLine, "finite");
  s = CubeScene();
  s.objects[0] = "{prototype: p, position: [0, -.inf, 10]}";
  EXPECT_SCENE_ERROR(s.text(), s.object_line(0), "finite");
  s = CubeScene();
  s.tail = "rays:\n  - {origin: [0, 0, 0], direction: [nan, 0, 1]}\n";
  EXPECT_SCENE_ERROR(s.text(), s.tail_line(1), "finite");
  s.tail = "rays:\n  - {origin: [0, 0, 1e999], direction: [0, 0, 1]}\n";
  EXPECT_SCENE_ERROR(s.text(), s.tail_line(1), "rays[0].origin[2]");
}

TEST(SceneReject, NumbersThatAreNotNumbers) {
  CubeScene s;
  s.objects[0] = "{prototype: p, position: [0, abc, 10]}";
  EXPECT_SCENE_ERROR(s.text(), s.object_line(0), "objects[0].position[1] must be a number");
  s.objects[0] = "{prototype: p, position: [0, \"1\", 10]}";
  EXPECT_SCENE_ERROR(s.text(), s.object_line(0), "must be a number");
  s.objects[0] = "{prototype: p, position: [0, 10]}";
  EXPECT_SCENE_ERROR(s.text(), s.object_line(0), "list of 3 numbers");
  s.objects[0] = "{prototype: p, position: [0, 0, 10], angles: 5}";
  EXPECT_SCENE_ERROR(s.text(), s.object_line(0), "objects[0].angles");
  s.objects[0] = "{prototype: p, position: [0, 0, 10], angles: }";
  EXPECT_SCENE_ERROR(s.text(), s.object_line(0), "objects[0].angles has no value");
  s.objects[0] = "{prototype: p, position: [0, 0, 10], angles: [1, 2, 3, 4]}";
  EXPECT_SCENE_ERROR(s.text(), s.object_line(0), "objects[0].angles");
}

TEST(SceneReject, UnknownPrototype) {
  CubeScene s;
  s.objects.push_back("{prototype: cube, position: [0, 0, 10]}");
  EXPECT_SCENE_ERROR(s.text(), s.object_line(1), "unknown prototype 'cube'");
}

TEST(SceneReject, ObjectWithoutPositionOrPrototype) {
  CubeScene s;
  s.objects[0] = "{prototype: p}";
  EXPECT_SCENE_ERROR(s.text(), s.object_line(0), "missing key 'position'");
  s.objects[0] = "{position: [0, 0, 1]}";
  EXPECT_SCENE_ERROR(s.text(), s.object_line(0), "missing key 'prototype'");
}

TEST(SceneReject, ZeroRayDirection) {
  CubeScene s;
  s.tail =
      "rays:\n  - {origin: [0, 0, 0], direction: [0, 0, 1]}\n"
      "  - {origin: [0, 0, 0], direction: [0, -0, 0.0]}\n";
  EXPECT_SCENE_ERROR(s.text(), s.tail_line(2), "rays[1].direction is zero");
}

TEST(SceneReject, UnknownKeysEverywhere) {
  CubeScene s;
  std::string text = s.text() + "lights: []\n";
  EXPECT_SCENE_ERROR(text, s.tail_line(2), "unknown key 'lights'");

  s.objects[0] = "{prototype: p, position: [0, 0, 10], scale: 2}";
  EXPECT_SCENE_ERROR(s.text(), s.object_line(0), "unknown key 'scale'");

  s = CubeScene();
  s.tail = "rays:\n  - {origin: [0, 0, 0], direction: [0, 0, 1], colour: 1}\n";
  EXPECT_SCENE_ERROR(s.text(), s.tail_line(1), "unknown key 'colour'");

  s = CubeScene();
  text = s.text();
  text.replace(text.find("    faces:"), 0, "    material: glass\n");
  EXPECT_SCENE_ERROR(text, 4, "unknown key 'material' in prototypes.p");

  EXPECT_SCENE_ERROR(camera_scene("{eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 1, 0], "
                                  "fov_deg: 40, width: 2, height: 2, zoom: 2}"),
                     kCameraLine, "unknown key 'zoom'");
}

TEST(SceneReject, DuplicateKeys) {
  CubeScene s;
  s.objects[0] = "{prototype: p, position: [0, 0, 10], position: [0, 0, 20]}";
  EXPECT_SCENE_ERROR(s.text(), s.object_line(0), "duplicate key 'position'");
  // two prototypes of the same name
  CubeScene t;
  std::string doubled = t.text();
  const std::string proto =
      doubled.substr(doubled.find("  p:"), doubled.find("objects:") - doubled.find("  p:"));
  doubled.insert(doubled.find("objects:"), proto);
  EXPECT_SCENE_ERROR(doubled, 11, "duplicate key 'p'");
}

TEST(SceneReject, YamlSyntaxError) {
  CubeScene s;
  s.objects[0] = "{prototype: p, position: [0, 0, 10}";
  const std::optional<InputError> e = scene_error(s.text());
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), "t.yaml");
  EXPECT_GE(e->line(), s.object_line(0));
  EXPECT_LE(e->line(), s.object_line(0) + 1);
  EXPECT_NE(e->reason().find("YAML"), std::string::npos);
}

TEST(SceneReject, StructureOfTheDocument) {
  EXPECT_SCENE_ERROR("", 0, "empty");
  EXPECT_SCENE_ERROR("- 1\n- 2\n", 1, "must be a map");
  CubeScene s;
  std::string text = s.text();
  EXPECT_SCENE_ERROR(text.substr(0, text.find("rays:")), 1, "missing key 'rays' or 'camera'");
  // Without a prototypes section only built-in prototypes (facesN) can be named.
  EXPECT_SCENE_ERROR(text.substr(text.find("objects:")), 2, "unknown prototype 'p'");
  EXPECT_SCENE_ERROR(text +
                         "camera: {eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 1, 0], "
                         "fov_deg: 40, width: 2, height: 2}\n",
                     s.tail_line(2), "not both");
  s.objects.clear();
  text = s.text();
  text.replace(text.find("objects:\n"), 9, "objects: 3\n");
  EXPECT_SCENE_ERROR(text, 11, "objects must be a list");
  s = CubeScene();
  s.tail = "rays: {origin: [0, 0, 0]}\n";
  EXPECT_SCENE_ERROR(s.text(), s.tail_line(0), "rays must be a list");
  text = CubeScene().text();
  text = "prototypes: [1, 2]\n" + text.substr(text.find("objects:"));
  EXPECT_SCENE_ERROR(text, 1, "prototypes must be a map");
}

TEST(SceneReject, CameraValues) {
  const std::string good_rest = "up: [0, 1, 0], fov_deg: 40";
  EXPECT_SCENE_ERROR(
      camera_scene("{eye: [0, 0, 0], look_at: [0, 0, 1], " + good_rest + ", width: 0, height: 2}"),
      kCameraLine, "camera.width must be between 1");
  EXPECT_SCENE_ERROR(
      camera_scene("{eye: [0, 0, 0], look_at: [0, 0, 1], " + good_rest + ", width: 2, height: -3}"),
      kCameraLine, "camera.height must be between 1");
  EXPECT_SCENE_ERROR(camera_scene("{eye: [0, 0, 0], look_at: [0, 0, 1], " + good_rest +
                                  ", width: 2.5, height: 2}"),
                     kCameraLine, "camera.width must be an integer");
  for (const char* fov : {"0", "180", "200", "-10"})
    EXPECT_SCENE_ERROR(camera_scene(std::string("{eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 1, "
                                                "0], fov_deg: ") +
                                    fov + ", width: 2, height: 2}"),
                       kCameraLine, "fov_deg must be between 0 and 180");
  EXPECT_SCENE_ERROR(camera_scene("{eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 0, -2], "
                                  "fov_deg: 40, width: 2, height: 2}"),
                     kCameraLine, "parallel to the view direction");
  EXPECT_SCENE_ERROR(camera_scene("{eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 0, 0], "
                                  "fov_deg: 40, width: 2, height: 2}"),
                     kCameraLine, "camera.up is zero");
  EXPECT_SCENE_ERROR(
      camera_scene("{eye: [1, 2, 3], look_at: [1, 2, 3], " + good_rest + ", width: 2, height: 2}"),
      kCameraLine, "equals camera.eye");
  EXPECT_SCENE_ERROR(camera_scene("{eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 1, 0], "
                                  "width: 2, height: 2}"),
                     kCameraLine, "missing key 'fov_deg'");
}

TEST(SceneReject, CameraErrorsPointAtTheOffendingLine) {
  CubeScene s;
  s.tail =
      "camera:\n  eye: [0, 0, 0]\n  look_at: [0, 0, 1]\n  up: [0, 1, 0]\n  fov_deg: 40\n"
      "  width: 2\n  height: 0\n";
  EXPECT_SCENE_ERROR(s.text(), s.tail_line(6), "camera.height");
}

TEST(SceneReject, MissingFile) {
  try {
    load_scene("/nonexistent/dir/scene.yaml");
    FAIL() << "accepted a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/scene.yaml");
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
    EXPECT_EQ(e.message().rfind("error: /nonexistent/dir/scene.yaml: cannot open", 0), 0u)
        << e.message();
  }
}

// ---- object tables ---------------------------------------------------------------------------

TEST(SceneTable, LoadsObjectsFromCsvBesideTheScene) {
  TempDir dir;
  dir.file("objects.csv", kCsvHeader +
                              "p,1,2,3,10,20,30\n"
                              "q,-1.5,0,1e3,0,0,0\n"
                              " p , +4 , -0 , .5 , 90 , -90 , 360 \n");
  const std::string scene_path = dir.file("scene.yaml", table_scene("objects.csv"));
  const Scene scene = load_scene(scene_path);
  ASSERT_EQ(scene.objects.size(), 3u);
  EXPECT_EQ(scene.objects[0].prototype, 0u);
  EXPECT_EQ(scene.objects[0].position, glm::dvec3(1, 2, 3));
  EXPECT_EQ(scene.objects[0].angles_deg, glm::dvec3(10, 20, 30));
  EXPECT_EQ(scene.objects[1].prototype, 1u);
  EXPECT_EQ(scene.objects[1].position, glm::dvec3(-1.5, 0, 1000));
  EXPECT_EQ(scene.objects[2].prototype, 0u);
  EXPECT_EQ(scene.objects[2].position, glm::dvec3(4, 0, 0.5));
  EXPECT_EQ(scene.objects[2].angles_deg, glm::dvec3(90, -90, 360));
}

TEST(SceneTable, AcceptsCrlfAndTrailingBlankLinesAndNoFinalNewline) {
  TempDir dir;
  dir.file("a.csv", "prototype,x,y,z,psi,theta,gamma\r\np,1,2,3,4,5,6\r\nq,7,8,9,0,0,0\r\n\r\n\n");
  dir.file("b.csv", kCsvHeader + "q,1,2,3,4,5,6");
  dir.file("c.csv", kCsvHeader);
  EXPECT_EQ(load_scene(dir.file("a.yaml", table_scene("a.csv"))).objects.size(), 2u);
  const Scene b = load_scene(dir.file("b.yaml", table_scene("b.csv")));
  ASSERT_EQ(b.objects.size(), 1u);
  EXPECT_EQ(b.objects[0].angles_deg, glm::dvec3(4, 5, 6));
  EXPECT_TRUE(load_scene(dir.file("c.yaml", table_scene("c.csv"))).objects.empty());
}

TEST(SceneTable, PathIsRelativeToTheSceneFile) {
  TempDir dir;
  fs::create_directory(dir.path() / "sub");
  dir.file("sub/objs.csv", kCsvHeader + "p,0,0,5,0,0,0\n");
  const Scene scene = load_scene(dir.file("scene.yaml", table_scene("sub/objs.csv")));
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.objects[0].position.z, 5.0);
}

// Error in a table row: the message names the CSV file and the row's line.
void expect_table_error(const std::string& csv, int line, const std::string& fragment) {
  TempDir dir;
  const std::string csv_path = dir.file("objects.csv", csv);
  try {
    load_scene(dir.file("scene.yaml", table_scene("objects.csv")));
    ADD_FAILURE() << "accepted:\n" << csv;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), csv_path);
    EXPECT_EQ(e.line(), line) << e.message();
    EXPECT_NE(e.reason().find(fragment), std::string::npos) << e.message();
  }
}

TEST(SceneTable, ErrorsNameTheCsvFileAndRowLine) {
  expect_table_error("prototype,x,y,z\np,1,2,3\n", 1, "header must be exactly");
  expect_table_error("", 1, "header must be exactly");
  expect_table_error(kCsvHeader + "p,1,2,3,0,0,0\np,1,2,3,0,0,0\nr,1,2,3,0,0,0\n", 4,
                     "unknown prototype 'r'");
  expect_table_error(kCsvHeader + "p,1,2,3,0,0,0\np,1,abc,3,0,0,0\n", 3, "column y");
  expect_table_error(kCsvHeader + "p,1,2,3,0,0,nan\n", 2, "column gamma");
  expect_table_error(kCsvHeader + "p,1,2,3,0,0,inf\n", 2, "not finite");
  expect_table_error(kCsvHeader + "p,1,2,3,0,0,1e999\n", 2, "not finite");
  expect_table_error(kCsvHeader + "p,1,2,3,0,0\n", 2, "expected 7 fields");
  expect_table_error(kCsvHeader + "p,1,2,3,0,0,0,0\n", 2, "found 8");
  expect_table_error(kCsvHeader + "p,1,2,3,0,0,0\n\np,1,2,3,0,0,0\n", 3, "empty row");
  expect_table_error(kCsvHeader + "p,1,2,,0,0,0\n", 2, "column z");
  expect_table_error(kCsvHeader + "p,1,2,3 4,0,0,0\n", 2, "column z");
}

TEST(SceneTable, MissingTableIsReportedAtTheSceneLine) {
  TempDir dir;
  try {
    load_scene(dir.file("scene.yaml", table_scene("absent.csv")));
    FAIL() << "accepted a missing table";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir.path() / "scene.yaml").string());
    EXPECT_EQ(e.line(), kTableFileLine) << e.message();
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos) << e.message();
    EXPECT_NE(e.reason().find("absent.csv"), std::string::npos) << e.message();
  }
}

TEST(SceneTable, TableMapAllowsOnlyFile) {
  std::string text = table_scene("objects.csv");
  text.replace(text.find("{file: objects.csv}"), 19, "{file: objects.csv, seed: 3}");
  EXPECT_SCENE_ERROR(text, kTableFileLine, "unknown key 'seed'");
}

// Load speed is measured by tools/bench_paper_scale.py; this checks a large table's content.
TEST(SceneTable, ManyRowsLoadExactly) {
  TempDir dir;
  constexpr int kRows = 200000;
  std::string csv = kCsvHeader;
  csv.reserve(kRows * 48);
  char row[128];
  for (int i = 0; i < kRows; ++i) {
    std::snprintf(row, sizeof row, "%s,%d.25,%d,-%d.5,%d,%d,%d\n", i % 3 ? "p" : "q", i, i % 97,
                  i % 13, i % 360, i % 180 - 90, i % 7);
    csv += row;
  }
  dir.file("objects.csv", csv);
  const Scene scene = load_scene(dir.file("scene.yaml", table_scene("objects.csv")));
  ASSERT_EQ(scene.objects.size(), static_cast<std::size_t>(kRows));
  const Object& last = scene.objects.back();
  const int i = kRows - 1;
  EXPECT_EQ(last.prototype, i % 3 ? 0u : 1u);
  EXPECT_EQ(last.position, glm::dvec3(i + 0.25, i % 97, -(i % 13 + 0.5)));
  EXPECT_EQ(last.angles_deg, glm::dvec3(i % 360, i % 180 - 90, i % 7));
  EXPECT_EQ(scene.objects[0].prototype, 1u);
}

// ---- shipped scenes --------------------------------------------------------------------------

TEST(ShippedScenes, EverySceneLoads) {
  const fs::path root = fs::path(source_dir()) / "scenes";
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
    const std::string path = source_dir() + "/scenes/faces" + std::to_string(faces) + ".yaml";
    SCOPED_TRACE(path);
    const Scene scene = load_scene(path);
    EXPECT_EQ(scene.max_faces(), static_cast<std::size_t>(faces));
    ASSERT_EQ(scene.objects.size(), 1u);
    ASSERT_TRUE(scene.camera.has_value());
    EXPECT_EQ(scene.rays.size(), 16u * 12u);
  }
  const Scene mixed = load_scene(source_dir() + "/scenes/mixed50.yaml");
  EXPECT_EQ(mixed.objects.size(), 50u);
  EXPECT_EQ(mixed.rays.size(), 64u * 48u);
  EXPECT_EQ(mixed.max_faces(), 36u);
}

TEST(ShippedScenes, HandCheckedAnswersFollowTheSpecRules) {
  const fs::path dir = fs::path(source_dir()) / "scenes" / "checks";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    if (entry.path().filename() == "cases.yaml") continue;  // the stability catalogue
    SCOPED_TRACE(entry.path().string());
    fs::path expected = entry.path();
    expected.replace_extension(".expected.csv");
    ASSERT_TRUE(fs::exists(expected)) << expected;
    const Scene scene = load_scene(entry.path().string());
    EXPECT_EQ(results_csv(scene), read_file(expected.string()));
    ++count;
  }
  EXPECT_GE(count, 3);
}
