// What any input may cost and how every malformed one is answered: YAML aliases and tags, a
// second document, non-UTF-8 text, lone-CR line ends, folders and devices given as files,
// coordinates outside the supported range. Each case here once crashed, hung or answered
// wrongly; the comment says how. The same inputs through the command line: cli/test_cli_errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "cli/sweep.h"
#include "common/cli_util.h"
#include "common/cube_prototype.h"
#include "common/expect_input_error.h"
#include "input/config.h"
#include "input/scene.h"
#include "util/yaml_input.h"

namespace raycross {
namespace {

using tb::TempDir;

const std::string& kCube = tb::kCubePrototype;

std::optional<InputError> yaml_error(const std::string& text) {
  return tb::input_error_of([&] { yaml_load_text(text, "in.yaml"); });
}

std::optional<InputError> scene_error(const std::string& text,
                                      const std::vector<KeyOverride>& overrides = {}) {
  return tb::input_error_of([&] { load_scene_text(text, "s.yaml", overrides); });
}

// Eight levels of ten aliases each: 10^9 nodes once expanded. It took 33 s to refuse.
std::string alias_bomb() {
  std::string text = "a0: &a0 [1,1,1,1,1,1,1,1,1,1]\n";
  for (int k = 1; k <= 8; ++k) {
    text += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [";
    for (int i = 0; i < 10; ++i) text += (i ? ",*a" : "*a") + std::to_string(k - 1);
    text += "]\n";
  }
  return text;
}

// ---- YAML: the tree is never larger than the text -------------------------------------------

TEST(YamlLimits, SelfReferencingAliasIsRefused) {
  // Once a stack overflow in the duplicate-key walk.
  EXPECT_INPUT_ERROR(yaml_error("a: &a [*a]\n"), "a: &a [*a]", "in.yaml", 1, "aliases");
}

TEST(YamlLimits, AliasBombIsRefusedAtItsFirstAlias) {
  EXPECT_INPUT_ERROR(yaml_error(alias_bomb()), "alias bomb", "in.yaml", 2, "aliases");
}

TEST(YamlLimits, AnAnchorAloneIsHarmless) {
  EXPECT_NO_THROW(yaml_load_text("a: &x 1\nb: 2\n", "in.yaml"));
}

TEST(YamlLimits, ExplicitTagsAreRefused) {
  // `!!str 4` read as the number 4 while "4" is refused as a string.
  EXPECT_INPUT_ERROR(yaml_error("kpr: !!str 4\n"), "!!str", "in.yaml", 1, "tags (!!str)");
  EXPECT_INPUT_ERROR(yaml_error("a:\n  b: !custom [1]\n"), "!custom", "in.yaml", 2, "tags");
  // Quoting and the plain form stay what they were.
  EXPECT_NO_THROW(yaml_load_text("a: '4'\nb: 4\n", "in.yaml"));
}

TEST(YamlLimits, ASecondDocumentIsRefused) {
  EXPECT_INPUT_ERROR(yaml_error("kpr: 4\n---\nkpr: 8\n"), "two documents", "in.yaml", 2,
                     "second YAML document");
}

TEST(YamlLimits, LoneCarriageReturnsEndLines) {
  // Was "the scene is empty": the whole file read as one line.
  std::string text = kCube +
                     "objects:\n  - {prototype: cube, position: [0, 0, 10]}\n"
                     "rays:\n  - {origin: [0, 0, 0], direction: [0, 0, 1]}\n";
  for (char& c : text)
    if (c == '\n') c = '\r';
  const Scene scene = load_scene_text(text, "s.yaml");
  EXPECT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.rays.size(), 1u);
  // Lines still count: an error on line 3 of a CR file is reported on line 3.
  EXPECT_INPUT_ERROR(yaml_error("a: 1\rb: 2\ra: 3\r"), "CR", "in.yaml", 3, "duplicate key");
}

TEST(YamlLimits, ScenesAndConfigsRefuseAliasesAndTags) {
  EXPECT_INPUT_ERROR(scene_error("a: &a [*a]\n"), "scene", "s.yaml", 1, "aliases");
  EXPECT_INPUT_ERROR(tb::input_error_of([&] { load_config_text("kpr: &a [*a]\n", "c.yaml"); }),
                     "config", "c.yaml", 1, "aliases");
  EXPECT_INPUT_ERROR(tb::input_error_of([&] {
                       load_config_text("kpr: 8\n", "c.yaml", {parse_override("kpr=!!str 4")});
                     }),
                     "--set", "--set kpr=!!str 4", 0, "tags");
  EXPECT_INPUT_ERROR(tb::input_error_of([&] {
                       load_config_text("kpr: 8\n", "c.yaml", {parse_override("kpr=&a [*a]")});
                     }),
                     "--set", "--set kpr=&a [*a]", 0, "aliases");
}

TEST(YamlLimits, TextMustBeUtf8) {
  // A non-UTF-8 trace file name loaded, ran, and then failed writing stats.json (exit 3).
  EXPECT_INPUT_ERROR(yaml_error("kpr: 8\ntrace: {file: \"\xd1.vcd\"}\n"), "0xd1", "in.yaml", 2,
                     "byte 0xd1 is not UTF-8");
  EXPECT_INPUT_ERROR(yaml_error("a: \"\xc0\xaf\"\n"), "overlong", "in.yaml", 1, "0xc0");
  EXPECT_INPUT_ERROR(yaml_error("a: \"\xed\xa0\x80\"\n"), "surrogate", "in.yaml", 1, "0xed");
  EXPECT_NO_THROW(yaml_load_text("a: \"\xc3\xa9t\xc3\xa9 \xf0\x9f\x99\x82\"\n", "in.yaml"));
}

TEST(YamlLimits, KeysCannotBeSetInADocumentThatIsNotAMap) {
  // Once an uncaught YAML::BadSubscript (exit 1).
  for (const char* key : {"rays", "objects.generate.count"}) {
    EXPECT_INPUT_ERROR(
        scene_error("objects\n", {parse_override(std::string(key) + "=[]", "--scene-set")}), key,
        std::string("--scene-set ") + key + "=[]", 0, "top level is not a map");
    EXPECT_INPUT_ERROR(scene_error("[1, 2]\n", {parse_override(std::string(key) + "=1")}), key,
                       std::string("--scene-set ") + key + "=1", 0, "top level is not a map");
  }
}

TEST(YamlLimits, SweepFilesAreScreenedLikeTheRest) {
  TempDir tmp;
  const auto sweep_error = [&](const std::string& text) {
    return tb::input_error_of([&] { check_sweep_text(text, (tmp / "s.yaml").string()); });
  };
  const std::string file = (tmp / "s.yaml").string();
  EXPECT_INPUT_ERROR(sweep_error("config: &a [*a]\n"), "alias", file, 1, "aliases");
  // A non-UTF-8 grid value was an internal error (exit 3) while hashing the definition.
  tb::write_file(tmp / "c.yaml", "kpr: 8\n");
  tb::write_file(tmp / "sc.yaml", "objects: []\nrays: []\n");
  EXPECT_INPUT_ERROR(sweep_error("config: c.yaml\nscene: sc.yaml\ngrid: {kpr: [\"\xd1\"]}\n"),
                     "utf8", file, 3, "not UTF-8");
  EXPECT_NO_THROW(check_sweep_text("config: c.yaml\nscene: sc.yaml\ngrid: {kpr: [1, 2]}\n", file));
}

// ---- files that are not files ---------------------------------------------------------------

TEST(FileLimits, AFolderIsNotAFile) {
  // Once an uncaught basic_string::_M_replace_aux.
  TempDir tmp;
  EXPECT_INPUT_ERROR(tb::input_error_of([&] { read_text_file(tmp.path().string()); }), "folder",
                     tmp.path().string(), 0, "is a folder");
}

TEST(FileLimits, ADeviceIsNotReadForever) {
  EXPECT_INPUT_ERROR(tb::input_error_of([&] { read_text_file("/dev/zero"); }), "/dev/zero",
                     "/dev/zero", 0, "not a regular file");
}

// ---- the supported range of coordinates -----------------------------------------------------

std::string one_object_scene(const std::string& position, const std::string& origin,
                             const std::string& direction = "[0, 0, 1]") {
  return kCube + "objects:\n  - {prototype: cube, position: " + position +
         "}\nrays:\n  - {origin: " + origin + ", direction: " + direction + "}\n";
}

TEST(CoordinateRange, FarObjectsAndOriginsAreRefusedWithTheRange) {
  // Objects at 1e20 and origins at 1e300 ran and answered wrong hits.
  EXPECT_INPUT_ERROR(scene_error(one_object_scene("[0, 0, 1e20]", "[0, 0, 0]")), "1e20", "s.yaml",
                     13, "coordinate 1e+20 is outside the supported range");
  EXPECT_INPUT_ERROR(scene_error(one_object_scene("[0, 0, 10]", "[1e300, 0, 0]")), "1e300",
                     "s.yaml", 15, "coordinate 1e+300 is outside the supported range");
  // The limit itself is inside.
  EXPECT_NO_THROW(load_scene_text(one_object_scene("[0, 0, 1e9]", "[-1e9, 0, 0]"), "s.yaml"));
}

TEST(CoordinateRange, HugeAndTinyPrototypesAreRefusedForTheirSize) {
  // A cube scaled by 1e300 was "zero volume", by 1e-300 "collinear"; near 1e78 the model and
  // the exact reference agreed on a wrong "origin inside".
  const std::string big = R"(prototypes:
  big:
    vertices: [[-1e78,-1e78,-1e78], [1e78,-1e78,-1e78], [1e78,1e78,-1e78], [-1e78,1e78,-1e78],
               [-1e78,-1e78,1e78], [1e78,-1e78,1e78], [1e78,1e78,1e78], [-1e78,1e78,1e78]]
    faces: [[4,5,6,7], [0,3,2,1], [1,2,6,5], [0,4,7,3], [2,3,7,6], [0,1,5,4]]
objects: [{prototype: big, position: [0, 0, 0]}]
rays: [{origin: [0, 0, -5], direction: [0, 0, 1]}]
)";
  EXPECT_INPUT_ERROR(scene_error(big), "1e78", "s.yaml", 3, "outside the supported range");
  std::string tiny = big;
  for (std::size_t at = tiny.find("1e78"); at != std::string::npos; at = tiny.find("1e78", at))
    tiny.replace(at, 4, "1e-300");
  EXPECT_INPUT_ERROR(scene_error(tiny), "1e-300", "s.yaml", 3, "below the supported size");
}

TEST(CoordinateRange, TinyDirectionsAreRefused) {
  EXPECT_INPUT_ERROR(scene_error(one_object_scene("[0, 0, 10]", "[0, 0, 0]", "[0, 0, 1e-300]")),
                     "direction", "s.yaml", 15, "below the supported 1e-9");
}

TEST(CoordinateRange, ObjectTablesAndGeneratorsAreHeldToTheSameRange) {
  TempDir tmp;
  tb::write_file(tmp / "t.csv",
                 "prototype,x,y,z,psi,theta,gamma\ncube,0,0,10,0,0,0\n"
                 "cube,0,5e12,10,0,0,0\n");
  tb::write_file(tmp / "s.yaml", kCube +
                                     "objects: {file: t.csv}\n"
                                     "rays: [{origin: [0,0,0], direction: [0,0,1]}]\n");
  EXPECT_INPUT_ERROR(tb::input_error_of([&] { load_scene((tmp / "s.yaml").string()); }), "table",
                     (tmp / "t.csv").string(), 3,
                     "column y: coordinate 5e+12 is outside the supported range");
  const std::string generated =
      "objects: {generate: {count: 10, seed: 1, faces: 6, position: {min: [0,0,0], max: "
      "[1,1,1e10]}}}\nrays: [{origin: [0,0,0], direction: [0,0,1]}]\n";
  EXPECT_INPUT_ERROR(scene_error(generated), "generator", "s.yaml", 1, "outside the supported");
}

TEST(SceneLimits, CameraImagesAreBoundedByTheirPixelCount) {
  // 65536 x 65536 passed each side's check, then asked for 206 GB of rays (exit 1).
  const std::string camera =
      "objects: []\ncamera: {eye: [0,0,0], look_at: [0,0,1], up: [0,1,0], fov_deg: 40, ";
  EXPECT_INPUT_ERROR(scene_error(camera + "width: 65536, height: 65536}\n"), "camera", "s.yaml", 2,
                     "65536 x 65536 pixels is more than the 16777216");
  EXPECT_EQ(load_scene_text(camera + "width: 4096, height: 4096}\n", "s.yaml").rays.size(),
            16777216u);
}

TEST(SceneLimits, ObjectTablesWithLoneCarriageReturnsLoad) {
  TempDir tmp;
  tb::write_file(tmp / "t.csv",
                 "prototype,x,y,z,psi,theta,gamma\rcube,0,0,10,0,0,0\r"
                 "cube,0,0,20,90,0,0\r");
  tb::write_file(tmp / "s.yaml", kCube +
                                     "objects: {file: t.csv}\n"
                                     "rays: [{origin: [0,0,0], direction: [0,0,1]}]\n");
  const Scene scene = load_scene((tmp / "s.yaml").string());
  ASSERT_EQ(scene.objects.size(), 2u);
  EXPECT_EQ(scene.objects[1].angles_deg.x, 90.0);
  // Rows are still counted: row 3 is reported as line 3.
  tb::write_file(tmp / "t.csv",
                 "prototype,x,y,z,psi,theta,gamma\rcube,0,0,10,0,0,0\rcub,0,0,1,0,0,0\r");
  EXPECT_INPUT_ERROR(tb::input_error_of([&] { load_scene((tmp / "s.yaml").string()); }), "table",
                     (tmp / "t.csv").string(), 3, "unknown prototype 'cub'");
}

}  // namespace
}  // namespace raycross
