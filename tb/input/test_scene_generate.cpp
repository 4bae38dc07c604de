// Built-in prototypes by face count, the seeded object generator, scene overrides and the
// object-table writer of `raycross scene`.
#include <gtest/gtest.h>

#include <set>

#include <glm/geometric.hpp>

#include "common/cli_util.h"
#include "common/expect_input_error.h"
#include "input/builtin_prototypes.h"
#include "input/scene.h"
#include "reference/reference.h"

namespace raycross {
namespace {

const char* const kRays = "rays:\n  - {origin: [0, 0, -10], direction: [0, 0, 1]}\n";

std::string generated(const std::string& body) {
  return "objects:\n  generate: " + body + "\n" + kRays;
}

TEST(BuiltinPrototypes, NamesParse) {
  EXPECT_EQ(builtin_face_count("faces36"), 36);
  EXPECT_EQ(builtin_face_count("faces4"), 4);
  EXPECT_FALSE(builtin_face_count("faces"));
  EXPECT_FALSE(builtin_face_count("faces036"));
  EXPECT_FALSE(builtin_face_count("faces3x"));
  EXPECT_FALSE(builtin_face_count("cube"));
}

class BuiltinShape : public ::testing::TestWithParam<int> {};

TEST_P(BuiltinShape, IsAValidConvexPolyhedronWithThatManyFaces) {
  const int faces = GetParam();
  const std::string name = "faces" + std::to_string(faces);
  // Loading validates closedness, convexity, planarity and orientation.
  const Scene s = load_scene_text(
      "objects:\n  - {prototype: " + name + ", position: [0, 0, 0]}\n" + kRays, "t.yaml");
  ASSERT_EQ(s.prototypes.size(), 1u);
  EXPECT_EQ(s.prototypes[0].name, name);
  EXPECT_EQ(s.prototypes[0].faces.size(), static_cast<std::size_t>(faces));
  // Euler: V - E + F = 2.
  std::size_t edges = 0;
  for (const Face& f : s.prototypes[0].faces) edges += f.loop.size();
  EXPECT_EQ(
      static_cast<long>(s.prototypes[0].vertices.size()) - static_cast<long>(edges / 2) + faces, 2);
  // The ray along +z through the centre hits it.
  const SinCosRom rom{RomConfig{}};
  const NearestHit h = ReferenceModel(s, rom).trace(s.rays[0]);
  EXPECT_TRUE(h.hit);
  EXPECT_GT(h.t, 8.0);
  EXPECT_LT(h.t, 9.5);
}

INSTANTIATE_TEST_SUITE_P(FaceCounts, BuiltinShape,
                         ::testing::Values(4, 5, 6, 7, 8, 12, 20, 24, 36, 100, 1000));

TEST(BuiltinPrototypes, OutOfRangeFaceCountsAreUnknown) {
  EXPECT_INPUT_ERROR(tb::input_error_of([] {
                       load_scene_text("objects:\n  - {prototype: faces3, position: [0, 0, 0]}\n" +
                                           std::string(kRays),
                                       "t.yaml");
                     }),
                     "faces3", "t.yaml", 2, "unknown prototype 'faces3'");
}

TEST(BuiltinPrototypes, ADeclaredPrototypeOfTheSameNameWins) {
  const Scene s = load_scene_text(
      "prototypes:\n  faces6:\n    vertices: [[0,0,0],[1,0,0],[0,1,0],[0,0,1]]\n"
      "    faces: [[0,2,1],[0,1,3],[0,3,2],[1,2,3]]\n"
      "objects:\n  - {prototype: faces6, position: [0, 0, 0]}\n" +
          std::string(kRays),
      "t.yaml");
  EXPECT_EQ(s.prototypes[0].faces.size(), 4u);
}

TEST(Generator, SameSeedSameObjectsAndTheSeedIsRecorded) {
  const std::string text = generated(
      "{count: 500, seed: 42, faces: 12, position: {min: [-5, -5, 0], max: [5, 5, 20]}, "
      "angles: {min: [0, -90, 0], max: [360, 90, 360]}}");
  const Scene a = load_scene_text(text, "t.yaml");
  const Scene b = load_scene_text(text, "t.yaml");
  ASSERT_EQ(a.objects.size(), 500u);
  EXPECT_EQ(a.generator_seed, 42u);
  std::set<double> xs;
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].position, b.objects[i].position);
    EXPECT_EQ(a.objects[i].angles_deg, b.objects[i].angles_deg);
    const glm::dvec3 p = a.objects[i].position, g = a.objects[i].angles_deg;
    EXPECT_TRUE(p.x >= -5 && p.x < 5 && p.y >= -5 && p.y < 5 && p.z >= 0 && p.z < 20);
    EXPECT_TRUE(g.y >= -90 && g.y < 90);
    xs.insert(p.x);
  }
  EXPECT_GT(xs.size(), 490u);  // not a constant
  const Scene c = load_scene_text(generated("{count: 500, seed: 43, faces: 12, position: {min: "
                                            "[-5, -5, 0], max: [5, 5, 20]}}"),
                                  "t.yaml");
  EXPECT_NE(c.objects[0].position, a.objects[0].position);
  EXPECT_EQ(c.objects[0].angles_deg, glm::dvec3(0.0));  // no angles: all zero
}

TEST(Generator, PinnedValuesAreTheSameOnEveryMachine) {
  // mt19937_64 is fully specified by the standard and the mapping to [0, 1) is our own, so
  // these numbers must never change. They were computed by a separate implementation of
  // MT19937-64 (checked against the standard's 10000th output for the default seed); each
  // object draws x, y, z, then psi, theta, gamma.
  const Scene s = load_scene_text(
      generated("{count: 2, seed: 1, faces: 4, position: {min: [0, 0, 0], max: [1, 1, 1]}}"),
      "t.yaml");
  EXPECT_EQ(s.objects[0].position.x, 0.13387664401253263);
  EXPECT_EQ(s.objects[1].position.z, 0.5698471487020966);
}

TEST(Generator, Rejections) {
  const auto err = [](const std::string& body) {
    return tb::input_error_of([&] { load_scene_text(generated(body), "t.yaml"); });
  };
  const std::string box = "position: {min: [0, 0, 0], max: [1, 1, 1]}";
  EXPECT_INPUT_ERROR(err("{count: 0, seed: 1, faces: 4, " + box + "}"), "count 0", "t.yaml", 2,
                     "count");
  EXPECT_INPUT_ERROR(err("{count: 5, faces: 4, " + box + "}"), "no seed", "t.yaml", 2, "seed");
  EXPECT_INPUT_ERROR(err("{count: 5, seed: 1, faces: 3, " + box + "}"), "faces 3", "t.yaml", 2,
                     "faces");
  EXPECT_INPUT_ERROR(err("{count: 5, seed: 1, " + box + "}"), "no prototype", "t.yaml", 2,
                     "prototype' or 'faces'");
  EXPECT_INPUT_ERROR(err("{count: 5, seed: 1, faces: 4, prototype: faces4, " + box + "}"), "both",
                     "t.yaml", 2, "not both");
  EXPECT_INPUT_ERROR(
      err("{count: 5, seed: 1, faces: 4, position: {min: [2, 0, 0], max: [1, 1, 1]}}"),
      "inverted box", "t.yaml", 2, "min must not exceed max");
  EXPECT_INPUT_ERROR(err("{count: 5, seed: 1, faces: 4, " + box + ", colour: red}"), "unknown key",
                     "t.yaml", 2, "colour");
}

TEST(SceneOverrides, ChangeGeneratorParameters) {
  const std::string text =
      generated("{count: 10, seed: 1, faces: 4, position: {min: [0, 0, 0], max: [1, 1, 1]}}");
  const Scene s = load_scene_text(
      text, "t.yaml", {{"objects.generate.count", "25"}, {"objects.generate.faces", "36"}});
  EXPECT_EQ(s.objects.size(), 25u);
  EXPECT_EQ(s.prototypes[0].faces.size(), 36u);
  EXPECT_INPUT_ERROR(tb::input_error_of([&] {
                       load_scene_text(text, "t.yaml", {{"objects.generate.count", "-1"}});
                     }),
                     "bad override", "--scene-set objects.generate.count=-1", 0, "count");
  EXPECT_INPUT_ERROR(tb::input_error_of([&] {
                       load_scene_text(text, "t.yaml", {{"objects.generate.size", "2"}});
                     }),
                     "unknown key", "--scene-set objects.generate.size=2", 0, "size");
}

TEST(SceneTable, WrittenSceneReloadsBitForBit) {
  tb::TempDir tmp;
  const std::string text =
      "prototypes:\n  slab:\n    vertices: [[-1,-1,-1],[1,-1,-1],[1,1,-1],[-1,1,-1],"
      "[-1,-1,1],[1,-1,1],[1,1,1],[-1,1,1]]\n    faces:\n      - {loop: [4,5,6,7], normal: [0, 0, "
      "3]}\n"
      "      - [0,3,2,1]\n      - [1,2,6,5]\n      - [0,4,7,3]\n      - [2,3,7,6]\n      - "
      "[0,1,5,4]\n"
      "objects:\n  generate: {count: 300, seed: 9, prototype: slab, position: {min: [-9, -9, 5], "
      "max: [9, 9, 30]}, angles: {min: [0, 0, 0], max: [360, 180, 360]}}\n"
      "camera: {eye: [0, 0, 0], look_at: [0, 0, 1], up: [0, 1, 0], fov_deg: 50, width: 8, height: "
      "6}\n";
  const Scene a = load_scene_text(text, "t.yaml");
  tb::write_file(tmp / "objects.csv", object_table_csv(a));
  tb::write_file(tmp / "scene.yaml", scene_yaml_with_table(a, "objects.csv"));
  const Scene b = load_scene((tmp / "scene.yaml").string());
  ASSERT_EQ(b.objects.size(), a.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(b.objects[i].position, a.objects[i].position);
    EXPECT_EQ(b.objects[i].angles_deg, a.objects[i].angles_deg);
  }
  ASSERT_EQ(b.rays.size(), a.rays.size());
  for (std::size_t r = 0; r < a.rays.size(); ++r)
    EXPECT_EQ(b.rays[r].direction, a.rays[r].direction);
  for (std::size_t f = 0; f < a.prototypes[0].faces.size(); ++f) {
    EXPECT_EQ(b.prototypes[0].faces[f].normal, a.prototypes[0].faces[f].normal);
    EXPECT_EQ(b.prototypes[0].faces[f].d, a.prototypes[0].faces[f].d);
  }
}

TEST(SceneCommand, WritesTableAndSceneThatRunIdentically) {
  tb::TempDir tmp;
  tb::write_file(
      tmp / "gen.yaml",
      generated("{count: 40, seed: 3, faces: 8, position: {min: [-2, -2, 0], max: [2, 2, 9]}}"));
  const tb::Outcome w = tb::run_raycross(
      {"scene", "--scene", (tmp / "gen.yaml").string(), "--out", (tmp / "t/table.csv").string()},
      tmp);
  ASSERT_EQ(w.status, 0) << w.err;
  EXPECT_EQ(tb::slurp(tmp / "t/table.csv").substr(0, 32), "prototype,x,y,z,psi,theta,gamma\n");
  const std::string cfg = tb::source_path("configs/default.yaml");
  ASSERT_EQ(tb::run_raycross({"run", "--config", cfg, "--scene", (tmp / "gen.yaml").string(),
                              "--out", (tmp / "a").string()},
                             tmp)
                .status,
            0);
  ASSERT_EQ(tb::run_raycross({"run", "--config", cfg, "--scene", (tmp / "t/table.yaml").string(),
                              "--out", (tmp / "b").string()},
                             tmp)
                .status,
            0);
  EXPECT_EQ(tb::slurp(tmp / "a/results.csv"), tb::slurp(tmp / "b/results.csv"));
  const tb::Outcome bad = tb::run_raycross(
      {"scene", "--scene", (tmp / "gen.yaml").string(), "--out", (tmp / "t.txt").string()}, tmp);
  EXPECT_EQ(bad.status, 2);
  EXPECT_FALSE(std::filesystem::exists(tmp / "t.txt"));
}

}  // namespace
}  // namespace raycross
