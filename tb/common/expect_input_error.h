// Checking a rejection: the InputError a loader throws must name the file and line and give
// the reason. Shared by the scene and config tests, which list their refused texts as Refusals.
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "util/input_error.h"

namespace raycross::tb {

template <class Load>
std::optional<InputError> input_error_of(Load&& load) {
  try {
    load();
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

// One refused input text, a parameter of a TEST_P list: the line its error must name and a
// fragment of the reason.
struct Refusal {
  std::string name;  // the case's name in the test list
  std::string text;
  int line = 0;
  std::string fragment;
};

inline std::ostream& operator<<(std::ostream& os, const Refusal& r) { return os << r.name; }

inline std::string refusal_name(const ::testing::TestParamInfo<Refusal>& info) {
  return info.param.name;
}

}  // namespace raycross::tb

// `error` is a std::optional<InputError>; `what` names the input in the failure message.
#define EXPECT_INPUT_ERROR(error, what, expected_file, expected_line, fragment) \
  do {                                                                          \
    const std::optional<::raycross::InputError>& e_ = (error);                  \
    ASSERT_TRUE(e_.has_value()) << "accepted:\n" << (what);                     \
    EXPECT_EQ(e_->file(), (expected_file));                                     \
    EXPECT_EQ(e_->line(), (expected_line)) << e_->message();                    \
    EXPECT_NE(e_->reason().find(fragment), std::string::npos) << e_->message(); \
  } while (0)
