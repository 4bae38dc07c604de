// One `--set key=value` (config) or `--scene-set key=value` (scene) override: a dotted key
// into the YAML tree and a YAML value, applied before validation.
#pragma once

#include <string>

namespace raycross {

struct KeyOverride {
  std::string key;
  std::string value;
};

// Parses "key=value"; throws InputError (file = `flag`) when there is no '=' or the key is empty.
KeyOverride parse_override(const std::string& text, const std::string& flag = "--set");

}  // namespace raycross
