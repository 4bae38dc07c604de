#include "cli/import_command.h"
#include "util/atomic_file.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <regex>

#include <nlohmann/json.hpp>

#include "import/decomposition.h"
#include "import/model_import.h"
#include "input/scene.h"
#include "util/input_error.h"
#include "util/json_text.h"

namespace raycross {

namespace {

namespace fs = std::filesystem;

// "W,H" within the camera's limits (docs/format.md, "The camera").
void parse_camera(const std::string& text, ImportOptions& o) {
  static const std::regex form("([0-9]{1,6}),([0-9]{1,6})");
  std::smatch m;
  if (!std::regex_match(text, m, form))
    throw InputError("--camera " + text, 0, "expected W,H (pixels), e.g. --camera 160,120");
  o.camera_width = std::stoi(m[1]);
  o.camera_height = std::stoi(m[2]);
  if (o.camera_width < 1 || o.camera_height < 1 || o.camera_width > 65536 ||
      o.camera_height > 65536)
    throw InputError("--camera " + text, 0, "width and height must be 1 to 65536");
  if (static_cast<long long>(o.camera_width) * o.camera_height > (1LL << 24))
    throw InputError("--camera " + text, 0, "at most 16777216 (4096 x 4096) pixels");
}

std::size_t median(std::vector<std::size_t> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[(v.size() - 1) / 2];
}

}  // namespace

int import_command(const ImportCommandOptions& c, std::ostream& out, std::ostream& err) {
  const auto start = std::chrono::steady_clock::now();
  try {
    ImportOptions o;
    o.model_path = c.model_path;
    if (!c.camera.empty()) parse_camera(c.camera, o);
    if (c.decompose == "acd") {
      o.decompose = Decomposition::acd;
      o.python = c.python.empty() ? "python3" : c.python;
      if (const std::string why = acd_unavailable(o.python); !why.empty())
        throw InputError("--decompose acd", 0,
                         why +
                             "; CoACD is a Python package: python3 -m pip install coacd, or "
                             "point RAYCROSS_PYTHON at an interpreter that has it");
    } else if (c.decompose != "hull") {
      throw InputError("--decompose " + c.decompose, 0, "expected hull or acd");
    }
    ImportedModel imported = import_model(o);
    const ImportReport& r = imported.report;
    Scene& scene = imported.scene;

    const std::string comment =
        "Imported by `raycross import` from " + c.model_path + " (--decompose " + c.decompose +
        "): " + std::to_string(r.parts) + " parts, " + std::to_string(scene.prototypes.size()) +
        " prototypes, " + std::to_string(scene.objects.size()) + " objects" +
        (r.skipped.empty() ? "" : ", " + std::to_string(r.skipped.size()) + " skipped");
    const std::string text = scene_yaml(scene, comment);
    // What is written must load as it is: the whole scene through the scene loader first.
    try {
      load_scene_text(text, c.out_path);
    } catch (const InputError& e) {
      throw InputError(c.model_path, 0, "the imported scene does not load: " + e.message());
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    nlohmann::json report = {{"model", r.model},
                             {"format", r.format},
                             {"decompose", c.decompose},
                             {"parts", r.parts},
                             {"node_uses", r.instances},
                             {"prototypes", scene.prototypes.size()},
                             {"objects", scene.objects.size()},
                             {"mirrored_objects", r.mirrored},
                             {"faces_per_prototype", r.faces},
                             {"faces",
                              {{"min", *std::min_element(r.faces.begin(), r.faces.end())},
                               {"median", median(r.faces)},
                               {"max", *std::max_element(r.faces.begin(), r.faces.end())}}},
                             {"skipped", nlohmann::json::array()},
                             {"open_parts", nlohmann::json::array()},
                             {"import_seconds", seconds}};
    for (const SkippedPart& s : r.skipped)
      report["skipped"].push_back({{"part", s.part}, {"reason", s.reason}});
    for (const auto& [part, edges] : r.open_parts)
      report["open_parts"].push_back({{"part", part}, {"irregular_edges", edges}});

    const fs::path path(c.out_path);
    std::error_code ec;
    if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
    try {
      PendingFile scene_file(path);
      scene_file.write(text);
      std::unique_ptr<PendingFile> report_file;
      if (!c.report_path.empty()) {
        report_file = std::make_unique<PendingFile>(c.report_path);
        report_file->write(json_text(report, 2) + "\n");
      }
      scene_file.publish();
      if (report_file) report_file->publish();
    } catch (const std::exception& e) {
      throw InputError(c.out_path, 0, e.what());
    }

    for (const SkippedPart& s : r.skipped)
      err << "warning: " << c.model_path << ": " << s.part << " skipped: " << s.reason << "\n";
    if (!r.open_parts.empty()) {
      // One line for them all: real models are often open, and the hull does not mind.
      err << "warning: " << c.model_path << ": " << r.open_parts.size() << " of " << r.parts
          << " parts are open or non-manifold (edges not shared by exactly two triangles), "
             "imported as their convex hulls all the same:";
      for (std::size_t i = 0; i < r.open_parts.size() && i < 3; ++i)
        err << (i ? ", " : " ") << r.open_parts[i].first;
      err << (r.open_parts.size() > 3 ? ", ...\n" : "\n");
    }
    const auto& f = report["faces"];
    char line[200];
    out << "raycross import: " << c.model_path << " (--decompose " << c.decompose << ")\n";
    out << "  parts " << r.parts << " (" << r.instances << " node uses), prototypes "
        << scene.prototypes.size() << ", objects " << scene.objects.size() << " (" << r.mirrored
        << " mirrored), skipped " << r.skipped.size() << "\n";
    out << "  faces per prototype: min " << f["min"] << ", median " << f["median"] << ", max "
        << f["max"] << "\n";
    if (scene.camera)
      out << "  camera " << scene.camera->width << " x " << scene.camera->height << "\n";
    else
      out << "  rays: " << scene.rays.size() << " through the model's centre (no --camera)\n";
    std::snprintf(line, sizeof line, "  wrote %s%s%s in %.3f s\n", c.out_path.c_str(),
                  c.report_path.empty() ? "" : " and ", c.report_path.c_str(), seconds);
    out << line;
    return 0;
  } catch (const InputError& e) {
    err << e.message() << "\n";
    return 2;
  }
}

}  // namespace raycross
