#include "reference/filter_faces.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace raycross {

void reserve_faces(FaceArrays& a, std::size_t faces) {
  for (std::vector<double>* v : {&a.nx, &a.ny, &a.nz, &a.ax, &a.ay, &a.az, &a.dc, &a.db})
    v->reserve(faces);
}

void add_face(FaceArrays& a, const double n[3], const Interval& d) {
  const double lo = d.lower(), hi = d.upper();
  double c, r;
  midpoint_radius(d, c, r);
  a.in_range = a.in_range && in_ball_range(c) && r <= kBallRangeHi && std::isfinite(lo) &&
               std::isfinite(hi) && in_ball_range(n[0]) && in_ball_range(n[1]) &&
               in_ball_range(n[2]);
  a.nx.push_back(n[0]);
  a.ny.push_back(n[1]);
  a.nz.push_back(n[2]);
  a.ax.push_back(std::fabs(n[0]));
  a.ay.push_back(std::fabs(n[1]));
  a.az.push_back(std::fabs(n[2]));
  a.dc.push_back(c);
  a.db.push_back(std::fabs(c) * kBallGamma + r);
  a.n1_max =
      std::max(a.n1_max, next_up(next_up(std::fabs(n[0]) + std::fabs(n[1])) + std::fabs(n[2])));
  a.d_max = std::max(a.d_max, next_up(std::fabs(c) + r));
}

// Per face of a prototype, from the ray in the object's coordinates: each face's side and
// bounds on its t, in a loop of its own (and so vectorized). t = -dev / div from dev within
// e_dev and div within e_div of the exact dev_x and div_x: decided when |div| > 2 e_div (the
// sign is then certain and |div_x| > |div| / 2). With t_m = -dev / div, |t_x - t_m| <= (e_dev +
// |t_m| e_div) / (|div| - e_div), and t_c = fl(t_m) is within u |t_c| (1 + 2u) + eta of t_m (eta
// the subnormal step); the bound r is computed in doubles, scaled by 1 + 2^-45 for its own
// roundings, widened by 2^-50 |t_c| for the rounding of t_c -+ r and by 16 eta. A t_c or r
// beyond the doubles is kOutOfRange, for the caller to take through Boost.Interval. Compiled also
// for wider vectors, the processor's best chosen at load time: the same IEEE operations whatever
// the width (no FMA: the build has -ffp-contract=off), so the same bounds.
__attribute__((target_clones("avx512f", "avx2", "default"))) void fast_face_bounds(
    std::size_t n, const FaceArrays& fa, const BallVector& bo, const BallVector& bv,
    double* __restrict lo_out, double* __restrict hi_out, FaceSide* __restrict side_out) {
  const double eta = std::numeric_limits<double>::denorm_min();
  const double max = std::numeric_limits<double>::max();
  // Locals and restrict pointers: nothing the loop writes can alias what it reads.
  const double oc0 = bo.c[0], oc1 = bo.c[1], oc2 = bo.c[2], oa0 = bo.a[0], oa1 = bo.a[1],
               oa2 = bo.a[2], vc0 = bv.c[0], vc1 = bv.c[1], vc2 = bv.c[2], va0 = bv.a[0],
               va1 = bv.a[1], va2 = bv.a[2];
  const double* __restrict nx = fa.nx.data();
  const double* __restrict ny = fa.ny.data();
  const double* __restrict nz = fa.nz.data();
  const double* __restrict ax = fa.ax.data();
  const double* __restrict ay = fa.ay.data();
  const double* __restrict az = fa.az.data();
  const double* __restrict dc = fa.dc.data();
  const double* __restrict db = fa.db.data();
  for (std::size_t f = 0; f < n; ++f) {
    const double div = nx[f] * vc0 + ny[f] * vc1 + nz[f] * vc2;
    const double e_div = safe_bound(ax[f] * va0 + ay[f] * va1 + az[f] * va2);
    const double dev = nx[f] * oc0 + ny[f] * oc1 + nz[f] * oc2 + dc[f];
    const double e_dev = safe_bound(ax[f] * oa0 + ay[f] * oa1 + az[f] * oa2 + db[f]);
    const double a = std::fabs(div);
    const double t = -dev / div;
    const double at = std::fabs(t);
    const double r =
        ((e_dev + at * e_div * (1.0 + 0x1p-50)) / (a - e_div) + at * 0x1p-52) * (1.0 + 0x1p-45) +
        at * 0x1p-50 + 16.0 * eta;
    // No && or nested choices: the loop stays free of branches.
    const bool decided = a > 2.0 * e_div;
    const bool finite = (at <= max) & (r <= max);  // false for NaN
    const FaceSide s = div < 0.0 ? kEntering : kLeaving;
    const FaceSide known = finite ? s : kOutOfRange;
    lo_out[f] = t - r;
    hi_out[f] = t + r;
    side_out[f] = decided ? known : kUndecided;
  }
}

// div as fast_face_bounds() has it, within e_div = safe_bound(|n| . bv.a) <= e of the exact
// value, e = safe_bound(n1_max max_k bv.a_k) (safe_bound is monotone): |div| > floor + e then
// proves |div_x| > floor, and a rounded sum or product exceeds a double only if the exact one
// does (rounding is monotone). A flag, not a running minimum: a minimum of doubles vectorizes
// only where NaN and -0 may be ignored.
__attribute__((target_clones("avx512f", "avx2", "default"))) bool fast_all_div_above(
    std::size_t n, const FaceArrays& fa, const BallVector& bv, double floor) {
  const double e = safe_bound(next_up(fa.n1_max * std::max({bv.a[0], bv.a[1], bv.a[2]})));
  const double above = next_up(floor + e);
  const double vc0 = bv.c[0], vc1 = bv.c[1], vc2 = bv.c[2];
  const double* __restrict nx = fa.nx.data();
  const double* __restrict ny = fa.ny.data();
  const double* __restrict nz = fa.nz.data();
  std::int64_t below = 0;
  for (std::size_t f = 0; f < n; ++f) {
    const double div = nx[f] * vc0 + ny[f] * vc1 + nz[f] * vc2;
    below |= !(std::fabs(div) > above);  // NaN counts as below
  }
  return below == 0;
}

}  // namespace raycross
