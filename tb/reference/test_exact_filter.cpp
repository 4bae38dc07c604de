// The exact reference's filter (reference/exact_filter.h): the filtered and the unfiltered
// evaluation agree bit for bit on every field, on random scenes, on stiff and degenerate ones
// (rays in face planes, along edges, exact ties, huge and tiny coordinates, the stability
// catalogue) and on an imported model; the filter falls back to exact arithmetic where its
// bounds cannot decide, and only there. The bounding faces' rejection is sound pair by pair
// (neither crossed nor inside, its margin bound below the exact margin) on rays grazing the
// objects and on degenerate ones, where the bound comes within a hair of the margin, and the
// trace needs the objects whose t's overflow even where the bound clears.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli/stability.h"
#include "common/cli_util.h"
#include "common/double_bits.h"
#include "import/model_import.h"
#include "reference/exact_reference.h"
#include "reference/reference.h"

namespace raycross {
namespace {

using tb::bits;

#define EXPECT_BITS(a, b) EXPECT_EQ(bits(a), bits(b)) << #a << " " << (a) << " vs " << (b)

void expect_same(const ExactNearestHit& got, const ExactNearestHit& want, const std::string& at) {
  SCOPED_TRACE(at);
  EXPECT_EQ(got.hit, want.hit);
  EXPECT_EQ(got.object, want.object);
  EXPECT_EQ(got.face, want.face);
  EXPECT_BITS(got.t, want.t);
  EXPECT_BITS(got.t_lo, want.t_lo);
  EXPECT_EQ(got.hits, want.hits);
  EXPECT_EQ(got.inside, want.inside);
  EXPECT_EQ(got.object_tie, want.object_tie);
  EXPECT_EQ(got.entry_tie, want.entry_tie);
  EXPECT_BITS(got.margin, want.margin);
}

void expect_same(const ExactCrossing& got, const ExactCrossing& want, const std::string& at) {
  SCOPED_TRACE(at);
  EXPECT_EQ(got.cross, want.cross);
  EXPECT_EQ(got.inside, want.inside);
  EXPECT_EQ(got.gin, want.gin);
  EXPECT_BITS(got.t0, want.t0);
  EXPECT_BITS(got.t0_lo, want.t0_lo);
  EXPECT_BITS(got.t_in, want.t_in);
  EXPECT_BITS(got.t_out, want.t_out);
  EXPECT_EQ(got.entry_tie, want.entry_tie);
  EXPECT_BITS(got.margin, want.margin);
}

// Every ray, and every ray-object pair, through both evaluations; the pairs only up to
// `max_pairs` (they repeat the rays' work).
void expect_filter_agrees(const ExactReference& exact, const Scene& s, const std::string& what,
                          std::size_t max_pairs = 4000) {
  std::size_t pairs = 0;
  for (std::size_t r = 0; r < s.rays.size(); ++r) {
    const std::string at = what + " ray " + std::to_string(r);
    expect_same(exact.trace(s.rays[r]), exact.trace_unfiltered(s.rays[r]), at);
    for (std::size_t i = 0; i < s.objects.size() && pairs < max_pairs; ++i, ++pairs)
      expect_same(exact.object(i, s.rays[r]), exact.object_unfiltered(i, s.rays[r]),
                  at + " object " + std::to_string(i));
    if (::testing::Test::HasFailure()) return;  // one ray's report is enough
  }
}

// Every pair's rejection (ExactReference::rejection) against the unfiltered evaluation: a rejected
// pair is neither crossed nor inside, and its margin bound, where it holds, is at most the exact
// margin. Returns how many pairs were rejected, how many had a holding bound, and how many of
// those bounds came within 1e-9 of the margin (a bound that much too tight would fail there).
struct RejectionTally {
  std::size_t rejected = 0, bounded = 0, tight = 0;
};

RejectionTally expect_rejections_sound(const ExactReference& exact, const Scene& s,
                                       const std::string& what) {
  RejectionTally n;
  for (std::size_t r = 0; r < s.rays.size(); ++r)
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const ExactReference::Rejection rej = exact.rejection(i, s.rays[r]);
      if (!rej.rejected) continue;
      ++n.rejected;
      const ExactCrossing want = exact.object_unfiltered(i, s.rays[r]);
      SCOPED_TRACE(what + " ray " + std::to_string(r) + " object " + std::to_string(i));
      EXPECT_FALSE(want.cross);
      EXPECT_FALSE(want.inside);
      EXPECT_GE(rej.margin_lo, 0.0);
      if (!rej.margin_holds) continue;
      ++n.bounded;
      EXPECT_LE(rej.margin_lo, want.margin) << "margin bound above the margin";
      if (rej.margin_lo >= want.margin * (1.0 - 1e-9)) ++n.tight;
      if (::testing::Test::HasFailure()) return n;
    }
  return n;
}

// Both references: the ROM's sin/cos taken exactly, and high-precision ones.
void expect_filter_agrees(const Scene& s, const std::string& what) {
  expect_filter_agrees(ExactReference(s, rom_lookups(s, SinCosRom{RomConfig{}})), s,
                       what + " (ROM sin/cos)");
  expect_filter_agrees(ExactReference(s), s, what + " (exact sin/cos)");
}

Face face(glm::dvec3 n, glm::dvec3 p0) {
  Face f;
  f.normal = n;
  f.p0 = p0;
  f.d = plane_offset(n, p0);
  return f;
}

// An axis-aligned box [-a, a]^3 (faces +z, -z, +x, -x, +y, -y) scaled by `scale`.
Prototype box(double a) {
  Prototype p;
  p.name = "box";
  p.faces = {face({0, 0, 1}, {0, 0, a}), face({0, 0, -1}, {0, 0, -a}),
             face({1, 0, 0}, {a, 0, 0}), face({-1, 0, 0}, {-a, 0, 0}),
             face({0, 1, 0}, {0, a, 0}), face({0, -1, 0}, {0, -a, 0})};
  return p;
}

// A convex polyhedron: planes tangent to a sphere of radius `r` at random points, and a box
// around it so that it is bounded.
Prototype random_polyhedron(std::mt19937_64& rng, double r, int planes) {
  std::normal_distribution<double> g(0.0, 1.0);
  Prototype p = box(1.5 * r);
  p.name = "poly";
  for (int k = 0; k < planes; ++k) {
    glm::dvec3 n{g(rng), g(rng), g(rng)};
    n /= std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    p.faces.push_back(face(n, n * r));
  }
  return p;
}

// Random objects and rays aimed near them, all coordinates times `scale`.
Scene random_scene(std::uint64_t seed, double scale, int objects, int rays) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-180, 180), pos(-4, 4), far(-15, 15);
  Scene s;
  s.prototypes.push_back(random_polyhedron(rng, scale, 10));
  s.prototypes.push_back(random_polyhedron(rng, 0.5 * scale, 20));
  s.prototypes.push_back(box(scale));
  for (int i = 0; i < objects; ++i) {
    Object o;
    o.prototype = static_cast<std::uint32_t>(i % 3);
    o.position = glm::dvec3{pos(rng), pos(rng), pos(rng)} * scale;
    o.angles_deg = {angle(rng), angle(rng), angle(rng)};
    s.objects.push_back(o);
  }
  for (int k = 0; k < rays; ++k) {
    Ray r;
    r.origin = glm::dvec3{far(rng), far(rng), far(rng)} * scale;
    const Object& target = s.objects[static_cast<std::size_t>(k) % s.objects.size()];
    r.direction =
        target.position + glm::dvec3{pos(rng), pos(rng), pos(rng)} * (0.2 * scale) - r.origin;
    if (k % 5 == 0) r.origin = target.position;  // some rays start inside
    s.rays.push_back(r);
  }
  return s;
}

TEST(ExactFilter, AgreesWithTheUnfilteredEvaluationOnRandomScenes) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    expect_filter_agrees(random_scene(seed, 1.0, 12, 30), "seed " + std::to_string(seed));
}

TEST(ExactFilter, AgreesOnHugeAndTinyCoordinates) {
  // 1e150: products of coordinates still fit; 1e300: they overflow the doubles, which the
  // filter must notice and leave to exact arithmetic. 1e-300: subnormal products.
  for (double scale : {1e150, 1e300, 1e-150, 1e-300})
    expect_filter_agrees(random_scene(7, scale, 6, 15), "scale " + std::to_string(scale));
}

TEST(ExactFilter, AgreesWhereTExceedsTheDoubles) {
  // Normals and direction of 2^-399, planes 2^799 away: every input is within the fast
  // bound's range (2^-400 to 2^400), but t = -dev / div is about 2^1197, beyond the doubles.
  Prototype huge;
  huge.name = "huge";
  const double s = 0x1p-399, far = 0x1p799;
  huge.faces = {face({0, 0, s}, {0, 0, far}), face({0, 0, -s}, {0, 0, -far}),
                face({s, 0, 0}, {far, 0, 0}), face({-s, 0, 0}, {-far, 0, 0}),
                face({0, s, 0}, {0, far, 0}), face({0, -s, 0}, {0, -far, 0})};
  Scene sc;
  sc.prototypes.push_back(huge);
  sc.objects.push_back(Object{0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}});
  sc.objects.push_back(Object{0, {0.0, 0.0, 0.0}, {10.0, 20.0, 30.0}});
  sc.rays.push_back(Ray{{0.0, 0.0, 0.0}, {2.0 * s, 1.5 * s, 1.25 * s}});
  sc.rays.push_back(Ray{{-0x1p300, 0.0, 0.0}, {2.0 * s, 1.5 * s, 1.25 * s}});
  expect_filter_agrees(sc, "t beyond the doubles");
}

// Unrotated boxes on an integer grid and rays with small integer coordinates: exact ties
// between objects (shared faces), between faces (edges, vertices), rays in face planes and
// along edges, t_in = t_out (grazing), origins on faces.
TEST(ExactFilter, AgreesOnExactTiesAndRaysInFacePlanes) {
  Scene s;
  s.prototypes.push_back(box(1.0));
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y) {
      Object o;
      o.position = {2.0 * x, 2.0 * y, 0.0};
      o.angles_deg = {90.0 * ((x + y + 2) % 4), 0.0, 180.0 * (x & 1)};
      s.objects.push_back(o);
    }
  for (int ox = -5; ox <= 5; ox += 2)
    for (int oy = -3; oy <= 3; ++oy)
      for (const glm::dvec3& dir :
           {glm::dvec3{1, 0, 0}, glm::dvec3{1, 1, 0}, glm::dvec3{1, 1, 1}, glm::dvec3{0, 1, 0},
            glm::dvec3{2, 1, -1}, glm::dvec3{1, 0, -1}})
        s.rays.push_back(Ray{{ox, oy, 1.0}, dir});  // z = 1: the boxes' top plane
  for (int k = -2; k <= 2; ++k) s.rays.push_back(Ray{{-6, 1.0 * k, 0.5}, {1, 0, 0}});
  expect_filter_agrees(s, "grid");
}

TEST(ExactFilter, AgreesOnTheStabilityCatalogue) {
  const std::vector<StabilityCase> cases =
      load_stability_catalogue(tb::source_path("scenes/stiff/cases.yaml"));
  ASSERT_FALSE(cases.empty());
  for (const StabilityCase& c : cases) {
    const Scene s = load_scene(c.scene_file);
    const SinCosRom rom(c.rom ? *c.rom : RomConfig{});
    expect_filter_agrees(ExactReference(s, rom_lookups(s, rom)), s, c.name + " (ROM sin/cos)");
    expect_filter_agrees(ExactReference(s), s, c.name + " (exact sin/cos)");
  }
}

TEST(ExactFilter, AgreesOnAnImportedModel) {
  // The convex hulls of glTF's 2CylinderEngine parts (docs/import.md), an 8 x 8 camera: the
  // unfiltered evaluation takes a few seconds here.
  const std::string model =
      "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
  if (!std::filesystem::exists(model)) GTEST_SKIP() << model << " is not installed";
  ImportOptions options;
  options.model_path = model;
  options.camera_width = options.camera_height = 8;
  // Through the scene file, as `raycross import` writes it and `raycross run` reads it.
  const Scene s = load_scene_text(scene_yaml(import_model(options).scene, ""), "engine.yaml");
  ASSERT_GT(s.objects.size(), 10u);
  const std::vector<PoseSinCos> lookups = rom_lookups(s, SinCosRom{RomConfig{}});
  const ExactReference exact(s, lookups);
  double filtered = 0.0, unfiltered = 0.0;  // seconds
  for (std::size_t r = 0; r < s.rays.size(); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const ExactNearestHit got = exact.trace(s.rays[r]);
    const auto t1 = std::chrono::steady_clock::now();
    const ExactNearestHit want = exact.trace_unfiltered(s.rays[r]);
    const auto t2 = std::chrono::steady_clock::now();
    filtered += std::chrono::duration<double>(t1 - t0).count();
    unfiltered += std::chrono::duration<double>(t2 - t1).count();
    expect_same(got, want, "2CylinderEngine ray " + std::to_string(r));
  }
  // Most pairs are settled in doubles: no fallback here, and few faces are evaluated exactly
  // (the values the results carry need about two per reported object).
  const ExactReference::FilterCounts n = exact.filter_counts();
  std::size_t faces = 0;
  for (const Object& o : s.objects) faces += s.prototypes[o.prototype].faces.size();
  // Printed, not asserted: speed is for benchmarks, not for unit tests on a shared machine.
  std::printf(
      "2CylinderEngine, %zu rays: %llu pairs (%llu on bounding faces), %llu fallbacks, %llu of "
      "%zu faces exact; filtered %.1f ms, unfiltered %.1f ms\n",
      s.rays.size(), static_cast<unsigned long long>(n.pairs),
      static_cast<unsigned long long>(n.rejected), static_cast<unsigned long long>(n.fallbacks),
      static_cast<unsigned long long>(n.exact_faces), faces * s.rays.size(), 1e3 * filtered,
      1e3 * unfiltered);
  EXPECT_LT(n.fallbacks, n.pairs / 10);
  EXPECT_LT(n.exact_faces, n.pairs);
  // The per-object entry point too, on a few pairs (a reference of its own: its counts are
  // the trace's above).
  Scene two = s;
  two.rays.resize(2);
  expect_filter_agrees(ExactReference(two, lookups), two, "2CylinderEngine objects", 230);
}

TEST(ExactFilter, DecidesAGenericCaseWithoutFallingBack) {
  // A rotated box, rays from outside in general directions: no bound is close to a decision.
  Scene s;
  s.prototypes.push_back(box(1.0));
  s.objects.push_back(Object{0, {0.25, 0.5, 0.3}, {33.0, -21.0, 12.0}});
  s.objects.push_back(Object{0, {4.0, 1.0, 0.5}, {-71.0, 40.0, 5.0}});
  s.rays.push_back(Ray{{-10.0, 0.3, 0.2}, {1.0, 0.02, 0.01}});  // hits object 0
  s.rays.push_back(Ray{{-10.0, 7.0, 3.0}, {1.0, 0.05, -0.3}});  // misses both
  const ExactReference exact(s, rom_lookups(s, SinCosRom{RomConfig{}}));
  const ExactNearestHit hit = exact.trace(s.rays[0]);
  const ExactNearestHit miss = exact.trace(s.rays[1]);
  EXPECT_TRUE(hit.hit);
  EXPECT_FALSE(miss.hit);
  const ExactReference::FilterCounts n = exact.filter_counts();
  EXPECT_EQ(n.pairs, 4u);
  EXPECT_EQ(n.fallbacks, 0u);
  // The exact work left: the values the results carry (the hit's t0 and the margins), a few
  // faces, not every face of every pair.
  EXPECT_GT(n.exact_faces, 0u);
  EXPECT_LE(n.exact_faces, 6u);
  expect_same(hit, exact.trace_unfiltered(s.rays[0]), "hit");
  expect_same(miss, exact.trace_unfiltered(s.rays[1]), "miss");
}

TEST(ExactFilter, FallsBackWhereTheBoundsCannotDecide) {
  // An unrotated box and a ray along x: four faces have div exactly 0, which no interval
  // around a double can tell from a tiny div of either sign. Two boxes that share a face and
  // a ray through both: their t's overlap in every bound (an exact tie needs the exact test).
  Scene s;
  s.prototypes.push_back(box(1.0));
  s.objects.push_back(Object{0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}});
  s.objects.push_back(Object{0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}});
  s.rays.push_back(Ray{{-5.0, 0.5, 0.25}, {1.0, 0.0, 0.0}});
  const ExactReference exact(s, rom_lookups(s, SinCosRom{RomConfig{}}));
  const ExactNearestHit e = exact.trace(s.rays[0]);
  EXPECT_TRUE(e.hit);
  EXPECT_EQ(e.object, 0);
  EXPECT_TRUE(e.object_tie);  // found by the exact comparison
  EXPECT_EQ(e.face, 3);       // the -x face
  const ExactReference::FilterCounts n = exact.filter_counts();
  EXPECT_GE(n.fallbacks, 2u * 4u + 1u);  // 4 parallel faces per object, the object tie
  expect_same(e, exact.trace_unfiltered(s.rays[0]), "tie");
}

// A box [-a, a]^3 with its eight corners cut by planes through (+-c, +-c, +-c) (c < a, the
// cut at distance 3c / sqrt(3) from the centre): 14 faces, fewer than the filter's 24 bounding
// directions, so that most or all of them bound it and its margin bounds are tight.
Prototype cut_box(double a, double c) {
  Prototype p = box(a);
  p.name = "cut box";
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1})
        p.faces.push_back(face({1.0 * sx, 1.0 * sy, 1.0 * sz}, {sx * c, sy * c, sz * c}));
  return p;
}

// Rays grazing cut boxes: through their vertices and along their edges exactly (t_in = t_out),
// and offset from them by 1 ulp to 1e-3 to either side (crossed and missed), and rays leaving
// from those points (t_out = 0 or nearly), unrotated (exact data) and rotated (inexact: the
// total reference's sin/cos); missed by a hair, the rejection's margin bound comes within a few
// ulps of the exact margin.
Scene grazing_scene() {
  Scene s;
  s.prototypes.push_back(cut_box(1.0, 2.0 / 3.0));  // corner cuts through (1, 1, 0) and its kin
  s.prototypes.push_back(random_polyhedron(*std::make_unique<std::mt19937_64>(5), 1.0, 40));
  const glm::dvec3 angles[] = {
      {0.0, 0.0, 0.0}, {90.0, 0.0, 180.0}, {1e-7, -2e-7, 3e-7}, {33.0, -21.0, 12.0}};
  for (int i = 0; i < 8; ++i) {
    Object o;
    o.prototype = static_cast<std::uint32_t>(i % 2 == 0 ? 0 : (i % 4 == 1 ? 1 : 0));
    o.position = {4.0 * (i % 4), 5.0 * (i / 4), 0.0};
    o.angles_deg = angles[static_cast<std::size_t>(i / 2)];
    s.objects.push_back(o);
  }
  // Boundary points of the unrotated cut box at the origin, in its own coordinates: a vertex
  // of a corner cut (1, 1, 0), the middle of an edge between the +x face and a cut (1, 0.5,
  // 0.5), and a face's centre; rays through them (shifted to each object) from four sides.
  const glm::dvec3 boundary[] = {
      {1.0, 1.0, 0.0}, {1.0, 0.5, 0.5}, {1.0, 0.0, 0.0}, {1.0, 1.0 / 3.0, 2.0 / 3.0}};
  const glm::dvec3 directions[] = {
      {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, {0.0, 1.0, -1.0}, {-1.0, 1.0, 0.25}};
  const double offsets[] = {0.0, 0x1p-52, -0x1p-52, 1e-12, -1e-12, 1e-6, -1e-6, 1e-3, -1e-3};
  for (const Object& o : s.objects)
    for (const glm::dvec3& b : boundary)
      for (const glm::dvec3& d : directions)
        for (double off : offsets) {
          const glm::dvec3 through = o.position + b + glm::dvec3{off, 0.5 * off, 0.0};
          s.rays.push_back(Ray{through - 7.0 * d, d});
          s.rays.push_back(Ray{through, glm::dvec3{1.0, 0.0, 0.0} - 0.5 * d});  // leaving, t ~ 0
        }
  return s;
}

TEST(ExactFilter, RejectsSoundlyAndTraceAgreesOnGrazingRays) {
  const Scene s = grazing_scene();
  for (int total = 0; total < 2; ++total) {
    const std::string what = total ? "grazing (exact sin/cos)" : "grazing (ROM sin/cos)";
    const ExactReference exact =
        total ? ExactReference(s) : ExactReference(s, rom_lookups(s, SinCosRom{RomConfig{}}));
    const RejectionTally n = expect_rejections_sound(exact, s, what);
    // The case the bound exists for, and near the boundary: enough rejections with a bound to
    // mean something, and bounds close enough to the margin that one too tight would show.
    EXPECT_GT(n.rejected, s.rays.size());
    EXPECT_GT(n.bounded, n.rejected / 2);
    EXPECT_GT(n.tight, 10u) << what;
    expect_filter_agrees(exact, s, what, 2000);
    EXPECT_GT(exact.filter_counts().rejected, 0u);
  }
}

TEST(ExactFilter, RejectsSoundlyOnStiffObjects) {
  // A slab 1e-9 thick between nearly parallel faces (the normals 1e-9 apart), needles, boxes
  // scaled to 1e-150 and 1e150 (beyond the fast bounds' range: no rejection there), rays almost
  // parallel to a face (t's near 1e15) and in a face's plane (div exactly 0).
  Scene s;
  Prototype slab = cut_box(1.0, 0.9);
  slab.name = "slab";
  slab.faces[0] = face({0.0, 1e-9, 1.0}, {0.0, 0.0, 5e-10});
  slab.faces[1] = face({0.0, 0.0, -1.0}, {0.0, 0.0, -5e-10});
  s.prototypes.push_back(slab);
  Prototype needle = cut_box(1.0, 0.999999);
  needle.name = "needle";
  for (Face& f : needle.faces) f.p0 *= glm::dvec3{1e-6, 1e-6, 1.0};
  for (Face& f : needle.faces) f.d = plane_offset(f.normal, f.p0);
  s.prototypes.push_back(needle);
  for (double scale : {1e-150, 1e150}) {
    Prototype p = cut_box(scale, 0.7 * scale);
    s.prototypes.push_back(p);
  }
  s.objects = {
      Object{0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}, Object{0, {3.0, 0.0, 0.0}, {1e-9, 0.0, 0.0}},
      Object{1, {0.0, 3.0, 0.0}, {0.0, 45.0, 0.0}}, Object{2, {0.0, 0.0, 0.0}, {10.0, 0.0, 0.0}},
      Object{3, {0.0, 0.0, 3e150}, {0.0, 20.0, 0.0}}};
  for (double z : {0.0, 5e-10, -5e-10, 1e-9, 1e-15, 2e-6, -2e-6})
    for (const glm::dvec3& d : {glm::dvec3{1.0, 0.0, 0.0}, glm::dvec3{1.0, 0.0, 1e-15},
                                glm::dvec3{1.0, 1e-12, -1e-16}, glm::dvec3{0.0, 1.0, 1e-9}})
      s.rays.push_back(Ray{{-5.0, 0.25, z}, d});
  s.rays.push_back(Ray{{0.0, -5.0, 0.0}, {0.0, 1.0, 0.0}});
  s.rays.push_back(Ray{{-1e150, 0.0, 3e150}, {1.0, 0.0, 0.0}});
  s.rays.push_back(Ray{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}});  // from inside the slab
  const ExactReference rom(s, rom_lookups(s, SinCosRom{RomConfig{}}));
  const ExactReference total(s);
  EXPECT_GT(expect_rejections_sound(rom, s, "stiff (ROM sin/cos)").rejected, 0u);
  EXPECT_GT(expect_rejections_sound(total, s, "stiff (exact sin/cos)").rejected, 0u);
  expect_filter_agrees(s, "stiff");
}

TEST(ExactFilter, TraceDecidesRejectedObjectsWhoseTsOverflow) {
  // An object whose bounding faces reject a missed ray with a margin bound well clear of the
  // other objects' margins, but with one face outside them whose t overflows the doubles:
  // normal 2^-399 (1 + 2^-52, 1, 0) with its plane 2^799 away, the ray's direction 2^-399 (1 -
  // 2^-52, -1, 0.75), so div = -2^-902 exactly and t = 2^1302 (every value within the fast
  // bounds' range, 2^-400 to 2^400). Its t_in rounds to infinity and
  // its margin to 0, which is the ray's: the trace must decide it although its bound clears.
  const double s = 0x1p-399;
  Prototype p = box(1.0);
  p.name = "box with a far face";
  // Far faces that cut nothing, the first in the direction of the overflowing one (the bounding
  // faces keep the first of equal directions, so that one is never among them).
  p.faces.push_back(face({1.0 + 0x1p-52, 1.0, 0.0}, {100.0, 100.0, 0.0}));
  for (const glm::dvec3& n : {glm::dvec3{1, -1, 0}, glm::dvec3{-1, 1, 0}, glm::dvec3{-1, -1, 0},
                              glm::dvec3{1, 0, 1}, glm::dvec3{0, 1, -1}, glm::dvec3{-1, 0, -1}})
    p.faces.push_back(face(n, 100.0 * n));
  p.faces.push_back(face({s * (1.0 + 0x1p-52), s, 0.0}, {0.0, -0x1p799, 0.0}));
  Scene sc;
  sc.prototypes = {p, box(1.0)};
  sc.objects = {Object{0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}},
                Object{1, {20.0, -19.5, 17.3}, {0.0, 0.0, 0.0}}};  // missed by a hair
  const glm::dvec3 direction = s * glm::dvec3{1.0 - 0x1p-52, -1.0, 0.75};
  sc.rays = {Ray{{-5.0, 6.0, 0.0}, direction}};
  for (int total = 0; total < 2; ++total) {
    const ExactReference exact =
        total ? ExactReference(sc) : ExactReference(sc, rom_lookups(sc, SinCosRom{RomConfig{}}));
    const ExactCrossing far = exact.object_unfiltered(0, sc.rays[0]);
    const ExactCrossing near = exact.object_unfiltered(1, sc.rays[0]);
    ASSERT_FALSE(far.cross);
    ASSERT_FALSE(near.cross);
    EXPECT_EQ(far.t_in, std::numeric_limits<double>::infinity());  // the case meant
    const ExactReference::Rejection rej = exact.rejection(0, sc.rays[0]);
    EXPECT_TRUE(rej.rejected);
    EXPECT_FALSE(rej.margin_holds);
    EXPECT_GT(rej.margin_lo, near.margin);  // a bound that would clear, were it trusted
    const ExactNearestHit got = exact.trace(sc.rays[0]);
    expect_same(got, exact.trace_unfiltered(sc.rays[0]), total ? "exact sin/cos" : "ROM sin/cos");
    EXPECT_EQ(got.margin, far.margin);
  }
}

}  // namespace
}  // namespace raycross
