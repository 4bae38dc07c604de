// The exact reference's cheapest test of a ray-object pair (exact_filter.h): a few of the
// prototype's faces (up to 24, all of a small prototype's) bound it on all sides. Since t_in is
// at least the t of every entering face and t_out at most that of every leaving one, two of them
// can prove that the ray neither crosses the object nor starts inside it, and bound its margin
// from below.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "reference/filter_faces.h"

namespace raycross {

// A prototype's bounding faces, by index, from its faces' normals (doubles, any length).
std::vector<std::size_t> bounding_faces(const std::vector<std::array<double, 3>>& normals);

// Whether the bounding faces prove that the ray (o, v: in the object's frame) neither crosses
// the object nor starts inside it: t_in > t_out when some bounding entering face's t exceeds
// some leaving one's, and t_out < 0 when a leaving one's t is negative. Faces whose bounds
// leave their side or t open are left out: fewer faces prove less, never something false.
// `margin_lo`: a lower bound on the object's margin where its t's are below 2^1000
// (every_t_below_2_1000()), 0 when none is known.
bool bounding_faces_reject(const FaceArrays& bounding, const BallVector& o, const BallVector& v,
                           FaceBoundsScratch& scratch, double& margin_lo);

// A lower bound on the margin finish_crossing() gives an object with t_in >= a > b >= t_out,
// both t's below 2^1000 in magnitude.
double gap_margin_lo(double a, double b);

// Every face's |t| is below 2^1000 for a ray with |o|'s components at most o_max and v within
// `v`: |dev| <= sum |n_k| max |o_k| + |d| and |div| exceeds that times 2^-1000.
// finish_crossing()'s t_in, t_out and gap are then finite and its margin a number, as
// gap_margin_lo() needs.
bool every_t_below_2_1000(const FaceArrays& faces, const BallVector& v, double o_max);

}  // namespace raycross
