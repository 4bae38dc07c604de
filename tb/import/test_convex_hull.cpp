// Convex hulls through Qhull with coplanar facets merged: the faces a box should have, every
// input point inside, the scene loader's checks passed, and the errors of flat input.
#include <gtest/gtest.h>

#include <random>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "import/convex_hull.h"
#include "input/scene.h"

namespace raycross {
namespace {

// Through the scene loader (closed, convex, planar, outward): the loaded prototype.
Prototype loaded(const ConvexHull& hull) {
  Scene s;
  Prototype p;
  p.name = "hull";
  p.vertices = hull.vertices;
  for (const std::vector<int>& loop : hull.faces) {
    Face f;
    f.loop = loop;
    p.faces.push_back(f);
  }
  s.prototypes.push_back(p);
  s.rays.push_back({glm::dvec3(0.0), glm::dvec3(0.0, 0.0, 1.0)});
  return load_scene_text(scene_yaml(s, ""), "hull.yaml").prototypes.at(0);
}

std::vector<glm::dvec3> box(const glm::dmat3& r, const glm::dvec3& size) {
  std::vector<glm::dvec3> p;
  for (int i = 0; i < 8; ++i)
    p.push_back(r * glm::dvec3((i & 1) ? size.x : -size.x, (i & 2) ? size.y : -size.y,
                               (i & 4) ? size.z : -size.z));
  return p;
}

void expect_contains(const Prototype& p, const std::vector<glm::dvec3>& points, double tol) {
  for (const glm::dvec3& x : points)
    for (const Face& f : p.faces) ASSERT_LE(glm::dot(f.normal, x) + f.d, tol);
}

TEST(ConvexHull, ABoxHasSixQuadrilateralFaces) {
  std::vector<glm::dvec3> points = box(glm::dmat3(1.0), {1.0, 2.0, 3.0});
  points.push_back({0.1, 0.2, 0.3});  // inside
  points.push_back(points[0]);        // a duplicate
  const ConvexHull hull = convex_hull(points);
  ASSERT_EQ(hull.error, "");
  EXPECT_EQ(hull.faces.size(), 6u);
  EXPECT_EQ(hull.vertices.size(), 8u);
  for (const auto& f : hull.faces) EXPECT_EQ(f.size(), 4u);
  expect_contains(loaded(hull), points, 1e-12);
}

TEST(ConvexHull, ARotatedBoxStillHasSixFaces) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const glm::dmat3 r = glm::mat3_cast(glm::normalize(glm::dquat(n(rng), n(rng), n(rng), n(rng))));
    const std::vector<glm::dvec3> points = box(r, {0.5, 4.0, 1e3});
    const ConvexHull hull = convex_hull(points);
    ASSERT_EQ(hull.error, "");
    EXPECT_EQ(hull.faces.size(), 6u) << i;
    expect_contains(loaded(hull), points, 1e-9);
  }
}

TEST(ConvexHull, AFacetedCylinderKeepsItsSidesAndMergesItsCaps) {
  // 32 sides, each split into two triangles by Qhull, and two caps of 32 coplanar vertices.
  std::vector<glm::dvec3> points;
  for (int k = 0; k < 32; ++k) {
    const double a = 2.0 * 3.14159265358979323846 * k / 32;
    points.push_back({std::cos(a), std::sin(a), -1.0});
    points.push_back({std::cos(a), std::sin(a), 1.0});
  }
  const ConvexHull hull = convex_hull(points);
  ASSERT_EQ(hull.error, "");
  EXPECT_EQ(hull.faces.size(), 34u);
  expect_contains(loaded(hull), points, 1e-12);
}

TEST(ConvexHull, EveryPointOfACloudIsInsideAndEulerHolds) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<glm::dvec3> points;
  for (int i = 0; i < 2000; ++i) points.push_back({n(rng) * 50.0 + 7.0, n(rng), n(rng) * 3.0});
  const ConvexHull hull = convex_hull(points);
  ASSERT_EQ(hull.error, "");
  const Prototype p = loaded(hull);
  expect_contains(p, points, 1e-9 * 100.0);
  std::size_t edges = 0;
  for (const auto& f : hull.faces) edges += f.size();
  EXPECT_EQ(static_cast<long>(hull.vertices.size()) - static_cast<long>(edges / 2) +
                static_cast<long>(hull.faces.size()),
            2);
  // The same points give the same hull.
  const ConvexHull again = convex_hull(points);
  EXPECT_EQ(again.faces, hull.faces);
  EXPECT_EQ(again.vertices, hull.vertices);
}

TEST(ConvexHull, FlatOrTooFewPointsAreNotASolid) {
  std::vector<glm::dvec3> flat;
  for (int i = 0; i < 10; ++i) flat.push_back({i * 1.0, (i * 7 % 5) * 1.0, 2.0});
  const ConvexHull h = convex_hull(flat);
  EXPECT_TRUE(h.faces.empty());
  EXPECT_NE(h.error.find("Qhull"), std::string::npos) << h.error;
  const ConvexHull few = convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  EXPECT_NE(few.error.find("at least 4"), std::string::npos) << few.error;
  std::vector<glm::dvec3> line;
  for (int i = 0; i < 6; ++i) line.push_back({i * 1.0, i * 2.0, i * 3.0});
  EXPECT_FALSE(convex_hull(line).error.empty());
}

}  // namespace
}  // namespace raycross
