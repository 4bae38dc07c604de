// The paper's three claims, shown by the shipped Fig. 7 sweep (configs/sweeps/paper-fig7.yaml:
// the same grid, config and scene, with fewer objects so it runs in seconds): doubling kpr gives
// less than 2x, the gain of each doubling fades as groups grow, and beyond about 512 lanes a
// doubling no longer pays. Every T is also checked, exactly, against the closed form the timing
// configuration implies, so the curves come from the mechanism and not from fitted constants.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <sstream>

#include "architecture/timing.h"
#include "common/cli_util.h"
#include "input/config.h"

namespace raycross {
namespace {

using tb::source_path;
using tb::TempDir;

constexpr std::uint64_t kObjects = 40000;
const char* const kFacesKey = "scene.objects.generate.faces";

struct Point {
  std::uint64_t cycles = 0;
  std::string bottleneck;
};

// faces -> kpr -> point, from the sweep's sweep.csv.
using Curves = std::map<int, std::map<std::uint32_t, Point>>;

class PaperReproduction : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s_tmp = new TempDir;
    // The shipped sweep, pointed at the shipped files from the temporary directory, with the
    // object count reduced.
    YAML::Node sweep = YAML::LoadFile(source_path("configs/sweeps/paper-fig7.yaml"));
    sweep["config"] = source_path("configs/paper.yaml");
    sweep["scene"] = source_path("scenes/paper/fig7.yaml");
    sweep["scene_set"]["objects.generate.count"] = kObjects;
    YAML::Emitter emitter;
    emitter << sweep;
    tb::write_file(*s_tmp / "fig7.yaml", emitter.c_str());
    s_outcome = new tb::Outcome(tb::run_raycross({"sweep", (*s_tmp / "fig7.yaml").string(), "--out",
                                                  (*s_tmp / "out").string(), "--jobs", "2"},
                                                 *s_tmp));
    s_curves = new Curves;
    std::istringstream csv(tb::slurp(*s_tmp / "out" / "sweep.csv"));
    std::string line;
    std::getline(csv, line);
    std::map<std::string, std::size_t> column;
    {
      std::istringstream header(line);
      std::string name;
      for (std::size_t i = 0; std::getline(header, name, ','); ++i)
        column.emplace(name, i);  // the first "kpr" is the swept one; both hold the same value
    }
    while (std::getline(csv, line)) {
      std::vector<std::string> f;
      std::istringstream fields(line);
      std::string field;
      while (std::getline(fields, field, ',')) f.push_back(field);
      const int faces = std::stoi(f.at(column.at(kFacesKey)));
      const auto kpr = static_cast<std::uint32_t>(std::stoul(f.at(column.at("kpr"))));
      (*s_curves)[faces][kpr] = {std::stoull(f.at(column.at("cycles"))),
                                 f.at(column.at("bottleneck"))};
    }
  }
  static void TearDownTestSuite() {
    delete s_curves;
    delete s_outcome;
    delete s_tmp;
  }

  // The speed-up T(kpr / 2) / T(kpr) of each doubling, by kpr after it.
  static std::map<std::uint32_t, double> doublings(int faces) {
    std::map<std::uint32_t, double> gain;
    const auto& curve = s_curves->at(faces);
    for (const auto& [kpr, point] : curve) {
      const auto half = curve.find(kpr / 2);
      if (kpr > 1 && half != curve.end())
        gain[kpr] = static_cast<double>(half->second.cycles) / static_cast<double>(point.cycles);
    }
    return gain;
  }

  static TempDir* s_tmp;
  static tb::Outcome* s_outcome;
  static Curves* s_curves;
};

TempDir* PaperReproduction::s_tmp = nullptr;
tb::Outcome* PaperReproduction::s_outcome = nullptr;
Curves* PaperReproduction::s_curves = nullptr;

TEST_F(PaperReproduction, TheSweepCoversThePapersGrid) {
  ASSERT_EQ(s_outcome->status, 0) << s_outcome->err;
  ASSERT_EQ(s_curves->size(), 5u);
  for (int faces : {4, 8, 12, 24, 36}) {
    ASSERT_EQ(s_curves->count(faces), 1u) << faces;
    EXPECT_EQ(s_curves->at(faces).size(), 11u) << faces;  // kpr = 1, 2, ..., 1024
    EXPECT_EQ(s_curves->at(faces).begin()->first, 1u);
    EXPECT_EQ(s_curves->at(faces).rbegin()->first, 1024u);
  }
}

// With one group in flight and a sequential comparator, a group costs the lane latency once
// and the comparator one CMP per object: T = D1 + K_gr L_lane + K_ob CMP (docs/timing.md).
TEST_F(PaperReproduction, EveryPointEqualsTheClosedFormOfThePapersDesign) {
  ASSERT_EQ(s_outcome->status, 0) << s_outcome->err;
  const Config config = load_config(source_path("configs/paper.yaml"));
  ASSERT_EQ(config.cross.groups_in_flight, 1);
  ASSERT_EQ(config.cross.group_overhead, 0);
  const BlockTiming timing(config);
  const Cycles mtr2 = timing.rom_latency + timing.mtr2_compute();
  for (const auto& [faces, curve] : *s_curves) {
    const Cycles lane = mtr2 + timing.to() + timing.cr_latency(static_cast<std::uint32_t>(faces));
    for (const auto& [kpr, point] : curve) {
      const Cycles groups = (kObjects + kpr - 1) / kpr;
      const Cycles expected =
          static_cast<Cycles>(config.cross.d1_latency) + groups * lane + kObjects * timing.cmp;
      EXPECT_EQ(point.cycles, expected) << "faces " << faces << " kpr " << kpr;
    }
  }
}

TEST_F(PaperReproduction, DoublingKprGivesLessThanTwiceTheSpeed) {
  ASSERT_EQ(s_outcome->status, 0) << s_outcome->err;
  for (const auto& [faces, curve] : *s_curves) {
    for (const auto& [kpr, gain] : doublings(faces)) {
      EXPECT_LT(gain, 2.0) << "faces " << faces << " kpr " << kpr;
      EXPECT_GT(gain, 1.0) << "faces " << faces << " kpr " << kpr;
    }
  }
}

TEST_F(PaperReproduction, TheGainOfEachDoublingFadesAsGroupsGrow) {
  ASSERT_EQ(s_outcome->status, 0) << s_outcome->err;
  for (const auto& [faces, curve] : *s_curves) {
    double previous = 2.0;
    for (const auto& [kpr, gain] : doublings(faces)) {
      EXPECT_LT(gain, previous) << "faces " << faces << " kpr " << kpr;
      previous = gain;
    }
  }
  // Cheaper objects fade sooner: at every kpr, fewer faces gain less from a doubling.
  for (std::uint32_t kpr = 2; kpr <= 1024; kpr *= 2) {
    double previous = 0.0;
    for (int faces : {4, 8, 12, 24, 36}) {
      const double gain = doublings(faces).at(kpr);
      EXPECT_GT(gain, previous) << "faces " << faces << " kpr " << kpr;
      previous = gain;
    }
  }
}

// The knee is where the lanes' work per group (L_lane) equals the serial work per group
// (kpr CMP): from 107 lanes for 4 faces to 843 for 36 under the paper's timing. Past 512 lanes
// the serial part dominates every face count of the paper.
TEST_F(PaperReproduction, BeyondAbout512LanesADoublingNoLongerPays) {
  ASSERT_EQ(s_outcome->status, 0) << s_outcome->err;
  for (const auto& [faces, curve] : *s_curves) {
    const auto gain = doublings(faces);
    // Up to kpr 32 every doubling still gives at least 1.75x.
    for (std::uint32_t kpr = 2; kpr <= 32; kpr *= 2) {
      EXPECT_GE(gain.at(kpr), 1.75) << "faces " << faces << " kpr " << kpr;
    }
    // From 512 to 1024 no face count gains 1.5x, and below 24 faces not even 1.25x.
    EXPECT_LT(gain.at(1024), 1.5) << "faces " << faces;
    if (faces < 24) {
      EXPECT_LT(gain.at(1024), 1.25) << "faces " << faces;
    }
    // At 1024 lanes T is within a factor 2 of its floor K_ob CMP: more lanes cannot halve it.
    EXPECT_LT(curve.at(1024).cycles, 2 * kObjects) << "faces " << faces;
    // The limiting block is named, and it is the group-by-group serialisation.
    EXPECT_EQ(curve.at(1024).bottleneck, "group serialisation") << "faces " << faces;
  }
}

}  // namespace
}  // namespace raycross
