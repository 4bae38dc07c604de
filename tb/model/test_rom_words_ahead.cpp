// RomWordsAhead: the ideal ROM's words computed on a second thread ahead of the reads give the
// same bits as reading the ROM where needed, in any order of reads and however far the worker
// got, and the worker's words are what a read takes once it has computed them.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <memory>
#include <random>
#include <thread>

#include "model/rom_words_ahead.h"

namespace raycross {
namespace {

bool same_bits(const PoseSinCos& a, const PoseSinCos& b) {
  return std::memcmp(&a, &b, sizeof(PoseSinCos)) == 0;
}

Scene random_poses(std::size_t objects) {
  Scene s;
  s.prototypes.push_back({"p", {}, {}});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-720.0, 720.0);
  for (std::size_t i = 0; i < objects; ++i)
    s.objects.push_back({0, {0, 0, 0}, {angle(rng), i % 5 == 0 ? 180.0 : angle(rng), angle(rng)}});
  s.rays.assign(1, Ray{{0, 0, 0}, {0, 0, 1}});
  return s;
}

constexpr std::size_t kWindow = 4096;

TEST(RomWordsAhead, ReadsInOrderGiveTheRomsWordsBitForBit) {
  const SinCosRom rom(RomConfig{});
  const Scene scene = random_poses(60000);
  const RomLookups lookups(scene, rom);
  RomWordsAhead ahead(lookups, kWindow);
  for (std::uint32_t i = 0; i < scene.objects.size(); ++i)
    ASSERT_TRUE(same_bits(ahead(i), lookups[i])) << i;
  EXPECT_EQ(ahead.hits() + ahead.misses(), scene.objects.size());
}

TEST(RomWordsAhead, ReadsOutOfOrderAndOutOfTheWindowGiveTheRomsWords) {
  const SinCosRom rom(RomConfig{});
  const Scene scene = random_poses(40000);
  const RomLookups lookups(scene, rom);
  RomWordsAhead ahead(lookups, kWindow);
  std::mt19937_64 rng(3);
  std::uint32_t front = 0;
  for (int n = 0; n < 200000; ++n) {
    // Mostly just behind the furthest read, as lanes lag, sometimes far behind or far ahead.
    const std::uint32_t pick = static_cast<std::uint32_t>(rng() % 100);
    std::uint32_t object;
    if (pick < 80) {
      object = front > 300 ? front - static_cast<std::uint32_t>(rng() % 300) : front;
      front = std::min<std::uint32_t>(front + 1, 39999);
    } else if (pick < 90) {
      object = static_cast<std::uint32_t>(rng() % 40000);
    } else {
      object = std::min<std::uint32_t>(front + static_cast<std::uint32_t>(rng() % 5000), 39999);
    }
    ASSERT_TRUE(same_bits(ahead(object), lookups[object])) << object;
  }
}

TEST(RomWordsAhead, AReadTakesTheWorkersWordsOnceComputed) {
  const SinCosRom rom(RomConfig{});
  const Scene scene = random_poses(10000);
  const RomLookups lookups(scene, rom);
  RomWordsAhead ahead(lookups, kWindow);
  // The worker starts with the first half window at once, in order; wait for object 999, however
  // loaded the machine, by reading it until a read is a hit.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (ahead.hits() == 0 && std::chrono::steady_clock::now() < give_up) {
    ASSERT_TRUE(same_bits(ahead(999), lookups[999]));
    if (ahead.hits() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(ahead.hits(), 1u);
  // Every object before it was written before it, and none is overwritten while the reads stay
  // this far back: each read takes the worker's words.
  const std::uint64_t misses = ahead.misses();
  for (std::uint32_t i = 0; i < 999; ++i) ASSERT_TRUE(same_bits(ahead(i), lookups[i])) << i;
  EXPECT_EQ(ahead.misses(), misses);
  EXPECT_EQ(ahead.hits(), 1000u);
}

TEST(RomWordsAhead, StopsAtOnceWhenDestroyedMidPass) {
  const SinCosRom rom(RomConfig{});
  const Scene scene = random_poses(200000);
  const RomLookups lookups(scene, rom);
  for (int i = 0; i < 20; ++i) {
    auto ahead = std::make_unique<RomWordsAhead>(lookups, kWindow);
    (void)(*ahead)(static_cast<std::uint32_t>(i * 5000));
    ahead.reset();  // joins the worker, sleeping or computing
  }
}

TEST(RomWordsAhead, RefusesHeldWordsAndAWindowThatIsNoPowerOfTwo) {
  const SinCosRom rom(RomConfig{});
  Scene several = random_poses(100);
  several.rays.assign(2, Ray{{0, 0, 0}, {0, 0, 1}});
  const RomLookups held(several, rom);
  EXPECT_THROW(RomWordsAhead(held, kWindow), std::logic_error);
  const Scene one = random_poses(100);
  const RomLookups lookups(one, rom);
  EXPECT_THROW(RomWordsAhead(lookups, 3000), std::logic_error);
  EXPECT_THROW(RomWordsAhead(lookups, 1024), std::logic_error);
}

}  // namespace
}  // namespace raycross
