// `raycross import MODEL --out SCENE.yaml`: a mesh model as a scene of convex prototypes
// (import/model_import.h, docs/import.md), written whole or not at all, with a summary on
// stdout, every skipped part and warning on stderr, and optionally a JSON report.
#pragma once

#include <iosfwd>
#include <string>

namespace raycross {

struct ImportCommandOptions {
  std::string model_path;
  std::string out_path;  // the scene YAML
  std::string camera;    // "W,H", or empty: no camera
  std::string decompose = "hull";
  std::string report_path;  // JSON report; empty: none
  std::string python;       // the interpreter with CoACD (--decompose acd)
};

// 0 done, 2 invalid input (the model cannot be read, no part is a solid, bad options).
int import_command(const ImportCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace raycross
