// The ROM's words for a one-ray pass, computed on the second core ahead of MTR2's reads.
//
// With one ray each object's words are read once, where MTR2 needs them (datapath/rom_lookups.h),
// and the sin and cos of three angles are about a sixth of the SystemC model's time an object
// under configs/default.yaml. The objects are read in about their order, so a worker thread
// computes the words of the objects just after the furthest one read into a window of slots,
// and a read takes them from there. Each slot carries the object it holds, written under a
// sequence number (a seqlock): a read whose object is not there, or is being written, computes
// the words itself. What a read returns is the same pure function of the object either way, so
// the results never depend on how far the worker got.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "datapath/rom_config.h"
#include "datapath/rom_lookups.h"

namespace raycross {

class RomWordsAhead {
 public:
  // `lookups` computes the words on read (not held) and is safe to call from two threads (no
  // SystemC fixed-point type: rom_reads_use_fixed_point() is false); it must outlive this.
  explicit RomWordsAhead(const RomLookups& lookups, std::size_t window = kDefaultWindow);
  ~RomWordsAhead();
  RomWordsAhead(const RomWordsAhead&) = delete;
  RomWordsAhead& operator=(const RomWordsAhead&) = delete;

  // One for a pass that pays for the worker (a ROM read without SystemC's fixed-point types,
  // words not held, enough objects, a second core), else null.
  static std::unique_ptr<RomWordsAhead> for_pass(const RomLookups& lookups, const RomConfig& rom);

  // The object's words; from one thread only (the simulation's).
  PoseSinCos operator()(std::uint32_t object);

  // Reads answered from the window, and computed by the reader (the worker was behind, or the
  // object was read out of the window's reach).
  std::uint64_t hits() const { return m_hits; }
  std::uint64_t misses() const { return m_misses; }

  // 2^15 objects, 2 MiB: the lanes read at most a few hundred objects out of order, and the
  // worker keeps half the window ahead of the furthest read.
  static constexpr std::size_t kDefaultWindow = std::size_t{1} << 15;

 private:
  struct Slot {
    // 2 * object + 1 while the worker writes the slot, 2 * object + 2 once written, 0 before.
    std::atomic<std::uint64_t> sequence{0};
    std::atomic<double> words[6];
  };
  void work();

  const RomLookups& m_lookups;
  std::vector<Slot> m_slots;
  std::size_t m_mask;
  // Published by the reader every so many objects, not every read: the worker polls it, and a
  // line written by one core and read by the other costs both.
  std::atomic<std::uint64_t> m_furthest{0};
  std::uint64_t m_published = 0;  // the reader's: the object from which it publishes again
  std::atomic<bool> m_stop{false};
  std::uint64_t m_hits = 0, m_misses = 0;
  std::thread m_worker;
};

}  // namespace raycross
