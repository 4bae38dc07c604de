// The divider model's parameters (divider_core.h has the models), apart so that the config can
// hold them without the cores.
#pragma once

#include <string>
#include <utility>

namespace raycross {

enum class DividerKind { exact, newton_raphson, digit_recurrence };

// The parameters' ranges (inclusive), which the config's schema and validate() both use.
constexpr std::pair<int, int> kDividerSeedBits{1, 16};
constexpr std::pair<int, int> kDividerIterations{0, 8};
constexpr std::pair<int, int> kDividerQuotientBits{1, 53};
constexpr std::pair<int, int> kDividerBitsPerCycle{1, 53};  // at most one stage per quotient bit

struct DividerConfig {
  DividerKind kind = DividerKind::exact;
  int seed_bits = 8;       // newton_raphson: the seed table has 2^seed_bits entries (1..16)
  int iterations = 2;      // newton_raphson: refinement steps (0..8)
  int quotient_bits = 24;  // digit_recurrence: quotient bits produced (1..53)
  int bits_per_cycle = 1;  // digit_recurrence: radix-2 stages evaluated per cycle (1..53)
  // CR compares entry and exit candidates by cross-multiplication and divides once per object
  // (cr_test_cross_multiply) instead of dividing at every face.
  bool cross_multiply = false;
};

// Throws std::invalid_argument for parameters out of the ranges above.
void validate(const DividerConfig& config);
// "exact", "newton_raphson", "digit_recurrence".
DividerKind parse_divider_kind(const std::string& name);
const char* to_string(DividerKind kind);

}  // namespace raycross
