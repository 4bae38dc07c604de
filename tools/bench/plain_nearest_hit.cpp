// The baseline of tools/bench.py: the job `raycross run` does, written as a plain C++ program
// with nothing of raycross in it. It reads a scene written by `raycross scene` (prototypes and
// rays in YAML, objects in the CSV table beside it), and for each ray finds the nearest object
// crossed (lowest index on equal t), its entry face and t, with the same geometry (docs/format.md
// section 1): D from yaw psi about z, pitch theta about y, roll gamma about x; the ray moved into
// object coordinates; each face's plane tested in turn. It prints one line per ray and the time it
// took; the benchmark checks its answers against raycross's.
//
// usage: raycross_plain SCENE.yaml
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct Vec {
  double x, y, z;
};
Vec sub(Vec a, Vec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

struct Plane {
  Vec n;
  double d;
};
struct Object {
  int prototype;
  Vec position, angles;
};

Vec vec(const YAML::Node& n) { return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()}; }

std::vector<Plane> planes(const YAML::Node& proto) {
  std::vector<Vec> v;
  for (const YAML::Node& p : proto["vertices"]) v.push_back(vec(p));
  std::vector<Plane> out;
  for (const YAML::Node& f : proto["faces"]) {
    const YAML::Node loop = f.IsMap() ? f["loop"] : f;
    Vec n{0, 0, 0};  // Newell's normal
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Vec a = v[loop[i].as<std::size_t>()], b = v[loop[(i + 1) % loop.size()].as<std::size_t>()];
      n.x += (a.y - b.y) * (a.z + b.z);
      n.y += (a.z - b.z) * (a.x + b.x);
      n.z += (a.x - b.x) * (a.y + b.y);
    }
    if (f.IsMap() && f["normal"]) n = vec(f["normal"]);
    const double len = std::sqrt(dot(n, n));
    n = {n.x / len, n.y / len, n.z / len};
    out.push_back({n, -dot(n, v[loop[0].as<std::size_t>()])});
  }
  return out;
}

// The whole file at once, fields cut at commas and numbers read with std::from_chars: what a
// careful plain program does.
std::vector<Object> read_table(const std::string& path, const std::map<std::string, int>& names) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw std::runtime_error("cannot open " + path);
  std::fseek(f, 0, SEEK_END);
  std::string text(static_cast<std::size_t>(std::ftell(f)), '\0');
  std::rewind(f);
  text.resize(std::fread(text.data(), 1, text.size(), f));
  std::fclose(f);
  std::vector<Object> out;
  const char* p = text.data();
  const char* const end = p + text.size();
  p = static_cast<const char*>(std::memchr(p, '\n', text.size())) + 1;  // header
  while (p < end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (eol == nullptr) eol = end;
    if (eol == p) break;
    const char* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(eol - p)));
    Object o;
    o.prototype = names.at(std::string(p, comma));
    double v[6];
    const char* q = comma + 1;
    for (double& x : v) q = std::from_chars(q, eol, x).ptr + 1;
    o.position = {v[0], v[1], v[2]};
    o.angles = {v[3], v[4], v[5]};
    out.push_back(o);
    p = eol + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: raycross_plain SCENE.yaml\n");
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string scene_path = argv[1];
  const YAML::Node scene = YAML::LoadFile(scene_path);
  std::map<std::string, int> names;
  std::vector<std::vector<Plane>> prototypes;
  for (const auto& entry : scene["prototypes"]) {
    names[entry.first.as<std::string>()] = static_cast<int>(prototypes.size());
    prototypes.push_back(planes(entry.second));
  }
  const std::string dir = scene_path.substr(0, scene_path.find_last_of('/') + 1);
  const std::vector<Object> objects =
      read_table(dir + scene["objects"]["file"].as<std::string>(), names);

  const double rad = std::acos(-1.0) / 180.0;
  for (const YAML::Node& r : scene["rays"]) {
    const Vec origin = vec(r["origin"]), direction = vec(r["direction"]);
    long best = -1;
    int best_face = -1;
    double best_t = 0;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const Object& o = objects[i];
      const double sp = std::sin(o.angles.x * rad), cp = std::cos(o.angles.x * rad);
      const double st = std::sin(o.angles.y * rad), ct = std::cos(o.angles.y * rad);
      const double sg = std::sin(o.angles.z * rad), cg = std::cos(o.angles.z * rad);
      const Vec d0{ct * cp, ct * sp, -st};
      const Vec d1{sg * st * cp - cg * sp, sg * st * sp + cg * cp, sg * ct};
      const Vec d2{cg * st * cp + sg * sp, cg * st * sp - sg * cp, cg * ct};
      const Vec rel = sub(origin, o.position);
      const Vec lo{dot(d0, rel), dot(d1, rel), dot(d2, rel)};
      const Vec lv{dot(d0, direction), dot(d1, direction), dot(d2, direction)};
      double t_in = -std::numeric_limits<double>::infinity();
      double t_out = std::numeric_limits<double>::infinity();
      int entry = -1;
      bool missed = false;
      const std::vector<Plane>& faces = prototypes[static_cast<std::size_t>(o.prototype)];
      for (std::size_t f = 0; f < faces.size() && !missed; ++f) {
        const double dev = dot(faces[f].n, lo) + faces[f].d, div = dot(faces[f].n, lv);
        if (div == 0) {
          missed = dev > 0;
          continue;
        }
        const double t = -dev / div;
        if (div < 0 && t > t_in) {
          t_in = t;
          entry = static_cast<int>(f);
        } else if (div > 0 && t < t_out) {
          t_out = t;
        }
      }
      if (missed || !(t_in < t_out) || t_in < 0) continue;
      if (best < 0 || t_in < best_t) {
        best = static_cast<long>(i);
        best_face = entry;
        best_t = t_in;
      }
    }
    if (best < 0)
      std::printf("miss\n");
    else
      std::printf("hit %ld %d %.17g\n", best, best_face, best_t);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("objects %zu seconds %.6f\n", objects.size(), seconds);
  return 0;
}
