#include "reference/exact_filter.h"

#include "reference/bounding_faces.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

namespace raycross {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Bounds on a double, or on the double an exact computation rounds to: correctly rounded
// operations are monotone, so the same operation on the bounds' endpoints bounds its result.
struct Bounds {
  double lo = 0.0, hi = 0.0;
  bool point() const { return lo == hi && std::signbit(lo) == std::signbit(hi) && !std::isnan(lo); }
  bool finite() const { return std::isfinite(lo) && std::isfinite(hi); }
};

Bounds abs_bounds(const Bounds& b) {
  if (b.lo >= 0.0) return b;
  if (b.hi <= 0.0) return {-b.hi, -b.lo};
  return {0.0, std::max(-b.lo, b.hi)};
}

// An interval holding the exact value, a point when the value is a double.
Interval enclose(const Dy& x) {
  bool exact = false;
  const double r = to_double(x, &exact);
  if (exact) return Interval(r);
  return Interval(next_down(r), next_up(r));
}

Bounds enclose(const Frac& t) {
  const double r = ratio_to_double(t.num, t.den);
  return {next_down(r), next_up(r)};
}

bool finite(const Interval& x) { return std::isfinite(x.lower()) && std::isfinite(x.upper()); }

}  // namespace

struct ExactFilter::RayState {
  const Ray& ray;
  std::optional<std::array<Dy, 6>> exact;  // origin and direction, converted on first use
  // Per face of the current object (scratch, reused across objects): its side, bounds on
  // its t when entering or leaving, the index of its exact t in Pair::face_ts or -1.
  FaceBoundsScratch scratch;
  std::vector<int> exact_t;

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

// The ray in the object's coordinates, o and v, as ball vectors, and an upper bound on |o|'s
// largest component.
struct ExactFilter::FrameBounds {
  BallVector bo, bv;
  double o_max = 0.0;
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

FilterPrototype filter_prototype(const std::vector<FaceData>& faces) {
  FilterPrototype p;
  p.faces.reserve(faces.size());
  reserve_faces(p.arrays, faces.size());
  for (const FaceData& face : faces) {
    FilterFace f;
    for (int k = 0; k < 3; ++k) f.n[k] = to_double(face.n[k]);  // exact: scene doubles
    f.d = enclose(face.d);
    add_face(p.arrays, f.n, f.d);
    p.faces.push_back(f);
  }
  std::vector<std::array<double, 3>> normals;
  normals.reserve(p.faces.size());
  for (const FilterFace& f : p.faces) normals.push_back({f.n[0], f.n[1], f.n[2]});
  for (std::size_t f : bounding_faces(normals)) add_face(p.bounding, p.faces[f].n, p.faces[f].d);
  return p;
}

ExactFilter::ExactFilter(const std::vector<ObjectData>& objects, const ExactPrototypes& prototypes)
    : m_exact_objects(objects), m_prototypes(prototypes) {
  m_objects.reserve(objects.size());
  for (const ObjectData& obj : objects) {
    FilterObject f;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        f.d[r][c] = enclose(obj.d[r][c]);
        midpoint_radius(f.d[r][c], f.ball.m[r][c], f.ball.r[r][c]);
      }
    for (int k = 0; k < 3; ++k) f.p[k] = to_double(obj.p[k]);  // exact: scene doubles
    m_objects.push_back(f);
  }
}

// In plain doubles with a bound on the error (ball_product): the intervals' outward rounding
// after every operation costs several times more, and the pairs that the bounding faces settle
// need nothing else.
ExactFilter::FrameBounds ExactFilter::frame_bounds(std::size_t object, const Ray& r) const {
  const FilterObject& fo = m_objects[object];
  // origin - p, rounded: within half an ulp, exact where the difference is subnormal.
  const double w[3] = {r.origin.x - fo.p[0], r.origin.y - fo.p[1], r.origin.z - fo.p[2]};
  const double w_r[3] = {std::fabs(w[0]) * 0x1p-52, std::fabs(w[1]) * 0x1p-52,
                         std::fabs(w[2]) * 0x1p-52};
  const double dir[3] = {r.direction.x, r.direction.y, r.direction.z};
  const double exact[3] = {0.0, 0.0, 0.0};
  double o[3], o_r[3], v[3], v_r[3];
  ball_product(fo.ball, w, w_r, o, o_r);
  ball_product(fo.ball, dir, exact, v, v_r);
  FrameBounds b;
  b.bo = ball_vector(o, o_r);
  b.bv = ball_vector(v, v_r);
  for (int k = 0; k < 3; ++k) b.o_max = std::max(b.o_max, next_up(std::fabs(o[k]) + o_r[k]));
  if (!b.bo.in_range) b.o_max = kInf;
  return b;
}

// Intervals for the faces that the fast bounds cannot take (values beyond their range).
void ExactFilter::frame_intervals(std::size_t object, const Ray& r, Interval o[3],
                                  Interval v[3]) const {
  const FilterObject& fo = m_objects[object];
  const Interval w[3] = {Interval(r.origin.x) - fo.p[0], Interval(r.origin.y) - fo.p[1],
                         Interval(r.origin.z) - fo.p[2]};
  for (int k = 0; k < 3; ++k) {
    o[k] = fo.d[k][0] * w[0] + fo.d[k][1] * w[1] + fo.d[k][2] * w[2];
    v[k] = fo.d[k][0] * r.direction.x + fo.d[k][1] * r.direction.y + fo.d[k][2] * r.direction.z;
  }
}

// bounding_faces.h, on the object's prototype.
bool ExactFilter::rejects(std::size_t object, const FrameBounds& b, RayState& ray,
                          double& margin_lo) const {
  return bounding_faces_reject(m_prototypes.filter[m_exact_objects[object].prototype].bounding,
                               b.bo, b.bv, ray.scratch, margin_lo);
}

bool ExactFilter::t_bounded(std::size_t object, const FrameBounds& b) const {
  return every_t_below_2_1000(m_prototypes.filter[m_exact_objects[object].prototype].arrays, b.bv,
                              b.o_max);
}

const ExactFrame& ExactFilter::frame(Pair& pair, RayState& ray) const {
  if (!pair.exact_frame)
    pair.exact_frame = exact_frame(m_exact_objects[pair.object], ray.origin(), ray.direction());
  return *pair.exact_frame;
}

Frac ExactFilter::exact_face_t(Pair& pair, RayState& ray, int face) const {
  ++m_exact_faces;
  const ObjectData& obj = m_exact_objects[pair.object];
  return face_t(face_terms(m_prototypes.exact[obj.prototype][static_cast<std::size_t>(face)],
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
void ExactFilter::decide_faces(Pair& pair, const FrameBounds& b, RayState& ray) const {
  const ObjectData& obj = m_exact_objects[pair.object];
  const FilterPrototype& proto = m_prototypes.filter[obj.prototype];
  const std::vector<FilterFace>& faces = proto.faces;
  const std::vector<FaceData>& exact_faces = m_prototypes.exact[obj.prototype];
  const std::size_t n = faces.size();
  FaceScan& s = pair.scan;
  ray.scratch.resize(n);
  ray.exact_t.assign(n, -1);
  FaceSide* const side = ray.scratch.side.data();
  double* const lo = ray.scratch.lo.data();
  double* const hi = ray.scratch.hi.data();
  const BallVector &bo = b.bo, &bv = b.bv;
  const FaceArrays& fa = proto.arrays;
  const bool fast = bo.in_range && bv.in_range && fa.in_range;
  if (fast) {
    fast_face_bounds(n, fa, bo, bv, lo, hi, side);
  } else {
    Interval o[3], v[3];
    frame_intervals(pair.object, ray.ray, o, v);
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
      side[f] = div.lower() > 0.0 ? kLeaving : div.upper() < 0.0 ? kEntering : kUndecided;
      if (side[f] == kUndecided) continue;
      const Interval t = -dev / div;
      lo[f] = t.lower();
      hi[f] = t.upper();
    }
  }
  // A face the bounds left open: through Boost.Interval when only the fast t bound's range
  // was exceeded, exactly when the sign of div is undecided.
  auto settle = [&](std::size_t f) {
    if (side[f] == kOutOfRange) {
      const double div = fa.nx[f] * bv.c[0] + fa.ny[f] * bv.c[1] + fa.nz[f] * bv.c[2];
      const double e_div = safe_bound(fa.ax[f] * bv.a[0] + fa.ay[f] * bv.a[1] + fa.az[f] * bv.a[2]);
      const double dev = fa.nx[f] * bo.c[0] + fa.ny[f] * bo.c[1] + fa.nz[f] * bo.c[2] + fa.dc[f];
      const double e_dev =
          safe_bound(fa.ax[f] * bo.a[0] + fa.ay[f] * bo.a[1] + fa.az[f] * bo.a[2] + fa.db[f]);
      const Interval t = -Interval(next_down(dev - e_dev), next_up(dev + e_dev)) /
                         Interval(next_down(div - e_div), next_up(div + e_div));
      side[f] = div > 0.0 ? kLeaving : kEntering;
      lo[f] = t.lower();
      hi[f] = t.upper();
      return;
    }
    ++m_fallbacks;
    ++m_exact_faces;
    const ExactFrame& fr = frame(pair, ray);
    const FaceTerms terms = face_terms(exact_faces[f], fr);
    if (sign(terms.div) == 0) {
      side[f] = kParallel;
      const double g = parallel_margin(exact_faces[f], fr, terms.dev);
      if (sign(terms.dev) > 0) {
        s.rejected = true;
        s.parallel_fail = std::max(s.parallel_fail, g);
      } else {
        s.parallel_ok = std::min(s.parallel_ok, g);
      }
      return;
    }
    pair.face_ts.push_back(face_t(terms));
    const Bounds b = enclose(pair.face_ts.back());
    side[f] = sign(terms.div) < 0 ? kEntering : kLeaving;
    lo[f] = b.lo;
    hi[f] = b.hi;
    ray.exact_t[f] = static_cast<int>(pair.face_ts.size()) - 1;
  };
  // The largest entering t is among the faces whose upper bound reaches the largest lower
  // bound, and so is any face that ties with it; likewise the smallest leaving t. Two
  // accumulators each, so that the running maxima do not wait on each other.
  double in_lo[2] = {-kInf, -kInf}, out_hi[2] = {kInf, kInf};
  std::size_t ins = 0, outs = 0;
  for (std::size_t f = 0; f < n; ++f) {
    if (side[f] != kEntering && side[f] != kLeaving) {
      settle(f);
      if (side[f] == kParallel) continue;
    }
    const bool entering = side[f] == kEntering;
    in_lo[f & 1] = std::max(in_lo[f & 1], entering ? lo[f] : -kInf);
    out_hi[f & 1] = std::min(out_hi[f & 1], entering ? kInf : hi[f]);
    ins += entering ? 1 : 0;
    outs += entering ? 0 : 1;
  }
  s.has_in = ins > 0;
  s.has_out = outs > 0;
  const double in_max_lo = std::max(in_lo[0], in_lo[1]);
  const double out_min_hi = std::min(out_hi[0], out_hi[1]);
  std::size_t in_candidates = 0, out_candidates = 0;
  for (std::size_t f = 0; f < n; ++f) {
    if (side[f] == kEntering && hi[f] >= in_max_lo) {
      ++in_candidates;
      s.gin = static_cast<int>(f);
    } else if (side[f] == kLeaving && lo[f] <= out_min_hi) {
      ++out_candidates;
      pair.gout = static_cast<int>(f);
    }
  }
  auto exact_t = [&](std::size_t f) {
    return ray.exact_t[f] >= 0 ? pair.face_ts[static_cast<std::size_t>(ray.exact_t[f])]
                               : exact_face_t(pair, ray, static_cast<int>(f));
  };
  if (in_candidates == 1) {
    const std::size_t f = static_cast<std::size_t>(s.gin);
    pair.t_in = {lo[f], hi[f]};
    if (ray.exact_t[f] >= 0) s.t_in = pair.face_ts[static_cast<std::size_t>(ray.exact_t[f])];
    pair.in_exact = ray.exact_t[f] >= 0;
  } else if (in_candidates > 1) {
    ++m_fallbacks;
    bool first = true;
    for (std::size_t f = 0; f < n; ++f) {
      if (side[f] != kEntering || hi[f] < in_max_lo) continue;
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
    const std::size_t f = static_cast<std::size_t>(pair.gout);
    pair.t_out = {lo[f], hi[f]};
    if (ray.exact_t[f] >= 0) s.t_out = pair.face_ts[static_cast<std::size_t>(ray.exact_t[f])];
    pair.out_exact = ray.exact_t[f] >= 0;
  } else if (out_candidates > 1) {
    ++m_fallbacks;
    bool first = true;
    for (std::size_t f = 0; f < n; ++f) {
      if (side[f] != kLeaving || lo[f] > out_min_hi) continue;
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

ExactFilter::Pair ExactFilter::decide(std::size_t object, const FrameBounds& b,
                                      RayState& ray) const {
  Pair pair;
  pair.object = object;
  decide_faces(pair, b, ray);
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
  ++m_pairs;
  Pair pair = decide(object, frame_bounds(object, ray), state);
  return complete(pair, state).r;
}

ExactNearestHit ExactFilter::trace(const Ray& ray) const {
  RayState state(ray);
  std::vector<Pair> pairs;
  pairs.reserve(m_objects.size());
  std::vector<Rejected> rejected;
  std::vector<FrameBounds> bounds;
  bounds.reserve(m_objects.size());
  ExactNearestHit best;
  auto add = [&](std::size_t object) {
    pairs.push_back(decide(object, bounds[object], state));
    best.hits += pairs.back().cross ? 1 : 0;
    best.inside += pairs.back().inside ? 1 : 0;
  };
  m_pairs += m_objects.size();
  for (std::size_t i = 0; i < m_objects.size(); ++i) {
    bounds.push_back(frame_bounds(i, ray));
    double margin_lo = 0.0;
    if (rejects(i, bounds[i], state, margin_lo))
      rejected.push_back({i, margin_lo});
    else
      add(i);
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
  // A rejected object is not crossed, so only a missed ray's margin can be its own: it needs
  // the object's bounds where its lower bound does not clear every other object's upper bound,
  // or where it holds no bound (a t may overflow). Those whose bound does not clear the others'
  // go first, in order of their bounds, so that the smallest upper bound falls early; it only
  // falls, so an object it clears stays cleared.
  if (!hit && !rejected.empty()) {
    double upper = kInf;
    for (const Pair& p : pairs)
      if (member(p)) upper = std::min(upper, p.margin.hi);
    const auto cleared = std::partition(rejected.begin(), rejected.end(),
                                        [&](const Rejected& r) { return !(r.margin_lo > upper); });
    std::sort(rejected.begin(), cleared, [](const Rejected& a, const Rejected& b) {
      return a.margin_lo < b.margin_lo || (a.margin_lo == b.margin_lo && a.object < b.object);
    });
    std::size_t decided = 0;
    for (const Rejected& r : rejected) {
      if (r.margin_lo > upper && t_bounded(r.object, bounds[r.object])) continue;
      add(r.object);
      ++decided;
      if (member(pairs.back())) upper = std::min(upper, pairs.back().margin.hi);
    }
    m_rejected += rejected.size() - decided;
  } else {
    m_rejected += rejected.size();
  }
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

ExactReference::Rejection ExactFilter::rejection(std::size_t object, const Ray& ray) const {
  RayState state(ray);
  const FrameBounds b = frame_bounds(object, ray);
  ExactReference::Rejection r;
  r.rejected = rejects(object, b, state, r.margin_lo);
  r.margin_holds = r.rejected && t_bounded(object, b);
  return r;
}

ExactReference::FilterCounts ExactFilter::counts() const {
  return {m_pairs.load(), m_fallbacks.load(), m_exact_faces.load(), m_rejected.load()};
}

}  // namespace raycross
