// libFuzzer target for every input loader: scene YAML, object tables (CSV), configuration YAML,
// sweep files and `--set` / `--scene-set` overrides. An input must end in success or in
// raycross::InputError; any other exception, a crash, a sanitizer report, a leak or a timeout is
// a finding. The input format (a first line naming the loader, then the text, then optional
// `#@name` sections) is described in docs/fuzzing.md.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "architecture/elaboration.h"
#include "cli/sweep.h"
#include "input/config.h"
#include "input/scene.h"
#include "util/input_error.h"
#include "util/key_override.h"
#include "util/yaml_input.h"

// libsystemc.so refers to sc_main; the loaders never start SystemC.
extern "C" int sc_main(int, char**) { return 0; }

namespace {

namespace fs = std::filesystem;
using raycross::KeyOverride;

// Valid inputs that are merely too big for a fuzzer's time and memory budget are skipped, so
// that the run keeps exploring instead of reporting the documented limits as out-of-memory.
constexpr std::int64_t kMaxGeneratedObjects = 100000;
constexpr std::int64_t kMaxCameraPixels = 1 << 20;
constexpr std::int64_t kMaxFuzzedFaces = 512;
constexpr std::size_t kMaxSweepPoints = 10000;

// The scene that `table` inputs are loaded with: one declared prototype besides the built-in
// facesN ones, and one ray.
const char* const kTableScene =
    "prototypes:\n"
    "  box:\n"
    "    vertices: [[-1,-1,-1], [1,-1,-1], [1,1,-1], [-1,1,-1],\n"
    "               [-1,-1,1], [1,-1,1], [1,1,1], [-1,1,1]]\n"
    "    faces: [[0,3,2,1], [4,5,6,7], [0,1,5,4], [2,3,7,6], [1,2,6,5], [0,4,7,3]]\n"
    "objects: {file: objects.csv}\n"
    "rays: [{origin: [0, 0, -10], direction: [0, 0, 1]}]\n";

// The scene that `set` inputs with scene overrides and no #@scene section start from.
const char* const kBaseScene =
    "objects: [{prototype: faces8, position: [0, 0, 0], angles: [0, 0, 0]}]\n"
    "rays: [{origin: [0, 0, -10], direction: [0, 0, 1]}]\n";

// Per-process directory the loaders read from: scenes/objects.csv (the #@table section) and
// the files a sweep names, laid out as in the repository so the shipped sweeps resolve.
struct Workspace {
  fs::path root, scenes, table, sweeps, sweep_file, out;
};
Workspace g_ws;

// RAYCROSS_FUZZ_VERBOSE=1 prints how each input ended, to check seeds and reproducers.
bool g_verbose = false;

void write_file(const fs::path& path, std::string_view text) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  os.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!os) {
    std::fprintf(stderr, "fuzz_inputs: cannot write %s\n", path.c_str());
    std::abort();
  }
}

void remove_workspace() {
  std::error_code ec;
  fs::remove_all(g_ws.root, ec);
}

void make_workspace() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern =
      std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/raycross-fuzz-XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) {
    std::perror("fuzz_inputs: mkdtemp");
    std::abort();
  }
  g_ws.root = pattern;
  g_ws.scenes = g_ws.root / "scenes";
  g_ws.table = g_ws.scenes / "objects.csv";
  g_ws.sweeps = g_ws.root / "configs" / "sweeps";
  g_ws.sweep_file = g_ws.sweeps / "sweep.yaml";
  g_ws.out = g_ws.root / "out";
  fs::create_directories(g_ws.scenes / "paper");
  fs::create_directories(g_ws.sweeps);
  // A sweep only checks that its config and scene exist; these are the names the shipped
  // sweeps and the seeds use.
  for (const fs::path& p :
       {g_ws.root / "configs" / "default.yaml", g_ws.root / "configs" / "paper.yaml",
        g_ws.sweeps / "config.yaml", g_ws.sweeps / "scene.yaml", g_ws.scenes / "mixed50.yaml",
        g_ws.scenes / "paper" / "fig7.yaml"})
    write_file(p, "");
  std::atexit(remove_workspace);
}

// ---- input format -----------------------------------------------------------------------------

struct Input {
  std::string loader;                          // the first line
  std::string main;                            // up to the first section marker
  std::map<std::string, std::string> section;  // "#@name" line -> text up to the next marker
};

bool is_marker(std::string_view line, std::string& name) {
  for (const char* n : {"table", "config", "scene"})
    if (line.size() == 2 + std::strlen(n) && line.substr(0, 2) == "#@" && line.substr(2) == n) {
      name = n;
      return true;
    }
  return false;
}

Input split(std::string_view data) {
  Input in;
  const std::size_t nl = data.find('\n');
  in.loader = std::string(data.substr(0, nl));
  if (nl == std::string_view::npos) return in;
  std::string_view body = data.substr(nl + 1);
  std::string* current = &in.main;
  std::size_t start = 0, line = 0;
  while (line <= body.size()) {
    const std::size_t end = std::min(body.find('\n', line), body.size());
    std::string name;
    if (is_marker(body.substr(line, end - line), name)) {
      current->assign(body.substr(start, line - start));
      current = &in.section[name];
      start = std::min(end + 1, body.size());
    }
    if (end == body.size()) break;
    line = end + 1;
  }
  current->assign(body.substr(start));
  return in;
}

// ---- bounds -----------------------------------------------------------------------------------

bool int_above(const YAML::Node& node, std::int64_t limit) {
  std::int64_t v = 0;
  return node.IsScalar() &&
         raycross::parse_int_text(node.Scalar().data(), node.Scalar().data() + node.Scalar().size(),
                                  v) &&
         v > limit;
}

// The loaders read a lone CR as a line end; the bounds must see the lines they see.
std::string lone_cr_to_lf(std::string text) {
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n')) text[i] = '\n';
  return text;
}

// Every value of `map` under a scalar key `key` (a repeated key is the loader's error to find).
std::vector<YAML::Node> entries(const YAML::Node& map, const char* key) {
  std::vector<YAML::Node> out;
  if (!map.IsMap()) return out;
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) out.push_back(it->second);
  return out;
}

// A built-in prototype facesN named anywhere in the text with N above the bound.
bool names_large_builtin(std::string_view text) {
  for (std::size_t at = text.find("faces"); at != std::string_view::npos;
       at = text.find("faces", at + 1)) {
    std::int64_t n = 0;
    std::size_t i = at + 5;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9' && n <= kMaxFuzzedFaces)
      n = n * 10 + (text[i++] - '0');
    if (n > kMaxFuzzedFaces) return true;
  }
  return false;
}

// False for a scene the loader would accept but that is too large to fuzz, or whose object table
// lies outside the workspace (the loader would read any file of the machine, /dev/zero too).
bool scene_in_bounds(const std::string& yaml, const std::string& table,
                     const std::vector<KeyOverride>& overrides) {
  if (names_large_builtin(yaml) || names_large_builtin(table)) return false;
  for (const KeyOverride& ov : overrides)
    if (names_large_builtin(ov.value)) return false;
  YAML::Node root;
  try {
    root = YAML::Load(lone_cr_to_lf(yaml));
    raycross::YamlReader reader("bounds");
    for (const KeyOverride& ov : overrides) raycross::apply_override(root, ov, "bounds", reader);
  } catch (const std::exception&) {
    return true;  // the loader refuses it the same way
  }
  for (const YAML::Node& objects : entries(root, "objects")) {
    for (const YAML::Node& file : entries(objects, "file"))
      if (file.IsScalar() && file.Scalar().find('/') != std::string::npos) return false;
    for (const YAML::Node& generate : entries(objects, "generate")) {
      for (const YAML::Node& count : entries(generate, "count"))
        if (int_above(count, kMaxGeneratedObjects)) return false;
      for (const YAML::Node& faces : entries(generate, "faces"))
        if (int_above(faces, kMaxFuzzedFaces)) return false;
    }
  }
  for (const YAML::Node& camera : entries(root, "camera")) {
    std::int64_t pixels = 1;
    for (const char* key : {"width", "height"})
      for (const YAML::Node& n : entries(camera, key)) {
        std::int64_t v = 0;
        if (n.IsScalar() &&
            raycross::parse_int_text(n.Scalar().data(), n.Scalar().data() + n.Scalar().size(), v) &&
            v > 0)
          pixels = v > kMaxCameraPixels ? kMaxCameraPixels + 1 : pixels * v;
        if (pixels > kMaxCameraPixels) return false;
      }
  }
  return true;
}

bool sweep_in_bounds(const std::string& yaml) {
  YAML::Node root;
  try {
    root = YAML::Load(lone_cr_to_lf(yaml));
  } catch (const std::exception&) {
    return true;
  }
  for (const YAML::Node& grid : entries(root, "grid")) {
    if (!grid.IsMap()) continue;
    std::size_t points = 1;
    for (auto it = grid.begin(); it != grid.end(); ++it)
      if (it->second.IsSequence() && it->second.size() > 0) {
        points *= it->second.size();
        if (points > kMaxSweepPoints) return false;
      }
  }
  return true;
}

// ---- the loaders ------------------------------------------------------------------------------

// The #@table section becomes scenes/objects.csv; without one there is no such file, so that
// an input behaves the same whatever ran before it.
void place_table(const std::string* text) {
  if (text != nullptr) {
    write_file(g_ws.table, *text);
  } else {
    std::error_code ec;
    fs::remove(g_ws.table, ec);
  }
}

const std::string* find_section(const Input& in, const char* name) {
  const auto it = in.section.find(name);
  return it == in.section.end() ? nullptr : &it->second;
}

int load_scene_input(const Input& in) {
  const std::string* table = find_section(in, "table");
  if (!scene_in_bounds(in.main, table ? *table : std::string(), {})) return -1;
  place_table(table);
  raycross::load_scene_text(in.main, (g_ws.scenes / "scene.yaml").string());
  return 0;
}

int load_table_input(const Input& in) {
  if (names_large_builtin(in.main)) return -1;
  place_table(&in.main);
  raycross::load_scene_text(kTableScene, (g_ws.scenes / "scene.yaml").string());
  return 0;
}

// What the loader accepts, a run writes back into stats.json (`config`): that must not throw
// either.
void record_config(const raycross::Config& config) {
  (void)raycross::config_to_json(config).dump();
}

int load_config_input(const Input& in) {
  record_config(
      raycross::load_config_text(in.main, (g_ws.root / "configs" / "config.yaml").string()));
  return 0;
}

// One override per line, as `--set LINE` would pass it; a key starting with "scene." is a
// `--scene-set` of the rest (the sweep files' spelling).
int load_set_input(const Input& in) {
  std::vector<KeyOverride> config_sets, scene_sets;
  std::size_t line = 0;
  while (line < in.main.size()) {
    std::size_t end = in.main.find('\n', line);
    if (end == std::string::npos) end = in.main.size();
    const std::string text = in.main.substr(line, end - line);
    line = end + 1;
    if (text.empty()) continue;
    if (text.compare(0, 6, "scene.") == 0)
      scene_sets.push_back(raycross::parse_override(text.substr(6), "--scene-set"));
    else
      config_sets.push_back(raycross::parse_override(text, "--set"));
  }
  const std::string* config_text = find_section(in, "config");
  const std::string* scene_text = find_section(in, "scene");
  const std::string* table = find_section(in, "table");
  const std::string scene = scene_text ? *scene_text : std::string(kBaseScene);
  const bool with_scene = scene_text || table || !scene_sets.empty();
  if (with_scene && !scene_in_bounds(scene, table ? *table : std::string(), scene_sets)) return -1;

  const raycross::Config config =
      raycross::load_config_text(config_text ? *config_text : std::string(),
                                 (g_ws.root / "configs" / "config.yaml").string(), config_sets);
  record_config(config);
  if (!with_scene) return 0;
  place_table(table);
  const raycross::Scene s =
      raycross::load_scene_text(scene, (g_ws.scenes / "scene.yaml").string(), scene_sets);
  raycross::check_capacity(config, s);
  return 0;
}

// What `raycross sweep FILE` checks before running a point; the file sits where the shipped
// sweeps do, so their relative config and scene paths resolve.
int load_sweep_input(const Input& in) {
  if (!sweep_in_bounds(in.main)) return -1;
  raycross::check_sweep_text(in.main, g_ws.sweep_file.string());
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  make_workspace();
  const char* verbose = std::getenv("RAYCROSS_FUZZ_VERBOSE");
  g_verbose = verbose != nullptr && std::strcmp(verbose, "1") == 0;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Input in = split(std::string_view(reinterpret_cast<const char*>(data), size));
  // Only an InputError is caught: any other exception reaches std::terminate, whose abort
  // report still has the stack of the throw.
  int result = -1;  // no loader named: not worth keeping in the corpus
  try {
    if (in.loader == "scene")
      result = load_scene_input(in);
    else if (in.loader == "table")
      result = load_table_input(in);
    else if (in.loader == "config")
      result = load_config_input(in);
    else if (in.loader == "set")
      result = load_set_input(in);
    else if (in.loader == "sweep")
      result = load_sweep_input(in);
    if (g_verbose)
      std::fprintf(stderr, "%s: %s\n", in.loader.c_str(),
                   result == 0 ? "loaded" : "skipped (no loader, or out of bounds)");
  } catch (const raycross::InputError& e) {
    if (g_verbose) std::fprintf(stderr, "%s: %s\n", in.loader.c_str(), e.message().c_str());
    return 0;
  }
  return result;
}
