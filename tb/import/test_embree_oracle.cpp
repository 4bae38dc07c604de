// Embree 3 as an independent oracle: the same rays against the triangulated faces of the same
// scene, traced in single precision by a library that shares no code with raycross, must give
// what `raycross run` writes in results.csv (hit or miss, object, t to a relative 1e-5) on every
// ray that is not too close to call:
// - near an edge: moving the ray sideways by 1e-5 of the scene's size, in any of four
//   directions, changes Embree's hit or object (silhouettes and the edges between faces);
// - a tie: another object is entered within a relative 1e-5 of the same t.
// Only entering (front) faces count, as the scene format's semantics has it (a ray starting
// inside an object does not hit it). Runs on the real models and on generated scenes.
#include <embree3/rtcore.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include <glm/geometric.hpp>

#include "common/cli_util.h"
#include "import/model_files.h"
#include "import/real_models.h"
#include "input/scene.h"

namespace raycross {
namespace {

constexpr double kEdgeMargin = 1e-5;  // of the scene's size, sideways
constexpr double kTieMargin = 1e-5;   // relative t
constexpr double kTAgreement = 1e-5;  // relative t

struct Result {
  bool hit = false;
  int object = -1;
  double t = 0.0;
};

// Per geometry: each triangle's outward normal (world), to keep entering faces only.
struct Facing {
  std::vector<glm::dvec3> normals;
};

// The context the filter sees: an object to leave out (the tie search), or -1.
struct Context {
  RTCIntersectContext base;
  int excluded = -1;
};

void front_faces_only(const RTCFilterFunctionNArguments* args) {
  const auto* facing = static_cast<const Facing*>(args->geometryUserPtr);
  const auto* context = reinterpret_cast<const Context*>(args->context);
  const unsigned geom = RTCHitN_geomID(args->hit, args->N, 0);
  const unsigned prim = RTCHitN_primID(args->hit, args->N, 0);
  const glm::dvec3 dir(RTCRayN_dir_x(args->ray, args->N, 0), RTCRayN_dir_y(args->ray, args->N, 0),
                       RTCRayN_dir_z(args->ray, args->N, 0));
  if (static_cast<int>(geom) == context->excluded || glm::dot(facing->normals[prim], dir) >= 0.0)
    args->valid[0] = 0;
}

class EmbreeScene {
 public:
  explicit EmbreeScene(const Scene& scene) : m_device(rtcNewDevice(nullptr)) {
    m_scene = rtcNewScene(m_device);
    rtcSetSceneFlags(m_scene, RTC_SCENE_FLAG_ROBUST);
    // World vertices: P + D^T x with D from the object's angles, as the format defines it.
    std::vector<std::vector<glm::dvec3>> world(scene.objects.size());
    glm::dvec3 lo(1e300), hi(-1e300);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const Object& o = scene.objects[i];
      const RotationMatrix d = matrix_of(o.angles_deg);
      for (const glm::dvec3& x : scene.prototypes[o.prototype].vertices) {
        const glm::dvec3 w = o.position + x.x * d.row[0] + x.y * d.row[1] + x.z * d.row[2];
        world[i].push_back(w);
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
      }
    }
    // Single precision is kept to the scene's own scale by centring it.
    m_centre = 0.5 * (lo + hi);
    m_size = glm::length(hi - lo);
    m_facing.resize(scene.objects.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const Prototype& p = scene.prototypes[scene.objects[i].prototype];
      std::vector<std::array<unsigned, 3>> tris;
      for (const Face& f : p.faces)
        for (std::size_t k = 1; k + 1 < f.loop.size(); ++k) {
          tris.push_back({static_cast<unsigned>(f.loop[0]), static_cast<unsigned>(f.loop[k]),
                          static_cast<unsigned>(f.loop[k + 1])});
          const glm::dvec3& a = world[i][f.loop[0]];
          m_facing[i].normals.push_back(
              glm::normalize(glm::cross(world[i][f.loop[k]] - a, world[i][f.loop[k + 1]] - a)));
        }
      RTCGeometry g = rtcNewGeometry(m_device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), world[i].size()));
      for (std::size_t k = 0; k < world[i].size(); ++k)
        for (int c = 0; c < 3; ++c) v[3 * k + c] = static_cast<float>(world[i][k][c] - m_centre[c]);
      auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), tris.size()));
      for (std::size_t k = 0; k < tris.size(); ++k)
        for (int c = 0; c < 3; ++c) idx[3 * k + c] = tris[k][c];
      rtcSetGeometryUserData(g, &m_facing[i]);
      rtcSetGeometryIntersectFilterFunction(g, front_faces_only);
      rtcCommitGeometry(g);
      rtcAttachGeometryByID(m_scene, g, static_cast<unsigned>(i));
      rtcReleaseGeometry(g);
    }
    rtcCommitScene(m_scene);
  }
  ~EmbreeScene() {
    rtcReleaseScene(m_scene);
    rtcReleaseDevice(m_device);
  }
  double size() const { return m_size; }

  Result trace(const glm::dvec3& origin, const glm::dvec3& dir, int excluded = -1) const {
    Context ctx;
    rtcInitIntersectContext(&ctx.base);
    ctx.excluded = excluded;
    RTCRayHit rh{};
    const glm::dvec3 o = origin - m_centre;
    rh.ray.org_x = static_cast<float>(o.x);
    rh.ray.org_y = static_cast<float>(o.y);
    rh.ray.org_z = static_cast<float>(o.z);
    rh.ray.dir_x = static_cast<float>(dir.x);
    rh.ray.dir_y = static_cast<float>(dir.y);
    rh.ray.dir_z = static_cast<float>(dir.z);
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = INFINITY;
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(m_scene, &ctx.base, &rh);
    Result r;
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
      r.hit = true;
      r.object = static_cast<int>(rh.hit.geomID);
      r.t = rh.ray.tfar;
    }
    return r;
  }

 private:
  RTCDevice m_device;
  RTCScene m_scene;
  glm::dvec3 m_centre{0.0};
  double m_size = 0.0;
  std::vector<Facing> m_facing;
};

std::vector<Result> read_results(const std::string& csv) {
  std::vector<Result> out;
  std::istringstream is(csv);
  std::string line;
  std::getline(is, line);  // ray,hit,object,face,t,hits
  while (std::getline(is, line)) {
    std::istringstream row(line);
    std::string ray, hit, object, face, t;
    std::getline(row, ray, ',');
    std::getline(row, hit, ',');
    std::getline(row, object, ',');
    std::getline(row, face, ',');
    std::getline(row, t, ',');
    Result r;
    r.hit = hit == "1";
    r.object = std::stoi(object);
    r.t = r.hit ? std::stod(t) : 0.0;
    out.push_back(r);
  }
  return out;
}

struct Agreement {
  std::size_t compared = 0, hits = 0, too_close = 0, disagree = 0;
};

// Runs the scene with `raycross run` and compares every ray with Embree.
Agreement compare(const tb::TempDir& tmp, const std::string& scene_path, const std::string& what) {
  const tb::Outcome run =
      tb::run_raycross({"run", "--config", tb::source_path("configs/default.yaml"), "--scene",
                        scene_path, "--out", (tmp / "run").string(), "--set", "error.rays=0"},
                       tmp);
  EXPECT_EQ(run.status, 0) << run.err;
  const std::vector<Result> project = read_results(tb::slurp(tmp / "run" / "results.csv"));
  const Scene scene = load_scene(scene_path);
  EXPECT_EQ(project.size(), scene.rays.size());
  const EmbreeScene embree(scene);
  const double eps = kEdgeMargin * embree.size();
  Agreement a;
  for (std::size_t k = 0; k < scene.rays.size() && k < project.size(); ++k) {
    const Ray& ray = scene.rays[k];
    const Result e = embree.trace(ray.origin, ray.direction);
    const glm::dvec3 dir = glm::normalize(ray.direction);
    const glm::dvec3 u = glm::normalize(
        glm::cross(dir, std::abs(dir.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    const glm::dvec3 w = glm::cross(dir, u);
    bool close = false;
    for (const glm::dvec3& side : {u, -u, w, -w}) {
      const Result s = embree.trace(ray.origin + eps * side, ray.direction);
      close = close || s.hit != e.hit || s.object != e.object;
    }
    if (e.hit && !close) {
      const Result other = embree.trace(ray.origin, ray.direction, e.object);
      close = other.hit && std::abs(other.t - e.t) <= kTieMargin * e.t;
    }
    if (close) {
      ++a.too_close;
      continue;
    }
    ++a.compared;
    const Result& p = project[k];
    a.hits += p.hit ? 1 : 0;
    const bool same =
        p.hit == e.hit &&
        (!p.hit || (p.object == e.object && std::abs(p.t - e.t) <= kTAgreement * p.t));
    if (!same) {
      ++a.disagree;
      ADD_FAILURE() << what << " ray " << k << ": raycross " << p.hit << " object " << p.object
                    << " t " << p.t << ", Embree " << e.hit << " object " << e.object << " t "
                    << e.t;
      if (a.disagree > 10) break;
    }
  }
  std::printf("%s: %zu rays compared (%zu hits), %zu too close to call, %zu disagree\n",
              what.c_str(), a.compared, a.hits, a.too_close, a.disagree);
  ::testing::Test::RecordProperty("compared", static_cast<int>(a.compared));
  ::testing::Test::RecordProperty("too_close", static_cast<int>(a.too_close));
  return a;
}

class EmbreeOnRealModel : public ::testing::TestWithParam<tb::RealModel> {};

TEST_P(EmbreeOnRealModel, AgreesOnEveryRayNotTooCloseToCall) {
  const tb::RealModel& model = GetParam();
  ASSERT_TRUE(tb::fs::exists(model.source))
      << model.source << " is missing: tools/setup.sh installs assimp-testmodels";
  tb::TempDir tmp;
  const tb::Outcome o = tb::run_raycross(
      {"import", model.source, "--out", (tmp / "scene.yaml").string(), "--camera", "64,48"}, tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  const Agreement a = compare(tmp, (tmp / "scene.yaml").string(), model.name);
  EXPECT_EQ(a.disagree, 0u);
  // Most rays are decided: the margins are narrow.
  EXPECT_GT(a.compared, 0.9 * 64 * 48);
  EXPECT_GT(a.hits, 0.05 * 64 * 48);  // the model is in the picture
}

INSTANTIATE_TEST_SUITE_P(Manifest, EmbreeOnRealModel, ::testing::ValuesIn(tb::real_models()),
                         [](const auto& info) { return info.param.name; });

struct Generated {
  const char* name;
  int faces;
  int count;
};

class EmbreeOnGeneratedScene : public ::testing::TestWithParam<Generated> {};

TEST_P(EmbreeOnGeneratedScene, AgreesOnEveryRayNotTooCloseToCall) {
  const Generated& g = GetParam();
  tb::TempDir tmp;
  tb::write_file(tmp / "gen.yaml",
                 "objects:\n  generate: {count: " + std::to_string(g.count) +
                     ", seed: 2017, faces: " + std::to_string(g.faces) +
                     ", position: {min: [-20, -20, 0], max: [20, 20, 30]}, angles: {min: [0, 0, "
                     "0], max: [360, 360, 360]}}\n"
                     "camera: {eye: [0, -70, 40], look_at: [0, 0, 15], up: [0, 0, 1], fov_deg: "
                     "45, width: 64, height: 48}\n");
  // Through `raycross scene`: the generated objects frozen as a table and a scene that reads it.
  const tb::Outcome frozen = tb::run_raycross(
      {"scene", "--scene", (tmp / "gen.yaml").string(), "--out", (tmp / "objects.csv").string()},
      tmp);
  ASSERT_EQ(frozen.status, 0) << frozen.err;
  const Agreement a = compare(tmp, (tmp / "objects.yaml").string(), g.name);
  EXPECT_EQ(a.disagree, 0u);
  EXPECT_GT(a.compared, 0.8 * 64 * 48);
  EXPECT_GT(a.hits, 0.1 * 64 * 48);
}

INSTANTIATE_TEST_SUITE_P(Scenes, EmbreeOnGeneratedScene,
                         ::testing::Values(Generated{"tetrahedra", 4, 400},
                                           Generated{"dodecahedra", 12, 300},
                                           Generated{"prisms36", 36, 200}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace raycross
