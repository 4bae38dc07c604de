#include "reference/exact_reference.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include <boost/math/constants/constants.hpp>

#include "reference/dyadic.h"
#include "reference/exact_filter.h"
#include "reference/exact_pair.h"

namespace raycross {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

void convert(const glm::dvec3& x, Dy out[3]) {
  out[0] = from_double(x.x);
  out[1] = from_double(x.y);
  out[2] = from_double(x.z);
}

}  // namespace

struct ExactReference::Impl {
  const Scene& scene;
  std::vector<ObjectData> objects;
  std::shared_ptr<const ExactPrototypes> prototypes;
  std::optional<ExactFilter> filter;  // built once the objects and the prototypes are in

  explicit Impl(const Scene& s) : scene(s) {}

  void finish(const SharedPrototypes& shared) {
    prototypes = shared.valid() ? shared.get() : exact_prototypes(scene);
    bool same = prototypes->exact.size() == scene.prototypes.size();
    for (std::size_t i = 0; same && i < scene.prototypes.size(); ++i)
      same = prototypes->exact[i].size() == scene.prototypes[i].faces.size();
    if (!same) throw std::logic_error("exact prototypes of another scene");
    filter.emplace(objects, *prototypes);
  }

  PairResult pair(std::size_t index, const Dy origin[3], const Dy direction[3]) const {
    const ObjectData& obj = objects[index];
    return finish_crossing(
        scan_faces(prototypes->exact[obj.prototype], exact_frame(obj, origin, direction)));
  }
};

std::shared_ptr<const ExactPrototypes> exact_prototypes(const Scene& scene) {
  auto p = std::make_shared<ExactPrototypes>();
  p->exact.reserve(scene.prototypes.size());
  p->filter.reserve(scene.prototypes.size());
  for (const Prototype& proto : scene.prototypes) {
    std::vector<FaceData> faces;
    faces.reserve(proto.faces.size());
    for (const Face& face : proto.faces) faces.push_back(make_face(face));
    p->filter.push_back(filter_prototype(faces));
    p->exact.push_back(std::move(faces));
  }
  return p;
}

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

ExactReference::ExactReference(const Scene& scene, const std::vector<PoseSinCos>& sincos,
                               SharedPrototypes prototypes)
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
  m_impl->finish(prototypes);
}

ExactReference::ExactReference(const Scene& scene, SharedPrototypes prototypes)
    : m_impl(std::make_unique<Impl>(scene)) {
  m_impl->objects.reserve(scene.objects.size());
  // Objects often share angles (an imported model's parts): each angle's sin/cos once.
  std::unordered_map<std::uint64_t, ExactSinCos> known;
  auto sincos = [&](double degrees) -> const ExactSinCos& {
    std::uint64_t key;
    std::memcpy(&key, &degrees, sizeof key);
    auto it = known.find(key);
    if (it == known.end()) it = known.emplace(key, high_precision_sincos(degrees)).first;
    return it->second;
  };
  for (const Object& obj : scene.objects) {
    m_impl->objects.push_back(make_object(obj, sincos(obj.angles_deg.x), sincos(obj.angles_deg.y),
                                          sincos(obj.angles_deg.z)));
  }
  m_impl->finish(prototypes);
}

ExactReference::~ExactReference() = default;

ExactCrossing ExactReference::object(std::size_t object, const Ray& ray) const {
  return m_impl->filter->object(object, ray);
}

ExactNearestHit ExactReference::trace(const Ray& ray) const { return m_impl->filter->trace(ray); }

ExactReference::FilterCounts ExactReference::filter_counts() const {
  return m_impl->filter->counts();
}

ExactReference::Rejection ExactReference::rejection(std::size_t object, const Ray& ray) const {
  return m_impl->filter->rejection(object, ray);
}

ExactCrossing ExactReference::object_unfiltered(std::size_t object, const Ray& ray) const {
  Dy o[3], v[3];
  convert(ray.origin, o);
  convert(ray.direction, v);
  return m_impl->pair(object, o, v).r;
}

ExactNearestHit ExactReference::trace_unfiltered(const Ray& ray) const {
  Dy o[3], v[3];
  convert(ray.origin, o);
  convert(ray.direction, v);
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
