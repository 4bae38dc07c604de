// `raycross scene`: writes a scene's objects (typically generated) as an object table, and a
// scene YAML beside it that reads the table, so a generated scene can be inspected, edited or
// shipped as files.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace raycross {

struct SceneCommandOptions {
  std::string scene_path;
  std::vector<std::string> scene_overrides;  // "key=value"
  std::string out_path;                      // the CSV; the YAML gets the same stem
};

// 0 done, 2 invalid input.
int scene_command(const SceneCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace raycross
