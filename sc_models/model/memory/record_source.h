// What the distributor asks of the fetch unit: a record in the buffer, and word that it left.
#pragma once

#include <cstdint>

namespace raycross {

class RecordSource {
 public:
  virtual ~RecordSource() = default;
  // Returns once record `object` of pass `pass` is in the buffer (waits in the caller's thread).
  virtual void wait_record(std::uint64_t pass, std::uint32_t object) = 0;
  // The record went to its lane in the current cycle: its space in the buffer is free.
  virtual void dispatched(std::uint64_t pass, std::uint32_t object) = 0;
};

}  // namespace raycross
