#include "picture/pictures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <glm/geometric.hpp>

#include "picture/png_image.h"
#include "reference/error_metrics.h"
#include "reference/exact_reference.h"
#include "util/atomic_file.h"

namespace raycross {

namespace {

using nlohmann::json;

std::uint8_t byte(double v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
}

// Brightness of a hit: the entry face's world normal against the direction to the eye.
double shade(const Scene& scene, const RomLookups& lookups, const NearestHit& h, const Ray& ray) {
  const Object& o = scene.objects[static_cast<std::size_t>(h.object)];
  const glm::dvec3& n =
      scene.prototypes[o.prototype].faces[static_cast<std::size_t>(h.face)].normal;
  const RotationMatrix d = mtr2_matrix(lookups[static_cast<std::size_t>(h.object)]);
  const glm::dvec3 world = n.x * d.row[0] + n.y * d.row[1] + n.z * d.row[2];  // D^T n
  const double facing = -glm::dot(glm::normalize(world), glm::normalize(ray.direction));
  return 0.15 + 0.85 * std::max(0.0, facing);
}

// A colour per object index: hues a golden angle apart, so neighbours differ.
void object_colour(std::int64_t object, std::uint8_t rgb[3]) {
  const double h = std::fmod(static_cast<double>(object) * 0.6180339887498949, 1.0) * 6.0;
  const double s = 0.65, v = 0.95;
  const int sector = static_cast<int>(h);
  const double f = h - sector;
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  const double table[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
  for (int c = 0; c < 3; ++c) rgb[c] = byte(table[sector % 6][c]);
}

void write_png(const std::filesystem::path& path, const RgbImage& image) {
  write_atomically(path, png_bytes(image));
}

bool reduced(const Config& config) {
  for (Stage s : kStages)
    if (config.format(s).kind != FormatKind::fp64) return true;
  return false;
}

}  // namespace

json write_pictures(const std::filesystem::path& dir, const Config& config, const Scene& scene,
                    const RomLookups& lookups, const std::vector<NearestHit>& results) {
  if (!scene.camera) return nullptr;
  const int w = scene.camera->width, h = scene.camera->height;
  RgbImage image(w, h), depth(w, h), objects(w, h);
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  for (const NearestHit& r : results)
    if (r.hit && std::isfinite(r.t)) {
      t_min = std::min(t_min, r.t);
      t_max = std::max(t_max, r.t);
    }
  std::vector<double> brightness(results.size(), 0.0);
  for (std::size_t p = 0; p < results.size(); ++p) {
    const NearestHit& r = results[p];
    if (!r.hit) {
      image.set(p, 34, 38, 46);  // the background: no object
      continue;
    }
    brightness[p] = shade(scene, lookups, r, scene.rays[p]);
    image.set(p, byte(brightness[p] * 0.93), byte(brightness[p] * 0.90),
              byte(brightness[p] * 0.84));
    const double span = t_max > t_min ? t_max - t_min : 1.0;
    const double near = std::isfinite(r.t) ? 1.0 - (r.t - t_min) / span : 0.0;
    const std::uint8_t g = byte(0.2 + 0.8 * near);
    depth.set(p, g, g, g);
    std::uint8_t rgb[3];
    object_colour(r.object, rgb);
    objects.set(p, rgb[0], rgb[1], rgb[2]);
  }
  json files = json::array({"image.png", "depth.png", "objects.png"});
  write_png(dir / "image.png", image);
  write_png(dir / "depth.png", depth);
  write_png(dir / "objects.png", objects);
  json out = {{"width", w},
              {"height", h},
              {"depth_range", t_max >= t_min ? json::array({t_min, t_max}) : json(nullptr)}};

  if (reduced(config)) {
    // The error report's rays against the exact semantics with exact sin/cos (its `total`).
    RgbImage error(w, h);
    const ErrorSample sample = error_sample(config.error, scene.rays.size(), scene.objects.size());
    const ExactReference exact(scene);
    std::uint64_t false_hits = 0, false_misses = 0, object_differs = 0, face_differs = 0,
                  tie_differs = 0;
    for (std::uint64_t i = 0; i < sample.rays; ++i) {
      const std::size_t p = static_cast<std::size_t>(i * scene.rays.size() / sample.rays);
      const ExactNearestHit e = exact.trace(scene.rays[p]);
      const NearestHit& m = results[p];
      const std::uint8_t dim = byte(0.12 + 0.3 * brightness[p]);
      if (m.hit && !e.hit) {
        ++false_hits;
        error.set(p, 235, 50, 40);  // red: a hit the exact reference misses
      } else if (!m.hit && e.hit) {
        ++false_misses;
        error.set(p, 50, 110, 245);  // blue: a miss where the exact reference hits
      } else if (m.hit && m.object != e.object) {
        if (e.object_tie) {
          ++tie_differs;
          error.set(p, 40, 210, 210);  // cyan: another object of exactly the same t
        } else {
          ++object_differs;
          error.set(p, 245, 205, 40);  // yellow: another object
        }
      } else if (m.hit && m.face != e.face) {
        if (e.entry_tie) {
          ++tie_differs;
          error.set(p, 40, 210, 210);
        } else {
          ++face_differs;
          error.set(p, 225, 70, 225);  // magenta: the same object, another entry face
        }
      } else {
        error.set(p, dim, dim, dim);
      }
    }
    write_png(dir / "error.png", error);
    files.push_back("error.png");
    out["error"] = {{"rays_compared", sample.rays}, {"false_hits", false_hits},
                    {"false_misses", false_misses}, {"object_differs", object_differs},
                    {"face_differs", face_differs}, {"tie_differs", tie_differs}};
  }
  out["files"] = files;
  return out;
}

}  // namespace raycross
