// Object tables (docs/format.md §2): a scene's objects as CSV rows
// `prototype,x,y,z,psi,theta,gamma`, read by the loader and written by `raycross scene`
// (scene.h, object_table_csv). Internal to the scene's sources.
#pragma once

#include <string>
#include <vector>

#include "datapath/geometry.h"
#include "input/scene_prototypes.h"

namespace raycross::scene_detail {

// Appends the rows of the table `text` (read from `path`, line ends normalised) to `out`;
// throws InputError naming `path` and the row's line.
void load_object_table(const std::string& path, const std::string& text, PrototypeCatalog& catalog,
                       std::vector<Object>& out);
// The same, read from the file `path` line by line (a pipe: whole); a file that cannot be
// opened is an InputError with line 0, which the caller words.
void load_object_table_file(const std::string& path, PrototypeCatalog& catalog,
                            std::vector<Object>& out);

}  // namespace raycross::scene_detail
