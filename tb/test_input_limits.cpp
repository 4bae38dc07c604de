// What any input may cost and how every malformed one is answered: YAML aliases and tags, a
// second document, lone-CR line ends, folders and devices given as files, coordinates outside
// the supported range, and the command line's unknown words. Each case here once crashed, hung
// or answered wrongly; the comment says how.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "cli_util.h"
#include "config.h"
#include "expect_input_error.h"
#include "scene.h"
#include "sweep.h"
#include "yaml_input.h"

namespace raycross {
namespace {

using tb::Outcome;
using tb::run_raycross;
using tb::source_path;
using tb::TempDir;

const std::string kCube = R"(prototypes:
  cube:
    vertices: [[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1],
               [-1,-1, 1], [1,-1, 1], [1,1, 1], [-1,1, 1]]
    faces:
      - [4, 5, 6, 7]
      - [0, 3, 2, 1]
      - [1, 2, 6, 5]
      - [0, 4, 7, 3]
      - [2, 3, 7, 6]
      - [0, 1, 5, 4]
)";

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
  std::string text = kCube + "objects:\n  - {prototype: cube, position: [0, 0, 10]}\n"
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
  EXPECT_INPUT_ERROR(
      tb::input_error_of([&] { load_config_text("kpr: &a [*a]\n", "c.yaml"); }), "config",
      "c.yaml", 1, "aliases");
  EXPECT_INPUT_ERROR(
      tb::input_error_of([&] { load_config_text("kpr: 8\n", "c.yaml",
                                                {parse_override("kpr=!!str 4")}); }),
      "--set", "--set kpr=!!str 4", 0, "tags");
  EXPECT_INPUT_ERROR(
      tb::input_error_of([&] { load_config_text("kpr: 8\n", "c.yaml",
                                                {parse_override("kpr=&a [*a]")}); }),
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
        scene_error("objects\n", {parse_override(std::string(key) + "=[]", "--scene-set")}),
        key, std::string("--scene-set ") + key + "=[]", 0, "top level is not a map");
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
  EXPECT_INPUT_ERROR(scene_error(one_object_scene("[0, 0, 1e20]", "[0, 0, 0]")), "1e20",
                     "s.yaml", 13, "coordinate 1e+20 is outside the supported range");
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
  tb::write_file(tmp / "t.csv", "prototype,x,y,z,psi,theta,gamma\ncube,0,0,10,0,0,0\n"
                                "cube,0,5e12,10,0,0,0\n");
  tb::write_file(tmp / "s.yaml", kCube + "objects: {file: t.csv}\n"
                                         "rays: [{origin: [0,0,0], direction: [0,0,1]}]\n");
  EXPECT_INPUT_ERROR(
      tb::input_error_of([&] { load_scene((tmp / "s.yaml").string()); }), "table",
      (tmp / "t.csv").string(), 3, "column y: coordinate 5e+12 is outside the supported range");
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
  tb::write_file(tmp / "t.csv", "prototype,x,y,z,psi,theta,gamma\rcube,0,0,10,0,0,0\r"
                                "cube,0,0,20,90,0,0\r");
  tb::write_file(tmp / "s.yaml", kCube + "objects: {file: t.csv}\n"
                                         "rays: [{origin: [0,0,0], direction: [0,0,1]}]\n");
  const Scene scene = load_scene((tmp / "s.yaml").string());
  ASSERT_EQ(scene.objects.size(), 2u);
  EXPECT_EQ(scene.objects[1].angles_deg.x, 90.0);
  // Rows are still counted: row 3 is reported as line 3.
  tb::write_file(tmp / "t.csv", "prototype,x,y,z,psi,theta,gamma\rcube,0,0,10,0,0,0\rcub,0,0,1,0,0,0\r");
  EXPECT_INPUT_ERROR(tb::input_error_of([&] { load_scene((tmp / "s.yaml").string()); }), "table",
                     (tmp / "t.csv").string(), 3, "unknown prototype 'cub'");
}

// ---- the command line -----------------------------------------------------------------------

TEST(CommandLine, FoldersGivenAsInputsAreErrors) {
  TempDir tmp;
  const std::string folder = tmp.path().string();
  const std::string config = source_path("configs/default.yaml");
  const std::string scene = source_path("scenes/cube.yaml");
  const std::vector<std::vector<std::string>> commands = {
      {"run", "--config", folder, "--scene", scene, "--out", (tmp / "o").string()},
      {"run", "--config", config, "--scene", folder, "--out", (tmp / "o").string()},
      {"stability", "--catalogue", folder},
      {"sweep", folder, "--out", (tmp / "o").string()},
      {"scene", "--scene", folder, "--out", (tmp / "o.csv").string()},
  };
  for (const auto& args : commands) {
    const Outcome o = run_raycross(args, tmp);
    EXPECT_EQ(o.status, 2) << args[0] << ": " << o.err;
    EXPECT_NE(o.err.find("error: " + folder + ": " + folder + " is a folder"), std::string::npos)
        << args[0] << ": " << o.err;
  }
  EXPECT_FALSE(tb::fs::exists(tmp / "o"));
}

TEST(CommandLine, AliasesInEveryInputAreErrors) {
  TempDir tmp;
  tb::write_file(tmp / "bad.yaml", "a: &a [*a]\n");
  const std::string bad = (tmp / "bad.yaml").string();
  const std::string config = source_path("configs/default.yaml");
  const std::string scene = source_path("scenes/cube.yaml");
  const std::string out = (tmp / "o").string();
  tb::write_file(tmp / "sweep.yaml", "config: &a [*a]\n");
  const std::vector<std::vector<std::string>> commands = {
      {"run", "--config", config, "--scene", bad, "--out", out},
      {"run", "--config", bad, "--scene", scene, "--out", out},
      {"run", "--config", config, "--scene", scene, "--out", out, "--set", "kpr=&a [*a]"},
      {"run", "--config", config, "--scene", scene, "--out", out, "--scene-set", "rays=&a [*a]"},
      {"sweep", (tmp / "sweep.yaml").string(), "--out", out},
  };
  for (const auto& args : commands) {
    const Outcome o = run_raycross(args, tmp);
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_EQ(o.err.rfind("error: ", 0), 0u) << o.err;
    EXPECT_NE(o.err.find("aliases"), std::string::npos) << o.err;
  }
  EXPECT_FALSE(tb::fs::exists(tmp / "o" / "results.csv"));
}

TEST(CommandLine, UnknownCommandIsNamed) {
  TempDir tmp;
  const Outcome o = run_raycross({"foo"}, tmp);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("error: unknown command 'foo'"), std::string::npos) << o.err;
}

TEST(CommandLine, VersionIsPrinted) {
  TempDir tmp;
  const Outcome o = run_raycross({"--version"}, tmp);
  EXPECT_EQ(o.status, 0);
  EXPECT_EQ(o.out, std::string("raycross ") + RAYCROSS_VERSION + "\n");
}

TEST(CommandLine, EveryCommandsHelpNamesItsOutputsAndExitCodes) {
  TempDir tmp;
  for (const std::string command : {"run", "sweep", "scene", "stability"}) {
    const Outcome o = run_raycross({command, "--help"}, tmp);
    EXPECT_EQ(o.status, 0) << command;
    EXPECT_NE(o.out.find("Exit status: 0 done; 2 invalid input"), std::string::npos) << command;
    EXPECT_NE(o.out.find("rite"), std::string::npos) << command << ": names no output";
  }
}

TEST(CommandLine, SetupHelpPrintsUsageAndBuildsNothing) {
  // --help once ran the whole build.
  TempDir tmp;
  const std::string script = tb::quote(source_path("tools/setup.sh"));
  const std::string log = tb::quote((tmp / "out.txt").string());
  EXPECT_EQ(WEXITSTATUS(std::system((script + " --help >" + log + " 2>&1").c_str())), 0);
  const std::string help = tb::slurp(tmp / "out.txt");
  EXPECT_EQ(help.rfind("usage: tools/setup.sh", 0), 0u) << help;
  EXPECT_EQ(help.find("ninja"), std::string::npos) << "it built:\n" << help;
  EXPECT_EQ(WEXITSTATUS(std::system((script + " --bogus >" + log + " 2>&1").c_str())), 2);
  EXPECT_NE(tb::slurp(tmp / "out.txt").find("error: unknown argument '--bogus'"),
            std::string::npos);
}

TEST(CommandLine, StabilityRunsFromAnyFolder) {
  // Was "cannot open scenes/stiff/cases.yaml" outside the repository root.
  TempDir tmp;
  const std::string cmd = "cd " + tb::quote(tmp.path().string()) + " && " +
                          tb::quote(RAYCROSS_BINARY) + " stability >out.txt 2>err.txt";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0) << tb::slurp(tmp / "err.txt");
  EXPECT_NE(tb::slurp(tmp / "out.txt").find("0 unexpected failures"), std::string::npos);
}

TEST(CommandLine, SceneTablesUseTheShortestExactNumbers) {
  // 0.1 was written 0.10000000000000001.
  TempDir tmp;
  tb::write_file(tmp / "s.yaml", kCube + "objects:\n  - {prototype: cube, position: [0.1, 0, 10], "
                                         "angles: [0.3, 0, 0]}\n"
                                         "rays: [{origin: [0,0,0], direction: [0,0,1]}]\n");
  const Outcome o =
      run_raycross({"scene", "--scene", (tmp / "s.yaml").string(), "--out", (tmp / "t.csv").string()},
                   tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(tb::slurp(tmp / "t.csv"), "prototype,x,y,z,psi,theta,gamma\ncube,0.1,0,10,0.3,0,0\n");
}

TEST(CommandLine, StrictExactFailsARunThatDisagreesWithTheExactReference) {
  // Objects far beyond a format's range ran with exit 0; only the summary said so.
  TempDir tmp;
  const std::vector<std::string> base = {"run", "--config", source_path("configs/default.yaml"),
                                         "--scene", source_path("scenes/stiff/far_face_on.yaml"),
                                         "--out", (tmp / "o").string(), "--strict-exact"};
  const Outcome exact = run_raycross(base, tmp);
  EXPECT_EQ(exact.status, 0) << exact.err;
  std::vector<std::string> fp16 = base;
  fp16.insert(fp16.end(), {"--set", "arith.format=fp16"});
  const Outcome reduced = run_raycross(fp16, tmp);
  EXPECT_EQ(reduced.status, 3) << reduced.err;
  EXPECT_NE(reduced.err.find("differ from the exact reference (--strict-exact)"), std::string::npos)
      << reduced.err;
  // The run itself finished: its outputs are there to look at.
  EXPECT_TRUE(tb::fs::exists(tmp / "o" / "stats.json"));
}

}  // namespace
}  // namespace raycross
