#include "reference/error_metrics.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>

#include <boost/math/distributions/binomial.hpp>
#include <glm/geometric.hpp>

namespace raycross {

namespace {

nlohmann::json rate(std::uint64_t count, std::uint64_t of) {
  return {{"count", count},
          {"of", of},
          {"rate", of == 0 ? 0.0 : static_cast<double>(count) / static_cast<double>(of)},
          {"upper95", upper_bound_95(count, of)}};
}

// nlohmann writes NaN and infinity as null; say so explicitly.
nlohmann::json number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

}  // namespace

double upper_bound_95(std::uint64_t failures, std::uint64_t trials) {
  if (trials == 0) return 1.0;
  if (failures >= trials) return 1.0;
  if (failures == 0) return 1.0 - std::pow(0.05, 1.0 / static_cast<double>(trials));
  return boost::math::binomial_distribution<double>::find_upper_bound_on_p(
      static_cast<double>(trials), static_cast<double>(failures), 0.05);
}

double ErrorMetrics::lower_edge(int bin) {
  if (bin <= 0) return 0.0;
  if (bin >= kMarginBins) return std::numeric_limits<double>::infinity();
  return std::pow(10.0, bin - 17);  // bin 1: 1e-16 ... bin 17: 1
}

int ErrorMetrics::bin_of(double margin) {
  for (int b = kMarginBins - 1; b > 0; --b)
    if (margin >= lower_edge(b)) return b;
  return 0;
}

void add_rotation_sample(RotationMetrics& m, const RotationMatrix& d, const PoseSinCos& rom,
                         const glm::dvec3& angles_deg) {
  const SinCos exact[3] = {sincos_degrees(angles_deg.x), sincos_degrees(angles_deg.y),
                           sincos_degrees(angles_deg.z)};
  const SinCos words[3] = {rom.psi, rom.theta, rom.gamma};
  const RotationMatrix truth = mtr2_matrix(PoseSinCos{exact[0], exact[1], exact[2]});
  for (int a = 0; a < 3; ++a) {
    m.sincos_error = std::max({m.sincos_error, std::fabs(words[a].sin - exact[a].sin),
                               std::fabs(words[a].cos - exact[a].cos)});
    const double diff = std::remainder(
        std::atan2(words[a].sin, words[a].cos) - std::atan2(exact[a].sin, exact[a].cos),
        2.0 * M_PI);
    m.angle_error_rad = std::max(m.angle_error_rad, std::fabs(diff));
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      m.orthogonality =
          std::max(m.orthogonality, std::fabs(glm::dot(d.row[r], d.row[c]) - (r == c ? 1.0 : 0.0)));
      m.matrix_error = std::max(m.matrix_error, std::fabs(d.row[r][c] - truth.row[r][c]));
    }
  ++m.objects;
}

nlohmann::json RotationMetrics::to_json() const {
  return {{"objects", objects},
          {"orthogonality_max", orthogonality},
          {"matrix_error_max", matrix_error},
          {"sincos_error_max", sincos_error},
          {"angle_error_max_rad", angle_error_rad}};
}

ErrorMetrics::ErrorMetrics(const NumberFormat& format)
    : m_format(format), m_bin_rays(kMarginBins, 0), m_bin_flips(kMarginBins, 0) {}

void ErrorMetrics::add(const NearestHit& model, const ExactNearestHit& exact) {
  ++m_rays;
  const int bin = bin_of(exact.margin);
  ++m_bin_rays[static_cast<std::size_t>(bin)];
  if (model.hit != exact.hit) {
    ++(model.hit ? m_false_hits : m_false_misses);
    ++m_bin_flips[static_cast<std::size_t>(bin)];
    m_flip_band = std::max(m_flip_band, exact.margin);
    return;
  }
  if (!model.hit) return;
  ++m_both_hit;
  if (model.object != exact.object) {
    ++(exact.object_tie ? m_object_tie_disagree : m_object_disagree);
    return;
  }
  ++m_same_object;
  if (model.face != exact.face) ++(exact.entry_tie ? m_face_tie_disagree : m_face_disagree);
  if (!std::isfinite(model.t)) ++m_nonfinite_t;
  // The exact t is t + t_lo; t - exact.t is exact (Sterbenz) whenever the two are close.
  const double err = std::fabs((model.t - exact.t) - exact.t_lo);
  const double rel = exact.t != 0.0 ? err / std::fabs(exact.t)
                                    : (err == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
  const double ulps =
      std::isnan(err) ? std::numeric_limits<double>::infinity() : err / ulp(m_format, exact.t);
  m_t_rel_max =
      std::max(m_t_rel_max, std::isnan(rel) ? std::numeric_limits<double>::infinity() : rel);
  m_t_rel_sq_sum += std::isnan(rel) ? std::numeric_limits<double>::infinity() : rel * rel;
  m_t_ulps_max = std::max(m_t_ulps_max, ulps);
  m_t_ulps.push_back(ulps);
}

void ErrorMetrics::merge(const ErrorMetrics& o) {
  m_rays += o.m_rays;
  m_false_hits += o.m_false_hits;
  m_false_misses += o.m_false_misses;
  m_both_hit += o.m_both_hit;
  m_object_disagree += o.m_object_disagree;
  m_object_tie_disagree += o.m_object_tie_disagree;
  m_same_object += o.m_same_object;
  m_face_disagree += o.m_face_disagree;
  m_face_tie_disagree += o.m_face_tie_disagree;
  m_nonfinite_t += o.m_nonfinite_t;
  m_t_rel_max = std::max(m_t_rel_max, o.m_t_rel_max);
  m_t_rel_sq_sum += o.m_t_rel_sq_sum;
  m_t_ulps_max = std::max(m_t_ulps_max, o.m_t_ulps_max);
  m_t_ulps.insert(m_t_ulps.end(), o.m_t_ulps.begin(), o.m_t_ulps.end());
  m_flip_band = std::max(m_flip_band, o.m_flip_band);
  for (int b = 0; b < kMarginBins; ++b) {
    m_bin_rays[static_cast<std::size_t>(b)] += o.m_bin_rays[static_cast<std::size_t>(b)];
    m_bin_flips[static_cast<std::size_t>(b)] += o.m_bin_flips[static_cast<std::size_t>(b)];
  }
}

double ErrorMetrics::t_rel_rms() const {
  if (m_t_ulps.empty()) return 0.0;
  return std::sqrt(m_t_rel_sq_sum / static_cast<double>(m_t_ulps.size()));
}

double ErrorMetrics::t_ulps_median() const {
  if (m_t_ulps.empty()) return 0.0;
  std::vector<double> v = m_t_ulps;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  if (v.size() % 2 == 1) return v[mid];
  const double upper = v[mid];
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return (lower + upper) / 2;
}

nlohmann::json ErrorMetrics::to_json() const {
  nlohmann::json bins = nlohmann::json::array();
  for (int b = 0; b < kMarginBins; ++b) {
    const std::uint64_t n = bin_rays(b), f = bin_flips(b);
    bins.push_back({{"lo", lower_edge(b)},
                    {"hi", number(lower_edge(b + 1))},
                    {"rays", n},
                    {"flips", f},
                    {"rate", n == 0 ? 0.0 : static_cast<double>(f) / static_cast<double>(n)}});
  }
  return {{"format", m_format.name()},
          {"rays", m_rays},
          {"hit_disagree", rate(hit_disagree(), m_rays)},
          {"false_hits", rate(m_false_hits, m_rays)},
          {"false_misses", rate(m_false_misses, m_rays)},
          {"object_disagree", rate(m_object_disagree, m_both_hit)},
          {"object_tie_disagree", m_object_tie_disagree},
          {"face_disagree", rate(m_face_disagree, m_same_object)},
          {"face_tie_disagree", m_face_tie_disagree},
          {"t_compared", t_compared()},
          {"t_rel_max", number(m_t_rel_max)},
          {"t_rel_rms", number(t_rel_rms())},
          {"t_ulps_max", number(m_t_ulps_max)},
          {"t_ulps_median", number(t_ulps_median())},
          {"nonfinite_t", m_nonfinite_t},
          {"flip_band", number(m_flip_band)},
          {"margin_bins", bins}};
}

ErrorSample error_sample(const ErrorConfig& config, std::uint64_t rays, std::uint64_t objects) {
  if (config.all_rays) return {rays, false};
  if (config.rays <= 0) return {0, rays > 0};
  // rays x objects <= max_pairs, without the product overflowing.
  if (objects == 0 || rays <= config.max_pairs / objects) return {rays, false};
  std::uint64_t n = std::min<std::uint64_t>(rays, static_cast<std::uint64_t>(config.rays));
  n = std::min<std::uint64_t>(n, config.max_pairs / objects);
  return {n, n < rays};
}

nlohmann::json error_report(const Config& config, const Scene& scene, const RomLookups& lookups,
                            const std::vector<NearestHit>& model) {
  const std::uint64_t rays = scene.rays.size(), objects = scene.objects.size();
  const ErrorSample sample = error_sample(config.error, rays, objects);
  const bool on = config.error.all_rays || config.error.rays > 0;
  nlohmann::json j = {{"rays_sampled", sample.rays},
                      {"of_rays", rays},
                      {"sampled", sample.sampled},
                      {"datapath_format", config.format_name()}};
  if (on) {
    // The rotation stage alone, over up to max_pairs objects (no rays needed).
    const Datapath d = datapath(config);
    j["rotation"] = rotation_metrics(d.matrix, scene, lookups, config.error.max_pairs).to_json();
  }
  if (sample.rays == 0) {
    j["skipped"] = !on         ? "error.rays is 0"
                   : rays == 0 ? "the scene has no rays"
                               : "rays x objects exceeds error.max_pairs for one ray";
    return j;
  }
  // The two comparisons read only the scene, the ROM's words and the model's results, so they
  // run on both cores at once; each fills its own metrics, in ray order, so the report is the
  // same as one after the other. The words are read here: a ROM read may use SystemC's
  // fixed-point types, which are not safe across threads. The prototypes' exact planes and
  // bounds serve both references: they are made on a thread of their own while this one
  // computes the objects' high-precision sin/cos, and the ROM's reference waits for them.
  const std::vector<PoseSinCos> words = lookups.all();
  const ExactReference::SharedPrototypes prototypes =
      std::async(std::launch::async, [&] { return exact_prototypes(scene); }).share();
  const auto compare_rays = [&](const ExactReference& exact) {
    ErrorMetrics metrics(config.format(Stage::divider));  // t is held in the divider's format
    for (std::uint64_t i = 0; i < sample.rays; ++i) {
      const std::size_t r = static_cast<std::size_t>(i * rays / sample.rays);
      metrics.add(model[r], exact.trace(scene.rays[r]));
    }
    return metrics;
  };
  std::future<ErrorMetrics> datapath_part = std::async(
      std::launch::async, [&] { return compare_rays(ExactReference(scene, words, prototypes)); });
  const ErrorMetrics total = compare_rays(ExactReference(scene, prototypes));
  const ErrorMetrics datapath_error = datapath_part.get();
  j["datapath"] = datapath_error.to_json();  // ROM values taken as exact: the arithmetic's error
  j["total"] = total.to_json();              // exact sin/cos: arithmetic and ROM together
  return j;
}

}  // namespace raycross
