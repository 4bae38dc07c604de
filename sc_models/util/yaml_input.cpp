#include "util/yaml_input.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <unordered_set>

#include <yaml-cpp/eventhandler.h>

namespace raycross {

int yaml_line(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

namespace {

std::string key_text(const YAML::Node& key) {
  return key.IsScalar() ? key.Scalar() : std::string("<non-scalar key>");
}

// yaml-cpp keeps repeated keys and answers lookups with the first one, so a repeated key would
// silently lose a value: refuse it, at the repeat.
void check_duplicates(const YAML::Node& node, const std::string& file) {
  if (node.IsMap()) {
    std::unordered_set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (it->first.IsScalar() && !seen.insert(it->first.Scalar()).second)
        throw InputError(file, yaml_line(it->first), "duplicate key '" + it->first.Scalar() + "'");
      check_duplicates(it->second, file);
    }
  } else if (node.IsSequence()) {
    for (const YAML::Node& element : node) check_duplicates(element, file);
  }
}

std::string allowed_list(const std::vector<std::string>& allowed) {
  std::string out;
  for (const std::string& key : allowed) out += (out.empty() ? "" : ", ") + key;
  return out;
}

// Plain (unquoted) scalars only: a quoted "3" is a string, never a number.
bool plain_scalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() != "!"; }

// YAML's .nan / .inf / -.Inf (and C's nan / inf) spellings, so the message says why they are
// refused rather than calling them "not a number".
bool names_non_finite(const std::string& text) {
  std::string lower;
  for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!lower.empty() && (lower[0] == '+' || lower[0] == '-')) lower.erase(0, 1);
  return lower == ".nan" || lower == ".inf" || lower == "nan" || lower == "inf" ||
         lower == "infinity";
}

// A first pass over the parser's events, before any node is built. Aliases are refused: no
// raycross format needs them, and they are what lets a few hundred bytes expand into billions of
// nodes or into a cycle. Without them the tree is at most as large as the text, so the work any
// input can cause is bounded by its size. Explicit tags are refused too: `!!str 4` would
// otherwise read as the number 4 while "4" is a string. Only one document is read, so a second
// one would be silently ignored: refused.
class InputScreen : public YAML::EventHandler {
 public:
  explicit InputScreen(const std::string& file) : m_file(file) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++m_documents > 1)
      throw InputError(m_file, mark.line + 1,
                       "a second YAML document (after '---' or '...'): one document per file");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    throw InputError(m_file, mark.line + 1,
                     "YAML aliases (*name) are not accepted: write the value out in full");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                const std::string&) override {
    check_tag(mark, tag);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    check_tag(mark, tag);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    check_tag(mark, tag);
  }
  void OnMapEnd() override {}

 private:
  void check_tag(const YAML::Mark& mark, const std::string& tag) const {
    // "?": untagged plain node; "!": quoted scalar (or the non-specific tag, which means the same).
    if (tag.empty() || tag == "?" || tag == "!") return;
    const std::string core = "tag:yaml.org,2002:";
    const std::string written =
        tag.compare(0, core.size(), core) == 0 ? "!!" + tag.substr(core.size()) : tag;
    throw InputError(m_file, mark.line + 1,
                     "YAML tags (" + written + ") are not accepted: a value's type is its key's");
  }

  const std::string& m_file;
  int m_documents = 0;
};

// Every string read ends up in stats.json, which must be UTF-8: refuse other bytes at their line.
void require_utf8(const std::string& text, const std::string& file) {
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    std::size_t length = c < 0x80           ? 1
                         : (c >> 5) == 0x6  ? 2
                         : (c >> 4) == 0xE  ? 3
                         : (c >> 3) == 0x1E ? 4
                                            : 0;
    bool valid = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k)
      valid = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (valid && length > 1) {
      // Overlong forms, surrogates and code points past U+10FFFF are not UTF-8 either.
      std::uint32_t cp = c & (0xFF >> (length + 1));
      for (std::size_t k = 1; k < length; ++k)
        cp = (cp << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3F);
      static constexpr std::uint32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
      valid = cp >= kSmallest[length] && cp <= 0x10FFFF && (cp < 0xD800 || cp > 0xDFFF);
    }
    if (!valid) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", c);
      throw InputError(file, line, std::string("byte ") + hex + " is not UTF-8 text");
    }
    if (c == '\n') ++line;
    i += length;
  }
}

}  // namespace

std::string normalise_line_ends(std::string text) {
  for (std::size_t i = text.find('\r'); i != std::string::npos; i = text.find('\r', i + 1))
    if (i + 1 == text.size() || text[i + 1] != '\n') text[i] = '\n';
  return text;
}

YAML::Node yaml_load_text(const std::string& raw_text, const std::string& file) {
  const std::string text = normalise_line_ends(raw_text);
  require_utf8(text, file);
  YAML::Node root;
  try {
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    InputScreen screen(file);
    while (parser.HandleNextDocument(screen)) {
    }
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file, e.mark.is_null() ? 0 : e.mark.line + 1, "YAML syntax: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.is_null() ? 0 : e.mark.line + 1, "YAML: " + e.msg);
  }
  check_duplicates(root, file);
  return root;
}

std::FILE* open_text_file(const std::string& path) {
  // A folder opens like a file and then fails oddly; a device such as /dev/zero never ends.
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0)
    throw InputError(path, 0, "cannot open " + path + ": " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) throw InputError(path, 0, path + " is a folder, not a file");
  if (!S_ISREG(info.st_mode) && !S_ISFIFO(info.st_mode))
    throw InputError(path, 0, path + " is not a regular file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw InputError(path, 0, "cannot open " + path + ": " + std::strerror(errno));
  return f;
}

std::string read_text_file(const std::string& path) {
  std::FILE* f = open_text_file(path);
  // Object tables can be hundreds of megabytes: read a regular file in one call into a buffer
  // of its size; the loop then picks up anything else (pipes, a file that grew meanwhile).
  std::string text;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long size = std::ftell(f);
    if (size > 0) text.resize(static_cast<std::size_t>(size));
    std::rewind(f);
  }
  text.resize(text.empty() ? 0 : std::fread(text.data(), 1, text.size(), f));
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw InputError(path, 0, "cannot read " + path);
  return text;
}

std::string path_directory(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return "";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string path_join(const std::string& directory, const std::string& name) {
  if (directory.empty() || (!name.empty() && name[0] == '/')) return name;
  if (directory.back() == '/') return directory + name;
  return directory + "/" + name;
}

bool parse_double_text(const char* first, const char* last, double& out) {
  const bool plus = first != last && *first == '+';
  if (plus) ++first;
  if (first == last || (plus && (*first == '+' || *first == '-'))) return false;
  const auto [end, ec] = std::from_chars(first, last, out, std::chars_format::general);
  if (end != last) return false;
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves `out` alone on overflow and underflow; strtod gives +-inf (refused by
    // the callers' finiteness check) or the nearest tiny value.
    out = std::strtod(std::string(first, last).c_str(), nullptr);
    return true;
  }
  return ec == std::errc();
}

bool parse_int_text(const char* first, const char* last, std::int64_t& out) {
  const bool plus = first != last && *first == '+';
  if (plus) ++first;
  if (first == last || (plus && (*first == '+' || *first == '-'))) return false;
  const auto [end, ec] = std::from_chars(first, last, out, 10);
  return ec == std::errc() && end == last;
}

void YamlReader::attribute(std::string path_prefix, std::string label) {
  m_attributions.emplace_back(std::move(path_prefix), std::move(label));
}

InputLocation YamlReader::where(const YAML::Node& node, const std::string& path) const {
  for (auto it = m_attributions.rbegin(); it != m_attributions.rend(); ++it) {
    const std::string& prefix = it->first;
    const bool covered =
        path.compare(0, prefix.size(), prefix) == 0 &&
        (path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[');
    if (covered) return {it->second, 0};
  }
  return {m_file, yaml_line(node)};
}

void YamlReader::fail(const YAML::Node& node, const std::string& path,
                      const std::string& reason) const {
  const InputLocation at = where(node, path);
  throw InputError(at.file, at.line, reason);
}

void YamlReader::require_map(const YAML::Node& node, const std::string& path,
                             std::initializer_list<const char*> allowed) const {
  require_map(node, path, std::vector<std::string>(allowed.begin(), allowed.end()));
}

void YamlReader::require_map(const YAML::Node& node, const std::string& path,
                             const std::vector<std::string>& allowed) const {
  if (!node.IsMap())
    fail(node, path, (path.empty() ? std::string("the document") : path) + " must be a map");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = key_text(it->first);
    bool known = false;
    for (const std::string& a : allowed) known = known || a == key;
    if (!known) {
      std::string reason = "unknown key '" + key + "'";
      if (!path.empty()) reason += " in " + path;
      fail(it->first, child(path, key), reason + " (allowed: " + allowed_list(allowed) + ")");
    }
  }
}

void YamlReader::require_sequence(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence()) fail(node, path, path + " must be a list");
}

YAML::Node YamlReader::optional(const YAML::Node& map, const std::string& path,
                                const char* key) const {
  if (!map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar() || it->first.Scalar() != key) continue;
    if (it->second.IsNull()) fail(it->first, child(path, key), child(path, key) + " has no value");
    return it->second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

YAML::Node YamlReader::required(const YAML::Node& map, const std::string& path,
                                const char* key) const {
  YAML::Node value = optional(map, path, key);
  if (!value)
    fail(map, path, (path.empty() ? std::string() : path + ": ") + "missing key '" + key + "'");
  return value;
}

double YamlReader::finite_double(const YAML::Node& node, const std::string& path) const {
  double value = 0.0;
  const bool parsed =
      plain_scalar(node) &&
      parse_double_text(node.Scalar().data(), node.Scalar().data() + node.Scalar().size(), value);
  if (!parsed) {
    if (node.IsScalar() && names_non_finite(node.Scalar()))
      fail(node, path, path + " must be finite, not " + node.Scalar());
    fail(node, path,
         path + " must be a number" +
             (node.IsScalar() ? ", not '" + node.Scalar() + "'" : std::string()));
  }
  if (!std::isfinite(value)) fail(node, path, path + " must be finite, not " + node.Scalar());
  return value;
}

std::int64_t YamlReader::integer(const YAML::Node& node, const std::string& path, std::int64_t lo,
                                 std::int64_t hi) const {
  std::int64_t value = 0;
  if (!plain_scalar(node) ||
      !parse_int_text(node.Scalar().data(), node.Scalar().data() + node.Scalar().size(), value))
    fail(node, path,
         path + " must be an integer" +
             (node.IsScalar() ? ", not '" + node.Scalar() + "'" : std::string()));
  if (value < lo || value > hi)
    fail(node, path,
         path + " must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", not " +
             std::to_string(value));
  return value;
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& path) const {
  if (plain_scalar(node)) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail(node, path,
       path + " must be true or false" +
           (node.IsScalar() ? ", not '" + node.Scalar() + "'" : std::string()));
}

std::string YamlReader::string(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(node, path, path + " must be a string");
  return node.Scalar();
}

std::string YamlReader::choice(const YAML::Node& node, const std::string& path,
                               std::initializer_list<const char*> choices) const {
  const std::vector<std::string> words(choices.begin(), choices.end());
  return words[choice_index(node, path, words)];
}

std::size_t YamlReader::choice_index(const YAML::Node& node, const std::string& path,
                                     const std::vector<std::string>& choices) const {
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (node.IsScalar() && node.Scalar() == choices[i]) return i;
    list += (list.empty() ? "" : ", ") + choices[i];
  }
  fail(node, path,
       path + " must be one of: " + list +
           (node.IsScalar() ? " (not '" + node.Scalar() + "')" : std::string()));
}

glm::dvec3 YamlReader::vec3(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence() || node.size() != 3)
    fail(node, path, path + " must be a list of 3 numbers [x, y, z]");
  return {finite_double(node[0], element(path, 0)), finite_double(node[1], element(path, 1)),
          finite_double(node[2], element(path, 2))};
}

std::vector<int> YamlReader::int_list(const YAML::Node& node, const std::string& path, int lo,
                                      int hi) const {
  require_sequence(node, path);
  std::vector<int> out;
  out.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(static_cast<int>(integer(node[i], element(path, i), lo, hi)));
  return out;
}

std::string YamlReader::child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string YamlReader::element(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

// Puts one override into the tree before validation, so it is checked exactly like the file.
void apply_override(YAML::Node root, const KeyOverride& ov, const std::string& label,
                    YamlReader& reader) {
  YAML::Node value;
  try {
    value = yaml_load_text(ov.value, label);
  } catch (const InputError& e) {
    throw InputError(label, 0, "cannot parse the value: " + e.reason());
  }

  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = ov.key.find('.', start);
    parts.push_back(ov.key.substr(start, dot == std::string::npos ? dot : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const std::string& part : parts)
    if (part.empty()) throw InputError(label, 0, "malformed key '" + ov.key + "'");
  // A document that is a list or a single word has no keys to set (yaml-cpp would throw
  // BadSubscript on the first lookup).
  if (!root.IsMap() && !root.IsNull())
    throw InputError(label, 0,
                     "the file's top level is not a map of keys, so " + ov.key + " cannot be set");

  YAML::Node current = root;
  std::string prefix;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    prefix = YamlReader::child(prefix, parts[i]);
    const YAML::Node& lookup = current;
    const YAML::Node existing = lookup[parts[i]];
    if (!existing) {
      current[parts[i]] = YAML::Node(YAML::NodeType::Map);
      // Everything below a map the override created comes from the override.
      reader.attribute(prefix, label);
    } else if (!existing.IsMap()) {
      throw InputError(label, 0, prefix + " is not a map");
    }
    // reset(), not assignment: assigning a Node would overwrite the tree node it refers to.
    current.reset(current[parts[i]]);
  }
  current[parts.back()] = value;
  reader.attribute(ov.key, label);
}

KeyOverride parse_override(const std::string& text, const std::string& flag) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(flag, 0, "override '" + text + "' must be key=value");
  if (eq == 0) throw InputError(flag, 0, "override '" + text + "' has an empty key");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace raycross
