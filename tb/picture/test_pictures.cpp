// The pictures of a camera run: image.png, depth.png and objects.png W x H, read back with
// libpng and checked against results.csv pixel by pixel (a miss is background, each object
// one colour); error.png only for a reduced format, marking what differs from the exact
// reference; nothing without a camera; the same run gives the same bytes.
#include <png.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/cli_util.h"
#include "common/cube_prototype.h"

namespace raycross {
namespace {

struct Png {
  int width = 0, height = 0;
  std::vector<std::array<int, 3>> pixels;
};

Png read_png(const tb::fs::path& path) {
  Png out;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return out;
  image.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> buffer(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, buffer.data(), 0, nullptr)) return out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  for (std::size_t i = 0; i + 2 < buffer.size(); i += 3)
    out.pixels.push_back({buffer[i], buffer[i + 1], buffer[i + 2]});
  return out;
}

// hit and object per ray from results.csv.
std::vector<std::pair<bool, int>> results(const tb::fs::path& csv) {
  std::vector<std::pair<bool, int>> out;
  std::istringstream is(tb::slurp(csv));
  std::string line;
  std::getline(is, line);
  while (std::getline(is, line)) {
    std::istringstream row(line);
    std::string ray, hit, object;
    std::getline(row, ray, ',');
    std::getline(row, hit, ',');
    std::getline(row, object, ',');
    out.push_back({hit == "1", std::stoi(object)});
  }
  return out;
}

const std::string kScene = tb::kCubePrototype + R"(objects:
  - {prototype: cube, position: [-2.5, 0, 0], angles: [30, 20, 10]}
  - {prototype: cube, position: [2.5, 0, 0], angles: [-15, 40, 0]}
  - {prototype: cube, position: [0, 3, 1]}
camera: {eye: [0, -15, 4], look_at: [0, 0, 0], up: [0, 0, 1], fov_deg: 40, width: 48, height: 32}
)";

tb::Outcome run(const tb::TempDir& tmp, const std::string& out,
                std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"run",
                                   "--config",
                                   tb::source_path("configs/default.yaml"),
                                   "--scene",
                                   (tmp / "scene.yaml").string(),
                                   "--out",
                                   (tmp / out).string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return tb::run_raycross(args, tmp);
}

TEST(Pictures, ACameraRunWritesThreePicturesThatMatchItsResults) {
  tb::TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kScene);
  const tb::Outcome o = run(tmp, "out");
  ASSERT_EQ(o.status, 0) << o.err;
  const auto rays = results(tmp / "out" / "results.csv");
  ASSERT_EQ(rays.size(), 48u * 32u);
  for (const char* name : {"image.png", "depth.png", "objects.png"}) {
    const Png png = read_png(tmp / "out" / name);
    EXPECT_EQ(png.width, 48) << name;
    EXPECT_EQ(png.height, 32) << name;
    ASSERT_EQ(png.pixels.size(), rays.size()) << name;
  }
  EXPECT_FALSE(tb::fs::exists(tmp / "out" / "error.png"));  // fp64
  const Png objects = read_png(tmp / "out" / "objects.png");
  const Png depth = read_png(tmp / "out" / "depth.png");
  std::map<int, std::array<int, 3>> colour_of;
  std::set<std::array<int, 3>> colours;
  for (std::size_t p = 0; p < rays.size(); ++p) {
    if (!rays[p].first) {
      EXPECT_EQ(objects.pixels[p], (std::array<int, 3>{0, 0, 0})) << p;
      EXPECT_EQ(depth.pixels[p], (std::array<int, 3>{0, 0, 0})) << p;
      continue;
    }
    EXPECT_NE(depth.pixels[p], (std::array<int, 3>{0, 0, 0})) << p;
    const auto [it, inserted] = colour_of.emplace(rays[p].second, objects.pixels[p]);
    EXPECT_EQ(it->second, objects.pixels[p]) << "object " << rays[p].second << " has two colours";
    if (inserted) colours.insert(objects.pixels[p]);
  }
  EXPECT_EQ(colour_of.size(), 3u);  // all three cubes are in view
  EXPECT_EQ(colours.size(), 3u);    // in three colours
  const nlohmann::json stats = nlohmann::json::parse(tb::slurp(tmp / "out" / "stats.json"));
  EXPECT_EQ(stats["pictures"]["files"].size(), 3u);
  EXPECT_EQ(stats["pictures"]["width"], 48);
  // The same run, the same bytes.
  ASSERT_EQ(run(tmp, "again").status, 0);
  for (const char* name : {"image.png", "depth.png", "objects.png"})
    EXPECT_EQ(tb::slurp(tmp / "out" / name), tb::slurp(tmp / "again" / name)) << name;
}

TEST(Pictures, AReducedFormatAlsoWritesTheErrorPicture) {
  tb::TempDir tmp;
  tb::write_file(tmp / "scene.yaml", kScene);
  const tb::Outcome o = run(tmp, "out", {"--set", "arith.format=fp16", "--set", "error.rays=all"});
  ASSERT_EQ(o.status, 0) << o.err;
  const Png error = read_png(tmp / "out" / "error.png");
  ASSERT_EQ(error.width, 48);
  ASSERT_EQ(error.height, 32);
  const nlohmann::json stats = nlohmann::json::parse(tb::slurp(tmp / "out" / "stats.json"));
  const nlohmann::json& e = stats["pictures"]["error"];
  EXPECT_EQ(e["rays_compared"], 48 * 32);
  // The picture's counts are the error report's (its `total`, the same exact reference).
  const nlohmann::json& total = stats["error"]["total"];
  EXPECT_EQ(e["false_hits"], total["false_hits"]["count"]);
  EXPECT_EQ(e["false_misses"], total["false_misses"]["count"]);
  // Its red and blue pixels are the false hits and misses.
  std::size_t red = 0, blue = 0;
  for (const auto& p : error.pixels) {
    red += p == std::array<int, 3>{235, 50, 40} ? 1 : 0;
    blue += p == std::array<int, 3>{50, 110, 245} ? 1 : 0;
  }
  EXPECT_EQ(red, e["false_hits"].get<std::size_t>());
  EXPECT_EQ(blue, e["false_misses"].get<std::size_t>());
}

TEST(Pictures, NoCameraNoPictures) {
  tb::TempDir tmp;
  tb::write_file(tmp / "scene.yaml", tb::kCubePrototype +
                                         "objects:\n  - {prototype: cube, position: [0, 0, 5]}\n"
                                         "rays:\n  - {origin: [0, 0, 0], direction: [0, 0, 1]}\n");
  ASSERT_EQ(run(tmp, "out").status, 0);
  EXPECT_FALSE(tb::fs::exists(tmp / "out" / "image.png"));
  const nlohmann::json stats = nlohmann::json::parse(tb::slurp(tmp / "out" / "stats.json"));
  EXPECT_TRUE(stats["pictures"].is_null());
}

}  // namespace
}  // namespace raycross
