#include "input/object_table.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <string_view>

#include "input/scene.h"
#include "input/scene_numbers.h"
#include "util/input_error.h"
#include "util/line_reader.h"
#include "util/yaml_input.h"

namespace raycross {

namespace scene_detail {

namespace {

const char* const kObjectTableHeader = "prototype,x,y,z,psi,theta,gamma";

std::string_view trim_view(const char* first, const char* last) {
  while (first < last && (*first == ' ' || *first == '\t')) ++first;
  while (last > first && (last[-1] == ' ' || last[-1] == '\t' || last[-1] == '\r')) --last;
  return std::string_view(first, static_cast<std::size_t>(last - first));
}

// The rows of one table, fed line by line: fields are cut with memchr and numbers read with
// from_chars, so millions of rows load in about a second.
class TableRows {
 public:
  TableRows(const std::string& path, PrototypeCatalog& catalog, std::vector<Object>& out)
      : m_path(path), m_catalog(catalog), m_out(out) {}

  void line(std::string_view text, std::uint64_t number) {
    const int line = static_cast<int>(std::min<std::uint64_t>(number, kMaxLine));
    if (number == 1) {
      if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
      if (trim(text) != kObjectTableHeader)
        throw InputError(m_path, 1,
                         std::string("header must be exactly '") + kObjectTableHeader + "', not '" +
                             std::string(trim(text)) + "'");
      return;
    }
    const std::string_view row = trim(text);
    // Blank lines are tolerated only at the end of the file.
    if (row.empty()) {
      if (m_blank_line == 0) m_blank_line = line;
      return;
    }
    if (m_blank_line != 0) throw InputError(m_path, m_blank_line, "empty row");
    this->row(row, line);
  }

  void finish(std::uint64_t lines) const {
    if (lines == 0)
      throw InputError(m_path, 1,
                       "header must be exactly '" + std::string(kObjectTableHeader) + "', not ''");
  }

 private:
  static constexpr std::uint64_t kMaxLine = 2147483647;

  static std::string_view trim(std::string_view s) {
    return trim_view(s.data(), s.data() + s.size());
  }

  void row(std::string_view row, int line) {
    static const char* const kColumns[] = {"prototype", "x", "y", "z", "psi", "theta", "gamma"};
    std::string_view fields[7];
    int count = 0;
    const char* field = row.data();
    const char* const eol = row.data() + row.size();
    while (true) {
      const void* comma = std::memchr(field, ',', static_cast<std::size_t>(eol - field));
      const char* field_end = comma != nullptr ? static_cast<const char*>(comma) : eol;
      if (count < 7) fields[count] = trim_view(field, field_end);
      ++count;
      if (comma == nullptr) break;
      field = field_end + 1;
    }
    if (count != 7)
      throw InputError(m_path, line,
                       "expected 7 fields (" + std::string(kObjectTableHeader) + "), found " +
                           std::to_string(count));

    Object object;
    if (fields[0] == m_last_name && !m_last_name.empty()) {
      object.prototype = m_last_index;
    } else {
      const std::optional<std::uint32_t> found = m_catalog.find(std::string(fields[0]));
      if (!found)
        throw InputError(m_path, line, "unknown prototype '" + std::string(fields[0]) + "'");
      m_last_name = std::string(fields[0]);
      m_last_index = *found;
      object.prototype = *found;
    }
    double values[6];
    for (int c = 0; c < 6; ++c) {
      const std::string_view s = fields[c + 1];
      if (!parse_double_text(s.data(), s.data() + s.size(), values[c]))
        throw InputError(m_path, line,
                         std::string("column ") + kColumns[c + 1] + ": '" + std::string(s) +
                             "' is not a number");
      if (!std::isfinite(values[c]))
        throw InputError(
            m_path, line,
            std::string("column ") + kColumns[c + 1] + ": '" + std::string(s) + "' is not finite");
    }
    object.position = {values[0], values[1], values[2]};
    if (const int c = out_of_range(object.position); c >= 0)
      throw InputError(m_path, line,
                       std::string("column ") + kColumns[c + 1] + ": " + range_reason(values[c]));
    object.angles_deg = {values[3], values[4], values[5]};
    m_out.push_back(object);
  }

  const std::string& m_path;
  PrototypeCatalog& m_catalog;
  std::vector<Object>& m_out;
  std::string m_last_name;  // rows mostly repeat the prototype: look it up once per run
  std::uint32_t m_last_index = 0;
  int m_blank_line = 0;  // first blank line not yet followed by a row
};

}  // namespace

void load_object_table(const std::string& path, const std::string& text, PrototypeCatalog& catalog,
                       std::vector<Object>& out) {
  TableRows rows(path, catalog, out);
  out.reserve(out.size() + static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')));
  std::uint64_t number = 0;
  std::size_t p = 0;
  while (p < text.size()) {
    const std::size_t eol = std::min(text.find('\n', p), text.size());
    rows.line(std::string_view(text).substr(p, eol - p), ++number);
    p = eol + 1;
  }
  rows.finish(number);
}

void load_object_table_file(const std::string& path, PrototypeCatalog& catalog,
                            std::vector<Object>& out) {
  struct stat info {};
  const bool regular = ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
  if (!regular) {  // a pipe is read once: whole
    load_object_table(path, normalise_line_ends(read_text_file(path)), catalog, out);
    return;
  }
  // Counted first, so that the objects are allocated once at their size: growing a vector of
  // millions would hold it twice for a moment.
  out.reserve(out.size() + static_cast<std::size_t>(count_lines(path)));
  LineReader reader(path);
  TableRows rows(path, catalog, out);
  std::string_view text;
  while (reader.next(text)) rows.line(text, reader.line_number());
  rows.finish(reader.line_number());
}

}  // namespace scene_detail

std::string object_table_csv(const Scene& scene) {
  std::string out = std::string(scene_detail::kObjectTableHeader) + "\n";
  out.reserve(out.size() + scene.objects.size() * 120);
  for (const Object& o : scene.objects) {
    out += scene.prototypes[o.prototype].name;
    for (double v : {o.position.x, o.position.y, o.position.z, o.angles_deg.x, o.angles_deg.y,
                     o.angles_deg.z}) {
      out += ',';
      out += scene_detail::fmt(v);
    }
    out += '\n';
  }
  return out;
}

}  // namespace raycross
