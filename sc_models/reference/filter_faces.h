// The exact reference filter's fast per-face bounds (exact_filter.h): CR's dot products and
// t = -dev / div in plain doubles with a proven bound on their distance from the exact values,
// for the face loop, where the filter spends its time.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "reference/filter_interval.h"

namespace raycross {

// CR's per-face dot products with a forward error bound, where the per-face cost is: a plain
// double evaluation and a bound on its distance from the exact value, with no rounding
// switches and no branches. For n . c + d summed in that order (four terms), the rounding
// error is at most gamma_4 (|n| . |c| + |d|), gamma_4 = 4u / (1 - 4u) < 5u (Higham, Accuracy
// and Stability of Numerical Algorithms, 3.1), provided no product underflows or overflows;
// the values' own uncertainty (c within r of the exact vector, d within r_d) adds
// |n| . r + r_d. The bound itself is computed in doubles and then scaled by 1 + 2^-45 (far
// more than its few roundings lose) plus a few subnormal steps (products of a radius that
// underflow). Valid only when every nonzero magnitude is within kBallRange (see in_ball_range):
// products then stay between 2^-851 and 2^800.
constexpr double kBallGamma = 5.0 * 0x1p-53;
constexpr double kBallRangeLo = 0x1p-400, kBallRangeHi = 0x1p400;

inline bool in_ball_range(double x) {
  const double a = std::fabs(x);
  return a == 0.0 || (a >= kBallRangeLo && a <= kBallRangeHi);
}

inline double safe_bound(double e) {
  return e * (1.0 + 0x1p-45) + 8.0 * std::numeric_limits<double>::denorm_min();
}

// A vector known to within a radius: centre c, |exact - c| <= r componentwise; a = gamma |c| + r
// is what a face's bound needs of it.
struct BallVector {
  double c[3], a[3];
  bool in_range = true;
};

// An interval's midpoint c and a radius r rounded up: the interval lies within r of c.
inline void midpoint_radius(const Interval& x, double& c, double& r) {
  const double lo = x.lower(), hi = x.upper();
  c = lo == hi ? lo : lo + (hi - lo) / 2;  // within [lo, hi]: no overflow
  r = lo == hi ? 0.0 : next_up(std::max(hi - c, c - lo));
}

// From intervals: the midpoint and a radius rounded up.
inline BallVector ball_vector(const Interval v[3]) {
  BallVector b;
  for (int k = 0; k < 3; ++k) {
    const double lo = v[k].lower(), hi = v[k].upper();
    double c, r;
    midpoint_radius(v[k], c, r);
    b.c[k] = c;
    b.a[k] = std::fabs(c) * kBallGamma + r;
    b.in_range = b.in_range && in_ball_range(c) && r <= kBallRangeHi && std::isfinite(lo) &&
                 std::isfinite(hi);
  }
  return b;
}

// The same from a centre and a radius (|exact - c| <= r).
inline BallVector ball_vector(const double c[3], const double r[3]) {
  BallVector b;
  for (int k = 0; k < 3; ++k) {
    b.c[k] = c[k];
    b.a[k] = std::fabs(c[k]) * kBallGamma + r[k];
    b.in_range = b.in_range && in_ball_range(c[k]) && r[k] <= kBallRangeHi && std::isfinite(c[k]);
  }
  return b;
}

// A 3 x 3 matrix known to within a radius per entry (m within r of the exact matrix).
struct BallMatrix {
  double m[3][3], r[3][3];
};

// The exact M x for x within xr of xc: centres M x in doubles and radii with Higham's bound on
// the rounding (gamma_3 < kBallGamma times the sum of |products|) plus the inputs' radii
// (|m| xr + r |x| + r xr), scaled by safe_bound() for their own roundings and underflows.
inline void ball_product(const BallMatrix& a, const double xc[3], const double xr[3], double c[3],
                         double r[3]) {
  for (int k = 0; k < 3; ++k) {
    const double* m = a.m[k];
    const double* mr = a.r[k];
    c[k] = m[0] * xc[0] + m[1] * xc[1] + m[2] * xc[2];
    const double rounding =
        kBallGamma * (std::fabs(m[0] * xc[0]) + std::fabs(m[1] * xc[1]) + std::fabs(m[2] * xc[2]));
    const double inputs = std::fabs(m[0]) * xr[0] + mr[0] * (std::fabs(xc[0]) + xr[0]) +
                          std::fabs(m[1]) * xr[1] + mr[1] * (std::fabs(xc[1]) + xr[1]) +
                          std::fabs(m[2]) * xr[2] + mr[2] * (std::fabs(xc[2]) + xr[2]);
    r[k] = safe_bound(rounding + inputs);
  }
}

// A face's side in the filter, as wide as a double so that the fast loop vectorizes.
using FaceSide = std::int64_t;
constexpr FaceSide kEntering = -1, kLeaving = 1, kUndecided = 0, kOutOfRange = 2, kParallel = 3;

// A prototype's planes for the fast bound, one array per component so that the face loop
// vectorizes: n, |n|, d's centre and gamma |centre| + its radius.
struct FaceArrays {
  std::vector<double> nx, ny, nz, ax, ay, az, dc, db;
  bool in_range = true;  // every value within the fast bound's range
  // Upper bounds over the faces on |n_x| + |n_y| + |n_z| and on |d|.
  double n1_max = 0.0, d_max = 0.0;
};

// Appends a face: its exact normal and an interval around its exact d.
void add_face(FaceArrays& a, const double n[3], const Interval& d);
void reserve_faces(FaceArrays& a, std::size_t faces);

// Per face f < n: side[f], and lo[f] <= t <= hi[f] where the side is entering or leaving.
void fast_face_bounds(std::size_t n, const FaceArrays& fa, const BallVector& bo,
                      const BallVector& bv, double* lo, double* hi, FaceSide* side);

// fast_face_bounds()'s outputs for one object's faces: scratch that a ray reuses across objects.
struct FaceBoundsScratch {
  std::vector<FaceSide> side;
  std::vector<double> lo, hi;
  void resize(std::size_t n) {
    side.resize(n);
    lo.resize(n);
    hi.resize(n);
  }
};

// Whether |div_f| > floor for every face f < n, div_f the exact n_f . v for v within bv: the
// per-face bound of fast_face_bounds() on div, taken at its largest over the faces.
bool fast_all_div_above(std::size_t n, const FaceArrays& fa, const BallVector& bv, double floor);

}  // namespace raycross
