#include "reference/exact_reference.h"

#include <algorithm>
#include <cmath>

#include <boost/math/constants/constants.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/multiprecision/cpp_int.hpp>

namespace raycross {

namespace {

namespace mp = boost::multiprecision;
using Int = mp::cpp_int;
using HighFloat = mp::cpp_bin_float_100;  // 334 significand bits

constexpr double kInf = std::numeric_limits<double>::infinity();

// A dyadic rational m 2^e. Sums and products of dyadics are dyadic, so every value before the
// division is one of these, exact; this is much cheaper than a general rational, which would
// reduce by a gcd after every operation.
struct Dy {
  Int m;
  int e = 0;
};

Dy from_double(double x) {
  Dy r;
  if (x == 0.0) return r;
  int ex = 0;
  std::int64_t m = static_cast<std::int64_t>(std::ldexp(std::frexp(x, &ex), 53));
  const int tz = __builtin_ctzll(static_cast<unsigned long long>(m < 0 ? -m : m));
  m /= static_cast<std::int64_t>(1) << tz;  // exact: keeps the integers short
  r.m = m;
  r.e = ex - 53 + tz;
  return r;
}

Dy from_high(const HighFloat& x) {
  Dy r;
  if (x == 0) return r;
  int ex = 0;
  const HighFloat f = frexp(x, &ex);
  r.m = ldexp(f, 400).convert_to<Int>();  // exact: 400 bits hold the 334-bit significand
  r.e = ex - 400;
  return r;
}

Dy add(const Dy& a, const Dy& b) {
  if (a.m.is_zero()) return b;
  if (b.m.is_zero()) return a;
  Dy r;
  if (a.e <= b.e) {
    r.m = a.m + (b.m << (b.e - a.e));
    r.e = a.e;
  } else {
    r.m = b.m + (a.m << (a.e - b.e));
    r.e = b.e;
  }
  return r;
}

Dy neg(Dy a) {
  a.m = -a.m;
  return a;
}

Dy sub(const Dy& a, const Dy& b) { return add(a, neg(b)); }

Dy mul(const Dy& a, const Dy& b) {
  Dy r;
  if (a.m.is_zero() || b.m.is_zero()) return r;
  r.m = a.m * b.m;
  r.e = a.e + b.e;
  return r;
}

Dy abs(Dy a) {
  if (a.m.sign() < 0) a.m = -a.m;
  return a;
}

int sign(const Dy& a) { return a.m.sign(); }

Dy dot(const Dy x[3], const Dy y[3]) {
  return add(add(mul(x[0], y[0]), mul(x[1], y[1])), mul(x[2], y[2]));
}

// The double nearest n / d (d != 0), ties to even: 64+ quotient bits, the remainder folded into
// a sticky bit below the rounding position, and one hardware conversion.
double ratio_to_double(const Dy& n, const Dy& d) {
  if (n.m.is_zero()) return 0.0;
  const bool negative = (n.m.sign() < 0) != (d.m.sign() < 0);
  Int a = n.m.sign() < 0 ? Int(-n.m) : n.m;
  Int b = d.m.sign() < 0 ? Int(-d.m) : d.m;
  const long k = static_cast<long>(msb(b)) - static_cast<long>(msb(a)) + 65;
  if (k >= 0) {
    a <<= static_cast<unsigned>(k);
  } else {
    b <<= static_cast<unsigned>(-k);
  }
  Int q, r;
  divide_qr(a, b, q, r);  // q in [2^64, 2^66)
  const unsigned shift = static_cast<unsigned>(msb(q)) - 63;
  const bool sticky = !r.is_zero() || lsb(q) < shift;
  auto top = static_cast<std::uint64_t>(q >> shift);
  if (sticky) top |= 1;
  const double v = std::ldexp(static_cast<double>(top),
                              static_cast<int>(shift) - static_cast<int>(k) + n.e - d.e);
  return negative ? -v : v;
}

double to_double(const Dy& x) {
  Dy one;
  one.m = 1;
  return ratio_to_double(x, one);
}

// t = num / den with den > 0.
struct Frac {
  Dy num, den;
};

int compare(const Frac& a, const Frac& b) {
  return sign(sub(mul(a.num, b.den), mul(b.num, a.den)));
}

struct ExactSinCos {
  Dy sin, cos;
};

// Exact octant folding as sincos_degrees does, then sin/cos of the reduced angle in high
// precision; multiples of 90 degrees give exact 0 and +-1.
ExactSinCos high_precision_sincos(double degrees) {
  double r = std::fmod(degrees, 360.0);
  if (r < 0) r += 360.0;
  if (r >= 360.0) r = 0.0;
  int quadrant = 0;
  while (r >= 90.0 && quadrant < 3) {
    r -= 90.0;  // exact (Sterbenz)
    ++quadrant;
  }
  Dy s, c;
  c.m = 1;
  if (r != 0.0) {
    static const HighFloat kPi = boost::math::constants::pi<HighFloat>();
    const HighFloat x = HighFloat(r) * kPi / 180;
    s = from_high(sin(x));
    c = from_high(cos(x));
  }
  switch (quadrant) {
    case 0: return {s, c};
    case 1: return {c, neg(s)};
    case 2: return {neg(s), neg(c)};
    default: return {neg(c), s};
  }
}

struct ObjectData {
  Dy d[3][3];  // MTR2's D, exact
  Dy p[3];
  std::uint32_t prototype = 0;
};

struct FaceData {
  Dy n[3];
  Dy d;  // -(n . p0), exact
  Dy abs_d;
};

ObjectData make_object(const Object& obj, const ExactSinCos& psi, const ExactSinCos& theta,
                       const ExactSinCos& gamma) {
  const Dy &sp = psi.sin, &cp = psi.cos, &st = theta.sin, &ct = theta.cos, &sg = gamma.sin,
           &cg = gamma.cos;
  ObjectData o;
  o.d[0][0] = mul(ct, cp);
  o.d[0][1] = mul(ct, sp);
  o.d[0][2] = neg(st);
  o.d[1][0] = sub(mul(mul(sg, st), cp), mul(cg, sp));
  o.d[1][1] = add(mul(mul(sg, st), sp), mul(cg, cp));
  o.d[1][2] = mul(sg, ct);
  o.d[2][0] = add(mul(mul(cg, st), cp), mul(sg, sp));
  o.d[2][1] = sub(mul(mul(cg, st), sp), mul(sg, cp));
  o.d[2][2] = mul(cg, ct);
  o.p[0] = from_double(obj.position.x);
  o.p[1] = from_double(obj.position.y);
  o.p[2] = from_double(obj.position.z);
  o.prototype = obj.prototype;
  return o;
}

// The per-object result with its exact entry t, for the comparator.
struct PairResult {
  ExactCrossing r;
  Frac t_in;
};

}  // namespace

struct ExactReference::Impl {
  const Scene& scene;
  std::vector<ObjectData> objects;
  std::vector<std::vector<FaceData>> prototypes;

  explicit Impl(const Scene& s) : scene(s) {
    for (const Prototype& proto : s.prototypes) {
      std::vector<FaceData> faces;
      for (const Face& face : proto.faces) {
        FaceData f;
        const Dy p0[3] = {from_double(face.p0.x), from_double(face.p0.y), from_double(face.p0.z)};
        f.n[0] = from_double(face.normal.x);
        f.n[1] = from_double(face.normal.y);
        f.n[2] = from_double(face.normal.z);
        f.d = neg(dot(f.n, p0));
        f.abs_d = abs(f.d);
        faces.push_back(std::move(f));
      }
      prototypes.push_back(std::move(faces));
    }
  }

  PairResult pair(std::size_t index, const Dy origin[3], const Dy direction[3]) const {
    const ObjectData& obj = objects[index];
    const Dy w[3] = {sub(origin[0], obj.p[0]), sub(origin[1], obj.p[1]), sub(origin[2], obj.p[2])};
    Dy o[3], v[3];
    for (int r = 0; r < 3; ++r) {
      o[r] = dot(obj.d[r], w);
      v[r] = dot(obj.d[r], direction);
    }
    bool has_in = false, has_out = false, tie = false;
    Frac t_in, t_out;
    int gin = -1;
    // Faces parallel to the ray: their margins, split by whether they reject the object.
    double parallel_ok = kInf, parallel_fail = 0.0;
    bool rejected = false;
    const std::vector<FaceData>& faces = prototypes[obj.prototype];
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const FaceData& face = faces[f];
      const Dy no = dot(face.n, o);
      const Dy dev = add(no, face.d);
      const Dy div = dot(face.n, v);
      if (sign(div) == 0) {
        const Dy scale = add(add(add(abs(mul(face.n[0], o[0])), abs(mul(face.n[1], o[1]))),
                                 abs(mul(face.n[2], o[2]))),
                             face.abs_d);
        const double g = sign(dev) == 0 ? 0.0 : std::fabs(ratio_to_double(dev, scale));
        if (sign(dev) > 0) {
          rejected = true;
          parallel_fail = std::max(parallel_fail, g);
        } else {
          parallel_ok = std::min(parallel_ok, g);
        }
        continue;
      }
      // t = -dev / div, kept with a positive denominator.
      Frac t = sign(div) < 0 ? Frac{dev, neg(div)} : Frac{neg(dev), div};
      if (sign(div) < 0) {
        const int c = has_in ? compare(t, t_in) : 1;
        if (c > 0) {  // strictly later: the first face in order keeps a tie
          t_in = std::move(t);
          gin = static_cast<int>(f);
          has_in = true;
          tie = false;
        } else if (c == 0) {
          tie = true;
        }
      } else if (!has_out || compare(t, t_out) < 0) {
        t_out = std::move(t);
        has_out = true;
      }
    }

    PairResult out;
    ExactCrossing& r = out.r;
    if (has_in) r.t_in = ratio_to_double(t_in.num, t_in.den);
    if (has_out) r.t_out = ratio_to_double(t_out.num, t_out.den);
    const bool interval = !has_in || !has_out || compare(t_in, t_out) < 0;
    const bool ahead = has_in && sign(t_in.num) >= 0;
    const double scale =
        std::max({has_in ? std::fabs(r.t_in) : 0.0, has_out ? std::fabs(r.t_out) : 0.0, 1.0});
    double g_interval = kInf, g_origin = kInf;
    if (has_in && has_out) {
      const Dy gap = sub(mul(t_out.num, t_in.den), mul(t_in.num, t_out.den));
      g_interval = std::fabs(ratio_to_double(gap, mul(t_out.den, t_in.den))) / scale;
    }
    if (has_in) g_origin = std::fabs(r.t_in) / scale;
    if (!rejected && interval && ahead) {
      r.cross = true;
      r.gin = gin;
      r.entry_tie = tie;
      r.t0 = r.t_in;
      r.t0_lo = ratio_to_double(sub(t_in.num, mul(from_double(r.t0), t_in.den)), t_in.den);
      r.margin = std::min({g_interval, g_origin, parallel_ok});
      out.t_in = std::move(t_in);
    } else {
      r.inside = !rejected && interval && !ahead && (!has_out || sign(t_out.num) > 0);
      double failing = rejected ? parallel_fail : 0.0;
      if (!interval) failing = std::max(failing, g_interval);
      if (!ahead) failing = std::max(failing, g_origin);
      r.margin = failing;
    }
    return out;
  }

  static void convert(const glm::dvec3& x, Dy out[3]) {
    out[0] = from_double(x.x);
    out[1] = from_double(x.y);
    out[2] = from_double(x.z);
  }
};

NearestHit ExactNearestHit::nearest() const {
  NearestHit h;
  h.hit = hit;
  h.object = object;
  h.face = face;
  h.t = hit ? t : 0.0;
  h.hits = hits;
  h.inside = inside;
  return h;
}

ExactReference::ExactReference(const Scene& scene, const std::vector<PoseSinCos>& sincos)
    : m_impl(std::make_unique<Impl>(scene)) {
  m_impl->objects.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    auto exact = [](const SinCos& sc) {
      return ExactSinCos{from_double(sc.sin), from_double(sc.cos)};
    };
    const PoseSinCos& p = sincos.at(i);
    m_impl->objects.push_back(
        make_object(scene.objects[i], exact(p.psi), exact(p.theta), exact(p.gamma)));
  }
}

ExactReference::ExactReference(const Scene& scene) : m_impl(std::make_unique<Impl>(scene)) {
  m_impl->objects.reserve(scene.objects.size());
  for (const Object& obj : scene.objects) {
    m_impl->objects.push_back(make_object(obj, high_precision_sincos(obj.angles_deg.x),
                                          high_precision_sincos(obj.angles_deg.y),
                                          high_precision_sincos(obj.angles_deg.z)));
  }
}

ExactReference::~ExactReference() = default;

ExactCrossing ExactReference::object(std::size_t object, const Ray& ray) const {
  Dy o[3], v[3];
  Impl::convert(ray.origin, o);
  Impl::convert(ray.direction, v);
  return m_impl->pair(object, o, v).r;
}

ExactNearestHit ExactReference::trace(const Ray& ray) const {
  Dy o[3], v[3];
  Impl::convert(ray.origin, o);
  Impl::convert(ray.direction, v);
  ExactNearestHit best;
  Frac best_t;
  double miss_margin = kInf, hit_margin = 0.0;
  for (std::size_t i = 0; i < m_impl->objects.size(); ++i) {
    PairResult p = m_impl->pair(i, o, v);
    if (p.r.inside) ++best.inside;
    if (!p.r.cross) {
      miss_margin = std::min(miss_margin, p.r.margin);
      continue;
    }
    ++best.hits;
    hit_margin = std::max(hit_margin, p.r.margin);
    const int c = best.hit ? compare(p.t_in, best_t) : -1;
    if (c < 0) {  // objects come in index order: strict < keeps the lowest index on a tie
      best.hit = true;
      best.object = static_cast<std::int64_t>(i);
      best.face = p.r.gin;
      best.t = p.r.t0;
      best.t_lo = p.r.t0_lo;
      best.entry_tie = p.r.entry_tie;
      best.object_tie = false;
      best_t = std::move(p.t_in);
    } else if (c == 0) {
      best.object_tie = true;
    }
  }
  best.margin = best.hit ? hit_margin : miss_margin;
  return best;
}

std::vector<ExactNearestHit> ExactReference::trace_all() const {
  std::vector<ExactNearestHit> out;
  out.reserve(m_impl->scene.rays.size());
  for (const Ray& ray : m_impl->scene.rays) out.push_back(trace(ray));
  return out;
}

SinCos sincos_degrees_nearest(double degrees) {
  const ExactSinCos e = high_precision_sincos(degrees);
  return {to_double(e.sin), to_double(e.cos)};
}

}  // namespace raycross
