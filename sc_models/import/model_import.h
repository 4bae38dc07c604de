// `raycross import`: a mesh model (OBJ, PLY, STL, OFF, glTF/GLB, read by Assimp) as a scene of
// convex prototypes (docs/import.md). Each mesh part (an Assimp mesh: one material's triangles)
// becomes one prototype, its convex hull, or several with an approximate convex decomposition;
// each node that uses it becomes an object, its transform the object's position and angles, and
// the rest of the transform (scale, shear, mirror) goes into the prototype's vertices. The scene
// is in the model's own coordinates; a part that cannot be a solid is skipped and reported.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "datapath/geometry.h"

namespace raycross {

enum class Decomposition { hull, acd };

struct ImportOptions {
  std::string model_path;
  int camera_width = 0;  // 0: no camera, three rays through the model's centre instead
  int camera_height = 0;
  Decomposition decompose = Decomposition::hull;
  std::string python = "python3";  // acd: the interpreter that has CoACD (decomposition.h)
};

struct SkippedPart {
  std::string part;    // the part's name as the report gives it
  std::string reason;  // why it is not in the scene
};

struct ImportReport {
  std::string model;
  std::string format;                      // the file's extension, lower case
  std::size_t parts = 0;                   // mesh parts the model's nodes use
  std::size_t instances = 0;               // node uses of those parts
  std::size_t mirrored = 0;                // objects whose transform mirrors (det < 0)
  std::vector<std::size_t> faces;          // per prototype, in the scene's order
  std::vector<std::size_t> part_vertices;  // vertices per part, for the report
  std::vector<SkippedPart> skipped;
  // Parts that are open, non-manifold or inconsistently wound, with their edges not shared by
  // exactly two triangles: imported all the same (a hull needs only the vertices).
  std::vector<std::pair<std::string, std::size_t>> open_parts;
};

struct ImportedModel {
  Scene scene;
  ImportReport report;
};

// The prototype tolerance of shared instances: a node joins a prototype another node already
// uses when its transform equals rotation x the prototype's own residual (scale, shear, mirror)
// to this fraction (relative, Frobenius norm). Model files hold float32 matrices, whose
// rounding (6e-8) is far below it; a node whose scale differs more gets a prototype of its own.
constexpr double kInstanceTolerance = 1e-6;

// Throws InputError(model, 0, reason) for a file that cannot be read or has no part that can
// be a solid.
ImportedModel import_model(const ImportOptions& options);

// The names the importer gives: [A-Za-z0-9_] only, so they are plain YAML words.
std::string prototype_name(std::size_t mesh, const std::string& mesh_name, std::size_t variant,
                           std::size_t piece);

}  // namespace raycross
