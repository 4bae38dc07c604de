// A double's bit pattern, for tests that compare results bit for bit (-0.0 against 0.0, NaNs).
#pragma once

#include <cstdint>
#include <cstring>

namespace raycross::tb {

inline std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

}  // namespace raycross::tb
