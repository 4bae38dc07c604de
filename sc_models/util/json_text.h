// JSON text of a value. Loaded files are checked to be UTF-8, but paths given on the command line
// need not be: their invalid bytes are written as U+FFFD instead of failing the whole output.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace raycross {

// indent -1: one line; otherwise pretty-printed with that many spaces per level.
inline std::string json_text(const nlohmann::json& value, int indent = -1) {
  return value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace raycross
