#include "import/pose.h"

#include <cmath>

#include <glm/matrix.hpp>

#include "datapath/rom_core.h"

namespace raycross {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegrees = 180.0 / kPi;

}  // namespace

glm::dvec3 angles_of(const RotationMatrix& d) {
  // Row 0 is (ct cp, ct sp, -st); rows 1 and 2 then give gamma for that psi (docs/format.md §1):
  // cp D11 - sp D10 = cg and sp D20 - cp D21 = sg hold for every theta, so the pair stays
  // accurate down to and at gimbal lock, where psi alone is undefined.
  const double ct = std::hypot(d.row[0].x, d.row[0].y);
  const double theta = std::atan2(-d.row[0].z, ct);
  const double psi = ct > 0.0 ? std::atan2(d.row[0].y, d.row[0].x) : 0.0;
  const double sp = std::sin(psi), cp = std::cos(psi);
  const double gamma =
      std::atan2(sp * d.row[2].x - cp * d.row[2].y, cp * d.row[1].y - sp * d.row[1].x);
  return {psi * kDegrees, theta * kDegrees, gamma * kDegrees};
}

RotationMatrix matrix_of(const glm::dvec3& angles_deg) {
  return mtr2_matrix(PoseSinCos{sincos_degrees(angles_deg.x), sincos_degrees(angles_deg.y),
                                sincos_degrees(angles_deg.z)});
}

std::optional<glm::dmat3> nearest_rotation(const glm::dmat3& a) {
  glm::dmat3 q = a;
  const double det = glm::determinant(a);
  if (!std::isfinite(det) || det == 0.0) return std::nullopt;
  if (det < 0.0) q[2] = -q[2];
  // Newton's iteration for the orthogonal polar factor, scaled for fast convergence (Higham,
  // "Computing the polar decomposition", 1986): quadratic once near, a few dozen steps at most.
  for (int k = 0; k < 100; ++k) {
    const glm::dmat3 inv_t = glm::transpose(glm::inverse(q));
    const double dq = std::abs(glm::determinant(q));
    if (!(dq > 0.0) || !std::isfinite(dq)) return std::nullopt;
    const double g = 1.0 / std::cbrt(dq);  // both terms then have a unit determinant
    const glm::dmat3 next = 0.5 * (g * q + inv_t / g);
    double change = 0.0;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) change = std::max(change, std::abs(next[c][r] - q[c][r]));
    q = next;
    if (change < 1e-14) break;
  }
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (!std::isfinite(q[c][r])) return std::nullopt;
  return q;
}

RotationMatrix world_to_object(const glm::dmat3& r) {
  // D = R^T: row i of D is column i of R.
  RotationMatrix d;
  for (int i = 0; i < 3; ++i) d.row[i] = r[i];
  return d;
}

}  // namespace raycross
