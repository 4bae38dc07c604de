#include "input/object_table.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <string_view>

#include "input/scene.h"
#include "input/scene_numbers.h"
#include "util/input_error.h"
#include "util/yaml_input.h"

namespace raycross {

namespace scene_detail {

namespace {

const char* const kObjectTableHeader = "prototype,x,y,z,psi,theta,gamma";

std::string_view trim(const char* first, const char* last) {
  while (first < last && (*first == ' ' || *first == '\t')) ++first;
  while (last > first && (last[-1] == ' ' || last[-1] == '\t' || last[-1] == '\r')) --last;
  return std::string_view(first, static_cast<std::size_t>(last - first));
}

}  // namespace

// The whole table is in memory; fields are cut with memchr and numbers read with from_chars,
// so millions of rows load in about a second.
void load_object_table(const std::string& path, const std::string& text, PrototypeCatalog& catalog,
                       std::vector<Object>& out) {
  static const char* const kColumns[] = {"prototype", "x", "y", "z", "psi", "theta", "gamma"};
  const char* p = text.data();
  const char* const end = p + text.size();
  if (text.size() >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;

  auto line_end = [&](const char* from) {
    const void* nl = std::memchr(from, '\n', static_cast<std::size_t>(end - from));
    return nl != nullptr ? static_cast<const char*>(nl) : end;
  };

  const char* eol = line_end(p);
  if (trim(p, eol) != kObjectTableHeader)
    throw InputError(path, 1,
                     std::string("header must be exactly '") + kObjectTableHeader + "', not '" +
                         std::string(trim(p, eol)) + "'");
  p = eol == end ? end : eol + 1;

  const std::size_t estimate = static_cast<std::size_t>(std::count(p, end, '\n')) + 1;
  out.reserve(out.size() + estimate);

  std::string_view last_name;
  std::uint32_t last_index = 0;
  for (int line = 2; p < end; ++line) {
    eol = line_end(p);
    const std::string_view row = trim(p, eol);
    if (row.empty()) {
      // Blank lines are tolerated only at the end of the file.
      const char* q = eol;
      while (q < end && (*q == '\n' || *q == '\r' || *q == ' ' || *q == '\t')) ++q;
      if (q == end) break;
      throw InputError(path, line, "empty row");
    }
    std::string_view fields[7];
    int count = 0;
    const char* field = p;
    while (true) {
      const void* comma = std::memchr(field, ',', static_cast<std::size_t>(eol - field));
      const char* field_end = comma != nullptr ? static_cast<const char*>(comma) : eol;
      if (count < 7) fields[count] = trim(field, field_end);
      ++count;
      if (comma == nullptr) break;
      field = field_end + 1;
    }
    if (count != 7)
      throw InputError(path, line,
                       "expected 7 fields (" + std::string(kObjectTableHeader) + "), found " +
                           std::to_string(count));

    Object object;
    if (fields[0] == last_name && !last_name.empty()) {
      object.prototype = last_index;
    } else {
      const std::optional<std::uint32_t> found = catalog.find(std::string(fields[0]));
      if (!found)
        throw InputError(path, line, "unknown prototype '" + std::string(fields[0]) + "'");
      last_name = fields[0];
      last_index = *found;
      object.prototype = *found;
    }
    double values[6];
    for (int c = 0; c < 6; ++c) {
      const std::string_view s = fields[c + 1];
      if (!parse_double_text(s.data(), s.data() + s.size(), values[c]))
        throw InputError(path, line,
                         std::string("column ") + kColumns[c + 1] + ": '" + std::string(s) +
                             "' is not a number");
      if (!std::isfinite(values[c]))
        throw InputError(
            path, line,
            std::string("column ") + kColumns[c + 1] + ": '" + std::string(s) + "' is not finite");
    }
    object.position = {values[0], values[1], values[2]};
    if (const int c = out_of_range(object.position); c >= 0)
      throw InputError(path, line,
                       std::string("column ") + kColumns[c + 1] + ": " + range_reason(values[c]));
    object.angles_deg = {values[3], values[4], values[5]};
    out.push_back(object);
    p = eol == end ? end : eol + 1;
  }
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
