// Strict reading of YAML input over yaml-cpp: every rejection is an InputError carrying the file
// and the 1-based line of the offending node. Scalars are parsed by hand (not Node::as<T>) so that
// "1.5" is not an int, "abc" is not a number, quoted "3" is a string and .nan/.inf are refused.
#pragma once

#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <glm/vec3.hpp>

#include "util/input_error.h"
#include "util/key_override.h"

namespace raycross {

// 1-based line of a node, or 0 when it has none (built in code, not read from text).
int yaml_line(const YAML::Node& node);

// Parses YAML text; a syntax error or a repeated key in any map is an InputError with the line.
YAML::Node yaml_load_text(const std::string& text, const std::string& file);

// Old Mac files end lines with a lone CR, which yaml-cpp does not take as a line break (the
// whole file would read as one line): each becomes a LF, so lines still count. CRLF stays.
std::string normalise_line_ends(std::string text);

// Opens a regular file or a pipe for reading; anything else (a folder, a device), or a file
// that cannot be opened, is an InputError with line 0.
std::FILE* open_text_file(const std::string& path);

// Reads a whole file at once; a file that cannot be read is an InputError with line 0.
std::string read_text_file(const std::string& path);

// Directory part of a path ("" when there is none), and `name` resolved against it.
std::string path_directory(const std::string& path);
std::string path_join(const std::string& directory, const std::string& name);

// Scalar text to numbers, the same way everywhere (YAML and CSV): whole text must be consumed,
// a leading '+' is allowed. Return false on anything else.
bool parse_double_text(const char* first, const char* last, double& out);
bool parse_int_text(const char* first, const char* last, std::int64_t& out);

// Validating reader for one document. `path` arguments name the node in messages
// ("rom.entries", "objects[3].position") and select where an error is reported.
class YamlReader {
 public:
  explicit YamlReader(std::string file) : m_file(std::move(file)) {}

  const std::string& file() const { return m_file; }

  // Errors about `path_prefix` or anything below it name `label` (no line) instead of the file:
  // used for command-line overrides. The latest matching attribution wins.
  void attribute(std::string path_prefix, std::string label);

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& reason) const;
  // Where an error about `node` at `path` is reported: its file and line, or the override.
  InputLocation where(const YAML::Node& node, const std::string& path) const;

  // The node must be a map whose keys are all in `allowed`.
  void require_map(const YAML::Node& node, const std::string& path,
                   std::initializer_list<const char*> allowed) const;
  void require_map(const YAML::Node& node, const std::string& path,
                   const std::vector<std::string>& allowed) const;
  // The node must be a sequence.
  void require_sequence(const YAML::Node& node, const std::string& path) const;
  // map[key], or an undefined node when the key is absent. A key without a value (`kpr:`) is an
  // error at the key's line: yaml-cpp marks an empty value at the next token, often a line later.
  YAML::Node optional(const YAML::Node& map, const std::string& path, const char* key) const;
  // map[key] must exist; returns it.
  YAML::Node required(const YAML::Node& map, const std::string& path, const char* key) const;

  double finite_double(const YAML::Node& node, const std::string& path) const;
  std::int64_t integer(const YAML::Node& node, const std::string& path, std::int64_t lo,
                       std::int64_t hi) const;
  bool boolean(const YAML::Node& node, const std::string& path) const;
  std::string string(const YAML::Node& node, const std::string& path) const;
  std::string choice(const YAML::Node& node, const std::string& path,
                     std::initializer_list<const char*> choices) const;
  // The index of the node's word in `choices`.
  std::size_t choice_index(const YAML::Node& node, const std::string& path,
                           const std::vector<std::string>& choices) const;
  glm::dvec3 vec3(const YAML::Node& node, const std::string& path) const;
  std::vector<int> int_list(const YAML::Node& node, const std::string& path, int lo, int hi) const;

  // "path.key" (or "key" at the top level) and "path[i]".
  static std::string child(const std::string& path, const std::string& key);
  static std::string element(const std::string& path, std::size_t index);

 private:
  std::string m_file;
  std::vector<std::pair<std::string, std::string>> m_attributions;
};

// Puts one override into the tree before validation, so it is checked exactly like the file;
// errors about the overridden key (and anything it created) name `label`.
void apply_override(YAML::Node root, const KeyOverride& ov, const std::string& label,
                    YamlReader& reader);

}  // namespace raycross
