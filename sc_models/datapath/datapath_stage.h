#pragma once

#include <cstddef>

namespace raycross {

// The datapath stages that can each have their own number format (arith.stages): MTR2's
// matrix, TO's transform, CR's plane test (dev and div) and CR's divider (t = -dev/div, the t
// comparisons of CR and the comparator). A value entering a stage is rounded into its format.
enum class Stage { matrix, transform, plane, divider };
constexpr int kStageCount = 4;
constexpr Stage kStages[kStageCount] = {Stage::matrix, Stage::transform, Stage::plane,
                                        Stage::divider};
// "matrix", "transform", "plane", "divider"
inline const char* stage_name(Stage s) {
  switch (s) {
    case Stage::matrix: return "matrix";
    case Stage::transform: return "transform";
    case Stage::plane: return "plane";
    case Stage::divider: break;
  }
  return "divider";
}
inline std::size_t index(Stage s) { return static_cast<std::size_t>(s); }

}  // namespace raycross
