// Scene rejections (docs/format.md §2): every rule the loader enforces, each refused text with
// the line its error names and the reason, one case per rule and variant.
#include <gtest/gtest.h>

#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "common/cube_scene.h"
#include "common/expect_input_error.h"
#include "input/scene.h"
#include "util/input_error.h"

namespace raycross {
namespace {

using tb::camera_scene;
using tb::CubeScene;
using tb::kCameraLine;
using tb::scene_error;

using tb::Refusal;

class RefusedScene : public ::testing::TestWithParam<Refusal> {};

TEST_P(RefusedScene, ErrorNamesTheLineAndTheReason) {
  const Refusal& r = GetParam();
  EXPECT_SCENE_ERROR(r.text, r.line, r.fragment);
}

// The cube with vertex 6 (1, 1, 1) moved to (1, 1, z).
std::string vertex6_at(const std::string& z) {
  return "[[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1," + z +
         "], [-1,1,1]]";
}

// ---- geometry --------------------------------------------------------------------------------

std::vector<Refusal> geometry() {
  std::vector<Refusal> out;
  // The cube with face f's loop replaced: refused at that face.
  const auto face = [&](const char* name, int f, const char* loop, const char* fragment) {
    CubeScene s;
    s.faces[static_cast<std::size_t>(f)] = loop;
    out.push_back({name, s.text(), s.face_line(f), fragment});
  };
  face("FaceWithFewerThanThreeVertices", 2, "[1, 2]", "at least 3");
  face("VertexIndexAboveTheRange", 3, "[0, 4, 8, 3]", "out of range");
  face("VertexIndexBelowTheRange", 3, "[0, 4, -1, 3]", "out of range");
  face("VertexIndexNotAnInteger", 1, "[0, 3, 2.5, 1]", "must be an integer");
  face("RepeatedIndexInALoop", 1, "[0, 3, 3, 1]", "repeated");
  face("SingleFaceNormalPointingInwards", 2, "[5, 6, 2, 1]", "points inwards");  // +x clockwise
  face("ExplicitNormalOppositeToTheLoop", 0, "{loop: [4, 5, 6, 7], normal: [0, 0, -1]}",
       "disagrees");
  face("ExplicitNormalTiltedFromTheLoop", 0, "{loop: [4, 5, 6, 7], normal: [0, 1e-3, 1]}",
       "disagrees");
  face("ExplicitNormalZero", 0, "{loop: [4, 5, 6, 7], normal: [0, 0, 0]}", "zero explicit normal");
  face("FaceNeitherListNorMap", 5, "7", "must be a list of vertex indices");
  face("FaceMapWithAnUnknownKey", 5, "{loop: [0, 1, 5, 4], colour: red}", "unknown key 'colour'");
  face("FaceMapWithoutLoop", 5, "{normal: [0, -1, 0]}", "missing key 'loop'");

  CubeScene s;
  s.vertices = vertex6_at("1.001");
  out.push_back({"NonPlanarFace", s.text(), s.face_line(0), "not planar"});
  // Tolerance about 3.5e-9 of the 2 sqrt 3 size: 1e-8 is beyond it.
  s.vertices = vertex6_at("1.00000001");
  out.push_back({"NonPlanarJustBeyondTolerance", s.text(), s.face_line(0), "not planar"});

  s = CubeScene();
  s.vertices =
      "[[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,1], [-1,1,1], "
      "[0,-1,-1]]";
  s.faces[4] = "[0, 8, 1]";
  out.push_back({"ZeroNormalOfCollinearVertices", s.text(), s.face_line(4), "zero normal"});

  s = CubeScene();
  s.faces.pop_back();  // drop the -y face: edge 4-5 of face 0 loses its partner 5-4
  out.push_back({"NotClosed", s.text(), s.face_line(0), "not closed"});
  out.push_back({"NotClosedNamesTheEdge", s.text(), s.face_line(0), "edge 4-5"});

  s = CubeScene();
  s.faces.push_back("[4, 5, 6, 7]");  // face 6 repeats face 0
  out.push_back({"EdgeUsedTwiceInTheSameDirection", s.text(), s.face_line(6),
                 "edge 4-5 appears in faces 0 and 6"});

  s = CubeScene();
  s.faces = {"[7, 6, 5, 4]", "[1, 2, 3, 0]", "[5, 6, 2, 1]",
             "[3, 7, 4, 0]", "[6, 7, 3, 2]", "[4, 5, 1, 0]"};
  out.push_back({"AllNormalsPointingInwards", s.text(), s.face_line(0), "inwards"});

  s = CubeScene();  // a unit square, covered on both sides by two triangles
  s.vertices = "[[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]";
  s.faces = {"[0, 1, 2]", "[0, 2, 3]", "[1, 0, 3]", "[1, 3, 2]"};
  out.push_back({"FlatClosedSurfaceHasZeroVolume", s.text(), 2, "zero volume"});

  s = CubeScene();  // the +z face dented down to (0, 0, 0.5)
  s.vertices =
      "[[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1], [-1,-1,1], [1,-1,1], [1,1,1], [-1,1,1], "
      "[0,0,0.5]]";
  s.faces = {"[4, 5, 8]",    "[5, 6, 8]",    "[6, 7, 8]",    "[7, 4, 8]",   "[0, 3, 2, 1]",
             "[1, 2, 6, 5]", "[0, 4, 7, 3]", "[2, 3, 7, 6]", "[0, 1, 5, 4]"};
  out.push_back({"NotConvex", s.text(), s.face_line(0), "not convex: vertex 6"});

  s = CubeScene();
  s.vertices = "[[0, 0, 0], [1, 0, 0], [0, 1, 0]]";
  s.faces = {"[0, 1, 2]", "[0, 2, 1]", "[1, 0, 2]", "[2, 1, 0]"};
  out.push_back({"FewerThanFourVertices", s.text(), CubeScene::kVerticesLine,
                 "3 vertices; a polyhedron needs at least 4"});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Geometry, RefusedScene, ::testing::ValuesIn(geometry()), tb::refusal_name);

// ---- numbers, names, objects and rays --------------------------------------------------------

std::vector<Refusal> values() {
  std::vector<Refusal> out;
  // The cube with object 0 replaced: refused at that object.
  const auto object = [&](const char* name, const char* text, const char* fragment) {
    CubeScene s;
    s.objects[0] = text;
    out.push_back({name, s.text(), s.object_line(0), fragment});
  };
  // The cube with `rays:` replaced: refused at the tail's line k.
  const auto rays = [&](const char* name, const char* tail, int k, const char* fragment) {
    CubeScene s;
    s.tail = tail;
    out.push_back({name, s.text(), s.tail_line(k), fragment});
  };

  CubeScene s;
  s.vertices = vertex6_at(".nan");
  out.push_back({"NanVertex", s.text(), CubeScene::kVerticesLine, "finite"});
  object("InfinitePosition", "{prototype: p, position: [0, -.inf, 10]}", "finite");
  rays("NanDirection", "rays:\n  - {origin: [0, 0, 0], direction: [nan, 0, 1]}\n", 1, "finite");
  rays("OverflowingOrigin", "rays:\n  - {origin: [0, 0, 1e999], direction: [0, 0, 1]}\n", 1,
       "rays[0].origin[2]");

  object("PositionNotANumber", "{prototype: p, position: [0, abc, 10]}",
         "objects[0].position[1] must be a number");
  object("PositionAQuotedNumber", "{prototype: p, position: [0, \"1\", 10]}", "must be a number");
  object("PositionOfTwoNumbers", "{prototype: p, position: [0, 10]}", "list of 3 numbers");
  object("AnglesAScalar", "{prototype: p, position: [0, 0, 10], angles: 5}", "objects[0].angles");
  object("AnglesWithoutValue", "{prototype: p, position: [0, 0, 10], angles: }",
         "objects[0].angles has no value");
  object("AnglesOfFourNumbers", "{prototype: p, position: [0, 0, 10], angles: [1, 2, 3, 4]}",
         "objects[0].angles");

  s = CubeScene();
  s.objects.push_back("{prototype: cube, position: [0, 0, 10]}");
  out.push_back({"UnknownPrototype", s.text(), s.object_line(1), "unknown prototype 'cube'"});
  object("ObjectWithoutPosition", "{prototype: p}", "missing key 'position'");
  object("ObjectWithoutPrototype", "{position: [0, 0, 1]}", "missing key 'prototype'");

  rays("ZeroRayDirection",
       "rays:\n  - {origin: [0, 0, 0], direction: [0, 0, 1]}\n"
       "  - {origin: [0, 0, 0], direction: [0, -0, 0.0]}\n",
       2, "rays[1].direction is zero");
  return out;
}

INSTANTIATE_TEST_SUITE_P(Values, RefusedScene, ::testing::ValuesIn(values()), tb::refusal_name);

// ---- keys ------------------------------------------------------------------------------------

std::vector<Refusal> keys() {
  std::vector<Refusal> out;
  CubeScene s;
  out.push_back(
      {"UnknownTopLevelKey", s.text() + "lights: []\n", s.tail_line(2), "unknown key 'lights'"});
  s.objects[0] = "{prototype: p, position: [0, 0, 10], scale: 2}";
  out.push_back({"UnknownObjectKey", s.text(), s.object_line(0), "unknown key 'scale'"});

  s = CubeScene();
  s.tail = "rays:\n  - {origin: [0, 0, 0], direction: [0, 0, 1], colour: 1}\n";
  out.push_back({"UnknownRayKey", s.text(), s.tail_line(1), "unknown key 'colour'"});

  std::string text = CubeScene().text();
  text.replace(text.find("    faces:"), 0, "    material: glass\n");
  out.push_back({"UnknownPrototypeKey", text, 4, "unknown key 'material' in prototypes.p"});

  out.push_back({"UnknownCameraKey",
                 camera_scene("{eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 1, 0], "
                              "fov_deg: 40, width: 2, height: 2, zoom: 2}"),
                 kCameraLine, "unknown key 'zoom'"});

  s = CubeScene();
  s.objects[0] = "{prototype: p, position: [0, 0, 10], position: [0, 0, 20]}";
  out.push_back({"DuplicateObjectKey", s.text(), s.object_line(0), "duplicate key 'position'"});

  // Two prototypes of the same name.
  std::string doubled = CubeScene().text();
  const std::string proto =
      doubled.substr(doubled.find("  p:"), doubled.find("objects:") - doubled.find("  p:"));
  doubled.insert(doubled.find("objects:"), proto);
  out.push_back({"DuplicatePrototypeName", doubled, 11, "duplicate key 'p'"});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Keys, RefusedScene, ::testing::ValuesIn(keys()), tb::refusal_name);

// ---- the document's structure ----------------------------------------------------------------

std::vector<Refusal> structure() {
  std::vector<Refusal> out;
  out.push_back({"EmptyText", "", 0, "empty"});
  out.push_back({"DocumentNotAMap", "- 1\n- 2\n", 1, "must be a map"});
  CubeScene s;
  const std::string text = s.text();
  out.push_back({"NeitherRaysNorCamera", text.substr(0, text.find("rays:")), 1,
                 "missing key 'rays' or 'camera'"});
  // Without a prototypes section only built-in prototypes (facesN) can be named.
  out.push_back(
      {"NoPrototypesSection", text.substr(text.find("objects:")), 2, "unknown prototype 'p'"});
  out.push_back({"BothRaysAndCamera",
                 text + "camera: {eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 1, 0], "
                        "fov_deg: 40, width: 2, height: 2}\n",
                 s.tail_line(2), "not both"});

  s.objects.clear();
  std::string scalar_objects = s.text();
  scalar_objects.replace(scalar_objects.find("objects:\n"), 9, "objects: 3\n");
  out.push_back({"ObjectsAScalar", scalar_objects, 11, "objects must be a list"});

  s = CubeScene();
  s.tail = "rays: {origin: [0, 0, 0]}\n";
  out.push_back({"RaysAMap", s.text(), s.tail_line(0), "rays must be a list"});
  out.push_back({"PrototypesAList", "prototypes: [1, 2]\n" + text.substr(text.find("objects:")), 1,
                 "prototypes must be a map"});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Structure, RefusedScene, ::testing::ValuesIn(structure()),
                         tb::refusal_name);

// ---- the camera ------------------------------------------------------------------------------

std::vector<Refusal> camera() {
  std::vector<Refusal> out;
  const auto cam = [&](const std::string& name, const std::string& camera,
                       const std::string& fragment) {
    out.push_back({name, camera_scene(camera), kCameraLine, fragment});
  };
  const std::string good_rest = "up: [0, 1, 0], fov_deg: 40";
  cam("WidthZero", "{eye: [0, 0, 0], look_at: [0, 0, 1], " + good_rest + ", width: 0, height: 2}",
      "camera.width must be between 1");
  cam("HeightNegative",
      "{eye: [0, 0, 0], look_at: [0, 0, 1], " + good_rest + ", width: 2, height: -3}",
      "camera.height must be between 1");
  cam("WidthNotAnInteger",
      "{eye: [0, 0, 0], look_at: [0, 0, 1], " + good_rest + ", width: 2.5, height: 2}",
      "camera.width must be an integer");
  for (const auto& [fov, name] : std::vector<std::pair<std::string, std::string>>{
           {"0", "FovZero"}, {"180", "Fov180"}, {"200", "Fov200"}, {"-10", "FovNegative"}})
    cam(name,
        "{eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 1, 0], fov_deg: " + fov +
            ", width: 2, height: 2}",
        "fov_deg must be between 0 and 180");
  cam("UpAlongTheViewDirection",
      "{eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 0, -2], fov_deg: 40, width: 2, height: 2}",
      "parallel to the view direction");
  cam("UpZero",
      "{eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 0, 0], fov_deg: 40, width: 2, height: 2}",
      "camera.up is zero");
  cam("LookAtTheEye",
      "{eye: [1, 2, 3], look_at: [1, 2, 3], " + good_rest + ", width: 2, height: 2}",
      "equals camera.eye");
  cam("WithoutFov", "{eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 1, 0], width: 2, height: 2}",
      "missing key 'fov_deg'");

  CubeScene s;  // a block map: the error is at the offending key's own line
  s.tail =
      "camera:\n  eye: [0, 0, 0]\n  look_at: [0, 0, 1]\n  up: [0, 1, 0]\n  fov_deg: 40\n"
      "  width: 2\n  height: 0\n";
  out.push_back({"ErrorAtTheOffendingLine", s.text(), s.tail_line(6), "camera.height"});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Camera, RefusedScene, ::testing::ValuesIn(camera()), tb::refusal_name);

// ---- rejections whose line is not one number -------------------------------------------------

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

}  // namespace
}  // namespace raycross
