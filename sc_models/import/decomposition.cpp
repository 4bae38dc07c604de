#include "import/decomposition.h"

#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace raycross {

namespace {

namespace fs = std::filesystem;

// Reads "V T", V vertices and T triangles; writes "piece N" then N vertices per piece. Seeded,
// so the same part gives the same pieces.
const char* const kCoacdScript = R"(import sys
import numpy as np
import coacd
coacd.set_log_level("error")
with open(sys.argv[1]) as f:
    nv, nt = map(int, f.readline().split())
    v = np.array([list(map(float, f.readline().split())) for _ in range(nv)])
    t = np.array([list(map(int, f.readline().split())) for _ in range(nt)])
parts = coacd.run_coacd(coacd.Mesh(v, t), threshold=float(sys.argv[3]), seed=1)
with open(sys.argv[2], "w") as out:
    for verts, _ in parts:
        out.write("piece %d\n" % len(verts))
        for p in verts:
            out.write("%r %r %r\n" % (float(p[0]), float(p[1]), float(p[2])))
)";

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string shortest(double v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  (void)ec;
  return std::string(buffer, end);
}

struct TempFolder {
  fs::path path;
  TempFolder() {
    std::string templ = (fs::temp_directory_path() / "raycross-acd-XXXXXX").string();
    if (mkdtemp(templ.data()) != nullptr) path = templ;
  }
  ~TempFolder() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

std::string first_line(const fs::path& file) {
  std::ifstream is(file);
  std::string line, last;
  while (std::getline(is, line))
    if (!line.empty()) last = line;  // Python's traceback ends with the error itself
  return last;
}

}  // namespace

std::string acd_unavailable(const std::string& python) {
  TempFolder tmp;
  if (tmp.path.empty()) return "cannot create a temporary folder";
  const fs::path err = tmp.path / "stderr.txt";
  const std::string cmd = shell_quote(python) + " -c 'import coacd, numpy' >/dev/null 2>" +
                          shell_quote(err.string()) + " </dev/null";
  if (std::system(cmd.c_str()) == 0) return "";
  const std::string why = first_line(err);
  return python + " cannot import CoACD" + (why.empty() ? "" : " (" + why + ")");
}

std::vector<std::vector<glm::dvec3>> decompose(const std::vector<glm::dvec3>& points,
                                               const std::vector<std::array<int, 3>>& triangles,
                                               const ImportOptions& options, std::string& why) {
  if (options.decompose == Decomposition::hull) return {points};
  TempFolder tmp;
  if (tmp.path.empty()) {
    why = "cannot create a temporary folder for CoACD";
    return {};
  }
  const fs::path in = tmp.path / "part.txt", out = tmp.path / "pieces.txt",
                 script = tmp.path / "coacd_pieces.py", err = tmp.path / "stderr.txt";
  {
    std::ofstream os(in);
    os << points.size() << ' ' << triangles.size() << '\n';
    for (const glm::dvec3& p : points)
      os << shortest(p.x) << ' ' << shortest(p.y) << ' ' << shortest(p.z) << '\n';
    for (const auto& t : triangles) os << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    std::ofstream(script) << kCoacdScript;
  }
  const std::string cmd = shell_quote(options.python) + " " + shell_quote(script.string()) + " " +
                          shell_quote(in.string()) + " " + shell_quote(out.string()) + " " +
                          shortest(kAcdThreshold) + " >/dev/null 2>" + shell_quote(err.string()) +
                          " </dev/null";
  if (std::system(cmd.c_str()) != 0) {
    why = "CoACD failed: " + first_line(err);
    return {};
  }
  std::vector<std::vector<glm::dvec3>> pieces;
  std::ifstream is(out);
  std::string word;
  std::size_t n = 0;
  while (is >> word >> n && word == "piece") {
    std::vector<glm::dvec3> piece(n);
    for (glm::dvec3& p : piece) is >> p.x >> p.y >> p.z;
    if (!is) break;
    pieces.push_back(std::move(piece));
  }
  if (pieces.empty()) why = "CoACD returned no pieces";
  return pieces;
}

}  // namespace raycross
