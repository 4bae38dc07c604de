#include "reference/exact_filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

namespace raycross {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Bounds on a double, or on the double an exact computation rounds to: correctly rounded
// operations are monotone, so the same operation on the bounds' endpoints bounds its result.
struct Bounds {
  double lo = 0.0, hi = 0.0;
  bool point() const {
    return lo == hi && std::signbit(lo) == std::signbit(hi) && !std::isnan(lo);
  }
  bool finite() const { return std::isfinite(lo) && std::isfinite(hi); }
};

Bounds bounds(const Interval& x) { return {x.lower(), x.upper()}; }

Bounds abs_bounds(const Bounds& b) {
  if (b.lo >= 0.0) return b;
  if (b.hi <= 0.0) return {-b.hi, -b.lo};
  return {0.0, std::max(-b.lo, b.hi)};
}

// An interval holding the exact value, a point when the value is a double.
Interval enclose(const Dy& x) {
  const double r = to_double(x);
  if (std::isfinite(r) && sign(sub(from_double(r), x)) == 0) return Interval(r);
  return Interval(next_down(r), next_up(r));
}

Bounds enclose(const Frac& t) {
  const double r = ratio_to_double(t.num, t.den);
  return {next_down(r), next_up(r)};
}

bool finite(const Interval& x) { return std::isfinite(x.lower()) && std::isfinite(x.upper()); }

enum class FaceKind : std::uint8_t { undecided, entering, leaving, parallel };

// A face in the filter: its kind, bounds on its t (entering or leaving), its exact t when
// computed.
struct FaceBound {
  FaceKind kind;
  Bounds t;
  int exact;  // index into Pair::face_ts, -1 when not computed
};

// t = -dev / div from dev within e_dev and div within e_div of the exact values (exact dev_x,
// div_x): undecided unless |div| > 2 e_div (then the sign is certain and div_x is at least half
// of div). With t_m = -dev / div, |t_x - t_m| <= (e_dev + |t_m| e_div) / (|div| - e_div), and
// t_c = fl(t_m) is within u |t_c| (1 + 2u) + eta of t_m (eta: the subnormal step); the bound
// is computed in doubles, scaled by 1 + 2^-45 for its own roundings, widened by 2^-50 |t_c|
// for the rounding of t_c +- R and by 16 eta. A non-finite t_c or R is left undecided with
// NaN bounds, for the caller to take through Boost.Interval.
inline FaceBound quotient_bounds(double dev, double e_dev, double div, double e_div) {
  const double eta = std::numeric_limits<double>::denorm_min();
  const double a = std::fabs(div);
  const bool decided = a > 2.0 * e_div;
  const double t = -dev / div;
  const double at = std::fabs(t);
  const double r = ((e_dev + at * e_div * (1.0 + 0x1p-50)) / (a - e_div) + at * 0x1p-52) *
                       (1.0 + 0x1p-45) +
                   at * 0x1p-50 + 16.0 * eta;
  const bool finite = std::isfinite(t) && std::isfinite(r);
  const FaceKind kind = !decided    ? FaceKind::undecided
                        : !finite   ? FaceKind::undecided
                        : div < 0.0 ? FaceKind::entering
                                    : FaceKind::leaving;
  const Bounds b = !decided ? Bounds{kInf, kInf} : !finite ? Bounds{kNaN, kNaN}
                                                           : Bounds{t - r, t + r};
  return {kind, b, -1};
}

}  // namespace

struct ExactFilter::RayState {
  const Ray& ray;
  std::optional<std::array<Dy, 6>> exact;  // origin and direction, converted on first use
  std::vector<FaceBound> faces;  // scratch, reused across objects

  explicit RayState(const Ray& r) : ray(r) {}
  const Dy* origin() {
    convert();
    return exact->data();
  }
  const Dy* direction() {
    convert();
    return exact->data() + 3;
  }
  void convert() {
    if (exact) return;
    exact = std::array<Dy, 6>{from_double(ray.origin.x),    from_double(ray.origin.y),
                              from_double(ray.origin.z),    from_double(ray.direction.x),
                              from_double(ray.direction.y), from_double(ray.direction.z)};
  }
};

struct ExactFilter::Pair {
  std::size_t object = 0;
  // The face loop's outcome: has_in, has_out, gin, tie and the parallel faces exact; t_in
  // and t_out hold exact values only when in_exact / out_exact.
  FaceScan scan;
  int gout = -1;
  bool in_exact = false, out_exact = false;
  Bounds t_in{-kInf, -kInf}, t_out{kInf, kInf};
  bool interval = false, ahead = false, cross = false, inside = false;
  Bounds margin;
  std::vector<Frac> face_ts;
  std::optional<ExactFrame> exact_frame;
  // The whole exact result: set by complete(), or at once where the doubles overflow.
  std::optional<PairResult> result;
};

ExactFilter::ExactFilter(const ExactScene& exact) : m_exact(exact) {
  for (const ObjectData& obj : exact.objects) {
    FilterObject f;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) f.d[r][c] = enclose(obj.d[r][c]);
    for (int k = 0; k < 3; ++k) f.p[k] = to_double(obj.p[k]);  // exact: scene doubles
    m_objects.push_back(f);
  }
  for (const std::vector<FaceData>& faces : exact.prototypes) {
    std::vector<FilterFace> out;
    bool ball = true;
    for (const FaceData& face : faces) {
      FilterFace f;
      for (int k = 0; k < 3; ++k) f.n[k] = to_double(face.n[k]);  // exact: scene doubles
      f.d = enclose(face.d);
      const double lo = f.d.lower(), hi = f.d.upper();
      f.d_centre = lo == hi ? lo : lo + (hi - lo) / 2;
      const double r = lo == hi ? 0.0 : next_up(std::max(hi - f.d_centre, f.d_centre - lo));
      f.d_bound = std::fabs(f.d_centre) * kBallGamma + r;
      ball = ball && in_ball_range(f.d_centre) && r <= kBallRangeHi && finite(f.d);
      for (int k = 0; k < 3; ++k) {
        f.an[k] = std::fabs(f.n[k]);
        ball = ball && in_ball_range(f.n[k]);
      }
      out.push_back(f);
    }
    m_prototypes.push_back(std::move(out));
    m_ball_range.push_back(ball);
  }
}

const ExactFrame& ExactFilter::frame(Pair& pair, RayState& ray) const {
  if (!pair.exact_frame)
    pair.exact_frame = exact_frame(m_exact.objects[pair.object], ray.origin(), ray.direction());
  return *pair.exact_frame;
}

Frac ExactFilter::exact_face_t(Pair& pair, RayState& ray, int face) const {
  ++m_exact_faces;
  const ObjectData& obj = m_exact.objects[pair.object];
  return face_t(face_terms(m_exact.prototypes[obj.prototype][static_cast<std::size_t>(face)],
                           frame(pair, ray)));
}

const Frac& ExactFilter::exact_t_in(Pair& pair, RayState& ray) const {
  if (!pair.in_exact) {
    pair.scan.t_in = exact_face_t(pair, ray, pair.scan.gin);
    pair.in_exact = true;
  }
  return pair.scan.t_in;
}

const Frac& ExactFilter::exact_t_out(Pair& pair, RayState& ray) const {
  if (!pair.out_exact) {
    pair.scan.t_out = exact_face_t(pair, ray, pair.gout);
    pair.out_exact = true;
  }
  return pair.scan.t_out;
}

const PairResult& ExactFilter::complete(Pair& pair, RayState& ray) const {
  if (!pair.result) {
    if (pair.scan.has_in) exact_t_in(pair, ray);
    if (pair.scan.has_out) exact_t_out(pair, ray);
    pair.result = finish_crossing(pair.scan);
  }
  return *pair.result;
}

// The face loop on bounds: each face's div sign and t, then the entering face with the
// largest t and the leaving face with the smallest, exact only for faces whose bounds overlap.
void ExactFilter::decide_faces(Pair& pair, RayState& ray) const {
  const FilterObject& fo = m_objects[pair.object];
  const ObjectData& obj = m_exact.objects[pair.object];
  const std::vector<FilterFace>& faces = m_prototypes[obj.prototype];
  const std::vector<FaceData>& exact_faces = m_exact.prototypes[obj.prototype];
  const std::size_t n = faces.size();
  const Ray& r = ray.ray;
  const Interval w[3] = {Interval(r.origin.x) - fo.p[0], Interval(r.origin.y) - fo.p[1],
                         Interval(r.origin.z) - fo.p[2]};
  Interval o[3], v[3];
  for (int k = 0; k < 3; ++k) {
    o[k] = fo.d[k][0] * w[0] + fo.d[k][1] * w[1] + fo.d[k][2] * w[2];
    v[k] = fo.d[k][0] * r.direction.x + fo.d[k][1] * r.direction.y + fo.d[k][2] * r.direction.z;
  }
  FaceScan& s = pair.scan;
  std::vector<FaceBound>& fb = ray.faces;
  fb.resize(n);
  const BallVector bo = ball_vector(o), bv = ball_vector(v);
  if (bo.in_range && bv.in_range && m_ball_range[obj.prototype]) {
    // The fast bounds (filter_interval.h), without branches on the data.
    for (std::size_t f = 0; f < n; ++f) {
      const FilterFace& face = faces[f];
      const double div = face.n[0] * bv.c[0] + face.n[1] * bv.c[1] + face.n[2] * bv.c[2];
      const double e_div =
          safe_bound(face.an[0] * bv.a[0] + face.an[1] * bv.a[1] + face.an[2] * bv.a[2]);
      const double dev =
          face.n[0] * bo.c[0] + face.n[1] * bo.c[1] + face.n[2] * bo.c[2] + face.d_centre;
      const double e_dev = safe_bound(face.an[0] * bo.a[0] + face.an[1] * bo.a[1] +
                                      face.an[2] * bo.a[2] + face.d_bound);
      fb[f] = quotient_bounds(dev, e_dev, div, e_div);
    }
    for (std::size_t f = 0; f < n; ++f) {
      if (fb[f].kind != FaceKind::undecided || fb[f].t.lo == fb[f].t.lo) continue;
      // Decided but beyond the fast t bound's range: Boost.Interval's division.
      const FilterFace& face = faces[f];
      const double dev =
          face.n[0] * bo.c[0] + face.n[1] * bo.c[1] + face.n[2] * bo.c[2] + face.d_centre;
      const double e_dev = safe_bound(face.an[0] * bo.a[0] + face.an[1] * bo.a[1] +
                                      face.an[2] * bo.a[2] + face.d_bound);
      const double div = face.n[0] * bv.c[0] + face.n[1] * bv.c[1] + face.n[2] * bv.c[2];
      const double e_div =
          safe_bound(face.an[0] * bv.a[0] + face.an[1] * bv.a[1] + face.an[2] * bv.a[2]);
      const Interval dev_i(next_down(dev - e_dev), next_up(dev + e_dev));
      const Interval div_i(next_down(div - e_div), next_up(div + e_div));
      fb[f] = {div > 0.0 ? FaceKind::leaving : FaceKind::entering, bounds(-dev_i / div_i), -1};
    }
  } else {
    for (std::size_t f = 0; f < n; ++f) {
      const FilterFace& face = faces[f];
      const Interval dev = face.n[0] * o[0] + face.n[1] * o[1] + face.n[2] * o[2] + face.d;
      const Interval div = face.n[0] * v[0] + face.n[1] * v[1] + face.n[2] * v[2];
      if (!finite(dev) || !finite(div)) {  // beyond the doubles: the whole object exactly
        ++m_fallbacks;
        m_exact_faces += n;
        pair.scan = scan_faces(exact_faces, frame(pair, ray));
        pair.in_exact = pair.out_exact = true;
        pair.result = finish_crossing(pair.scan);
        return;
      }
      if (div.lower() > 0.0) {
        fb[f] = {FaceKind::leaving, bounds(-dev / div), -1};
      } else if (div.upper() < 0.0) {
        fb[f] = {FaceKind::entering, bounds(-dev / div), -1};
      } else {
        fb[f] = {FaceKind::undecided, {kNaN, kNaN}, -1};
      }
    }
  }
  // Faces whose div sign is undecided, exactly.
  for (std::size_t f = 0; f < n; ++f) {
    if (fb[f].kind != FaceKind::undecided) continue;
    ++m_fallbacks;
    ++m_exact_faces;
    const ExactFrame& fr = frame(pair, ray);
    const FaceTerms terms = face_terms(exact_faces[f], fr);
    if (sign(terms.div) == 0) {
      fb[f].kind = FaceKind::parallel;
      const double g = parallel_margin(exact_faces[f], fr, terms.dev);
      if (sign(terms.dev) > 0) {
        s.rejected = true;
        s.parallel_fail = std::max(s.parallel_fail, g);
      } else {
        s.parallel_ok = std::min(s.parallel_ok, g);
      }
      continue;
    }
    pair.face_ts.push_back(face_t(terms));
    fb[f] = {sign(terms.div) < 0 ? FaceKind::entering : FaceKind::leaving,
             enclose(pair.face_ts.back()), static_cast<int>(pair.face_ts.size()) - 1};
  }
  // The largest entering t is among the faces whose upper bound reaches the largest lower
  // bound, and so is any face that ties with it; likewise the smallest leaving t.
  double in_lo = -kInf, out_hi = kInf;
  for (std::size_t f = 0; f < n; ++f) {
    in_lo = std::max(in_lo, fb[f].kind == FaceKind::entering ? fb[f].t.lo : -kInf);
    out_hi = std::min(out_hi, fb[f].kind == FaceKind::leaving ? fb[f].t.hi : kInf);
    s.has_in = s.has_in || fb[f].kind == FaceKind::entering;
    s.has_out = s.has_out || fb[f].kind == FaceKind::leaving;
  }
  std::size_t in_candidates = 0, out_candidates = 0;
  for (std::size_t f = 0; f < n; ++f) {
    if (fb[f].kind == FaceKind::entering && fb[f].t.hi >= in_lo) {
      ++in_candidates;
      s.gin = static_cast<int>(f);
    } else if (fb[f].kind == FaceKind::leaving && fb[f].t.lo <= out_hi) {
      ++out_candidates;
      pair.gout = static_cast<int>(f);
    }
  }
  auto exact_t = [&](std::size_t f) {
    return fb[f].exact >= 0 ? pair.face_ts[static_cast<std::size_t>(fb[f].exact)]
                            : exact_face_t(pair, ray, static_cast<int>(f));
  };
  if (in_candidates == 1) {
    const FaceBound& b = fb[static_cast<std::size_t>(s.gin)];
    pair.t_in = b.t;
    if (b.exact >= 0) s.t_in = pair.face_ts[static_cast<std::size_t>(b.exact)];
    pair.in_exact = b.exact >= 0;
  } else if (in_candidates > 1) {
    ++m_fallbacks;
    bool first = true;
    for (std::size_t f = 0; f < n; ++f) {
      if (fb[f].kind != FaceKind::entering || fb[f].t.hi < in_lo) continue;
      Frac t = exact_t(f);
      const int c = first ? 1 : compare(t, s.t_in);
      first = false;
      if (c > 0) {  // as scan_faces: the first face in order keeps a tie
        s.t_in = std::move(t);
        s.gin = static_cast<int>(f);
        s.tie = false;
      } else if (c == 0) {
        s.tie = true;
      }
    }
    pair.in_exact = true;
    pair.t_in = enclose(s.t_in);
  }
  if (out_candidates == 1) {
    const FaceBound& b = fb[static_cast<std::size_t>(pair.gout)];
    pair.t_out = b.t;
    if (b.exact >= 0) s.t_out = pair.face_ts[static_cast<std::size_t>(b.exact)];
    pair.out_exact = b.exact >= 0;
  } else if (out_candidates > 1) {
    ++m_fallbacks;
    bool first = true;
    for (std::size_t f = 0; f < n; ++f) {
      if (fb[f].kind != FaceKind::leaving || fb[f].t.lo > out_hi) continue;
      Frac t = exact_t(f);
      if (first || compare(t, s.t_out) < 0) {
        s.t_out = std::move(t);
        pair.gout = static_cast<int>(f);
      }
      first = false;
    }
    pair.out_exact = true;
    pair.t_out = enclose(s.t_out);
  }
}

// Bounds on the margin finish_crossing() computes, from the bounds on t_in and t_out.
void ExactFilter::decide_margin(Pair& pair) const {
  const FaceScan& s = pair.scan;
  Bounds scale{1.0, 1.0};
  for (const Bounds* t : {s.has_in ? &pair.t_in : nullptr, s.has_out ? &pair.t_out : nullptr}) {
    if (t == nullptr) continue;
    const Bounds a = abs_bounds(*t);
    scale = {std::max(scale.lo, a.lo), std::max(scale.hi, a.hi)};
  }
  Bounds g_interval{kInf, kInf}, g_origin{kInf, kInf};
  if (s.has_in && s.has_out) {
    const Bounds gap = abs_bounds(
        {next_down(pair.t_out.lo - pair.t_in.hi), next_up(pair.t_out.hi - pair.t_in.lo)});
    g_interval = {gap.lo / scale.hi, gap.hi / scale.lo};
  }
  if (s.has_in) {
    const Bounds a = abs_bounds(pair.t_in);
    g_origin = {a.lo / scale.hi, a.hi / scale.lo};
  }
  if (pair.cross) {
    pair.margin = {std::min({g_interval.lo, g_origin.lo, s.parallel_ok}),
                   std::min({g_interval.hi, g_origin.hi, s.parallel_ok})};
  } else {
    const double f = s.rejected ? s.parallel_fail : 0.0;
    Bounds failing{f, f};
    if (!pair.interval)
      failing = {std::max(failing.lo, g_interval.lo), std::max(failing.hi, g_interval.hi)};
    if (!pair.ahead)
      failing = {std::max(failing.lo, g_origin.lo), std::max(failing.hi, g_origin.hi)};
    pair.margin = failing;
  }
}

ExactFilter::Pair ExactFilter::decide(std::size_t object, RayState& ray) const {
  ++m_pairs;
  Pair pair;
  pair.object = object;
  decide_faces(pair, ray);
  FaceScan& s = pair.scan;
  if (!pair.result && ((s.has_in && !pair.t_in.finite()) || (s.has_out && !pair.t_out.finite())))
    complete(pair, ray);  // a t beyond the doubles: the margin may be NaN, so no bounds
  if (pair.result) {
    const ExactCrossing& r = pair.result->r;
    pair.cross = r.cross;
    pair.inside = r.inside;
    pair.margin = {r.margin, r.margin};
    if (r.cross) pair.t_in = enclose(pair.result->t_in);
    return pair;
  }
  // t_in < t_out
  if (!s.has_in || !s.has_out || pair.t_in.hi < pair.t_out.lo) {
    pair.interval = true;
  } else if (pair.t_in.lo > pair.t_out.hi) {
    pair.interval = false;
  } else {
    ++m_fallbacks;
    pair.interval = compare(exact_t_in(pair, ray), exact_t_out(pair, ray)) < 0;
  }
  // t_in >= 0
  if (!s.has_in || pair.t_in.hi < 0.0) {
    pair.ahead = false;
  } else if (pair.t_in.lo >= 0.0) {
    pair.ahead = true;
  } else {
    ++m_fallbacks;
    pair.ahead = sign(exact_t_in(pair, ray).num) >= 0;
  }
  pair.cross = !s.rejected && pair.interval && pair.ahead;
  if (!pair.cross && !s.rejected && pair.interval && !pair.ahead) {
    // t_out > 0
    if (!s.has_out || pair.t_out.lo > 0.0) {
      pair.inside = true;
    } else if (pair.t_out.hi <= 0.0) {
      pair.inside = false;
    } else {
      ++m_fallbacks;
      pair.inside = sign(exact_t_out(pair, ray).num) > 0;
    }
  }
  decide_margin(pair);
  return pair;
}

ExactCrossing ExactFilter::object(std::size_t object, const Ray& ray) const {
  RayState state(ray);
  Pair pair = decide(object, state);
  return complete(pair, state).r;
}

ExactNearestHit ExactFilter::trace(const Ray& ray) const {
  RayState state(ray);
  std::vector<Pair> pairs;
  pairs.reserve(m_objects.size());
  ExactNearestHit best;
  for (std::size_t i = 0; i < m_objects.size(); ++i) {
    pairs.push_back(decide(i, state));
    best.hits += pairs.back().cross ? 1 : 0;
    best.inside += pairs.back().inside ? 1 : 0;
  }
  // The nearest object: among the crossed objects whose lower bound on t_in reaches the
  // smallest upper bound; objects come in index order, strict < keeps the lowest on a tie.
  double t_hi = kInf;
  for (const Pair& p : pairs)
    if (p.cross) t_hi = std::min(t_hi, p.t_in.hi);
  std::vector<Pair*> candidates;
  for (Pair& p : pairs)
    if (p.cross && p.t_in.lo <= t_hi) candidates.push_back(&p);
  Pair* winner = candidates.empty() ? nullptr : candidates.front();
  if (candidates.size() > 1) {
    ++m_fallbacks;
    for (std::size_t k = 1; k < candidates.size(); ++k) {
      const int c = compare(exact_t_in(*candidates[k], state), exact_t_in(*winner, state));
      if (c < 0) {
        winner = candidates[k];
        best.object_tie = false;
      } else if (c == 0) {
        best.object_tie = true;
      }
    }
  }
  if (winner != nullptr) {
    best.hit = true;
    best.object = static_cast<std::int64_t>(winner->object);
    best.face = winner->scan.gin;
    best.entry_tie = winner->scan.tie;
    if (winner->result) {
      best.t = winner->result->r.t0;
      best.t_lo = winner->result->r.t0_lo;
    } else {
      const Frac& t = exact_t_in(*winner, state);
      best.t = ratio_to_double(t.num, t.den);
      best.t_lo = exact_t0_lo(t, best.t);
    }
  }
  // The margin: the largest over the crossed objects of a hit ray, the smallest over all of a
  // missed one. Only objects whose bounds can hold the extreme need their exact margin; NaN
  // margins (possible only where a t overflows) never win a std::max or std::min that starts
  // from a number, so they are left out.
  const bool hit = best.hit;
  auto member = [&](const Pair& p) { return (!hit || p.cross) && !std::isnan(p.margin.lo); };
  double reach = hit ? 0.0 : kInf;
  for (const Pair& p : pairs)
    if (member(p)) reach = hit ? std::max(reach, p.margin.lo) : std::min(reach, p.margin.hi);
  double margin = hit ? 0.0 : kInf;
  for (Pair& p : pairs) {
    if (!member(p) || (hit ? p.margin.hi < reach : p.margin.lo > reach)) continue;
    const double m = p.margin.point() ? p.margin.lo : complete(p, state).r.margin;
    margin = hit ? std::max(margin, m) : std::min(margin, m);
  }
  best.margin = margin;
  return best;
}

ExactReference::FilterCounts ExactFilter::counts() const {
  return {m_pairs.load(), m_fallbacks.load(), m_exact_faces.load()};
}

}  // namespace raycross
