#include "reference/bounding_faces.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace raycross {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// For each of kBoundingDirections directions spread over the sphere (a Fibonacci lattice), the
// face whose normal is nearest it, the first on a tie. Any choice is sound; this one encloses
// the prototype about as tightly as 24 planes can, at a fraction of a large prototype's faces (a
// small one's are all of them, and testing them there still costs less than deciding the pair).
constexpr std::size_t kBoundingDirections = 24;

}  // namespace

std::vector<std::size_t> bounding_faces(const std::vector<std::array<double, 3>>& normals) {
  std::vector<std::array<double, 3>> unit(normals.size());
  for (std::size_t f = 0; f < normals.size(); ++f) {
    const double* const n = normals[f].data();
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    unit[f] = {n[0] / len, n[1] / len, n[2] / len};  // NaN for a zero normal: never chosen
  }
  std::vector<std::size_t> chosen;
  for (std::size_t k = 0; k < kBoundingDirections; ++k) {
    const double z = 1.0 - (2.0 * static_cast<double>(k) + 1.0) / kBoundingDirections;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = 2.399963229728653 * static_cast<double>(k);  // the golden angle
    const double dir[3] = {r * std::cos(phi), r * std::sin(phi), z};
    double best = -kInf;
    std::size_t best_face = 0;
    for (std::size_t f = 0; f < normals.size(); ++f) {
      const double c = unit[f][0] * dir[0] + unit[f][1] * dir[1] + unit[f][2] * dir[2];
      if (c > best) {
        best = c;
        best_face = f;
      }
    }
    if (best > -kInf) chosen.push_back(best_face);
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

// A lower bound on the margin finish_crossing() gives an object with t_in >= a > b >= t_out,
// both t's below 2^1000 in magnitude (so that every value it rounds is finite): the margin is
// at least g = |t_out - t_in| / max(|t_in|, |t_out|, 1) as rounded there. Exactly, g(t_in,
// t_out) >= min(g(a, b), 1). Where g(t_in, t_out) < 1, either its scale is 1 (then t_in, t_out
// and so a and b lie in [-1, 1], and g is the gap, at least a - b = g(a, b)), or it is t_in > 1
// with t_out > 0 (g = 1 - t_out / t_in >= 1 - b / max(a, 1) >= g(a, b)), or -t_out > 1 with
// t_in < 0 (the mirror image). The roundings (of t_in, t_out, the gap, the quotient) lose less
// than a factor 1 - 2^-50 while the quotient is above 2^-1000.
double gap_margin_lo(double a, double b) {
  const double g = next_down(next_down(a - b) / std::max({std::fabs(a), std::fabs(b), 1.0}));
  const double m = std::min(g, 1.0);
  return m < 0x1p-1000 ? 0.0 : next_down(m * (1.0 - 0x1p-48));
}

bool bounding_faces_reject(const FaceArrays& bounding, const BallVector& o, const BallVector& v,
                           FaceBoundsScratch& scratch, double& margin_lo) {
  const std::size_t n = bounding.nx.size();
  if (n == 0 || !bounding.in_range || !o.in_range || !v.in_range) return false;
  scratch.resize(n);
  const FaceSide* const side = scratch.side.data();
  const double* const lo = scratch.lo.data();
  const double* const hi = scratch.hi.data();
  fast_face_bounds(n, bounding, o, v, scratch.lo.data(), scratch.hi.data(), scratch.side.data());
  double in_lo = -kInf, out_hi = kInf;
  for (std::size_t f = 0; f < n; ++f) {
    if (side[f] == kEntering) in_lo = std::max(in_lo, lo[f]);
    if (side[f] == kLeaving) out_hi = std::min(out_hi, hi[f]);
  }
  if (in_lo > out_hi) {
    margin_lo = gap_margin_lo(in_lo, out_hi);
    return true;
  }
  margin_lo = 0.0;
  return out_hi < 0.0;
}

bool every_t_below_2_1000(const FaceArrays& faces, const BallVector& v, double o_max) {
  if (!faces.in_range || !v.in_range) return false;
  const double dev_max = next_up(next_up(faces.n1_max * o_max) + faces.d_max);
  if (!std::isfinite(dev_max)) return false;
  return fast_all_div_above(faces.nx.size(), faces, v, next_up(std::ldexp(dev_max, -1000)));
}

}  // namespace raycross
