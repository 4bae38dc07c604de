// Node transforms as the scene format's poses (docs/format.md §1): an object is placed by a
// position P and three angles whose matrix D = Rx(gamma) Ry(theta) Rz(psi) maps world to object
// coordinates, so a prototype vertex x lies at P + D^T x. A model's node transform is a general
// affine map x -> A x + t; its rotation goes into the angles and the rest of A (scale, shear, a
// mirror) into the prototype's vertices.
#pragma once

#include <optional>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "datapath/mtr2_core.h"

namespace raycross {

// The angles [psi, theta, gamma] in degrees of a proper rotation D (row-major, as mtr2_matrix
// gives it): mtr2_matrix(sincos of the angles) reproduces D to rounding. theta is in [-90, 90],
// psi and gamma in [-180, 180]; at theta = +-90 (gimbal lock) psi is 0 and gamma carries the
// remaining rotation about the common axis.
glm::dvec3 angles_of(const RotationMatrix& d);

// The rotation matrix of three angles in degrees, with the exact sin/cos the ideal ROM gives:
// what the model's MTR2 computes in fp64.
RotationMatrix matrix_of(const glm::dvec3& angles_deg);

// The nearest rotation to A (a proper rotation, det +1), found by polar decomposition of A, or
// of A with its third column negated when det A < 0 (the mirror then stays with the rest).
// Empty when A is singular or not finite.
std::optional<glm::dmat3> nearest_rotation(const glm::dmat3& a);

// The mirror the prototype takes for a transform with det A < 0: z -> -z in its own frame.
inline glm::dmat3 mirror_z() { return glm::dmat3(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0); }

// D = R^T as the format's row-major matrix (R maps object to world coordinates, glm columns).
RotationMatrix world_to_object(const glm::dmat3& r);

}  // namespace raycross
