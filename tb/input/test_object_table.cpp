// Object tables (docs/format.md §2): objects read from a CSV file beside the scene, its
// accepted forms, and every rejection with the table's file and row line.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "common/cli_util.h"
#include "common/cube_scene.h"
#include "input/scene.h"
#include "util/input_error.h"

namespace raycross {
namespace {

namespace fs = std::filesystem;
using tb::CubeScene;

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

// Writes `contents` to `name` in `dir` and returns its path.
std::string put(const tb::TempDir& dir, const std::string& name, const std::string& contents) {
  const std::string path = (dir / name).string();
  tb::write_file(path, contents);
  return path;
}

TEST(SceneTable, LoadsObjectsFromCsvBesideTheScene) {
  tb::TempDir dir;
  put(dir, "objects.csv",
      kCsvHeader +
          "p,1,2,3,10,20,30\n"
          "q,-1.5,0,1e3,0,0,0\n"
          " p , +4 , -0 , .5 , 90 , -90 , 360 \n");
  const std::string scene_path = put(dir, "scene.yaml", table_scene("objects.csv"));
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
  tb::TempDir dir;
  put(dir, "a.csv", "prototype,x,y,z,psi,theta,gamma\r\np,1,2,3,4,5,6\r\nq,7,8,9,0,0,0\r\n\r\n\n");
  put(dir, "b.csv", kCsvHeader + "q,1,2,3,4,5,6");
  put(dir, "c.csv", kCsvHeader);
  EXPECT_EQ(load_scene(put(dir, "a.yaml", table_scene("a.csv"))).objects.size(), 2u);
  const Scene b = load_scene(put(dir, "b.yaml", table_scene("b.csv")));
  ASSERT_EQ(b.objects.size(), 1u);
  EXPECT_EQ(b.objects[0].angles_deg, glm::dvec3(4, 5, 6));
  EXPECT_TRUE(load_scene(put(dir, "c.yaml", table_scene("c.csv"))).objects.empty());
}

TEST(SceneTable, PathIsRelativeToTheSceneFile) {
  tb::TempDir dir;
  fs::create_directory(dir.path() / "sub");
  put(dir, "sub/objs.csv", kCsvHeader + "p,0,0,5,0,0,0\n");
  const Scene scene = load_scene(put(dir, "scene.yaml", table_scene("sub/objs.csv")));
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.objects[0].position.z, 5.0);
}

// One refused table: the row line its error must name and a fragment of the reason.
struct TableRefusal {
  std::string name;  // the case's name in the test list
  std::string csv;
  int line = 0;
  std::string fragment;
};

std::ostream& operator<<(std::ostream& os, const TableRefusal& r) { return os << r.name; }

class RefusedTable : public ::testing::TestWithParam<TableRefusal> {};

// The message names the CSV file and the row's line.
TEST_P(RefusedTable, ErrorNamesTheCsvFileAndRowLine) {
  const TableRefusal& r = GetParam();
  tb::TempDir dir;
  const std::string csv_path = put(dir, "objects.csv", r.csv);
  try {
    load_scene(put(dir, "scene.yaml", table_scene("objects.csv")));
    ADD_FAILURE() << "accepted:\n" << r.csv;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), csv_path);
    EXPECT_EQ(e.line(), r.line) << e.message();
    EXPECT_NE(e.reason().find(r.fragment), std::string::npos) << e.message();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Rows, RefusedTable,
    ::testing::Values(
        TableRefusal{"HeaderOfFourColumns", "prototype,x,y,z\np,1,2,3\n", 1,
                     "header must be exactly"},
        TableRefusal{"EmptyFile", "", 1, "header must be exactly"},
        TableRefusal{"UnknownPrototype",
                     kCsvHeader + "p,1,2,3,0,0,0\np,1,2,3,0,0,0\nr,1,2,3,0,0,0\n", 4,
                     "unknown prototype 'r'"},
        TableRefusal{"NotANumber", kCsvHeader + "p,1,2,3,0,0,0\np,1,abc,3,0,0,0\n", 3, "column y"},
        TableRefusal{"NanAngle", kCsvHeader + "p,1,2,3,0,0,nan\n", 2, "column gamma"},
        TableRefusal{"InfiniteAngle", kCsvHeader + "p,1,2,3,0,0,inf\n", 2, "not finite"},
        TableRefusal{"OverflowingAngle", kCsvHeader + "p,1,2,3,0,0,1e999\n", 2, "not finite"},
        TableRefusal{"SixFields", kCsvHeader + "p,1,2,3,0,0\n", 2, "expected 7 fields"},
        TableRefusal{"EightFields", kCsvHeader + "p,1,2,3,0,0,0,0\n", 2, "found 8"},
        TableRefusal{"EmptyRowInTheMiddle", kCsvHeader + "p,1,2,3,0,0,0\n\np,1,2,3,0,0,0\n", 3,
                     "empty row"},
        TableRefusal{"EmptyField", kCsvHeader + "p,1,2,,0,0,0\n", 2, "column z"},
        TableRefusal{"TwoNumbersInAField", kCsvHeader + "p,1,2,3 4,0,0,0\n", 2, "column z"}),
    [](const ::testing::TestParamInfo<TableRefusal>& info) { return info.param.name; });

TEST(SceneTable, MissingTableIsReportedAtTheSceneLine) {
  tb::TempDir dir;
  try {
    load_scene(put(dir, "scene.yaml", table_scene("absent.csv")));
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

// Load speed is measured by tools/bench.py; this checks a large table's content.
TEST(SceneTable, ManyRowsLoadExactly) {
  tb::TempDir dir;
  constexpr int kRows = 200000;
  std::string csv = kCsvHeader;
  csv.reserve(kRows * 48);
  char row[128];
  for (int i = 0; i < kRows; ++i) {
    std::snprintf(row, sizeof row, "%s,%d.25,%d,-%d.5,%d,%d,%d\n", i % 3 ? "p" : "q", i, i % 97,
                  i % 13, i % 360, i % 180 - 90, i % 7);
    csv += row;
  }
  put(dir, "objects.csv", csv);
  const Scene scene = load_scene(put(dir, "scene.yaml", table_scene("objects.csv")));
  ASSERT_EQ(scene.objects.size(), static_cast<std::size_t>(kRows));
  const Object& last = scene.objects.back();
  const int i = kRows - 1;
  EXPECT_EQ(last.prototype, i % 3 ? 0u : 1u);
  EXPECT_EQ(last.position, glm::dvec3(i + 0.25, i % 97, -(i % 13 + 0.5)));
  EXPECT_EQ(last.angles_deg, glm::dvec3(i % 360, i % 180 - 90, i % 7));
  EXPECT_EQ(scene.objects[0].prototype, 1u);
  // Counted before it is read: allocated once at its size, never grown by doubling.
  EXPECT_LE(scene.objects.capacity(), static_cast<std::size_t>(kRows) + 1);

  // Read in blocks: the same objects with CRLF line ends, and a bad row several blocks in is
  // reported at its own line.
  std::string crlf;
  for (char c : csv) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  put(dir, "crlf.csv", crlf);
  const Scene again = load_scene(put(dir, "crlf.yaml", table_scene("crlf.csv")));
  ASSERT_EQ(again.objects.size(), scene.objects.size());
  for (std::size_t k = 0; k < again.objects.size(); k += 997) {
    EXPECT_EQ(again.objects[k].position, scene.objects[k].position) << k;
    EXPECT_EQ(again.objects[k].angles_deg, scene.objects[k].angles_deg) << k;
  }
  put(dir, "bad.csv", crlf + "p,1,2,3,0,0,zero\r\n");
  try {
    load_scene(put(dir, "bad.yaml", table_scene("bad.csv")));
    ADD_FAILURE() << "accepted a bad last row";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), kRows + 2) << e.message();
    EXPECT_NE(e.reason().find("column gamma"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace raycross
