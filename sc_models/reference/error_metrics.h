// Error metrics of a datapath against the exact reference (kernel-free): an accumulator fed
// one ray at a time with the model's result (NearestHit, as the comparator reports it) and the
// exact one (exact_reference.h), and its `error` object for stats.json.
//
// Fields (to_json() keys):
// - format: the format t is held in, the divider stage's (t errors in ulps of that format).
// - rays: rays compared.
// - hit_disagree, false_hits, false_misses: {count, of, rate, upper95}. A false hit is a ray the
//   model hits and the exact reference misses; a false miss the reverse; hit_disagree is both.
//   `of` is the number of trials (rays), rate = count / of, upper95 the one-sided 95% upper
//   confidence bound on the rate (exact Clopper-Pearson; with count 0 it is 1 - 0.05^(1/of),
//   about 3 / of: the rule of three). With of = 0 the rate is 0 and the bound 1.
// - object_disagree: {count, of, ...} over rays both hit: the nearest objects differ, leaving
//   out rays where the exact winner ties exactly with another object (object_tie_disagree
//   counts those; the lowest-index rule then decides, and a rounded t may break it otherwise).
// - face_disagree: {count, of, ...} over rays both hit on the same object: the entry faces
//   differ, leaving out exact entry ties (face_tie_disagree counts those).
// - t_compared: rays both hit on the same object; on them:
//   t_rel_max, t_rel_rms: |t - t_exact| / |t_exact| (max, root mean square; null if infinite);
//   t_ulps_max, t_ulps_median: |t - t_exact| in ulps of the format at t_exact (ulps_between).
// - nonfinite_t: rays the model hits with a NaN or infinite t (counted in the t metrics too).
// - flip_band: the largest exact margin of any ray with a hit disagreement (0 when none): the
//   g* of the error notes, in units of the normalised margin (exact_reference.h).
// - margin_bins: hit disagreements by the exact margin of the ray, decade bins [0, 1e-16),
//   [1e-16, 1e-15), ..., [0.1, 1), [1, inf]: each {lo, hi, rays, flips, rate}, hi null for the
//   last. A datapath with a flip band g* shows flips only in the bins below g*.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "datapath/comparator_core.h"
#include "datapath/number_format.h"
#include "datapath/rom_lookups.h"
#include "input/configured_datapath.h"
#include "reference/exact_reference.h"

namespace raycross {

// One-sided 95% upper confidence bound on a rate with `failures` of `trials` (exact
// Clopper-Pearson); 1 when trials is 0.
double upper_bound_95(std::uint64_t failures, std::uint64_t trials);

// One ray through MTR2, TO, CR and the comparator in the stages `s` (Datapath or
// Stages<Fp64Arith>), with the given per-object ROM words: the per-ray result ErrorMetrics::add
// takes. In fp64 it equals ReferenceModel::trace bit for bit.
template <class S>
NearestHit trace_in_datapath(const S& s, const Scene& scene, const std::vector<PoseSinCos>& sincos,
                             const Ray& ray) {
  NearestHit best;
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    offer(best, static_cast<std::int64_t>(i), crossing_of(s, scene, sincos[i], i, ray));
  return best;
}

// The rotation stage on its own (docs/numerics.md's `error.rotation`), which separates the
// ROM's error from the rest of the datapath: over up to `max_objects` objects evenly spaced,
// the matrix D that MTR2 computes in the datapath's matrix stage from the ROM's words against
// the rotation of the objects' exact angles (sincos_degrees, correct to double).
struct RotationMetrics {
  std::uint64_t objects = 0;     // objects measured
  double orthogonality = 0.0;    // max |D D^T - I| entry: 0 for a rotation
  double matrix_error = 0.0;     // max |D - D_exact| entry
  double sincos_error = 0.0;     // max |ROM sin or cos - exact|
  double angle_error_rad = 0.0;  // max |atan2(ROM sin, ROM cos) - angle|, wrapped to [0, pi]
  nlohmann::json to_json() const;
};

// `sincos`: a std::vector<PoseSinCos> or RomLookups.
template <class A, class Lookups>
RotationMetrics rotation_metrics(const A& matrix_stage, const Scene& scene, const Lookups& sincos,
                                 std::uint64_t max_objects);

class ErrorMetrics {
 public:
  // Bin k (0..17) holds margins in [lower_edge(k), lower_edge(k + 1)); the last is [1, inf].
  static constexpr int kMarginBins = 18;
  static double lower_edge(int bin);
  static int bin_of(double margin);

  explicit ErrorMetrics(const NumberFormat& format = NumberFormat{});

  void add(const NearestHit& model, const ExactNearestHit& exact);
  // Adds another accumulator's rays (same format), e.g. from another shard of the rays.
  void merge(const ErrorMetrics& other);

  std::uint64_t rays() const { return m_rays; }
  std::uint64_t false_hits() const { return m_false_hits; }
  std::uint64_t false_misses() const { return m_false_misses; }
  std::uint64_t hit_disagree() const { return m_false_hits + m_false_misses; }
  std::uint64_t both_hit() const { return m_both_hit; }
  std::uint64_t object_disagree() const { return m_object_disagree; }
  std::uint64_t object_tie_disagree() const { return m_object_tie_disagree; }
  std::uint64_t same_object() const { return m_same_object; }
  std::uint64_t face_disagree() const { return m_face_disagree; }
  std::uint64_t face_tie_disagree() const { return m_face_tie_disagree; }
  std::uint64_t t_compared() const { return static_cast<std::uint64_t>(m_t_ulps.size()); }
  std::uint64_t nonfinite_t() const { return m_nonfinite_t; }
  double t_rel_max() const { return m_t_rel_max; }
  double t_rel_rms() const;
  double t_ulps_max() const { return m_t_ulps_max; }
  double t_ulps_median() const;
  double flip_band() const { return m_flip_band; }
  std::uint64_t bin_rays(int bin) const { return m_bin_rays[static_cast<std::size_t>(bin)]; }
  std::uint64_t bin_flips(int bin) const { return m_bin_flips[static_cast<std::size_t>(bin)]; }

  nlohmann::json to_json() const;

 private:
  NumberFormat m_format;
  std::uint64_t m_rays = 0;
  std::uint64_t m_false_hits = 0, m_false_misses = 0;
  std::uint64_t m_both_hit = 0, m_object_disagree = 0, m_object_tie_disagree = 0;
  std::uint64_t m_same_object = 0, m_face_disagree = 0, m_face_tie_disagree = 0;
  std::uint64_t m_nonfinite_t = 0;
  double m_t_rel_max = 0.0, m_t_rel_sq_sum = 0.0, m_t_ulps_max = 0.0;
  std::vector<double> m_t_ulps;  // kept for the median
  double m_flip_band = 0.0;
  std::vector<std::uint64_t> m_bin_rays, m_bin_flips;
};

// The rays the error report compares: every ray with `error.rays: all`, and when the whole
// scene is within error.max_pairs ray-object pairs (the budget allows it, and a sample could
// only miss flips); otherwise error.rays evenly spaced rays, fewer when they would exceed
// max_pairs (none when one ray's objects do). error.rays 0 compares none.
struct ErrorSample {
  std::uint64_t rays = 0;  // rays compared
  bool sampled = false;    // fewer than all of the scene's rays
};
ErrorSample error_sample(const ErrorConfig& config, std::uint64_t rays, std::uint64_t objects);

// stats.json's `error`: the model's results against the exact reference on error_sample()'s
// rays (ray i x rays / count), with the ROM's own sin/cos (`datapath`: the arithmetic's error)
// and with high-precision ones (`total`: arithmetic and ROM together), `rays_sampled` of
// `of_rays` and `sampled`; and `rotation`, the rotation stage alone.
nlohmann::json error_report(const Config& config, const Scene& scene, const RomLookups& lookups,
                            const std::vector<NearestHit>& model);

// Per object: the ROM's words against exact sin/cos, and D against the exact rotation.
void add_rotation_sample(RotationMetrics& m, const RotationMatrix& d, const PoseSinCos& rom,
                         const glm::dvec3& angles_deg);

template <class A, class Lookups>
RotationMetrics rotation_metrics(const A& matrix_stage, const Scene& scene, const Lookups& sincos,
                                 std::uint64_t max_objects) {
  RotationMetrics m;
  const std::uint64_t n = scene.objects.size();
  const std::uint64_t sample = std::min(n, max_objects);
  for (std::uint64_t k = 0; k < sample; ++k) {
    const std::size_t i = static_cast<std::size_t>(k * n / sample);
    const PoseSinCos words = sincos[i];
    add_rotation_sample(m, mtr2_matrix(matrix_stage, words), words, scene.objects[i].angles_deg);
  }
  return m;
}

}  // namespace raycross
