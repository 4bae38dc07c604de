#include "cli/diff_command.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "util/atomic_file.h"
#include "util/input_error.h"

namespace raycross {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kResultsHeader = "ray,hit,object,face,t,hits";

// One row of results.csv, with its fields as written (for the printout and the CSV).
struct RayRow {
  bool hit = false;
  long long object = -1, face = -1, hits = 0;
  double t = 0.0;
  std::string text[5];  // hit, object, face, t, hits
};

std::string read_text(const fs::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw InputError(path.string(), 0, "cannot read the file");
  std::ostringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

long long parse_integer(const std::string& s, long long min, const std::string& file, int line,
                        const char* field) {
  char* end = nullptr;
  errno = 0;
  const long long v = s.empty() ? 0 : std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || v < min)
    throw InputError(
        file, line,
        std::string(field) + " must be an integer >= " + std::to_string(min) + ", not '" + s + "'");
  return v;
}

// results.csv as `raycross run` writes it (docs/format.md): the header, then ray 0, 1, ...
std::vector<RayRow> read_results(const fs::path& path) {
  const std::string file = path.string();
  std::istringstream is(read_text(path));
  std::string line;
  int number = 0;
  std::vector<RayRow> rows;
  while (std::getline(is, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1) {
      if (line != kResultsHeader)
        throw InputError(
            file, 1, "expected the header " + std::string(kResultsHeader) + ", not '" + line + "'");
      continue;
    }
    if (line.empty()) {
      if (is.peek() == EOF) break;  // the last line's newline
      throw InputError(file, number, "empty line");
    }
    std::vector<std::string> f;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      f.push_back(line.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (f.size() != 6)
      throw InputError(file, number,
                       "expected 6 fields (" + std::string(kResultsHeader) + "), found " +
                           std::to_string(f.size()));
    const long long ray = parse_integer(f[0], 0, file, number, "ray");
    if (ray != static_cast<long long>(rows.size()))
      throw InputError(
          file, number,
          "ray " + f[0] + " out of order: expected ray " + std::to_string(rows.size()));
    RayRow r;
    if (f[1] != "0" && f[1] != "1")
      throw InputError(file, number, "hit must be 0 or 1, not '" + f[1] + "'");
    r.hit = f[1] == "1";
    r.object = parse_integer(f[2], -1, file, number, "object");
    r.face = parse_integer(f[3], -1, file, number, "face");
    r.hits = parse_integer(f[5], 0, file, number, "hits");
    if (r.hit && (r.object < 0 || r.face < 0))
      throw InputError(file, number, "a hit needs an object and a face (not -1)");
    if (!r.hit && (r.object != -1 || r.face != -1 || !f[4].empty()))
      throw InputError(file, number, "a miss has object and face -1 and no t");
    if (r.hit) {
      char* end = nullptr;
      r.t = std::strtod(f[4].c_str(), &end);
      if (f[4].empty() || *end != '\0')
        throw InputError(file, number, "t must be a number, not '" + f[4] + "'");
    }
    for (int i = 0; i < 5; ++i) r.text[i] = f[static_cast<std::size_t>(i + 1)];
    rows.push_back(std::move(r));
  }
  if (number == 0)
    throw InputError(file, 0, "empty; expected the header " + std::string(kResultsHeader));
  return rows;
}

json read_stats(const fs::path& path) {
  const std::string text = read_text(path);
  try {
    json j = json::parse(text);
    if (!j.is_object()) throw InputError(path.string(), 1, "expected a JSON object");
    return j;
  } catch (const json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte ? e.byte - 1 : 0, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    std::string why = e.what();
    // "[json.exception.parse_error.101] parse error at line 3, column 2: syntax error ..."
    if (const std::size_t colon = why.find(": "); colon != std::string::npos)
      why = why.substr(colon + 2);
    throw InputError(path.string(), line, "not valid JSON: " + why);
  }
}

bool ignored_stat(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::string leaf = dot == std::string::npos ? path : path.substr(dot + 1);
  const std::string suffix = "_seconds";
  return leaf.size() >= suffix.size() &&
         leaf.compare(leaf.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The numbers (and the nulls, which stand where a number could be) of stats.json by path;
// texts and flags are names, paths and versions, not measurements.
void numeric_leaves(const json& j, const std::string& path, std::map<std::string, json>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      numeric_leaves(it.value(), path.empty() ? it.key() : path + "." + it.key(), out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      numeric_leaves(j[i], path + "[" + std::to_string(i) + "]", out);
  } else if ((j.is_number() || j.is_null()) && !ignored_stat(path)) {
    out[path] = j;
  }
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const char* const kFields[5] = {"hit", "object", "face", "t", "hits"};

std::string describe(const RayRow* r) {
  if (!r) return "(no such ray)";
  if (!r->hit) return "miss (hits " + r->text[4] + ")";
  return "object " + r->text[1] + " face " + r->text[2] + " t " + r->text[3] + " (hits " +
         r->text[4] + ")";
}

struct StatDiff {
  std::string path, a, b;
};

std::string stat_text(const json* v) { return v ? v->dump() : ""; }

}  // namespace

int diff_command(const DiffOptions& o, std::ostream& out, std::ostream& err) {
  std::vector<RayRow> a, b;
  json stats_a, stats_b;
  try {
    for (const std::string& dir : {o.run_a, o.run_b})
      if (!fs::is_directory(dir))
        throw InputError(dir, 0, "not a directory (expected a `raycross run --out` directory)");
    a = read_results(fs::path(o.run_a) / "results.csv");
    b = read_results(fs::path(o.run_b) / "results.csv");
    stats_a = read_stats(fs::path(o.run_a) / "stats.json");
    stats_b = read_stats(fs::path(o.run_b) / "stats.json");
  } catch (const InputError& e) {
    err << e.message() << "\n";
    return 2;
  }

  // Each differing ray is counted once, by the first thing that differs: hit, then (both hit)
  // the object, then the face, then t, then the count of objects crossed.
  std::size_t hit_only_a = 0, hit_only_b = 0, objects = 0, faces = 0, ts = 0, hits = 0;
  std::size_t same_entry = 0, same_entry_t_differs = 0;
  double t_rel_max = 0.0;
  std::vector<std::size_t> differing;
  std::string csv = "scope,key,field,a,b\n";
  const std::size_t common = std::min(a.size(), b.size());
  for (std::size_t r = 0; r < std::max(a.size(), b.size()); ++r) {
    const RayRow* ra = r < a.size() ? &a[r] : nullptr;
    const RayRow* rb = r < b.size() ? &b[r] : nullptr;
    bool field_differs[5] = {};
    if (ra && rb) {
      field_differs[0] = ra->hit != rb->hit;
      field_differs[1] = ra->object != rb->object;
      field_differs[2] = ra->face != rb->face;
      field_differs[3] =
          ra->hit && rb->hit ? std::memcmp(&ra->t, &rb->t, sizeof ra->t) != 0 : ra->hit != rb->hit;
      field_differs[4] = ra->hits != rb->hits;
      if (field_differs[0]) {
        ++(ra->hit ? hit_only_a : hit_only_b);
      } else if (field_differs[1]) {
        ++objects;
      } else if (field_differs[2]) {
        ++faces;
      } else if (field_differs[3]) {
        ++ts;
      } else if (field_differs[4]) {
        ++hits;
      }
      if (ra->hit && rb->hit && !field_differs[1] && !field_differs[2]) {
        ++same_entry;
        if (field_differs[3]) {
          ++same_entry_t_differs;
          const double scale = std::max(std::fabs(ra->t), std::fabs(rb->t));
          const double rel = scale > 0.0 ? std::fabs(ra->t - rb->t) / scale : 0.0;
          t_rel_max = std::max(t_rel_max, std::isnan(rel) ? INFINITY : rel);
        }
      }
    } else {
      std::fill(std::begin(field_differs), std::end(field_differs), true);
    }
    bool any = false;
    for (int i = 0; i < 5; ++i) {
      if (!field_differs[i]) continue;
      any = true;
      csv += "ray," + std::to_string(r) + "," + kFields[i] + "," + (ra ? ra->text[i] : "") + "," +
             (rb ? rb->text[i] : "") + "\n";
    }
    if (any) differing.push_back(r);
  }

  std::map<std::string, json> leaves_a, leaves_b;
  numeric_leaves(stats_a, "", leaves_a);
  numeric_leaves(stats_b, "", leaves_b);
  std::map<std::string, std::pair<const json*, const json*>> paired;
  for (const auto& [path, v] : leaves_a) paired[path].first = &v;
  for (const auto& [path, v] : leaves_b) paired[path].second = &v;
  std::vector<StatDiff> stat_diffs;
  for (const auto& [path, pair] : paired) {
    if (pair.first && pair.second && *pair.first == *pair.second) continue;
    stat_diffs.push_back({path, stat_text(pair.first), stat_text(pair.second)});
    csv += "stat," + csv_field(path) + ",," + csv_field(stat_diffs.back().a) + "," +
           csv_field(stat_diffs.back().b) + "\n";
  }

  if (!o.out_csv.empty()) {
    try {
      write_atomically(o.out_csv, csv);
    } catch (const std::exception&) {
      err << "error: " << o.out_csv << ": cannot write the file\n";
      return 2;
    }
  }

  char line[200];
  out << "raycross diff: " << o.run_a << " (A, " << a.size() << " rays) against " << o.run_b
      << " (B, " << b.size() << " rays)\n";
  out << "  rays: " << differing.size() << " of " << std::max(a.size(), b.size())
      << " differ: " << hit_only_a + hit_only_b << " hit flips (" << hit_only_a
      << " hit only in A, " << hit_only_b << " only in B), " << objects << " objects, " << faces
      << " faces, " << ts << " t alone, " << hits << " crossing counts alone";
  if (a.size() != b.size())
    out << ", " << std::max(a.size(), b.size()) - common << " rays only in "
        << (a.size() > b.size() ? "A" : "B");
  out << "\n";
  std::snprintf(line, sizeof line,
                "  t: %zu of the %zu rays with the same object and face differ; largest relative "
                "difference %.3g\n",
                same_entry_t_differs, same_entry, t_rel_max);
  out << line;
  out << "  stats: " << stat_diffs.size() << " of " << paired.size()
      << " numbers differ (times, *_seconds, not compared)\n";
  if (!differing.empty()) {
    out << "  first differing rays:\n";
    for (std::size_t i = 0; i < differing.size() && i < o.show; ++i) {
      const std::size_t r = differing[i];
      out << "    ray " << r << ": A " << describe(r < a.size() ? &a[r] : nullptr) << "; B "
          << describe(r < b.size() ? &b[r] : nullptr) << "\n";
    }
  }
  if (!stat_diffs.empty()) {
    out << "  first differing stats:\n";
    for (std::size_t i = 0; i < stat_diffs.size() && i < o.show; ++i)
      out << "    " << stat_diffs[i].path << ": "
          << (stat_diffs[i].a.empty() ? "(absent)" : stat_diffs[i].a) << " -> "
          << (stat_diffs[i].b.empty() ? "(absent)" : stat_diffs[i].b) << "\n";
  }
  if (!o.out_csv.empty())
    out << "  wrote " << o.out_csv << " (" << differing.size() << " rays, " << stat_diffs.size()
        << " stats)\n";
  return differing.empty() ? 0 : 1;
}

}  // namespace raycross
