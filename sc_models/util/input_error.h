// Invalid user input (scene, config, command line). Carries the file and line so every
// rejection prints as `error: FILE:LINE: reason` and the command exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace raycross {

// Where a value was given, for a check that can only be made later (once the scene is known).
struct InputLocation {
  std::string file;  // or the override's label ("--set key=value")
  int line = 0;      // 0: none
};

class InputError : public std::runtime_error {
 public:
  // line <= 0 means "no line" (e.g. a missing file or a command-line override).
  InputError(std::string file, int line, const std::string& reason)
      : std::runtime_error(reason), m_file(std::move(file)), m_line(line) {}
  InputError(const InputLocation& at, const std::string& reason)
      : InputError(at.file, at.line, reason) {}

  const std::string& file() const { return m_file; }
  int line() const { return m_line; }
  std::string reason() const { return what(); }

  // "error: FILE:LINE: reason" (or "error: FILE: reason" without a line).
  std::string message() const {
    std::string out = "error: " + m_file;
    if (m_line > 0) out += ":" + std::to_string(m_line);
    return out + ": " + what();
  }

 private:
  std::string m_file;
  int m_line;
};

}  // namespace raycross
