// RomLookups: the ROM's words per object, held for several rays and read where needed for one;
// both give the same bits as reading the ROM directly.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "datapath/rom_lookups.h"

namespace raycross {
namespace {

bool same_bits(const SinCos& a, const SinCos& b) {
  return std::memcmp(&a.sin, &b.sin, sizeof(double)) == 0 &&
         std::memcmp(&a.cos, &b.cos, sizeof(double)) == 0;
}

Scene random_poses(std::size_t objects, std::size_t rays) {
  Scene s;
  s.prototypes.push_back({"p", {}, {}});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-720.0, 720.0);
  for (std::size_t i = 0; i < objects; ++i)
    s.objects.push_back({0, {0, 0, 0}, {angle(rng), angle(rng), i % 7 == 0 ? 90.0 : angle(rng)}});
  s.rays.assign(rays, Ray{{0, 0, 0}, {0, 0, 1}});
  return s;
}

TEST(RomLookups, HeldForSeveralRaysReadWhereNeededForOneSameBitsEitherWay) {
  RomConfig table;
  table.values = RomValues::table;
  table.entries = 1024;
  table.word_frac_bits = 14;
  table.linear = true;
  for (const RomConfig& config : {RomConfig{}, table}) {
    const SinCosRom rom(config);
    const Scene one = random_poses(500, 1), several = random_poses(500, 3);
    const RomLookups read(one, rom), held(several, rom);
    EXPECT_FALSE(read.held());
    EXPECT_TRUE(held.held());
    ASSERT_EQ(read.size(), 500u);
    ASSERT_EQ(held.size(), 500u);
    const std::vector<PoseSinCos> all = read.all();
    for (std::size_t i = 0; i < one.objects.size(); ++i) {
      const glm::dvec3& a = one.objects[i].angles_deg;
      for (const PoseSinCos& p : {read[i], held[i], all[i]}) {
        EXPECT_TRUE(same_bits(p.psi, rom.read(a.x))) << i;
        EXPECT_TRUE(same_bits(p.theta, rom.read(a.y))) << i;
        EXPECT_TRUE(same_bits(p.gamma, rom.read(a.z))) << i;
      }
    }
  }
}

TEST(RomLookups, GivenWordsAreReturnedAsGiven) {
  const std::vector<PoseSinCos> words = {{{0.5, 0.25}, {0, 1}, {1, 0}}, {{0, 1}, {0, 1}, {0, 1}}};
  const RomLookups given(words);
  EXPECT_TRUE(given.held());
  ASSERT_EQ(given.size(), 2u);
  EXPECT_EQ(given[0].psi.sin, 0.5);
  EXPECT_EQ(given[0].psi.cos, 0.25);
  EXPECT_TRUE(RomLookups(std::vector<PoseSinCos>{}).empty());
}

}  // namespace
}  // namespace raycross
