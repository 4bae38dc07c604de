// Rotation matrices as the scene format's three angles, against the project's own MTR2 matrix
// (docs/format.md §1: D = Rx(gamma) Ry(theta) Rz(psi), world to object), and the polar
// decomposition that separates a node transform's rotation from its scale, shear and mirror.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>

#include "import/pose.h"

namespace raycross {
namespace {

double max_difference(const RotationMatrix& a, const RotationMatrix& b) {
  double m = 0.0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(a.row[r][c] - b.row[r][c]));
  return m;
}

// A uniformly random rotation (unit quaternion), as D's rows.
RotationMatrix random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const glm::dquat q = glm::normalize(glm::dquat(n(rng), n(rng), n(rng), n(rng)));
  return world_to_object(glm::mat3_cast(q));
}

TEST(Pose, AnglesOfARandomRotationGiveItBackThroughMtr2) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 10000; ++i) {
    const RotationMatrix d = random_rotation(rng);
    const glm::dvec3 angles = angles_of(d);
    EXPECT_LE(max_difference(matrix_of(angles), d), 2e-15) << i;
    EXPECT_LE(std::abs(angles.y), 90.0);
  }
}

TEST(Pose, AnglesRoundTripThroughTheMatrix) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-179.0, 179.0), half(-89.0, 89.0);
  for (int i = 0; i < 10000; ++i) {
    const glm::dvec3 a(u(rng), half(rng), u(rng));
    const glm::dvec3 back = angles_of(matrix_of(a));
    // Away from gimbal lock the angles themselves come back.
    EXPECT_NEAR(back.x, a.x, 1e-9);
    EXPECT_NEAR(back.y, a.y, 1e-9);
    EXPECT_NEAR(back.z, a.z, 1e-9);
  }
}

TEST(Pose, GimbalLockKeepsTheMatrix) {
  // theta = +-90: only psi - gamma (or psi + gamma) is defined; the matrix must still match.
  for (double theta : {90.0, -90.0, 89.9999999, -89.9999999})
    for (double psi : {0.0, 30.0, -120.0})
      for (double gamma : {0.0, 45.0, 170.0}) {
        const RotationMatrix d = matrix_of({psi, theta, gamma});
        EXPECT_LE(max_difference(matrix_of(angles_of(d)), d), 2e-15)
            << psi << " " << theta << " " << gamma;
      }
}

TEST(Pose, TheConventionIsTheFormatsYawPitchRoll) {
  // docs/format.md: D = Rx(gamma) Ry(theta) Rz(psi) as passive rotations; a prototype's vertex
  // x lies at P + D^T x. A yaw of 90 degrees turns the object's +x onto the world's +y.
  const RotationMatrix d = matrix_of({90.0, 0.0, 0.0});
  const glm::dvec3 x_world = d.row[0];  // D^T e_x: column 0 of D^T is row 0 of D
  EXPECT_NEAR(x_world.x, 0.0, 1e-15);
  EXPECT_NEAR(x_world.y, 1.0, 1e-15);
  // A rotation about world z by 90 degrees (object to world) decomposes into psi = 90.
  const glm::dmat3 rz(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0);  // columns
  const glm::dvec3 a = angles_of(world_to_object(rz));
  EXPECT_NEAR(a.x, 90.0, 1e-12);
  EXPECT_NEAR(a.y, 0.0, 1e-12);
  EXPECT_NEAR(a.z, 0.0, 1e-12);
  // And pitch, then roll, each alone.
  EXPECT_NEAR(angles_of(matrix_of({0.0, 35.0, 0.0})).y, 35.0, 1e-12);
  EXPECT_NEAR(angles_of(matrix_of({0.0, 0.0, -60.0})).z, -60.0, 1e-12);
}

TEST(Pose, NearestRotationSeparatesScaleAndMirror) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 200; ++i) {
    const RotationMatrix d = random_rotation(rng);
    glm::dmat3 r;
    for (int k = 0; k < 3; ++k) r[k] = d.row[k];  // R = D^T, column k = row k of D
    const glm::dmat3 scale(2.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 3.0);
    const std::optional<glm::dmat3> found = nearest_rotation(r * scale);
    ASSERT_TRUE(found);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) EXPECT_NEAR((*found)[c][k], r[c][k], 1e-13);
    // Mirrored: a proper rotation all the same, the residual R^T A having det < 0.
    const glm::dmat3 mirrored = r * scale * glm::dmat3(-1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0);
    const std::optional<glm::dmat3> proper = nearest_rotation(mirrored);
    ASSERT_TRUE(proper);
    EXPECT_NEAR(glm::determinant(*proper), 1.0, 1e-13);
    EXPECT_NEAR(glm::determinant(glm::transpose(*proper) * mirrored), -3.0, 1e-12);
    const glm::dmat3 should_be_identity = glm::transpose(*proper) * *proper;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(should_be_identity[c][k], c == k ? 1.0 : 0.0, 1e-14);
  }
}

TEST(Pose, SingularTransformsHaveNoRotation) {
  EXPECT_FALSE(nearest_rotation(glm::dmat3(0.0)));
  EXPECT_FALSE(nearest_rotation(glm::dmat3(1.0, 0, 0, 0, 1.0, 0, 0, 0, 0.0)));
  EXPECT_FALSE(nearest_rotation(glm::dmat3(NAN)));
}

}  // namespace
}  // namespace raycross
