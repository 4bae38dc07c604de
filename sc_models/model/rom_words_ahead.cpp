#include "model/rom_words_ahead.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace raycross {

namespace {
// How often the reader publishes how far it got: a small share of the half window the worker
// keeps ahead.
constexpr std::uint64_t kPublishEvery = 1024;

void store_words(std::atomic<double> (&w)[6], const PoseSinCos& p) {
  const double v[6] = {p.psi.sin, p.psi.cos, p.theta.sin, p.theta.cos, p.gamma.sin, p.gamma.cos};
  for (int i = 0; i < 6; ++i) w[i].store(v[i], std::memory_order_relaxed);
}
PoseSinCos load_words(const std::atomic<double> (&w)[6]) {
  double v[6];
  for (int i = 0; i < 6; ++i) v[i] = w[i].load(std::memory_order_relaxed);
  return {{v[0], v[1]}, {v[2], v[3]}, {v[4], v[5]}};
}
}  // namespace

RomWordsAhead::RomWordsAhead(const RomLookups& lookups, std::size_t window)
    : m_lookups(lookups), m_slots(window), m_mask(window - 1) {
  if (window < 2 * kPublishEvery || (window & (window - 1)) != 0)
    throw std::logic_error("RomWordsAhead: the window is a power of two of at least 2048");
  if (lookups.held()) throw std::logic_error("RomWordsAhead: the words are held already");
  m_worker = std::thread([this] { work(); });
}

std::unique_ptr<RomWordsAhead> RomWordsAhead::for_pass(const RomLookups& lookups,
                                                       const RomConfig& rom) {
  // Below a few windows the worker's start costs more than it saves; a ROM whose reads round
  // through SystemC's fixed-point types cannot be read from two threads.
  if (rom_reads_use_fixed_point(rom) || lookups.held() || lookups.size() < 4 * kDefaultWindow ||
      std::thread::hardware_concurrency() < 2)
    return nullptr;
  return std::make_unique<RomWordsAhead>(lookups);
}

RomWordsAhead::~RomWordsAhead() {
  m_stop.store(true, std::memory_order_relaxed);
  m_worker.join();
}

PoseSinCos RomWordsAhead::operator()(std::uint32_t object) {
  if (object >= m_published) {
    m_published = object + kPublishEvery;
    m_furthest.store(object, std::memory_order_relaxed);
  }
  Slot& slot = m_slots[object & m_mask];
  const std::uint64_t written = 2 * static_cast<std::uint64_t>(object) + 2;
  if (slot.sequence.load(std::memory_order_acquire) == written) {
    const PoseSinCos words = load_words(slot.words);
    std::atomic_thread_fence(std::memory_order_acquire);
    // Still that object's: the worker did not start rewriting the slot meanwhile.
    if (slot.sequence.load(std::memory_order_relaxed) == written) {
      ++m_hits;
      return words;
    }
  }
  ++m_misses;
  return m_lookups[object];
}

void RomWordsAhead::work() {
  const std::uint64_t objects = m_lookups.size();
  const std::uint64_t ahead = m_slots.size() / 2;
  std::uint64_t next = 0;
  while (next < objects && !m_stop.load(std::memory_order_relaxed)) {
    // Half a window ahead of the furthest object read: a slot is rewritten for the object a
    // window after its own, so the reads lagging behind the furthest keep theirs.
    const std::uint64_t furthest = m_furthest.load(std::memory_order_relaxed);
    const std::uint64_t limit = std::min(objects, furthest + ahead);
    if (next >= limit) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    // Behind, the worker skips the objects read long ago: the lanes lag the furthest read by a
    // few hundred objects at most.
    next = std::max(next, furthest - std::min(furthest, ahead / 2));
    for (; next < limit; ++next) {
      Slot& slot = m_slots[next & m_mask];
      const PoseSinCos words = m_lookups[next];
      slot.sequence.store(2 * next + 1, std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_release);
      store_words(slot.words, words);
      slot.sequence.store(2 * next + 2, std::memory_order_release);
    }
  }
}

}  // namespace raycross
