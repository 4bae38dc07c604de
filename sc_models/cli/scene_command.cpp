#include "cli/scene_command.h"
#include "util/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <ostream>

#include "input/scene.h"
#include "util/input_error.h"
#include "util/yaml_input.h"

namespace raycross {

namespace fs = std::filesystem;

int scene_command(const SceneCommandOptions& o, std::ostream& out, std::ostream& err) {
  try {
    std::vector<KeyOverride> overrides;
    for (const std::string& s : o.scene_overrides)
      overrides.push_back(parse_override(s, "--scene-set"));
    const Scene scene = load_scene(o.scene_path, overrides);
    const fs::path csv(o.out_path);
    if (csv.extension() != ".csv")
      throw InputError(o.out_path, 0, "the object table must end in .csv");
    fs::path yaml = csv;
    yaml.replace_extension(".yaml");
    if (csv.has_parent_path()) {
      std::error_code ec;
      fs::create_directories(csv.parent_path(), ec);
    }
    try {
      write_atomically(csv, object_table_csv(scene));
      write_atomically(yaml, scene_yaml_with_table(scene, csv.filename().string()));
    } catch (const std::runtime_error& e) {
      throw InputError(o.out_path, 0, e.what());
    }
    out << "wrote " << scene.objects.size() << " objects to " << csv.string() << " and the scene "
        << yaml.string() << "\n";
    return 0;
  } catch (const InputError& e) {
    err << e.message() << "\n";
    return 2;
  }
}

}  // namespace raycross
