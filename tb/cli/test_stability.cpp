// The stiff and extreme cases (scenes/stiff/cases.yaml) in every format: fp64 passes every
// case, each reduced format fails only where its error bound says it may; the properties some
// cases exist for; rejections at load; the `raycross stability` command.
#include <gtest/gtest.h>

#include <cmath>

#include "cli/stability.h"
#include "common/cli_util.h"
#include "input/scene.h"
#include "memory/record_layout.h"
#include "reference/error_metrics.h"
#include "reference/exact_reference.h"
#include "reference/reference.h"
#include "util/input_error.h"

namespace raycross {
namespace {

using tb::source_path;

const std::vector<StabilityCase>& catalogue() {
  static const std::vector<StabilityCase> cases =
      load_stability_catalogue(source_path("scenes/stiff/cases.yaml"));
  return cases;
}

class StiffCase : public ::testing::TestWithParam<std::size_t> {};

TEST_P(StiffCase, Fp64PassesAndReducedFormatsFailOnlyWhereAllowed) {
  const StabilityCase& c = catalogue().at(GetParam());
  SCOPED_TRACE(c.name);
  for (const StabilityDatapath& row : stability_rows()) {
    const StabilityOutcome o = run_stability_case(c, row);
    SCOPED_TRACE(o.format);
    if (o.format == "fp64") {
      EXPECT_TRUE(o.pass) << o.first_failure;
    } else if (!o.pass) {
      EXPECT_TRUE(o.allowed) << o.first_failure;
    }
  }
}

std::string case_name(const ::testing::TestParamInfo<std::size_t>& info) {
  return catalogue().at(info.param).name;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, StiffCase, ::testing::Range<std::size_t>(0, 20), case_name);

TEST(StiffCatalogue, CoversTheListedCases) {
  ASSERT_EQ(catalogue().size(), 20u);
  for (const char* name :
       {"axis_div0",     "in_face_plane",   "along_edge",     "through_vertex",
        "grazing_edge",  "origin_on_face",  "origin_inside",  "behind",
        "negative_zero", "nearly_parallel", "far_face_on",    "far_oblique",
        "thin_slabs",    "gimbal_lock",     "angle_wrap",     "shared_face",
        "equal_t",       "log_coordinates", "fixed_overflow", "interpolated_rom"}) {
    bool found = false;
    for (const StabilityCase& c : catalogue()) found = found || c.name == name;
    EXPECT_TRUE(found) << name;
  }
}

// A format's failures must be explained: an allowance that the case does not need is kept
// honest by the reverse check, every allowed format does fail somewhere in the catalogue.
TEST(StiffCatalogue, EveryAllowanceIsNeeded) {
  for (const StabilityCase& c : catalogue())
    for (const StabilityDatapath& row : stability_rows()) {
      const StabilityOutcome o = run_stability_case(c, row);
      if (o.allowed) {
        EXPECT_FALSE(o.pass) << c.name << " " << o.format << " passes: drop it";
      }
    }
}

NearestHit trace(const Scene& s, const NumberFormat& f, std::size_t ray) {
  const SinCosRom rom(RomConfig{});
  return trace_in_datapath(uniform_datapath(f), s, rom_lookups(s, rom), s.rays[ray]);
}

TEST(StiffProperties, NoRayPassesBetweenObjectsSharingAFace) {
  const Scene s = load_scene(source_path("scenes/stiff/shared_face.yaml"));
  for (const NumberFormat& f : stability_formats())
    for (std::size_t r = 0; r < s.rays.size(); ++r)
      EXPECT_TRUE(trace(s, f, r).hit) << f.name() << " ray " << r;
}

// Rays 2k and 2k + 1 see equivalent poses of the same box from the same relative place.
void expect_equivalent_pairs(const char* scene_file, std::size_t stride) {
  const Scene s = load_scene(source_path(scene_file));
  for (std::size_t r = 0; r + stride < s.rays.size(); r += stride + (stride == 1 ? 1 : 0)) {
    const NearestHit a = trace(s, NumberFormat::fp64(), r);
    const NearestHit b = trace(s, NumberFormat::fp64(), r + stride);
    ASSERT_TRUE(a.hit && b.hit) << r;
    EXPECT_EQ(a.face, b.face) << r;
    EXPECT_NEAR(a.t, b.t, 1e-12 * std::fabs(a.t)) << r;
  }
}

TEST(StiffProperties, GimbalLockedTriplesGiveTheSameResult) {
  expect_equivalent_pairs("scenes/stiff/gimbal_lock.yaml", 1);
}

TEST(StiffProperties, WrappedAnglesGiveTheSameResult) {
  const Scene s = load_scene(source_path("scenes/stiff/angle_wrap.yaml"));
  // 0 = 360 = 720 and -180 = 180: the matrices are the same bits, so are the results.
  const NearestHit a = trace(s, NumberFormat::fp64(), 0), b = trace(s, NumberFormat::fp64(), 1);
  const NearestHit c = trace(s, NumberFormat::fp64(), 2), d = trace(s, NumberFormat::fp64(), 3);
  ASSERT_TRUE(a.hit && c.hit);
  EXPECT_EQ(a.face, b.face);
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(c.face, d.face);
  EXPECT_EQ(c.t, d.t);
}

// The interpolated ROM's case does what it is for: its matrices are measurably not rotations,
// the datapath matches the exact reference on those matrices (the catalogue test), and against
// exact sin/cos the same fp64 datapath is off by the ROM's pose error, far beyond rounding.
TEST(StiffProperties, AnInterpolatedRomGivesNonOrthogonalMatrices) {
  const StabilityCase* rom_case = nullptr;
  for (const StabilityCase& c : catalogue())
    if (c.name == "interpolated_rom") rom_case = &c;
  ASSERT_NE(rom_case, nullptr);
  ASSERT_TRUE(rom_case->rom.has_value());
  EXPECT_TRUE(rom_case->rom->linear);
  const Scene s = load_scene(rom_case->scene_file);
  const SinCosRom rom(*rom_case->rom);
  const std::vector<PoseSinCos> poses = rom_lookups(s, rom);
  double worst = 0.0;
  for (const PoseSinCos& p : poses) {
    const RotationMatrix d = mtr2_matrix(p);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        worst = std::max(worst, std::fabs(glm::dot(d.row[i], d.row[j]) - (i == j ? 1.0 : 0.0)));
  }
  // Linear interpolation's chord error over a 5.625-degree step: (2 pi / 64)^2 / 8 = 1.2e-3.
  EXPECT_GT(worst, 1e-4);
  EXPECT_LT(worst, 1e-2);
  const ExactReference exact_sincos(s);
  ErrorMetrics total(NumberFormat::fp64());
  for (const Ray& ray : s.rays)
    total.add(trace_in_datapath(Stages<Fp64Arith>{}, s, poses, ray), exact_sincos.trace(ray));
  ASSERT_GT(total.t_compared(), 5u);
  EXPECT_GT(total.t_rel_max(), 1e-5);
  const StabilityOutcome fp64 = run_stability_case(*rom_case, NumberFormat::fp64());
  EXPECT_TRUE(fp64.pass) << fp64.first_failure;
  EXPECT_LT(fp64.worst, 0.1);  // against the ROM's own values: a few roundings
}

TEST(StiffProperties, EqualTGoesToTheLowestIndex) {
  const Scene s = load_scene(source_path("scenes/stiff/equal_t.yaml"));
  for (const NumberFormat& f : stability_formats()) {
    const NearestHit h = trace(s, f, 0);
    EXPECT_EQ(h.object, 0) << f.name();
    EXPECT_EQ(h.hits, 3u) << f.name();
  }
}

TEST(StiffRejections, ZeroDirectionsNaNAndInfinityAreRejectedAtLoad) {
  const std::string head = "objects:\n  - {prototype: faces6, position: [0, 0, 5]}\nrays:\n";
  for (const char* ray : {"  - {origin: [0, 0, 0], direction: [0, 0, 0]}\n",
                          "  - {origin: [.nan, 0, 0], direction: [0, 0, 1]}\n",
                          "  - {origin: [0, 0, 0], direction: [0, .inf, 1]}\n",
                          "  - {origin: [0, 0, -.inf], direction: [0, 0, 1]}\n"}) {
    SCOPED_TRACE(ray);
    try {
      load_scene_text(head + ray, "s.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 4);
    }
  }
}

TEST(StabilityCommand, PrintsTheTableAndPassesOnTheShippedCatalogue) {
  tb::TempDir tmp;
  const tb::Outcome o =
      tb::run_raycross({"stability", "--catalogue", source_path("scenes/stiff/cases.yaml"), "--out",
                        (tmp / "stability.csv").string()},
                       tmp);
  EXPECT_EQ(o.status, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("20 cases x 5 formats and 3 record formats: 0 unexpected failures"),
            std::string::npos)
      << o.out;
  EXPECT_NE(o.out.find("thin_slabs            fp32      4     fail (allowed)"), std::string::npos)
      << o.out;
  const std::string csv = tb::slurp(tmp / "stability.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 20 * 8);
}

// A configured datapath as one more column: its bound and its allowances come from its least
// precise stage, and a configured uniform format gives that format's column exactly.
TEST(StabilityConfig, TheWeakestStageSetsTheBoundAndTheAllowances) {
  Config c;
  c.set_format(NumberFormat::fp32());
  c.stages[index(Stage::divider)].format = NumberFormat::bf16();
  c.stages[index(Stage::plane)].format = NumberFormat::fixed(20, 24);
  const StabilityDatapath d = stability_datapath(c);
  EXPECT_EQ(d.weakest, "bf16");
  EXPECT_EQ(d.unit, std::ldexp(1.0, -8));
  EXPECT_EQ(d.name, c.format_name());
  c.set_format(NumberFormat::fp64());
  EXPECT_EQ(stability_datapath(c).weakest, "fp64");

  for (const StabilityCase& k : catalogue()) {
    SCOPED_TRACE(k.name);
    Config fp16;
    fp16.set_format(NumberFormat::fp16());
    const StabilityOutcome a = run_stability_case(k, stability_datapath(fp16));
    const StabilityOutcome b = run_stability_case(k, NumberFormat::fp16());
    EXPECT_EQ(a.pass, b.pass);
    EXPECT_EQ(a.allowed, b.allowed);
    EXPECT_EQ(a.failed_rays, b.failed_rays);
    EXPECT_EQ(a.worst, b.worst);
    // fp64 throughout passes every case, whatever the divider stage is written as.
    Config wide;
    wide.stages[index(Stage::divider)].format = NumberFormat::fp64();
    EXPECT_TRUE(run_stability_case(k, stability_datapath(wide)).pass);
  }
}

// The storage rows: the fp64 datapath on records rounded to the storage format, against the
// exact reference on the scene as written.
TEST(StabilityRecords, TheRowsAreNamedByTheStorageFormatAndRunTheFp64Datapath) {
  const std::vector<StabilityDatapath> rows = stability_rows();
  ASSERT_EQ(rows.size(), stability_formats().size() + 3);
  for (FormatKind r : stability_record_formats()) {
    const StabilityDatapath d = stability_records(r);
    EXPECT_EQ(d.records, r);
    EXPECT_EQ(d.weakest, "fp64");
    EXPECT_EQ(d.unit, std::ldexp(1.0, -53));
  }
  EXPECT_EQ(stability_records_name(FormatKind::fp16), "rec-fp16");
  EXPECT_EQ(rows.back().name, "rec-bf16");
}

// An object far from the origin, a ray close to it: storing P.z = 1000.03 in fp32 moves the
// object by 2.9e-5 along the ray, which a bound relative to t ~ 2 (64 u (|t| + 1) = 1.1e-5)
// would not allow and the bound relative to |P| (64 u |P| = 3.8e-3) does.
TEST(StabilityRecords, TheBoundScalesWithThePositionNotWithT) {
  tb::TempDir tmp;
  tb::write_file(tmp / "far.yaml",
                 "objects:\n  - {prototype: faces6, position: [0.1, 0.2, 1000.03]}\n"
                 "rays:\n  - {origin: [0.1, 0.2, 997.03], direction: [0, 0, 1]}\n");
  tb::write_file(tmp / "cases.yaml", "cases:\n  - {name: far, scene: far.yaml, what: far}\n");
  const StabilityCase c = load_stability_catalogue((tmp / "cases.yaml").string()).at(0);
  const StabilityOutcome fp32 = run_stability_case(c, stability_records(FormatKind::fp32));
  EXPECT_TRUE(fp32.pass) << fp32.first_failure;
  EXPECT_GT(fp32.worst, 0.0);  // the rounding shows
  const Scene s = load_scene(c.scene_file);
  const ExactNearestHit want = ExactReference(s).trace(s.rays[0]);
  Config storage;
  storage.memory.record_format = FormatKind::fp32;
  const Scene stored = stored_scene(s, storage);
  const NearestHit got = trace(stored, NumberFormat::fp64(), 0);
  ASSERT_TRUE(got.hit && want.hit);
  const double err = std::fabs(got.t - want.t);
  EXPECT_GT(err, 64.0 * std::ldexp(1.0, -24) * (std::fabs(want.t) + 1.0));
  // In fp64 records nothing moves.
  EXPECT_TRUE(run_stability_case(c, stability_records(FormatKind::fp64)).pass);
  EXPECT_EQ(run_stability_case(c, stability_records(FormatKind::fp64)).worst,
            run_stability_case(c, NumberFormat::fp64()).worst);
}

// A configured fp64 datapath on fp16 records in owned geometry is the rec-fp16 row; on a
// reduced datapath it may fail where the case allows either the stage's format or the storage.
TEST(StabilityRecords, AConfiguredRecordFormatRunsOnStoredRecords) {
  Config c;
  c.memory.record_format = FormatKind::fp16;
  c.memory.geometry = GeometryMode::owned;
  for (const StabilityCase& k : catalogue()) {
    SCOPED_TRACE(k.name);
    const StabilityOutcome a = run_stability_case(k, stability_datapath(c));
    const StabilityOutcome b = run_stability_case(k, stability_records(FormatKind::fp16));
    EXPECT_EQ(a.pass, b.pass);
    EXPECT_EQ(a.allowed, b.allowed);
    EXPECT_EQ(a.failed_rays, b.failed_rays);
    EXPECT_EQ(a.worst, b.worst);
  }
  Config mixed;
  mixed.set_format(NumberFormat::fp32());
  mixed.memory.record_format = FormatKind::fp16;
  for (const StabilityCase& k : catalogue()) {
    const StabilityOutcome o = run_stability_case(k, stability_datapath(mixed));
    const bool allows_fp32 = std::count(k.may_fail.begin(), k.may_fail.end(), "fp32") > 0;
    const bool allows_rec = std::count(k.may_fail.begin(), k.may_fail.end(), "rec-fp16") > 0;
    EXPECT_EQ(o.allowed, allows_fp32 || allows_rec) << k.name;
  }
  tb::TempDir tmp;
  const tb::Outcome o =
      tb::run_raycross({"stability", "--catalogue", source_path("scenes/stiff/cases.yaml"),
                        "--config", source_path("configs/default.yaml"), "--set",
                        "memory.record_format=fp16", "--set", "memory.geometry=owned"},
                       tmp);
  EXPECT_EQ(o.status, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("(bound from its fp64 stage, on records stored as rec-fp16)"),
            std::string::npos)
      << o.out;
}

TEST(StabilityCommand, RunsTheConfiguredDatapathToo) {
  tb::TempDir tmp;
  const tb::Outcome o = tb::run_raycross(
      {"stability", "--catalogue", source_path("scenes/stiff/cases.yaml"), "--config",
       source_path("configs/default.yaml"), "--set", "arith.format=fp32", "--set",
       "arith.stages.divider.format=fp16", "--out", (tmp / "stability.csv").string()},
      tmp);
  EXPECT_EQ(o.status, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("config: matrix=fp32,transform=fp32,plane=fp32,divider=fp16 (bound from "
                       "its fp16 stage)"),
            std::string::npos)
      << o.out;
  EXPECT_NE(
      o.out.find("20 cases x 5 formats, 3 record formats and the config's datapath: 0 unexpected "
                 "failures"),
      std::string::npos);
  EXPECT_NE(o.out.find("thin_slabs            config    4     fail (allowed)"), std::string::npos)
      << o.out;
  const std::string csv = tb::slurp(tmp / "stability.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 20 * 9);
  // --set belongs to --config; a bad key is the config's input error.
  const tb::Outcome lone = tb::run_raycross({"stability", "--set", "arith.format=fp16"}, tmp);
  EXPECT_EQ(lone.status, 2);
  EXPECT_NE(lone.err.find("--set needs --config"), std::string::npos) << lone.err;
  const tb::Outcome bad =
      tb::run_raycross({"stability", "--config", source_path("configs/default.yaml"), "--set",
                        "arith.stages.cr.format=fp16"},
                       tmp);
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err.rfind("error: ", 0), 0u) << bad.err;
  EXPECT_TRUE(bad.out.empty()) << bad.out;
}

TEST(StabilityCommand, AnUnexplainedFailureExitsThree) {
  tb::TempDir tmp;
  tb::write_file(tmp / "cases.yaml",
                 "cases:\n  - {name: thin, scene: " + source_path("scenes/stiff/thin_slabs.yaml") +
                     ", what: thin slabs}\n");
  // The scene path is absolute; the catalogue resolves it against its own folder otherwise.
  const tb::Outcome o =
      tb::run_raycross({"stability", "--catalogue", (tmp / "cases.yaml").string()}, tmp);
  EXPECT_EQ(o.status, 3) << o.out;
  EXPECT_NE(o.out.find("FAIL"), std::string::npos);
}

TEST(StabilityCommand, ABadCatalogueIsAnInputError) {
  tb::TempDir tmp;
  tb::write_file(tmp / "cases.yaml", "cases:\n  - {name: a, scene: missing.yaml, what: x}\n");
  const tb::Outcome o =
      tb::run_raycross({"stability", "--catalogue", (tmp / "cases.yaml").string()}, tmp);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("error: "), std::string::npos) << o.err;
  tb::write_file(tmp / "cases.yaml",
                 "cases:\n  - {name: a, scene: x.yaml, what: x, may_fail: [fp16]}\n");
  const tb::Outcome no_reason =
      tb::run_raycross({"stability", "--catalogue", (tmp / "cases.yaml").string()}, tmp);
  EXPECT_EQ(no_reason.status, 2);
  EXPECT_NE(no_reason.err.find("cases.yaml:2"), std::string::npos) << no_reason.err;
}

}  // namespace
}  // namespace raycross
