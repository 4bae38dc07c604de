#include "reference/exact_pair.h"

#include <algorithm>
#include <cmath>

namespace raycross {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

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

FaceData make_face(const Face& face) {
  FaceData f;
  const Dy p0[3] = {from_double(face.p0.x), from_double(face.p0.y), from_double(face.p0.z)};
  f.n[0] = from_double(face.normal.x);
  f.n[1] = from_double(face.normal.y);
  f.n[2] = from_double(face.normal.z);
  f.d = neg(dot(f.n, p0));
  f.abs_d = abs(f.d);
  return f;
}

ExactFrame exact_frame(const ObjectData& obj, const Dy origin[3], const Dy direction[3]) {
  const Dy w[3] = {sub(origin[0], obj.p[0]), sub(origin[1], obj.p[1]), sub(origin[2], obj.p[2])};
  ExactFrame f;
  for (int r = 0; r < 3; ++r) {
    f.o[r] = dot(obj.d[r], w);
    f.v[r] = dot(obj.d[r], direction);
  }
  return f;
}

FaceTerms face_terms(const FaceData& face, const ExactFrame& frame) {
  return {add(dot(face.n, frame.o), face.d), dot(face.n, frame.v)};
}

double parallel_margin(const FaceData& face, const ExactFrame& frame, const Dy& dev) {
  if (sign(dev) == 0) return 0.0;
  const Dy scale = add(add(add(abs(mul(face.n[0], frame.o[0])), abs(mul(face.n[1], frame.o[1]))),
                           abs(mul(face.n[2], frame.o[2]))),
                       face.abs_d);
  return std::fabs(ratio_to_double(dev, scale));
}

Frac face_t(const FaceTerms& terms) {
  return sign(terms.div) < 0 ? Frac{terms.dev, neg(terms.div)} : Frac{neg(terms.dev), terms.div};
}

FaceScan scan_faces(const std::vector<FaceData>& faces, const ExactFrame& frame) {
  FaceScan s;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const FaceTerms terms = face_terms(faces[f], frame);
    if (sign(terms.div) == 0) {
      const double g = parallel_margin(faces[f], frame, terms.dev);
      if (sign(terms.dev) > 0) {
        s.rejected = true;
        s.parallel_fail = std::max(s.parallel_fail, g);
      } else {
        s.parallel_ok = std::min(s.parallel_ok, g);
      }
      continue;
    }
    Frac t = face_t(terms);
    if (sign(terms.div) < 0) {
      const int c = s.has_in ? compare(t, s.t_in) : 1;
      if (c > 0) {  // strictly later: the first face in order keeps a tie
        s.t_in = std::move(t);
        s.gin = static_cast<int>(f);
        s.has_in = true;
        s.tie = false;
      } else if (c == 0) {
        s.tie = true;
      }
    } else if (!s.has_out || compare(t, s.t_out) < 0) {
      s.t_out = std::move(t);
      s.has_out = true;
    }
  }
  return s;
}

double exact_t0_lo(const Frac& t_in, double t0) {
  return ratio_to_double(sub(t_in.num, mul(from_double(t0), t_in.den)), t_in.den);
}

PairResult finish_crossing(FaceScan s) {
  PairResult out;
  ExactCrossing& r = out.r;
  if (s.has_in) r.t_in = ratio_to_double(s.t_in.num, s.t_in.den);
  if (s.has_out) r.t_out = ratio_to_double(s.t_out.num, s.t_out.den);
  const bool interval = !s.has_in || !s.has_out || compare(s.t_in, s.t_out) < 0;
  const bool ahead = s.has_in && sign(s.t_in.num) >= 0;
  const double scale =
      std::max({s.has_in ? std::fabs(r.t_in) : 0.0, s.has_out ? std::fabs(r.t_out) : 0.0, 1.0});
  double g_interval = kInf, g_origin = kInf;
  if (s.has_in && s.has_out) {
    const Dy gap = sub(mul(s.t_out.num, s.t_in.den), mul(s.t_in.num, s.t_out.den));
    g_interval = std::fabs(ratio_to_double(gap, mul(s.t_out.den, s.t_in.den))) / scale;
  }
  if (s.has_in) g_origin = std::fabs(r.t_in) / scale;
  if (!s.rejected && interval && ahead) {
    r.cross = true;
    r.gin = s.gin;
    r.entry_tie = s.tie;
    r.t0 = r.t_in;
    r.t0_lo = exact_t0_lo(s.t_in, r.t0);
    r.margin = std::min({g_interval, g_origin, s.parallel_ok});
    out.t_in = std::move(s.t_in);
  } else {
    r.inside = !s.rejected && interval && !ahead && (!s.has_out || sign(s.t_out.num) > 0);
    double failing = s.rejected ? s.parallel_fail : 0.0;
    if (!interval) failing = std::max(failing, g_interval);
    if (!ahead) failing = std::max(failing, g_origin);
    r.margin = failing;
  }
  return out;
}

}  // namespace raycross
